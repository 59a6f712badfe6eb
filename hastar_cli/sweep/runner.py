"""``hastar sweep``: plan one scenario from many start poses and tabulate where the planner works.

The paper ends with "many more (spatially feasible) vehicle initial conditions
have been tested"; a sweep is that test with numbers.  Pieces, in order:

* :func:`resolve_definition` -- the sweep's start poses from the scenario's
  ``sweep:`` section and command-line overrides (grid or seeded random form).
* :func:`run_pose` -- plan one start pose on a shared :class:`~hastar_cli.planning.planner.World`
  (the map is rasterized and inflated once); an invalid start or an exception
  becomes a row, never an abort.
* :class:`SweepLog` -- ``sweep.csv``: one complete line per finished pose,
  appended with a single write + fsync, so an interrupted sweep keeps every
  finished row and never a half row; ``--resume`` skips the poses already in it.
* :func:`run_sweep` -- runs the poses serially, in local processes, or on a Dask
  cluster, appending rows as poses finish.
* :func:`summarise` / :func:`summary_lines` -- the success map as numbers.

No plotting here (see :mod:`hastar_cli.render.sweep_plot`), no terminal UI (the CLI
draws the progress bar from the ``on_result`` callback).
"""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import io
import json
import math
import os
import signal
import stat
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hastar_cli import __version__
from hastar_cli.errors import HastarError, PoseInCollision, ScenarioError
from hastar_cli.io.folders import PATH_HEADER, atomic_write, csv_text, fmt, json_text, prepare_out_dir
from hastar_cli.planning.planner import World, build_world, check_endpoints, plan
from hastar_cli.scenario.loader import read_bytes
from hastar_cli.scenario.spec import MAX_SWEEP_POSES, AxisRange, Scenario, SweepSpec, axis_outside_bounds, parse_axis
from hastar_cli.sweep.identity import RECORD_NAME, sweep_identity, what_changed

#: Every status a sweep row can have.  The first three come from :func:`~hastar_cli.planning.planner.plan`.
STATUSES = ("success", "no_path", "verification_failed", "invalid_start", "error")
#: Statuses of poses that were actually searched (their planning time means something).
PLANNED = ("success", "no_path", "verification_failed")
REQUIRED_HEADER = [
    "x0",
    "y0",
    "psi0",
    "status",
    "planning_time_s",
    "expansions",
    "path_length_m",
    "actions",
    "goal_position_error",
    "goal_heading_error",
]
#: ``sweep.csv`` columns: the required ones, then the pose's index in the sweep, the
#: verified body clearance of a found path, and why a pose did not succeed.
HEADER = REQUIRED_HEADER + ["pose_index", "min_clearance_m", "reason"]
#: Columns that differ between identical runs.
TIMING_COLUMNS = ("planning_time_s",)
CSV_NAME = "sweep.csv"
SUMMARY_NAME = "sweep_summary.json"
PLOT_NAME = "sweep.png"
PATHS_DIR = "paths"
MAX_REASON = 500
#: Seconds to wait for a Dask scheduler to answer.
SCHEDULER_TIMEOUT = 10.0


class SweepError(HastarError):
    """An invalid sweep definition or an unusable sweep folder; ``str()`` is one line."""

    def __init__(self, message: str):
        super().__init__(message)


# --------------------------------------------------------------------------- definition


