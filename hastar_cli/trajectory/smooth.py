"""Smoothing one gear segment: a continuous curvature profile inside a corridor around the coarse path.

The coarse path's steering is piecewise constant (the paper's primitives switch between fixed angles
instantly).  A car follows a steering jump only by stopping to turn the wheels; a gradual change lets it
keep moving, at a speed the steering-rate limit bounds (delta_rate = v * d delta / ds).  So the curvature
kappa(s) of each gear segment is re-optimised as a piecewise-linear function of arc length (knots
:data:`KNOT` metres apart plus one at every steering jump; each row step takes the value at its middle):

    minimise    1/2 sum_m (kappa_{m+1} - kappa_m)^2 / H_m              (the integral of kappa'^2 ds)
              + W_DEV sum_m H_m |pose_m - coarse pose_m|^2             (stay central in the corridor)
              + RHO sum_m slack_m                                       (corridor violations, if any)
    subject to  knot pose m+1 = motion(knot pose m, kappa_m, kappa_{m+1})  (exact arcs, linearised)
                start and end pose of the segment unchanged
                |kappa| <= tan(delta_max) / L
                |x_m - x̄_m|, |y_m - ȳ_m|, rmax |psi_m - psī_m| <= r_m + slack_m

as a sequential QP: up to :data:`ROUNDS` linearise-solve rounds (the poses as variables, so each QP is
banded and sparse), then Newton steps that meet the end pose exactly (:func:`close_end`).  The corridor
radius r_m is a share of the exact clearance of the coarse body there (:func:`corridor`); the caller's
exact check of the continuous motion has the last word.  Pure: numpy, scipy.sparse, clarabel.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from hastar_cli.trajectory.qp import solve_qp
from hastar_cli.trajectory.segments import Segment, step_jacobians

#: Knot spacing of the curvature profile, metres.
KNOT = 1.0
#: Weight of the pose deviation against the curvature smoothness.
W_DEV = 1e-2
#: Cost per metre of corridor violation: the slack keeps every QP feasible.
RHO = 1e3
#: Largest change of a knot's curvature in the first round (1/m), 0.3 times that in each next one: keeps
#: the linearisation honest and the rounds converging.
TRUST = 0.3
#: Linearise-solve rounds.
ROUNDS = 3
#: The QP keeps |kappa| this fraction below the limit, so the end-pose closure has room.
KAPPA_MARGIN = 1e-4

#: ``check(poses, kappa, gear, h) -> (clear, why)``: the exact check of a run of constant-curvature steps.
MotionCheck = Callable[[np.ndarray, np.ndarray, int, np.ndarray], tuple[bool, str]]


@dataclass(frozen=True)
class Smoothed:
    kappa: np.ndarray  # (N,) curvature per step, 1/m
    poses: np.ndarray  # (N + 1, 3)
    closed: bool  # the exactly integrated end pose is the target (1e-10 m / rad)
    status: str  # the last QP's status


def corridor(
    clearance: np.ndarray, rmax: float, share: float = 0.25, cap: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Per-node half-widths (position m, heading rad) from the exact clearance of the coarse body.

    A pose within (r, r, r / rmax) of the coarse one moves no body point by more than (sqrt(2) + 1) r
    (``rmax``: the farthest body corner from the rear axle); ``share`` = 0.25 keeps that at 60 % of the
    smallest clearance of the node and its two neighbours."""
    c = np.asarray(clearance, dtype=float)
    c = np.minimum(c, np.minimum(np.r_[c[1:], c[-1]], np.r_[c[0], c[:-1]]))
    r = np.clip(share * c, 0.0, cap)
    return r, r / rmax


