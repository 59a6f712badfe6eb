"""The obstacles as verification sees them: every one as drawn, none ever merged away.

Each obstacle is kept on its own (no union: GEOS drops a zero-area polygon from a union, and a wall of
width 1e-300 m is still a wall):

* its **linework** -- the closed ring of its vertices as a line, or a point when every vertex is the same
  point -- so a polygon that is a segment in floating point (a rectangle of width 1e-300, a ring that
  collapses after the frame shift) is still a segment, and a ring's drawn edges (``drawn``: the rings of
  repaired polygons as the file wrote them) are checked as lines whatever the repair made of them;
* its **area**, when it is a valid polygon with area (for a polygon that is not valid, the polygonal part
  of shapely's ``make_valid``).

A rectangle that touches no linework is either inside an area or clear of every obstacle; the distance
to the obstacles is therefore the distance to the nearest linework unless the rectangle lies inside an
area.  A continuous motion whose distance to the linework stays positive never enters or leaves an area,
so along a path only its first placement needs the area test (:meth:`ObstacleSet.inside`).

The set is built from the rings with numpy: each linework's segments (:meth:`ObstacleSet.segments`, the
compiled bounds' input) and envelope (the sweep's windows ask which meet a box:
:meth:`ObstacleSet.near_lines`).  The shapely geometries -- linework, areas, and STRtrees over them that
find the nearest obstacle of a placement among thousands without looking at the far ones
(:meth:`ObstacleSet.nearest`) -- are made when an exact distance or area test first needs them.  Pure:
arrays in, numbers out.
"""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Sequence

import numpy as np


def unique_ints(a: np.ndarray) -> np.ndarray:
    """The sorted distinct values of a 1-D integer array (np.unique's answer; np.unique imports numpy.ma,
    about 60 ms of every command's start)."""
    a = np.sort(np.asarray(a).ravel())
    return a[np.concatenate([[True], a[1:] != a[:-1]])] if len(a) else a


