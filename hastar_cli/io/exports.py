"""A saved path in the shapes other tools read: CSV x,y,yaw, ROS ``nav_msgs/Path`` YAML, GeoJSON, MATLAB.

Pure: each writer turns a path array (rows ``t, x, y, psi, v, delta`` as in ``path.csv``) into the bytes of
one file and writes nothing; ``hastar export`` puts them into the plan's folder.  Every format carries the
pose (x, y, yaw) and the driving direction of each row: ``+1`` forward, ``-1`` reverse (the sign of ``v``,
the speed applied from that row on; the last row repeats the one before).  ``yaw`` is ``psi`` wrapped to
[-pi, pi] (``path.csv`` keeps it continuous), radians counter-clockwise from +x.  Coordinates are the
scenario's, metres.

| format | file | shape |
|---|---|---|
| ``csv-xyyaw`` | ``path_xyyaw.csv`` | ``x,y,yaw,direction,t``, one row per ``path.csv`` row |
| ``ros-path-yaml`` | ``path_ros.yaml`` | a ``nav_msgs/msg/Path`` message as ``ros2 topic pub`` reads it |
| ``geojson`` | ``path.geojson`` | a FeatureCollection: one LineString per stretch of one direction, one Point per row |
| ``matlab`` | ``path.mat`` | MAT v5: ``states`` N x 3 ``[x y yaw]`` (``navPath(stateSpaceSE2, states)``), ``directions`` N x 1, ``t`` N x 1 |
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ExportFormat:
    """One export format: its ``--format`` name, the file it writes and what it is for."""

    name: str
    filename: str
    text: bool
    description: str


FORMATS: dict[str, ExportFormat] = {
    f.name: f
    for f in (
        ExportFormat("csv-xyyaw", "path_xyyaw.csv", True, "x,y,yaw,direction,t: one row per path.csv row"),
        ExportFormat("ros-path-yaml", "path_ros.yaml", True, "ROS 2 nav_msgs/msg/Path as YAML (ros2 topic pub)"),
        ExportFormat("geojson", "path.geojson", True, "GeoJSON FeatureCollection in the scenario's metres"),
        ExportFormat("matlab", "path.mat", False, "MAT v5: states [x y yaw] (navPath), directions, t"),
    )
}


def poses(path: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(t, xyyaw, direction)`` of a path array: times (n,), poses (n, 3) with yaw wrapped to [-pi, pi],
    directions (n,) of +1 / -1 (integers)."""
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or path.shape[1] < 5 or len(path) == 0:
        raise ValueError(f"a path is an (n >= 1, 6) array of t, x, y, psi, v, delta rows, got shape {path.shape}")
    yaw = np.array([math.remainder(p, 2 * math.pi) for p in path[:, 3]])
    direction = np.where(path[:, 4] < 0, -1, 1).astype(np.int64)
    return path[:, 0].copy(), np.column_stack([path[:, 1], path[:, 2], yaw]), direction


def direction_runs(direction: np.ndarray) -> list[tuple[int, int]]:
    """Index ranges ``(i, j)`` (rows i..j inclusive) over which the direction of row i..j-1 is the same.

    A row's direction is the motion from it to the next row, so a stretch ends on the row where the gear
    changes (that row starts the next stretch too): the stretches share their end rows.
    """
    n = len(direction)
    if n == 1:
        return [(0, 0)]
    runs, start = [], 0
    for i in range(1, n - 1):
        if direction[i] != direction[start]:
            runs.append((start, i))
            start = i
    runs.append((start, n - 1))
    return runs


def _num(v: float) -> str:
    v = float(v)
    return "0.0" if v == 0.0 else repr(v)


def to_csv_xyyaw(path: np.ndarray) -> bytes:
    t, xyyaw, direction = poses(path)
    lines = ["x,y,yaw,direction,t"]
    lines += [f"{_num(x)},{_num(y)},{_num(a)},{d},{_num(ti)}" for (x, y, a), d, ti in zip(xyyaw, direction, t)]
    return ("\n".join(lines) + "\n").encode()


def _stamp(t: float) -> dict:
    sec = math.floor(t)
    nanosec = min(round((t - sec) * 1e9), 999_999_999)
    return {"sec": int(sec), "nanosec": int(nanosec)}


