"""Reading scenario files: bytes -> YAML -> :class:`Scenario`, every failure a one-line ScenarioError.

Defences against hostile files: a size cap before parsing, strict UTF-8, the
YAML safe loader (no ``!!python/...`` tags), a cap on aliases (so an anchor
"bomb" cannot expand into a huge document), and a cap on nesting depth.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from .errors import ScenarioError
from .scenario import Scenario

MAX_FILE_BYTES = 20 * 1024 * 1024
MAX_ALIASES = 1000
MAX_DEPTH = 64
#: YAML 1.1 reads ``6:11`` as the base-60 integer 371; a scenario never means that
#: (``sweep: {y: 6:11}`` is a range), so such scalars stay strings.
_BASE60 = re.compile(r"^[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?$")


class _Loader(yaml.SafeLoader):
    """SafeLoader that refuses documents with too many aliases or too deep nesting."""

    def __init__(self, stream):
        super().__init__(stream)
        self._aliases = 0
        self._depth = 0

    def resolve(self, kind, value, implicit):  # type: ignore[override]
        if kind is yaml.ScalarNode and implicit[0] and _BASE60.match(value):
            return "tag:yaml.org,2002:str"
        return super().resolve(kind, value, implicit)

    def compose_node(self, parent, index):  # type: ignore[override]
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise yaml.YAMLError(f"more than {MAX_ALIASES} YAML aliases: refusing a document that may expand hugely")
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise yaml.YAMLError(f"nesting deeper than {MAX_DEPTH} levels")
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _fmt_loc(loc: tuple) -> str:
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        else:
            # pydantic names union branches by type; they only add noise.
            if item in ("polygon", "rectangle", "list[list[float]]", "Rectangle") or item.startswith(("list[", "function-")):
                continue
            parts.append(("." if parts else "") + str(item))
    return "".join(parts) or "(top level)"


def format_validation_error(source: str, err: ValidationError) -> ScenarioError:
    """The first (most specific) pydantic error as ``file: field: message``."""
    errors = err.errors(include_url=False)
    # Prefer errors that point at a concrete field rather than a union wrapper.
    first = min(errors, key=lambda e: (e["type"] == "union_tag_invalid", -len(e["loc"])))
    msg = first["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if first["type"] == "extra_forbidden":
        msg = "unknown key (check the spelling; see the README for the fields)"
    extra = f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
    return ScenarioError(source, _fmt_loc(tuple(first["loc"])), msg + extra)


def parse_scenario(text: str, source: str = "scenario", default_name: str | None = None) -> Scenario:
    """Parse YAML text into a validated Scenario (raises ScenarioError)."""
    try:
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader is a SafeLoader
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"line {mark.line + 1}" if mark is not None else "YAML"
        raise ScenarioError(source, where, f"YAML syntax error: {exc.problem or exc}") from None
    except (yaml.YAMLError, RecursionError) as exc:
        raise ScenarioError(source, "YAML", str(exc).splitlines()[0] if str(exc) else "unreadable YAML") from None
    return scenario_from_data(data, source, default_name)


def scenario_from_data(data: Any, source: str = "scenario", default_name: str | None = None) -> Scenario:
    """Validate an already-parsed document."""
    if data is None:
        raise ScenarioError(source, "", "the file is empty")
    if not isinstance(data, dict):
        raise ScenarioError(source, "(top level)", f"expected a mapping of sections, got {type(data).__name__}")
    if "name" not in data and default_name is not None:
        data = {"name": default_name, **data}
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise format_validation_error(source, exc) from None
    except RecursionError:
        raise ScenarioError(source, "(top level)", "document nested too deeply") from None


def read_text(path: str | os.PathLike, what: str = "file") -> str:
    """Read a small UTF-8 text file; every failure becomes a ScenarioError naming the file."""
    p = Path(path)
    src = str(path)
    try:
        if p.is_dir():
            raise ScenarioError(src, "", f"is a directory, not a {what}")
        with open(p, "rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except ScenarioError:
        raise
    except FileNotFoundError:
        raise ScenarioError(src, "", "no such file") from None
    except PermissionError:
        raise ScenarioError(src, "", "permission denied") from None
    except OSError as exc:
        raise ScenarioError(src, "", f"cannot read: {exc.strerror or exc}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise ScenarioError(src, "", f"larger than {MAX_FILE_BYTES // (1024 * 1024)} MB; refusing to parse")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(src, "", f"not valid UTF-8 (byte {exc.start})") from None


def load_scenario(path: str | os.PathLike) -> Scenario:
    """Read and validate a scenario YAML file (raises :class:`ScenarioError`)."""
    text = read_text(path, "scenario file")
    stem = Path(path).stem
    safe = "".join(ch if ch.isalnum() or ch in "_.-" else "_" for ch in stem) or "scenario"
    return parse_scenario(text, str(path), default_name=safe)
