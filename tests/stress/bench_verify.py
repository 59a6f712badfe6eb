"""Benchmark (not a test): ``verify_path`` on the paper path, alone and with 5,000 rectangles 1-5 km away.

    nice python tests/stress/bench_verify.py --repeat 9

Run it with ``PYTHONPATH`` pointing at another checkout to compare (an older ``verify_path`` without the
``obstacles`` argument builds its obstacles inside every call).  Prints median and minimum per case, wall and CPU time (under load, compare CPU minima).
"""

from __future__ import annotations

import argparse
import inspect
import time
from pathlib import Path

import numpy as np

from hastar_cli.planning.planner import directions_of, plan
from hastar_cli.scenario.loader import load_scenario
from hastar_cli.verify.path import verify_path

PAPER = Path(__file__).resolve().parents[2] / "scenarios" / "paper_reverse_parking.yaml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=9)
    args = ap.parse_args()
    sc = load_scenario(PAPER)
    pb = sc.to_problem()
    r = plan(sc)
    spec = pb.planner
    polys = list(pb.polygons)
    rng = np.random.default_rng(0)
    far = [
        np.array([[x, y], [x + 0.5, y], [x + 0.5, y + 0.3], [x, y + 0.3]])
        for x, y in zip(rng.uniform(1000, 5000, 5000), rng.uniform(1000, 5000, 5000))
    ]
    prebuilt = "obstacles" in inspect.signature(verify_path).parameters
    for name, P in (("paper", polys), ("paper + 5,000 far rectangles", polys + far)):
        kw = {}
        if prebuilt:
            from hastar_cli.verify.obstacles import ObstacleSet

            t0 = time.perf_counter()
            kw["obstacles"] = ObstacleSet([p - np.array(pb.bounds[:2]) for p in P])
            build = f"; obstacle set built once in {(time.perf_counter() - t0) * 1e3:.1f} ms"
        else:
            build = "; obstacles built inside every call"
        ts, cpu = [], []
        for _ in range(args.repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            rep = verify_path(
                r.path,
                pb.vehicle,
                P,
                tuple(pb.bounds),
                pb.start.as_array(),
                pb.goal.as_array(),
                (spec.goal_tolerance.position, spec.goal_tolerance.heading),
                directions_of(spec),
                **kw,
            )
            ts.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        print(
            f"{name}: median {np.median(ts) * 1e3:.1f} ms, min {min(ts) * 1e3:.1f} ms "
            f"(CPU median {np.median(cpu) * 1e3:.1f} ms, min {min(cpu) * 1e3:.1f} ms){build}; "
            f"{rep.check('collision').detail}"
        )


if __name__ == "__main__":
    main()