@dataclass(frozen=True)
class SweepDefinition:
    """The start poses of one sweep (scenario frame: metres, radians).

    Grid form: the Cartesian product of each axis's ``count`` evenly spaced
    values (x outermost, psi innermost).  Random form (``samples`` set):
    ``samples`` poses, each non-fixed axis drawn uniformly in [start, stop)
    by ``numpy.random.default_rng(seed)`` in the order x, y, psi.
    """

    x: AxisRange
    y: AxisRange
    psi: AxisRange
    samples: int | None = None
    seed: int | None = None

    @property
    def mode(self) -> str:
        return "random" if self.samples is not None else "grid"

    @property
    def size(self) -> int:
        if self.samples is not None:
            return self.samples
        return math.prod(a.count or 1 for a in self.axes)

    @property
    def axes(self) -> tuple[AxisRange, AxisRange, AxisRange]:
        return (self.x, self.y, self.psi)

    def poses(self) -> np.ndarray:
        """(n, 3) start poses x, y, psi, in sweep order (the row's ``pose_index``)."""
        if self.samples is None:
            vals = [np.array([a.start]) if a.fixed else np.linspace(a.start, a.stop, a.count or 1) for a in self.axes]
            mesh = np.meshgrid(*vals, indexing="ij")
            return np.column_stack([m.ravel() for m in mesh])
        rng = np.random.default_rng(self.seed)
        cols = [
            np.full(self.samples, a.start) if a.fixed else rng.uniform(a.start, a.stop, size=self.samples)
            for a in self.axes
        ]
        return np.column_stack(cols)

    def axis_text(self, a: AxisRange) -> str:
        """An axis in command-line form; the random form shows no COUNT (it plays no part)."""
        if self.samples is not None and not a.fixed:
            return f"{a.start!r}:{a.stop!r}"
        return a.text()

    def as_dict(self) -> dict:
        return {
            "mode": self.mode,
            "x": self.axis_text(self.x),
            "y": self.axis_text(self.y),
            "psi": self.axis_text(self.psi),
            "samples": self.samples,
            "seed": self.seed,
            "poses": self.size,
        }


def resolve_definition(
    scenario: Scenario,
    x: str | None = None,
    y: str | None = None,
    psi: str | None = None,
    samples: int | None = None,
    seed: int | None = None,
) -> SweepDefinition:
    """Combine the scenario's ``sweep:`` section with command-line values (which win).

    An axis given nowhere keeps the scenario's start value.  Raises
    :class:`SweepError` naming the option (``--x``) or the field (``sweep.x``).
    """
    spec = scenario.sweep or SweepSpec()
    start = {"x": scenario.start.x, "y": scenario.start.y, "psi": scenario.start.psi}
    given = {"x": x, "y": y, "psi": psi}
    axes: dict[str, AxisRange] = {}
    where: dict[str, str] = {}
    for name in ("x", "y", "psi"):
        if given[name] is not None:
            where[name] = f"--{name}"
            try:
                axes[name] = parse_axis(given[name])
            except ValueError as exc:
                raise SweepError(f"--{name}: {given[name]}: {exc}") from None
        elif getattr(spec, name) is not None:
            where[name] = f"sweep.{name}"
            axes[name] = getattr(spec, name)
        else:
            where[name] = "the scenario's start"
            axes[name] = AxisRange(start=start[name], stop=start[name], count=1)
    if samples is not None and not 1 <= samples <= MAX_SWEEP_POSES:
        raise SweepError(f"--samples: {samples}: must be between 1 and {MAX_SWEEP_POSES}")
    if seed is not None and seed < 0:
        raise SweepError(f"--seed: {seed}: must be >= 0")
    n_samples = samples if samples is not None else spec.samples
    if n_samples is None and seed is not None:
        raise SweepError("--seed: is used only with --samples (random poses)")
    n_seed = seed if seed is not None else spec.seed
    if n_samples is not None and n_seed is None:
        n_seed = 0
    for name in ("x", "y"):
        msg = axis_outside_bounds(name, axes[name], scenario.map.bounds)
        if msg:
            raise SweepError(f"{where[name]}: {msg.split(': ', 1)[1]}")
    if n_samples is None:
        for name in ("x", "y", "psi"):
            a = axes[name]
            if not a.fixed and a.count is None:
                raise SweepError(
                    f"{where[name]}: {a.text()}: a grid needs START:STOP:COUNT (or pass --samples for random poses)"
                )
    d = SweepDefinition(axes["x"], axes["y"], axes["psi"], n_samples, n_seed)
    if d.size > MAX_SWEEP_POSES:
        raise SweepError(f"the sweep has {d.size} poses; the limit is {MAX_SWEEP_POSES}")
    if d.mode == "random" and d.size > 1 and all(a.fixed for a in d.axes):
        raise SweepError("--samples: every coordinate is fixed, so all samples would be the same pose")
    return d


