"""Reading scenario files: bytes -> YAML -> :class:`Scenario`, every failure a one-line ScenarioError.

Defences against hostile files, in the order they run:

1. regular files only (a FIFO, device or folder is refused before it is opened for reading, so
   nothing blocks), a size cap before reading further (:data:`MAX_FILE_BYTES`) and strict UTF-8;
2. one streaming pass over the YAML *events* (no objects built yet) that
   refuses nesting deeper than :data:`MAX_DEPTH` (libyaml's composer recurses
   in C and would crash the process on a document 100 000 brackets deep) and
   documents whose aliases would expand to more than :data:`MAX_NODES` nodes
   (the "billion laughs" anchor bomb: aliases share one object, but every
   consumer that walks the data pays for the expansion);
3. the YAML *safe* loader (no ``!!python/...`` tags), libyaml's fast C parser
   when available, refusing duplicate keys (YAML forbids them; PyYAML would
   silently keep the last one);
4. keys must be strings; list lengths the schema caps (obstacles, vertices of a polygon) are counted
   on the raw document before any item is validated; then the pydantic schema.

Worst case measured (libyaml, this project's 2-core machine): a 1 MB file of
27 000 small obstacles takes about 10 s and 210 MB to read and validate; the
paper's 2 kB file takes milliseconds.
"""

from __future__ import annotations

import difflib
import os
import re
import stat
import typing
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from hastar_cli.errors import ScenarioError
from hastar_cli.scenario.spec import GRID_SOURCES, FieldError, MapSpec, Polygon, Scenario

#: Scenario files are a few kilobytes; the paper's lot is 2 kB.  A 1 MB cap
#: bounds the (pure-Python) YAML construction and validation to about 10 s.
MAX_FILE_BYTES = 1024 * 1024
#: Deepest nesting of sequences/mappings accepted (a scenario needs 5).
MAX_DEPTH = 64
#: Most YAML nodes the document may hold once aliases are expanded: what a file of
#: :data:`MAX_FILE_BYTES` can spell out without aliases (a node takes at least 2 bytes,
#: ``1,``), so anchors and aliases never multiply the work the size cap allows.
MAX_NODES = MAX_FILE_BYTES // 2 + 1024

_Base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_MERGE_TAG = "tag:yaml.org,2002:merge"
#: YAML 1.1 reads ``6:11`` as the base-60 integer 371; a scenario never means that
#: (``sweep: {y: 6:11}`` is a range), so such scalars stay strings.
_BASE60 = re.compile(r"^[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?$")
#: YAML 1.1 reads ``5e-2`` and ``1e9`` (no dot) as strings; YAML 1.2, JSON and every user read them as numbers.
_EXP_FLOAT = re.compile(r"^[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+$")


class _Loader(_Base):  # type: ignore[misc, valid-type]
    """The safe loader, refusing duplicate mapping keys, keeping ``6:11`` a string and reading ``5e-2`` as a
    number."""

    def resolve(self, kind, value, implicit):
        if kind is yaml.ScalarNode and implicit[0]:
            if _BASE60.match(value):
                return "tag:yaml.org,2002:str"
            if _EXP_FLOAT.match(value):
                return "tag:yaml.org,2002:float"
        return super().resolve(kind, value, implicit)

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen: set = set()
            for key_node, _ in node.value:
                if key_node.tag == _MERGE_TAG:
                    continue
                key = self.construct_object(key_node, deep=False)
                try:
                    dup = key in seen
                    seen.add(key)
                except TypeError:  # unhashable: the base class reports it
                    continue
                if dup:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {key!r} (YAML keys must be unique)", key_node.start_mark
                    )
        return super().construct_mapping(node, deep=deep)


def parse_value(text: str) -> Any:
    """One YAML value (a --set edit's) read as a scenario file's values are (``5e-2`` a number, ``6:11`` text)."""
    return yaml.load(text, Loader=_Loader)


def _prescan(text: str) -> None:
    """Refuse too-deep nesting and alias bombs from the event stream (raises yaml.YAMLError)."""
    depth = 0
    total = 0
    sizes: dict[str, int] = {}  # anchor -> expanded node count
    stack: list[tuple[str | None, int]] = []
    for ev in yaml.parse(text, Loader=_Base):
        if isinstance(ev, yaml.AliasEvent):
            total += sizes.get(ev.anchor or "", 1)
        elif isinstance(ev, yaml.ScalarEvent):
            total += 1
            if ev.anchor:
                sizes[ev.anchor] = 1
        elif isinstance(ev, yaml.CollectionStartEvent):
            depth += 1
            if depth > MAX_DEPTH:
                raise _Refused(f"nesting deeper than {MAX_DEPTH} levels", ev.start_mark)
            total += 1
            stack.append((ev.anchor, total))
        elif isinstance(ev, yaml.CollectionEndEvent):
            depth -= 1
            anchor, start = stack.pop()
            if anchor:
                sizes[anchor] = total - start + 1
        else:
            continue
        if total > MAX_NODES:
            raise _Refused(
                f"the document expands to more than {MAX_NODES:,} nodes "
                "(YAML aliases repeating an anchor?); refusing to load it",
                ev.start_mark,
            )


