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
from typing import Any

import typer

from hastar_cli.errors import HastarError
from hastar_cli.scenario import templates

EXIT = {"success": 0, "no_path": 1, "verification_failed": 1, "invalid": 2, "interrupted": 130}

app = typer.Typer(
    name="hastar",
    help="Collision-free automated parking maneuvers with the modified Hybrid A* of Cao et al.",
    no_args_is_help=True,
    add_completion=True,
    pretty_exceptions_enable=False,
    # Plain (click) help: formatting it with rich imports rich's markdown/console stack, which alone costs more
    # than the 0.3 s budget for `hastar --help` leaves (README "Performance").
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        from hastar_cli import __version__
        from hastar_cli.native.kernels import backend_name

        typer.echo(f"hastar {__version__} ({backend_name()})")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and the backend, then exit."
    ),
) -> None:
    """Collision-free automated parking maneuvers with the modified Hybrid A* of Cao et al."""


def _fail(exc: HastarError) -> None:
    typer.echo(str(exc), err=True)
    raise typer.Exit(exc.exit_code)


def _warn_repairs(sc, scenario: Path) -> None:
    """One stderr line per :meth:`Scenario.warnings` note (repaired polygons, a heading in degrees?); the exit
    code is unaffected."""
    for note in sc.warnings():
        typer.echo(f"warning: {scenario}: {note}", err=True)


def default_out_dir(name: str) -> Path:
    return Path("outputs") / name


@app.command()
def plan(
    scenario: Path = typer.Argument(..., help="Scenario YAML file (see README: 'Scenario file')."),
    out: Path | None = typer.Option(None, "--out", "-o", help="Output folder (default: outputs/<name>/)."),
    no_render: bool = typer.Option(False, "--no-render", help="Write the path files only, no pictures."),
    quiet: bool = typer.Option(
        False, "--quiet", "-q", help="Print nothing on success (warnings about the input still go to stderr)."
    ),
) -> None:
    """Plan a reverse-parking maneuver, write path.csv, steering.csv, summary.json, branches.npz, then the pictures.

    With a `trajectory:` section in the scenario also trajectory.csv (the path smoothed and timed within its
    limits).  Exit 0 success, 1 no path found (partial_path.csv is written) or a trajectory that fails its
    check, 2 invalid input or an output folder that
    cannot be written (one line naming the file and field), 130 interrupted.
    """
    from hastar_cli.io.folders import write_files
    from hastar_cli.io.plan_files import plan_files, plan_trajectory, summary_line, trajectory_line
    from hastar_cli.planning.planner import plan as run_plan
    from hastar_cli.scenario.loader import load_scenario

    try:
        sc = load_scenario(scenario)
        _warn_repairs(sc, scenario)
        result = run_plan(sc, source=str(scenario))
        target = out if out is not None else default_out_dir(sc.name or scenario.stem)
        traj = plan_trajectory(result, sc)
        write_files(target, plan_files(result, sc, traj))
    except HastarError as exc:
        _fail(exc)
    except KeyboardInterrupt:
        _interrupted("interrupted: nothing written (an output folder is left as it was)")
    traj_ok = traj is None or traj[1].passed
    if not quiet or not result.success or not traj_ok:
        typer.echo(summary_line(result))
        if traj is not None:
            typer.echo(trajectory_line(*traj))
        if not quiet:
            typer.echo(f"wrote {target}/")
    if not no_render:
        _render_after_plan(target, quiet)
    raise typer.Exit(EXIT[result.status] if traj_ok else 1)


def _interrupted(message: str) -> None:
    """Ctrl-C: one line on stderr, exit 130 (Typer alone would exit 130 silently)."""
    typer.echo(message, err=True)
    raise typer.Exit(EXIT["interrupted"])


def _render_after_plan(target: Path, quiet: bool) -> None:
    """Pictures of the plan just written; a failure leaves the plan's files as they are (exit 2)."""
    try:
        _draw(target, None, quiet)
    except HastarError as exc:
        _fail(exc)
    except KeyboardInterrupt:
        _interrupted(
            f"interrupted while drawing: the plan's files are in {target}/; `hastar render {target}` draws the pictures"
        )