def pose_key(x: float, y: float, psi: float) -> tuple[str, str, str]:
    """A pose as written in ``sweep.csv``: what ``--resume`` matches on."""
    return (fmt(x), fmt(y), fmt(psi))


# --------------------------------------------------------------------------- one pose


@dataclass
class PoseResult:
    """One sweep row.  ``None`` values are written as empty fields."""

    index: int
    x: float
    y: float
    psi: float
    status: str
    planning_time_s: float | None = None
    expansions: int | None = None
    path_length_m: float | None = None
    actions: int | None = None
    goal_position_error: float | None = None
    goal_heading_error: float | None = None
    min_clearance_m: float | None = None
    reason: str = ""
    path: np.ndarray | None = None  # (n, 6) t, x, y, psi, v, delta; only when asked for

    @property
    def key(self) -> tuple[str, str, str]:
        return pose_key(self.x, self.y, self.psi)

    def csv_line(self) -> str:
        def num(v):
            return "" if v is None else fmt(v)

        def whole(v):
            return "" if v is None else str(int(v))

        timing = None if self.planning_time_s is None else round(self.planning_time_s, 6)
        values = [
            *self.key,
            self.status,
            num(timing),
            whole(self.expansions),
            num(self.path_length_m),
            whole(self.actions),
            num(self.goal_position_error),
            num(self.goal_heading_error),
            str(self.index),
            num(self.min_clearance_m),
            _one_line(self.reason),
        ]
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(values)
        return buf.getvalue()


def _one_line(text: str) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= MAX_REASON else text[: MAX_REASON - 3] + "..."


def error_result(index: int, pose: Iterable[float], message: str) -> PoseResult:
    x, y, psi = (float(v) for v in pose)
    return PoseResult(index, x, y, psi, "error", reason=message)


def pose_scenario(scenario: Scenario, x: float, y: float, psi: float) -> Scenario:
    """``scenario`` with another start pose, validated like a scenario file (a frozen model)."""
    data = scenario.model_dump()
    data["start"] = {"x": float(x), "y": float(y), "psi": float(psi)}
    return Scenario.model_validate(data)


def run_pose(world: World, index: int, pose: Iterable[float], keep_path: bool = False) -> PoseResult:
    """Plan from one start pose on ``world`` (built once for the sweep's scenario).

    A start the planner's collision check rejects is ``invalid_start`` (not
    planned); any exception is ``error`` with its message.
    """
    x, y, psi = (float(v) for v in pose)
    try:
        problem = world.problem.with_start(x, y, psi)
        res = plan(problem, world=dataclasses.replace(world, problem=problem))
    except PoseInCollision as exc:
        if exc.which != "start":
            return error_result(index, (x, y, psi), f"{exc.which}: {exc.message}")
        return PoseResult(index, x, y, psi, "invalid_start", reason=exc.message)
    except Exception as exc:
        return error_result(index, (x, y, psi), f"{type(exc).__name__}: {exc}")
    has_path = res.status in ("success", "verification_failed")
    rep = res.verification
    return PoseResult(
        index,
        x,
        y,
        psi,
        res.status,
        planning_time_s=res.planning_time_s,
        expansions=res.expansions,
        path_length_m=res.path_length_m if has_path else None,
        actions=res.actions if has_path else None,
        goal_position_error=res.goal_position_error if has_path else None,
        goal_heading_error=res.goal_heading_error if has_path else None,
        min_clearance_m=rep.min_clearance if rep is not None and math.isfinite(rep.min_clearance) else None,
        reason="" if res.success else res.reason,
        path=res.path if keep_path and res.success else None,
    )


#: A pose task: (world, index, pose, keep_path) -> PoseResult.  Replaceable in tests.
PoseTask = Callable[[World, int, tuple, bool], PoseResult]


def check_goal(world: World, source: str) -> None:
    """Raise :class:`PoseInCollision` when the goal itself is in collision (no pose could succeed)."""
    try:
        check_endpoints(world, source)
    except PoseInCollision as exc:
        if exc.which == "goal":
            raise


