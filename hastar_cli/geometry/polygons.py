"""Conservative repair of non-simple polygon rings (CAD exports: bow-ties, self-touching rings, spikes).

One home for the rule both the scenario loader and ``hastar import-tpcap`` use:
a ring that is not simple is replaced by simple polygons covering the union of
*all* bounded faces of the ring's noded arrangement, holes filled.  That set
contains the ring's region under the even-odd rule and under the nonzero
winding rule (and any other rule that only fills bounded faces), so a path clear
of the repair is clear of the polygon however a reader fills it: a pentagram
comes out as the full star including its centre pentagon, a bow-tie as its two
triangles, a ring whose closing vertex is a rounding error off the first as
(essentially) the polygon itself.

Every drawn edge is inside the cover: the repair is the union of those faces and a strip
2 x :data:`STRIP_HALF_WIDTH` wide along every edge of the ring as drawn (zero-width spikes, retraced
edges, and the slivers between a spike's outgoing and return edges that cross by 1e-13 m included), so a
reader testing the ring's edges, whatever it makes of the faces, finds nothing outside the cover.

The work is bounded before it is done: crossings are counted first (an STRtree query, stopped once it
has compared more than :data:`MAX_REPAIR_PAIRS` pairs of edge envelopes), and a ring with more than
:data:`MAX_REPAIR_CROSSINGS` crossings is refused (``hastar import-tpcap`` replaces it by its convex
hull), so any ring is answered in about a second.  Repairs are remembered by the ring's bytes: the
loader's validation and its polygon list ask for the same ring twice.

Pure: arrays in, arrays out.  Geometry is done relative to the ring's minimum
corner so far-from-origin coordinates (UTM, 10^6 m) keep their precision;
results are in the caller's (file) frame.
"""

from __future__ import annotations

import contextlib
import contextvars
import re

import numpy as np

#: Most pairs of crossing or touching non-adjacent edges a ring may have to be repaired: noding,
#: polygonizing and joining the faces take about 0.3 s per thousand crossings (a {301/150} star, 45,000
#: crossings, took 8 s; a 27 kB one with 99,000, 259 s).  Counted in bounded time before any noding; a
#: CAD ring with a few stray crossings needs a handful.
MAX_REPAIR_CROSSINGS = 2_000
#: Most pairs of edge envelopes the crossing count compares before it gives up (a spiral's nested
#: envelopes make every pair a candidate): a few seconds of work at most.
MAX_REPAIR_PAIRS = 2_000_000
#: Most crossings, and envelope pairs compared, for all the rings of one file together
#: (:func:`repair_budget`): a 1 MB file of many rings each just under the caps is answered in seconds too.
MAX_FILE_REPAIR_CROSSINGS = 5_000
MAX_FILE_REPAIR_PAIRS = 4_000_000

_BUDGET: contextvars.ContextVar[list[int] | None] = contextvars.ContextVar("hastar_repair_budget", default=None)


@contextlib.contextmanager
def repair_budget(crossings: int = MAX_FILE_REPAIR_CROSSINGS, pairs: int = MAX_FILE_REPAIR_PAIRS):
    """Within the block, the repairs share one budget of crossings and envelope pairs (one file's)."""
    token = _BUDGET.set([crossings, pairs])
    try:
        yield
    finally:
        _BUDGET.reset(token)


#: Half-width (m) of the strip that stands in for a ring's zero-width parts (spikes, retraced edges), as
#: ``hastar import-tpcap`` keeps a polygon drawn as a segment.
STRIP_HALF_WIDTH = 0.005


def simplicity_problem(local: np.ndarray, offset: tuple[float, float] = (0.0, 0.0)) -> str | None:
    """None when the ring ``local`` (vertices - ``offset``, no closing repeat) is simple, else why not.

    The reason is shapely's (``Self-intersection at [x y]``) with the location in the file frame, plus
    a hint when two consecutive vertices are nearly the same point (a spike too small to see).
    Rings that :func:`clearly_simple` proves simple are answered without shapely (not imported at all).
    """
    if clearly_simple(local):
        return None
    import shapely

    poly = shapely.polygons(local)
    if shapely.is_valid(poly):
        return None
    from shapely.validation import explain_validity

    def back(m: re.Match) -> str:  # shapely's "Self-intersection[x y]", located in the local frame
        return f" at [{float(m[1]) + offset[0]:.12g} {float(m[2]) + offset[1]:.12g}]"

    why = re.sub(r"\s*\[(\S+) (\S+)\]", back, explain_validity(poly), count=1)
    gap = np.hypot(*(np.roll(local, -1, axis=0) - local).T)
    k = int(np.argmin(gap))
    extent = max(1.0, float(np.max(np.ptp(local, axis=0))))
    if gap[k] <= 1e-6 * extent:
        x, y = local[k, 0] + offset[0], local[k, 1] + offset[1]
        why += f"; two consecutive vertices (near [{x:.12g} {y:.12g}]) are only {gap[k]:.2g} m apart"
    return why


