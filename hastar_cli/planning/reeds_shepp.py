"""Shortest curvature-bounded paths between two poses: Reeds-Shepp and single-direction (Dubins).

A car whose rear-axle path has curvature at most 1/radius (m) moves from
``start`` to ``goal`` (each (x, y, psi): metres, metres, radians CCW from +x).

- ``directions="both"``: Reeds and Shepp (1990), forward and reverse with any
  number of gear changes.  The shortest path is one of 48 words in 9 families
  (CSC, C|C|C, C|CC, CC|C, CC_u|C_uC, C|C_uC_u|C, C|C_pi/2 SC, CSC_pi/2|C,
  C|C_pi/2 SC_pi/2|C).
- ``directions="forward"``: forward only.  By Dubins (1957) the shortest such
  path is one of LSL, RSR, LSR, RSL, RLR, LRL, all driven forward.
- ``directions="reverse"``: reverse only.  Driving a path backwards in time
  turns a reverse-only path from A to B into a forward-only path from B to A,
  so the shortest reverse-only path is a Dubins path driven backwards; it
  always exists, as does the forward one.

How the candidates are generated (our own derivation, checked by the tests,
which integrate every returned path): in the frame of the start pose, scaled
by 1/radius, every word is solved in closed form *generically*, i.e. for all
sign patterns at once.  Each word has a first arc of free angle t, a last arc
of free angle v (both determined only modulo 2*pi), and one middle unknown
(a straight length u, or an arc angle u) with finitely many roots; the free
arcs take their shortest representative allowed by ``directions`` ([-pi, pi),
[0, 2*pi) or (-2*pi, 0]).  The words solved are LSL, LSR, LRL,
L R_u L_-u R, L R_u L_u R, L R_pi/2 S L, L R_pi/2 S R and
L R_pi/2 S L_pi/2 R (each fixed quarter arc of either sign), each under the
reflection (x, y, psi) -> (x, -y, -psi) (swaps L and R) and the reversal of
the segment order ((x, y, psi) -> (x cos psi + y sin psi, x sin psi - y cos
psi, psi)).  This "full" set (120 candidates) contains all 48 Reeds-Shepp
words and all 6 Dubins words with every admissible sign, plus other valid
(never shorter) paths, so its minimum, filtered by sign for a restriction, is
the exact optimum.  The functions below use two pruned sets that the tests
check equal to it on thousands of goals: 64 candidates for ``both`` and the
8 Dubins candidates for ``forward`` / ``reverse`` (reverse: Dubins on the
time-reversed goal (-x, y, -phi), every segment negated).

Segment convention: ``('L', s)`` turns left (steering delta > 0, curvature
+1/radius), ``('R', s)`` right, ``('S', s)`` straight; ``s`` is the signed
rear-axle arc length in metres, negative = reverse.  As in
:func:`hastar_cli.geometry.vehicle.arc_poses`, the heading changes by kappa * s, so a
left-steered reverse arc turns the heading clockwise.  A segment maps to the
controls of :mod:`hastar_cli.geometry.vehicle` by delta = steer * atan(wheelbase /
radius) and sign(V_R) = direction.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from hastar_cli.geometry.vehicle import arc_poses

Directions = Literal["both", "forward", "reverse"]
DIRECTIONS: tuple[str, ...] = ("both", "forward", "reverse")

_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
# Normalised (radius = 1) tolerances: a root of a discriminant within _DISC_EPS
# of zero is a tangency, a segment within _SIGN_EPS of the wrong sign is zero.
_DISC_EPS = 1e-10
_SIGN_EPS = 1e-10
_ZERO_SEG = 1e-12  # normalised segments shorter than this are dropped from a path


# --------------------------------------------------------------------- public types


@dataclass(frozen=True)
class Segment:
    """One piece of a path: ``kind`` 'L' | 'R' | 'S', ``length`` signed arc length (m, < 0 = reverse)."""

    kind: str
    length: float

    @property
    def direction(self) -> int:
        """+1 forward, -1 reverse (sign of the rear-axle speed V_R)."""
        return 1 if self.length >= 0.0 else -1

    @property
    def steer(self) -> int:
        """Sign of the steering angle: +1 left ('L'), -1 right ('R'), 0 straight."""
        return {"L": 1, "R": -1, "S": 0}[self.kind]

    def curvature(self, radius: float) -> float:
        """Signed rear-axle path curvature (1/m): steer / radius."""
        return self.steer / radius

    def steering_angle(self, wheelbase: float, radius: float) -> float:
        """Front-wheel angle delta (rad) giving this segment's curvature: steer * atan(L / radius)."""
        return self.steer * math.atan(wheelbase / radius)


