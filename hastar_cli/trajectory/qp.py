"""One small convex QP, solved with Clarabel (an interior-point solver; sparse, maintained, no dependencies).

Why Clarabel and not OSQP: on the smoothing QPs of the TPCAP cases (banded, ~4 variables per metre,
equality-constrained motion), OSQP's ADMM ran into its 4000-iteration cap or reported infeasibility on
about half of them and took 0.1-1 s per case; Clarabel solved the same problems in 20-35 iterations,
a few milliseconds each (measured: README, "Trajectories").
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def solve_qp(P, q: np.ndarray, A, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray | None, str]:
    """min 1/2 x'Px + q'x subject to lo <= Ax <= hi (rows with lo == hi are equalities, infinite sides are
    dropped).  ``P`` and ``A`` may be dense or scipy sparse.  Returns (x, status); x is None unless solved."""
    import clarabel

    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    eq = lo == hi
    up = np.isfinite(hi) & ~eq
    down = np.isfinite(lo) & ~eq
    n_eq, n_up = int(eq.sum()), int(up.sum())
    # Clarabel's form: A x + s = b, s in (zero cone for the equalities) x (nonnegative cone): the rows of
    # A regrouped by COO index arithmetic (scipy's row slicing costs more than the solve here).
    coo = sp.coo_matrix(A)
    r, c, v = coo.row, coo.col, coo.data
    where = [(eq, 0, 1.0), (up, n_eq, 1.0), (down, n_eq + n_up, -1.0)]
    rows, cols, vals = [], [], []
    for mask, offset, sign in where:
        pos = np.cumsum(mask) - 1 + offset
        keep = mask[r]
        rows.append(pos[r[keep]])
        cols.append(c[keep])
        vals.append(sign * v[keep])
    n_rows = n_eq + n_up + int(down.sum())
    Ac = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n_rows, len(q)))
    b = np.concatenate([hi[eq], hi[up], -lo[down]])
    cones = []
    if n_eq:
        cones.append(clarabel.ZeroConeT(n_eq))
    if n_rows > n_eq:
        cones.append(clarabel.NonnegativeConeT(n_rows - n_eq))
    pc = sp.coo_matrix(P)
    upper = pc.row <= pc.col
    Pu = sp.csc_matrix((pc.data[upper], (pc.row[upper], pc.col[upper])), shape=pc.shape)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    # 1e-6 instead of Clarabel's 1e-8: the rounds re-linearise and the end pose is closed exactly
    # afterwards, so the last digits buy nothing (TPCAP 1-20: the same durations, ~25 % less time).
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = settings.tol_ktratio = 1e-6
    solver = clarabel.DefaultSolver(Pu, np.asarray(q, dtype=float), Ac, b, cones, settings)
    sol = solver.solve()
    status = str(sol.status)
    x = np.asarray(sol.x, dtype=float)
    ok = status in ("Solved", "AlmostSolved") and x.shape == (len(q),) and bool(np.isfinite(x).all())
    return (x if ok else None), status
