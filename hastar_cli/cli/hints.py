"""The likely mistake behind a file that is not what a command expected (a CSV given as a scenario, ...)."""

from __future__ import annotations

import re
from pathlib import Path

from hastar_cli.errors import HastarError, ScenarioError

_NUMBER = r"\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*"


def _first_line(path: Path) -> str:
    try:
        with open(path, "rb") as fh:
            head = fh.read(4096).decode("utf-8", errors="replace")
    except OSError:
        return ""
    for line in head.lstrip("\ufeff").splitlines():
        if line.strip():
            return line.strip()
    return ""


def csv_kind(path: Path) -> str | None:
    """``"path"`` for a CSV with a header (a path file), ``"tpcap"`` for a TPCAP case (one list of numbers),
    ``None`` when the file does not look like a CSV."""
    line = _first_line(path)
    cells = line.split(",")
    if len(cells) < 3:
        return None
    if all(re.fullmatch(_NUMBER, c) for c in cells if c.strip()):
        return "tpcap"
    if all(re.fullmatch(r"\s*[A-Za-z_][\w .()/-]*\s*", c) for c in cells):
        return "path"
    return None


def not_a_scenario(path: Path, exc: HastarError, command: str) -> HastarError:
    """``exc`` from loading ``path`` as a scenario, with the likely mistake named when ``path`` is a CSV."""
    if not (isinstance(exc, ScenarioError) and exc.field == "(top level)"):
        return exc
    kind = csv_kind(path)
    if kind == "tpcap":
        tip = (
            f"this looks like a TPCAP case file, not a scenario YAML; convert it first: "
            f"hastar import-tpcap {path} -o {path.stem.lower()}.yaml"
        )
    elif kind == "path":
        tip = "this is a CSV file, not a scenario YAML"
        if command == "verify":
            tip += " (arguments swapped? usage: hastar verify SCENARIO.yaml PATH.csv)"
        else:
            tip += f" (`hastar {command}` takes the scenario; `hastar verify SCENARIO.yaml PATH.csv` checks a path)"
    else:
        return exc
    return ScenarioError(str(path), "", tip)


def not_a_path_csv(path: Path, message: str) -> str:
    """The message for a path CSV that does not parse, naming a scenario YAML given in its place."""
    line = _first_line(path)
    yaml_like = "," not in line and (":" in line or line.startswith("#"))
    if path.suffix.lower() in (".yaml", ".yml") or yaml_like:
        return "this looks like a scenario YAML, not a path CSV (usage: hastar verify SCENARIO.yaml PATH.csv)"
    return message
