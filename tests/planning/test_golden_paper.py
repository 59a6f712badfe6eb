"""Regression guard for the speed work: the paper scenario's result must not change.

The golden files in ``tests/golden/`` were written by the planner *before* any
optimisation (commit "golden files for the paper scenario"): path.csv and
steering.csv bytes, the search counts, a hash of the whole search tree
(every collision-free branch), and hashes of the binary maps.  Any speed-up
that alters a single bit of these fails here.  ``tests/golden_cases.py --write``
rewrites them, for when a result is meant to change.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_same_text
from reference_impl import backend_params

from hastar_cli.io.plan_files import plan_files
from hastar_cli.planning.planner import build_world, plan
from hastar_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = Path(__file__).resolve().parents[1] / "golden"
PAPER = ROOT / "scenarios" / "paper_reverse_parking.yaml"


@pytest.fixture(scope="module")
def golden() -> dict:
    return json.loads((GOLDEN / "paper_counts.json").read_text())


@pytest.fixture(scope="module", params=backend_params())
def backend(request):
    return request.param


@pytest.fixture(scope="module")
def result(backend):
    """The paper plan with the numpy code and (when built) with the compiled kernels."""
    import hastar_cli.native.kernels

    saved = hastar_cli.native.kernels.KERNELS
    hastar_cli.native.kernels.KERNELS = backend
    try:
        return plan(load_scenario(PAPER))
    finally:
        hastar_cli.native.kernels.KERNELS = saved


def test_path_and_steering_bytes_unchanged(result):
    files = plan_files(result, load_scenario(PAPER))
    assert result.status == "success"
    assert_same_text(files["path.csv"], (GOLDEN / "paper_path.csv").read_text(), "path.csv")
    assert_same_text(files["steering.csv"], (GOLDEN / "paper_steering.csv").read_text(), "steering.csv")


def test_search_counts_unchanged(result, golden):
    got = dict(
        expansions=result.expansions,
        generated=result.generated,
        collision_free=result.collision_free,
        pruned=result.pruned,
        n_branches=len(result.branches),
    )
    assert got == {k: golden[k] for k in got}


def test_search_tree_unchanged(result, golden):
    h = hashlib.sha256()
    for a in (result.branches, result.branch_parent, result.branch_delta, result.branch_speed, result.path_branches):
        h.update(np.ascontiguousarray(a).tobytes())
    assert h.hexdigest() == golden["branches_sha256"]


def test_binary_maps_unchanged(golden, backend, monkeypatch):
    import hastar_cli.native.kernels

    monkeypatch.setattr(hastar_cli.native.kernels, "KERNELS", backend)
    occ = build_world(load_scenario(PAPER)).occupancy
    assert list(occ.inflated.shape) == golden["grid_shape"]
    assert int(occ.inflated.sum()) == golden["inflated_cells"]
    assert hashlib.sha256(np.packbits(occ.inflated).tobytes()).hexdigest() == golden["inflated_sha256"]
    assert hashlib.sha256(np.packbits(occ.original).tobytes()).hexdigest() == golden["original_sha256"]
