"""The ``hastar`` command line: thin Typer commands over the library.

Each command parses its options, calls the library, prints, and exits.
Exit codes (one table, :data:`EXIT`): 0 success; 1 no path / verification
failed; 2 invalid input or unwritable output; 3 internal error; 130 interrupted.
Every command's --help ends with the exit codes it can give.
Heavy modules (numpy, shapely, matplotlib) are imported inside commands so
``hastar --help`` stays fast, and Typer turns only the command that runs into a click command
(:class:`_Commands`): ``hastar plan`` builds neither the other commands nor the ``hastar new`` templates.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Iterator, MutableMapping
from pathlib import Path
from typing import Any

import typer
import typer.main

from hastar_cli.errors import HastarError, OutputError

# hastar's scenario models are its own: pydantic's plugin look-up (a scan of every installed distribution's
# entry points when the first model is built) serves nothing here; 1 % of `hastar plan`'s start on this
# machine (callgrind: 18 M of 1,725 M instructions), more where many packages are installed.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")

EXIT = {"success": 0, "no_path": 1, "verification_failed": 1, "invalid": 2, "internal": 3, "interrupted": 130}

#: The exit-code lines every command's --help ends with (``\b``: click keeps the lines as written).
_EXIT_INVALID = "2  invalid input (one line naming the file and field)"
_EXIT_INTERNAL = "3  internal error (a bug: one line; HASTAR_DEBUG=1 shows the traceback)"
_EXIT_INTERRUPTED = "130  interrupted (Ctrl-C)"


def _exit_codes(*lines: str) -> str:
    """The "Exit codes:" block: one entry per code (``"N  meaning"``), wrapped under its meaning."""
    import textwrap

    out = ["\b", "Exit codes:"]
    for line in (*lines, _EXIT_INTERNAL, _EXIT_INTERRUPTED):
        code, _, meaning = line.partition("  ")
        out += textwrap.wrap(meaning, 74, initial_indent=f"  {code:<5}", subsequent_indent=" " * 7)
    return "\n".join(out)


class _Command(typer.core.TyperCommand):
    """Usage lines as ``hastar plan [OPTIONS] SCENARIO`` (Typer 0.29 writes ``{scenario}``, which reads like a
    list of choices)."""

    def parse_args(self, ctx, args: list[str]) -> list[str]:
        """An empty ``-o``/``--out`` (an unset shell variable) is an error, not the current folder (Path("") is
        "."): say so before any file is touched."""
        for k, a in enumerate(args):
            if a == "--":
                break
            value = args[k + 1] if a in ("-o", "--out") and k + 1 < len(args) else None
            if a.startswith("--out="):
                value = a[len("--out=") :]
            if value is not None and not value.strip():
                raise OutputError(
                    f"{a.split('=')[0]}: an empty name ({value!r}), not a folder: give one, e.g. -o outputs/run "
                    "(-o . is the current folder)"
                )
        return super().parse_args(ctx, args)

    def collect_usage_pieces(self, ctx) -> list[str]:
        pieces = [self.options_metavar] if self.options_metavar else []
        for param in self.get_params(ctx):
            if param.param_type_name == "argument":
                name = (param.metavar or param.name or "").upper()
                pieces.append(name if param.required else f"[{name}]")
        return pieces


class _Group(typer.core.TyperGroup):
    """Commands listed in the order they are defined, with their short help never cut."""

    def list_commands(self, ctx) -> list[str]:
        return list(self.commands)  # the names only: building every command is for --help

    def format_commands(self, ctx, formatter) -> None:
        rows = []
        for name in self.list_commands(ctx):
            cmd = self.get_command(ctx, name)
            if cmd is not None and not cmd.hidden:
                rows.append((name, cmd.short_help or ""))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


#: The top-level commands in the order they are defined: name -> how Typer builds its click command.
_COMMANDS: dict[str, Callable[[], Any]] = {}


class _Commands(MutableMapping):
    """A group's commands, each built by Typer the first time it is looked up (``hastar plan`` builds one of
    ten; ``--help`` and shell completion build them all).  Iteration gives the names, in definition order."""

    def __init__(self, builders: dict[str, Callable[[], Any]]):
        self._builders: dict[str, Callable[[], Any] | None] = dict(builders)  # None: added already built
        self._built: dict[str, Any] = {}

    def __getitem__(self, name: str):
        if name not in self._built:
            build = self._builders[name]  # KeyError for an unknown name, as from a dict
            assert build is not None
            self._built[name] = build()
        return self._built[name]

    def __setitem__(self, name: str, cmd) -> None:
        self._builders.setdefault(name, None)
        self._built[name] = cmd

    def __delitem__(self, name: str) -> None:
        del self._builders[name]
        self._built.pop(name, None)

    def __iter__(self) -> Iterator[str]:
        return iter(self._builders)

    def __len__(self) -> int:
        return len(self._builders)

    def __contains__(self, name: object) -> bool:
        return name in self._builders  # without building it


class _Root(_Group):
    """The ``hastar`` group: its commands are :data:`_COMMANDS`, built on first use."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        built, self.commands = self.commands, _Commands(_COMMANDS)
        self.commands.update(built)  # none: every command is registered in _COMMANDS


