"""Fuzz run: random lots with thin, degenerate and self-intersecting obstacles, every planner option;
every returned path checked by an independent exact test against the obstacles as drawn.

Not collected by pytest (minutes).  Reproducible from ``--seed``.

    python tests/stress/fuzz_verify.py --lots 500 --seed 1 --out /tmp/fuzz-verify.json

For each lot: the scenario is validated by the loader (a refused file is counted, not planned), planned
in-process (``plan()``; the planner's own verification decides ``success``), and every ``success`` path is
checked by :mod:`asdrawn_check` (the rectangle at the rows and between them against each ring's edges and
enclosed area as the file writes them, no hastar code).  Exit 1 when that check rejects any returned path.
"""

from __future__ import annotations

import argparse
import json
import math
import random
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import asdrawn_check

W, H = 30.0, 20.0


def spike(rng: random.Random, x: float, y: float) -> list:
    """A block with a spike drawn out and back, the return edge crossing the outgoing one by eps."""
    eps = rng.choice([0.0, 1e-13, 1e-11, 1e-9])
    a = rng.uniform(0, 2 * math.pi)
    ln = rng.uniform(1.0, 12.0)
    d = (math.cos(a), math.sin(a))
    n = (-d[1], d[0])
    tip = (x + ln * d[0], y + ln * d[1])
    b = rng.uniform(0.3, 1.2)
    ring = [(x, y), tip]
    if eps:
        ring += [(tip[0] + eps * n[0], tip[1] + eps * n[1]), (x - eps * n[0], y - eps * n[1])]
    else:
        ring += [(x, y)]
    ring += [
        (x - b * n[0] + 0.01, y - b * n[1]),
        (x - b * n[0] - b * d[0], y - b * n[1] - b * d[1]),
        (x - b * d[0], y - b * d[1]),
    ]
    return [list(p) for p in ring]


def bowtie(rng: random.Random, x: float, y: float) -> list:
    w, h = rng.uniform(0.5, 3.0), rng.uniform(0.5, 3.0)
    return [[x, y], [x + w, y + h], [x + w, y], [x, y + h]]


def star(rng: random.Random, x: float, y: float) -> list:
    n = rng.choice([5, 7, 9])
    k = rng.choice([2, 3]) if n > 5 else 2
    r = rng.uniform(0.5, 2.5)
    return [[x + r * math.cos(2 * math.pi * k * i / n), y + r * math.sin(2 * math.pi * k * i / n)] for i in range(n)]


def retraced(rng: random.Random, x: float, y: float) -> list:
    w, h = rng.uniform(0.5, 2.0), rng.uniform(0.5, 2.0)
    f = rng.uniform(0.2, 0.9)
    return [[x, y], [x + w, y], [x + w, y + h], [x + w, y + f * h], [x + w, y + h], [x, y + h]]


def touching(rng: random.Random, x: float, y: float) -> list:
    w = rng.uniform(1.0, 3.0)
    eps = rng.choice([0.0, 1e-12, 1e-9])
    return [[x, y], [x + w, y], [x + w, y + w], [x + w / 2, y + eps], [x, y + w]]


def thin_rect(rng: random.Random, x: float, y: float) -> dict:
    return {
        "center": [x, y],
        "size": [rng.uniform(1.0, 10.0), rng.choice([1e-300, 1e-200, 1e-30, 1e-16, 1e-9, 1e-3])],
        "heading": rng.choice([0.0, math.pi / 2, rng.uniform(-math.pi, math.pi)]),
    }


def point_rect(rng: random.Random, x: float, y: float) -> dict:
    return {"center": [x, y], "size": [1e-300, 1e-300], "heading": rng.uniform(-math.pi, math.pi)}


def box(rng: random.Random, x: float, y: float) -> dict:
    return {"center": [x, y], "size": [rng.uniform(0.3, 4.0), rng.uniform(0.3, 2.0)], "heading": rng.uniform(-3, 3)}


KINDS = [spike, bowtie, star, retraced, touching, thin_rect, point_rect, box]