def _draw(folder: Path, options, quiet: bool) -> list[str]:
    """Render a saved plan with a progress bar on stderr (GIF frames, then PNGs; none when quiet)."""
    import time

    from hastar_cli.render.figures import RenderOptions, render_folder

    options = options or RenderOptions()
    t0 = time.perf_counter()
    if quiet:
        names = render_folder(folder, options)
    else:
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

        console = Console(stderr=True)
        columns = (TextColumn("drawing pictures"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
        # Only on a terminal: piped or captured stderr gets no bar and no stray newline.
        with Progress(*columns, console=console, transient=True, disable=not console.is_terminal) as bar:
            task = bar.add_task("frames", total=None)
            names = render_folder(folder, options, lambda done, total: bar.update(task, completed=done, total=total))
        typer.echo(f"drew {', '.join(names)} in {folder}/ ({time.perf_counter() - t0:.1f} s)")
    return names


@app.command()
def render(
    folder: Path = typer.Argument(..., help="A folder written by `hastar plan` (e.g. outputs/<name>/)."),
    fps: int = typer.Option(20, "--fps", min=1, max=50, help="GIF frames per second."),
    dpi: int = typer.Option(100, "--dpi", min=10, max=600, help="Pixels per inch of every picture."),
    frames: int = typer.Option(80, "--frames", min=2, max=1000, help="GIF frames spanning the whole maneuver."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar, print nothing on success."),
) -> None:
    """Redraw maneuver.gif, map.png, primitives.png, path.png, steering.png from a saved plan.

    Exit 0 drawn, 2 a missing or corrupt input file, 130 interrupted (the old pictures are kept).
    """
    from hastar_cli.render.figures import RenderOptions

    try:
        _draw(folder, RenderOptions(fps=fps, dpi=dpi, frames=frames), quiet)
    except HastarError as exc:
        _fail(exc)
    except KeyboardInterrupt:
        _interrupted(f"interrupted: the pictures in {folder}/ are left as they were")


#: Largest path CSV ``hastar verify`` reads (a 10 km path at 0.1 s rows is about 10 MB).
MAX_CSV_BYTES = 64 * 1024 * 1024


@app.command()
def verify(
    scenario: Path = typer.Argument(..., help="Scenario YAML file the path is meant for."),
    path_csv: Path = typer.Argument(
        ..., help="CSV with columns t,x,y,psi,v,delta (any planner's), or a trajectory.csv (t,x,y,psi,v,a,delta,...)."
    ),
) -> None:
    """Check a path exactly against the scenario's polygons: collision, bounds, kinematics, start, goal.

    A trajectory CSV (header t,x,y,psi,v,a,delta,delta_rate,gear) is recognised by its header and also
    checked against the limits of the scenario's `trajectory:` section (TPCAP's when it has none), the
    failing row named.  Exit 0 when every check passes, 1 when one fails, 2 when a file is unreadable or
    invalid, 130 interrupted.
    """
    from hastar_cli.errors import ScenarioError
    from hastar_cli.io.folders import PATH_HEADER, parse_csv_table, read_input_text
    from hastar_cli.planning.planner import directions_of
    from hastar_cli.scenario.loader import load_scenario
    from hastar_cli.scenario.spec import TrajectorySpec
    from hastar_cli.trajectory import TRAJECTORY_HEADER, verify_trajectory
    from hastar_cli.verify.path import verify_path

    try:
        # A file of a plan's output folder is read only from a provably whole run (manifest hashes).
        sc = load_scenario(scenario, read_input_text(scenario, "scenario file"))
        _warn_repairs(sc, scenario)
        text = read_input_text(path_csv, "CSV file", max_bytes=MAX_CSV_BYTES)
        first = text.lstrip("\ufeff").split("\n", 1)[0]
        is_trajectory = set(TRAJECTORY_HEADER) <= {c.strip() for c in first.split(",")}
        try:
            rows = parse_csv_table(text, TRAJECTORY_HEADER if is_trajectory else PATH_HEADER)
        except ValueError as exc:
            raise ScenarioError(str(path_csv), "", str(exc)) from None
    except HastarError as exc:
        _fail(exc)
    problem = sc.to_problem()
    tol = problem.planner.goal_tolerance
    common = (
        problem.vehicle,
        list(problem.polygons),
        problem.bounds,
        problem.start.as_array(),
        problem.goal.as_array(),
        (tol.position, tol.heading),
        directions_of(problem.planner),
    )
    if is_trajectory:
        spec = sc.trajectory or TrajectorySpec()
        where = "the scenario's trajectory section" if sc.trajectory else "TPCAP's (the scenario has no trajectory:)"
        typer.echo(
            f"trajectory limits ({where}): |v| <= {spec.max_speed:g} m/s, |a| <= {spec.max_acceleration:g} m/s^2, "
            f"|steering rate| <= {spec.max_steering_rate:g} rad/s, |steering| <= {problem.vehicle.max_steer:g} rad"
            + (f", |jerk| <= {spec.max_jerk:g} m/s^3" if spec.max_jerk is not None else "")
        )
        rep = verify_trajectory(rows, *common, spec.limits())
    else:
        rep = verify_path(rows, *common)
    width = max([12] + [len(c.name) + 1 for c in rep.checks])
    for c in rep.checks:
        typer.echo(f"{'PASS' if c.passed else 'FAIL'}  {c.name:<{width}}{c.detail}")
    if rep.min_clearance != float("inf"):
        typer.echo(
            f"min clearance {rep.min_clearance:.4f} m to the {rep.min_clearance_to} at t = {rep.min_clearance_t:.2f} s "
            f"(rear axle at {rep.min_clearance_xy[0]:.3f}, {rep.min_clearance_xy[1]:.3f})"
        )
    typer.echo("verified" if rep.passed else "NOT verified: " + ", ".join(c.name for c in rep.failures()))
    raise typer.Exit(0 if rep.passed else 1)


@app.command("import-tpcap")
def import_tpcap(
    case: Path = typer.Argument(..., help="A TPCAP case file (CaseN.csv: start, goal, polygons as one number list)."),
    out: Path | None = typer.Option(None, "--out", "-o", help="Scenario YAML to write (default: print it)."),
    margin: float = typer.Option(5.0, "--margin", min=0.0, help="Metres added around start, goal and obstacles."),
    resolution: float = typer.Option(0.05, "--resolution", min=0.001, help="Occupancy grid resolution, metres."),
    tight: bool = typer.Option(False, "--tight", help="Short primitives, fine lattice: for very narrow slots."),
) -> None:
    """Convert a TPCAP benchmark case to a scenario file (benchmark vehicle, forward+reverse footprint search)."""
    from hastar_cli.io.folders import write_text_file
    from hastar_cli.scenario.loader import read_text, scenario_from_data
    from hastar_cli.scenario.tpcap import parse_tpcap, scenario_yaml, tpcap_scenario

    try:
        case_obj = parse_tpcap(read_text(case, "TPCAP case file"), str(case))
        name = "tpcap_" + "".join(ch if ch.isalnum() else "_" for ch in case.stem.lower())
        doc = tpcap_scenario(case_obj, name, margin=margin, resolution=resolution, tight=tight)
        scenario_from_data(doc, str(case))  # the result must load: validate before writing
        text = scenario_yaml(doc, case.name, case_obj.notes, tight)
        if out is None:
            typer.echo(text, nl=False)
            raise typer.Exit(0)
        write_text_file(out, text)
    except HastarError as exc:
        _fail(exc)
    typer.echo(
        f"wrote {out} ({len(doc['map']['obstacles'])} obstacles"
        + (f"; {len(case_obj.notes)} repair note(s) in the file" if case_obj.notes else "")
        + ")"
    )


@app.command()
def sweep(
    scenario: Path = typer.Argument(..., help="Scenario YAML file; its 'sweep:' section, if any, is the default."),
    x: str | None = typer.Option(None, "--x", help="START:STOP:COUNT, START:STOP (random form) or a number, metres."),
    y: str | None = typer.Option(None, "--y", help="Same for y, metres; omitted: the scenario's start (or sweep: y)."),
    psi: str | None = typer.Option(None, "--psi", help="Same for the heading, radians."),
    samples: int | None = typer.Option(None, "--samples", help="Random form: this many poses, uniform in the ranges."),
    seed: int | None = typer.Option(None, "--seed", help="Random form: generator seed (default 0)."),
    workers: int | None = typer.Option(None, "--workers", "-j", help="Local processes (default: all cores)."),
    scheduler: str | None = typer.Option(None, "--scheduler", help="Dask scheduler (tcp://HOST:PORT) to run on."),
    out: Path | None = typer.Option(None, "--out", "-o", help="Output folder (default: outputs/<name>_sweep/)."),
    resume: bool = typer.Option(False, "--resume", help="Continue the sweep.csv in the folder: skip finished poses."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Discard an existing sweep.csv in the folder."),
    limit: int | None = typer.Option(None, "--limit", help="Plan at most this many new poses, then stop."),
    save_paths: bool = typer.Option(False, "--save-paths", help="Also write each success's path to paths/."),
    no_render: bool = typer.Option(False, "--no-render", help="Skip sweep.png."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar and no table."),
) -> None:
    """Plan from many start poses (a grid or seeded random) and report where the planner succeeds.

    Exit 0 when the sweep finished (success, no_path and invalid_start are all results), 1 when a pose ended
    in error (an exception, its message in sweep.csv), 2 invalid input or an output folder
    already holding another sweep, 130 interrupted (finished poses are kept; rerun with --resume).
    """
    from hastar_cli.scenario.loader import load_scenario
    from hastar_cli.sweep.runner import CSV_NAME, resolve_definition, run_sweep, summarise, summary_lines, write_summary

    progress = _SweepProgress(quiet)
    target = out
    try:
        sc = load_scenario(scenario)
        _warn_repairs(sc, scenario)
        definition = resolve_definition(sc, x=x, y=y, psi=psi, samples=samples, seed=seed)
        target = out if out is not None else default_out_dir(f"{sc.name}_sweep")
        with progress:
            run = run_sweep(
                sc,
                definition,
                target,
                workers=workers if workers is not None else (os.cpu_count() or 1),
                scheduler=scheduler,
                resume=resume,
                overwrite=overwrite,
                limit=limit,
                save_paths=save_paths,
                source=str(scenario),
                on_start=progress.start,
                on_result=progress.advance,
            )
        summary = summarise(run)
        write_summary(run, summary)
    except HastarError as exc:
        _fail(exc)
    except KeyboardInterrupt:
        if target is not None and (target / CSV_NAME).is_file():
            _interrupted(f"interrupted: every finished pose is in {target / CSV_NAME}; rerun with --resume")
        _interrupted("interrupted")
    if not no_render:
        from hastar_cli.render.sweep_plot import render_sweep

        render_sweep(sc, run.rows, run.out_dir / "sweep.png")
    if not quiet:
        for line in summary_lines(summary):
            typer.echo(line)
        if run.repaired:
            typer.echo("note: cut off a partial last line of sweep.csv (that pose was planned again)")
        if run.remaining:
            typer.echo(f"{run.remaining} poses not planned yet: rerun with --resume")
        typer.echo(f"wrote {run.out_dir}/")
    raise typer.Exit(1 if summary["counts"]["error"] else 0)


class _SweepProgress:
    """A rich progress bar on stderr with ETA and the running success rate; silent when quiet."""

    def __init__(self, quiet: bool):
        self.quiet = quiet
        self.bar: Any = None
        self.ok = self.n = 0

    def __enter__(self):
        if not self.quiet:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self.bar = Progress(
                TextColumn("sweep"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("{task.fields[rate]}"),
                TimeElapsedColumn(),
                TextColumn("ETA"),
                TimeRemainingColumn(),
                console=Console(stderr=True),
            )
            self.bar.__enter__()
        return self

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.__exit__(*exc)
        return False

    def start(self, total: int, done: int, todo: int) -> None:
        if self.bar is not None:
            self.task = self.bar.add_task("sweep", total=done + todo, completed=done, rate="")

    def advance(self, res) -> None:
        self.n += 1
        self.ok += res.status == "success"
        if self.bar is not None:
            self.bar.update(self.task, advance=1, rate=f"success {100 * self.ok / self.n:.0f}% of {self.n}")


@app.command()
def validate(
    scenario: Path = typer.Argument(..., help="Scenario YAML file."),
) -> None:
    """Check a scenario as `plan` does before searching, and describe the lot (exit 0 valid, 2 invalid)."""
    from hastar_cli.cli.lotinfo import lot_info
    from hastar_cli.planning.planner import build_world, check_endpoints
    from hastar_cli.scenario.loader import load_scenario

    try:
        sc = load_scenario(scenario)
        _warn_repairs(sc, scenario)
        world = build_world(sc)
        check_endpoints(world, str(scenario))
    except HastarError as exc:
        _fail(exc)
    typer.echo(f"{scenario}: valid")
    for line in lot_info(world, sc).lines():
        typer.echo(f"  {line}")


@app.command()
def schema() -> None:
    """Print the scenario file's JSON Schema (for editors; see README 'Writing scenarios')."""
    import json

    from hastar_cli.scenario.json_schema import scenario_json_schema

    typer.echo(json.dumps(scenario_json_schema(), indent=2))


new_app = typer.Typer(
    name="new",
    help="Write a commented scenario template for a common lot to stdout (or -o FILE).",
    no_args_is_help=True,
    context_settings={"help_option_names": ["-h", "--help"]},
)
app.add_typer(new_app)


def _emit_template(kind: str, out: Path | None, options: dict) -> None:
    """Generate, write (stdout or atomically to ``out``), then warn on stderr if it does not validate."""
    from hastar_cli.io.folders import write_text_file
    from hastar_cli.planning.planner import build_world, check_endpoints
    from hastar_cli.scenario.loader import parse_scenario

    try:
        text = templates.generate(kind, **options)
        if out is not None:
            write_text_file(out, text)
    except HastarError as exc:
        _fail(exc)
    if out is None:
        typer.echo(text, nl=False)
    label = str(out) if out is not None else f"hastar new {kind}"
    try:
        check_endpoints(build_world(parse_scenario(text, label)), label)
    except HastarError as exc:
        typer.echo(f"warning: the template does not validate: {exc}", err=True)


def _template_command(kind: str):
    """A `hastar new KIND` command whose options are the fields of the template's options class.

    Defaults, help texts and limits live in :mod:`hastar_cli.scenario.templates`; this only
    turns each field into a Typer option.
    """
    import inspect
    import typing

    hints = typing.get_type_hints(templates.LOTS[kind])
    params = [
        inspect.Parameter(
            "out",
            inspect.Parameter.KEYWORD_ONLY,
            annotation=Path | None,
            default=typer.Option(None, "--out", "-o", help="Write to this file (atomically) instead of stdout."),
        )
    ]
    for f in templates.option_fields(kind):
        meta = f.metadata
        decl = meta["flag"] or f"--{f.name.replace('_', '-')}"
        limits = {k: meta[k] for k in ("min", "max") if meta[k] is not None}
        params.append(
            inspect.Parameter(
                f.name,
                inspect.Parameter.KEYWORD_ONLY,
                annotation=hints[f.name],
                default=typer.Option(f.default, decl, help=meta["help"], **limits),
            )
        )

    def command(**kwargs) -> None:
        out = kwargs.pop("out")
        _emit_template(kind, out, kwargs)

    command.__signature__ = inspect.Signature(params)  # type: ignore[attr-defined]
    command.__annotations__ = {p.name: p.annotation for p in params}
    command.__doc__ = (templates.LOTS[kind].__doc__ or "").strip()
    command.__name__ = kind
    return command


for _kind in templates.LOTS:
    new_app.command(_kind)(_template_command(_kind))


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
