"""Reading a path CSV for ``hastar verify``: hastar's own ``t,x,y,psi,v,delta``, or pose-only rows.

Other planners export poses only (ROS ``nav_msgs/Path``, MATLAB ``navPath``): ``x,y,psi`` (the heading may be
named ``yaw``, ``theta`` or ``heading``, as ``hastar export -f csv-xyyaw`` writes it) with, optionally,
``t``, a signed speed ``v`` or a ``direction`` (+1 forward, -1 reverse, 0 unknown) and ``delta``.  A
missing ``v`` or ``delta`` is NaN (verification then reads the motion from the rows themselves: the arc
through two rows tangent to the first heading, its direction the sign of the displacement along the
heading); a missing ``t`` numbers the rows 0, 1, 2, ...
"""

from __future__ import annotations

import numpy as np

from hastar_cli.io.folders import PATH_HEADER, parse_csv_table

POSE_HEADER = ["x", "y", "psi"]
#: Other names of the heading column of pose-only rows (radians, CCW from +x, as psi).
HEADING_ALIASES = ("yaw", "theta", "heading")


def read_path_rows(text: str) -> np.ndarray:
    """Rows (n, 6) t, x, y, psi, v, delta from CSV ``text``; raises ValueError naming what is wrong."""
    first = next((ln for ln in text.lstrip("\ufeff").splitlines() if ln.strip()), None)
    if first is None:
        raise ValueError("the file is empty")
    cols = {c.strip() for c in first.split(",")}
    if set(PATH_HEADER) <= cols:
        return parse_csv_table(text, PATH_HEADER)
    # the heading under another planner's name (hastar export -f csv-xyyaw writes x,y,yaw), when psi is absent
    heading = next((h for h in ("psi", *HEADING_ALIASES) if h in cols), "psi")
    pose = ["x", "y", heading]
    if not set(pose) <= cols:
        missing = [h for h in PATH_HEADER if h not in cols]
        raise ValueError(
            f"missing column(s) {', '.join(missing)} (header must hold {','.join(PATH_HEADER)}, or "
            f"{','.join(POSE_HEADER)} (psi or {' or '.join(HEADING_ALIASES)}) with optional t, v or direction, "
            "delta)"
        )
    extra = [c for c in ("t", "v", "direction", "delta") if c in cols]
    table = parse_csv_table(text, [*pose, *extra])
    n = len(table)
    col = {name: table[:, 3 + i] for i, name in enumerate(extra)}
    out = np.full((n, 6), np.nan)
    out[:, 0] = col.get("t", np.arange(n, dtype=float))
    out[:, 1:4] = table[:, :3]
    if "v" in col:
        out[:, 4] = col["v"]
    elif "direction" in col:
        d = col["direction"]
        if not np.isin(d, (-1.0, 0.0, 1.0)).all():
            bad = int(np.argmax(~np.isin(d, (-1.0, 0.0, 1.0))))
            raise ValueError(f"line {bad + 2}, column direction: {d[bad]:g} is not 1 (forward), -1 (reverse) or 0")
        out[:, 4] = np.where(d == 0, np.nan, d)
    if "delta" in col:
        out[:, 5] = col["delta"]
    return out
