"""Benchmark: plan scenarios in-process and time the CLI as a user feels it.

    python -m hastar_cli.tools.bench [SCENARIO ...] [-n N] [--json] [--cli]

With no SCENARIO, every ``*.yaml`` under ``scenarios/`` (recursively) is run.
Each scenario is planned ``N`` times in this process (after ``--warmup``
untimed runs) and summarised as median, min and max of:

* ``map``    -- :func:`~hastar_cli.planning.planner.build_world`: rasterize and inflate the
  map, precompute the primitives and the collision checker;
* ``grid``   -- of which the map alone (rasterization + inflation);
* ``search`` -- the modified Hybrid A* search;
* ``total``  -- map + search (what ``summary.json`` calls ``planning_time_s``);
* ``plan``   -- the whole ``plan()`` call after the map: endpoint check,
  search, path assembly and the exact shapely verification;

plus expansions, expansions per second of search time and the path length.
``--cli`` adds the wall time (interpreter start included) of
``hastar --help`` and ``hastar plan --no-render SCENARIO --out <tmp>`` run as
subprocesses (``python -m hastar_cli.cli.app``), median of ``--cli-runs`` runs.
``-n 0`` skips the in-process part.  The header line says whether the
compiled kernels are in use (``HASTAR_PURE_NUMPY=1`` measures the numpy code)
and whether Python may cache bytecode (``PYTHONDONTWRITEBYTECODE`` makes every
CLI start recompile hastar's modules).

No timing is asserted anywhere; this is a measuring tool, not a test.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def default_scenarios() -> list[Path]:
    """Every scenario file under ./scenarios, else under the repository's scenarios/."""
    for base in (Path("scenarios"), Path(__file__).resolve().parents[1] / "scenarios"):
        if base.is_dir():
            found = sorted(p for p in base.rglob("*") if p.suffix in (".yaml", ".yml") and p.is_file())
            if found:
                return found
    return []


def _stats(values_s: list[float]) -> dict:
    ms = [v * 1000.0 for v in values_s]
    return {"median": statistics.median(ms), "min": min(ms), "max": max(ms)}


def bench_scenario(path: Path, runs: int, warmup: int = 1) -> dict:
    """Plan ``path`` ``warmup + runs`` times; timings (ms) of the last ``runs``."""
    from hastar_cli.errors import HastarError
    from hastar_cli.planning.planner import build_world, plan
    from hastar_cli.scenario.loader import load_scenario

    row: dict = {"scenario": str(path)}
    try:
        sc = load_scenario(path)
    except HastarError as exc:
        return row | {"status": "invalid", "error": str(exc)}
    maps, grids, searches, totals, plans = [], [], [], [], []
    result = None
    for i in range(warmup + runs):
        try:
            world = build_world(sc)
            t0 = time.perf_counter()
            result = plan(sc, world=world, source=str(path))
            t_plan = time.perf_counter() - t0
        except HastarError as exc:
            return row | {"status": "invalid", "error": str(exc)}
        if i < warmup:
            continue
        assert result is not None
        maps.append(world.build_time_s)
        grids.append(getattr(world, "occupancy_time_s", float("nan")))  # (absent before the speed work)
        searches.append(result.search_time_s)
        totals.append(world.build_time_s + result.search_time_s)
        plans.append(t_plan)
    med_search = statistics.median(searches)
    assert result is not None  # runs >= 1
    return row | {
        "status": result.status,
        "runs": runs,
        "grid_shape": list(world.occupancy.shape),
        "map_ms": _stats(maps),
        "grid_ms": _stats(grids),
        "search_ms": _stats(searches),
        "total_ms": _stats(totals),
        "plan_ms": _stats(plans),
        "expansions": result.expansions,
        "expansions_per_s": result.expansions / med_search if med_search > 0 else None,
        "path_length_m": result.path_length_m,
    }


def _child_cpu() -> float:
    import resource

    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _wall(cmd: list[str], runs: int) -> dict:
    """Wall and CPU (user + sys) seconds of ``cmd``; CPU time is less disturbed by a busy machine.

    One untimed run first, so that Python's bytecode cache is warm where it may be written.
    """
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    times, cpus = [], []
    code = None
    for _ in range(runs):
        c0 = _child_cpu()
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        times.append(time.perf_counter() - t0)
        cpus.append(_child_cpu() - c0)
        code = proc.returncode
    return {
        "command": " ".join(cmd),
        "runs": runs,
        "exit_code": code,
        "median_s": statistics.median(times),
        "min_s": min(times),
        "max_s": max(times),
        "cpu_median_s": statistics.median(cpus),
    }