# --------------------------------------------------------------------------- sweep.csv


class SweepLog:
    """``sweep.csv``, append-only while a sweep runs.

    Each finished pose is one line written with a single ``os.write`` on an
    ``O_APPEND`` descriptor, then fsynced: a killed sweep leaves every finished
    row and at most one trailing partial line, which opening with ``resume``
    cuts off.  An exclusive ``flock`` keeps two sweeps out of one file.
    """

    def __init__(self, path: Path, resume: bool = False, overwrite: bool = False, identity: dict | None = None):
        self.path = Path(path)
        self.rows: dict[tuple[str, str, str], dict[str, str]] = {}
        self.repaired = False
        self.record = self.path.parent / RECORD_NAME
        try:
            st = os.stat(self.path)
        except FileNotFoundError:
            st = None
        except OSError as exc:
            raise SweepError(f"{self.path}: cannot open: {exc.strerror or exc}") from None
        if st is not None and not stat.S_ISREG(st.st_mode):  # a FIFO would block every read below
            raise SweepError(f"{self.path}: is not a regular file; move it or choose another --out")
        exists = st is not None and st.st_size > 0
        if exists and not (resume or overwrite):
            raise SweepError(
                f"{self.path}: a sweep is already there; pass --resume to continue it, --overwrite to start again or --out for another folder"
            )
        try:
            self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o666)
        except OSError as exc:
            raise SweepError(f"{self.path}: cannot open: {exc.strerror or exc}") from None
        try:
            if not stat.S_ISREG(os.fstat(self.fd).st_mode):
                raise SweepError(f"{self.path}: is not a regular file; move it or choose another --out")
            self._lock()
            if exists and resume:
                self._load()
                if identity is not None:
                    self._check_identity(identity)
            else:
                # The old record goes first: a crash from here to the new record leaves rows (if any) that
                # no record vouches for, which --resume refuses; never old rows under a new record.
                if identity is not None:
                    self.record.unlink(missing_ok=True)
                os.ftruncate(self.fd, 0)
                self._write(",".join(HEADER) + "\n")
                if identity is not None:
                    atomic_write(self.record, json_text(identity))
        except BaseException:
            os.close(self.fd)
            raise

    def _check_identity(self, identity: dict) -> None:
        """Refuse to resume rows planned for another scenario or other poses (one line saying what changed)."""
        start_over = "rerun with --overwrite to start over (or --out for another folder)"
        try:
            old = json.loads(read_bytes(self.record, "sweep record", 64 * 1024 * 1024).decode("utf-8"))
        except ScenarioError as exc:
            if exc.message != "no such file":
                raise SweepError(f"{exc}; {start_over}") from None
            if self.rows:
                raise SweepError(
                    f"{self.path}: cannot resume: no {RECORD_NAME} says what scenario and poses these rows were "
                    f"planned for (an older hastar, or a crash as the sweep started); {start_over}"
                ) from None
            atomic_write(self.record, json_text(identity))  # no rows yet: this sweep starts here
            return
        except (UnicodeDecodeError, ValueError, RecursionError):
            raise SweepError(f"{self.record}: unreadable (not hastar's JSON); {start_over}") from None
        if not isinstance(old, dict) or old.get("written_by") != "hastar":
            raise SweepError(f"{self.record}: not written by hastar; {start_over}")
        change = what_changed(old, identity)
        if change is not None:
            raise SweepError(f"{self.path}: cannot resume: {change} since this sweep started; {start_over}")

    def _lock(self) -> None:
        try:
            import fcntl
        except ImportError:  # not POSIX: no locking
            return
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise SweepError(f"{self.path}: another hastar sweep is writing this file") from None

    def _load(self) -> None:
        chunks = []
        offset = 0
        while chunk := os.pread(self.fd, 1 << 20, offset):  # the file locked above, not whatever the name is now
            chunks.append(chunk)
            offset += len(chunk)
        raw = b"".join(chunks)
        cut = raw.rfind(b"\n") + 1
        if cut < len(raw):  # a row cut off mid-write: drop it (that pose runs again)
            os.ftruncate(self.fd, cut)
            os.fsync(self.fd)
            raw = raw[:cut]
            self.repaired = True
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise SweepError(f"{self.path}: not valid UTF-8 (byte {exc.start})") from None
        lines = list(csv.reader(io.StringIO(text)))
        if not lines:
            self._write(",".join(HEADER) + "\n")
            return
        if lines[0] != HEADER:
            raise SweepError(f"{self.path}: not a hastar sweep.csv (header differs); use --overwrite or another --out")
        for n, row in enumerate(lines[1:], start=2):
            if len(row) != len(HEADER):
                raise SweepError(f"{self.path}: line {n}: expected {len(HEADER)} fields, found {len(row)}")
            rec = dict(zip(HEADER, row))
            if rec["status"] not in STATUSES:
                raise SweepError(f"{self.path}: line {n}: unknown status {rec['status']!r}")
            self.rows.setdefault((rec["x0"], rec["y0"], rec["psi0"]), rec)

    def _write(self, text: str) -> None:
        data = text.encode("utf-8")
        while data:
            n = os.write(self.fd, data)
            data = data[n:]
        os.fsync(self.fd)

    def append(self, result: PoseResult) -> bool:
        """Write ``result``'s row unless that pose already has one; True when written."""
        if result.key in self.rows:
            return False
        line = result.csv_line()
        self._write(line)
        self.rows[result.key] = dict(zip(HEADER, next(csv.reader([line]))))
        return True

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1

    def rewrite_sorted(self, order: list[tuple[str, str, str]]) -> None:
        """Atomically rewrite the file with this sweep's rows in pose order, others after them."""
        rank = {k: i for i, k in enumerate(order)}
        keys = sorted(self.rows, key=lambda k: (0, rank[k]) if k in rank else (1, 0))
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(HEADER)
        for k in keys:
            w.writerow([self.rows[k][h] for h in HEADER])
        atomic_write(self.path, buf.getvalue())


