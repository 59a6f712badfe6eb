"""``sweep.png``: the lot with every start pose as an arrow coloured by outcome, and planning times.

Drawing only: reads the rows :mod:`hastar_cli.sweep.runner` wrote; the sweep itself never imports this.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from hastar_cli.scenario.spec import Scenario

#: Colour per status (colour-blind-safe Okabe-Ito hues).
COLORS = {
    "success": "#009E73",
    "no_path": "#D55E00",
    "verification_failed": "#E69F00",
    "invalid_start": "#999999",
    "error": "#CC79A7",
}


def render_sweep(scenario: Scenario, rows: list[dict[str, str]], path: Path, dpi: int = 110) -> Path:
    """Write the sweep picture to ``path`` (PNG) and return it."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon as MplPolygon

    from hastar_cli.io.folders import atomic_write

    fig, (ax, hx) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw={"width_ratios": [2.2, 1]})
    xmin, ymin, xmax, ymax = scenario.map.bounds
    ax.add_patch(plt.Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, lw=1.0, ec="black"))
    for poly in scenario.map.polygons():
        ax.add_patch(MplPolygon(poly, closed=True, fc="#cfcfcf", ec="#707070", lw=0.6))
    g = scenario.goal
    ax.plot([g.x], [g.y], marker="*", ms=12, color="#0072B2", zorder=5, label="goal")

    xs = np.array([float(r["x0"]) for r in rows]) if rows else np.zeros(0)
    ys = np.array([float(r["y0"]) for r in rows]) if rows else np.zeros(0)
    ps = np.array([float(r["psi0"]) for r in rows]) if rows else np.zeros(0)
    status = np.array([r["status"] for r in rows])
    # Arrow length: a fraction of the swept area's spread, so dense grids stay readable.
    spread = max(float(np.ptp(xs)) if len(xs) else 0.0, float(np.ptp(ys)) if len(ys) else 0.0, 2.0)
    n_side = max(1.0, math.sqrt(max(len(rows), 1)))
    length = min(1.2, max(0.4, 0.8 * spread / n_side))
    for s, col in COLORS.items():
        m = status == s
        if not m.any():
            continue
        ax.quiver(
            xs[m],
            ys[m],
            np.cos(ps[m]) * length,
            np.sin(ps[m]) * length,
            color=col,
            angles="xy",
            scale_units="xy",
            scale=1.0,
            width=0.0035,
            headwidth=4,
            headlength=5,
            headaxislength=4.5,
            zorder=4,
            label=f"{s} ({int(m.sum())})",
        )
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ok = int((status == "success").sum())
    rate = f"{100 * ok / len(rows):.1f}%" if len(rows) else "n/a"
    ax.set_title(f"{scenario.name}: start poses by outcome (success {ok}/{len(rows)} = {rate})")
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)

    times = {
        s: [float(r["planning_time_s"]) for r in rows if r["status"] == s]
        for s in ("success", "no_path", "verification_failed")
    }
    present = [(s, t) for s, t in times.items() if t]
    if present:
        allt = np.concatenate([t for _, t in present])
        hi = float(allt.max()) if allt.max() > 0 else 1.0
        bins = np.linspace(0.0, hi * 1.0001, 30)
        hx.hist(
            [t for _, t in present],
            bins=bins,
            stacked=True,
            color=[COLORS[s] for s, _ in present],
            label=[s for s, _ in present],
        )
        hx.legend(fontsize=8)
    else:
        hx.text(0.5, 0.5, "no pose was searched", ha="center", va="center", transform=hx.transAxes)
    hx.set_xlabel("planning time [s]")
    hx.set_ylabel("poses")
    hx.set_title("planning time per searched pose")
    fig.tight_layout()
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    path = Path(path)
    atomic_write(path, buf.getvalue())
    return path