@dataclass(frozen=True)
class RSPath:
    """A shortest path from ``start`` to ``goal`` at turning radius ``radius`` (m).

    ``segments`` are in driving order; their lengths sum (in absolute value)
    to :attr:`length`.  ``directions`` is the restriction it was solved under.
    """

    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    radius: float
    segments: tuple[Segment, ...]
    directions: str = "both"

    @property
    def length(self) -> float:
        """Total rear-axle arc length (m), forward and reverse parts counted positive."""
        return float(sum(abs(s.length) for s in self.segments))

    @property
    def word(self) -> str:
        """E.g. ``'L+S+R-'``: the letters with the driving direction of each segment."""
        return "".join(s.kind + ("+" if s.direction > 0 else "-") for s in self.segments)

    @property
    def gear_changes(self) -> int:
        """Number of cusps (direction reversals between consecutive segments)."""
        d = [s.direction for s in self.segments]
        return sum(1 for a, b in zip(d, d[1:]) if a != b)

    def segment_poses(self, step: float) -> list[np.ndarray]:
        """Per segment, exact poses (m_i + 1, 3) from its start to its end, at most ``step`` (m) apart.

        Each array starts at the segment's start pose (the previous one's end).
        Headings are continuous (not wrapped).  Arcs are closed-form
        (:func:`hastar_cli.geometry.vehicle.arc_poses`), so every sample is on the curve.
        """
        return list(self.iter_segment_poses(step))

    def iter_segment_poses(self, step: float):
        """:meth:`segment_poses` one segment at a time (the same arrays), for a caller that may stop early."""
        if not step > 0.0:
            raise ValueError(f"step must be > 0, got {step}")
        pose = np.array(self.start, dtype=float)
        for seg in self.segments:
            n = max(1, int(math.ceil(abs(seg.length) / step - 1e-9)))
            s = np.linspace(0.0, seg.length, n + 1)
            poses = arc_poses(pose, s, seg.curvature(self.radius))
            poses[0] = pose
            yield poses
            pose = poses[-1]

    def sample(self, step: float) -> np.ndarray:
        """Poses along the path, (n, 4): x (m), y (m), psi (rad, continuous), direction (+1 / -1).

        Consecutive samples are at most ``step`` (m of arc) apart and every
        segment end (cusps included) is a sample.  Row 0 is ``start``; the
        last row is ``goal`` up to rounding (psi equal modulo 2*pi).  The
        direction of a row is that of the motion arriving at it (row 0: of
        the first segment).  A zero-length path gives the single start row.
        """
        parts = self.segment_poses(step)
        first_dir = self.segments[0].direction if self.segments else (-1 if self.directions == "reverse" else 1)
        rows = [np.array([[*self.start, first_dir]], dtype=float)]
        for seg, poses in zip(self.segments, parts):
            block = np.empty((len(poses) - 1, 4))
            block[:, :3] = poses[1:]
            block[:, 3] = seg.direction
            rows.append(block)
        return np.vstack(rows)


# --------------------------------------------------------------------- public functions


def path_length(start, goal, radius: float, directions: Directions = "both"):
    """Length (m) of the shortest path from ``start`` to ``goal``, obstacles ignored.

    ``start`` and ``goal`` are (3,) or (n, 3) poses (broadcast against each
    other); returns a float for single poses, else an (n,) array.  Vectorised:
    one call for many poses costs about as much as a few single calls.
    """
    _check(radius, directions)
    solver = _compiled_solver()
    if solver is not None:
        lengths = solver.lengths(start, goal, radius, directions)
        if lengths is not None:  # the common case, (n, 3) poses to one goal, in one call
            return lengths
    x, y, phi, scalar = _relative(start, goal, radius)
    lengths = _min_lengths(x, y, phi, directions) * radius
    return float(lengths[0]) if scalar else lengths


def shortest_path(start, goal, radius: float, directions: Directions = "both") -> RSPath:
    """The shortest path (:class:`RSPath`) from ``start`` to ``goal`` (each (x, y, psi)) at ``radius`` (m).

    Always exists for every ``directions`` (see the module docstring).  Among
    candidates within 1e-9 * radius of the shortest, the one with the fewest
    segments is returned (then the fewest gear changes, then a fixed order).
    """
    return _shortest_path(start, goal, radius, directions)


def _shortest_path(start, goal, radius, directions, which=None) -> RSPath:
    """:func:`shortest_path` over a named candidate set (see _SETS)."""
    _check(radius, directions)
    start_t = tuple(float(v) for v in np.asarray(start, dtype=float).reshape(3))
    goal_t = tuple(float(v) for v in np.asarray(goal, dtype=float).reshape(3))
    x, y, phi, _ = _relative(start_t, goal_t, radius)
    t, u, v, length, cs = _solve(x, y, phi, directions, which)
    t, u, v, length = t[:, 0], u[:, 0], v[:, 0], length[:, 0]
    best = None
    for c in np.nonzero(length <= np.nanmin(length) + 1e-9)[0]:
        segs = cs.table[c].segments(float(t[c]), float(u[c]), float(v[c]), directions)
        key = (len(segs), _cusps(segs))
        if best is None or key < best[0]:
            best = (key, segs)
    assert best is not None  # the LSL word always has a solution
    segments = tuple(Segment(kind, s * radius) for kind, s in best[1])
    return RSPath(start_t, goal_t, float(radius), segments, directions)  # type: ignore[arg-type]  # 3-tuples