# --------------------------------------------------------------------------- running


@dataclass
class SweepRun:
    """What :func:`run_sweep` did."""

    scenario: Scenario
    definition: SweepDefinition
    out_dir: Path
    poses: np.ndarray
    rows: list[dict[str, str]]  # this sweep's finished rows, in pose order
    already_done: int  # rows found in sweep.csv at the start
    planned_now: int  # rows written by this run
    other_rows: int  # rows in sweep.csv that are not poses of this definition
    repaired: bool  # a partial trailing line was cut off
    workers: int
    scheduler: str | None
    wall_time_s: float

    @property
    def remaining(self) -> int:
        return len(self.poses) - len(self.rows)


def run_sweep(
    # long: one sweep's steps in the order they happen (resume check, record, workers, progress, interrupt, summary)
    scenario: Scenario,
    definition: SweepDefinition,
    out_dir: Path,
    *,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    overwrite: bool = False,
    limit: int | None = None,
    save_paths: bool = False,
    source: str = "scenario",
    on_start: Callable[[int, int, int], None] | None = None,
    on_result: Callable[[PoseResult], None] | None = None,
    task: PoseTask = run_pose,
) -> SweepRun:
    """Plan every pose of ``definition`` not yet in ``out_dir/sweep.csv``, appending rows as they finish.

    ``limit`` caps how many new poses this run plans (the rest wait for
    ``resume``).  ``on_start(total, already_done, to_plan)`` and
    ``on_result(PoseResult)`` report progress.  With ``workers > 1`` poses run
    in local processes, each building the World once; with ``scheduler`` on
    that Dask cluster.  Results do not depend on either, except timings.
    """
    t0 = time.perf_counter()
    if workers < 1:
        raise SweepError(f"--workers: {workers}: must be at least 1")
    if limit is not None and limit < 0:
        raise SweepError(f"--limit: {limit}: must be >= 0")
    if resume and overwrite:
        raise SweepError("--resume and --overwrite: choose one")
    world = build_world(scenario)
    check_goal(world, source)
    poses = definition.poses()
    keys = [pose_key(*p) for p in poses]
    if len(set(keys)) != len(keys):
        raise SweepError("the sweep definition gives the same pose twice")
    out = prepare_out_dir(Path(out_dir))
    paths_dir = out / PATHS_DIR
    identity = sweep_identity(scenario, definition.as_dict(), keys)
    log = SweepLog(out / CSV_NAME, resume=resume, overwrite=overwrite, identity=identity)
    interrupted = True
    planned_now = 0
    n_workers = 1
    try:
        if overwrite:
            _discard_outputs(out, paths_dir)
        key_set = set(keys)
        already = sum(1 for k in log.rows if k in key_set)
        todo = [(i, tuple(float(v) for v in poses[i])) for i, k in enumerate(keys) if k not in log.rows]
        if limit is not None:
            todo = todo[:limit]
        if on_start is not None:
            on_start(len(poses), already, len(todo))

        def emit(res: PoseResult) -> None:
            nonlocal planned_now
            if res.path is not None:
                paths_dir.mkdir(exist_ok=True)
                atomic_write(paths_dir / f"pose_{res.index:06d}.csv", csv_text(PATH_HEADER, res.path))
            if log.append(res):
                planned_now += 1
            if on_result is not None:
                on_result(res)

        n_workers = max(1, min(workers, len(todo)))
        if scheduler is not None:
            _run_dask(scheduler, scenario, todo, save_paths, emit, task)
        elif n_workers <= 1:
            for i, pose in todo:
                emit(task(world, i, pose, save_paths))
        else:
            _run_local(scenario, todo, n_workers, save_paths, emit, task)
        interrupted = False
    finally:
        log.close()
    if not interrupted:
        log.rewrite_sorted(keys)
    rows = [log.rows[k] for k in keys if k in log.rows]
    return SweepRun(
        scenario,
        definition,
        out,
        poses,
        rows,
        already,
        planned_now,
        sum(1 for k in log.rows if k not in key_set),
        log.repaired,
        n_workers,
        scheduler,
        time.perf_counter() - t0,
    )