class ObstacleSet:
    """Obstacle linework and areas in one frame; see the module docstring.

    Built from the rings alone (numpy): their segments and envelopes, which the compiled bounds and the
    near-obstacle windows read.  The shapely geometries (linework, areas, their STRtrees) are made when an
    exact distance or an area test first asks for them, so a verification the compiled bounds decide
    never imports shapely.
    """

    def __init__(self, polygons: list[np.ndarray], drawn: Sequence[np.ndarray] = ()) -> None:
        self._polygons = [np.asarray(p, dtype=float).reshape(-1, 2) for p in polygons]
        self._drawn = [np.asarray(p, dtype=float).reshape(-1, 2) for p in drawn]
        self._index()

    def _index(self) -> None:
        rings = self._polygons + self._drawn
        self._rings = rings
        count = np.array([len(r) for r in rings], dtype=np.int64)
        self._count = count
        coords = np.concatenate(rings) if rings else np.zeros((0, 2))
        self._first = np.cumsum(count) - count
        with np.errstate(all="ignore"):
            #: Each ring's envelope (xmin, ymin, xmax, ymax); NaN for a ring without vertices.
            env = np.full((len(rings), 4), np.nan)
            some = count > 0
            if some.any():
                at = self._first[some]
                env[some, 0:2] = np.minimum.reduceat(coords, at)
                env[some, 2:4] = np.maximum.reduceat(coords, at)
            self.envelopes = env
            self._env_cols = np.ascontiguousarray(env.T)  # xmin, ymin, xmax, ymax, each contiguous
            self._env_unknown = ~np.isfinite(env).all(axis=1) & (count > 0)
            #: Largest absolute coordinate of any linework (the scale of the rounding in distances to it);
            #: NaN when a ring has no vertices or a coordinate is NaN.
            self.extent = float(np.abs(coords).max()) if len(coords) else 0.0
            if (count == 0).any():
                self.extent = math.nan
        self._coords = coords
        self._vx, self._vy = np.ascontiguousarray(coords[:, 0]), np.ascontiguousarray(coords[:, 1])
        self._segments: tuple[np.ndarray, np.ndarray] | None = None

    @functools.cached_property
    def lines(self) -> np.ndarray:
        """Each obstacle's linework (shapely; see :func:`_linework`)."""
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            return _linework(self._rings)

    @functools.cached_property
    def areas(self) -> np.ndarray:
        """The obstacles' areas (shapely; see :func:`_areas`)."""
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            return _areas(self._polygons)

    @functools.cached_property
    def _tree(self):
        import shapely

        return shapely.STRtree(self.lines) if len(self.lines) else None

    @functools.cached_property
    def _area_tree(self):
        import shapely

        return shapely.STRtree(self.areas) if len(self.areas) else None

    @functools.cached_property
    def _all(self):
        import shapely

        geom = shapely.geometrycollections(list(self.lines))
        shapely.prepare(geom)
        return geom

    def __getstate__(self) -> dict:  # STRtrees and prepared geometries do not pickle: rebuilt on arrival
        return {"polygons": self._polygons, "drawn": self._drawn}

    def __setstate__(self, state: dict) -> None:
        self._polygons, self._drawn = state["polygons"], state["drawn"]
        self._index()

    def outside_areas(self, point: np.ndarray, grow: float) -> bool:
        """True when ``point`` (x, y) lies outside every polygon's envelope grown by ``grow`` (so in none of
        the areas: each lies inside its ring's envelope); False when that is not certain (NaN included)."""
        n = len(self._polygons)
        if not n:
            return True
        x0, y0, x1, y1 = (c[:n] for c in self._env_cols)
        x, y = float(point[0]), float(point[1])
        with np.errstate(invalid="ignore"):
            out = (x < x0 - grow) | (x > x1 + grow) | (y < y0 - grow) | (y > y1 + grow)
        # a ring of fewer than 3 vertices has no area (:func:`_areas`); NaN coordinates are not certain
        return bool((out | (self._count[:n] < 3)).all())

    def __len__(self) -> int:
        return len(self._rings)

    def nearest(self, geoms: np.ndarray) -> np.ndarray:
        """Exact distance from each shapely geometry to the nearest linework (inf when there is none)."""
        out = np.full(len(geoms), np.inf)
        if self._tree is None or not len(geoms):
            return out
        with warnings.catch_warnings():  # coordinates near 1e300 overflow: NaN/inf handled by the caller
            warnings.simplefilter("ignore", RuntimeWarning)
            idx, dist = self._tree.query_nearest(geoms, return_distance=True, all_matches=False)
        out[idx[0]] = dist
        # With linework present every distance is finite unless the coordinates overflowed (or a geometry
        # was skipped for them): say "cannot be computed" (NaN), never "clear" (inf).
        out[~np.isfinite(out)] = np.nan
        return out

    def inside(self, geoms: np.ndarray) -> np.ndarray:
        """True for each geometry that meets an obstacle's area (inside it, or touching it)."""
        out = np.zeros(len(geoms), dtype=bool)
        if self._area_tree is None or not len(geoms):
            return out
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            hit = self._area_tree.query(geoms, predicate="intersects")
        out[unique_ints(hit[0])] = True
        return out

    def meeting(self, geom) -> list:
        """The areas, then the linework, that meet the shapely geometry ``geom`` (each in index order)."""
        out: list = []
        for tree, items in ((self._area_tree, self.areas), (self._tree, self.lines)):
            if tree is not None:
                out += list(items[np.sort(tree.query(geom, predicate="intersects"))])
        return out

    def distance(self, geoms: np.ndarray) -> np.ndarray:
        """Exact distance from each geometry to the obstacles: 0 inside an area, else to the nearest linework."""
        d = self.nearest(geoms)
        d[self.inside(geoms) & ~np.isnan(d)] = 0.0
        return d

    def segments(self) -> tuple[np.ndarray, np.ndarray]:
        """(every linework's segments (m, 4) as ax, ay, bx, by -- a point as a zero-length segment --,
        ``ptr``: line i's segments are ``ptr[i]:ptr[i + 1]``), for the compiled bounds (built on first use):
        a ring's edges in order, the closing one last; a ring whose vertices are one point, that point."""
        if self._segments is None:
            coords, count, first = self._coords, self._count, self._first
            ring = np.repeat(np.arange(len(count)), count)
            with np.errstate(invalid="ignore"):
                same = coords == coords[first[ring]]
                point = np.ones(len(count), dtype=bool)
                np.logical_and.at(point, ring, same.all(axis=1))
            point &= count > 0
            keep = ~point[ring] | (np.arange(len(ring)) == first[ring])  # a point ring: its first vertex only
            nxt = np.arange(1, len(ring) + 1)
            last = nxt == first[ring] + count[ring]
            nxt[last] = first[ring[last]]
            nxt = np.where(point[ring], np.arange(len(ring)), nxt)
            segs = np.ascontiguousarray(np.hstack([coords, coords[nxt]])[keep], dtype=float).reshape(-1, 4)
            per = np.where(point, 1, count)
            ptr = np.concatenate([[0], np.cumsum(per)]).astype(np.int64)
            self._segments = (segs, ptr)
        return self._segments

    def segment_ids(self, lines: np.ndarray) -> np.ndarray:
        """The indices into :meth:`segments` of the segments of linework ``lines``."""
        ptr = self.segments()[1]
        lines = np.asarray(lines, dtype=np.int64)
        lens = ptr[lines + 1] - ptr[lines]
        before = np.cumsum(lens) - lens
        return (np.arange(int(lens.sum())) - np.repeat(before - ptr[lines], lens)).astype(np.int64)

    def near_lines(self, box: tuple[float, float, float, float]) -> np.ndarray:
        """The sorted indices of the linework whose envelope meets ``box`` (xmin, ymin, xmax, ymax); a ring
        with a NaN coordinate always (its envelope is not known)."""
        x0, y0, x1, y1 = self._env_cols
        with np.errstate(invalid="ignore"):
            meets = (x0 <= box[2]) & (x1 >= box[0]) & (y0 <= box[3]) & (y1 >= box[1])
        return np.nonzero(meets | self._env_unknown)[0].astype(np.int64)

    def nearest_vertex(self, point: np.ndarray) -> float:
        """The distance (m) from ``point`` (x, y) to the nearest vertex of any linework (inf without any; NaN
        when a coordinate is NaN): at least the distance from any set holding ``point`` to the linework."""
        if not len(self._vx):
            return math.inf
        with np.errstate(all="ignore"):
            dx, dy = self._vx - float(point[0]), self._vy - float(point[1])
            return math.sqrt(float((dx * dx + dy * dy).min()))

    def near(self, box: tuple[float, float, float, float] | None):
        """(one prepared geometry holding every linework whose envelope meets ``box`` (xmin, ymin, xmax,
        ymax; None: all of them), or None; how many): the distance to it equals the distance to all
        obstacles for any geometry whose nearest linework lies within the box."""
        import shapely

        if self._tree is None:
            return None, 0
        if box is None:
            return self._all, len(self.lines)
        hit = self.near_lines(box)
        if not len(hit):
            return None, 0
        geom = shapely.geometrycollections(list(self.lines[hit]))
        shapely.prepare(geom)
        return geom, len(hit)


