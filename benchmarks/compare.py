"""hastar and OMPL's RRTConnect side by side on a list of scenarios (issue 13's yardstick).

    python benchmarks/compare.py [SCENARIO ...] [--stress] [--tpcap [CASES]] [--seeds 1,2,3]
                                 [--ompl-time-limit 10] [--no-ompl] [--runs 1] [--json]

Scenarios: the files given, plus ``--stress`` (``scenarios/stress/*.yaml``, made by
``benchmarks/make_stress.py``) and ``--tpcap`` (TPCAP cases, default 1-20, imported into a temporary
folder with plain ``hastar import-tpcap CaseN.csv -o caseN.yaml`` -- no ``--tight`` -- from
``$HASTAR_TPCAP_DIR`` or ``../shared/benchmarks/tpcap``). With none of these: the stress set.

For each scenario, one after the other in this one process (so both see the same machine load):

* hastar, in-process: ``hastar_cli.load_scenario`` then ``hastar_cli.plan`` (``--runs`` times,
  median; the first scenario is also planned once untimed so imports and lazy set-up are not
  counted).  ``plan s`` = ``result.planning_time_s`` (map build + search, what ``summary.json``
  reports); ``cpu s`` = ``time.process_time()`` around the whole ``plan()`` call (endpoint checks,
  map, search, path assembly, exact verification). ``verified`` = the exact verification hastar runs
  on its own result.
* OMPL: ``benchmarks/ompl_runner.py`` in a subprocess per seed (OMPL's seed is per process);
  RRTConnect in the Reeds-Shepp space, exact rectangle check, first solution; ``cpu s`` =
  ``time.process_time()`` around ``solve()``, median over the seeds (a seed that does not solve
  counts with the CPU it spent until the time limit, and ``solved`` says k/n); length = median over
  the solved seeds; ``verified`` = k/n solutions whose dense exact check passed.

``x`` = OMPL cpu / hastar plan s (> 1: hastar faster). The summary gives the medians over the set
and the ratio of the medians. No timing is asserted anywhere: this is a measuring tool.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from hastar_entry import hastar_command  # noqa: E402

REPO = HERE.parent


def tpcap_dir() -> Path:
    env = os.environ.get("HASTAR_TPCAP_DIR")
    if env:
        return Path(env)
    for base in (REPO.parent / "shared" / "benchmarks" / "tpcap", Path("/work/shared/benchmarks/tpcap")):
        if base.is_dir():
            return base
    raise SystemExit("TPCAP cases not found: set HASTAR_TPCAP_DIR to the folder holding Case1.csv ...")


def parse_cases(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        elif part:
            out.append(int(part))
    return out


def import_tpcap(cases: list[int], folder: Path) -> list[Path]:
    """Plain ``hastar import-tpcap CaseN.csv -o folder/tpcap_caseN.yaml`` for each case."""
    src = tpcap_dir()
    out = []
    for n in cases:
        dst = folder / f"tpcap_case{n}.yaml"
        r = subprocess.run(
            hastar_command("import-tpcap", str(src / f"Case{n}.csv"), "-o", str(dst)), capture_output=True, text=True
        )
        if r.returncode != 0:
            raise SystemExit(f"import-tpcap Case{n}.csv failed: {r.stderr.strip()}")
        out.append(dst)
    return out


def hastar_version() -> str:
    """`hastar --version` (names the backend: compiled or interpreted core)."""
    r = subprocess.run(hastar_command("--version"), capture_output=True, text=True)
    return (r.stdout or r.stderr).strip().splitlines()[0] if (r.stdout or r.stderr).strip() else "?"


def load_avg() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "?"


# ----------------------------------------------------------------------------- hastar


def run_hastar(path: Path, runs: int) -> dict:
    import hastar_cli
    from hastar_cli.errors import HastarError

    row: dict = {}
    try:
        sc = hastar_cli.load_scenario(path)
    except HastarError as exc:
        return {"status": "invalid", "error": str(exc)}
    plans, cpus, maps, searches, result = [], [], [], [], None
    for _ in range(max(1, runs)):
        c0 = time.process_time()
        try:
            result = hastar_cli.plan(sc)
        except HastarError as exc:
            return {"status": "invalid", "error": str(exc)}
        cpus.append(time.process_time() - c0)
        plans.append(result.planning_time_s)
        maps.append(result.map_time_s)
        searches.append(result.search_time_s)
    ver = result.verification
    row.update(
        status=result.status,
        verified=None if ver is None else bool(ver.passed),
        plan_s=statistics.median(plans),
        cpu_s=statistics.median(cpus),
        map_s=statistics.median(maps),
        search_s=statistics.median(searches),
        expansions=int(result.expansions),
        expansions_per_s=(result.expansions / statistics.median(searches)) if statistics.median(searches) > 0 else None,
        path_length_m=float(result.path_length_m) if result.success else None,
        gear_changes=int(result.gear_changes) if result.success else None,
        min_clearance_m=(float(ver.min_clearance) if ver is not None and result.success else None),
        stages=_jsonable(_stages(result)),
    )
    return row


def _stages(result):
    """The retry stages issue 13 asks the planner to report (attribute or ``extra``), if any."""
    st = getattr(result, "stages", None)
    if st is None and isinstance(getattr(result, "extra", None), dict):
        st = result.extra.get("stages")
    return st


def _jsonable(v):
    import dataclasses

    if v is None or isinstance(v, (bool, int, float, str)):
        return v
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return _jsonable(dataclasses.asdict(v))
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if hasattr(v, "item"):  # numpy scalar
        return v.item()
    return str(v)


# ----------------------------------------------------------------------------- OMPL


def ompl_available() -> bool:
    try:
        import ompl  # noqa: F401
    except ImportError:
        return False
    return True


def run_ompl(path: Path, seeds: list[int], time_limit: float) -> dict:
    runs = []
    for seed in seeds:
        cmd = [
            sys.executable,
            str(HERE / "ompl_runner.py"),
            str(path),
            "--seed",
            str(seed),
            "--time-limit",
            str(time_limit),
            "--json",
        ]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            return {"error": (r.stderr.strip().splitlines() or ["ompl_runner failed"])[-1]}
        runs.append(json.loads(r.stdout.strip().splitlines()[-1]))
    solved = [r for r in runs if r["solved"]]
    return {
        "seeds": seeds,
        "solved": len(solved),
        "verified": sum(1 for r in solved if r["verified"]),
        "cpu_s": statistics.median(r["cpu_s"] for r in runs),
        "path_length_m": statistics.median(r["path_length_m"] for r in solved) if solved else None,
        "cusps": statistics.median(r["cusps"] for r in solved) if solved else None,
        "validity_checks": statistics.median(r["validity_checks"] for r in runs),
        "runs": runs,
    }


# ----------------------------------------------------------------------------- table


def _f(v, fmt: str) -> str:
    return "-" if v is None else format(v, fmt)


def table(rows: list[dict], with_ompl: bool) -> str:
    head = ["scenario", "hastar", "verified", "plan s", "cpu s", "expansions", "exp/s", "length m"]
    if with_ompl:
        head += ["OMPL solved", "verified", "cpu s", "length m", "checks", "x"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        h, o = r["hastar"], r.get("ompl") or {}
        cells = [
            r["name"],
            h.get("status", "?"),
            _f(h.get("verified"), ""),
            _f(h.get("plan_s"), ".3f"),
            _f(h.get("cpu_s"), ".3f"),
            _f(h.get("expansions"), "d"),
            _f(h.get("expansions_per_s"), ".0f"),
            _f(h.get("path_length_m"), ".2f"),
        ]
        if with_ompl:
            if "error" in o:
                cells += ["error: " + o["error"], "", "", "", "", ""]
            else:
                n = len(o["seeds"])
                ratio = o["cpu_s"] / h["plan_s"] if h.get("plan_s") else None
                cells += [
                    f"{o['solved']}/{n}",
                    f"{o['verified']}/{o['solved']}",
                    _f(o["cpu_s"], ".3f"),
                    _f(o["path_length_m"], ".2f"),
                    _f(int(o["validity_checks"]), "d"),
                    _f(ratio, ".2f"),
                ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def summarize(rows: list[dict], with_ompl: bool) -> dict:
    hs = [r["hastar"] for r in rows if "plan_s" in r["hastar"]]
    s: dict = {
        "scenarios": len(rows),
        "hastar_solved": sum(1 for h in hs if h["status"] == "success"),
        "hastar_verified": sum(1 for h in hs if h["verified"]),
        "hastar_plan_s_median": statistics.median(h["plan_s"] for h in hs) if hs else None,
        "hastar_plan_s_max": max(h["plan_s"] for h in hs) if hs else None,
        "hastar_cpu_s_median": statistics.median(h["cpu_s"] for h in hs) if hs else None,
    }
    lengths = [h["path_length_m"] for h in hs if h["path_length_m"] is not None]
    s["hastar_length_m_median"] = statistics.median(lengths) if lengths else None
    if with_ompl:
        os_ = [r for r in rows if r.get("ompl") and "cpu_s" in r["ompl"]]
        s["ompl_solved_all_seeds"] = sum(1 for r in os_ if r["ompl"]["solved"] == len(r["ompl"]["seeds"]))
        s["ompl_solved_any_seed"] = sum(1 for r in os_ if r["ompl"]["solved"] > 0)
        s["ompl_cpu_s_median"] = statistics.median(r["ompl"]["cpu_s"] for r in os_) if os_ else None
        ol = [r["ompl"]["path_length_m"] for r in os_ if r["ompl"]["path_length_m"] is not None]
        s["ompl_length_m_median"] = statistics.median(ol) if ol else None
        if s["ompl_cpu_s_median"] and s["hastar_plan_s_median"]:
            s["speedup_ratio_of_medians"] = s["ompl_cpu_s_median"] / s["hastar_plan_s_median"]
        if s["ompl_cpu_s_median"] and s["hastar_cpu_s_median"]:
            s["speedup_cpu_ratio_of_medians"] = s["ompl_cpu_s_median"] / s["hastar_cpu_s_median"]
        ratios = [r["ompl"]["cpu_s"] / r["hastar"]["plan_s"] for r in os_ if r["hastar"].get("plan_s")]
        s["speedup_median_of_ratios"] = statistics.median(ratios) if ratios else None
        both = [
            (r["hastar"]["path_length_m"], r["ompl"]["path_length_m"])
            for r in os_
            if r["hastar"].get("path_length_m") and r["ompl"]["path_length_m"]
        ]
        s["length_ratio_median_ompl_over_hastar"] = statistics.median(o / h for h, o in both) if both else None
    return s


def summary_text(s: dict, with_ompl: bool) -> str:
    out = [
        f"hastar: {s['hastar_solved']}/{s['scenarios']} solved, {s['hastar_verified']} verified; "
        f"plan median {_f(s['hastar_plan_s_median'], '.3f')} s, max {_f(s['hastar_plan_s_max'], '.3f')} s; "
        f"cpu median {_f(s['hastar_cpu_s_median'], '.3f')} s; length median {_f(s['hastar_length_m_median'], '.2f')} m"
    ]
    if with_ompl:
        out.append(
            f"OMPL RRTConnect: solved by every seed on {s['ompl_solved_all_seeds']}/{s['scenarios']}, by some seed on "
            f"{s['ompl_solved_any_seed']}; cpu median {_f(s['ompl_cpu_s_median'], '.3f')} s; "
            f"length median {_f(s['ompl_length_m_median'], '.2f')} m"
        )
        out.append(
            f"OMPL cpu / hastar plan: ratio of medians {_f(s.get('speedup_ratio_of_medians'), '.2f')}, "
            f"median of per-lot ratios {_f(s.get('speedup_median_of_ratios'), '.2f')} (> 1: hastar faster); "
            f"OMPL cpu / hastar cpu (whole plan()): ratio of medians {_f(s.get('speedup_cpu_ratio_of_medians'), '.2f')}; "
            f"path length OMPL / hastar median {_f(s.get('length_ratio_median_ompl_over_hastar'), '.2f')}"
        )
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenarios", nargs="*", type=Path)
    ap.add_argument("--stress", action="store_true", help="add scenarios/stress/*.yaml")
    ap.add_argument(
        "--tpcap",
        nargs="?",
        const="1-20",
        default=None,
        metavar="CASES",
        help="add TPCAP cases (default 1-20), imported with plain `hastar import-tpcap`",
    )
    ap.add_argument("--seeds", default="1,2,3", help="OMPL seeds, comma-separated (one subprocess each)")
    ap.add_argument("--ompl-time-limit", type=float, default=10.0, help="CPU seconds per OMPL solve")
    ap.add_argument("--no-ompl", action="store_true", help="hastar only")
    ap.add_argument("--runs", type=int, default=1, help="hastar plans per scenario (median)")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    ap.add_argument("--save", type=Path, default=None, help="also write the JSON object to this file")
    ap.add_argument(
        "--from-json",
        type=Path,
        default=None,
        metavar="FILE",
        help="print the table and summaries of a --save'd run (runs nothing)",
    )
    a = ap.parse_args(argv)
    if a.from_json:
        print(report(json.loads(a.from_json.read_text())))
        return 0

    with_ompl = not a.no_ompl and ompl_available()
    note = None if with_ompl or a.no_ompl else "ompl is not installed (pip install -e '.[bench]'): hastar only"
    seeds = [int(s) for s in a.seeds.split(",") if s]
    with tempfile.TemporaryDirectory(prefix="hastar-compare-") as tmp:
        paths = list(a.scenarios)
        if a.stress:
            paths += sorted((REPO / "scenarios" / "stress").glob("*.yaml"))
        if a.tpcap:
            paths += import_tpcap(parse_cases(a.tpcap), Path(tmp))
        if not paths:
            paths = sorted((REPO / "scenarios" / "stress").glob("*.yaml"))
        import hastar_cli

        load0 = load_avg()
        # warm-up: imports and lazy set-up (compiled kernels, pydantic) are not part of any row
        try:
            hastar_cli.plan(hastar_cli.load_scenario(paths[0]))
        except Exception:
            pass
        rows = []
        for p in paths:
            row = {"name": p.stem, "scenario": str(p), "hastar": run_hastar(p, a.runs)}
            row["group"] = group_of(row)
            if with_ompl:
                row["ompl"] = run_ompl(p, seeds, a.ompl_time_limit)
            rows.append(row)
            if not a.json:
                print(f"  done {p.stem}", file=sys.stderr, flush=True)
        load1 = load_avg()
    meta = {
        "load_before": load0,
        "load_after": load1,
        "python": platform.python_version(),
        "hastar": hastar_version(),
        "ompl": with_ompl,
        "seeds": seeds if with_ompl else [],
        "ompl_time_limit_s": a.ompl_time_limit,
        "hastar_runs": a.runs,
        "cpus": os.cpu_count(),
    }
    if note:
        meta["note"] = note
    doc = {
        "meta": meta,
        "rows": rows,
        "summary": summarize(rows, with_ompl),
        "groups": {g: summarize(rs, with_ompl) for g, rs in groups(rows).items()},
    }
    if a.save:
        a.save.write_text(json.dumps(doc, indent=1) + "\n")
    if a.json:
        print(json.dumps(doc, indent=1))
    else:
        print(report(doc))
    return 0


def group_of(row: dict) -> str:
    """stress (scenarios/stress/), tpcap (imported TPCAP cases) or other."""
    p = Path(row["scenario"])
    if p.parent.name == "stress":
        return "stress"
    if p.stem.startswith("tpcap_case") and p.parent.name.startswith("hastar-compare-"):
        return "tpcap"
    return "other"


def groups(rows: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for r in rows:
        out.setdefault(r.get("group") or group_of(r), []).append(r)
    return out


def report(doc: dict) -> str:
    meta, rows = doc["meta"], doc["rows"]
    with_ompl = bool(meta["ompl"])
    out = [meta["note"]] if meta.get("note") else []
    out.append(f"{meta['hastar']}; OMPL RRTConnect (ompl_runner.py)" if with_ompl else meta["hastar"])
    out.append(
        f"load average {meta['load_before']} before, {meta['load_after']} after; {meta['cpus']} CPUs; "
        f"python {meta['python']}; OMPL seeds {meta['seeds']}, time limit {meta['ompl_time_limit_s']:g} s CPU"
    )
    out += [table(rows, with_ompl), ""]
    gs = groups(rows)
    if len(gs) > 1:
        for g, rs in gs.items():
            out += [f"{g} ({len(rs)}):", summary_text(summarize(rs, with_ompl), with_ompl), ""]
        out.append(f"all ({len(rows)}):")
    out.append(summary_text(summarize(rows, with_ompl), with_ompl))
    return "\n".join(out)


if __name__ == "__main__":
    sys.exit(main())
