"""Benchmark: trajectories for TPCAP cases (or any scenarios with a ``trajectory:`` section).

    python -m hastar_cli.tools.trajectory_bench [CASE.csv | SCENARIO.yaml ...] [-n N]

A ``CaseN.csv`` is imported as ``hastar import-tpcap`` does (TPCAP's vehicle and limits).  Each is
planned once; then the trajectory is built ``N`` times (after one untimed warm-up) and checked
exactly once.  Per case: the path's duration at the planner's constant speed, the trajectory's
duration, the smoothing + speed-profile time (median of N, without the exact checks of the smoothed
pieces, shown apart), how many gear segments were smoothed, the verification result and the
clearance; then the median smoothing + profile time over the cases.

No timing is asserted anywhere; this is a measuring tool, not a test.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path


def _scenario(path: Path):
    from hastar_cli.scenario.loader import load_scenario, read_text, scenario_from_data
    from hastar_cli.scenario.tpcap import parse_tpcap, tpcap_scenario

    if path.suffix.lower() == ".csv":
        case = parse_tpcap(read_text(path, "TPCAP case file"), str(path))
        name = "tpcap_" + "".join(ch if ch.isalnum() else "_" for ch in path.stem.lower())
        return scenario_from_data(tpcap_scenario(case, name), str(path))
    return load_scenario(path)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("inputs", nargs="*", type=Path, help="TPCAP CaseN.csv files or scenario YAML files")
    ap.add_argument("-n", type=int, default=5, help="timed trajectory builds per case (median reported)")
    args = ap.parse_args(argv)
    from hastar_cli.io.plan_files import plan_trajectory
    from hastar_cli.planning.planner import plan
    from hastar_cli.trajectory import build_trajectory

    inputs = args.inputs or sorted(
        Path(os.environ.get("HASTAR_TPCAP_DIR", "../shared/benchmarks/tpcap")).glob("Case*.csv"),
        key=lambda p: int("".join(ch for ch in p.stem if ch.isdigit()) or 0),
    )
    print(f"load: {os.getloadavg()[0]:.1f} (1 min average, {os.cpu_count()} cores)")
    print(
        f"{'case':<10} {'path s':>7} {'traj s':>7} {'smooth+profile ms':>18} {'checks ms':>9} "
        f"{'smoothed':>8}  verified  clearance m"
    )
    times = []
    for path in inputs:
        sc = _scenario(path)
        result = plan(sc, source=str(path))
        if not result.success:
            print(f"{path.stem:<10} no path ({result.reason})")
            continue
        if sc.trajectory is None:
            print(f"{path.stem:<10} no trajectory: section")
            continue
        traj, rep = plan_trajectory(result, sc)  # type: ignore[misc]  # the warm-up, checked
        p = sc.to_problem()
        runs = []
        for _ in range(args.n):
            t0 = time.perf_counter()
            tol = p.planner.goal_tolerance
            tr = build_trajectory(  # as plan_trajectory builds it
                result.path,
                p.vehicle,
                list(p.polygons),
                p.bounds,
                sc.trajectory.limits(),
                goal=p.goal.as_array(),
                goal_tolerance=(tol.position, tol.heading),
            )
            runs.append((tr.compute_time_s, tr.check_time_s, time.perf_counter() - t0))
        med = statistics.median(r[0] for r in runs)
        times.append(med)
        smoothed = sum(s.smoothed for s in traj.segments)
        print(
            f"{path.stem:<10} {result.path[-1, 0] - result.path[0, 0]:7.2f} {traj.duration_s:7.2f} "
            f"{med * 1000:18.1f} {statistics.median(r[1] for r in runs) * 1000:9.1f} "
            f"{smoothed:>4}/{len(traj.segments):<3}  {'yes' if rep.passed else 'NO':<8}  {rep.min_clearance:.4f}"
        )
    if times:
        print(f"median smoothing + profile: {statistics.median(times) * 1000:.1f} ms over {len(times)} cases")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
