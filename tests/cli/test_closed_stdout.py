"""`hastar plan ... | true` / `| grep -q`: a reader that goes away never turns the command's outcome into a
failure.  The pipe's read end is closed before hastar starts, so every write to stdout fails with EPIPE."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from conftest import PAPER

HASTAR = [sys.executable, "-c", "from hastar_cli.cli.app import main; main()"]


def run_with_closed_stdout(args: list[str], cwd) -> subprocess.CompletedProcess:
    read_end, write_end = os.pipe()
    os.close(read_end)  # nobody will ever read: the first write gets EPIPE
    try:
        proc = subprocess.run(
            [*HASTAR, *args], stdout=write_end, stderr=subprocess.PIPE, cwd=cwd, timeout=300, text=True
        )
    finally:
        os.close(write_end)
    return proc


@pytest.mark.slow
def test_plan_succeeds_and_writes_everything_with_stdout_closed(tmp_path):
    out = tmp_path / "out"
    proc = run_with_closed_stdout(["plan", str(PAPER), "--out", str(out)], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert (out / "path.csv").is_file() and (out / "summary.json").is_file()
    # The pictures are drawn after the lines that could not be printed: still all there.
    assert all((out / n).is_file() for n in ("maneuver.gif", "map.png", "path.png", "steering.png"))


@pytest.mark.slow
@pytest.mark.parametrize(
    ("args", "code"),
    [
        (["plan", str(PAPER), "--no-render", "--set", "planner.max_expansions=5"], 1),  # no path: still 1
        (["plan", str(PAPER), "--no-render", "--json"], 0),
        (["validate", str(PAPER)], 0),
        (["schema"], 0),
        (["--help"], 0),
        (["examples"], 0),
    ],
)
def test_the_exit_code_is_the_commands_own(tmp_path, args, code):
    proc = run_with_closed_stdout([*args, *(["--out", str(tmp_path / "o")] if args[0] == "plan" else [])], tmp_path)
    assert proc.returncode == code, proc.stderr
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr


@pytest.mark.slow
def test_a_shell_pipe_into_grep_q(tmp_path):
    """As a user types it: `hastar plan ... | grep -q success` (pipefail makes the pipeline report hastar's code)."""
    cmd = " ".join([*(f"'{a}'" for a in HASTAR), "plan", f"'{PAPER}'", "--no-render", "--out", f"'{tmp_path / 'o'}'"])
    proc = subprocess.run(
        ["bash", "-o", "pipefail", "-c", f"{cmd} | grep -q success; echo ${{PIPESTATUS[0]}}"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.stdout.strip() == "0", proc.stderr