def environment() -> dict:
    """What the numbers depend on: Python, cores, load, the compiled kernels, bytecode caching."""
    try:
        from hastar_cli.native.kernels import KERNELS
    except ImportError:  # (the package before the speed work)
        KERNELS = None
    return {
        "python": sys.version.split()[0],
        "cpus": os.cpu_count(),
        "load_average_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
        "compiled_kernels": KERNELS is not None,
        "bytecode_cache": not os.environ.get("PYTHONDONTWRITEBYTECODE"),
    }


def bench_cli(scenario: Path, runs: int) -> list[dict]:
    """Wall time of ``hastar --help`` and ``hastar plan --no-render`` including interpreter start."""
    base = [sys.executable, "-m", "hastar_cli.cli.app"]
    with tempfile.TemporaryDirectory(prefix="hastar-bench-") as tmp:
        return [
            _wall(base + ["--help"], runs),
            _wall(base + ["plan", "--no-render", str(scenario), "--out", os.path.join(tmp, "out")], runs),
        ]


def _fmt(st: dict) -> str:
    return f"{st['median']:7.1f} ({st['min']:.1f}-{st['max']:.1f})"


def format_table(rows: list[dict], cli: list[dict] | None, env: dict | None = None) -> str:
    lines = []
    if env:
        lines.append(
            f"python {env['python']}, {env['cpus']} cpus, load {env['load_average_1min']:.2f}, "
            f"compiled kernels {'on' if env['compiled_kernels'] else 'off (numpy)'}, "
            f"bytecode cache {'on' if env['bytecode_cache'] else 'off (PYTHONDONTWRITEBYTECODE)'}"
        )
    if rows:
        head = (
            f"{'scenario':<28} {'status':<10} {'map ms':>20} {'grid ms':>8} {'search ms':>20} {'total ms':>20} "
            f"{'plan ms':>8} {'exp':>6} {'exp/s':>8} {'path m':>7}"
        )
        lines += [head, "-" * len(head)]
        for r in rows:
            name = Path(r["scenario"]).stem[:28]
            if "map_ms" not in r:
                lines.append(f"{name:<28} {r['status']:<10} {r.get('error', '')}")
                continue
            eps = r["expansions_per_s"]
            lines.append(
                f"{name:<28} {r['status']:<10} {_fmt(r['map_ms']):>20} {r['grid_ms']['median']:8.1f} "
                f"{_fmt(r['search_ms']):>20} {_fmt(r['total_ms']):>20} {r['plan_ms']['median']:8.1f} "
                f"{r['expansions']:>6} {(f'{eps:,.0f}' if eps else '-'):>8} {r['path_length_m']:7.2f}"
            )
        lines.append(
            "ms: median (min-max); grid = rasterize + inflate; total = map + search; "
            "plan = endpoint check + search + assembly + verification"
        )
    if cli:
        if lines:
            lines.append("")
        for c in cli:
            lines.append(
                f"{c['median_s']:6.3f} s wall median ({c['min_s']:.3f}-{c['max_s']:.3f}), "
                f"cpu {c['cpu_median_s']:.3f} s, {c['runs']} runs, exit {c['exit_code']}:  {c['command']}"
            )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hastar_cli.tools.bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("scenarios", nargs="*", type=Path, help="scenario files [default: scenarios/**/*.yaml]")
    ap.add_argument("-n", "--runs", type=int, default=10, help="timed runs per scenario (0: skip) [10]")
    ap.add_argument("--warmup", type=int, default=1, help="untimed runs before timing [1]")
    ap.add_argument("--json", action="store_true", help="print JSON instead of the table")
    ap.add_argument("--cli", action="store_true", help="also time hastar --help and hastar plan --no-render")
    ap.add_argument("--cli-runs", type=int, default=5, help="subprocess runs per CLI command [5]")
    args = ap.parse_args(argv)
    if args.runs < 0 or args.warmup < 0 or args.cli_runs < 1:
        ap.error("-n and --warmup must be >= 0, --cli-runs >= 1")
    paths = args.scenarios or default_scenarios()
    if not paths:
        ap.error("no scenario files given and none found under scenarios/")
    from hastar_cli.native.kernels import backend_warning

    if (note := backend_warning()) is not None:
        print(note, file=sys.stderr)
    rows = [bench_scenario(p, args.runs, args.warmup) for p in paths] if args.runs else []
    cli = bench_cli(paths[0], args.cli_runs) if args.cli else None
    env = environment()
    if args.json:
        print(json.dumps({**env, "scenarios": rows, "cli": cli}, indent=2))
    else:
        print(format_table(rows, cli, env))
    return 0 if all(r["status"] != "invalid" for r in rows) else 2


if __name__ == "__main__":
    sys.exit(main())