# --------------------------------------------------------------------- internals


def _check(radius: float, directions: str) -> None:
    if not (math.isfinite(radius) and radius > 0.0):
        raise ValueError(f"radius must be a positive finite number (m), got {radius}")
    if directions not in DIRECTIONS:
        raise ValueError(f"directions must be one of {DIRECTIONS}, got {directions!r}")


def _relative(start, goal, radius: float):
    """Goal in the start frame, scaled by 1/radius: arrays x, y, phi (phi in [-pi, pi)), and a scalar flag."""
    s = np.asarray(start, dtype=float)
    g = np.asarray(goal, dtype=float)
    if s.shape[-1:] != (3,) or g.shape[-1:] != (3,) or s.ndim > 2 or g.ndim > 2:
        raise ValueError(f"poses must be (3,) or (n, 3) arrays of x, y, psi; got {s.shape} and {g.shape}")
    scalar = s.ndim == 1 and g.ndim == 1
    c, sn = np.cos(s[..., 2]), np.sin(s[..., 2])
    dx, dy = g[..., 0] - s[..., 0], g[..., 1] - s[..., 1]
    x = np.atleast_1d((c * dx + sn * dy) / radius)
    y = np.atleast_1d((c * dy - sn * dx) / radius)
    phi = np.atleast_1d(np.remainder(g[..., 2] - s[..., 2] + math.pi, _TWO_PI) - math.pi)
    return x, y, phi, scalar


def _cusps(segs) -> int:
    return sum(1 for (_, a), (_, b) in zip(segs, segs[1:]) if (a > 0) != (b > 0))


def _merge(segs):
    """Join consecutive segments of the same kind and direction (e.g. around a dropped zero straight)."""
    out: list[tuple[str, float]] = []
    for c, v in segs:
        if out and out[-1][0] == c and (out[-1][1] > 0) == (v > 0):
            out[-1] = (c, out[-1][1] + v)
        else:
            out.append((c, v))
    return out


def _rep(a: np.ndarray, directions: str) -> np.ndarray:
    """Representative of the free arc angle a (mod 2*pi) allowed by ``directions``, the shortest one."""
    if directions == "both":
        return np.remainder(a + math.pi, _TWO_PI) - math.pi
    m = np.remainder(a if directions == "forward" else -a, _TWO_PI)
    m[m > _TWO_PI - _SIGN_EPS] = 0.0  # 2*pi - tiny is a zero arc, not a full loop
    return m if directions == "forward" else -m


# Transforms, stacked on one axis: identity, reflection, reversal, reflection then reversal,
# as (reflect, reverse) flags.  A solution P of a transformed goal maps back by reversing P's
# order (reversal), then swapping L and R (reflection).  Reversal: a path reaches (x, y, phi)
# iff its segments in reverse order reach (x cos phi + y sin phi, x sin phi - y cos phi, phi).
# Time reversal (negating every segment) needs no transform: each word is solved for all signs.
_TRANSFORMS = ((False, False), (True, False), (False, True), (True, True))
_PHI_SIGN = (1.0, -1.0, 1.0, -1.0)  # transformed phi = sign * phi
_SWAP = {"L": "R", "R": "L", "S": "S"}


@dataclass(frozen=True)
class _Candidate:
    """One word, root and transform: L(t) <middle> last(v) solved on a transformed goal.

    ``middle`` lists (kind, coef, const): that segment's normalised value is
    coef * u + const, coef in {-1, 0, 1}.  The last arc is v = rep(alpha * t +
    beta * u + gamma * phi + delta), phi the *untransformed* goal heading.
    """

    name: str
    middle: tuple[tuple[str, int, float], ...]
    transform: int
    alpha: float
    beta: float
    gamma: float
    delta: float

    def driving_order(self, items: list) -> list:
        """(letter, item) per segment (``items``: one per letter of the word, t first, v last) in driving
        order: the transform's reflection swaps L and R, its time reversal reverses the order."""
        letters = [self.name[0]] + [kind for kind, _, _ in self.middle] + [self.name[-1]]
        refl, rev = _TRANSFORMS[self.transform]
        if refl:
            letters = [_SWAP[c] for c in letters]
        segs = list(zip(letters, items))
        if rev:
            segs.reverse()
        return segs

    def segments(self, t: float, u: float, v: float, directions: str) -> list[tuple[str, float]]:
        """(letter, normalised signed length) in driving order, zero segments dropped."""
        vals = [t] + [coef * u + const for _, coef, const in self.middle] + [v]
        segs = self.driving_order(vals)
        if directions != "both":  # a segment within _SIGN_EPS of the wrong sign is a zero segment
            sign = 1.0 if directions == "forward" else -1.0
            segs = [(c, x if sign * x > 0.0 else 0.0) for c, x in segs]
        return _merge([(c, x) for c, x in segs if abs(x) > _ZERO_SEG])


