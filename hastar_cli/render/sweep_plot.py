"""``sweep.png``: the lot with every start pose as an arrow coloured by outcome, and planning times.

Drawing only: reads the rows :mod:`hastar_cli.sweep.runner` wrote; the sweep itself never imports this.  A grid
sweep over a few headings gets one lot panel per heading (arrows of different headings at one position would
hide each other); a random sweep, or a grid of many headings, one panel with every pose.  The legend sits
under the panels, outside the lot.  Styled like the plan's pictures (:mod:`hastar_cli.render.figures`): the same
obstacle colour, text sizes and object-oriented Agg canvas (no pyplot, no global backend change).
"""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any

import numpy as np

from hastar_cli.scenario.spec import Scenario

#: Colour per status (colour-blind-safe Okabe-Ito hues); none is a grey, so none reads as an obstacle.
COLORS = {
    "success": "#009E73",
    "no_path": "#D55E00",
    "verification_failed": "#E69F00",
    "invalid_start": "#56B4E9",
    "error": "#CC79A7",
}
OBSTACLE = "#4a4a4a"  # as in figures.py
GOAL = "#000000"
#: A grid sweep over at most this many headings gets one panel per heading.
MAX_HEADING_PANELS = 9


def heading_groups(rows: list[dict[str, str]]) -> list[tuple[float | None, list[dict[str, str]]]]:
    """The panels: ``[(psi, rows)]`` one per heading when every heading repeats at several positions (a grid
    sweep) and there are at most :data:`MAX_HEADING_PANELS`; else ``[(None, rows)]``."""
    by_psi: dict[str, list[dict[str, str]]] = {}
    for r in rows:
        by_psi.setdefault(r["psi0"], []).append(r)
    if 1 < len(by_psi) <= MAX_HEADING_PANELS and all(len(g) > 1 for g in by_psi.values()):
        return [(psi, g) for psi, g in sorted(((float(k), g) for k, g in by_psi.items()), key=lambda kv: kv[0])]
    return [(None, rows)]


def _arrays(rows: list[dict[str, str]]) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    xs = np.array([float(r["x0"]) for r in rows], dtype=float)
    ys = np.array([float(r["y0"]) for r in rows], dtype=float)
    ps = np.array([float(r["psi0"]) for r in rows], dtype=float)
    return xs, ys, ps, np.array([r["status"] for r in rows], dtype=object)


def _arrow_length(rows: list[dict[str, str]]) -> float:
    """A fraction of the swept area's spread per pose, so dense grids stay readable."""
    xs, ys, _, _ = _arrays(rows)
    spread = max(float(np.ptp(xs)) if len(xs) else 0.0, float(np.ptp(ys)) if len(ys) else 0.0, 2.0)
    n_side = max(1.0, math.sqrt(max(len(rows), 1)))
    return min(1.2, max(0.4, 0.8 * spread / n_side))


def _lot_panel(ax, scenario: Scenario, rows: list[dict[str, str]], length: float, title: str) -> None:
    """The lot (obstacles, bounds, goal) and the start poses of ``rows`` as arrows coloured by outcome."""
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Rectangle

    xmin, ymin, xmax, ymax = scenario.map.bounds
    ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, lw=0.8, ec="black"))
    polys = scenario.map.polygons()
    if polys:
        ax.add_collection(PolyCollection(polys, facecolors=OBSTACLE, edgecolors="none", zorder=1))
    g = scenario.goal
    ax.plot([g.x], [g.y], marker="*", ms=14, color=GOAL, mec="white", mew=0.8, ls="none", zorder=5)
    xs, ys, ps, status = _arrays(rows)
    for s, col in COLORS.items():
        m = status == s
        if m.any():
            ax.quiver(
                xs[m],
                ys[m],
                np.cos(ps[m]) * length,
                np.sin(ps[m]) * length,
                color=col,
                angles="xy",
                scale_units="xy",
                scale=1.0,
                width=0.004,
                headwidth=4,
                headlength=5,
                headaxislength=4.5,
                zorder=4,
            )
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)


def _panel_title(psi: float | None, rows: list[dict[str, str]]) -> str:
    ok = sum(r["status"] == "success" for r in rows)
    rate = f"{100 * ok / len(rows):.0f}%" if rows else "n/a"
    what = "all headings" if psi is None else f"ψ = {psi:g} rad ({math.degrees(psi):.0f}°)"
    return f"{what}: success {ok}/{len(rows)} ({rate})"


