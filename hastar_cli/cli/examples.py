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


def list_examples() -> list[Example]:
    """Every bundled scenario, the paper's first, then by folder and case number."""
    root = examples_dir()
    files = sorted(
        root.rglob("*.yaml"),
        key=lambda p: (p.parent != root, p.stem != "paper_reverse_parking", p.parent.name, len(p.stem), p.stem),
    )
    return [Example(p.relative_to(root).as_posix(), p, _summary(p)) for p in files]


def copy_examples(dest: Path) -> list[Path]:
    """Copy every bundled scenario into ``dest`` (created), keeping the sub-folders; refuses, before copying
    anything, to overwrite a file that is already there."""
    examples = list_examples()
    targets = [dest / e.relpath for e in examples]
    clash = [t for t in targets if t.exists() or t.is_symlink()]
    if clash:
        raise OutputError(f"{clash[0]}: already exists; refusing to overwrite (copy into an empty folder)")
    if dest.exists() and not dest.is_dir():
        raise OutputError(f"{dest}: exists and is not a folder")
    try:
        for e, t in zip(examples, targets):
            t.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(e.path, t)
    except OSError as exc:
        raise OutputError(f"{dest}: cannot copy the scenarios there: {exc.strerror or exc}") from None
    return targets