def _advance(p: complex, th: float, kind: str, s: float) -> tuple[complex, float]:
    """Unit-radius closed-form step of a pose (complex position, heading) by signed arc s."""
    if kind == "S":
        return p + s * cmath.exp(1j * th), th
    if kind == "L":
        return p + 1j * cmath.exp(1j * th) - 1j * cmath.exp(1j * (th + s)), th + s
    return p - 1j * cmath.exp(1j * th) + 1j * cmath.exp(1j * (th - s)), th - s


def _straight_constants(middle, last: str):
    """A, B, h of a word L(t) <middle> last(v) whose middle is fixed arcs and one straight S(u).

    The whole path after L(t) is the t = 0 path rotated by t about the first
    circle's centre (0, 1), so the last circle's centre c obeys
    c - i = e^{it} (A + u B), with A, B complex constants found by running the
    middle at u = 0 and u = 1 (|B| = 1).  The goal gives c - i directly:
    zm = (x - sin phi) + i (y - 1 + cos phi) for a last L, zp = (x + sin phi) +
    i (y - 1 - cos phi) for a last R.  h is the heading change of the middle.
    """

    def centre(u: float) -> tuple[complex, float]:
        p, th = 0j, 0.0
        for kind, coef, const in middle:
            p, th = _advance(p, th, kind, coef * u + const)
        return (p + 1j * cmath.exp(1j * th) if last == "L" else p - 1j * cmath.exp(1j * th)), th

    c0, h = centre(0.0)
    c1, _ = centre(1.0)
    return c0 - 1j, c1 - c0, h


# --------------------------------------------------------------------- candidate sets
#
# Three sets, each a list of blocks solved together by _solve:
#   "full":   every generic word above, all roots, all four transforms (120 candidates).  The
#             reference the tests compare the two fast sets with; exact for every restriction
#             after filtering by sign.
#   "rs":     what the 48 Reeds-Shepp words need (64 candidates): reversal only for the CCSC
#             words (the others are closed under reversal up to reflection), equal quarter arcs
#             in C|C SC|C, and middle arcs |u| <= pi in CCC.
#   "dubins": the 6 Dubins words, forward (8 candidates): LSL, LSR with u >= 0, LRL with
#             u in {a, 2pi - a}, and their reflections.  Reverse-only uses it on the time-reversed
#             goal (-x, y, -phi) and negates every segment.

_S = ("S", 1, 0.0)
_Q = (_HALF_PI, -_HALF_PI)
_CSC = [("LSL", (_S,)), ("LSR", (_S,))]
_CCSC = [(n, (("R", 0, a), _S)) for a in _Q for n in ("LRSL", "LRSR")]
_CCSCC_ALL = [("LRSLR", (("R", 0, a), _S, ("L", 0, b))) for a in _Q for b in _Q]
_CCSCC_EQUAL = [("LRSLR", (("R", 0, a), _S, ("L", 0, a))) for a in _Q]
_ALL_T = (0, 1, 2, 3)
_REFL_T = (0, 1)

# Arc-only words: (name, middle, v = alpha t + beta u + gamma phi).  Roots of LRL:
# 0: a, 1: 2pi - a, 2: -a, 3: a - 2pi (a = 2 asin(|zm|/4)); of L R(u) L(-u) R: 0: u1, 1: -u1,
# 2: u2, 3: -u2; of L R(u) L(u) R: 0: u0, 1: -u0.
_LRL = ("LRL", (("R", 1, 0.0),), (-1.0, 1.0, 1.0))  # v = phi - t + u
_LRLR_A = ("LRLR", (("R", 1, 0.0), ("L", -1, 0.0)), (1.0, -2.0, -1.0))  # v = t - 2u - phi
_LRLR_B = ("LRLR", (("R", 1, 0.0), ("L", 1, 0.0)), (1.0, 0.0, -1.0))  # v = t - phi

_SETS = {
    "full": [
        ("straight", _CSC + _CCSC + _CCSCC_ALL, (0, 1), _ALL_T),
        ("LRL", _LRL, (0, 1, 2, 3), _ALL_T),
        ("LRLR_A", _LRLR_A, (0, 1, 2, 3), _ALL_T),
        ("LRLR_B", _LRLR_B, (0, 1), _ALL_T),
    ],
    "rs": [
        ("straight", _CSC + _CCSCC_EQUAL, (0, 1), _REFL_T),
        ("straight", _CCSC, (0, 1), _ALL_T),
        ("LRL", _LRL, (0, 2), _REFL_T),
        ("LRLR_A", _LRLR_A, (0, 1, 2, 3), _REFL_T),
        ("LRLR_B", _LRLR_B, (0, 1), _REFL_T),
    ],
    "dubins": [
        ("straight", _CSC, (0,), _REFL_T),
        ("LRL", _LRL, (0, 1), _REFL_T),
    ],
}
_LRL_ROOTS = np.array([(1.0, 0.0, 0.0), (-1.0, _TWO_PI, 0.0), (-1.0, 0.0, math.pi), (1.0, -_TWO_PI, math.pi)])


