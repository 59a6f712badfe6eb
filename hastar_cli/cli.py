"""The ``hastar`` command line: thin Typer commands over the library.

Each command parses its options, calls the library, prints, and exits.
Exit codes (one table, :data:`EXIT`): 0 success; 1 no path / verification
failed; 2 invalid input or unwritable output; 130 interrupted.
Heavy modules (numpy, shapely, matplotlib) are imported inside commands so
``hastar --help`` stays fast.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Optional

import typer

from .errors import HastarError

EXIT = {"success": 0, "no_path": 1, "verification_failed": 1, "invalid": 2, "interrupted": 130}

app = typer.Typer(
    name="hastar",
    help="Collision-free automated parking maneuvers with the modified Hybrid A* of Cao et al.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _fail(exc: HastarError) -> None:
    typer.echo(str(exc), err=True)
    raise typer.Exit(exc.exit_code)


def default_out_dir(name: str) -> Path:
    return Path("outputs") / name


@app.command()
def plan(
    scenario: Path = typer.Argument(..., help="Scenario YAML file (see README: 'Scenario file')."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder [default: outputs/<name>/]."),
    no_render: bool = typer.Option(False, "--no-render", help="Write the path files only, no pictures."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing on success."),
) -> None:
    """Plan a reverse-parking maneuver and write path.csv, steering.csv, summary.json, branches.npz."""
    from .loader import load_scenario
    from .output import write_files
    from .planner import plan as run_plan
    from .results import plan_files, summary_line

    try:
        sc = load_scenario(scenario)
        result = run_plan(sc, source=str(scenario))
        target = out if out is not None else default_out_dir(sc.name or scenario.stem)
        write_files(target, plan_files(result))
    except HastarError as exc:
        _fail(exc)
    if not quiet or not result.success:
        typer.echo(summary_line(result))
        if not quiet:
            typer.echo(f"wrote {target}/")
    if not no_render:
        _render_after_plan(target, quiet)
    raise typer.Exit(EXIT[result.status])


def _render_after_plan(target: Path, quiet: bool) -> None:
    """Pictures of the plan (provided by :mod:`hastar_cli.render` when present)."""
    return None


@app.command()
def verify(
    scenario: Path = typer.Argument(..., help="Scenario YAML file the path is meant for."),
    path_csv: Path = typer.Argument(..., help="CSV with columns t,x,y,psi,v,delta (any planner's)."),
) -> None:
    """Check a path exactly against the scenario's polygons: collision, kinematics, start, goal."""
    from .loader import load_scenario
    from .model import Vehicle
    from .output import PATH_HEADER, read_csv_table
    from .planner import directions_of
    from .verify import verify_path
    from .errors import ScenarioError

    try:
        sc = load_scenario(scenario)
        try:
            path = read_csv_table(path_csv, PATH_HEADER)
        except FileNotFoundError:
            raise ScenarioError(str(path_csv), "", "no such file") from None
        except IsADirectoryError:
            raise ScenarioError(str(path_csv), "", "is a directory, not a CSV file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise ScenarioError(str(path_csv), "", f"cannot read: {exc}") from None
        except ValueError as exc:
            raise ScenarioError(str(path_csv), "", str(exc)) from None
    except HastarError as exc:
        _fail(exc)
    spec = sc.planner
    vehicle = Vehicle.from_spec(sc.vehicle, spec.max_steer)
    rep = verify_path(
        path, vehicle, sc.map.polygons(), tuple(sc.map.bounds), sc.start.as_array(), sc.goal.as_array(),
        (spec.goal_tolerance.position, spec.goal_tolerance.heading), directions_of(spec),
    )
    for c in rep.checks:
        typer.echo(f"{'PASS' if c.passed else 'FAIL'}  {c.name:<12} {c.detail}")
    if rep.min_clearance != float("inf"):
        typer.echo(
            f"min clearance {rep.min_clearance:.4f} m at t = {rep.min_clearance_t:.2f} s "
            f"(rear axle at {rep.min_clearance_xy[0]:.3f}, {rep.min_clearance_xy[1]:.3f})"
        )
    typer.echo("verified" if rep.passed else "NOT verified")
    raise typer.Exit(0 if rep.passed else 1)


@app.command("import-tpcap")
def import_tpcap(
    case: Path = typer.Argument(..., help="A TPCAP case file (CaseN.csv: start, goal, polygons as one number list)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Scenario YAML to write [default: print it]."),
    margin: float = typer.Option(5.0, "--margin", help="Metres added around start, goal and obstacles."),
    resolution: float = typer.Option(0.05, "--resolution", help="Occupancy grid resolution, metres."),
) -> None:
    """Convert a TPCAP benchmark case to a scenario file (benchmark vehicle, forward+reverse footprint search)."""
    from .loader import read_text, scenario_from_data
    from .output import atomic_write, prepare_out_dir
    from .tpcap import parse_tpcap, scenario_yaml, tpcap_scenario

    try:
        case_obj = parse_tpcap(read_text(case, "TPCAP case file"), str(case))
        name = "tpcap_" + "".join(ch if ch.isalnum() else "_" for ch in case.stem.lower())
        doc = tpcap_scenario(case_obj, name, margin=margin, resolution=resolution)
        scenario_from_data(doc, str(case))  # the result must load: validate before writing
        text = scenario_yaml(doc, case.name, case_obj.notes)
        if out is None:
            typer.echo(text, nl=False)
            raise typer.Exit(0)
        prepare_out_dir(out.parent if str(out.parent) else Path("."))
        atomic_write(out, text)
    except HastarError as exc:
        _fail(exc)
    typer.echo(f"wrote {out} ({len(doc['map']['obstacles'])} obstacles"
               + (f"; {len(case_obj.notes)} repair note(s) in the file" if case_obj.notes else "") + ")")


def main() -> None:
    """Console-script entry point: maps interrupts and unexpected errors to clean exits."""
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(EXIT["interrupted"])
    except HastarError as exc:
        typer.echo(str(exc), err=True)
        sys.exit(exc.exit_code)
    except Exception as exc:  # a bug: say so in one line, keep the traceback for debugging on request
        if os.environ.get("HASTAR_DEBUG"):
            raise
        typer.echo(f"hastar: internal error: {type(exc).__name__}: {exc} (set HASTAR_DEBUG=1 for details)", err=True)
        sys.exit(3)


if __name__ == "__main__":
    main()
