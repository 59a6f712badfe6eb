"""No unbounded work before the limits: non-regular files are refused unread, alias bombs and over-long
lists are refused before anything is built or validated item by item.

Work is bounded by counts here (which stages ran, how many YAML events were read), never by the clock;
the subprocess timeout is only a guard against a hang."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest
import yaml
from conftest import PAPER, ROOT
from hypothesis import given
from hypothesis import strategies as st

from hastar_cli.errors import ScenarioError
from hastar_cli.scenario import loader
from hastar_cli.scenario.loader import MAX_NODES, MAX_OBSTACLES, parse_scenario, scenario_from_data
from hastar_cli.scenario.spec import Scenario

HEAD = "name: bomb\nmap:\n  bounds: [0, 0, 20, 10]\n  resolution: 0.1\n  obstacles: "
TAIL = "\nstart: {x: 3, y: 3, psi: 0}\ngoal: {x: 14, y: 4.5, psi: 0}\n"


@pytest.fixture
def stages(monkeypatch):
    """Counts YAML events read and records whether the document was built or validated."""
    seen = {"events": 0, "built": False, "validated": False}
    real_parse, real_load, real_validate = yaml.parse, yaml.load, Scenario.model_validate

    def parse(*a, **k):
        for ev in real_parse(*a, **k):
            seen["events"] += 1
            yield ev

    def load(*a, **k):
        seen["built"] = True
        return real_load(*a, **k)

    def validate(*a, **k):
        seen["validated"] = True
        return real_validate(*a, **k)

    monkeypatch.setattr(yaml, "parse", parse)
    monkeypatch.setattr(yaml, "load", load)
    monkeypatch.setattr(Scenario, "model_validate", validate)
    return seen


def test_100001_obstacles_written_with_aliases(stages):
    doc = HEAD + "[&o [[1, 1], [2, 1], [2, 2]]" + ", *o" * 100_000 + "]" + TAIL
    with pytest.raises(ScenarioError, match=f"expands to more than {MAX_NODES:,} nodes") as err:
        parse_scenario(doc, "bomb.yaml")
    assert str(err.value).startswith("bomb.yaml: line 5: ")
    assert not stages["built"] and not stages["validated"]
    # The pre-scan stopped at the cap: it read fewer events than the document holds (100 000 aliases).
    assert stages["events"] < 60_000


@pytest.mark.slow
def test_obstacles_are_counted_before_any_is_validated(stages):
    one = [[1, 1], [2, 1], [2, 2]]
    data = yaml.safe_load(PAPER.read_text())
    data["map"]["obstacles"] = [one] * (MAX_OBSTACLES + 1)  # one object, as YAML aliases build it
    with pytest.raises(ScenarioError) as err:
        scenario_from_data(data, "many.yaml")
    assert str(err.value) == "many.yaml: map.obstacles: 100,001 obstacles; at most 100,000 are allowed"
    assert not stages["validated"]
    data["map"]["obstacles"] = [one] * MAX_OBSTACLES
    data["map"]["obstacles"][:1] = [[[0, 0]] * (loader.MAX_VERTICES + 1)]
    with pytest.raises(ScenarioError, match=r"map.obstacles\[0\]: 100,001 vertices; a polygon may have at most"):
        scenario_from_data(data, "many.yaml")
    assert not stages["validated"]


@pytest.mark.slow
def test_a_polygon_of_100001_aliased_vertices(stages):
    doc = HEAD + "[[&p [1, 1], [2, 1]" + ", *p" * 99_999 + "]]" + TAIL
    with pytest.raises(ScenarioError, match=r"map.obstacles\[0\]: 100,001 vertices"):
        parse_scenario(doc, "spiky.yaml")
    assert stages["built"] and not stages["validated"]


def _laughs(width: int, depth: int) -> str:
    """Anchors nested ``depth`` deep, each a list of ``width`` aliases of the one before."""
    lines = ["a0: &a0 [" + ", ".join(["1"] * width) + "]"]
    for d in range(1, depth + 1):
        lines.append(f"a{d}: &a{d} [" + ", ".join([f"*a{d - 1}"] * width) + "]")
    return "\n".join(lines) + f"\nmap: {{bounds: [0, 0, 20, 10], resolution: 0.1, obstacles: *a{depth}}}" + TAIL


@pytest.mark.slow
@given(width=st.integers(2, 40), depth=st.integers(1, 6))
def test_alias_bombs_of_any_shape_are_refused_before_they_are_built(width, depth):
    text = _laughs(width, depth)
    expanded = sum(width ** (d + 1) + width**d for d in range(depth + 1))  # scalars/aliases and the lists
    built = []
    real = yaml.load
    yaml.load = lambda *a, **k: built.append(1) or real(*a, **k)
    try:
        with pytest.raises(ScenarioError) as err:
            parse_scenario(text, "laughs.yaml")
    finally:
        yaml.load = real
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("laughs.yaml: ")
    if expanded > 2 * MAX_NODES:  # well past the cap: refused by the event pre-scan, never built
        assert "expands to more than" in msg and not built


COMMANDS_SCRIPT = textwrap.dedent(
    """
    import json, os, sys
    from typer.testing import CliRunner
    from hastar_cli.cli.app import app
    runner = CliRunner()
    out = {}
    for name, args in json.loads(sys.argv[1]).items():
        r = runner.invoke(app, args)
        out[name] = [r.exit_code, r.stdout, r.stderr]
    print(json.dumps(out))
    """
)


@pytest.mark.slow
def test_non_regular_files_are_refused_by_every_command_without_blocking(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    folder = tmp_path / "dir.yaml"
    folder.mkdir()
    good = PAPER
    # A plan folder whose summary.json was replaced by a FIFO (render reads the folder's files).
    plan = tmp_path / "plan"
    r = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli.app", "plan", str(good), "--out", str(plan), "--no-render", "-q"],
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    (plan / "summary.json").unlink()
    os.mkfifo(plan / "summary.json")
    cases = {
        "validate": ["validate", str(fifo)],
        "plan": ["plan", str(fifo), "--out", str(tmp_path / "o"), "--no-render"],
        "verify scenario": ["verify", str(fifo), str(plan / "path.csv")],
        "verify csv": ["verify", str(good), str(tmp_path / "pipe.csv")],
        "sweep": ["sweep", str(fifo), "--out", str(tmp_path / "s")],
        "import-tpcap": ["import-tpcap", str(fifo)],
        "render": ["render", str(plan)],
        "validate folder": ["validate", str(folder)],
        "verify device": ["verify", str(good), os.devnull],
    }
    os.mkfifo(tmp_path / "pipe.csv")
    proc = subprocess.run(
        [sys.executable, "-c", COMMANDS_SCRIPT, json.dumps(cases)],
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=300,  # hang guard
    )
    assert proc.returncode == 0, proc.stderr
    results = json.loads(proc.stdout)
    expect = {
        "validate": f"{fifo}: is a FIFO (named pipe), not a regular file",
        "plan": f"{fifo}: is a FIFO (named pipe), not a regular file",
        "verify scenario": f"{fifo}: is a FIFO (named pipe), not a regular file",
        "verify csv": f"{tmp_path / 'pipe.csv'}: is a FIFO (named pipe), not a regular file",
        "sweep": f"{fifo}: is a FIFO (named pipe), not a regular file",
        "import-tpcap": f"{fifo}: is a FIFO (named pipe), not a regular file",
        "render": f"{plan / 'summary.json'}: cannot read: is a FIFO (named pipe), not a regular file",
        "validate folder": f"{folder}: is a directory, not a scenario file",
        "verify device": f"{os.devnull}: is a device, not a regular file",
    }
    for name, (code, stdout, stderr) in results.items():
        assert code == 2, (name, stdout, stderr)
        assert stderr.count("\n") == 1 and stderr.startswith(expect[name]), (name, stderr)


@pytest.mark.parametrize(("text", "value"), [("5e-2", 0.05), ("1.0e3", 1e3), ("3E+4", 3e4), (".5e1", 5.0)])
def test_exponent_floats_without_a_dot_are_numbers(text, value):
    """YAML 1.1 reads 5e-2 (no dot) and 1.0e3 (no exponent sign) as text; a scenario reads them as numbers, and
    so does --set.  Base-60 look-alikes stay text, and so does a word like e5."""
    sc = parse_scenario(
        f"map: {{bounds: [0, 0, 40, 12], resolution: 0.1}}\nstart: {{x: 5, y: 4, psi: 0}}\n"
        f"goal: {{x: 35, y: 4, psi: 0}}\nplanner: {{time_limit: {text}}}\n",
        "sci.yaml",
    )
    assert sc.planner.time_limit == value
    assert loader.parse_value(text) == value
    assert loader.parse_value("6:11") == "6:11" and loader.parse_value("e5") == "e5"