@dataclass(frozen=True)
class _Block:
    kind: str
    roots: tuple[int, ...]
    transforms: tuple[int, ...]
    consts: tuple  # per kind, see _build_block
    size: int  # candidates in this block


@dataclass(frozen=True)
class _CandidateSet:
    blocks: tuple[_Block, ...]
    table: tuple[_Candidate, ...]
    alpha: np.ndarray  # (C, 1) each
    beta: np.ndarray
    gamma: np.ndarray
    delta: np.ndarray
    n_u: np.ndarray  # number of |u| terms in the length
    const: np.ndarray  # sum of the fixed quarter arcs
    u_pos: np.ndarray  # some segment equals +u
    u_neg: np.ndarray  # some segment equals -u
    fixed_ok: dict  # directions -> every fixed quarter arc has the allowed sign


def _build_set(spec) -> _CandidateSet:
    """Candidates in the order _solve fills them: block, word, root, transform."""
    table: list[_Candidate] = []
    blocks = []
    for kind, words, roots, transforms in spec:
        start = len(table)
        if kind == "straight":
            words = sorted(words, key=lambda w: w[0][-1] != "L")  # last L first: they use zm
            consts = []
            for name, middle in words:
                A, B, h = _straight_constants(middle, name[-1])
                consts.append((A, B))
                a, d = (-1.0, -h) if name[-1] == "L" else (1.0, h)  # L: v = phi - t - h; R: v = t + h - phi
                for _ in roots:
                    for tr in transforms:
                        table.append(_Candidate(name, middle, tr, a, 0.0, -a * _PHI_SIGN[tr], d))
            A = np.array([c[0] for c in consts])[:, None, None, None]
            B = np.array([c[1] for c in consts])[:, None, None, None]
            n_l = sum(1 for name, _ in words if name[-1] == "L")
            signs = np.array([1.0 if j == 0 else -1.0 for j in roots])[None, :, None, None]
            block_consts: tuple = (n_l, A.real, A.imag, B.real, B.imag, (A * np.conj(B)).real, np.abs(A) ** 2, signs)
        else:
            name, middle, (a, b, g) = words
            for _ in roots:
                for tr in transforms:
                    table.append(_Candidate(name, middle, tr, a, b, g * _PHI_SIGN[tr], 0.0))
            block_consts = (_LRL_ROOTS[list(roots)][:, :, None, None],) if kind == "LRL" else ()
        blocks.append(_Block(kind, tuple(roots), tuple(transforms), block_consts, len(table) - start))

    def col(values, dtype=float):
        return np.array(values, dtype=dtype)[:, None]

    return _CandidateSet(
        tuple(blocks),
        tuple(table),
        col([c.alpha for c in table]),
        col([c.beta for c in table]),
        col([c.gamma for c in table]),
        col([c.delta for c in table]),
        col([sum(abs(k) for _, k, _ in c.middle) for c in table]),
        col([sum(abs(k) for _, _, k in c.middle) for c in table]),
        col([any(k > 0 for _, k, _ in c.middle) for c in table], bool),
        col([any(k < 0 for _, k, _ in c.middle) for c in table], bool),
        {
            d: col([all(s * k >= 0.0 for _, _, k in c.middle) for c in table], bool)
            for d, s in (("forward", 1.0), ("reverse", -1.0))
        },
    )


_CANDIDATE_SETS = {name: _build_set(spec) for name, spec in _SETS.items()}


def _acos(c):
    """arccos, with |c| within _DISC_EPS above 1 taken as a tangency; NaN where |c| > 1 + _DISC_EPS."""
    out = np.arccos(np.clip(c, -1.0, 1.0))
    out[np.abs(c) > 1.0 + _DISC_EPS] = np.nan
    return out


def _solve(x, y, phi, directions, which=None):
    """t, u, v and total length of every candidate for goals (x, y, phi) (each (n,)): arrays (C, n).

    ``which`` names the candidate set (default: "rs" for both directions, "dubins" otherwise;
    "full" filters the generic set by sign).  Unsolvable roots have length NaN.  Returns the set
    too.  The compiled kernel's copy (:func:`_compiled_solver`) when it is in use, else
    :func:`_solve_numpy`: the same numbers.
    """
    if which is None:
        which = "rs" if directions == "both" else "dubins"
    solver = _compiled_solver()
    if solver is not None and which != "full":
        return solver.solve(x, y, phi, directions, which)
    return _solve_numpy(x, y, phi, directions, which)


