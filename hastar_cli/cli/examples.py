"""The scenarios bundled with hastar (``hastar examples``): the paper's lot, its curb variant, TPCAP 1-10, the stress lots.

In a source checkout they are the files under ``scenarios/``; an installed wheel carries the same files as
package data in ``hastar_cli/examples/`` (``setup.py`` copies them there when it builds the wheel).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from hastar_cli.errors import OutputError

_PACKAGE = Path(__file__).resolve().parents[1]


def examples_dir() -> Path:
    """Where the bundled scenarios are: the wheel's package data, else the checkout's ``scenarios/``."""
    for candidate in (_PACKAGE / "examples", _PACKAGE.parent / "scenarios"):
        if (candidate / "paper_reverse_parking.yaml").is_file():
            return candidate
    raise OutputError(
        f"the bundled scenarios are missing (looked in {_PACKAGE / 'examples'} and "
        f"{_PACKAGE.parent / 'scenarios'}); reinstall hastar-cli"
    )


@dataclass(frozen=True)
class Example:
    """One bundled scenario: its path relative to the examples folder and the first line of its comment."""

    relpath: str
    path: Path
    summary: str


def _summary(path: Path) -> str:
    for line in path.read_text("utf-8").splitlines():
        text = line.lstrip("# ").strip()
        if line.startswith("#") and text:
            return text
        if line.strip() and not line.startswith("#"):
            break
    return ""


#: Files a bundled scenario may read besides itself (a grid map's map_server YAML and image, an array).
_DATA_SUFFIXES = (".yaml", ".pgm", ".png", ".npy")


def _is_scenario(path: Path) -> bool:
    """A scenario has a top-level ``map:`` section (a map_server YAML beside it does not)."""
    return any(line.startswith("map:") for line in path.read_text("utf-8").splitlines())


def _data_files(root: Path) -> list[Path]:
    """The files the bundled scenarios read that are not scenarios themselves (grid maps), sorted."""
    return sorted(
        p
        for p in root.rglob("*")
        if p.suffix in _DATA_SUFFIXES and p.is_file() and not (p.suffix == ".yaml" and _is_scenario(p))
    )


def list_examples() -> list[Example]:
    """Every bundled scenario, the paper's first, then by folder and case number."""
    root = examples_dir()
    files = sorted(
        (p for p in root.rglob("*.yaml") if _is_scenario(p)),
        key=lambda p: (p.parent != root, p.stem != "paper_reverse_parking", p.parent.name, len(p.stem), p.stem),
    )
    return [Example(p.relative_to(root).as_posix(), p, _summary(p)) for p in files]


def copy_examples(dest: Path) -> list[Path]:
    """Copy every bundled scenario, and the grid-map files they read, into ``dest`` (created), keeping the
    sub-folders; refuses, before copying anything, to overwrite a file that is already there."""
    root = examples_dir()
    sources = [e.path for e in list_examples()] + _data_files(root)
    targets = [dest / p.relative_to(root) for p in sources]
    clash = [t for t in targets if t.exists() or t.is_symlink()]
    if clash:
        raise OutputError(f"{clash[0]}: already exists; refusing to overwrite (copy into an empty folder)")
    if dest.exists() and not dest.is_dir():
        raise OutputError(f"{dest}: exists and is not a folder")
    try:
        for src, t in zip(sources, targets):
            t.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, t)
    except OSError as exc:
        raise OutputError(f"{dest}: cannot copy the scenarios there: {exc.strerror or exc}") from None
    return targets
