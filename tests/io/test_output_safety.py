"""Nothing lost, nothing half-written: the output folder holds one run's files, whole, and nobody else's are touched."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

import hastar_cli.io.folders as output
from hastar_cli.cli.app import app, default_out_dir
from hastar_cli.errors import OutputError
from hastar_cli.io.plan_files import TIMING_FIELDS
from hastar_cli.scenario.loader import parse_scenario

SMALL = """
name: small
map:
  bounds: [0, 0, 20, 10]
  resolution: 0.1
  obstacles:
    - [[8, 6], [12, 6], [12, 10], [8, 10]]
planner: {{speed: 1.0, max_expansions: {n}}}
start: {{x: 3, y: 3, psi: 0}}
goal: {{x: {gx}, y: 4.5, psi: 0}}
"""
SUCCESS = SMALL.format(n=2000, gx=14)
NO_PATH = SMALL.format(n=3, gx=14)


def run(tmp_path: Path, text: str, out: Path, *extra: str):
    scen = tmp_path / "scenario.yaml"
    scen.write_text(text)
    return CliRunner().invoke(app, ["plan", str(scen), "--out", str(out), "--no-render", *extra])


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def assert_consistent(folder: Path):
    """The manifest lists exactly hastar's files here, each with its SHA-256; no temporary files."""
    man = json.loads((folder / "manifest.json").read_text())
    assert man["written_by"] == "hastar" and man["complete"] is True
    for name in man["files"]:
        if name != "manifest.json":
            assert hashlib.sha256((folder / name).read_bytes()).hexdigest() == man["sha256"][name], name
    hidden = [p.name for p in folder.iterdir() if p.name.startswith(".")]
    assert hidden == []
    return man


def test_success_then_no_path_leaves_no_stale_path(tmp_path):
    out = tmp_path / "out"
    assert run(tmp_path, SUCCESS, out).exit_code == 0
    assert (out / "path.csv").is_file()
    (out / "my_notes.txt").write_text("mine")
    assert run(tmp_path, NO_PATH, out).exit_code == 1
    man = assert_consistent(out)
    assert not (out / "path.csv").exists()  # removed through the manifest
    assert (out / "partial_path.csv").is_file()
    assert sorted(man["files"]) == sorted(
        ["partial_path.csv", "steering.csv", "summary.json", "branches.npz", "scenario.yaml", "manifest.json"]
    )
    assert json.loads((out / "summary.json").read_text())["status"] == "no_path"
    assert (out / "my_notes.txt").read_text() == "mine"  # never touched
    # And back: the partial path goes, the user's file stays.
    assert run(tmp_path, SUCCESS, out).exit_code == 0
    assert_consistent(out)
    assert (out / "path.csv").is_file() and not (out / "partial_path.csv").exists()
    assert (out / "my_notes.txt").read_text() == "mine"


def test_failure_while_staging_leaves_the_old_run_intact(tmp_path, monkeypatch):
    out = tmp_path / "out"
    assert run(tmp_path, SUCCESS, out).exit_code == 0
    before = snapshot(out)
    real = os.write
    calls = {"n": 0}

    def flaky(fd, data):
        calls["n"] += 1
        if calls["n"] == 3:  # the third file hits a full disk
            raise OSError(28, "No space left on device")
        return real(fd, data)

    monkeypatch.setattr(output.os, "write", flaky)
    r = run(tmp_path, NO_PATH, out)
    assert r.exit_code == 2
    assert r.stderr == f"{out}: cannot write outputs: No space left on device\n"
    assert snapshot(out) == before  # byte for byte, and no temporary files
    assert_consistent(out)


