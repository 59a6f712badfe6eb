"""Named scenario variants whose planning results are frozen in ``tests/golden/cases.json``.

The digests were written by the planner *before* any optimisation; the speed
work must reproduce every one of them bit for bit (see test_golden_cases.py).
Beside each digest the file says in words what it covers (the path's maneuvers,
row count, length and end pose, the tree's size), so a failing comparison shows
what changed, not only that something did.
Cases cover success, ``no_path`` by an empty queue and by ``max_expansions``,
other grid resolutions, steering sets, a forward speed, other time steps,
pruning cells, a non-convex obstacle, and a map far from the origin (UTM-like
coordinates).  Every case caps ``max_expansions`` so that ``time_limit`` can
never decide a result.

Regenerate (only when a result is *meant* to change, e.g. a new map
threshold; run it with the code whose results are the reference)::

    PYTHONPATH=. python tests/golden_cases.py --write

which rewrites ``cases.json`` and the paper scenario's files
(``paper_path.csv``, ``paper_steering.csv``, ``paper_counts.json``) checked by
``test_golden_paper.py``.
"""

from __future__ import annotations

import copy
import hashlib
import json
import sys
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = Path(__file__).resolve().parent / "golden" / "cases.json"
PAPER = ROOT / "scenarios" / "paper_reverse_parking.yaml"


def _paper() -> dict:
    d = yaml.safe_load(PAPER.read_text())
    d.pop("sweep", None)  # a sweep section does not change a plan, and would not follow _shifted's offset
    return d


def _with(**changes) -> dict:
    d = _paper()
    d["planner"]["max_expansions"] = 1500
    for key, value in changes.items():
        section, _, name = key.partition("__")
        if name:
            d[section][name] = value
        else:
            d[section] = value
    return d


def _shifted(dx: float, dy: float) -> dict:
    d = _with()
    m = d["map"]
    m["bounds"] = [m["bounds"][0] + dx, m["bounds"][1] + dy, m["bounds"][2] + dx, m["bounds"][3] + dy]
    obs = []
    for o in m["obstacles"]:
        if isinstance(o, dict):
            o = dict(o, center=[o["center"][0] + dx, o["center"][1] + dy])
        else:
            o = [[p[0] + dx, p[1] + dy] for p in o]
        obs.append(o)
    m["obstacles"] = obs
    for k in ("start", "goal"):
        d[k] = dict(d[k], x=d[k]["x"] + dx, y=d[k]["y"] + dy)
    return d


def _nonconvex() -> dict:
    d = _with(start={"x": 22.0, "y": 8.75, "psi": 0.0})
    # An L-shaped island in the driveway and a thin slanted post.
    d["map"]["obstacles"] = list(d["map"]["obstacles"]) + [
        [[16.0, 9.6], [18.5, 9.6], [18.5, 10.1], [16.6, 10.1], [16.6, 11.2], [16.0, 11.2]],
        [[8.0, 6.2], [8.3, 6.0], [9.4, 7.4], [9.1, 7.6]],
    ]
    return d


def cases() -> dict[str, dict]:
    poses = {
        "pose_a": (21.71, 9.83, 3.142),
        "pose_b": (5.19, 8.34, 0.0),
        "pose_c": (9.16, 8.52, 3.142),
        "pose_d": (18.89, 7.21, 3.142),
        "pose_e": (9.97, 10.08, 3.142),
        "pose_f": (23.14, 7.8, 2.373),
        "pose_g": (11.15, 9.82, 0.0),
        "pose_h": (19.37, 8.57, 0.0),
        "pose_i": (18.1, 7.37, 1.153),
        "pose_j": (22.65, 8.4, 0.32),
        "pose_k": (17.48, 10.29, 2.95),
    }
    out = {name: _with(start={"x": x, "y": y, "psi": p}) for name, (x, y, p) in poses.items()}
    out.update(
        {
            "res_0.1": _with(map__resolution=0.1),
            "res_0.04": _with(map__resolution=0.04),
            "steer_3": _with(planner__steering_angles=[-0.6, 0.0, 0.6]),
            "steer_7": _with(planner__steering_angles=[-0.7, -0.45, -0.2, 0.0, 0.2, 0.45, 0.7]),
            "forward": _with(
                planner__speed=1.0,
                start={"x": 7.0, "y": 8.75, "psi": 0.0},
                goal={"x": 13.65, "y": 4.3, "psi": -1.5708},
            ),
            "dt_0.2_T2": _with(planner__duration=2.0, planner__time_step=0.2),
            "dt_0.05": _with(planner__time_step=0.05),
            "ka0_q": _with(planner__K_A=0.0, planner__Q=[[2, 0, 0], [0, 3, 0], [0, 0, 4]]),
            "cells_fine": _with(planner__xy_cell=0.25, planner__heading_cell=0.05),
            "max_exp_50": _with(planner__max_expansions=50),
            "utm_shift": _shifted(431234.5, 5412345.25),
            "nonconvex": _nonconvex(),
            "start_collides": _with(start={"x": 10.95, "y": 5.9, "psi": 1.5708}),
        }
    )
    return out


