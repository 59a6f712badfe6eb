"""A planner section that leaves the paper's configuration gets the robust defaults (issue 13, item 2) unless it
says otherwise; the paper's configuration keeps the paper's."""

from __future__ import annotations

import pytest

from hastar_cli.scenario.loader import scenario_from_data

BASE = {
    "map": {"bounds": [0, 0, 30, 20], "resolution": 0.1, "obstacles": [[[12, 0], [16, 0], [16, 4], [12, 4]]]},
    "start": {"x": 5, "y": 12, "psi": 0},
    "goal": {"x": 24, "y": 12, "psi": 0},
}


def planner(**keys):
    return scenario_from_data({**BASE, "planner": keys} if keys else dict(BASE)).planner


def test_the_paper_configuration_keeps_the_papers_defaults():
    for spec in (planner(), planner(speed=-1.0, collision="centerline", directions="reverse")):
        assert spec.heuristic == "quadratic" and spec.analytic_expansion is False


@pytest.mark.parametrize(
    "keys",
    [{"collision": "footprint"}, {"directions": "both"}, {"heuristic": "reeds_shepp"}, {"analytic_expansion": True}],
)
def test_leaving_the_paper_turns_on_the_robust_defaults(keys):
    spec = planner(**keys)
    assert spec.analytic_expansion is True
    assert spec.heuristic == keys.get("heuristic", "max")


def test_a_key_keeps_each_default_off():
    spec = planner(collision="footprint", heuristic="quadratic", analytic_expansion=False)
    assert spec.heuristic == "quadratic" and spec.analytic_expansion is False
    assert planner(directions="both", analytic_expansion=False).heuristic == "max"


def test_the_saved_scenario_states_them():
    """scenario.yaml as planned writes every setting, so it re-plans the same without the rule."""
    from hastar_cli.io.plan_files import scenario_yaml

    sc = scenario_from_data({**BASE, "planner": {"collision": "footprint"}})
    text = scenario_yaml(sc)
    assert "heuristic: max" in text and "analytic_expansion: true" in text
