"""The ``hastar`` command line (Typer): thin commands over the library."""