def _discard_outputs(out: Path, paths_dir: Path) -> None:
    """``--overwrite``: the discarded sweep's summary, plot and saved paths go with its rows, so an
    interrupted new sweep never sits beside the old one's results."""
    for name in (SUMMARY_NAME, PLOT_NAME):
        if (out / name).is_file() and not (out / name).is_symlink():
            (out / name).unlink()
    if paths_dir.is_dir():
        for old in paths_dir.glob("pose_*.csv"):
            old.unlink()


# Local processes ------------------------------------------------------------

_WORKER_WORLD: World | None = None


def _init_worker(scenario: Scenario, parent: int) -> None:
    """Process-pool initializer: build the World once per worker; leave Ctrl-C to the parent; exit when the
    parent is gone (killed with -9 it cannot tell its workers; orphaned they would wait for work forever)."""
    global _WORKER_WORLD
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_with, args=(parent,), name="hastar-parent-watch", daemon=True).start()
    _WORKER_WORLD = build_world(scenario)


#: Seconds between a worker's checks that the sweep that started it is still running.
PARENT_POLL_S = 0.5


def _exit_with(parent: int) -> None:
    """Exit this process soon after ``parent`` (the sweep's process id) is no longer its parent."""
    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    os._exit(1)


def _pool_task(task: PoseTask, index: int, pose: tuple, keep_path: bool) -> PoseResult:
    assert _WORKER_WORLD is not None
    return task(_WORKER_WORLD, index, pose, keep_path)


