"""The same problem written differently gives the same plan (guards for what tests/stress/stress.py checks at scale).

* far from the origin (UTM-like offsets): the paper lot plans the same path, shifted;
* scaled by a power of two (lot, car, speed, grid, lattice, tolerance, Q): every floating-point
  operation scales exactly, so the search is the same, node for node;
* rotated by 90 degrees with Q rotated along: the same search;
* the same obstacles written messily (clockwise, closing vertex repeated, duplicate and collinear
  vertices, > 32 vertices, another first vertex, split into touching or overlapping halves, listed
  twice): the same occupancy maps, bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from conftest import PAPER
from stress.stress import messy_docs, rotate, scale, translate

from hastar_cli.planning.planner import build_world, plan
from hastar_cli.scenario.loader import scenario_from_data

BASE = yaml.safe_load(PAPER.read_text())
BASE.pop("sweep")


@pytest.fixture(scope="module")
def base_result():
    return plan(scenario_from_data(BASE, "paper"))


@pytest.mark.parametrize("dx, dy", [(512345.6, 5401234.5), (-3210987.25, 987654.125)])
def test_far_from_the_origin_plans_the_same_path(base_result, dx, dy):
    r = plan(scenario_from_data(translate(BASE, dx, dy), "far"))
    assert r.success and r.verification.passed
    assert r.expansions == base_result.expansions
    back = r.path.copy()
    back[:, 1] -= dx
    back[:, 2] -= dy
    assert np.allclose(back, base_result.path, rtol=0, atol=1e-6)


@pytest.mark.parametrize("dx, dy", [(4484378811.0, -354286007.0), (7008600719.25, -8722360256.5), (9.9e11, -9.9e11)])
def test_tpcap_sized_and_larger_offsets_plan_and_verify(base_result, dx, dy):
    # TPCAP cases 13-15 sit at 4.5e9 - 8.7e9 m; rows written there are rounded to the float64 grid (up to
    # 1.2e-4 m at 1e12 m), and the verification allows for exactly that rounding and nothing more.
    r = plan(scenario_from_data(translate(BASE, dx, dy), "farther"))
    assert r.success and r.verification.passed, [(c.name, c.detail) for c in r.verification.failures()]
    assert r.expansions == base_result.expansions
    back = r.path.copy()
    back[:, 1] -= dx
    back[:, 2] -= dy
    assert np.allclose(back, base_result.path, rtol=0, atol=1e-3)


@pytest.mark.parametrize("k", [0.25, 2.0])
def test_power_of_two_scaling_is_exact(base_result, k):
    r = plan(scenario_from_data(scale(BASE, k), "scaled"))
    assert r.success and r.expansions == base_result.expansions
    back = r.path.copy()
    back[:, 1:3] /= k
    back[:, 4] /= k
    assert np.array_equal(back, base_result.path)


def test_quarter_turn_with_q_rotated_is_the_same_search(base_result):
    r = plan(scenario_from_data(rotate(BASE, quarter=1), "rot90"))
    assert r.success and r.expansions == base_result.expansions and len(r.path) == len(base_result.path)
    back = r.path.copy()
    back[:, 1], back[:, 2] = r.path[:, 2], -r.path[:, 1]
    back[:, 3] -= np.pi / 2
    assert np.allclose(back, base_result.path, rtol=0, atol=1e-9)


EQUIVALENT = [(name, doc) for name, doc, expect in messy_docs(BASE, "m") if expect == "same"]


@pytest.fixture(scope="module")
def base_world():
    return build_world(scenario_from_data(BASE, "paper"))


@pytest.mark.slow
@pytest.mark.parametrize("name, doc", EQUIVALENT, ids=[n for n, _ in EQUIVALENT])
def test_messy_but_equivalent_obstacles_give_the_same_maps(base_world, name, doc):
    w = build_world(scenario_from_data(doc, "messy"))
    assert np.array_equal(w.occupancy.original, base_world.occupancy.original)
    assert np.array_equal(w.occupancy.inflated, base_world.occupancy.inflated)
