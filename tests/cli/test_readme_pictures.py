"""The README's pictures live in docs/img/, where no hastar run writes: re-planning the bundled scenarios (the
default output folder, or a copy of a scenario that keeps its name) deletes and changes none of them."""

from __future__ import annotations

import hashlib
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hastar_cli.cli.app import app

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"


def readme_images() -> list[str]:
    text = README.read_text("utf-8")
    return re.findall(r"!\[[^\]]*\]\(([^)\s]+)\)", text) + re.findall(r'<img [^>]*src="([^"]+)"', text)


def test_every_readme_picture_is_in_docs_img_and_exists():
    images = readme_images()
    assert images, "the README shows pictures"
    for rel in images:
        assert rel.startswith("docs/img/"), rel  # never outputs/: a run may replace or remove what is there
        assert (ROOT / rel).is_file(), rel


def test_outputs_is_not_tracked():
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout (an unpacked sdist)")
    tracked = subprocess.run(["git", "ls-files", "outputs"], cwd=ROOT, capture_output=True, text=True, check=True)
    assert tracked.stdout == ""
    ignored = subprocess.run(["git", "check-ignore", "-q", "outputs/paper_reverse_parking/maneuver.gif"], cwd=ROOT)
    assert ignored.returncode == 0


def _digests(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


@pytest.mark.slow
@pytest.mark.parametrize("render", [False, True])
def test_replanning_the_paper_scenario_leaves_the_readme_pictures(tmp_path, monkeypatch, render):
    """In a copy of the checkout's layout (cwd = its root): plan the bundled scenario into its default folder,
    and a copied scenario that keeps `name: paper_reverse_parking`, as the README's Quick start does."""
    shutil.copytree(ROOT / "docs" / "img", tmp_path / "docs" / "img")
    shutil.copytree(ROOT / "scenarios", tmp_path / "scenarios")
    (tmp_path / "my_copy.yaml").write_text((ROOT / "scenarios" / "paper_reverse_parking.yaml").read_text("utf-8"))
    before = _digests(tmp_path / "docs" / "img")
    monkeypatch.chdir(tmp_path)
    extra = [] if render else ["--no-render"]
    if render:  # small pictures: this test is about where they go, not how they look
        from hastar_cli.render import figures

        small = figures.RenderOptions(dpi=30, frames=3)
        monkeypatch.setattr(figures, "RenderOptions", lambda **kw: small.__class__(**{**small.__dict__, **kw}))
    for scenario in ("scenarios/paper_reverse_parking.yaml", "my_copy.yaml", "scenarios/paper_reverse_parking.yaml"):
        res = CliRunner().invoke(app, ["plan", scenario, "-q", *extra])
        assert res.exit_code == 0, res.output
    assert (tmp_path / "outputs" / "paper_reverse_parking" / "path.csv").is_file()
    assert _digests(tmp_path / "docs" / "img") == before