def digest(result, scenario) -> dict:
    """Everything a user could observe of a plan, timings excepted."""
    from hastar_cli.io.plan_files import plan_files

    files = plan_files(result, scenario)
    h = hashlib.sha256()
    for name in ("path.csv", "partial_path.csv", "steering.csv"):
        if name in files:
            h.update(name.encode() + b"\0" + files[name].encode() + b"\0")
    for a in (result.branches, result.branch_parent, result.branch_delta, result.branch_speed, result.path_branches):
        h.update(np.ascontiguousarray(a).tobytes())
    return {
        "status": result.status,
        "expansions": result.expansions,
        "generated": result.generated,
        "collision_free": result.collision_free,
        "pruned": result.pruned,
        **readable(result),
        "sha256": h.hexdigest(),
    }


def readable(result) -> dict:
    """What a changed digest is about, in words: the path's maneuvers (steering rows as ``delta@speed x
    seconds``), its row count, length and end pose (rounded), and the size of the search tree."""
    path = np.asarray(result.path)
    steps = [f"{d:+.4f}@{v:+.2f}x{t1 - t0:.3f}" for _, t0, t1, d, v in np.asarray(result.steering).tolist()]
    moves = np.hypot(np.diff(path[:, 1]), np.diff(path[:, 2])) if len(path) > 1 else np.zeros(0)
    return {
        "maneuvers": steps,
        "path_rows": int(len(path)),
        "path_length_m": round(float(moves.sum()), 6),
        "path_end": [round(float(v), 6) for v in path[-1, 1:4]] if len(path) else [],
        "tree_branches": int(len(result.branches)),
    }


def run_case(data: dict) -> dict:
    from hastar_cli.errors import PoseInCollision
    from hastar_cli.planning.planner import plan
    from hastar_cli.scenario.loader import scenario_from_data

    try:
        sc = scenario_from_data(copy.deepcopy(data))
        return digest(plan(sc), sc)
    except PoseInCollision as exc:
        return {"status": "pose_in_collision", "detail": str(exc)}


def write_paper_golden() -> dict:
    """The paper scenario's golden files: path/steering bytes, counts, tree and map hashes."""
    from hastar_cli.io.plan_files import plan_files
    from hastar_cli.planning.planner import build_world, plan
    from hastar_cli.scenario.loader import load_scenario

    sc = load_scenario(PAPER)
    r = plan(sc)
    files = plan_files(r, sc)
    (GOLDEN.parent / "paper_path.csv").write_text(files["path.csv"])
    (GOLDEN.parent / "paper_steering.csv").write_text(files["steering.csv"])
    h = hashlib.sha256()
    for a in (r.branches, r.branch_parent, r.branch_delta, r.branch_speed, r.path_branches):
        h.update(np.ascontiguousarray(a).tobytes())
    occ = build_world(sc).occupancy
    d = {
        "expansions": r.expansions,
        "generated": r.generated,
        "collision_free": r.collision_free,
        "pruned": r.pruned,
        "branches_sha256": h.hexdigest(),
        "n_branches": len(r.branches),
        "inflated_sha256": hashlib.sha256(np.packbits(occ.inflated).tobytes()).hexdigest(),
        "original_sha256": hashlib.sha256(np.packbits(occ.original).tobytes()).hexdigest(),
        "grid_shape": list(occ.inflated.shape),
        "inflated_cells": int(occ.inflated.sum()),
    }
    (GOLDEN.parent / "paper_counts.json").write_text(json.dumps(d, indent=2) + "\n")
    return d


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: PYTHONPATH=. python tests/golden_cases.py --write")
    print("paper:", write_paper_golden())
    table = {name: run_case(data) for name, data in cases().items()}
    GOLDEN.write_text(json.dumps(table, indent=2) + "\n")
    for name, d in table.items():
        print(f"{name:12} {d['status']:18} {d.get('expansions', '')}")
