"""Pictures of a saved plan: the paper's Figures 8-11 and the maneuver as an animated GIF (Fig. 10a).

Reads only a folder written by ``hastar plan`` (layout in :mod:`hastar_cli.io.folders`):
``scenario.yaml``, ``path.csv`` (or ``partial_path.csv``), ``steering.csv``,
``summary.json`` and ``branches.npz``.  The occupancy maps of Fig. 8 are rebuilt
from ``scenario.yaml`` with :func:`hastar_cli.planning.planner.build_world`, the code the
planner itself ran, so they are the maps the search used.  A folder made on
another machine therefore renders the same here.

Files written into the folder (all in the scenario frame, metres, equal axes):

* ``maneuver.gif`` -- Fig. 10a: the vehicle (body, rear axle, front wheels at
  the commanded steering angle) moving along the path, the rear-axle trace
  behind it, original obstacles dark, inflated regions lighter, the goal pose
  outlined, a caption with time, speed and steering angle.
* ``map.png`` -- Fig. 8: (a) original occupancy, (b) inflated regions,
  (c) the map the search used.
* ``primitives.png`` -- Fig. 9: every collision-free branch, the path on top.
* ``path.png`` -- Fig. 10b: rear-axle trajectory with footprints at regular
  intervals, start and goal.
* ``steering.png`` -- Fig. 11: steering angle over time (step plot), the
  steering limits dashed, reverse/forward stretches labelled.

A ``no_path`` plan renders what there is: the map, the branches explored, and
the best partial path, labelled as such.

This is the only module that imports matplotlib.  It uses the object-oriented
API with the Agg canvas -- no pyplot, no window, no change to the global
backend -- and draws the GIF's static background once, then only the moving
artists per frame (blitting into the canvas buffer).  The frames share one
palette and are encoded by Pillow (see :class:`GifEncoder`).
"""

from __future__ import annotations

import io
import json
import logging
import math
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch as PatchHandle
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.patches import Rectangle as RectanglePatch
from matplotlib.transforms import Bbox

from hastar_cli.errors import RenderError
from hastar_cli.geometry.vehicle import Vehicle
from hastar_cli.io.folders import (
    MAX_RUN_FILE_BYTES,
    PATH_HEADER,
    STEERING_HEADER,
    npz_array_bytes,
    open_run,
    parse_csv_table,
    write_files,
)
from hastar_cli.render.names import PICTURES as PICTURES  # re-exported: figures.PICTURES is public
from hastar_cli.render.names import REDRAWN, STILL_FORMATS, TRAJECTORY_STEM
from hastar_cli.render.names import STILLS as STILLS
from hastar_cli.render.names import picture_names as picture_names
from hastar_cli.scenario.loader import decode_text, parse_scenario
from hastar_cli.scenario.spec import Scenario, TrajectorySpec
from hastar_cli.trajectory import TRAJECTORY_HEADER