def planner_options(rng: random.Random) -> dict:
    directions = rng.choice(["reverse", "forward", "both"])
    analytic = rng.random() < 0.5
    opts = {
        "collision": rng.choice(["centerline", "footprint"]),
        "directions": directions,
        "heuristic": rng.choice(["quadratic", "reeds_shepp", "holonomic", "max"]),
        "analytic_expansion": analytic,
        "partial_branches": rng.random() < 0.3,
        "speed": rng.choice([-1.0, 1.0]),
        "max_expansions": 3000,
        "time_limit": 3.0,
    }
    if directions == "both" and analytic and rng.random() < 0.4:
        opts["search_from"] = "goal"
    return opts


def lot(rng: random.Random, i: int, resolution: float = 0.1) -> dict:
    start = {"x": rng.uniform(3, 8), "y": rng.uniform(3, 17), "psi": rng.uniform(-math.pi, math.pi)}
    goal = {"x": rng.uniform(20, 27), "y": rng.uniform(3, 17), "psi": rng.uniform(-math.pi, math.pi)}
    obstacles = []
    for _ in range(rng.randint(1, 6)):
        kind = rng.choice(KINDS)
        obstacles.append(kind(rng, rng.uniform(9, 19), rng.uniform(1, 19)))
    return {
        "name": f"fuzz_{i}",
        "map": {"bounds": [0.0, 0.0, W, H], "resolution": resolution, "obstacles": obstacles},
        "vehicle": {"wheelbase": 2.896, "length": 4.878, "width": 1.935},
        "planner": planner_options(rng),
        "start": start,
        "goal": goal,
    }


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--lots", type=int, default=500)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--resolution", type=float, default=0.1, help="map.resolution of every lot (m)")
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    from hastar_cli.errors import HastarError
    from hastar_cli.planning.planner import plan
    from hastar_cli.scenario.loader import parse_scenario

    rng = random.Random(args.seed)
    counts: Counter = Counter()
    options: Counter = Counter()
    rejected, records = [], []
    t0 = time.time()
    for i in range(args.lots):
        doc = lot(rng, i, args.resolution)
        text = yaml.safe_dump(doc)
        rec = {"lot": i, "planner": doc["planner"]}
        try:
            sc = parse_scenario(text, f"fuzz_{i}.yaml")
            r = plan(sc, source=f"fuzz_{i}.yaml")
        except HastarError as exc:
            counts["refused (exit 2)"] += 1
            rec["outcome"] = "refused: " + str(exc)[:120]
            records.append(rec)
            continue
        counts[str(r.status)] += 1
        rec["outcome"] = str(r.status)
        for k in ("collision", "directions", "heuristic", "analytic_expansion", "partial_branches", "search_from"):
            options[f"{k}={doc['planner'].get(k, 'start' if k == 'search_from' else None)}"] += 1
        if r.status == "success":
            problems, clearance = asdrawn_check.check(doc, r.path)
            rec["as_drawn_clearance"] = clearance
            if problems:
                counts["REJECTED by the as-drawn check"] += 1
                rejected.append({"lot": i, "problems": problems[:5], "doc": doc})
                rec["rejected"] = problems[:5]
        records.append(rec)
        if (i + 1) % 50 == 0:
            print(f"{i + 1} lots, {time.time() - t0:.0f} s: {dict(counts)}", flush=True)
    summary = {
        "lots": args.lots,
        "seed": args.seed,
        "counts": dict(counts),
        "options": dict(options),
        "rejected": rejected,
        "seconds": round(time.time() - t0, 1),
    }
    print(json.dumps({k: v for k, v in summary.items() if k != "rejected"}, indent=1))
    for rj in rejected:
        print("REJECTED", rj["lot"], rj["problems"])
    if args.out:
        args.out.write_text(json.dumps({**summary, "records": records}, indent=1, default=float))
    return 1 if rejected else 0


if __name__ == "__main__":
    np.seterr(all="ignore")
    sys.exit(main())