def _histogram(hx, rows: list[dict[str, str]]) -> None:
    """Planning time per searched pose, stacked by outcome."""
    times = {
        s: [float(r["planning_time_s"]) for r in rows if r["status"] == s]
        for s in ("success", "no_path", "verification_failed")
    }
    present = [(s, t) for s, t in times.items() if t]
    if present:
        allt = np.concatenate([t for _, t in present])
        hi = float(allt.max()) if allt.max() > 0 else 1.0
        bins = np.linspace(0.0, hi * 1.0001, 30)
        hx.hist([t for _, t in present], bins=bins, stacked=True, color=[COLORS[s] for s, _ in present])
    else:
        hx.text(0.5, 0.5, "no pose was searched", ha="center", va="center", transform=hx.transAxes)
    hx.set_xlabel("planning time (s)")
    hx.set_ylabel("poses")
    hx.set_title("planning time per searched pose")


def _legend_handles(rows: list[dict[str, str]]) -> list:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    counts = {s: sum(r["status"] == s for r in rows) for s in COLORS}
    handles: list[Any] = [
        Patch(fc=col, ec="none", label=f"{s} ({counts[s]})") for s, col in COLORS.items() if counts[s]
    ]
    handles.append(Patch(fc=OBSTACLE, ec="none", label="obstacles"))
    handles.append(Line2D([], [], marker="*", ms=14, color=GOAL, mec="white", ls="none", label="goal"))
    return handles


#: Layout of sweep.png in inches: panel width, margins, gaps (a fixed layout, as in figures.py).
_PANEL_W, _LEFT, _RIGHT, _TOP, _BOTTOM, _WGAP, _HGAP = 4.6, 0.75, 0.25, 0.85, 1.15, 0.75, 0.95


def _panel_rects(n: int, aspect: float) -> tuple[float, float, list[tuple[float, float, float, float]]]:
    """Figure width and height and each panel's axes rectangle (figure fractions), ``n`` panels in rows of
    up to four."""
    ncol = n if n <= 4 else 3
    nrow = -(-n // ncol)
    aw, ah = _PANEL_W, float(np.clip(_PANEL_W * aspect, 2.0, 6.0))
    w = _LEFT + ncol * aw + (ncol - 1) * _WGAP + _RIGHT
    h = _TOP + nrow * ah + (nrow - 1) * _HGAP + _BOTTOM
    rects: list[tuple[float, float, float, float]] = []
    for k in range(n):
        r, c = divmod(k, ncol)
        x0 = _LEFT + c * (aw + _WGAP)
        y0 = h - _TOP - (r + 1) * ah - r * _HGAP
        rects.append((x0 / w, y0 / h, aw / w, ah / h))
    return w, h, rects


def sweep_figure(scenario: Scenario, rows: list[dict[str, str]], dpi: int = 110):
    """The figure: lot panels (one per heading on a grid sweep), the histogram last, the legend beneath."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    groups = heading_groups(rows)
    xmin, ymin, xmax, ymax = scenario.map.bounds
    w, h, rects = _panel_rects(len(groups) + 1, (ymax - ymin) / (xmax - xmin))
    fig = Figure(figsize=(w, h), dpi=dpi)
    FigureCanvasAgg(fig)
    length = _arrow_length(rows)
    for rect, (psi, group) in zip(rects, groups):
        _lot_panel(fig.add_axes(rect), scenario, group, length, _panel_title(psi, group))
    _histogram(fig.add_axes(rects[-1]), rows)
    ok = sum(r["status"] == "success" for r in rows)
    rate = f"{100 * ok / len(rows):.1f}%" if rows else "n/a"
    fig.suptitle(f"{scenario.name}: start poses by outcome, success {ok}/{len(rows)} = {rate}", y=1 - 0.1 / h, va="top")
    handles = _legend_handles(rows)
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), frameon=False, bbox_to_anchor=(0.5, 0.0))
    return fig


def render_sweep(scenario: Scenario, rows: list[dict[str, str]], path: Path, dpi: int = 110) -> Path:
    """Write the sweep picture to ``path`` (PNG) and return it."""
    import matplotlib

    from hastar_cli.io.folders import atomic_write
    from hastar_cli.render.figures import STILL_RC

    with matplotlib.rc_context(STILL_RC):
        fig = sweep_figure(scenario, rows, dpi)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    path = Path(path)
    atomic_write(path, buf.getvalue())
    return path