def _solve_numpy(x, y, phi, directions, which):
    # long: the word families' formula table in few numpy calls, read against the compiled solver line by line
    """:func:`_solve` in numpy (the definition).  Written for few numpy calls: the search calls it on every
    expansion."""
    cs = _CANDIDATE_SETS[which]
    flip = which == "dubins" and directions == "reverse"
    if flip:  # reverse-only = forward-only to the time-reversed goal, every segment negated
        x, phi = -x, -phi
    n = x.shape[0]
    c, s = np.cos(phi), np.sin(phi)
    # Transformed goals (4, n): identity, reflection, reversal, reflection then reversal.
    X, Y, P = np.empty((4, n)), np.empty((4, n)), np.empty((4, n))
    X[0] = X[1] = x
    X[2] = X[3] = x * c + y * s
    Y[0], Y[1] = y, -y
    Y[2] = x * s - y * c
    Y[3] = -Y[2]
    P[0] = P[2] = phi
    P[1] = P[3] = -phi
    sp, cp = np.sin(P), np.cos(P)
    # zm (zp): centre of a last left (right) circle minus i, for the path after rotating by -t.
    Z = np.empty((2, 2, 4, n))  # (m | p, real | imag, transform, goal)
    Z[0, 0] = X - sp
    Z[1, 0] = X + sp
    Z[0, 1] = Y - 1.0 + cp
    Z[1, 1] = Y - 1.0 - cp
    r2 = (Z * Z).sum(axis=1)  # (2, 4, n)
    th = np.arctan2(Z[:, 1], Z[:, 0])
    t_raw = np.empty((len(cs.table), n))
    u_all = np.empty((len(cs.table), n))
    m = 0
    with np.errstate(invalid="ignore"):
        for blk in cs.blocks:
            T = len(blk.transforms)
            tsl = slice(0, T)  # transform subsets are prefixes: (0, 1) or (0, 1, 2, 3)
            R = len(blk.roots)
            if blk.kind == "straight":
                # |A + u B| = |z| gives u = -beta +- sqrt(beta^2 - |A|^2 + |z|^2); t = arg z - arg(A + u B).
                n_l, Ar, Ai, Br, Bi, beta, a2, signs = blk.consts
                K = Ar.shape[0]
                z2 = np.empty((K, 1, T, n))
                z2[:n_l, 0] = r2[0, tsl]
                z2[n_l:, 0] = r2[1, tsl]
                disc = beta * beta - a2 + z2
                disc[(disc < 0.0) & (disc > -_DISC_EPS)] = 0.0
                u = signs * np.sqrt(disc) - beta  # (K, R, T, n)
                t = np.empty((K, R, T, n))
                t[:n_l] = th[0, tsl]
                t[n_l:] = th[1, tsl]
                t -= np.arctan2(Ai + u * Bi, Ar + u * Br)
            elif blk.kind == "LRL":
                # L(t) R(u) L(v): zm = 4 sin(u/2) e^{i(t - u/2)}; a negative sin(u/2) turns it by pi.
                (roots,) = blk.consts
                q = np.sqrt(r2[0, tsl]) / 4.0
                q[(q > 1.0) & (q < 1.0 + _DISC_EPS)] = 1.0
                a = 2.0 * np.arcsin(q)
                u = roots[:, 0] * a + roots[:, 1]
                t = th[0, tsl] + 0.5 * u + roots[:, 2]
            else:
                r = np.sqrt(r2[1, tsl])
                arg_w = th[1, tsl] - _HALF_PI  # arg of W = zp / (2i)
                u = np.empty((R, T, n))
                if blk.kind == "LRLR_A":
                    # L(t) R(u) L(-u) R(v): W = -e^{i(t-u)} (2 cos u - 1), so cos u = (2 + r)/4
                    # (2 cos u - 1 = r/2 > 0: direction turned by pi) or cos u = (2 - r)/4 (= -r/2).
                    u1, u2 = _acos((2.0 + r) / 4.0), _acos((2.0 - r) / 4.0)
                    for i, j in enumerate(blk.roots):
                        u[i] = (u1, -u1, u2, -u2)[j]
                    shift = np.array([(math.pi, math.pi, 0.0, 0.0)[j] for j in blk.roots])[:, None, None]
                    t = u + arg_w + shift
                else:
                    # L(t) R(u) L(u) R(v): W = e^{it} (e^{-iu} - 2), so cos u = (20 - r^2)/16.
                    u0 = _acos((20.0 - r * r) / 16.0)
                    for i, j in enumerate(blk.roots):
                        u[i] = (u0, -u0)[j]
                    t = arg_w + np.arctan2(np.sin(u), np.cos(u) - 2.0)  # arg W - arg(e^{-iu} - 2)
            t_raw[m : m + blk.size] = t.reshape(blk.size, n)
            u_all[m : m + blk.size] = u.reshape(blk.size, n)
            m += blk.size
        rep = "forward" if which == "dubins" else directions
        v = _rep(cs.alpha * t_raw + cs.beta * u_all + cs.gamma * phi + cs.delta, rep)
        t = _rep(t_raw, rep)
        total = np.abs(t) + np.abs(v) + cs.n_u * np.abs(u_all) + cs.const
        if which == "full" and directions != "both":
            up = u_all > -_SIGN_EPS if directions == "forward" else u_all < _SIGN_EPS
            down = u_all < _SIGN_EPS if directions == "forward" else u_all > -_SIGN_EPS
            total[~((~cs.u_pos | up) & (~cs.u_neg | down) & cs.fixed_ok[directions])] = np.inf
    if flip:
        t, u_all, v = -t, -u_all, -v
    return t, u_all, v, total, cs


