"""Reading occupancy-grid maps: ROS ``map_server`` YAML + image, plain images, numpy arrays.

The scenario's ``map:`` section may name one grid source (README "Grid maps"):

* ``ros_map: lot.yaml`` -- a ROS ``map_server`` map file, read by its conventions: ``image`` (relative to
  the YAML file), ``resolution`` (m per pixel), ``origin: [x, y, yaw]`` (the lower-left pixel's outer
  corner; yaw rotates the map about it), ``negate``, ``occupied_thresh``, ``free_thresh``, ``mode:
  trinary|scale|raw``.  The image's first row is the map's top.
* ``image: lot.png`` with ``resolution``, ``origin`` and the thresholds in the scenario itself.
* ``array: grid.npy`` -- bool (True occupied) or integers 0-100 (occupancy percent, -1 unknown);
  row 0 is the bottom (the order of ROS ``OccupancyGrid.data``), column 0 the left.

Every pixel becomes one of FREE, OCCUPIED, UNKNOWN; what unknown cells mean is the scenario's ``unknown``
(occupied by default).  Paths are relative to the file naming them.  Every failure is a
:class:`~hastar_cli.errors.ScenarioError` naming the file and field, one line.

How a pixel is classified (map_server): ``shade`` = gray value / 255, ``p = shade`` when negate else
``1 - shade``.  trinary and scale: occupied when p >= occupied_thresh, free when p < free_thresh, unknown
in between (scale's in-between values 1-99 are not a yes or no, so they are unknown too); a pixel that is
not fully opaque (alpha < 255) is unknown.  raw: the gray value is the occupancy percent itself (0-100,
anything above unknown), compared with the thresholds as value / 100.  ROS 1's map_server and Nav2 differ
only for a pixel exactly on a threshold (strict or not); there the safer reading is taken: occupied at
``occupied_thresh``, unknown (not free) at ``free_thresh``.

Images: 8-bit grayscale (PGM P2/P5, PNG, BMP; with or without alpha).  A colour image whose pixels are
all gray (R = G = B, as some editors save maps) is read as gray; one with colour pixels is refused (a
photo or a costmap rendering is not a map: converting it is the user's decision), and so are 16-bit
images (map_server's maps are 8-bit).  JPEG is refused: its compression shifts gray values across the
thresholds.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hastar_cli.errors import ScenarioError

FREE, OCCUPIED, UNKNOWN = 0, 1, 2
#: Largest image or array read, in pixels (a 10 000 x 10 000 map; 100 MB as 8-bit).  The planning grid has
#: its own, smaller cap (``spec.MAX_CELLS``): crop a bigger map with ``map.bounds``.
MAX_PIXELS = 100_000_000
#: Largest map file (YAML) read.
MAX_YAML_BYTES = 64 * 1024
#: map_server's keys; any other key in a ros_map file is refused (a misspelling would be silently ignored).
ROS_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode")
#: Used for ``image:`` and ``array:`` when the scenario gives no thresholds: the values of ROS's own map
#: files (gmapping, the TurtleBot maps).  With 0.196 the gray 205 map_saver writes for unknown reads as
#: unknown (p = 0.19608); map_saver's own default 0.25 would read it as free.
DEFAULT_OCCUPIED_THRESH = 0.65
DEFAULT_FREE_THRESH = 0.196
MODES = ("trinary", "scale", "raw")
#: Image formats read (Pillow's names).
_FORMATS = {"PPM": "PGM/PPM", "PNG": "PNG", "BMP": "BMP"}


@dataclass(frozen=True, eq=False)
class GridMap:
    """A map as read: ``cells[row, col]`` FREE/OCCUPIED/UNKNOWN, row 0 the bottom (y grows with the row).

    Cell (row, col) covers [col, col + 1) x [row, row + 1) times ``resolution`` in the map's own frame, whose
    origin is ``origin[:2]`` in the scenario frame, rotated by ``origin[2]`` (radians, CCW).
    """

    cells: np.ndarray  # (rows, cols) uint8
    resolution: float
    origin: tuple[float, float, float]
    source: str  # the image or array file, for messages and pictures

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.cells.shape[0]), int(self.cells.shape[1]))

    def extent(self) -> tuple[float, float, float, float]:
        """Axis-aligned [xmin, ymin, xmax, ymax] (scenario frame) of the whole map, rotation included."""
        rows, cols = self.cells.shape
        w, h = cols * self.resolution, rows * self.resolution
        x0, y0, yaw = self.origin
        c, s = math.cos(yaw), math.sin(yaw)
        xs = [x0 + c * u - s * v for u, v in ((0, 0), (w, 0), (w, h), (0, h))]
        ys = [y0 + s * u + c * v for u, v in ((0, 0), (w, 0), (w, h), (0, h))]
        if yaw == 0.0:  # exactly the corner and the corner + size
            return (x0, y0, x0 + w, y0 + h)
        return (min(xs), min(ys), max(xs), max(ys))


@dataclass(frozen=True)
class Thresholds:
    """How gray values become cells (map_server's parameters)."""

    occupied: float = DEFAULT_OCCUPIED_THRESH
    free: float = DEFAULT_FREE_THRESH
    negate: bool = False
    mode: str = "trinary"


def resolve(path: str, relative_to: str | os.PathLike | None) -> Path:
    """``path`` relative to the folder of the file ``relative_to`` (absolute paths stay as they are)."""
    p = Path(os.path.expanduser(path))
    if p.is_absolute() or relative_to is None:
        return p
    return Path(relative_to).parent / p


def check_thresholds(t: Thresholds, source: str, prefix: str = "") -> None:
    for name, v in (("occupied_thresh", t.occupied), ("free_thresh", t.free)):
        if not (0.0 <= v <= 1.0):
            raise ScenarioError(source, prefix + name, f"{v:g} is not between 0 and 1 (a fraction of full occupancy)")
    if not t.free < t.occupied:
        raise ScenarioError(
            source, prefix + "free_thresh", f"free_thresh ({t.free:g}) must be below occupied_thresh ({t.occupied:g})"
        )
    if t.mode not in MODES:
        raise ScenarioError(source, prefix + "mode", f"{t.mode!r} is not one of {', '.join(MODES)}")


# ---------------------------------------------------------------------------------------------- ROS maps


def read_ros_map(yaml_path: Path, source: str, field: str) -> GridMap:
    """Read a map_server map file (``source``/``field``: the scenario's reference to it, for messages)."""
    import yaml

    name = str(yaml_path)
    try:
        if yaml_path.is_dir():
            raise ScenarioError(source, field, f"{name}: is a directory, not a map_server YAML file")
        _regular(yaml_path, source, field)
        with open(yaml_path, "rb") as fh:
            raw = fh.read(MAX_YAML_BYTES + 1)
    except FileNotFoundError:
        raise ScenarioError(source, field, f"{name}: no such file") from None
    except OSError as exc:
        raise ScenarioError(source, field, f"{name}: cannot read: {exc.strerror or exc}") from None
    if len(raw) > MAX_YAML_BYTES:
        raise ScenarioError(name, "", f"larger than {MAX_YAML_BYTES // 1024} kB: not a map_server map file")
    try:
        doc = yaml.safe_load(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise ScenarioError(
            name, "", f"not valid UTF-8 (byte {exc.start}); is it the image instead of the YAML?"
        ) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else "YAML"
        raise ScenarioError(
            name, where, "YAML syntax error: " + " ".join(str(getattr(exc, "problem", exc)).split())
        ) from None
    if not isinstance(doc, dict):
        raise ScenarioError(
            name, "(top level)", "expected a mapping with image, resolution, origin, ... (a map_server map file)"
        )
    for key in doc:
        if key not in ROS_KEYS:
            raise ScenarioError(name, str(key), f"unknown key (a map_server map file has {', '.join(ROS_KEYS)})")
    for key in ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"):
        if key not in doc:
            raise ScenarioError(name, key, "missing (map_server requires it)")
    image = doc["image"]
    if not isinstance(image, str) or not image.strip():
        raise ScenarioError(name, "image", "must be the image file's name")
    res = _number(doc["resolution"], name, "resolution")
    origin = doc["origin"]
    if not isinstance(origin, list) or len(origin) != 3:
        raise ScenarioError(name, "origin", "must be [x, y, yaw] (3 numbers)")
    origin_t = tuple(_number(v, name, f"origin[{i}]") for i, v in enumerate(origin))
    negate = doc["negate"]
    if isinstance(negate, bool):
        neg = negate
    elif isinstance(negate, int) and negate in (0, 1):
        neg = bool(negate)
    else:
        raise ScenarioError(name, "negate", "must be 0 or 1 (or true/false)")
    mode = doc.get("mode", "trinary")
    if not isinstance(mode, str):
        raise ScenarioError(name, "mode", f"must be one of {', '.join(MODES)}")
    t = Thresholds(
        _number(doc["occupied_thresh"], name, "occupied_thresh"),
        _number(doc["free_thresh"], name, "free_thresh"),
        neg,
        mode,
    )
    check_thresholds(t, name)
    check_geometry(res, origin_t, name, "")
    img = resolve(image, yaml_path)
    cells = read_image(img, t, name, "image")
    return GridMap(cells, res, origin_t, str(img))  # type: ignore[arg-type]


def _regular(path: Path, source: str, field: str) -> None:
    """Refuse a FIFO, device or socket unread: reading one could block forever (README "Invalid input")."""
    import stat

    try:
        mode = path.stat().st_mode
    except OSError:
        return  # opening it reports the problem
    if not stat.S_ISREG(mode):
        raise ScenarioError(source, field, f"{path}: not a regular file (a FIFO, device or socket is refused unread)")


def _number(v: Any, source: str, field: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ScenarioError(source, field, f"must be a number, got {v!r}"[:200])
    f = float(v)
    if not math.isfinite(f):
        raise ScenarioError(source, field, "must be finite")
    return f


def check_geometry(resolution: float, origin: tuple, source: str, prefix: str) -> None:
    """Refuse a resolution or origin the planner cannot use (same limits as the scenario's own fields)."""
    from hastar_cli.scenario.spec import MAX_COORD, MIN_RESOLUTION

    if not resolution >= MIN_RESOLUTION:
        raise ScenarioError(
            source, prefix + "resolution", f"{resolution:g} m per pixel: must be at least {MIN_RESOLUTION:g} m"
        )
    for i, v in enumerate(origin[:2]):
        if abs(v) > MAX_COORD:
            raise ScenarioError(source, f"{prefix}origin[{i}]", f"coordinate {v:g} is beyond ±{MAX_COORD:g} m")
    if abs(origin[2]) > 1000:
        raise ScenarioError(source, f"{prefix}origin[2]", "yaw magnitude above 1000 rad is not plausible")


# ---------------------------------------------------------------------------------------------- images


def read_image(path: Path, t: Thresholds, source: str, field: str) -> np.ndarray:
    """The cells of an image file (row 0 = the image's last row, the map's bottom)."""
    gray, alpha = _read_gray(path, source, field)
    cells = classify(gray, t)
    if alpha is not None:
        cells[alpha < 255] = UNKNOWN
    return np.ascontiguousarray(cells[::-1])


def classify(gray: np.ndarray, t: Thresholds) -> np.ndarray:
    """FREE/OCCUPIED/UNKNOWN per 8-bit gray value, by map_server's rules (module docstring); same shape."""
    v = np.arange(256, dtype=np.float64)
    if t.mode == "raw":
        p = v / 100.0
        valid = v <= 100
    else:
        shade = v / 255.0
        p = shade if t.negate else 1.0 - shade
        valid = np.ones(256, dtype=bool)
    table = np.full(256, UNKNOWN, dtype=np.uint8)
    table[valid & (p >= t.occupied)] = OCCUPIED
    table[valid & (p < t.free)] = FREE
    return table[gray]


def _read_gray(path: Path, source: str, field: str) -> tuple[np.ndarray, np.ndarray | None]:
    # long: one branch per image format and its failure modes, each a one-line error naming the field
    """(8-bit gray (rows, cols), alpha or None); every problem a one-line ScenarioError."""
    name = str(path)
    if path.is_dir():
        raise ScenarioError(source, field, f"{name}: is a directory, not an image")
    if not path.exists():
        raise ScenarioError(source, field, f"{name}: no such file")
    _regular(path, source, field)
    try:
        from PIL import Image, UnidentifiedImageError
    except ImportError:  # pillow is a dependency; a broken install still gets one line
        raise ScenarioError(source, field, f"{name}: reading images needs Pillow (pip install pillow)") from None
    try:
        img = Image.open(path)
    except Image.DecompressionBombError:  # Pillow's own, larger cap, checked from the header
        raise ScenarioError(
            source,
            field,
            f"{name}: more pixels than the {MAX_PIXELS:.0e} pixel limit; crop the image "
            "file (map.bounds crops only what is planned on)",
        ) from None
    except UnidentifiedImageError:
        raise ScenarioError(
            source, field, f"{name}: not an image Pillow can read; a map image is PGM, PNG or BMP"
        ) from None
    except OSError as exc:
        raise ScenarioError(source, field, f"{name}: cannot read: {exc.strerror or exc}") from None
    with img:
        fmt = img.format or "?"
        if fmt not in _FORMATS:
            raise ScenarioError(
                source,
                field,
                f"{name}: {fmt} images are not supported; a map image is PGM, PNG or BMP"
                + (" (JPEG's compression moves gray values across the thresholds)" if fmt == "JPEG" else ""),
            )
        cols, rows = img.size
        if rows * cols > MAX_PIXELS:
            raise ScenarioError(
                source,
                field,
                f"{name}: {cols} x {rows} pixels is above the {MAX_PIXELS:.0e} pixel limit; "
                "crop the image file (map.bounds crops only what is planned on)",
            )
        if rows < 1 or cols < 1:
            raise ScenarioError(source, field, f"{name}: the image is empty")
        mode = img.mode
        if mode in ("I", "I;16", "I;16B", "I;16L", "I;16N", "F") or (fmt == "PNG" and img.info.get("bits", 8) > 8):
            raise ScenarioError(
                source,
                field,
                f"{name}: a 16-bit or floating-point image ({mode}); map_server maps are "
                "8-bit: convert it (e.g. `convert in.pgm -depth 8 out.pgm`)",
            )
        try:
            if mode == "P":
                img = img.convert("RGBA")  # type: ignore[assignment]
                mode = "RGBA"
            elif mode in ("1", "L", "LA", "RGB", "RGBA"):
                img.load()
            elif mode in ("La", "PA"):
                img = img.convert("RGBA")  # type: ignore[assignment]
                mode = "RGBA"
            else:
                raise ScenarioError(
                    source,
                    field,
                    f"{name}: image mode {mode} is not supported; a map image is 8-bit gray (or gray saved as RGB)",
                )
            arr = np.asarray(img)
        except ScenarioError:
            raise
        except (OSError, ValueError, SyntaxError) as exc:  # truncated or corrupt data
            raise ScenarioError(
                source, field, f"{name}: cannot decode the image: {' '.join(str(exc).split())}"
            ) from None
    if mode == "1":
        return np.where(arr, 255, 0).astype(np.uint8), None
    if mode == "L":
        return arr, None
    if mode == "LA":
        return np.ascontiguousarray(arr[..., 0]), np.ascontiguousarray(arr[..., 1])
    rgb = arr[..., :3]
    colour = (rgb[..., 0] != rgb[..., 1]) | (rgb[..., 1] != rgb[..., 2])
    if colour.any():
        r, c = (int(i[0]) for i in np.nonzero(colour))
        n, total = int(colour.sum()), colour.size
        share = f"{n / total:.0%} of its" if n / total >= 0.01 else f"{n} of its {total}"  # never "0%"
        raise ScenarioError(
            source,
            field,
            f"{name}: a colour image ({share} pixels are not gray, the first at "
            f"row {r}, column {c}); a map image is grayscale: convert the map to gray yourself "
            "(which colours mean occupied is yours to decide)",
        )
    alpha = np.ascontiguousarray(arr[..., 3]) if mode == "RGBA" else None
    return np.ascontiguousarray(rgb[..., 0]), alpha


# ---------------------------------------------------------------------------------------------- arrays


def read_array(path: Path, t: Thresholds, source: str, field: str) -> np.ndarray:
    """The cells of a ``.npy`` file: bool (True occupied) or integers 0-100 (-1 unknown); row 0 the bottom."""
    name = str(path)
    if path.is_dir():
        raise ScenarioError(source, field, f"{name}: is a directory, not a .npy file")
    if path.exists():
        _regular(path, source, field)
    try:
        with open(path, "rb") as fh:
            try:
                version = np.lib.format.read_magic(fh)
                read_header = (
                    np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
                )
                shape, fortran, dtype = read_header(fh)  # the header only: refuse by shape before reading data
            except (ValueError, OSError, SyntaxError) as exc:
                raise ScenarioError(
                    source,
                    field,
                    f"{name}: not a .npy file ({' '.join(str(exc).split())[:120]}); save the grid with numpy.save",
                ) from None
            if len(shape) != 2:
                raise ScenarioError(source, field, f"{name}: an array of shape {shape}; a grid is 2-D (rows, columns)")
            if shape[0] * shape[1] > MAX_PIXELS:
                raise ScenarioError(
                    source,
                    field,
                    f"{name}: {shape[1]} x {shape[0]} cells is above the {MAX_PIXELS:.0e} "
                    "cell limit; crop the array before saving it",
                )
            if shape[0] < 1 or shape[1] < 1:
                raise ScenarioError(source, field, f"{name}: the array is empty")
            if dtype.hasobject or not (dtype == np.bool_ or np.issubdtype(dtype, np.integer)):
                raise ScenarioError(
                    source,
                    field,
                    f"{name}: dtype {dtype}; a grid is bool (True occupied) or integers "
                    "0-100 (occupancy percent, -1 unknown)",
                )
            fh.seek(0)
            arr = np.load(fh, allow_pickle=False)
    except ScenarioError:
        raise
    except FileNotFoundError:
        raise ScenarioError(source, field, f"{name}: no such file") from None
    except (OSError, ValueError, EOFError) as exc:
        raise ScenarioError(source, field, f"{name}: cannot read: {' '.join(str(exc).split())[:160]}") from None
    if arr.dtype == np.bool_:
        return np.where(arr, OCCUPIED, FREE).astype(np.uint8)
    bad = (arr < -1) | (arr > 100)
    if bad.any():
        r, c = (int(i[0]) for i in np.nonzero(bad))
        raise ScenarioError(
            source, field, f"{name}: value {int(arr[r, c])} at row {r}, column {c}; occupancy is 0-100 (-1 unknown)"
        )
    p = arr.astype(np.float64) / 100.0
    cells = np.full(arr.shape, UNKNOWN, dtype=np.uint8)
    known = arr >= 0
    cells[known & (p >= t.occupied)] = OCCUPIED
    cells[known & (p < t.free)] = FREE
    return cells


# ---------------------------------------------------------------------------------------------- planning view


@dataclass(frozen=True, eq=False)
class GridView:
    """A grid map as one scenario plans on it: the map, the bounds, what is occupied.

    ``mask`` (bool, [iy, ix], row 0 at the bounds' ymin) is set when the map's cells are the planning grid's
    own cells (yaw 0, bounds on the map's cell lines): the core then measures the squares directly.  For a
    rotated map it is None and the occupied cells go to the planner as rectangles (:meth:`polygons`).
    Cells of the bounds outside the map file are unknown.
    """

    map: GridMap
    bounds: tuple[float, float, float, float]
    unknown_occupied: bool
    mask: np.ndarray | None

    def polygons(self) -> list[np.ndarray]:
        """Every occupied cell (unknown ones too when they count as occupied) as disjoint rectangles, runs
        merged, (4, 2) counter-clockwise in the scenario frame; for a rotated map also the parts of the
        bounds outside the map file when unknown counts as occupied.  Computed once."""
        cached = self.__dict__.get("_polys")
        if cached is None:
            from hastar_cli.geometry.cells import cell_rectangles, rectangle_polygons

            res = self.map.resolution
            if self.mask is not None:
                rects = cell_rectangles(self.mask)
                cached = rectangle_polygons(rects, res, (self.bounds[0], self.bounds[1]))
            else:
                occ = self.map.cells == OCCUPIED
                if self.unknown_occupied:
                    occ |= self.map.cells == UNKNOWN
                x0, y0, yaw = self.map.origin
                cached = rectangle_polygons(cell_rectangles(occ), res, (x0, y0), yaw)
                if self.unknown_occupied:
                    cached = cached + _outside_parts(self.map, self.bounds)
            object.__setattr__(self, "_polys", cached)
        return [p.copy() for p in cached]


def _outside_parts(m: GridMap, bounds) -> list[np.ndarray]:
    """The parts of the bounds box beyond each side of the rotated map rectangle (convex, may overlap)."""
    rows, cols = m.cells.shape
    x0, y0, yaw = m.origin
    c, s = math.cos(yaw), math.sin(yaw)
    w, h = cols * m.resolution, rows * m.resolution
    corners = np.array([[x0 + c * u - s * v, y0 + s * u + c * v] for u, v in ((0, 0), (w, 0), (w, h), (0, h))])
    xmin, ymin, xmax, ymax = bounds
    box = np.array([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]], dtype=float)
    out = []
    for i in range(4):
        a, b = corners[i], corners[(i + 1) % 4]
        normal = np.array([b[1] - a[1], a[0] - b[0]])  # points out of the counter-clockwise rectangle
        part = _clip(box, a, normal)
        if len(part) >= 3:
            area = 0.5 * abs(
                float(np.dot(part[:, 0], np.roll(part[:, 1], -1)) - np.dot(part[:, 1], np.roll(part[:, 0], -1)))
            )
            if area > 1e-12 * (xmax - xmin) * (ymax - ymin):
                out.append(part)
    return out


def _clip(poly: np.ndarray, a: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """The part of convex ``poly`` where (p - a) . normal >= 0 (Sutherland-Hodgman, one edge)."""
    d = (poly - a) @ normal
    out = []
    n = len(poly)
    for i in range(n):
        p, q, dp, dq = poly[i], poly[(i + 1) % n], d[i], d[(i + 1) % n]
        if dp >= 0:
            out.append(p)
        if (dp >= 0) != (dq >= 0):
            out.append(p + (q - p) * (dp / (dp - dq)))
    return np.array(out).reshape(-1, 2)


def view_for(m: GridMap, bounds, resolution: float, unknown_occupied: bool) -> GridView:
    """The planning view of ``m`` inside ``bounds`` (raises ValueError("field: message") when they do not fit)."""
    from hastar_cli.scenario.spec import num

    if abs(resolution - m.resolution) > 1e-9 * m.resolution:
        raise ValueError(
            f"resolution: the map's cells are {num(m.resolution)} m ({m.source}): plan on them "
            f"(remove map.resolution or set it to {num(m.resolution)})"
        )
    b = tuple(float(v) for v in bounds)
    x0, y0, yaw = m.origin
    if yaw != 0.0:
        return GridView(m, b, unknown_occupied, None)  # type: ignore[arg-type]
    res = m.resolution
    k = [(b[0] - x0) / res, (b[1] - y0) / res, (b[2] - x0) / res, (b[3] - y0) / res]
    if any(abs(v - round(v)) > 1e-6 for v in k):
        inner = [
            x0 + math.ceil(k[0] - 1e-6) * res,
            y0 + math.ceil(k[1] - 1e-6) * res,
            x0 + math.floor(k[2] + 1e-6) * res,
            y0 + math.floor(k[3] + 1e-6) * res,
        ]
        raise ValueError(
            "bounds: must lie on the map's cell lines (origin + whole cells of "
            f"{num(res)} m), e.g. [{', '.join(f'{v:.10g}' for v in inner)}]"
        )
    ix0, iy0, ix1, iy1 = (int(round(v)) for v in k)
    from hastar_cli.planning.occupancy import GridSpec

    grid = GridSpec(b[2] - b[0], b[3] - b[1], res)
    if (grid.nx, grid.ny) != (ix1 - ix0, iy1 - iy0):  # float rounding of the bounds: never seen, but check
        raise ValueError(f"bounds: span {grid.nx} x {grid.ny} planning cells but {ix1 - ix0} x {iy1 - iy0} map cells")
    rows, cols = m.cells.shape
    window = np.full((iy1 - iy0, ix1 - ix0), UNKNOWN, dtype=np.uint8)
    sy0, sy1, sx0, sx1 = max(iy0, 0), min(iy1, rows), max(ix0, 0), min(ix1, cols)
    if sy0 < sy1 and sx0 < sx1:
        window[sy0 - iy0 : sy1 - iy0, sx0 - ix0 : sx1 - ix0] = m.cells[sy0:sy1, sx0:sx1]
    mask = window == OCCUPIED
    if unknown_occupied:
        mask |= window == UNKNOWN
    return GridView(m, b, unknown_occupied, mask)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------------- the scenario's map section


def load_map_source(section: dict, source: str, scenario_path: str | os.PathLike | None) -> tuple[dict, GridMap]:
    """Read the grid map a scenario's ``map:`` section names; return the section with ``bounds`` (the map's
    extent, when not given), ``resolution`` (the map file's, for ros_map) and the file path made absolute
    filled in, and the map.  ``source`` names the scenario file in messages."""
    from hastar_cli.scenario.spec import GRID_SOURCES

    given = [k for k in GRID_SOURCES if section.get(k) is not None]
    key = given[0]
    raw = section[key]
    if not isinstance(raw, str) or not raw.strip():
        raise ScenarioError(source, f"map.{key}", "must be a file name (relative to the scenario file)")
    path = resolve(raw, scenario_path)
    out = dict(section)
    if key == "ros_map":
        m = read_ros_map(path, source, f"map.{key}")
        if section.get("resolution") is None:
            out["resolution"] = m.resolution
    else:
        t = _scenario_thresholds(section, source)
        res = section.get("resolution")
        if isinstance(res, bool) or not isinstance(res, (int, float)) or not math.isfinite(res):
            raise ScenarioError(source, "map.resolution", f"the {key}'s cell size in metres is required (a number)")
        origin = section.get("origin", [0.0, 0.0, 0.0])
        if origin is None:
            origin = [0.0, 0.0, 0.0]
        if (
            not isinstance(origin, list)
            or len(origin) != 3
            or any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) for v in origin)
        ):
            raise ScenarioError(source, "map.origin", "must be [x, y, yaw] (3 finite numbers)")
        check_geometry(float(res), tuple(origin), source, "map.")
        reader = read_image if key == "image" else read_array
        cells = reader(path, t, source, f"map.{key}")
        m = GridMap(cells, float(res), tuple(float(v) for v in origin), str(path))  # type: ignore[arg-type]
    if section.get("bounds") is None:
        out["bounds"] = list(m.extent())
    out[key] = str(path.resolve())
    return out, m


def _scenario_thresholds(section: dict, source: str) -> Thresholds:
    vals = {}
    for key, default in (("occupied_thresh", DEFAULT_OCCUPIED_THRESH), ("free_thresh", DEFAULT_FREE_THRESH)):
        v = section.get(key)
        vals[key] = default if v is None else _number(v, source, f"map.{key}")
    negate = section.get("negate")
    mode = section.get("mode")
    if negate is not None and not isinstance(negate, bool):
        raise ScenarioError(source, "map.negate", "must be true or false")
    if mode is not None and mode not in MODES:
        raise ScenarioError(source, "map.mode", f"must be one of {', '.join(MODES)}")
    t = Thresholds(vals["occupied_thresh"], vals["free_thresh"], bool(negate), mode or "trinary")
    check_thresholds(t, source, "map.")
    return t