def _by_size(rings: list[np.ndarray]) -> dict[int, list[int]]:
    groups: dict[int, list[int]] = {}
    for i, r in enumerate(rings):
        groups.setdefault(len(r), []).append(i)
    return groups


def _linework(rings: list[np.ndarray]) -> np.ndarray:
    """Each ring's edges as one closed line, or a point when all its vertices are one point (vectorised
    over rings of one size: a map of 5,000 rectangles is four array calls)."""
    import shapely

    out = np.empty(len(rings), dtype=object)
    for size, ids in _by_size(rings).items():
        if size == 0:
            out[ids] = [shapely.Point() for _ in ids]
            continue
        arr = np.stack([rings[i] for i in ids])
        point = (arr == arr[:, :1]).all(axis=(1, 2))
        if point.any():
            out[np.array(ids)[point]] = shapely.points(arr[point, 0])
        if (~point).any():
            closed = np.concatenate([arr[~point], arr[~point, :1]], axis=1)
            out[np.array(ids)[~point]] = shapely.linestrings(closed)
    return out


def _areas(rings: list[np.ndarray]) -> np.ndarray:
    """The valid polygons with area among ``rings``; for an invalid one, the polygonal parts of shapely's
    ``make_valid`` (its boundary lies on the ring's own edges)."""
    import shapely

    out = []
    for size, ids in _by_size(rings).items():
        if size < 3:
            continue
        polys = shapely.polygons(np.stack([rings[i] for i in ids]))
        ok = shapely.is_valid(polys) & (shapely.area(polys) > 0)
        out.extend(polys[ok])
        for poly in polys[~ok]:
            for part in shapely.get_parts(shapely.make_valid(poly)):
                if part.geom_type == "Polygon" and part.area > 0:
                    out.append(part)
                elif part.geom_type in ("MultiPolygon", "GeometryCollection"):
                    out.extend(p for p in shapely.get_parts(part) if p.geom_type == "Polygon" and p.area > 0)
    return np.array(out, dtype=object)


def box_of(corners: np.ndarray, grow: float) -> tuple[float, float, float, float]:
    """Envelope (xmin, ymin, xmax, ymax) of point arrays (..., 2), grown by ``grow`` on every side."""
    x, y = corners[..., 0].ravel(), corners[..., 1].ravel()
    g = grow if math.isfinite(grow) else 0.0
    return (float(x.min() - g), float(y.min() - g), float(x.max() + g), float(y.max() + g))
