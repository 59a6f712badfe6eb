"""End to end, as the bug was found: ``hastar plan`` killed with SIGKILL between the renames of an output
folder it is replacing, then ``hastar render`` and ``hastar verify`` on that folder.

The old code left a folder mixing two runs at 4 of 7 such points, and ``render`` drew the new path over the
old scenario and called the folder complete.  Now the next command finishes or undoes the replacement,
and what it reads is one run, whole (the library-level tests in test_crash_safety.py kill at every call)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from conftest import ROOT

from hastar_cli.io.folders import open_run
from hastar_cli.io.plan_files import TIMING_FIELDS

SMALL = """
name: small
map:
  bounds: [0, 0, 20, 10]
  resolution: 0.1
  obstacles:
    - [[8, 6], [12, 6], [12, 10], [8, 10]]
planner: {{speed: 1.0, max_expansions: {n}}}
start: {{x: 3, y: 3, psi: 0}}
goal: {{x: 14, y: {gy}, psi: 0}}
"""
#: Kills the process at its n-th os.replace (a rename inside the output folder), without any clean-up.
KILLER = textwrap.dedent(
    """
    import os, signal, sys
    real, calls = os.replace, [0]
    def replace(*a, **k):
        calls[0] += 1
        if calls[0] == int(os.environ["HASTAR_TEST_KILL_AT"]):
            os.kill(os.getpid(), signal.SIGKILL)
        return real(*a, **k)
    os.replace = replace
    sys.argv[0] = "hastar"
    from hastar_cli.cli.app import main
    main()
    """
)
ENV = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}


def hastar(*args: str, kill_at: int = 0) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", KILLER, *args],
        env={**ENV, "HASTAR_TEST_KILL_AT": str(kill_at)},
        capture_output=True,
        text=True,
        timeout=600,  # a hang guard only
    )


def data_files(folder: Path) -> dict[str, object]:
    """The run's files, summary.json without its timings."""
    out: dict[str, object] = {}
    for p in sorted(folder.iterdir()):
        if p.name == "summary.json":
            s = json.loads(p.read_text())
            for k in TIMING_FIELDS:
                s.pop(k)
            out[p.name] = s
        elif p.name != "manifest.json" and not p.name.endswith(".png") and not p.name.endswith(".gif"):
            out[p.name] = p.read_bytes()
    return out


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    base = tmp_path_factory.mktemp("cli_crash")
    old_yaml, new_yaml = base / "old.yaml", base / "new.yaml"
    old_yaml.write_text(SMALL.format(n=2000, gy=4.5))  # success
    new_yaml.write_text(SMALL.format(n=3, gy=4.0))  # no_path, another goal
    old = base / "old"
    assert hastar("plan", str(old_yaml), "--out", str(old), "--no-render", "-q").returncode == 0
    (old / "mine.txt").write_text("the user's")
    new = base / "new"
    shutil.copytree(old, new)
    assert hastar("plan", str(new_yaml), "--out", str(new), "--no-render", "-q").returncode == 1
    return base, new_yaml, old, new


# Replacements: 1 = the journal (the commit), 2-6 = the five data files, 7 = the manifest.
@pytest.mark.slow
@pytest.mark.parametrize("kill_at", [1, 4])
def test_plan_killed_between_renames_then_render_and_verify(folders, tmp_path, kill_at):
    base, new_yaml, old, new = folders
    out = tmp_path / "out"
    shutil.copytree(old, out)
    r = hastar("plan", str(new_yaml), "--out", str(out), "--no-render", "-q", kill_at=kill_at)
    assert r.returncode == -9, r.stderr  # really killed
    r = hastar("render", str(out), "-q", "--frames", "2", "--dpi", "20")
    assert r.returncode == 0, r.stderr
    after = data_files(out)
    expected = data_files(old) if kill_at == 1 else data_files(new)  # before the commit: the old run
    assert after == expected
    assert (out / "mine.txt").read_text() == "the user's"
    assert not [p.name for p in out.iterdir() if p.name.startswith(".")]
    assert sorted(open_run(out).files) == sorted(
        (set(expected) | {"maneuver.gif", "map.png", "primitives.png", "path.png", "steering.png"}) - {"mine.txt"}
    )
    path_file = "path.csv" if (out / "path.csv").exists() else "partial_path.csv"
    r = hastar("verify", str(out / "scenario.yaml"), str(out / path_file))
    assert r.returncode in (0, 1) and "Traceback" not in r.stderr, r.stderr  # a partial path fails its goal


@pytest.mark.slow
def test_verify_refuses_a_file_of_a_run_it_cannot_prove_whole(folders, tmp_path):
    _, _, old, _ = folders
    out = tmp_path / "out"
    shutil.copytree(old, out)
    rows = (out / "path.csv").read_text().splitlines()
    (out / "path.csv").write_text("\n".join(rows[:-1]) + "\n")  # edited in place
    r = hastar("verify", str(out / "scenario.yaml"), str(out / "path.csv"))
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == (
        f"{out / 'path.csv'}: not the file hastar wrote (its SHA-256 differs from manifest.json): the folder is not "
        "one whole run; plan again\n"
    )
    # A copy outside the run folder is just a CSV: verified on its own terms.
    copy = tmp_path / "edited.csv"
    shutil.copy(out / "path.csv", copy)
    shutil.copy(out / "scenario.yaml", tmp_path / "lot.yaml")
    r = hastar("verify", str(tmp_path / "lot.yaml"), str(copy))
    assert r.returncode in (0, 1) and "Traceback" not in r.stderr