def _run_local(scenario, todo, workers, keep_path, emit, task) -> None:
    """Run ``todo`` on ``workers`` spawned processes, at most ``workers`` poses in flight.

    When a worker dies (BrokenProcessPool) the poses that were in flight are
    re-run one at a time in a fresh pool: the one that breaks that pool too is
    recorded as ``error``; the others get their real result.  Nothing waits
    forever: every pose is tried at most twice.
    """
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    ctx = multiprocessing.get_context("spawn")
    pending = deque(todo)
    suspects: deque = deque()
    pool = None

    def new_pool():
        return ProcessPoolExecutor(workers, mp_context=ctx, initializer=_init_worker, initargs=(scenario, os.getpid()))

    try:
        while pending or suspects:
            if pool is None:
                pool = new_pool()
            isolating = bool(suspects)
            source, width = (suspects, 1) if isolating else (pending, workers)
            inflight: dict = {}
            broken = False
            while (source or inflight) and not broken:
                while source and len(inflight) < width:
                    i, pose = source[0]
                    try:
                        fut = pool.submit(_pool_task, task, i, pose, keep_path)
                    except BrokenProcessPool:  # a worker died since the last result: this pose never ran
                        broken = True
                        break
                    source.popleft()
                    inflight[fut] = (i, pose)
                if not inflight:
                    break
                done, _ = wait(inflight, return_when=FIRST_COMPLETED)
                for fut in sorted(done, key=lambda f: inflight[f][0]):
                    i, pose = inflight.pop(fut)
                    try:
                        emit(fut.result())
                    except BrokenProcessPool:
                        broken = True
                        if isolating:
                            emit(error_result(i, pose, "the worker process died while planning this pose"))
                        else:
                            suspects.append((i, pose))
                    except Exception as exc:
                        emit(error_result(i, pose, f"worker: {type(exc).__name__}: {exc}"))
            if broken:
                for i, pose in sorted(inflight.values()):  # their futures fail with the pool
                    suspects.append((i, pose))
                pool.shutdown(wait=True, cancel_futures=True)
                pool = None
    except BaseException:
        if pool is not None:
            _kill_pool(pool)
            pool = None
        raise
    finally:
        if pool is not None:
            pool.shutdown(wait=True)


def _kill_pool(pool) -> None:
    """Stop a pool now (Ctrl-C): drop queued poses and end the worker processes."""
    # Private attributes, but the only handles there are; shutdown() forgets them.
    procs = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)
    if manager is not None:
        manager.join(timeout=5)


# Dask ------------------------------------------------------------------------

_DASK_WORLDS: dict[str, World] = {}
_DASK_LOCK = threading.Lock()


def scenario_digest(scenario: Scenario) -> str:
    return hashlib.sha256(scenario.model_dump_json().encode("utf-8")).hexdigest()


def _dask_task(digest: str, scenario: Scenario, task: PoseTask, index: int, pose: tuple, keep_path: bool):
    """Runs on a Dask worker: the World is built once per worker process and scenario."""
    with _DASK_LOCK:
        world = _DASK_WORLDS.get(digest)
        if world is None:
            world = _DASK_WORLDS[digest] = build_world(scenario)
    return task(world, index, pose, keep_path)