class _Refused(yaml.YAMLError):
    def __init__(self, message: str, mark):
        super().__init__(message)
        self.message = message
        self.mark = mark


def _check_keys(data: Any, source: str, path: str = "", depth: int = 0) -> None:
    """Every mapping key must be a string (YAML allows 1.5:, ~: or dates as keys); bounded depth."""
    if depth > MAX_DEPTH:
        # Name where the runaway nesting starts, not all 64 levels of it.
        head = path.replace("[", ".[").split(".")
        field = ".".join(head[:3]).replace(".[", "[")
        raise ScenarioError(source, field, f"nested deeper than {MAX_DEPTH} levels (an alias that contains itself?)")
    if isinstance(data, dict):
        for k, v in data.items():
            if not isinstance(k, str):
                raise ScenarioError(source, path or "(top level)", f"key {_show(k)} is not a name (keys must be text)")
            _check_keys(v, source, f"{path}.{k}" if path else k, depth + 1)
    elif isinstance(data, list):
        for i, v in enumerate(data):
            _check_keys(v, source, f"{path}[{i}]", depth + 1)


def _show(key: Any) -> str:
    """A key as YAML would spell it (``1.5``, ``null``, ``true``, ``2020-01-01``)."""
    try:
        text = yaml.safe_dump(key, default_flow_style=True)
    except yaml.YAMLError:
        return repr(key)[:60]
    text = text.strip()
    if text.endswith("..."):
        text = text[:-3].strip()
    return text[:60]