# The GIF's frames keep the lot's aspect by moving the data limits ("datalim"); matplotlib then logs at every
# draw that the fixed limits are ignored -- on stderr, through -q.  That is the intended behaviour: drop that one
# message (a logging record of matplotlib.axes._base), nothing else.
class _NoDatalimNote(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        return "to fulfill fixed data aspect with adjustable data limits" not in record.getMessage()


logging.getLogger("matplotlib.axes._base").addFilter(_NoDatalimNote())

# The names of the pictures (no matplotlib needed to know them): hastar_cli.render.names.


STATUSES = ("success", "no_path", "verification_failed")

#: GIF figure width in inches; the frame is ``round(GIF_WIDTH_IN * dpi)`` pixels wide.
GIF_WIDTH_IN = 6.4
_GIF_MARGINS_IN = {"left": 0.62, "right": 0.14, "bottom": 0.46, "top": 0.40}

# Colours: obstacles dark, inflated regions lighter, free space white (Fig. 8).
OBSTACLE = "#4a4a4a"
INFLATED = "#d4d4d4"
UNKNOWN_CELL = "#9c9c9c"  # a grid map's unknown cells (README "Grid maps")
FREE_SEARCH = "#d9f0d3"  # Fig. 6: the centerline must stay in the green free region
BRANCH = "#4f81bd"
PATH = "#d62728"
VEHICLE = "#1f5fa8"
WHEEL = "#1a1a1a"
GOAL = "#2b9e3f"
START = "#ff7f0e"
REVERSE_SHADE = "#fbe3c8"
FORWARD_SHADE = "#e2f0d9"
#: Path colours by driving direction (used when a maneuver drives both ways).
PATH_FORWARD = PATH
PATH_REVERSE = "#7b3294"

#: Text sizes of the stills (points): large enough for a report page at the default 8 in width.
FONT_PT, LABEL_PT = 11.0, 12.0
#: matplotlib settings while the stills (and sweep.png) are drawn; typed Any for rc_context's Literal keys.
STILL_RC: Any = {
    "font.size": FONT_PT,
    "axes.titlesize": 13,
    "axes.labelsize": LABEL_PT,
    "xtick.labelsize": 10.5,
    "ytick.labelsize": 10.5,
    "legend.fontsize": 10.5,
    "figure.titlesize": 13,
    "svg.hashsalt": "hastar",  # fixed element ids: the same plan gives the same SVG bytes
}


# --------------------------------------------------------------------------- options and inputs


@dataclass(frozen=True)
class RenderOptions:
    """How to draw.  ``fps`` frames per second of the GIF; ``frames`` GIF frames spanning the whole
    maneuver (one when the path has no duration); ``pause_s`` extra seconds on the last frame;
    ``dpi`` pixels per inch of every file (of the PNGs; SVG and PDF are vector but embed the raster maps
    at it); ``still_format`` the format of the stills: ``png``, ``svg`` or ``pdf``."""

    fps: int = 20
    dpi: int = 100
    frames: int = 80
    pause_s: float = 2.0
    still_format: str = "png"

    def __post_init__(self) -> None:
        checks = [
            (1 <= self.fps <= 50, f"fps {self.fps} is not within 1..50 (GIF frames last at least 20 ms)"),
            (10 <= self.dpi <= 600, f"dpi {self.dpi} is not within 10..600"),
            (2 <= self.frames <= 1000, f"frames {self.frames} is not within 2..1000"),
            (0.0 <= self.pause_s <= 60.0, f"pause {self.pause_s} s is not within 0..60 s"),
            (
                self.still_format in STILL_FORMATS,
                f"format {self.still_format!r} is not one of {', '.join(STILL_FORMATS)}",
            ),
        ]
        for ok, msg in checks:
            if not ok:
                raise RenderError(msg)

    @property
    def frame_ms(self) -> int:
        """Duration of one GIF frame; GIF stores centiseconds, so it is a multiple of 10 ms."""
        return 10 * max(2, round(100 / self.fps))

    @property
    def last_frame_ms(self) -> int:
        return self.frame_ms + 10 * round(self.pause_s * 100)


@dataclass(frozen=True)
class SavedPlan:
    """The contents of a plan's output folder, checked."""

    folder: Path
    scenario: Scenario
    summary: dict
    path_file: str
    path: np.ndarray  # (n, 6): t, x, y, psi, v, delta
    steering: np.ndarray  # (m, 5): index, t_start, t_end, delta, v
    branches: np.ndarray  # (B, S+1, 3): x, y, psi
    path_branches: np.ndarray  # (k,) indices into branches
    hashes: dict[str, str] | None = None  # the manifest's SHA-256s the files were read against
    trajectory: np.ndarray | None = None  # (n, 9) trajectory.csv (TRAJECTORY_HEADER), when the plan wrote one

    @property
    def motion(self) -> np.ndarray:
        """What the GIF animates, rows t, x, y, psi, v, delta: the trajectory's timing when there is one."""
        return self.path if self.trajectory is None else self.trajectory[:, [0, 1, 2, 3, 4, 6]]

    @property
    def status(self) -> str:
        return self.summary["status"]

    @property
    def partial(self) -> bool:
        return self.status != "success"

    @property
    def path_label(self) -> str:
        return {
            "success": "path",
            "no_path": "best partial path (no path found)",
            "verification_failed": "path (failed verification)",
        }[self.status]


def load_plan(folder: str | Path) -> SavedPlan:
    """Read and check a folder written by ``hastar plan``; every problem is a one-line RenderError
    (or the loader's ScenarioError for ``scenario.yaml``).  The folder must be provably one whole run
    (:func:`hastar_cli.io.folders.open_run`: an interrupted write is finished first, then every file must
    have the SHA-256 its manifest recorded), else :class:`~hastar_cli.io.folders.FolderNotWhole`."""
    folder = Path(folder)
    if not folder.exists():
        raise RenderError(f"{folder}: no such folder")
    if not folder.is_dir():
        raise RenderError(f"{folder}: not a folder (expected a folder written by `hastar plan`)")
    run = open_run(folder, optional=REDRAWN)  # the pictures are what render draws anew

    def raw(name: str, why: str = "") -> bytes:
        if not run.has(name):
            raise _missing(folder / name, why)
        data = run.read(name)
        limit = _TEXT_LIMITS.get(name)
        if limit is not None and len(data) > limit:  # bounds the parsing of a forged (re-hashed) folder
            raise RenderError(f"{folder / name}: larger than {limit // 2**20} MB; refusing to parse it")
        return data

    summary = _read_summary(folder / "summary.json", raw("summary.json"))
    scenario_src = str(folder / "scenario.yaml")
    scenario = parse_scenario(decode_text(raw("scenario.yaml"), scenario_src), scenario_src)
    status = summary["status"]
    path_file = "path.csv" if status == "success" else "partial_path.csv"
    path = _read_table(folder / path_file, raw(path_file, f"summary.json says status {status}"), PATH_HEADER)
    if len(path) > 1 and not np.all(np.diff(path[:, 0]) > 0):
        raise RenderError(f"{folder / path_file}: column t must increase strictly")
    steering = _read_table(folder / "steering.csv", raw("steering.csv"), STEERING_HEADER, allow_empty=True)
    branches, path_branches = _read_branches(folder / "branches.npz", raw("branches.npz"))
    trajectory = None
    if "trajectory" in summary:
        trajectory = _read_table(
            folder / "trajectory.csv", raw("trajectory.csv", "summary.json has a trajectory"), TRAJECTORY_HEADER
        )
        if len(trajectory) > 1 and not np.all(np.diff(trajectory[:, 0]) > 0):
            raise RenderError(f"{folder / 'trajectory.csv'}: column t must increase strictly")
    return SavedPlan(
        folder, scenario, summary, path_file, path, steering, branches, path_branches, run.hashes, trajectory
    )


#: Largest text files of a saved plan parsed (hastar writes a few kB to a few MB for a 1 MB scenario).
_TEXT_LIMITS = {"summary.json": 64 * 2**20, "scenario.yaml": 16 * 2**20}


def _missing(p: Path, why: str) -> RenderError:
    hint = f" ({why})" if why else f" (is {p.parent} a folder written by `hastar plan`?)"
    return RenderError(f"{p}: no such file{hint}")


def _read_summary(p: Path, raw: bytes) -> dict:
    try:
        data = json.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise RenderError(f"{p}: cannot read: {exc}") from None
    except (ValueError, RecursionError) as exc:
        raise RenderError(f"{p}: not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise RenderError(f"{p}: expected a JSON object")
    if data.get("status") not in STATUSES:
        raise RenderError(f"{p}: status must be one of {', '.join(STATUSES)}, found {data.get('status')!r}")
    return data


def _read_table(p: Path, raw: bytes, header: list[str], allow_empty: bool = False) -> np.ndarray:
    try:
        return parse_csv_table(raw.decode("utf-8"), header, allow_empty=allow_empty)
    except UnicodeDecodeError as exc:
        raise RenderError(f"{p}: cannot read: {exc}") from None
    except ValueError as exc:
        raise RenderError(f"{p}: {exc}") from None


def _read_branches(p: Path, raw: bytes) -> tuple[np.ndarray, np.ndarray]:
    try:
        declared = npz_array_bytes(raw)
        if declared > MAX_RUN_FILE_BYTES:  # checked from the headers: never allocated
            raise RenderError(f"{p}: its arrays would take {declared / 2**30:.3g} GiB in memory; refusing to load it")
        with np.load(io.BytesIO(raw), allow_pickle=False) as npz:
            missing = [k for k in ("samples", "path") if k not in npz.files]
            if missing:
                raise RenderError(f"{p}: missing array(s) {', '.join(missing)}")
            samples = np.asarray(npz["samples"], dtype=float)
            on_path = np.asarray(npz["path"])
    except RenderError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError, TypeError) as exc:
        raise RenderError(f"{p}: not a readable .npz archive: {exc}") from None
    if samples.ndim != 3 or samples.shape[2] != 3 or samples.shape[1] < 2:
        raise RenderError(f"{p}: samples must have shape (branches, samples >= 2, 3), found {samples.shape}")
    if not np.all(np.isfinite(samples)):
        raise RenderError(f"{p}: samples hold NaN or infinite values")
    if on_path.ndim != 1 or (on_path.size and not np.issubdtype(on_path.dtype, np.integer)):
        raise RenderError(f"{p}: path must be a 1-D array of branch indices")
    if on_path.size and (on_path.min() < 0 or on_path.max() >= len(samples)):
        raise RenderError(f"{p}: path refers to branches outside 0..{len(samples) - 1}")
    return samples, on_path.astype(np.int64)


# --------------------------------------------------------------------------- geometry helpers


def _place(pts: np.ndarray, pose) -> np.ndarray:
    """Vehicle-frame points (n, 2) placed at rear-axle pose (x, y, psi)."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return pts @ np.array([[c, s], [-s, c]]) + np.array([pose[0], pose[1]])


def _rect(length: float, width: float) -> np.ndarray:
    return np.array([[-length, -width], [length, -width], [length, width], [-length, width]]) / 2.0


def vehicle_shapes(vehicle: Vehicle, pose, delta: float) -> dict[str, np.ndarray]:
    """Outlines of the body, the four wheels (front ones turned by ``delta``) and both axles."""
    wl = min(0.25 * vehicle.wheelbase, 0.8)
    ww = 0.32 * wl
    yw = max(vehicle.half_width - 0.6 * ww, 0.5 * vehicle.half_width)
    wheel = _rect(wl, ww)
    cd, sd = math.cos(delta), math.sin(delta)
    front = wheel @ np.array([[cd, sd], [-sd, cd]])
    L = vehicle.wheelbase
    return {
        "body": _place(vehicle.corners(), pose),
        "wheel_fl": _place(front + [L, yw], pose),
        "wheel_fr": _place(front + [L, -yw], pose),
        "wheel_rl": _place(wheel + [0.0, yw], pose),
        "wheel_rr": _place(wheel + [0.0, -yw], pose),
        "rear_axle": _place(np.array([[0.0, -yw], [0.0, yw]]), pose),
        "front_axle": _place(np.array([[L, -yw], [L, yw]]), pose),
    }


def _footprints(vehicle: Vehicle, poses: np.ndarray) -> np.ndarray:
    return np.stack([_place(vehicle.corners(), p) for p in poses]) if len(poses) else np.zeros((0, 4, 2))


def _view(bounds, pts: np.ndarray, pad: float = 2.5) -> tuple[float, float, float, float]:
    """The whole map, unless the map is much larger than what happens on it (then that, padded)."""
    xmin, ymin, xmax, ymax = bounds
    if len(pts) == 0:
        return (xmin, ymin, xmax, ymax)
    lo = np.maximum(pts.min(axis=0) - pad, [xmin, ymin])
    hi = np.minimum(pts.max(axis=0) + pad, [xmax, ymax])
    span = np.maximum(hi - lo, 1e-9)
    if xmax - xmin <= 2.5 * span[0] and ymax - ymin <= 2.5 * span[1]:
        return (xmin, ymin, xmax, ymax)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def _interpolate(path: np.ndarray, t: float) -> tuple[np.ndarray, float, float, int]:
    """Pose at time ``t`` (linear between rows, heading unwrapped), the speed and steering applied
    then (a row's v, delta hold until the next row), and the index of the last row at or before t."""
    ts = path[:, 0]
    i = int(np.clip(np.searchsorted(ts, t, side="right") - 1, 0, len(path) - 1))
    if i >= len(path) - 1:
        return path[-1, 1:4].copy(), float(path[-1, 4]), float(path[-1, 5]), len(path) - 1
    f = (t - ts[i]) / (ts[i + 1] - ts[i])
    a, b = path[i, 1:4], path[i + 1, 1:4].copy()
    b[2] = a[2] + math.remainder(b[2] - a[2], 2 * math.pi)
    return a + f * (b - a), float(path[i, 4]), float(path[i, 5]), i


# --------------------------------------------------------------------------- shared drawing


class Scene:
    """What every picture of one saved plan shares: the rebuilt world (map, vehicle), the extents.

    ``view`` is what the GIF and path.png show, ``view_branches`` what primitives.png shows.
    """

    def __init__(self, saved: SavedPlan):
        from hastar_cli.planning.planner import build_world  # numpy/shapely only; no plotting in the core

        self.saved = saved
        self.sc = saved.scenario
        self.world = build_world(self.sc)
        # The footprint check tests the body against the original map; only the
        # paper's centerline check uses the inflated one.
        occ0 = self.world.occupancy
        self.footprint = getattr(self.sc.planner, "collision", "centerline") == "footprint"
        self.search_map = occ0.original if self.footprint else occ0.inflated
        self.vehicle = self.world.vehicle
        self.bounds = tuple(float(b) for b in self.sc.map.bounds)
        # A grid map is drawn as its image (Scene.grid_layer); its cells' rectangles would be thousands of patches.
        self.polygons = self.sc.map.drawn_polygons()
        self.grid = self.sc.map.grid  # scenario.gridmap.GridView or None
        occ = self.world.occupancy
        ny, nx = occ.inflated.shape
        res = occ.grid.resolution
        ox, oy = self.world.origin
        self.extent = (ox, ox + nx * res, oy, oy + ny * res)
        path = saved.path
        start, goal = self.sc.start.as_array(), self.sc.goal.as_array()
        self.goal = goal
        self.start = start
        pts = _footprints(self.vehicle, np.vstack([path[:, 1:4], start, goal])).reshape(-1, 2)
        self.view = _view(self.bounds, pts)
        if len(saved.branches):
            pts_b = np.concatenate([pts, saved.branches[:, :, :2].reshape(-1, 2)])
            self.view_branches = _view(self.bounds, pts_b)
        else:
            self.view_branches = self.view

    def duration(self) -> float:
        """Seconds the GIF spans: the trajectory's when there is one, else the path's."""
        m = self.saved.motion
        return float(m[-1, 0] - m[0, 0])

    def lot(self, ax, view, adjustable: str = "box") -> None:
        """Inflated regions (light raster, as the search saw them), obstacles (exact, dark), bounds."""
        ax.set_facecolor("white")
        occ = self.world.occupancy
        rgba = np.zeros(occ.inflated.shape + (4,), dtype=np.uint8)
        rgba[self.search_map] = _rgba(INFLATED)
        ax.imshow(rgba, origin="lower", extent=self.extent, interpolation="nearest", zorder=0)
        self.grid_layer(ax)
        if self.polygons:
            ax.add_collection(PolyCollection(self.polygons, facecolors=OBSTACLE, edgecolors="none", zorder=1))
        xmin, ymin, xmax, ymax = self.bounds
        ax.add_patch(RectanglePatch((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, lw=0.8, ec="black", zorder=1))
        _frame(ax, view, adjustable)

    def grid_layer(self, ax, zorder: float = 1) -> None:
        """A grid map's cells at its own resolution: occupied dark, unknown mid-gray (hatched by nothing: a
        plain tone), free left clear; rotated by the map's yaw about its origin."""
        if self.grid is None:
            return
        from matplotlib.transforms import Affine2D

        from hastar_cli.scenario.gridmap import OCCUPIED, UNKNOWN

        m = self.grid.map
        cells = m.cells
        rgba = np.zeros(cells.shape + (4,), dtype=np.uint8)
        rgba[cells == OCCUPIED] = _rgba(OBSTACLE)
        rgba[cells == UNKNOWN] = _rgba(UNKNOWN_CELL)
        rows, cols = cells.shape
        x0, y0, yaw = m.origin
        extent = (x0, x0 + cols * m.resolution, y0, y0 + rows * m.resolution)
        im = ax.imshow(rgba, origin="lower", extent=extent, interpolation="nearest", zorder=zorder)
        if yaw != 0.0:
            im.set_transform(Affine2D().rotate_around(x0, y0, yaw) + ax.transData)

    def lot_handles(self) -> list:
        """Legend entries for what :meth:`lot` draws: the obstacles and, for the centerline check, the
        inflated band the centerline must stay out of."""
        handles: list[Any] = [PatchHandle(fc=OBSTACLE, ec="none", label="obstacles")]
        if not self.footprint:
            r = self.world.occupancy.inflation_radius
            handles.append(PatchHandle(fc=INFLATED, ec="none", label=f"inflated (R = {r:.2f} m): centerline keeps out"))
        return handles

    def goal_outline(self, ax, **kw) -> None:
        fp = _place(self.vehicle.corners(), self.goal)
        ax.add_patch(PolygonPatch(fp, closed=True, fill=False, ec=GOAL, lw=1.4, ls="--", zorder=3, **kw))

    def start_goal_markers(self, ax) -> None:
        ax.plot(*self.start[:2], "o", color=START, ms=6, mec="black", mew=0.6, zorder=6, label="start")
        ax.plot(*self.goal[:2], "*", color=GOAL, ms=11, mec="black", mew=0.6, zorder=6, label="goal")


def _rgba(colour: str) -> list[int]:
    return [round(255 * c) for c in to_rgba(colour)]


def _frame(ax, view, adjustable: str = "box") -> None:
    xmin, ymin, xmax, ymax = view
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal", adjustable=adjustable)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def _canvas(fig: Figure) -> FigureCanvasAgg:
    """The Agg canvas :func:`_figure` attached (for blitting: copy_from_bbox, restore_region, buffer_rgba)."""
    canvas = fig.canvas
    assert isinstance(canvas, FigureCanvasAgg)
    return canvas


def _figure(width_in: float, height_in: float, dpi: int) -> Figure:
    fig = Figure(figsize=(width_in, height_in), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def _still_bytes(fig: Figure, dpi: int, fmt: str) -> bytes:
    """The figure as PNG, SVG or PDF bytes; no date or software stamp, so the same plan gives the same bytes."""
    buf = io.BytesIO()
    metadata = {"png": {"Software": None}, "svg": {"Date": None}, "pdf": {"CreationDate": None}}[fmt]
    fig.savefig(buf, format=fmt, dpi=dpi, metadata=metadata)
    return buf.getvalue()


def _axes_height(width_in: float, view, lo: float, hi: float) -> float:
    """Height (in) of an equal-aspect axes ``width_in`` wide showing ``view``, clamped to [lo, hi]."""
    xmin, ymin, xmax, ymax = view
    return float(np.clip(width_in * (ymax - ymin) / (xmax - xmin), lo, hi))


# Fixed layouts (inches) rather than constrained layout: the same look, half the drawing time.
_LEFT, _RIGHT, _TOP, _BOTTOM = 0.85, 0.25, 0.5, 0.6
#: Height of one row of the legend band under a figure, and the band's padding (inches).
_LEGEND_ROW, _LEGEND_PAD = 0.25, 0.2
_LEGEND = 0.42  # inches under the trajectory panels for their one-row legend


def _legend_height(entries: int, ncol: int) -> float:
    return _LEGEND_PAD + _LEGEND_ROW * max(1, -(-entries // ncol))


def _map_figure(view, dpi: int, legend_entries: int, ncol: int = 3, width_in: float = 8.0) -> tuple[Figure, Axes]:
    """One equal-aspect map axes sized to ``view``, with a legend band under it for ``legend_entries``."""
    aw = width_in - _LEFT - _RIGHT
    ah = _axes_height(aw, view, 2.0, 8.0)
    band = _legend_height(legend_entries, ncol)
    h = ah + _TOP + _BOTTOM + band
    fig = _figure(width_in, h, dpi)
    ax = fig.add_axes((_LEFT / width_in, (_BOTTOM + band) / h, aw / width_in, ah / h))
    return fig, ax


def _legend_below(fig: Figure, ax, ncol: int = 3, extra: list | None = None) -> None:
    """The figure's legend in the band under the axes: the axes' labelled artists, then ``extra``."""
    handles, labels = ax.get_legend_handles_labels()
    for h in extra or []:
        handles.append(h)
        labels.append(h.get_label())
    fig.legend(
        handles,
        labels,
        loc="lower center",
        bbox_to_anchor=(0.5, 0.0),
        ncol=ncol,
        frameon=False,
        borderaxespad=0.3,
        handlelength=1.6,
        columnspacing=1.2,
    )


def _title(scene: Scene, what: str) -> str:
    """``name: what``, and on a plan without a (verified) path, say so first."""
    name = scene.sc.name or "scenario"
    flag = {"no_path": "NO PATH FOUND: ", "verification_failed": "PATH FAILED VERIFICATION: "}.get(
        scene.saved.status, ""
    )
    return f"{name}: {flag}{what}"


def path_directions(path: np.ndarray) -> list[tuple[int, int, int]]:
    """Stretches of one driving direction in a path array: ``(i, j, sign)``, rows i..j (the row where the gear
    changes ends one stretch and starts the next); the sign of ``v`` of rows i..j-1."""
    n = len(path)
    if n < 2:
        return [(0, n - 1, 1 if n and path[0, 4] >= 0 else -1)] if n else []
    signs = np.where(path[:-1, 4] < 0, -1, 1)
    runs, start = [], 0
    for i in range(1, n - 1):
        if signs[i] != signs[start]:
            runs.append((start, i, int(signs[start])))
            start = i
    runs.append((start, n - 1, int(signs[start])))
    return runs


def _draw_path(ax, path: np.ndarray, *, lw: float, ls: str, label: str, zorder: int = 4) -> None:
    """The rear-axle trajectory: one colour when it drives one way, else coloured by direction, with the
    gear changes marked."""
    runs = path_directions(path)
    if len({sign for _, _, sign in runs}) < 2:
        ax.plot(path[:, 1], path[:, 2], color=PATH, lw=lw, ls=ls, zorder=zorder, label=label)
        return
    seen: set[int] = set()
    for i, j, sign in runs:
        word = "forward" if sign > 0 else "reverse"
        ax.plot(
            path[i : j + 1, 1],
            path[i : j + 1, 2],
            color=PATH_FORWARD if sign > 0 else PATH_REVERSE,
            lw=lw,
            ls=ls,
            zorder=zorder,
            label=None if sign in seen else f"{label}, {word}",
        )
        seen.add(sign)
    cusps = np.array([path[i, 1:3] for i, _, _ in runs[1:]])
    ax.plot(
        cusps[:, 0],
        cusps[:, 1],
        "D",
        color="white",
        mec="black",
        mew=0.9,
        ms=5.5,
        zorder=zorder + 1,
        label=f"gear change ({len(cusps)})",
    )


# --------------------------------------------------------------------------- Fig. 8, 9, 10b, 11


def _map_panels(scene: Scene) -> list[tuple[str, list, str]]:
    """Fig. 8's three panels: (title, [(mask, colour), ...] painted in order, colour of the free cells)."""
    occ = scene.world.occupancy
    band = occ.inflated & ~occ.original
    return [
        ("(a) original occupancy map", [(occ.original, OBSTACLE)], "white"),
        (
            f"(b) inflated regions (R = {occ.inflation_radius:.3f} m)",
            [(band, INFLATED), (occ.original, OBSTACLE)],
            "white",
        ),
        (
            "(c) map used by the search" + ("\n(footprint check: original map)" if scene.footprint else ""),
            [(scene.search_map, "#000000")],
            FREE_SEARCH,
        ),
    ]


def _raster(shape: tuple[int, int], layers: list, free: str) -> np.ndarray:
    rgba = np.empty(shape + (4,), dtype=np.uint8)
    rgba[...] = _rgba(free)
    for mask, colour in layers:
        rgba[mask] = _rgba(colour)
    return rgba


def _map_legend_handles(scene: Scene) -> list:
    occ = scene.world.occupancy
    handles = [
        PatchHandle(fc=OBSTACLE, ec="black", lw=0.4, label="occupied (original)"),
        PatchHandle(fc=INFLATED, ec="black", lw=0.4, label=f"inflated band (R = {occ.inflation_radius:.3f} m)"),
        PatchHandle(fc="#000000", ec="black", lw=0.4, label="occupied for the search"),
        PatchHandle(fc=FREE_SEARCH, ec="black", lw=0.4, label="free for the search"),
    ]
    return handles


def figure_map(scene: Scene, dpi: int) -> Figure:
    """Fig. 8: (a) original occupancy, (b) inflated regions, (c) the map the search used."""
    occ = scene.world.occupancy
    width, gap = 13.0, 0.3
    aw = (width - _LEFT - _RIGHT - 2 * gap) / 3
    ah = _axes_height(aw, scene.bounds, 1.5, 6.0)
    top, band = 0.85, _legend_height(6, 6)
    h = ah + top + _BOTTOM + band
    fig = _figure(width, h, dpi)
    axes = []
    for k, (title, layers, free) in enumerate(_map_panels(scene)):
        ax = fig.add_axes(((_LEFT + k * (aw + gap)) / width, (_BOTTOM + band) / h, aw / width, ah / h))
        ax.imshow(
            _raster(occ.inflated.shape, layers, free), origin="lower", extent=scene.extent, interpolation="nearest"
        )
        _frame(ax, scene.bounds)
        ax.set_title(title, fontsize=LABEL_PT)
        if k:
            ax.set_ylabel("")
            ax.tick_params(labelleft=False)
        axes.append(ax)
    scene.start_goal_markers(axes[2])
    _legend_below(fig, axes[2], ncol=6, extra=_map_legend_handles(scene))
    fig.suptitle(
        _title(scene, f"binary occupancy map, {occ.grid.resolution:g} m cells (Fig. 8)"), y=1.0 - 0.12 / h, va="top"
    )
    return fig


def _branches(ax, branches: np.ndarray) -> None:
    if len(branches):
        ax.add_collection(
            LineCollection(
                list(branches[:, :, :2]),
                colors=BRANCH,
                linewidths=0.6,
                alpha=0.75,
                zorder=2,
                label=f"collision-free branches ({len(branches)})",
            )
        )
        ax.plot(branches[:, -1, 0], branches[:, -1, 1], ".", color=BRANCH, ms=2.0, zorder=2)


def _legend_entries(scene: Scene, base: int) -> int:
    """How many legend entries a map figure gets: ``base`` of its own, the lot's, and two more (a direction,
    the gear changes) when the path drives both ways."""
    both = len({sign for _, _, sign in path_directions(scene.saved.path)}) > 1
    return base + len(scene.lot_handles()) + (2 if both else 0)


def figure_primitives(scene: Scene, dpi: int) -> Figure:
    """Fig. 9: every collision-free motion-primitive branch the search generated; the path on top."""
    saved = scene.saved
    view = scene.view_branches
    fig, ax = _map_figure(view, dpi, _legend_entries(scene, 5))
    scene.lot(ax, view)
    _branches(ax, saved.branches)
    _draw_path(
        ax,
        saved.path,
        lw=2.2,
        ls="--" if saved.partial else "-",
        label=f"{saved.path_label}, {len(saved.steering)} actions",
    )
    scene.goal_outline(ax, label="goal pose")
    scene.start_goal_markers(ax)
    exp = saved.summary.get("expansions")
    extra = f", {exp} expansions" if isinstance(exp, int) else ""
    ax.set_title(_title(scene, f"motion-primitive branches{extra} (Fig. 9)"), wrap=True)
    _legend_below(fig, ax, extra=scene.lot_handles())
    return fig


def footprint_times(duration: float, primitive_s: float, max_count: int = 25) -> np.ndarray:
    """Times of the footprints in path.png: every primitive duration, at most ``max_count``, plus the end."""
    if duration <= 0:
        return np.zeros(1)
    step = max(primitive_s, duration / (max_count - 1))
    ts = np.arange(0.0, duration, step)
    if duration - ts[-1] > 0.25 * step:
        ts = np.append(ts, duration)
    else:
        ts[-1] = duration
    return ts


def _footprint_trail(ax, scene: Scene) -> None:
    """The vehicle at every primitive duration (at most 25), the last one stronger."""
    p = scene.saved.path
    ts = footprint_times(scene.duration(), scene.sc.planner.duration)
    poses = np.array([_interpolate(p, p[0, 0] + t)[0] for t in ts])
    fps = _footprints(scene.vehicle, poses)
    every = ts[1] - ts[0] if len(ts) > 1 else 0.0
    ax.add_collection(
        PolyCollection(
            list(fps),
            facecolors=(0.12, 0.37, 0.66, 0.07),
            edgecolors=VEHICLE,
            linewidths=0.8,
            zorder=3,
            label=f"vehicle every {every:.2g} s" if len(ts) > 1 else "vehicle",
        )
    )
    ax.add_patch(PolygonPatch(fps[-1], closed=True, fc=(0.12, 0.37, 0.66, 0.25), ec=VEHICLE, lw=1.4, zorder=3))


def figure_path(scene: Scene, dpi: int) -> Figure:
    """Fig. 10b: the rear-axle trajectory, the vehicle at regular intervals, start and goal."""
    saved = scene.saved
    p = saved.path
    view = scene.view
    fig, ax = _map_figure(view, dpi, _legend_entries(scene, 5))
    scene.lot(ax, view)
    _footprint_trail(ax, scene)
    _draw_path(
        ax,
        p,
        lw=2.0,
        ls="--" if saved.partial else "-",
        label=f"rear-axle trajectory ({saved.path_label})" if saved.partial else "rear-axle trajectory",
    )
    scene.goal_outline(ax, label="goal pose")
    scene.start_goal_markers(ax)
    length = float(np.hypot(np.diff(p[:, 1]), np.diff(p[:, 2])).sum())
    ax.set_title(
        _title(scene, f"rear-axle trajectory, {length:.2f} m in {scene.duration():.1f} s (Fig. 10b)"), wrap=True
    )
    _legend_below(fig, ax, extra=scene.lot_handles())
    return fig


def direction_runs(steering: np.ndarray) -> list[tuple[float, float, int]]:
    """Contiguous stretches of one driving direction: (t_start, t_end, sign of v)."""
    runs: list[tuple[float, float, int]] = []
    for _, t0, t1, _, v in steering:
        sign = 1 if v > 0 else -1
        if runs and runs[-1][2] == sign and abs(runs[-1][1] - t0) < 1e-9:
            runs[-1] = (runs[-1][0], t1, sign)
        else:
            runs.append((t0, t1, sign))
    return runs


#: Axes of steering.png: width and height in inches (the figure is 8 in wide).
_STEER_W, _STEER_H = 8.0 - 2 * _LEFT, 2.8


def _shade_directions(ax, runs: list[tuple[float, float, int]], t_end: float, lim: float) -> None:
    """Reverse stretches shaded (and forward ones, when both occur), each named where its name fits."""
    both = len({sign for _, _, sign in runs}) > 1
    labelled: set[int] = set()
    size = FONT_PT - 1
    char_in = 0.6 * size / 72  # a generous average glyph width, inches
    for t0, t1, sign in runs:
        word = "reverse" if sign < 0 else "forward"
        if sign < 0 or both:
            ax.axvspan(
                t0,
                t1,
                color=REVERSE_SHADE if sign < 0 else FORWARD_SHADE,
                lw=0,
                zorder=0,
                label=None if sign in labelled else f"{word} (v {'<' if sign < 0 else '>'} 0)",
            )
            labelled.add(sign)
        run_in = (min(t1, t_end) - max(t0, 0.0)) / t_end * _STEER_W
        text = (
            word
            if run_in > char_in * (len(word) + 1)
            else ({"forward": "fwd", "reverse": "rev"}[word] if run_in > char_in * 4 else "")
        )
        if text:  # inside its own stretch: never clipped by the axes or drawn over a neighbour's
            ax.text(
                (t0 + t1) / 2,
                1.27 * lim,
                text,
                ha="center",
                va="top",
                fontsize=size,
                clip_on=True,
                color="#8a5a00" if sign < 0 else "#2b5f2b",
            )


def _steering_curve(ax, st: np.ndarray, lim: float) -> None:
    if len(st):
        edges = np.append(st[:, 1], st[-1, 2])
        ax.stairs(st[:, 3], edges, baseline=None, color=VEHICLE, lw=2.0, zorder=3, label="steering angle δ")
    else:
        ax.text(
            0.5,
            0.5,
            "no steering inputs: the search never left the start",
            transform=ax.transAxes,
            ha="center",
            va="center",
        )
    for sgn in (1, -1):
        ax.axhline(
            sgn * lim,
            color="#555555",
            ls="--",
            lw=1.0,
            zorder=2,
            label=f"steering limits ±{lim:g} rad" if sgn > 0 else None,
        )
    ax.axhline(0.0, color="#999999", lw=0.5, zorder=1)


def figure_steering(scene: Scene, dpi: int) -> Figure:
    """Fig. 11: the front-wheel steering angle over time, the limits dashed, directions labelled."""
    saved = scene.saved
    st = saved.steering
    lim = scene.sc.planner.max_steer
    width = 8.0
    runs = direction_runs(st)
    signs = {sign for _, _, sign in runs}
    shaded = len(signs) if len(signs) > 1 else int(-1 in signs)  # reverse always, forward when both occur
    band = _legend_height(2 + shaded, 4)
    h = _STEER_H + _TOP + _BOTTOM + band
    fig = _figure(width, h, dpi)
    ax = fig.add_axes((_LEFT / width, (_BOTTOM + band) / h, _STEER_W / width, _STEER_H / h))
    t_end = float(st[-1, 2]) if len(st) else max(scene.duration(), 1.0)
    _shade_directions(ax, runs, t_end, lim)
    _steering_curve(ax, st, lim)
    ax.set_xlim(0.0, t_end)
    ax.set_ylim(-1.3 * lim, 1.3 * lim)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("δ (rad)")
    sec = ax.secondary_yaxis("right", functions=(np.degrees, np.radians))
    sec.set_ylabel("δ (deg)")
    what = f"front-wheel steering angle, {len(st)} actions"
    if saved.partial:
        what += f" of the {saved.path_label.split(' (')[0]}"
    ax.set_title(_title(scene, what + " (Fig. 11)"), wrap=True)
    _legend_below(fig, ax, ncol=4)
    return fig


def figure_trajectory(scene: Scene, dpi: int) -> Figure:
    """The trajectory (beyond the paper): v, a, delta and delta_rate over time, the limits dashed, the gear
    changes marked, reverse shaded."""
    saved = scene.saved
    tr = saved.trajectory
    assert tr is not None
    spec = saved.scenario.trajectory or TrajectorySpec()
    t, v, delta, gear = tr[:, 0], tr[:, 4], tr[:, 6], tr[:, 8]
    dt = np.diff(t)
    # a and delta_rate as the rows drive them (constant over each step, drawn as steps)
    acc = np.diff(v) / dt
    rate = np.diff(delta) / dt
    panels = [
        ("v (m/s)", "line", v, spec.max_speed),
        ("a (m/s²)", "steps", acc, spec.max_acceleration),
        ("δ (rad)", "steps", delta[:-1], scene.sc.planner.max_steer),
        ("δ̇ (rad/s)", "steps", rate, spec.max_steering_rate),
    ]
    width, ah, gap = 8.0, 1.55, 0.12
    h = _TOP + _BOTTOM + _LEGEND + len(panels) * ah + (len(panels) - 1) * gap
    fig = _figure(width, h, dpi)
    shifts = t[1:][gear[1:] != gear[:-1]]
    axes = []
    for k, (label, kind, values, lim) in enumerate(panels):
        bottom = _BOTTOM + _LEGEND + (len(panels) - 1 - k) * (ah + gap)
        ax = fig.add_axes((_LEFT / width, bottom / h, (width - _LEFT - _RIGHT) / width, ah / h))
        axes.append(ax)
        rev = gear < 0
        starts = np.nonzero(rev & ~np.r_[False, rev[:-1]])[0]
        ends = np.nonzero(rev & ~np.r_[rev[1:], False])[0]
        for i0, i1 in zip(starts, ends):
            ax.axvspan(
                t[i0],
                t[i1],
                color=REVERSE_SHADE,
                lw=0,
                zorder=0,
                label="reverse" if k == 0 and i0 == starts[0] else None,
            )
        if kind == "line":
            ax.plot(t, values, color=VEHICLE, lw=1.6, zorder=3, label="trajectory")
        else:
            ax.stairs(values, t, baseline=None, color=VEHICLE, lw=1.4, zorder=3)
        for sgn in (1, -1):
            ax.axhline(
                sgn * lim, color="#555555", ls="--", lw=1.0, zorder=2, label="limits" if k == 0 and sgn > 0 else None
            )
        for j, ts in enumerate(shifts):
            ax.axvline(ts, color=PATH, lw=1.0, ls=":", zorder=2, label="gear change" if k == 0 and j == 0 else None)
        ax.axhline(0.0, color="#999999", lw=0.5, zorder=1)
        ax.set_xlim(float(t[0]), float(t[-1]))
        ax.set_ylim(-1.25 * lim, 1.25 * lim)
        ax.set_ylabel(label, fontsize=9)
        ax.tick_params(labelsize=8)
        if k < len(panels) - 1:
            ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel("t (s)")
    smoothed = sum(1 for s_ in saved.summary.get("trajectory", {}).get("segments", []) if s_.get("smoothed"))
    n_seg = len(saved.summary.get("trajectory", {}).get("segments", []))
    axes[0].set_title(
        _title(scene, f"trajectory: {float(t[-1] - t[0]):.2f} s, {smoothed} of {n_seg} gear segments smoothed"),
        fontsize=11,
    )
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    return fig


# --------------------------------------------------------------------------- Fig. 10a: the GIF


def gif_frame_size(view, dpi: int) -> tuple[int, int]:
    """(width, height) in pixels of the GIF's frames for a given view (xmin, ymin, xmax, ymax)."""
    w_px, h_px, _ = _gif_layout(view, dpi)
    return w_px, h_px


def _gif_layout(view, dpi: int) -> tuple[int, int, tuple[float, float, float, float]]:
    m = _GIF_MARGINS_IN
    aw = GIF_WIDTH_IN - m["left"] - m["right"]
    xmin, ymin, xmax, ymax = view
    ah = float(np.clip(aw * (ymax - ymin) / (xmax - xmin), 1.5, 7.0))
    h_in = ah + m["bottom"] + m["top"]
    w_px, h_px = round(GIF_WIDTH_IN * dpi), round(h_in * dpi)
    rect = (m["left"] / GIF_WIDTH_IN, m["bottom"] / h_in, aw / GIF_WIDTH_IN, ah / h_in)
    return w_px, h_px, rect


def gif_times(duration: float, frames: int) -> np.ndarray:
    """Frame times spanning the whole maneuver, ``frames`` of them; fewer when the maneuver is
    shorter than ``frames`` hundredths of a second (the caption's resolution: identical frames
    would be merged by the GIF writer), a single one when it has no duration."""
    if duration <= 0:
        return np.zeros(1)
    return np.linspace(0.0, duration, min(frames, max(2, int(duration * 100) + 1)))


class Caption:
    """The GIF's caption: ``t = 4.82 s    v = -1.00 m/s    δ = +0.750 rad (+43.0°)``.

    Drawing text is most of a frame's cost, so the labels are part of the
    static background and each number is its own monospace text, redrawn (over
    its own saved patch of background) only when its digits change: the time
    every frame, the speed and steering only when the action changes.
    """

    LABELS = ("t = ", " s    v = ", " m/s    δ = ", " rad (", "°)")

    def __init__(self, fig: Figure, x: float, y: float, duration: float, max_speed: float, fontsize: float = 9):
        """``x``, ``y``: the caption's left end and baseline in figure pixels."""
        self.fig = fig
        self.widths = (len(f"{duration:.2f}"), len(f"{-abs(max_speed):+.2f}"), 6, 5)
        w_px, h_px = fig.canvas.get_width_height()
        props: dict[str, Any] = {"ha": "left", "va": "baseline", "fontsize": fontsize, "family": "monospace"}
        template = "".join(lab + " " * w for lab, w in zip(self.LABELS, self.widths + (0,)))
        static = fig.text(x / w_px, y / h_px, template, **props)
        renderer = _canvas(fig).get_renderer()
        advance = renderer.get_text_width_height_descent("0" * 64, static.get_fontproperties(), ismath=False)[0] / 64
        em = fontsize * fig.dpi / 72.0
        self.fields = []
        self.boxes = []
        col = 0
        for lab, w in zip(self.LABELS, self.widths):
            col += len(lab)
            x0 = x + col * advance
            self.fields.append(fig.text(x0 / w_px, y / h_px, "", animated=True, **props))
            self.boxes.append((x0 - 2, y - 0.4 * em, x0 + w * advance + 2, y + 1.1 * em))
            col += w
        self.shown: list[str | None] = [None] * len(self.fields)
        self.patches: list = []

    def values(self, t: float, v: float, delta: float) -> tuple[str, ...]:
        wt, wv, wd, wg = self.widths
        return (f"{t:{wt}.2f}", f"{v:+{wv}.2f}", f"{delta:+{wd}.3f}", f"{math.degrees(delta):+{wg}.1f}")

    def text(self, t: float, v: float, delta: float) -> str:
        """The whole caption as one string (what a reader sees)."""
        return "".join(lab + val for lab, val in zip(self.LABELS, self.values(t, v, delta) + ("",)))

    def save_background(self) -> None:
        """Keep the background under each number (call after the static drawing)."""
        self.patches = [_canvas(self.fig).copy_from_bbox(Bbox.from_extents(*b)) for b in self.boxes]
        self.shown = [None] * len(self.fields)

    def draw(self, t: float, v: float, delta: float) -> None:
        for k, value in enumerate(self.values(t, v, delta)):
            if value != self.shown[k]:
                _canvas(self.fig).restore_region(self.patches[k])
                self.fields[k].set_text(value)
                self.fig.draw_artist(self.fields[k])
                self.shown[k] = value


class _GifActors:
    """The GIF's moving artists: the rear-axle trace, the body, four wheels, two axles, the rear-axle dot."""

    def __init__(self, ax):
        self.trace = Line2D([], [], color=PATH, lw=1.8, zorder=4)
        self.body = PolygonPatch(
            np.zeros((4, 2)), closed=True, fc=(0.12, 0.37, 0.66, 0.35), ec=VEHICLE, lw=1.3, zorder=5
        )
        self.wheels = {
            k: PolygonPatch(np.zeros((4, 2)), closed=True, fc=WHEEL, ec=WHEEL, lw=0.5, zorder=6)
            for k in ("wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr")
        }
        self.axles = {k: Line2D([], [], color=WHEEL, lw=1.2, zorder=6) for k in ("rear_axle", "front_axle")}
        self.axle_dot = Line2D([], [], marker="o", ms=3.5, color=PATH, mec="black", mew=0.5, zorder=7)
        self.all = [self.trace, self.body, *self.wheels.values(), *self.axles.values(), self.axle_dot]
        for a in self.all:
            if isinstance(a, Line2D):
                ax.add_line(a)
            else:
                ax.add_patch(a)
            a.set_animated(True)

    def pose(self, vehicle: Vehicle, path: np.ndarray, i: int, pose: np.ndarray, delta: float) -> None:
        """Move everything to ``pose`` (steering ``delta``), the trace through rows 0..i and the pose."""
        shapes = vehicle_shapes(vehicle, pose, delta)
        self.trace.set_data(np.append(path[: i + 1, 1], pose[0]), np.append(path[: i + 1, 2], pose[1]))
        self.body.set_xy(shapes["body"])
        for name, patch in self.wheels.items():
            patch.set_xy(shapes[name])
        for name, line in self.axles.items():
            line.set_data(shapes[name][:, 0], shapes[name][:, 1])
        self.axle_dot.set_data([pose[0]], [pose[1]])


def _gif_background(scene: Scene, ax) -> None:
    """What every frame shares: the lot, the goal, the path still to drive (faint), a no-path label."""
    saved = scene.saved
    p = saved.path
    scene.lot(ax, scene.view, adjustable="datalim")
    ax.tick_params(labelsize=8)
    ax.xaxis.label.set_size(9)
    ax.yaxis.label.set_size(9)
    scene.goal_outline(ax)
    ax.plot(p[:, 1], p[:, 2], color=PATH, lw=0.8, alpha=0.25, ls=":", zorder=2)  # where it will go
    if saved.partial:
        ax.text(
            0.015,
            0.985,
            saved.path_label,
            transform=ax.transAxes,
            ha="left",
            va="top",
            fontsize=8,
            color=PATH,
            bbox={"fc": "white", "ec": PATH, "lw": 0.6, "pad": 2.0},
            zorder=7,
        )


def _check_gif_size(saved: SavedPlan, n_frames: int, w_px: int, h_px: int) -> None:
    if n_frames * w_px * h_px > MAX_GIF_PIXELS:
        mb = n_frames * w_px * h_px * GifEncoder.BYTES_PER_PIXEL / 1e6
        raise RenderError(
            f"{saved.folder / 'maneuver.gif'}: {n_frames} frames of {w_px}x{h_px} px would need "
            f"about {mb:.0f} MB; lower --dpi or --frames"
        )


def render_gif(scene: Scene, options: RenderOptions, progress: Callable[[int, int], None] | None = None) -> bytes:
    """Fig. 10a as GIF bytes: static background drawn once, moving artists blitted per frame."""
    p = scene.saved.motion  # the trajectory's timing when there is one
    dpi = options.dpi
    w_px, h_px, rect = _gif_layout(scene.view, dpi)
    # A hair over the pixel count so Agg's truncation to whole pixels gives exactly w_px x h_px.
    fig = _figure((w_px + 0.01) / dpi, (h_px + 0.01) / dpi, dpi)
    canvas = _canvas(fig)
    ax = fig.add_axes(rect)
    _gif_background(scene, ax)
    actors = _GifActors(ax)
    # Monospace, left-aligned, fixed-width numbers: the caption does not jitter from frame to frame.
    cap = Caption(fig, rect[0] * w_px, h_px - 0.26 * dpi, scene.duration(), float(np.abs(p[:, 4]).max()))
    times = gif_times(scene.duration(), options.frames)
    _check_gif_size(scene.saved, len(times), w_px, h_px)
    canvas.draw()
    # Only the map and the numbers change: restore just those parts of the background per frame.
    background = canvas.copy_from_bbox(Bbox.from_extents(*ax.bbox.padded(2).extents))
    cap.save_background()
    t0 = float(p[0, 0])
    gif = GifEncoder(len(times))
    for k, t in enumerate(times):
        pose, v, delta, i = _interpolate(p, t0 + t)
        actors.pose(scene.vehicle, p, i, pose, delta)
        canvas.restore_region(background)
        for a in actors.all:
            fig.draw_artist(a)
        cap.draw(t, v, delta)
        frame = np.asarray(canvas.buffer_rgba()).view("<u4")[:, :, 0]
        if frame.shape != (h_px, w_px):  # pragma: no cover - a matplotlib change would show here
            raise RenderError(f"internal: GIF frame is {frame.shape[1]}x{frame.shape[0]}, expected {w_px}x{h_px}")
        gif.add(frame)
        if progress is not None:
            progress(k + 1, len(times))
    return gif.encode([options.frame_ms] * (len(times) - 1) + [options.last_frame_ms])


class GifEncoder:
    """Collects frames and encodes them as a looping GIF with one shared 256-colour palette.

    Frames arrive as (h, w) uint32 arrays: each pixel's R, G, B, A bytes in
    memory order (Agg's RGBA buffer viewed as little-endian uint32).  Each is
    kept only as a 15-bit colour-cube code per pixel (5 bits a channel), plus
    the exact colours of three sample frames (first, middle, last), from which
    the palette is the most frequent colours: the flat map colours exactly, then
    anti-aliasing shades.  A cube cell holding a palette colour maps to it;
    every other cell that occurs maps to the palette colour nearest its centre.

    Encoded with Pillow, the library imageio itself uses for GIF, because
    imageio's writer takes only RGB (or palette-less) arrays and Pillow then
    quantizes every frame on its own: about ten times slower here and twice the
    file size.  A shared palette also lets Pillow store only the rectangle that
    changed from one frame to the next.
    """

    BITS = 5
    #: bytes kept per pixel of every frame (cube code) plus Pillow's palette image
    BYTES_PER_PIXEL = 3

    def __init__(self, n_frames: int):
        self.sample_at = set(np.linspace(0, n_frames - 1, min(n_frames, 3)).round().astype(int).tolist())
        self.codes: list[np.ndarray] = []
        self.samples: list[np.ndarray] = []

    @classmethod
    def cube(cls, px: np.ndarray) -> np.ndarray:
        """R | G << b | B << 2b of each channel's top b bits (b = BITS), as uint16."""
        b, shift = cls.BITS, 8 - cls.BITS
        mask = (1 << b) - 1
        px = px.astype(np.uint32, copy=False)
        return (
            ((px >> shift) & mask)
            | ((px >> (8 + shift - b)) & (mask << b))
            | ((px >> (16 + shift - 2 * b)) & (mask << 2 * b))
        ).astype(np.uint16)

    def add(self, frame: np.ndarray) -> None:
        if len(self.codes) in self.sample_at:
            self.samples.append(frame.copy())
        self.codes.append(self.cube(frame))

    def palette(self) -> tuple[np.ndarray, np.ndarray]:
        """The palette (256, 3) uint8 and the lookup table cube code -> palette index."""
        b, shift = self.BITS, 8 - self.BITS
        mask = (1 << b) - 1
        colours, counts = np.unique(np.stack(self.samples) & 0xFFFFFF, return_counts=True)
        top = colours[np.argsort(counts, kind="stable")[::-1][:256]]
        pal = np.stack([top & 255, (top >> 8) & 255, (top >> 16) & 255], axis=1).astype(np.int32)
        seen = np.zeros(1 << 3 * b, dtype=np.int64)
        for c in self.codes:
            seen += np.bincount(c.ravel(), minlength=1 << 3 * b)
        cells = np.flatnonzero(seen)
        centres = np.stack([cells & mask, (cells >> b) & mask, (cells >> 2 * b) & mask], axis=1) << shift
        centres += (1 << shift) // 2
        lut = np.zeros(1 << 3 * b, dtype=np.uint8)
        for i in range(0, len(cells), 2048):  # bounded memory: 2048 x 256 distances at a time
            c = centres[i : i + 2048]
            lut[cells[i : i + 2048]] = ((c[:, None, :] - pal[None]) ** 2).sum(axis=2).argmin(axis=1)
        lut[self.cube(top[::-1])] = np.arange(len(top) - 1, -1, -1)  # the most frequent wins a shared cell
        full = np.zeros((256, 3), dtype=np.uint8)
        full[: len(pal)] = pal
        return full, lut

    def encode(self, durations_ms: list[int]) -> bytes:
        from PIL import Image

        palette, lut = self.palette()
        images = []
        for c in self.codes:
            im = Image.fromarray(lut[c], mode="P")
            im.putpalette(palette.tobytes())
            images.append(im)
        buf = io.BytesIO()
        images[0].save(
            buf, format="GIF", save_all=True, append_images=images[1:], duration=durations_ms, loop=0, disposal=1
        )
        return buf.getvalue()


#: Largest GIF (frames x pixels per frame) we agree to hold in memory (about 1.5 GB).
MAX_GIF_PIXELS = 500_000_000


# --------------------------------------------------------------------------- entry points


def render_files(
    saved: SavedPlan, options: RenderOptions = RenderOptions(), progress: Callable[[int, int], None] | None = None
) -> dict[str, bytes]:
    """File name -> bytes for every picture of ``saved`` (see :func:`picture_names`).  Writes nothing.

    ``progress(done, total)`` is called after each GIF frame and each still.
    """
    import matplotlib

    scene = Scene(saved)
    dpi, fmt = options.dpi, options.still_format
    stills = (
        ("map", figure_map),
        ("primitives", figure_primitives),
        ("path", figure_path),
        ("steering", figure_steering),
    ) + (((TRAJECTORY_STEM, figure_trajectory),) if saved.trajectory is not None else ())
    report = progress or (lambda done, total: None)
    total = len(gif_times(scene.duration(), options.frames)) + len(stills)
    files = {"maneuver.gif": render_gif(scene, options, lambda k, n: report(k, total))}
    with matplotlib.rc_context(STILL_RC):
        for i, (stem, build) in enumerate(stills, start=total - len(stills) + 1):
            files[f"{stem}.{fmt}"] = _still_bytes(build(scene, dpi), dpi, fmt)
            report(i, total)
    return files


def render_folder(
    folder: str | Path, options: RenderOptions = RenderOptions(), progress: Callable[[int, int], None] | None = None
) -> list[str]:
    """Draw every picture of the plan saved in ``folder`` into it (whole files or none); the
    pictures join the folder's manifest.  Returns the names written."""
    saved = load_plan(folder)
    files = render_files(saved, options, progress)
    # Refused if another command replaced the plan while these were drawn: never pictures of another run.
    write_files(Path(folder), files, merge=True, expect=saved.hashes)
    return list(files)