def _min_lengths(x, y, phi, directions, which=None) -> np.ndarray:
    return np.fmin.reduce(_solve(x, y, phi, directions, which)[3], axis=0)  # fmin skips NaN (no root)


def _min_lengths_numpy(x, y, phi, directions) -> np.ndarray:
    which = "rs" if directions == "both" else "dubins"
    return np.fmin.reduce(_solve_numpy(x, y, phi, directions, which)[3], axis=0)


# --------------------------------------------------------------------- the compiled copy


def _program(cs: _CandidateSet) -> np.ndarray:
    """The candidates of ``cs`` as the compiled kernel's program (hastar_cli/native/_kernels.c, rs_solve): one row of
    18 numbers per candidate, in _solve's order: kind, transform, and its block's constants."""
    rows = []
    for blk in cs.blocks:
        if blk.kind == "straight":
            n_l, Ar, Ai, Br, Bi, beta, a2, signs = blk.consts
            for k in range(Ar.shape[0]):
                for ri in range(len(blk.roots)):
                    for tr in blk.transforms:
                        rows.append(
                            [
                                0,
                                tr,
                                0 if k < n_l else 1,
                                Ar[k, 0, 0, 0],
                                Ai[k, 0, 0, 0],
                                Br[k, 0, 0, 0],
                                Bi[k, 0, 0, 0],
                                beta[k, 0, 0, 0],
                                a2[k, 0, 0, 0],
                                signs[0, ri, 0, 0],
                                0,
                                0,
                            ]
                        )
        elif blk.kind == "LRL":
            (roots,) = blk.consts
            for ri in range(len(blk.roots)):
                for tr in blk.transforms:
                    rows.append(
                        [1, tr, 0, 0, 0, 0, 0, 0, 0, roots[ri, 0, 0, 0], roots[ri, 1, 0, 0], roots[ri, 2, 0, 0]]
                    )
        else:
            for j in blk.roots:
                for tr in blk.transforms:
                    rows.append([2 if blk.kind == "LRLR_A" else 3, tr, 0, 0, 0, 0, 0, 0, 0, j, 0, 0])
    prog = np.array(rows, dtype=np.float64)
    assert len(prog) == len(cs.table)
    tail = np.column_stack(
        [cs.alpha[:, 0], cs.beta[:, 0], cs.gamma[:, 0], cs.delta[:, 0], cs.n_u[:, 0], cs.const[:, 0]]
    )
    return np.ascontiguousarray(np.column_stack([prog, tail.astype(np.float64)]))


#: Doubles per candidate in :func:`_words` (ShotKernel's SHOT_WORD_W: a count and 4 per segment, at most 5).
_WORD_W = 21
_LETTER = {"L": 1.0, "R": -1.0, "S": 0.0}


def _words(cs: _CandidateSet) -> np.ndarray:
    """The candidates' segments for the compiled shortest curve (ShotKernel in hastar_cli/native/_kernels.c): per
    candidate, as :meth:`_Candidate.segments` lays them out (transforms applied, driving order), the count and
    per segment (letter +1 L / -1 R / 0 S, source 0 t / 1 u / 2 v, coef, const; a u-segment is coef * u + const)."""
    rows = np.zeros((len(cs.table), _WORD_W))
    for i, c in enumerate(cs.table):
        sources = [(0, 0.0, 0.0)] + [(1, float(coef), float(const)) for _, coef, const in c.middle] + [(2, 0.0, 0.0)]
        segs = c.driving_order(sources)
        rows[i, 0] = len(segs)
        for j, (kind, (src, coef, const)) in enumerate(segs):
            rows[i, 1 + 4 * j : 5 + 4 * j] = (_LETTER[kind], src, coef, const)
    return np.ascontiguousarray(rows)


def kernel_tables(directions: Directions):
    """(program, words, flip, rep, sign) for the compiled shortest curve (ShotKernel) under ``directions``: the
    candidate set :func:`shortest_path` uses, as the compiled solver runs it; None when that solver is not in
    use (then :func:`shortest_path` is the numpy code's, and so must the caller's curve be)."""
    _check(1.0, directions)
    solver = _compiled_solver()
    if solver is None:
        return None
    which = "rs" if directions == "both" else "dubins"
    flip, rep = solver._mode(directions, which)
    sign = {"both": 0, "forward": 1, "reverse": -1}[directions]
    return solver.programs[which], solver.words[which], flip, rep, sign