def _fmt_loc(loc: tuple) -> str:
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        else:
            item = str(item)
            # pydantic names union branches by type; they only add noise.
            if item in ("polygon", "rectangle", "list[list[float]]", "Rectangle") or item.startswith(
                ("list[", "function-")
            ):
                continue
            if not item.isprintable() or item != item.strip() or not item:
                item = repr(item)  # a key with a newline, a tab or blanks: shown quoted, on one line
            parts.append(("." if parts else "") + item)
    return "".join(parts) or "(top level)"


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def format_validation_error(source: str, err: ValidationError) -> ScenarioError:
    """The first (most specific) pydantic error as ``file: field: message``."""
    errors = err.errors(include_url=False)
    # Prefer errors that point at a concrete field rather than a union wrapper, and a misspelled key over
    # the "Field required" it causes (``start: {X: 1}`` is about X, not about the missing x).
    first = min(
        errors, key=lambda e: (e["type"] == "union_tag_invalid", e["type"] != "extra_forbidden", -len(e["loc"]))
    )
    msg = first["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if first["type"] == "extra_forbidden":
        parent, key = tuple(first["loc"][:-1]), str(first["loc"][-1])
        # Required keys missing beside it, by name: the misspelling most likely meant one of them.
        missing = {str(e["loc"][-1]): e for e in errors if e["type"] == "missing" and tuple(e["loc"][:-1]) == parent}
        close = (
            difflib.get_close_matches(key.lower(), list(missing), n=1, cutoff=0.5)
            or ([m for m in missing if m.lower() == key.lower()][:1])
        )
        if close:
            msg = f"unknown key; did you mean '{close[0]}' (required)?"
            errors = [e for e in errors if e is not missing[close[0]]]  # the same problem, named once
        else:
            msg = "unknown key (check the spelling; see the README for the fields)"
    elif first["type"] == "float_type" and type(first.get("input")) is int:
        msg = "number too large"
    loc = tuple(first["loc"])
    cause = (first.get("ctx") or {}).get("error")
    if isinstance(cause, FieldError):
        loc = loc + tuple(cause.field.split("."))
    extra = f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
    return ScenarioError(source, _fmt_loc(loc), _one_line(msg + extra))


def _char_at(text: str, line: int, column: int) -> str:
    """The character at a YAML mark (0-based line and column), or "" past the end."""
    lines = text.splitlines()
    return lines[line][column] if 0 <= line < len(lines) and 0 <= column < len(lines[line]) else ""


def parse_scenario(
    text: str, source: str = "scenario", default_name: str | None = None, path: str | os.PathLike | None = None
) -> Scenario:
    """Parse YAML text into a validated Scenario (raises ScenarioError); ``path``: see :func:`scenario_from_data`."""
    return scenario_from_data(parse_yaml(text, source), source, default_name, path)


def parse_yaml(text: str, source: str = "scenario") -> Any:
    """The YAML document of ``text`` as plain data, not yet validated (raises ScenarioError naming the line)."""
    try:
        _prescan(text)
        data = yaml.load(text, Loader=_Loader)
    except _Refused as exc:
        where = f"line {exc.mark.line + 1}" if exc.mark is not None else "YAML"
        raise ScenarioError(source, where, exc.message) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"line {mark.line + 1}" if mark is not None else "YAML"
        what = exc.problem or str(exc)
        if "maximum nesting depth" in what:
            # libyaml >= 0.2.5 (PyYAML >= 6.0.4) has its own, larger nesting cap, which its
            # scanner can hit while looking ahead, before _prescan sees level MAX_DEPTH + 1.
            raise ScenarioError(source, where, f"nesting deeper than {MAX_DEPTH} levels") from None
        if mark is not None and _char_at(text, mark.line, mark.column) == "\t":
            column = f"column {mark.column + 1}"
            raise ScenarioError(source, where, f"a tab character ({column}): YAML indents with spaces only") from None
        if exc.context:
            ctx = exc.context
            if exc.context_mark is not None and (mark is None or exc.context_mark.line != mark.line):
                ctx += f" (from line {exc.context_mark.line + 1})"
            what = f"{ctx}: {what}"
        raise ScenarioError(source, where, _one_line(f"YAML syntax error: {what}")) from None
    except yaml.reader.ReaderError as exc:
        ch = exc.character if isinstance(exc.character, int) else ord(exc.character)
        line = text.count("\n", 0, max(exc.position, 0)) + 1
        raise ScenarioError(source, f"line {line}", f"character U+{ch:04X} is not allowed in YAML") from None
    except (yaml.YAMLError, RecursionError, ValueError, TypeError, OverflowError) as exc:
        # ValueError & co.: a well-formed scalar the safe constructor cannot build (e.g. a bad !!timestamp).
        raise ScenarioError(
            source, "YAML", _one_line(f"unreadable YAML: {exc}" if str(exc) else "unreadable YAML")
        ) from None
    return data


def scenario_from_data(
    data: Any, source: str = "scenario", default_name: str | None = None, path: str | os.PathLike | None = None
) -> Scenario:
    """Validate an already-parsed document (mappings with text keys, lists, numbers, strings).

    ``path``: the scenario file, which grid map files (``map.ros_map`` / ``image`` / ``array``) are relative to
    (None: the working directory)."""
    if data is None:
        raise ScenarioError(source, "", "the file is empty")
    if not isinstance(data, dict):
        raise ScenarioError(source, "(top level)", f"expected a mapping of sections, got {_kind(data)}")
    _check_keys(data, source)
    _check_counts(data, source)
    if "name" not in data and default_name is not None:
        data = {"name": default_name, **data}
    context = None
    section = data.get("map")
    if isinstance(section, dict) and any(section.get(k) is not None for k in GRID_SOURCES):
        from hastar_cli.scenario.gridmap import load_map_source

        bounds_given = section.get("bounds") is not None
        section, grid = load_map_source(section, source, path)
        data = {**data, "map": section}
        context = {"grid": grid, "bounds_given": bounds_given}
    from hastar_cli.geometry.polygons import repair_budget

    try:
        with repair_budget():  # the file's polygon repairs share one bounded budget of work
            return Scenario.model_validate(data, context=context)
    except ValidationError as exc:
        raise format_validation_error(source, exc) from None
    except RecursionError:
        raise ScenarioError(source, "(top level)", "document nested too deeply") from None


def _max_length(metadata) -> int | None:
    """The ``max_length`` among pydantic field metadata (the limit's one home stays the spec)."""
    for meta in metadata:
        limit = getattr(meta, "max_length", None)
        if limit is not None:
            return int(limit)
    return None


#: The schema's limits on list lengths (``map.obstacles``, vertices of one polygon), checked on the raw
#: document before any item is validated.
MAX_OBSTACLES = _max_length(MapSpec.model_fields["obstacles"].metadata)
MAX_VERTICES = _max_length(getattr(typing.get_args(Polygon)[1], "metadata", ()))


def _check_counts(data: dict, source: str) -> None:
    """Refuse a list longer than the schema allows by its length alone, before validating its items
    (100 001 obstacles written with YAML aliases would otherwise be validated one by one first)."""
    m = data.get("map")
    obstacles = m.get("obstacles") if isinstance(m, dict) else None
    if not isinstance(obstacles, list):
        return
    if MAX_OBSTACLES is not None and len(obstacles) > MAX_OBSTACLES:
        raise ScenarioError(
            source, "map.obstacles", f"{len(obstacles):,} obstacles; at most {MAX_OBSTACLES:,} are allowed"
        )
    if MAX_VERTICES is not None:
        for i, ob in enumerate(obstacles):
            if isinstance(ob, list) and len(ob) > MAX_VERTICES:
                raise ScenarioError(
                    source, f"map.obstacles[{i}]", f"{len(ob):,} vertices; a polygon may have at most {MAX_VERTICES:,}"
                )


def _kind(data: Any) -> str:
    return {list: "a list", str: "text", int: "a number", float: "a number", bool: "a boolean"}.get(
        type(data), type(data).__name__
    )


def _refuse_kind(src: str, mode: int, what: str) -> None:
    if stat.S_ISREG(mode):
        return
    if stat.S_ISDIR(mode):
        raise ScenarioError(src, "", f"is a directory, not a {what}")
    kind = (
        "a FIFO (named pipe)"
        if stat.S_ISFIFO(mode)
        else "a device"
        if stat.S_ISCHR(mode) or stat.S_ISBLK(mode)
        else "a socket"
        if stat.S_ISSOCK(mode)
        else "not a regular file"
    )
    raise ScenarioError(src, "", f"is {kind}, not a regular file; refusing to read it (give the {what} itself)")


def read_bytes(path: str | os.PathLike, what: str = "file", max_bytes: int = MAX_FILE_BYTES) -> bytes:
    """Read a small regular file; every failure (missing, a FIFO, a device, a folder, too large) becomes a
    ScenarioError naming the file.  Never blocks: the kind is checked before opening (a FIFO's open waits
    for a writer), the open is non-blocking, and the kind is checked again on what was opened."""
    p = Path(path)
    src = str(path)
    try:
        _refuse_kind(src, os.stat(p).st_mode, what)
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
        try:
            _refuse_kind(src, os.fstat(fd).st_mode, what)
            if os.fstat(fd).st_size > max_bytes:
                raise ScenarioError(src, "", f"larger than {_size(max_bytes)}; refusing to parse")
            chunks: list[bytes] = []
            total = 0
            while total <= max_bytes:
                chunk = os.read(fd, min(1 << 20, max_bytes + 1 - total))
                if not chunk:
                    break
                chunks.append(chunk)
                total += len(chunk)
        finally:
            os.close(fd)
    except ScenarioError:
        raise
    except FileNotFoundError:
        raise ScenarioError(src, "", "no such file") from None
    except PermissionError:
        raise ScenarioError(src, "", "permission denied") from None
    except OSError as exc:
        raise ScenarioError(src, "", f"cannot read: {exc.strerror or exc}") from None
    if total > max_bytes:
        raise ScenarioError(src, "", f"larger than {_size(max_bytes)}; refusing to parse")
    return b"".join(chunks)


def read_text(path: str | os.PathLike, what: str = "file", max_bytes: int = MAX_FILE_BYTES) -> str:
    """Read a small UTF-8 text file (:func:`read_bytes`); every failure becomes a ScenarioError naming the file."""
    return decode_text(read_bytes(path, what, max_bytes), str(path))


def decode_text(raw: bytes, source: str) -> str:
    """``raw`` as UTF-8 text, else a ScenarioError naming ``source``."""
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(source, "", f"not valid UTF-8 (byte {exc.start})") from None


def _size(n: int) -> str:
    return f"{n / (1024 * 1024):g} MB" if n >= 1024 * 1024 else f"{n // 1024} kB"


def load_scenario(path: str | os.PathLike, text: str | None = None, edit=None) -> Scenario:
    """Read and validate a scenario YAML file (raises :class:`ScenarioError`); ``text``: its contents,
    already read (checked) by the caller; ``edit(data) -> data``: changes made to the document as read,
    before it is validated (the command line's --set, so an edit can mend a field the file has wrong)."""
    if text is None:
        text = read_text(path, "scenario file")
    stem = Path(path).stem
    safe = "".join(ch if (ch.isascii() and ch.isalnum()) or ch in "_.-" else "_" for ch in stem) or "scenario"
    if safe.startswith("."):  # a name may not start with '.' (outputs/.. would leave outputs/)
        safe = "_" + safe
    data = parse_yaml(text, str(path))
    if edit is not None and isinstance(data, dict):
        data = edit(data)
    return scenario_from_data(data, str(path), default_name=safe, path=path)