app = typer.Typer(
    name="hastar",
    cls=_Root,
    help="Collision-free automated parking maneuvers with the modified Hybrid A* of Cao et al.",
    epilog="Run `hastar COMMAND --help` for a command's options and exit codes; `hastar examples` lists the "
    "bundled scenarios.",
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


def _command(name: str | None = None, *, short: str, codes: tuple[str, ...], on=None):
    """``@app.command`` (or ``on.command``) with the usage fix, an explicit one-line summary for the command
    list, and the function's docstring followed by its exit codes as the help.  A top-level command is
    registered on a Typer app of its own, turned into a click command only when the group looks it up."""

    def register(func):
        import inspect

        help_text = inspect.cleandoc(func.__doc__ or "") + "\n\n" + _exit_codes(*codes)
        if on is not None:
            return on.command(name, cls=_Command, short_help=short, help=help_text)(func)
        one = _typer_app()
        one.command(name, cls=_Command, short_help=short, help=help_text)(func)
        _COMMANDS[name or func.__name__.lower().replace("_", "-")] = lambda: typer.main.get_command(one)
        return func

    return register


def _typer_app(**kwargs) -> typer.Typer:
    """A Typer app with the root's settings, built into a command or group of ``hastar`` on first use."""
    return typer.Typer(add_completion=False, pretty_exceptions_enable=False, rich_markup_mode=None, **kwargs)


def _fail(exc: HastarError, as_json: bool = False, hint: str | None = None) -> None:
    """The error's one line on stderr (and ``hint``'s line after it), then exit with its code."""
    if as_json:
        _print_json({"status": "invalid", "error": str(exc)})
    typer.echo(str(exc), err=True)
    if hint is not None and not as_json:
        typer.echo(hint, err=True)
    raise typer.Exit(exc.exit_code)


def _print_json(obj: dict) -> None:
    from hastar_cli.io.folders import json_text

    typer.echo(json_text(obj), nl=False)


def _warn_repairs(sc, scenario: Path) -> None:
    """One stderr line per :meth:`Scenario.warnings` note (repaired polygons, a heading in degrees?); the exit
    code is unaffected."""
    for note in sc.warnings():
        typer.echo(f"warning: {scenario}: {note}", err=True)


def default_out_dir(name: str) -> Path:
    return Path("outputs") / name


def _edits(start: str | None = None, goal: str | None = None, sets: list[str] | None = None):
    """The command line's edits of the scenario (see :mod:`hastar_cli.cli.overrides`); None when there are none."""
    if start is None and goal is None and not sets:
        return None  # as falsy as an empty Overrides, without importing the edit parser
    from hastar_cli.cli.overrides import Overrides

    return Overrides.parse(start, goal, sets)


def _load(scenario: Path, command: str, edits=None, text_of=None):
    """The scenario file with ``edits`` made; a file that is not a scenario gets the likely mistake named
    (:mod:`hastar_cli.cli.hints`).  ``text_of(path)``: how to read it (default: the loader's own read)."""
    from hastar_cli.scenario.loader import load_scenario

    text = text_of(scenario) if text_of is not None else None
    try:
        # the edits are made to the document as read, before it is validated: the defaults follow them as they
        # follow the file, and an edit may mend a field the file has wrong
        return load_scenario(scenario, text, edit=edits.apply if edits else None)
    except HastarError as exc:
        from hastar_cli.cli.hints import not_a_scenario  # only for a file that is not a scenario

        raise not_a_scenario(scenario, exc, command) from None


def _blamed(exc: HastarError, edits) -> HastarError:
    """``exc`` naming the --start/--goal/--set option that set the field it is about, if one did."""
    return edits.blame(exc) if edits else exc


_START = typer.Option(None, "--start", metavar="X,Y,PSI", help="Start pose instead of the file's (m, m, rad).")
_GOAL = typer.Option(None, "--goal", metavar="X,Y,PSI", help="Goal pose instead of the file's (m, m, rad).")
_SET = typer.Option(
    None,
    "--set",
    metavar="KEY=VALUE",
    help="Change one scenario field, e.g. planner.heuristic=max (repeatable; checked like the file).",
)
_JSON = typer.Option(
    False, "--json", help="Print one JSON object on stdout instead of text (same fields as the files)."
)


@_command(
    short="Plan a maneuver; write the path, its data and pictures.",
    codes=(
        "0  success (a verified path, and a trajectory within its limits when the scenario asks for one)",
        "1  no path found (partial_path.csv is written), a trajectory that fails its check, or a path that failed"
        " its own verification (a bug)",
        _EXIT_INVALID + ", or an output folder that cannot be written",
    ),
)
def plan(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Scenario YAML file (see README: 'Scenario file')."),
    out: Path | None = typer.Option(None, "--out", "-o", help="Output folder (default: outputs/<name>/)."),
    no_render: bool = typer.Option(False, "--no-render", help="Write the path files only, no pictures."),
    still_format: str = typer.Option(
        "png", "--format", metavar="png|svg|pdf", help="Format of map, primitives, path and steering pictures."
    ),
    quiet: bool = typer.Option(
        False, "--quiet", "-q", help="Print nothing on success (warnings about the input still go to stderr)."
    ),
    start: str | None = _START,
    goal: str | None = _GOAL,
    sets: list[str] | None = _SET,
    as_json: bool = _JSON,
) -> None:
    """Plan a maneuver from the scenario's start to its goal: path.csv, steering.csv, summary.json,
    branches.npz and scenario.yaml (as planned, --start/--goal/--set included), then the pictures; with a
    `trajectory:` section also trajectory.csv (the path smoothed and timed within its limits)."""
    from hastar_cli.io.folders import write_files
    from hastar_cli.io.plan_files import plan_files, plan_trajectory, summary_dict, summary_line, trajectory_line
    from hastar_cli.native.kernels import backend_warning
    from hastar_cli.planning.planner import plan as run_plan

    edits = loaded = None
    try:
        options = _render_options(still_format=still_format) if not no_render else None
        edits = _edits(start, goal, sets)
        sc = loaded = _load(scenario, "plan", edits)
        _warn_repairs(sc, scenario)
        if (note := backend_warning()) is not None:
            typer.echo(note, err=True)  # one line: the compiled core is missing, and what that costs
        with _progress_line(enabled=not (quiet or as_json)) as progress:
            result = run_plan(sc, source=str(scenario), progress=progress)
        target = out if out is not None else default_out_dir(sc.name or scenario.stem)
        traj = plan_trajectory(result, sc)
        write_files(target, plan_files(result, sc, traj))
    except HastarError as exc:
        _fail(_blamed(exc, edits), as_json, _repair_hint(exc, loaded))
    except KeyboardInterrupt:
        _interrupted("interrupted: nothing written (an output folder is left as it was)", as_json)
    traj_ok = traj is None or traj[1].passed
    if not as_json and (not quiet or not result.success or not traj_ok):
        typer.echo(summary_line(result))
        if traj is not None:
            typer.echo(trajectory_line(*traj))
        if (hint := _no_path_hint(result)) is not None:
            typer.echo(hint, err=True)
        if not quiet:
            typer.echo(f"wrote {target}/")
    report = {**summary_dict(result, sc, traj), "folder": str(target), "pictures": []}
    if options is not None:
        try:
            report["pictures"] = _render_after_plan(target, options, quiet or as_json)
        except typer.Exit:
            if as_json:
                _print_json({**report, "status": "render_failed"})
            raise
    if as_json:
        _print_json(report)
    raise typer.Exit(EXIT[result.status] if traj_ok else 1)


@contextlib.contextmanager
def _progress_line(enabled: bool, after: float = 1.0, every: float = 0.5):
    """On a terminal (stderr), a search running longer than ``after`` seconds shows one line that it is working
    -- the stage and the expansions so far -- rewritten at most every ``every`` s and erased when it ends.
    Yields the planner's ``progress`` callback, or None where nothing is shown (not a terminal, -q, --json)."""
    import time

    if not (enabled and sys.stderr.isatty()):
        yield None
        return
    t0 = time.monotonic()
    state = {"shown": 0.0}

    def progress(stage: int, stages: int, expansions: int) -> None:
        now = time.monotonic()
        if now - t0 < after or now - state["shown"] < every:
            return
        state["shown"] = now
        where = f"stage {stage}/{stages}, " if stages > 1 else ""
        sys.stderr.write(f"\rsearching: {where}{expansions:,} expansions, {now - t0:.0f} s (Ctrl-C stops)\x1b[K")
        sys.stderr.flush()

    try:
        yield progress
    finally:
        if state["shown"]:
            sys.stderr.write("\r\x1b[K")
            sys.stderr.flush()


def _no_path_hint(result) -> str | None:
    """A line for a no_path of the paper's configuration, which drives in reverse only (the paper's maneuver):
    a new user's forward goal, or a turn the reverse primitives cannot make, needs ``directions: both``."""
    spec = result.problem.planner
    if result.status != "no_path" or spec.general:
        return None
    how = {"reverse": "in reverse only", "forward": "forward only"}.get(str(spec.directions), "")
    return (
        f"hint: this is the paper's configuration, which drives {how}; --set planner.directions=both plans with "
        "forward and reverse moves (and, beyond the paper's configuration, the length heuristic and analytic curves)"
    )


def _repair_hint(exc: HastarError, sc) -> str | None:
    """A line for a start or goal in collision on a map with repaired polygons: a repair covers all the area a
    ring encloses, so a wall drawn as one ring around free space (a courtyard entered through a slit) fills it."""
    from hastar_cli.errors import PoseInCollision

    if not isinstance(exc, PoseInCollision) or sc is None or not (repaired := sc.map.repairs()):
        return None
    return (
        f"hint: {len(repaired)} obstacle polygon{'s were' if len(repaired) != 1 else ' was'} not simple and "
        "covers all the area it encloses (see the warning above); a wall drawn as one ring around free space "
        "fills that space: draw such a wall as separate polygons"
    )


def _render_options(**kwargs):
    from hastar_cli.render.figures import RenderOptions

    return RenderOptions(**kwargs)


def _interrupted(message: str, as_json: bool = False) -> None:
    """Ctrl-C: one line on stderr, exit 130 (Typer alone would exit 130 silently)."""
    if as_json:
        _print_json({"status": "interrupted", "error": message})
    typer.echo(message, err=True)
    raise typer.Exit(EXIT["interrupted"])


def _render_after_plan(target: Path, options, quiet: bool) -> list[str]:
    """Pictures of the plan just written; a failure leaves the plan's files as they are (exit 2)."""
    try:
        return _draw(target, options, quiet)
    except HastarError as exc:
        _fail(exc)
    except KeyboardInterrupt:
        _interrupted(
            f"interrupted while drawing: the plan's files are in {target}/; `hastar render {target}` draws the pictures"
        )
    return []


def _draw(folder: Path, options, quiet: bool) -> list[str]:
    """Render a saved plan with a progress bar on stderr (GIF frames, then the stills; none when quiet)."""
    import time

    from hastar_cli.render.figures import render_folder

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


@_command(
    short="Redraw a saved plan's pictures (GIF and stills).",
    codes=("0  drawn", "2  a missing or corrupt input file (the old pictures are kept)"),
)
def render(
    folder: Path = typer.Argument(
        ..., metavar="FOLDER", help="A folder written by `hastar plan` (e.g. outputs/<name>/)."
    ),
    fps: int = typer.Option(20, "--fps", min=1, max=50, help="GIF frames per second."),
    dpi: int = typer.Option(100, "--dpi", min=10, max=600, help="Pixels per inch of every picture."),
    frames: int = typer.Option(80, "--frames", min=2, max=1000, help="GIF frames spanning the whole maneuver."),
    still_format: str = typer.Option(
        "png", "--format", metavar="png|svg|pdf", help="Format of map, primitives, path and steering pictures."
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar, print nothing on success."),
) -> None:
    """Redraw maneuver.gif and map, primitives, path, steering (.png, .svg or .pdf) from a saved plan, without
    planning again."""
    try:
        _draw(folder, _render_options(fps=fps, dpi=dpi, frames=frames, still_format=still_format), quiet)
    except HastarError as exc:
        _fail(exc)
    except KeyboardInterrupt:
        _interrupted(f"interrupted: the pictures in {folder}/ are left as they were")


#: Largest path CSV ``hastar verify`` reads (a 10 km path at 0.1 s rows is about 10 MB).
MAX_CSV_BYTES = 64 * 1024 * 1024


@_command(
    short="Check a path exactly: collisions, kinematics, start, goal.",
    codes=(
        "0  every check passed",
        "1  a check failed (the last line names it)",
        "2  a file is missing, unreadable or invalid (one line naming it)",
    ),
)
def verify(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Scenario YAML file the path is meant for."),
    path_csv: Path = typer.Argument(
        ...,
        metavar="PATH_CSV",
        help="CSV with columns t,x,y,psi,v,delta (any planner's), pose-only x,y,psi [+ t, v or direction, delta], "
        "or a trajectory.csv (t,x,y,psi,v,a,delta,...).",
    ),
    start: str | None = _START,
    goal: str | None = _GOAL,
    sets: list[str] | None = _SET,
    as_json: bool = _JSON,
) -> None:
    """Check a path exactly against the scenario's obstacles as drawn, independently of the planner's grid:
    collision, bounds, kinematics, start and goal.  A trajectory CSV (header t,x,y,psi,v,a,delta,delta_rate,gear)
    is recognised by its header and also checked against the limits of the scenario's `trajectory:` section
    (TPCAP's when it has none), the failing row named."""
    from hastar_cli.cli.hints import not_a_path_csv
    from hastar_cli.errors import ScenarioError
    from hastar_cli.io.folders import parse_csv_table, read_input_text
    from hastar_cli.io.path_csv import read_path_rows
    from hastar_cli.scenario.spec import TrajectorySpec
    from hastar_cli.trajectory import TRAJECTORY_HEADER, verify_trajectory
    from hastar_cli.verify.path import verify_path

    edits = None
    try:
        edits = _edits(start, goal, sets)
        # A file of a plan's output folder is read only from a provably whole run (manifest hashes).
        sc = _load(scenario, "verify", edits, text_of=lambda p: read_input_text(p, "scenario file"))
        _warn_repairs(sc, scenario)
        text = read_input_text(path_csv, "CSV file", max_bytes=MAX_CSV_BYTES)
        first = text.lstrip("\ufeff").split("\n", 1)[0]
        header = {c.strip() for c in first.split(",")}
        is_trajectory = set(TRAJECTORY_HEADER) <= header
        try:
            rows = parse_csv_table(text, TRAJECTORY_HEADER) if is_trajectory else read_path_rows(text)
        except ValueError as exc:
            raise ScenarioError(str(path_csv), "", not_a_path_csv(path_csv, str(exc))) from None
    except HastarError as exc:
        _fail(_blamed(exc, edits), as_json)
    problem = sc.to_problem()
    inputs = problem.check_inputs()
    if is_trajectory:
        spec = sc.trajectory or TrajectorySpec()
        where = "the scenario's trajectory section" if sc.trajectory else "TPCAP's (the scenario has no trajectory:)"
        if not as_json:
            typer.echo(
                f"trajectory limits ({where}): |v| <= {spec.max_speed:g} m/s, |a| <= {spec.max_acceleration:g} "
                f"m/s^2, |steering rate| <= {spec.max_steering_rate:g} rad/s, |steering| <= "
                f"{problem.vehicle.max_steer:g} rad" + (f", |jerk| <= {spec.max_jerk:g} m/s^3" if spec.max_jerk else "")
            )
        rep = verify_trajectory(rows, **inputs, limits=spec.limits())
    else:
        rep = verify_path(rows, **inputs, timed="t" in header)  # without t, row times are row numbers
    if as_json:
        _print_json(_verify_report(rep, scenario, path_csv, len(rows)))
        raise typer.Exit(0 if rep.passed else 1)
    _print_checks(rep)
    raise typer.Exit(0 if rep.passed else 1)


def _print_checks(rep) -> None:
    """``hastar verify``'s report: one PASS/FAIL line per check, the closest approach, the verdict."""
    width = max([12] + [len(c.name) for c in rep.checks])
    for c in rep.checks:
        typer.echo(f"{'PASS' if c.passed else 'FAIL'}  {c.name:<{width}} {c.detail}")
    if rep.min_clearance != float("inf"):
        typer.echo(
            f"min clearance {rep.min_clearance:.4f} m to the {rep.min_clearance_to} at t = {rep.min_clearance_t:.2f} s "
            f"(rear axle at {rep.min_clearance_xy[0]:.3f}, {rep.min_clearance_xy[1]:.3f})"
        )
    typer.echo("verified" if rep.passed else "NOT verified: " + ", ".join(c.name for c in rep.failures()))


def _verify_report(rep, scenario: Path, path_csv: Path, rows: int) -> dict:
    """``hastar verify --json``: summary.json's verification fields, plus what was checked."""
    import math

    finite = math.isfinite(rep.min_clearance)
    return {
        "scenario": str(scenario),
        "path": str(path_csv),
        "rows": rows,
        "verified": bool(rep.passed),
        "failed": [c.name for c in rep.failures()],
        "min_clearance_m": rep.min_clearance if finite else None,
        "min_clearance_t_s": rep.min_clearance_t if finite else None,
        "min_clearance_to": rep.min_clearance_to if finite else None,
        "min_clearance_xy": [float(v) for v in rep.min_clearance_xy] if finite else None,
        "verification": {c.name: {"passed": c.passed, "detail": c.detail} for c in rep.checks},
    }


@_command(
    "import-tpcap",
    short="Convert a TPCAP benchmark case (CaseN.csv) to a scenario.",
    codes=("0  written (or printed)", _EXIT_INVALID + ", or an output file that cannot be written"),
)
def import_tpcap(
    case: Path = typer.Argument(
        ..., metavar="CASE_CSV", help="A TPCAP case file (CaseN.csv: start, goal, polygons as one number list)."
    ),
    out: Path | None = typer.Option(None, "--out", "-o", help="Scenario YAML to write (default: print it)."),
    margin: float = typer.Option(5.0, "--margin", min=0.0, help="Metres added around start, goal and obstacles."),
    resolution: float = typer.Option(0.05, "--resolution", min=0.001, help="Occupancy grid resolution, metres."),
    tight: bool = typer.Option(False, "--tight", help="Short primitives, fine lattice: for very narrow slots."),
) -> None:
    """Convert a case of the Trajectory Planning Competition for Automated Parking to a scenario file: the
    benchmark's vehicle, a forward-and-reverse footprint-checked search."""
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


@_command(
    short="Plan from many start poses; report where the planner succeeds.",
    codes=(
        "0  the sweep finished (success, no_path and invalid_start are all results)",
        "1  a pose ended in error (an exception, its message in sweep.csv)",
        _EXIT_INVALID + ", or an output folder already holding another sweep",
    ),
)
def sweep(
    scenario: Path = typer.Argument(
        ..., metavar="SCENARIO", help="Scenario YAML file; its 'sweep:' section, if any, is the default."
    ),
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
    goal: str | None = _GOAL,
    sets: list[str] | None = _SET,
    as_json: bool = _JSON,
) -> None:
    """Plan from many start poses (a grid or seeded random) and report where the planner succeeds: sweep.csv,
    sweep_summary.json, sweep.png. Interrupted, every finished pose is kept: rerun with --resume."""
    from hastar_cli.sweep.runner import CSV_NAME, resolve_definition, run_sweep, summarise, write_summary

    progress = _SweepProgress(quiet or as_json)
    target = out
    edits = None
    try:
        edits = _edits(None, goal, sets)
        sc = _load(scenario, "sweep", edits)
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
        _fail(_blamed(exc, edits), as_json)
    except KeyboardInterrupt:
        if target is not None and (target / CSV_NAME).is_file():
            _interrupted(f"interrupted: every finished pose is in {target / CSV_NAME}; rerun with --resume", as_json)
        _interrupted("interrupted", as_json)
    if not no_render:
        from hastar_cli.render.sweep_plot import render_sweep

        render_sweep(sc, run.rows, run.out_dir / "sweep.png")
    _report_sweep(run, summary, quiet, as_json)
    raise typer.Exit(1 if summary["counts"]["error"] else 0)


def _report_sweep(run, summary: dict, quiet: bool, as_json: bool) -> None:
    """The sweep's closing table (or its JSON) on stdout."""
    from hastar_cli.sweep.runner import summary_lines

    if as_json:
        _print_json({**summary, "folder": str(run.out_dir), "remaining": run.remaining})
    elif not quiet:
        for line in summary_lines(summary):
            typer.echo(line)
        if run.repaired:
            typer.echo("note: cut off a partial last line of sweep.csv (that pose was planned again)")
        if run.remaining:
            typer.echo(f"{run.remaining} poses not planned yet: rerun with --resume")
        typer.echo(f"wrote {run.out_dir}/")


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


@_command(short="Check a scenario as plan would; describe the lot.", codes=("0  valid", _EXIT_INVALID))
def validate(
    scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Scenario YAML file."),
    start: str | None = _START,
    goal: str | None = _GOAL,
    sets: list[str] | None = _SET,
    as_json: bool = _JSON,
) -> None:
    """Check a scenario as `plan` does before searching (schema, geometry, grid size, start and goal against
    the collision check), and describe the lot."""
    from dataclasses import asdict

    from hastar_cli.cli.lotinfo import lot_info
    from hastar_cli.planning.planner import build_world, check_endpoints

    edits = None
    try:
        edits = _edits(start, goal, sets)
        sc = _load(scenario, "validate", edits)
        _warn_repairs(sc, scenario)
        world = build_world(sc)
        check_endpoints(world, str(scenario))
    except HastarError as exc:
        _fail(_blamed(exc, edits), as_json)
    info = lot_info(world, sc)
    if as_json:
        _print_json(
            {
                "status": "valid",
                "scenario": str(scenario),
                **asdict(info),
                "cells": info.cells,
                "obstacles": info.obstacles,
                "area": info.area,
                "warnings": list(sc.warnings()),
            }
        )
        return
    typer.echo(f"{scenario}: valid")
    for line in info.lines():
        typer.echo(f"  {line}")


@_command(short="Print the scenario file's JSON Schema (for editors).", codes=("0  printed",))
def schema() -> None:
    """Print the scenario file's JSON Schema, for editors that check YAML as you type (README 'Editor setup')."""
    import json

    from hastar_cli.scenario.json_schema import scenario_json_schema

    typer.echo(json.dumps(scenario_json_schema(), indent=2))


@_command(
    short="List the bundled scenarios, or copy them into a folder.",
    codes=("0  listed or copied", "2  a file in the way (nothing is overwritten) or a folder that cannot be written"),
)
def examples(
    copy: Path | None = typer.Option(None, "--copy", metavar="DIR", help="Copy every bundled scenario into DIR."),
) -> None:
    """The scenarios that come with hastar (the paper's lot, its curb variant, TPCAP cases 1-10, stress lots, other
    planners' demo scenes, grid maps): where they are installed, or, with --copy DIR, copied into DIR to plan and
    edit."""
    from hastar_cli.cli.examples import copy_examples, examples_dir, list_examples

    try:
        if copy is not None:
            written = copy_examples(copy)
            n = len(list_examples())
            extra = f" (and {len(written) - n} grid-map files they read)" if len(written) > n else ""
            typer.echo(
                f"copied {n} scenarios{extra} to {copy}/; try: hastar plan {copy / 'paper_reverse_parking.yaml'}"
            )
            return
        root, items = examples_dir(), list_examples()
    except HastarError as exc:
        _fail(exc)
    typer.echo(f"{len(items)} bundled scenarios in {root}/ (hastar examples --copy DIR copies them):")
    width = max(len(e.relpath) for e in items)
    for e in items:
        typer.echo(f"  {e.relpath:<{width}}  {e.summary}")


@_command(
    short="Export a saved path: x,y,yaw CSV, ROS, GeoJSON, MATLAB.",
    codes=("0  written", "2  the folder holds no path (or an unreadable one), or the file cannot be written"),
)
def export(
    folder: Path = typer.Argument(..., metavar="FOLDER", help="A folder written by `hastar plan`."),
    formats: list[str] = typer.Option(
        ..., "--format", "-f", metavar="FORMAT", help="csv-xyyaw, ros-path-yaml, geojson or matlab (repeatable)."
    ),
    out: Path | None = typer.Option(
        None,
        "--out",
        "-o",
        help="Write to this file (one --format; '-' prints a text format) instead of FOLDER/<the format's file name>.",
    ),
    frame_id: str = typer.Option("map", "--frame-id", help="ros-path-yaml: the frame_id of the header and poses."),
) -> None:
    """Write the plan's path.csv in the shapes other tools read, with the driving direction of every pose:
    csv-xyyaw (path_xyyaw.csv), ros-path-yaml (path_ros.yaml, nav_msgs/msg/Path), geojson (path.geojson) or
    matlab (path.mat, states for navPath). Files written into FOLDER join its manifest."""
    from hastar_cli.cli.export import export_folder

    try:
        for line in export_folder(folder, formats, out, frame_id):
            typer.echo(line)
    except HastarError as exc:
        _fail(exc)


def _new_group():
    """The ``hastar new`` group: one command per lot of :mod:`hastar_cli.scenario.templates` (imported only here)."""
    from hastar_cli.scenario import templates

    new_app = _typer_app(
        name="new",
        cls=_Group,
        help="Write a commented scenario template for a common lot to stdout (or -o FILE).",
        short_help="Write a commented scenario template for a common lot.",
        no_args_is_help=True,
        context_settings={"help_option_names": ["-h", "--help"]},
    )
    for kind in templates.LOTS:
        _command(
            kind,
            short=(templates.LOTS[kind].__doc__ or "").strip(),
            on=new_app,
            codes=(
                "0  written (a template that does not validate is still written, with a warning)",
                "2  an invalid option value or an output file that cannot be written",
            ),
        )(_template_command(kind))
    return typer.main.get_command(new_app)


_COMMANDS["new"] = _new_group


def _emit_template(kind: str, out: Path | None, options: dict) -> None:
    """Generate, write (stdout or atomically to ``out``), then warn on stderr if it does not validate."""
    from hastar_cli.io.folders import write_text_file
    from hastar_cli.planning.planner import build_world, check_endpoints
    from hastar_cli.scenario import templates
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
    turns each field into a Typer option (and names the kind's own default scenario name).
    """
    import inspect
    import typing

    from hastar_cli.scenario import templates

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
        text = meta["help"]
        if f.name == "name":  # the shared help says "e.g. perpendicular_lot"; this lot's own default
            text = f"Scenario name (default: {kind}_lot)."
        params.append(
            inspect.Parameter(
                f.name,
                inspect.Parameter.KEYWORD_ONLY,
                annotation=hints[f.name],
                default=typer.Option(f.default, decl, help=text, **limits),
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


def main() -> None:
    """Console-script entry point: maps interrupts and unexpected errors to clean exits; a closed stdout
    (``| head``) does not change the exit code (:mod:`hastar_cli.cli.streams`)."""
    import atexit
    import gc

    from hastar_cli.cli.streams import guard_stdout

    # At exit every object is still reachable or about to be freed with its module: the interpreter's last
    # collections, which walk all of them, find nothing.  Frozen (moved out of the collector's reach) once the
    # other exit handlers have run, they are skipped: 4 % of `hastar plan --no-render` (callgrind).
    atexit.register(gc.freeze)
    guard_stdout()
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
        sys.exit(EXIT["internal"])


if __name__ == "__main__":
    main()