def to_ros_path_yaml(path: np.ndarray, frame_id: str = "map") -> bytes:
    """``nav_msgs/msg/Path``: the header, then one ``geometry_msgs/msg/PoseStamped`` per row, stamped with
    the row's ``t`` (seconds from the start of the maneuver), orientation the yaw as a quaternion about z.
    The message has no field for the direction; a comment before each pose names it, and it follows from
    the motion (the pose's heading against its displacement), which is how Nav2 finds cusps."""
    import yaml

    t, xyyaw, direction = poses(path)
    msg = {
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": frame_id},
        "poses": [
            {
                "header": {"stamp": _stamp(ti), "frame_id": frame_id},
                "pose": {
                    "position": {"x": float(x), "y": float(y), "z": 0.0},
                    "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(a / 2), "w": math.cos(a / 2)},
                },
            }
            for ti, (x, y, a) in zip(t, xyyaw)
        ],
    }
    head = (
        "# nav_msgs/msg/Path written by hastar (rear-axle poses, scenario frame, metres).\n"
        f"# directions per pose (+1 forward, -1 reverse): {' '.join(str(int(d)) for d in direction)}\n"
    )
    return (head + yaml.safe_dump(msg, sort_keys=False, default_flow_style=None, width=120)).encode()


def to_geojson(path: np.ndarray, name: str = "path") -> bytes:
    """A FeatureCollection: a LineString per stretch of one driving direction (``direction``
    ``forward`` / ``reverse``, ``t_start``, ``t_end``, ``length_m``), then a Point per row (``t``, ``yaw``,
    ``direction`` +1 / -1).  Coordinates are the scenario's x, y in metres, not longitude / latitude:
    load it into a GIS as a local projected frame."""
    t, xyyaw, direction = poses(path)
    features = []
    for i, j in direction_runs(direction):
        seg = xyyaw[i : j + 1, :2]
        features.append(
            {
                "type": "Feature",
                "geometry": {"type": "LineString", "coordinates": seg.tolist() if j > i else [seg[0].tolist()] * 2},
                "properties": {
                    "kind": "segment",
                    "direction": "forward" if direction[i] > 0 else "reverse",
                    "t_start": float(t[i]),
                    "t_end": float(t[j]),
                    "length_m": float(np.hypot(*np.diff(seg, axis=0).T).sum()) if j > i else 0.0,
                },
            }
        )
    for ti, (x, y, a), d in zip(t, xyyaw, direction):
        features.append(
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [float(x), float(y)]},
                "properties": {"kind": "pose", "t": float(ti), "yaw": float(a), "direction": int(d)},
            }
        )
    # One feature a line: diffable, and still small (a 128-row path is about 25 kB).
    body = ",\n".join(json.dumps(f, allow_nan=False) for f in features)
    head = json.dumps({"type": "FeatureCollection", "name": name})[:-1]
    return f'{head}, "features": [\n{body}\n]}}\n'.encode()


#: The MAT file's 116-byte text header, fixed so the same path gives the same bytes (scipy writes the date).
_MAT_HEADER = b"MATLAB 5.0 MAT-file, written by hastar: states [x y yaw], directions (+1/-1), t"


def to_matlab(path: np.ndarray) -> bytes:
    """MAT v5 with ``states`` (N x 3: x, y, yaw), ``directions`` (N x 1: +1 forward, -1 reverse) and ``t``
    (N x 1 seconds): ``S = load('path.mat'); p = navPath(stateSpaceSE2, S.states);``."""
    from scipy.io import savemat  # only here: scipy's import is slow and no other command needs it

    t, xyyaw, direction = poses(path)
    buf = io.BytesIO()
    savemat(
        buf,
        {"states": xyyaw, "directions": direction.reshape(-1, 1).astype(float), "t": t.reshape(-1, 1)},
        format="5",
        oned_as="column",
    )
    raw = bytearray(buf.getvalue())
    raw[:116] = _MAT_HEADER.ljust(116)
    return bytes(raw)


def export_bytes(path: np.ndarray, fmt: str, *, name: str = "path", frame_id: str = "map") -> bytes:
    """The file of format ``fmt`` (a key of :data:`FORMATS`) for ``path``."""
    if fmt == "csv-xyyaw":
        return to_csv_xyyaw(path)
    if fmt == "ros-path-yaml":
        return to_ros_path_yaml(path, frame_id)
    if fmt == "geojson":
        return to_geojson(path, name)
    if fmt == "matlab":
        return to_matlab(path)
    raise ValueError(f"unknown export format {fmt!r}; choose one of {', '.join(FORMATS)}")