def test_failure_while_renaming_rolls_back_to_the_old_run(tmp_path, monkeypatch):
    out = tmp_path / "out"
    assert run(tmp_path, SUCCESS, out).exit_code == 0
    before = snapshot(out)
    real = os.replace
    calls = {"n": 0}

    def flaky(src, dst, *a, **k):
        # Let the intent manifest and the stale path.csv move happen, then fail on a data file.
        if str(src).endswith(".tmp") and Path(dst).name == "scenario.yaml":
            raise OSError(5, "Input/output error")
        calls["n"] += 1
        return real(src, dst, *a, **k)

    monkeypatch.setattr(output.os, "replace", flaky)
    r = run(tmp_path, NO_PATH, out)
    assert r.exit_code == 2 and "Input/output error" in r.stderr
    assert calls["n"] >= 3  # it really was mid-way: manifest, path.csv set aside, a data file replaced
    assert snapshot(out) == before  # the previous run's files, all of them, unchanged
    assert_consistent(out)


def test_interrupt_mid_write_rolls_back_too(tmp_path, monkeypatch):
    out = tmp_path / "out"
    assert run(tmp_path, SUCCESS, out).exit_code == 0
    before = snapshot(out)
    real = os.replace

    def interrupted(src, dst, *a, **k):
        if Path(dst).name == "summary.json":
            raise KeyboardInterrupt
        return real(src, dst, *a, **k)

    monkeypatch.setattr(output.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        output.write_files(out, {"summary.json": "{}", "steering.csv": "x"})
    assert snapshot(out) == before


def test_a_directory_in_the_way_is_refused_before_anything_changes(tmp_path):
    out = tmp_path / "out"
    assert run(tmp_path, SUCCESS, out).exit_code == 0
    (out / "steering.csv").unlink()
    (out / "steering.csv").mkdir()
    before = snapshot(out)
    r = run(tmp_path, SUCCESS, out)
    assert r.exit_code == 2
    assert r.stderr == (
        f"{out / 'steering.csv'}: is in the way (not a regular file); move it or choose another --out\n"
    )
    assert snapshot(out) == before
    assert not [p for p in out.iterdir() if p.name.startswith(".")]


def test_a_file_hastar_did_not_write_is_never_overwritten(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text("the user's own summary")
    r = run(tmp_path, SUCCESS, out)
    assert r.exit_code == 2 and "exists and was not written by hastar" in r.stderr
    assert r.stderr.count("\n") == 1
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]
    assert (out / "summary.json").read_text() == "the user's own summary"


def test_in_a_hastar_folder_a_file_its_manifest_does_not_list_is_the_users(tmp_path):
    # A replacement is one journaled step, so hastar never leaves its own files unlisted: a path.csv the
    # manifest does not name was put there by someone else, and is never overwritten.
    out = tmp_path / "out"
    output.write_files(out, {"steering.csv": "old"})
    (out / "path.csv").write_text("stray")
    (out / "notes.txt").write_text("mine")
    before = snapshot(out)
    r = run(tmp_path, SUCCESS, out)
    assert r.exit_code == 2
    assert r.stderr == (
        f"{out / 'path.csv'}: exists and is not one of hastar's files here (not in manifest.json); "
        "refusing to overwrite it: move it or choose another --out\n"
    )
    assert snapshot(out) == before


def test_a_foreign_manifest_is_not_trusted(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "manifest.json").write_text('{"files": ["precious.txt"]}')
    (out / "precious.txt").write_text("keep")
    r = run(tmp_path, SUCCESS, out)
    assert r.exit_code == 2 and "manifest.json: exists and was not written by hastar" in r.stderr
    assert (out / "precious.txt").read_text() == "keep"


def test_a_tampered_manifest_cannot_delete_outside_the_folder(tmp_path):
    out = tmp_path / "out"
    assert run(tmp_path, SUCCESS, out).exit_code == 0
    victim = tmp_path / "victim.txt"
    victim.write_text("keep")
    sub = out / "sub"
    sub.mkdir()
    (sub / "x").write_text("keep")
    man = json.loads((out / "manifest.json").read_text())
    man["files"] += ["../victim.txt", str(victim), "sub", ".", ""]
    (out / "manifest.json").write_text(json.dumps(man))
    assert run(tmp_path, NO_PATH, out).exit_code == 1
    assert victim.read_text() == "keep" and (sub / "x").read_text() == "keep"


def test_out_is_a_file(tmp_path):
    out = tmp_path / "out"
    out.write_text("not a folder")
    r = run(tmp_path, SUCCESS, out)
    assert r.exit_code == 2 and r.stderr == f"{out}: exists and is not a folder\n"


def test_write_files_refuses_names_outside_the_folder(tmp_path):
    for name in ["../x", "/etc/passwd", "a/b", ".hidden", "", "manifest.json"]:
        with pytest.raises(OutputError, match="refusing to write outside"):
            output.write_files(tmp_path / "o", {name: "x"})
    assert not (tmp_path / "x").exists()


def test_default_folder_stays_under_outputs():
    # The schema only lets names of letters, digits, _ . - (not starting with '.') through.
    for name in ["paper", "a..b", "v1.2-final", "_x"]:
        parse_scenario(
            f"name: {name}\nmap: {{bounds: [0, 0, 10, 10], resolution: 0.1}}\n"
            "start: {x: 1, y: 1, psi: 0}\ngoal: {x: 2, y: 2, psi: 0}\n"
        )
        target = default_out_dir(name).resolve()
        assert target.parent == Path("outputs").resolve()


@pytest.mark.slow
def test_same_input_same_bytes(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    assert run(tmp_path, SUCCESS, a).exit_code == 0
    assert run(tmp_path, SUCCESS, b).exit_code == 0
    for name in ["path.csv", "steering.csv", "branches.npz", "scenario.yaml"]:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    for key in TIMING_FIELDS:
        sa.pop(key), sb.pop(key)
    assert sa == sb
    assert sa["verified"] is True and sa["min_clearance_m"] > 0


KILLED = r"""
import os, sys
from pathlib import Path
import hastar_cli.io.folders as output
real = os.replace
n = {"calls": 0}
def dying(src, dst, *a, **k):
    n["calls"] += 1
    if n["calls"] == int(sys.argv[2]):
        os._exit(9)  # killed: no rollback, no cleanup
    return real(src, dst, *a, **k)
output.os.replace = dying
output.write_files(Path(sys.argv[1]), {"partial_path.csv": "new", "steering.csv": "new", "summary.json": "new"})
"""


@pytest.mark.slow
@pytest.mark.parametrize("die_at", [1, 2, 3, 4, 5])
def test_a_run_killed_mid_write_is_cleaned_up_by_the_next(tmp_path, die_at):
    import subprocess
    import sys

    out = tmp_path / "out"
    output.write_files(out, {"path.csv": "old", "steering.csv": "old", "summary.json": "old"})
    (out / "mine.txt").write_text("mine")
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    r = subprocess.run([sys.executable, "-c", KILLED, str(out), str(die_at)], env=env, timeout=60)
    assert r.returncode == 9
    man = json.loads((out / "manifest.json").read_text())
    assert set(man["files"]) >= {"path.csv", "steering.csv", "summary.json"}  # still knows what it owns
    # The next run succeeds, removes the old run's path.csv and every leftover, keeps the user's file.
    output.write_files(out, {"partial_path.csv": "3", "steering.csv": "3", "summary.json": "3"})
    assert_consistent(out)
    assert sorted(p.name for p in out.iterdir()) == [
        "manifest.json",
        "mine.txt",
        "partial_path.csv",
        "steering.csv",
        "summary.json",
    ]
    assert (out / "summary.json").read_text() == "3"


@pytest.mark.parametrize("stem, name", [("..", "_.."), (".hidden", "_.hidden"), ("é lot", "__lot"), ("lot 1", "lot_1")])
def test_default_name_from_an_odd_file_name_is_a_safe_folder_name(tmp_path, stem, name):
    # Without a `name:` key the file's stem names the folder; it must pass the same rule, not fail it.
    from hastar_cli.scenario.loader import load_scenario

    p = tmp_path / f"{stem}.yaml"
    p.write_text(
        "map: {bounds: [0, 0, 10, 10], resolution: 0.1}\nstart: {x: 1, y: 1, psi: 0}\ngoal: {x: 2, y: 2, psi: 0}\n"
    )
    assert load_scenario(p).name == name
    assert default_out_dir(name).resolve().parent == Path("outputs").resolve()