def _run_dask(address, scenario, todo, keep_path, emit, task) -> None:
    """Send ``todo`` to the Dask cluster at ``address``; a failed task becomes an ``error`` row."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise SweepError(
            "--scheduler: the Dask client is not installed: pip install 'hastar-cli[distributed]'"
        ) from None
    try:
        client = Client(address, timeout=SCHEDULER_TIMEOUT, set_as_default=False)
    except Exception as exc:
        raise SweepError(f"--scheduler: {address}: cannot connect: {type(exc).__name__}: {exc}") from None
    futures: dict = {}
    try:
        if not todo:
            return
        digest = scenario_digest(scenario)
        [scen] = client.scatter([scenario], broadcast=True, hash=False)
        threads = sum(client.nthreads().values()) or 1
        window = max(4 * threads, 8)
        queue = deque(todo)

        def submit_next():
            i, pose = queue.popleft()
            fut = client.submit(_dask_task, digest, scen, task, i, pose, keep_path, pure=False)
            futures[fut] = (i, pose)
            return fut

        ac = as_completed([submit_next() for _ in range(min(window, len(queue)))], loop=client.loop)
        for fut in ac:
            i, pose = futures.pop(fut)
            try:
                res = fut.result()
            except Exception as exc:
                res = error_result(i, pose, f"dask: {type(exc).__name__}: {exc}")
            emit(res)
            if queue:
                ac.add(submit_next())
    finally:
        if futures:
            client.cancel(list(futures))
        client.close()


# --------------------------------------------------------------------------- summary


def _stats(values: list[float]) -> dict:
    if not values:
        return {"count": 0, "median": None, "p95": None, "max": None}
    a = np.asarray(values, dtype=float)
    return {
        "count": len(values),
        "median": round(float(np.median(a)), 6),
        "p95": round(float(np.percentile(a, 95)), 6),
        "max": round(float(a.max()), 6),
    }


def summarise(run: SweepRun) -> dict:
    """The sweep as data (``sweep_summary.json``): counts, success rates, timing and length statistics.

    ``success_rate`` is over all finished poses; ``success_rate_valid_starts``
    leaves out the starts that are themselves in collision (the paper's
    "spatially feasible" initial conditions).  Planning-time statistics are
    over the poses that were searched; path lengths over the successes.
    """
    rows = run.rows
    counts = dict.fromkeys(STATUSES, 0)
    for r in rows:
        counts[r["status"]] += 1
    done = len(rows)
    valid = done - counts["invalid_start"]
    times = [float(r["planning_time_s"]) for r in rows if r["status"] in PLANNED]
    times_ok = [float(r["planning_time_s"]) for r in rows if r["status"] == "success"]
    lengths = [float(r["path_length_m"]) for r in rows if r["status"] == "success"]
    return {
        "scenario": run.scenario.name,
        "definition": run.definition.as_dict(),
        "poses": len(run.poses),
        "finished": done,
        "complete": done == len(run.poses),
        "counts": counts,
        "success_rate": round(counts["success"] / done, 6) if done else None,
        "success_rate_valid_starts": round(counts["success"] / valid, 6) if valid else None,
        "planning_time_s": _stats(times),
        "planning_time_success_s": _stats(times_ok),
        "path_length_m": _stats(lengths),
        "limits": {
            "time_limit_s": run.scenario.planner.time_limit,
            "max_expansions": run.scenario.planner.max_expansions,
        },
        "run": {
            "planned_now": run.planned_now,
            "already_done": run.already_done,
            "other_rows_in_csv": run.other_rows,
            "workers": run.workers,
            "scheduler": run.scheduler,
            "wall_time_s": round(run.wall_time_s, 3),
        },
        "obstacle_repairs": run.scenario.map.repairs(),
        "hastar_version": __version__,
    }


def write_summary(run: SweepRun, summary: dict) -> Path:
    path = run.out_dir / SUMMARY_NAME
    atomic_write(path, json_text(summary))
    return path


def summary_lines(s: dict) -> list[str]:
    """The closing table for humans."""
    d = s["definition"]
    form = f"random, {d['samples']} samples, seed {d['seed']}" if d["mode"] == "random" else "grid"
    lines = [
        f"sweep {s['scenario']}: {s['finished']}/{s['poses']} poses ({form}; x {d['x']}, y {d['y']}, psi {d['psi']})"
    ]
    width = max(len(k) for k in STATUSES)
    for k, v in s["counts"].items():
        lines.append(f"  {k:<{width}}  {v:>7}")

    def pct(v):
        return "n/a" if v is None else f"{100 * v:.1f}%"

    lines.append(
        f"success rate        {pct(s['success_rate'])} of finished poses, "
        f"{pct(s['success_rate_valid_starts'])} of valid starts"
    )

    def trio(st):
        if not st["count"]:
            return "n/a"
        return f"median {st['median']:.3f} s, p95 {st['p95']:.3f} s, max {st['max']:.3f} s"

    lines.append(f"planning time       {trio(s['planning_time_s'])} ({s['planning_time_s']['count']} searched)")
    lines.append(f"  of successes      {trio(s['planning_time_success_s'])}")
    pl = s["path_length_m"]
    lines.append("median path length  " + ("n/a" if not pl["count"] else f"{pl['median']:.2f} m"))
    return lines