def knots_of(seg: Segment) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(node index of each knot (M,), for each step the knot interval holding its middle (N,) and the weight
    of the interval's second knot there (N,)): kappa_step = (1 - w) kappa[pos] + w kappa[pos + 1]."""
    node_s = np.concatenate([[0.0], np.cumsum(seg.h)])
    total = node_s[-1]
    m = max(4, int(math.ceil(total / KNOT)) + 1)
    idx = np.clip(np.searchsorted(node_s, np.linspace(0.0, total, m)), 0, len(node_s) - 1)
    jumps = np.nonzero(np.abs(np.diff(seg.kappa)) > 1e-9)[0] + 1  # nodes between steps of different curvature
    idx = np.unique(np.r_[0, idx, jumps, len(node_s) - 1])
    ks = node_s[idx]
    mid = 0.5 * (node_s[:-1] + node_s[1:])
    pos = np.clip(np.searchsorted(ks, mid, side="right") - 1, 0, len(ks) - 2)
    w = (mid - ks[pos]) / (ks[pos + 1] - ks[pos])
    return idx, pos, w


def interpolate(kn: np.ndarray, pos: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Step curvatures from knot curvatures (see :func:`knots_of`)."""
    return (1.0 - w) * kn[pos] + w * kn[pos + 1]


def fit_knots(kappa: np.ndarray, h: np.ndarray, pos: np.ndarray, w: np.ndarray, m: int) -> np.ndarray:
    """Knot curvatures whose interpolation is nearest ``kappa`` (least squares weighted by step length);
    the normal equations are tridiagonal.  (Elementwise numpy only: BLAS threads cost more than they save
    on these sizes when the machine is busy.)"""
    from scipy.linalg import solve_banded

    a, b = h * (1.0 - w), h * w
    diag = np.bincount(pos, a * (1.0 - w), m) + np.bincount(pos + 1, b * w, m) + 1e-12
    off = np.bincount(pos, a * w, m - 1)
    rhs = np.bincount(pos, a * kappa, m) + np.bincount(pos + 1, b * kappa, m)
    ab = np.zeros((3, m))
    ab[0, 1:], ab[1], ab[2, :-1] = off, diag, off
    return solve_banded((1, 1), ab, rhs)


def sensitivities(poses: np.ndarray, s: np.ndarray, kappa: np.ndarray, at: np.ndarray) -> np.ndarray:
    """d pose_k / d kappa_j of the nodes ``at`` (K,) for every step j: (3, K, N), exact to first order.

    Changing step j's curvature moves its end (:func:`step_jacobians`) and turns everything after it
    about that end."""
    _, dk = step_jacobians(poses, s, kappa)
    j = np.arange(len(s))
    before = (j[None, :] < at[:, None]).astype(float)
    rx = poses[at, 0][:, None] - poses[1:, 0][None, :]
    ry = poses[at, 1][:, None] - poses[1:, 1][None, :]
    out = np.empty((3, len(at), len(s)))
    out[0] = before * (dk[None, :, 0] - ry * dk[None, :, 2])
    out[1] = before * (dk[None, :, 1] + rx * dk[None, :, 2])
    out[2] = before * dk[None, :, 2]
    return out


def knot_jacobians(
    poses: np.ndarray, s: np.ndarray, kappa: np.ndarray, idx: np.ndarray, pos: np.ndarray, w: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The linearised motion from knot m to knot m + 1.

    Returns (D (M-1, 2): each interval's end minus start position; B0, B1 (M-1, 3): d end pose / d the
    interval's first and second knot curvature).  A change of the interval's start pose moves it
    rigidly: d end / d start heading is (-D_y, D_x, 1)."""
    _, dk = step_jacobians(poses, s, kappa)
    end = idx[pos + 1]
    rx = poses[end, 0] - poses[1:, 0]
    ry = poses[end, 1] - poses[1:, 1]
    per_step = np.column_stack([dk[:, 0] - ry * dk[:, 2], dk[:, 1] + rx * dk[:, 2], dk[:, 2]])
    m = len(idx)
    B0 = np.column_stack([np.bincount(pos, per_step[:, c] * (1.0 - w), m - 1) for c in range(3)])
    B1 = np.column_stack([np.bincount(pos, per_step[:, c] * w, m - 1) for c in range(3)])
    D = poses[idx[1:], :2] - poses[idx[:-1], :2]
    return D, B0, B1


def _round_qp(seg, coarse, r_pos, r_psi, rmax, kn, kq, idx, pos, w, H, P_smooth, target_end, trust, end_box):
    """The QP of one round, linearised at knot curvatures ``kn``: variables dk (M), dp (M x 3), slack (M)."""
    s = seg.gear * seg.h
    m = len(idx)
    kap = interpolate(kn, pos, w)
    poses = seg.poses(kap)
    D, B0, B1 = knot_jacobians(poses, s, kap, idx, pos, w)
    scale = np.array([1.0, 1.0, rmax])  # heading measured as the far corner moves
    dev0 = (poses[idx] - coarse[idx]) * scale
    nv = 5 * m  # dk (m), dp (3 m, knot-major), slack (m)
    k = np.arange(1, m)
    # Motion rows (3 per interval): dp_k - dp_{k-1} - (rigid turn of the interval) dpsi_{k-1} - B dk = 0;
    # an interval's steps interpolate knots k - 1 and k only, so B has two columns per row.
    r_dyn = (3 * (k - 1))[:, None] + np.arange(3)[None, :]  # (m-1, 3)
    cur = m + 3 * k[:, None] + np.arange(3)[None, :]
    prev = cur - 3
    turn = np.column_stack([D[:, 1], -D[:, 0]])  # minus d (x, y)_k / d psi_{k-1} = -(-D_y, D_x)
    rows = [r_dyn, r_dyn, r_dyn[:, :2], r_dyn, r_dyn]
    cols = [
        cur,
        prev,
        np.repeat(prev[:, 2:3], 2, axis=1),
        np.repeat((k - 1)[:, None], 3, axis=1),
        np.repeat(k[:, None], 3, axis=1),
    ]
    vals = [np.ones((m - 1, 3)), -np.ones((m - 1, 3)), turn, -B0, -B1]
    n_dyn = 3 * (m - 1)
    # Corridor rows (2 per knot and coordinate): scale dp - slack <= rad - dev0, scale dp + slack >= -rad - dev0.
    kk = np.arange(m)
    rad = np.column_stack([r_pos[idx], r_pos[idx], r_psi[idx] * rmax])
    r_c = n_dyn + 2 * (3 * kk[:, None] + np.arange(3)[None, :])  # (m, 3): the first of each pair
    pcol = m + 3 * kk[:, None] + np.arange(3)[None, :]
    scol = np.repeat((4 * m + kk)[:, None], 3, axis=1)
    sc3 = np.broadcast_to(scale, (m, 3))
    rows += [r_c, r_c, r_c + 1, r_c + 1]
    cols += [pcol, scol, pcol, scol]
    vals += [sc3, -np.ones((m, 3)), sc3, np.ones((m, 3))]
    n_rows = n_dyn + 6 * m
    lo = np.zeros(n_rows)
    hi = np.zeros(n_rows)
    first = r_c.reshape(-1)
    lo[first], hi[first] = -np.inf, (rad - dev0).reshape(-1)
    lo[first + 1], hi[first + 1] = (-rad - dev0).reshape(-1), np.inf
    # Variable bounds (identity rows): the curvature limit and trust region, start and end fixed, slack >= 0.
    end_err = target_end - poses[-1]
    vlo = np.r_[np.maximum(-kq - kn, -trust), np.full(3 * m, -np.inf), np.zeros(m)]
    vhi = np.r_[np.minimum(kq - kn, trust), np.full(3 * m, np.inf), np.full(m, np.inf)]
    vlo[m : m + 3] = vhi[m : m + 3] = 0.0  # the start stays
    if end_box is None:
        vlo[4 * m - 3 : 4 * m] = vhi[4 * m - 3 : 4 * m] = end_err  # the end is met
    else:  # the end within the box around the target
        vlo[4 * m - 3 : 4 * m], vhi[4 * m - 3 : 4 * m] = end_err - end_box, end_err + end_box
    rows.append(n_rows + np.arange(nv))
    cols.append(np.arange(nv))
    vals.append(np.ones(nv))
    A = sp.coo_matrix(
        (
            np.concatenate([np.ravel(v) for v in vals]),
            (np.concatenate([np.ravel(r) for r in rows]), np.concatenate([np.ravel(c) for c in cols])),
        ),
        shape=(n_rows + nv, nv),
    )
    wk = W_DEV * 0.5 * (np.r_[H, 0.0] + np.r_[0.0, H])
    w3 = np.repeat(wk, 3) * np.tile(scale * scale, m)
    ps = P_smooth.tocoo()
    P = sp.coo_matrix(
        (np.r_[ps.data, 2.0 * w3], (np.r_[ps.row, m + np.arange(3 * m)], np.r_[ps.col, m + np.arange(3 * m)])),
        shape=(nv, nv),
    )
    q = np.r_[P_smooth @ kn, 2.0 * w3 * (dev0 / scale).reshape(-1), np.full(m, RHO)]
    x, status = solve_qp(P, q, A, np.r_[lo, vlo], np.r_[hi, vhi])
    return x, status, end_err


def smooth_window(
    seg: Segment,
    coarse: np.ndarray,
    r_pos: np.ndarray,
    r_psi: np.ndarray,
    kmax: float,
    rmax: float,
    end_box: np.ndarray | None = None,
) -> Smoothed:
    """Re-optimise ``seg``'s curvature inside the corridor (see the module docstring).

    ``coarse`` (N + 1, 3): the coarse poses, on which the corridor (``r_pos``, ``r_psi`` per node) is centred;
    the result starts at ``seg.start`` and ends at ``coarse[-1]``, or anywhere within ``end_box`` (half-widths
    in x, y, psi) of it."""
    idx, pos, w = knots_of(seg)
    ks = np.concatenate([[0.0], np.cumsum(seg.h)])[idx]
    m = len(idx)
    H = np.diff(ks)
    kq = kmax * (1.0 - KAPPA_MARGIN)
    kn = np.clip(fit_knots(seg.kappa, seg.h, pos, w, m), -kq, kq)
    Dm = sp.diags([-np.ones(m - 1), np.ones(m - 1)], [0, 1], shape=(m - 1, m))
    P_smooth = (Dm.T @ sp.diags(1.0 / H) @ Dm).tocsc() + sp.identity(m, format="csc") * 1e-8
    target = coarse[-1]
    status = "not run"
    for rnd in range(ROUNDS):
        x, status, end_err = _round_qp(
            seg, coarse, r_pos, r_psi, rmax, kn, kq, idx, pos, w, H, P_smooth, target, TRUST * 0.3**rnd, end_box
        )
        if x is None:
            if rnd == 0:
                return Smoothed(seg.kappa, seg.poses(), False, status)
            break
        dk = x[:m]
        kn = np.clip(kn + dk, -kq, kq)
        if float(np.abs(dk).max()) < 1e-6 and float(np.abs(end_err).max()) < 1e-6:
            break
    if end_box is None:
        kap, closed = close_end(seg, interpolate(kn, pos, w), target, kmax)
    else:  # the rounds' last linearisation error must fit the box too
        kap = interpolate(kn, pos, w)
        closed = bool((np.abs(seg.poses(kap)[-1] - target) <= end_box).all())
    return Smoothed(kap, seg.poses(kap), closed, status)


def close_end(
    seg: Segment, kappa: np.ndarray, target: np.ndarray, kmax: float, tol: float = 1e-10
) -> tuple[np.ndarray, bool]:
    """Newton steps on the end pose, each the smallest change (sum dk^2 / h) within the curvature limit that
    makes the linearised end pose ``target``.  True when the exactly integrated end is within ``tol``."""
    s = seg.gear * seg.h
    kap = kappa.copy()
    n = len(kap)
    for _ in range(8):
        poses = seg.poses(kap)
        err = target - poses[-1]
        if float(np.abs(err).max()) <= tol:
            return kap, True
        step = _min_norm_step(sensitivities(poses, s, kap, np.array([n]))[:, 0, :], err, seg.h, kap, kmax)
        if step is None:
            return kap, False
        kap = np.clip(kap + step, -kmax, kmax)
    return kap, bool(float(np.abs(target - seg.poses(kap)[-1]).max()) <= tol)


def _min_norm_step(J: np.ndarray, err: np.ndarray, h: np.ndarray, kap: np.ndarray, kmax: float) -> np.ndarray | None:
    """argmin sum dk^2 / h subject to J dk = err and |kap + dk| <= kmax, by an active set: a step pushed past
    the limit is held at it and the rest solved again (at most one pass per step held)."""
    dk = np.zeros(len(kap))
    free = np.ones(len(kap), dtype=bool)
    for _ in range(len(kap)):
        Jf = J[:, free] * h[free]
        rest = err - (J[:, ~free] * dk[~free]).sum(axis=1)
        try:
            lam = np.linalg.solve((Jf[:, None, :] * J[None, :, free]).sum(axis=2), rest)
        except np.linalg.LinAlgError:
            return None
        dk[free] = (Jf * lam[:, None]).sum(axis=0)
        over = free & (np.abs(kap + dk) > kmax)
        if not over.any():
            return dk
        dk[over] = np.sign(kap[over] + dk[over]) * kmax - kap[over]
        free &= ~over
        if free.sum() < 3:
            return None
    return None


def smooth_segment(
    seg: Segment,
    clearance: np.ndarray,
    kmax: float,
    rmax: float,
    check: MotionCheck,
    end_box: np.ndarray | None = None,
) -> tuple[np.ndarray, list[str]]:
    """Smooth ``seg``'s steering jumps, its start and end poses unchanged.

    The result is kept only if ``check`` (the exact check of its continuous motion) passes, in the corridor
    or, on a second try, in one a third as wide.  Returns the curvature per step and a note when the coarse
    shape was kept (none: smoothed).  (Smoothing windows around single jumps instead, ends fixed, was
    tried: on TPCAP 1-20 it smoothed no segment the whole-segment problem could not, at twice the time.)"""
    if len(seg.h) < 3 or not (np.abs(np.diff(seg.kappa)) > 1e-9).any():
        return seg.kappa.copy(), []
    r_pos, r_psi = corridor(clearance, rmax)
    smoothed, why = _smooth_piece(seg, seg.poses(), r_pos, r_psi, kmax, rmax, check, None)
    if smoothed is None and end_box is not None:  # the last segment may end anywhere within the goal tolerance
        smoothed, why = _smooth_piece(seg, seg.poses(), r_pos, r_psi, kmax, rmax, check, end_box)
    if smoothed is None:
        return seg.kappa.copy(), [f"coarse shape kept, only slowed down: {why}"]
    return smoothed, []


def _smooth_piece(
    piece: Segment,
    coarse: np.ndarray,
    r_pos: np.ndarray,
    r_psi: np.ndarray,
    kmax: float,
    rmax: float,
    check: MotionCheck,
    end_box: np.ndarray | None,
) -> tuple[np.ndarray | None, str]:
    """The piece's smoothed curvature, from the corridor or one a third as wide, or (None, why not)."""
    why = ""
    for shrink in (1.0, 1.0 / 3.0):
        sm = smooth_window(piece, coarse, r_pos * shrink, r_psi * shrink, kmax, rmax, end_box)
        if not sm.closed:
            return None, f"no smooth steering within the limit keeps its end pose ({sm.status})"
        ok, why = check(sm.poses, sm.kappa, piece.gear, piece.h)
        if ok:
            return sm.kappa, ""
    return None, f"the smoothed motion fails the exact check ({why})"
