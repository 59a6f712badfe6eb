"""hastar: the modified Hybrid A* of Cao et al. for automated reverse parking.

Python API::

    import hastar_cli
    scenario = hastar_cli.load_scenario("scenarios/paper_reverse_parking.yaml")
    result = hastar_cli.plan(scenario)
    result.status, result.path  # path rows: t, x, y, psi, v, delta

Heavy modules load on first use, so ``hastar --help`` stays fast.
"""

from __future__ import annotations

__version__ = "0.1.0"

__all__ = ["load_scenario", "plan", "parse_scenario", "__version__"]


def load_scenario(path):
    """Read and validate a scenario file; see :func:`hastar_cli.scenario.loader.load_scenario`."""
    from hastar_cli.scenario.loader import load_scenario as _load

    return _load(path)


def parse_scenario(text, source="scenario"):
    """Validate scenario YAML text; see :func:`hastar_cli.scenario.loader.parse_scenario`."""
    from hastar_cli.scenario.loader import parse_scenario as _parse

    return _parse(text, source)


def plan(scenario, **kwargs):
    """Plan a scenario; returns a :class:`hastar_cli.planning.planner.PlanResult`."""
    from hastar_cli.planning.planner import plan as _plan

    return _plan(scenario, **kwargs)