#: Most vertices :func:`clearly_simple` tests (all pairs of edges, in plain Python: about 0.1 ms at 16, a few
#: microseconds for a quadrilateral); longer rings go to shapely.
CLEARLY_SIMPLE_MAX_VERTICES = 16
#: Relative error bound of an orientation below which :func:`clearly_simple` does not trust its sign: far above
#: the 3.3e-16 (x the operands' magnitude) that a double-precision 2x2 determinant can be off by (Shewchuk's
#: ``ccwerrboundA``), so every sign it does trust is the sign in exact arithmetic.
_ORIENT_REL = 1e-12
#: Absolute floor of that bound: products that underflow into subnormals lose their relative precision.
_ORIENT_ABS = 1e-280


def _turn(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> int:
    """Sign of the turn a -> b -> c (+1 left, -1 right) where floating point proves it, 0 where it cannot."""
    left = (a[0] - c[0]) * (b[1] - c[1])
    right = (a[1] - c[1]) * (b[0] - c[0])
    det = left - right
    bound = _ORIENT_REL * (abs(left) + abs(right)) + _ORIENT_ABS
    return 1 if det > bound else -1 if det < -bound else 0


def clearly_simple(local: np.ndarray) -> bool:
    """True only when the ring ``local`` ((n, 2), no closing repeat) is provably simple -- what shapely's
    ``is_valid`` says of its polygon -- by a test of every pair of edges; False means "not proven" (shapely
    decides), never "not simple".  Rings of more than :data:`CLEARLY_SIMPLE_MAX_VERTICES` are not tested.

    Proven simple: every vertex is a strict turn (two adjacent edges then share only that vertex) and every
    pair of non-adjacent edges is apart (disjoint bounding boxes, or one edge's ends strictly on one side of
    the other's line).  Signs are trusted only beyond an error bound far larger than the determinant's
    possible floating-point error, so the answer holds in exact arithmetic on these doubles.  A simple ring
    of three or more vertices, not all on one line, encloses area: its polygon is valid.
    """
    n = len(local)
    if n < 3 or n > CLEARLY_SIMPLE_MAX_VERTICES:
        return False
    v = [(float(px), float(py)) for px, py in local.tolist()]
    if any(_turn(v[k - 1], v[k], v[(k + 1) % n]) == 0 for k in range(n)):
        return False  # a vertex on a straight line, or a reversal: shapely decides
    edges = [(v[k], v[(k + 1) % n]) for k in range(n)]
    boxes = [(min(a[0], b[0]), max(a[0], b[0]), min(a[1], b[1]), max(a[1], b[1])) for a, b in edges]
    for i in range(n - 2):
        a, b = edges[i]
        bi = boxes[i]
        for j in range(i + 2, n if i > 0 else n - 1):  # edges 0 and n - 1 are adjacent (vertex 0)
            bj = boxes[j]
            if bi[1] < bj[0] or bj[1] < bi[0] or bi[3] < bj[2] or bj[3] < bi[2]:
                continue
            c, d = edges[j]
            if _turn(a, b, c) * _turn(a, b, d) > 0 or _turn(c, d, a) * _turn(c, d, b) > 0:
                continue
            return False
    return True


def covering_polygons(ring: np.ndarray) -> list[np.ndarray]:
    """Simple polygons (each (n, 2), same frame as ``ring``) covering every bounded face of the ring.

    ``ring``: (n, 2) vertices, no closing repeat.  Noded linework -> polygonize -> union of the faces ->
    each part's exterior (holes filled).  Every returned polygon is simple in the caller's frame as the
    loader checks it (relative to its own minimum corner): a part that rounding to that frame makes
    non-simple (a sliver face's vertex crossing an edge by 1e-10 m) is repaired again, and after a few
    rounds replaced by its convex hull, whose vertices are the part's own.  Should GEOS fail (never
    seen in testing), the ring's convex hull is returned: still a cover, only coarser.  Zero-width
    spikes and retraced edges enclose nothing but are part of the ring as drawn: they are covered by a
    1 cm strip.  Raises ValueError when the ring encloses no area at all (its edges only retrace each
    other).
    """
    ring = np.ascontiguousarray(ring, dtype=float)
    key = (ring.shape, ring.tobytes())
    hit = _CACHE.get(key)
    if hit is None:
        budget = _BUDGET.get()
        limit = MAX_REPAIR_CROSSINGS if budget is None else min(MAX_REPAIR_CROSSINGS, budget[0])
        max_pairs = MAX_REPAIR_PAIRS if budget is None else min(MAX_REPAIR_PAIRS, budget[1])
        if limit <= 0 or max_pairs <= 0:  # the file's budget is spent: refused without counting
            crossings, pairs = limit + 1, 0
        else:
            crossings, pairs = count_crossings(ring - ring.min(axis=0), limit, max_pairs, with_pairs=True)
        if budget is not None:
            budget[0] -= min(crossings, budget[0])
            budget[1] -= min(pairs, budget[1])
        if crossings > limit:
            what = (
                f"its edges cross or touch more than {MAX_REPAIR_CROSSINGS:,} times"
                if limit == MAX_REPAIR_CROSSINGS
                else f"the file's non-simple polygons cross or touch more than {MAX_FILE_REPAIR_CROSSINGS:,} times in all"
            )
            hit = ValueError(f"polygon is not simple and {what}: too tangled to repair; redraw it")
            if budget is not None:
                raise ValueError(str(hit))  # not remembered: in another file the budget may allow it
        else:
            try:
                hit = _cover(ring, 0)
            except ValueError as exc:
                hit = exc
        if len(_CACHE) >= 256:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = hit
    if isinstance(hit, ValueError):
        raise ValueError(str(hit))
    return [p.copy() for p in hit]


_CACHE: dict[tuple, list[np.ndarray] | ValueError] = {}


def count_crossings(local: np.ndarray, limit: int, max_pairs: int = MAX_REPAIR_PAIRS, with_pairs: bool = False):
    """Pairs of non-adjacent edges of the ring that intersect, counted up to just past ``limit``.

    Chunks of 16 edges against an STRtree of all of them: memory stays bounded (16 x n candidate pairs
    at worst), and the count stops once it is past ``limit`` or once ``max_pairs`` envelope pairs have
    been compared (then it returns ``limit + 1``: too tangled to repair in bounded time).  ``with_pairs``:
    return (count, envelope pairs compared).
    """
    import shapely

    n = len(local)
    segs = shapely.linestrings(np.stack([local, np.roll(local, -1, axis=0)], axis=1))
    tree = shapely.STRtree(segs)
    total = pairs = 0
    for start in range(0, n, 16):
        a, b = tree.query(segs[start : start + 16])
        a = a + start
        pairs += len(a)
        gap = np.abs(a - b)
        keep = (gap > 1) & (gap < n - 1) & (a < b)  # non-adjacent, each pair once
        total += int(np.count_nonzero(shapely.intersects(segs[a[keep]], segs[b[keep]])))
        if total > limit or pairs > max_pairs:
            total = max(total, limit + 1)
            break
    return (total, pairs) if with_pairs else total


def _cover(ring: np.ndarray, depth: int) -> list[np.ndarray]:
    import shapely

    lo = ring.min(axis=0)
    local = ring - lo
    closed = shapely.linestrings(np.vstack([local, local[:1]]))
    try:
        noded = shapely.node(closed)
        faces = shapely.get_parts(shapely.polygonize_full(shapely.get_parts(noded))[0])
        faces = [f for f in faces if f.area > 0 and not is_flat(np.asarray(f.exterior.coords)[:-1])]
        if not faces:
            raise ValueError("polygon encloses no area (its edges only retrace each other)")
        # Every bounded face with area, holes filled: the region under any fill rule.  A face flatter than
        # 1e-12 of its extent (the sliver between a spike's outgoing and return edges, crossing by 1e-13 m)
        # is not kept as a face; its edges are covered below with the rest of the linework.
        cover = _filled(shapely.unary_union(faces))
        # Every drawn edge is part of the ring as a reader tests it, zero-width spikes and retraced edges
        # included, and a face's boundary runs through rounded crossing points a few 1e-17 m off the drawn
        # edge: the whole drawn linework is kept as a strip 2 x STRIP_HALF_WIDTH wide (square ends), joined
        # to the faces, so every point of every drawn edge is at least STRIP_HALF_WIDTH inside the cover.
        # Round joins (two segments per quarter turn): every point within 0.92 x STRIP_HALF_WIDTH of a drawn
        # edge is inside, at sharp vertices and spike tips too.
        strips = shapely.buffer(closed, STRIP_HALF_WIDTH, quad_segs=2, join_style="round")
        # GEOS's buffer of one line that doubles back on itself can lose the retraced part: every edge the
        # strip does not cover gets its own strip (checked edge by edge, not assumed).
        edges = shapely.linestrings(np.stack([local, np.roll(local, -1, axis=0)], axis=1))
        shapely.prepare(strips)
        lost = ~shapely.covers(strips, edges)
        if lost.any():
            extra = shapely.buffer(shapely.multilinestrings(edges[lost]), STRIP_HALF_WIDTH, quad_segs=2)
            strips = shapely.union(strips, extra)
        cover = _filled(shapely.union(cover, strips))
        parts = [
            np.asarray(p.exterior.coords, dtype=float)[:-1] + lo
            for p in shapely.get_parts(cover)
            if p.geom_type == "Polygon" and p.area > 0
        ]
    except shapely.errors.GEOSException:
        parts = [h for h in [_hull(ring)] if h is not None]
    if not parts:
        raise ValueError("polygon encloses no area (its edges only retrace each other)")
    out = []
    for xy in parts:
        if is_flat(xy):  # cannot happen for a face kept above or a strip; kept as a guard
            continue
        if is_simple(xy):
            out.append(xy)
            continue
        try:
            fixed = _cover(xy, depth + 1) if depth < 3 else []
        except ValueError:
            fixed = []
        out.extend(fixed or [h for h in [_hull(xy)] if h is not None and not is_flat(h)])
    if not out:
        raise ValueError("polygon encloses no area (its edges only retrace each other)")
    return out


def _filled(geom):
    """The polygonal parts of ``geom`` with their holes filled, unioned (filled parts may nest or touch)."""
    import shapely

    for _ in range(2):
        geom = shapely.unary_union(
            [shapely.Polygon(p.exterior) for p in shapely.get_parts(geom) if p.geom_type == "Polygon" and p.area > 0]
        )
    return geom


def is_flat(xy: np.ndarray) -> bool:
    """All vertices on one line: every vertex on the line from the first vertex to the farthest one, up to
    1e-12 of the extent squared, in the ring's own frame (the loader's measure of a ring of zero area).
    O(n): an all-pairs cross-product matrix would need n^2 floats (80 GB for a 100 000-vertex polygon)."""
    local = xy - xy.min(axis=0)
    extent = float(np.max(np.ptp(local, axis=0)))
    d = local - local[0]
    far = d[int(np.argmax(np.hypot(d[:, 0], d[:, 1])))]
    return float(np.abs(far[0] * d[:, 1] - far[1] * d[:, 0]).max()) <= 1e-12 * max(extent, 1.0) ** 2


def _hull(xy: np.ndarray) -> np.ndarray | None:
    """The convex hull of ``xy`` (its vertices are points of ``xy``, exactly), or None when it has no area."""
    import shapely

    lo = xy.min(axis=0)
    hull = shapely.convex_hull(shapely.multipoints(xy - lo))
    if hull.geom_type != "Polygon" or hull.area <= 0:
        return None
    return np.asarray(hull.exterior.coords, dtype=float)[:-1] + lo


def is_simple(xy: np.ndarray) -> bool:
    """The loader's test: a valid shapely polygon of non-zero area, relative to its own minimum corner."""
    import shapely

    if len(xy) < 3:
        return False
    poly = shapely.polygons(xy - xy.min(axis=0))
    return bool(shapely.is_valid(poly)) and float(shapely.area(poly)) > 0


def repair_note(label: str, why: str, parts: int) -> str:
    """The human-readable line recorded for one repaired polygon."""
    return (
        f"{label}: not simple ({why}); covered by {parts} simple polygon{'s' if parts != 1 else ''} "
        f"(all enclosed area, holes filled, and every drawn edge within {200 * STRIP_HALF_WIDTH:g} cm wide strips)"
    )


def segment_note(label: str) -> str:
    """The line recorded for a polygon that encloses no area (a wall drawn as a line), kept as drawn."""
    return (
        f"{label}: encloses no area (its vertices on one line, or its edges retracing each other); "
        "kept as the segments it draws, a wall of no thickness"
    )