class _CompiledSolver:
    """:func:`_solve_numpy` and :func:`path_length` by the compiled kernel (rs_solve, rs_lengths)."""

    _REP = {"both": 0, "forward": 1, "reverse": 2}

    def __init__(self, lib):
        self.lib = lib
        self.programs = {name: _program(_CANDIDATE_SETS[name]) for name in ("rs", "dubins")}
        self.words = {name: _words(_CANDIDATE_SETS[name]) for name in ("rs", "dubins")}

    def _mode(self, directions, which):
        flip = which == "dubins" and directions == "reverse"
        rep = "forward" if which == "dubins" else directions
        return flip, self._REP[rep]

    def solve(self, x, y, phi, directions, which):
        prog = self.programs[which]
        flip, rep = self._mode(directions, which)
        n = x.shape[0]
        C = len(prog)
        t, u, v, total = (np.empty((C, n)) for _ in range(4))
        f64 = np.ascontiguousarray
        self.lib.rs_solve(
            f64(x, dtype=np.float64),
            f64(y, dtype=np.float64),
            f64(phi, dtype=np.float64),
            n,
            prog,
            C,
            flip,
            rep,
            t,
            u,
            v,
            total,
        )
        return t, u, v, total, _CANDIDATE_SETS[which]

    def lengths(self, start, goal, radius, directions):
        """path_length for (n, 3) poses to one (3,) goal; None for other shapes."""
        s = np.asarray(start, dtype=float)
        g = np.asarray(goal, dtype=float)
        if s.ndim != 2 or s.shape[1] != 3 or g.shape != (3,):
            return None
        which = "rs" if directions == "both" else "dubins"
        prog = self.programs[which]
        flip, rep = self._mode(directions, which)
        out = np.empty(len(s))
        self.lib.rs_lengths(
            np.ascontiguousarray(s),
            len(s),
            float(g[0]),
            float(g[1]),
            float(g[2]),
            float(radius),
            prog,
            len(prog),
            flip,
            rep,
            out,
        )
        return out


_SOLVERS: dict = {}  # id(kernels module) -> solver or None, decided once per module


def _compiled_solver():
    """The compiled solver, or None (no kernels, HASTAR_PURE_NUMPY=1, or it would not give numpy's bits).

    The kernel uses libm's cos, sin, atan2, asin and acos; numpy calls libm for them on most builds, but a
    build may use its own vectorised versions (e.g. SVML on AVX-512 machines), whose last bits differ.  So
    the kernel is used only when it returns numpy's bits for t, u, v and the total of every candidate, and
    for path_length, on a fixed set of goals (near and far, every heading, the tangency cases) in every
    restriction; otherwise the numpy code runs.
    """
    from hastar_cli.native import kernels  # (cheap after the first time; the attribute is read anew, tests replace it)

    KERNELS = kernels.KERNELS
    if KERNELS is None:
        return None
    key = id(KERNELS)
    if key not in _SOLVERS:
        solver = None
        if hasattr(KERNELS, "rs_solve"):
            solver = _CompiledSolver(KERNELS)
            if not _agrees(solver):
                solver = None
        _SOLVERS[key] = solver
    return _SOLVERS[key]


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal bit for bit, every NaN counting as one value."""
    na, nb = np.isnan(a), np.isnan(b)
    return bool((na == nb).all() and (a[~na].view(np.int64) == b[~nb].view(np.int64)).all())


def _probe_goals() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    k = np.arange(1, 201)
    scale = np.repeat([0.05, 0.5, 2.0, 8.0, 40.0], 40)
    x = (2.0 * np.modf(k * 0.7548776662466927)[0] - 1.0) * scale  # additive recurrences (no RNG to import)
    y = (2.0 * np.modf(k * 0.5698402909980532)[0] - 1.0) * scale
    phi = (2.0 * np.modf(k * 0.6180339887498949)[0] - 1.0) * math.pi
    special = np.array(
        [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, math.pi / 2],
            [0.0, 0.0, -math.pi],
            [2.0, 0.0, 0.0],
            [0.0, 2.0, math.pi],
            [4.0, 0.0, 0.0],
            [0.0, 4.0, 0.0],
            [1.0, 1.0, math.pi / 2],
            [-1.0, 1.0, -math.pi / 2],
            [2.0, 2.0, 0.0],
        ]
    )
    return np.concatenate([x, special[:, 0]]), np.concatenate([y, special[:, 1]]), np.concatenate([phi, special[:, 2]])


def _agrees(solver: _CompiledSolver) -> bool:
    x, y, phi = _probe_goals()
    with np.errstate(all="ignore"):
        for directions, which in (("both", "rs"), ("forward", "dubins"), ("reverse", "dubins")):
            ref = _solve_numpy(x, y, phi, directions, which)
            got = solver.solve(x, y, phi, directions, which)
            if not all(_same(a, b) for a, b in zip(ref[:4], got[:4])):
                return False
            poses = np.column_stack([x, y, phi]) * [3.0, 3.0, 1.0]
            goal = np.array([0.7, -1.3, 0.4])
            xr, yr, pr, _ = _relative(poses, goal, 2.5)
            want = _min_lengths_numpy(xr, yr, pr, directions) * 2.5
            if not _same(want, solver.lengths(poses, goal, 2.5, directions)):
                return False
    return True
