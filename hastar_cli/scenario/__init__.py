"""The scenario layer: the YAML schema (pydantic), loading, the JSON Schema, templates, TPCAP import."""
