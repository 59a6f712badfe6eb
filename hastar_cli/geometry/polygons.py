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

Pure: arrays in, arrays out.  Geometry is done relative to the ring's minimum
corner so far-from-origin coordinates (UTM, 10^6 m) keep their precision;
results are in the caller's (file) frame.
"""

from __future__ import annotations

import re

import numpy as np

#: Most pairs of crossing or touching non-adjacent edges a ring may have to be repaired: noding a ring
#: whose every edge crosses every other would create n^2 / 2 vertices (10^9 for a 50 000-vertex file).
#: Counted in bounded memory before any noding; a CAD ring with a few stray crossings needs a handful.
MAX_REPAIR_CROSSINGS = 100_000

#: Half-width (m) of the strip that stands in for a ring's zero-width parts (spikes, retraced edges), as
#: ``hastar import-tpcap`` keeps a polygon drawn as a segment.
STRIP_HALF_WIDTH = 0.005


def simplicity_problem(local: np.ndarray, offset: tuple[float, float] = (0.0, 0.0)) -> str | None:
    """None when the ring ``local`` (vertices - ``offset``, no closing repeat) is simple, else why not.

    The reason is shapely's (``Self-intersection at [x y]``) with the location in the file frame, plus
    a hint when two consecutive vertices are nearly the same point (a spike too small to see).
    """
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
    ring = np.asarray(ring, dtype=float)
    crossings = count_crossings(ring - ring.min(axis=0), MAX_REPAIR_CROSSINGS)
    if crossings > MAX_REPAIR_CROSSINGS:
        raise ValueError(
            f"polygon is not simple and its edges cross or touch more than {MAX_REPAIR_CROSSINGS:,} "
            "times: too tangled to repair; redraw it"
        )
    return _cover(ring, 0)


def count_crossings(local: np.ndarray, limit: int) -> int:
    """Pairs of non-adjacent edges of the ring that intersect, counted up to just past ``limit``.

    An STRtree query in chunks of 64 edges: memory stays bounded (64 x n pairs at worst) and the count
    stops once it is past ``limit``.
    """
    import shapely

    n = len(local)
    segs = shapely.linestrings(np.stack([local, np.roll(local, -1, axis=0)], axis=1))
    tree = shapely.STRtree(segs)
    total = 0
    for start in range(0, n, 64):
        a, b = tree.query(segs[start : start + 64], predicate="intersects")
        a = a + start
        gap = np.abs(a - b)
        total += int(np.count_nonzero((gap > 1) & (gap < n - 1)))  # each pair is seen from both sides
        if total > 2 * limit:
            break
    return total // 2


def _cover(ring: np.ndarray, depth: int) -> list[np.ndarray]:
    import shapely

    lo = ring.min(axis=0)
    local = ring - lo
    closed = shapely.linestrings(np.vstack([local, local[:1]]))
    try:
        noded = shapely.node(closed)
        faces, cuts, dangles, _ = shapely.polygonize_full(shapely.get_parts(noded))
        faces = shapely.get_parts(faces)
        union = shapely.unary_union(faces) if len(faces) else shapely.Polygon()
        # Linework that bounds no face (a zero-width spike, a retraced edge) is still part of the ring as
        # drawn, and a reader testing the ring's edges would hit it: it is kept as a strip 2 x STRIP_HALF_WIDTH
        # wide (square ends), joined to the faces -- only when there are faces (a ring of nothing but
        # such lines is refused below).
        lines = [g for g in shapely.get_parts([cuts, dangles]) if not g.is_empty and g.length > 0]
        if len(faces) and lines:
            strips = shapely.buffer(shapely.union_all(lines), STRIP_HALF_WIDTH, cap_style="square", join_style="mitre")
            union = shapely.union(union, strips)
        filled = [
            shapely.Polygon(p.exterior) for p in shapely.get_parts(union) if p.geom_type == "Polygon" and p.area > 0
        ]
        if filled:  # filled parts may now nest, or (touching) enclose new holes: union and fill once more
            filled = [
                shapely.Polygon(p.exterior)
                for p in shapely.get_parts(shapely.unary_union(filled))
                if p.geom_type == "Polygon" and p.area > 0
            ]
        parts = [np.asarray(p.exterior.coords, dtype=float)[:-1] + lo for p in filled]
    except shapely.errors.GEOSException:
        parts = [h for h in [_hull(ring)] if h is not None]
    if not parts:
        raise ValueError("polygon encloses no area (its edges only retrace each other)")
    out = []
    for xy in parts:
        if _flat(
            xy
        ):  # a sliver thinner than 1e-12 of the extent (the loader would call it zero area): nothing to cover
            continue
        if is_simple(xy):
            out.append(xy)
            continue
        try:
            fixed = _cover(xy, depth + 1) if depth < 3 else []
        except ValueError:
            fixed = []
        out.extend(fixed or [h for h in [_hull(xy)] if h is not None and not _flat(h)])
    if not out:
        raise ValueError("polygon encloses no area (its edges only retrace each other)")
    return out


def _flat(xy: np.ndarray) -> bool:
    """All vertices on one line by the loader's measure (``scenario._clean_polygon``)."""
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
        "(all enclosed area, holes filled)"
    )
