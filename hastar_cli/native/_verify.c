/*
 * Optional compiled kernel of exact path verification (hastar_cli/verify/sweep.py; loaded by
 * hastar_cli.native.kernels.VERIFY, None when not built or HASTAR_PURE_NUMPY is set).
 *
 * It computes, for every placement of the vehicle rectangle, its distance to the obstacles' linework and its
 * signed clearance to the map edge in double precision -- values within a few ulps of the coordinates of the
 * exact (shapely / numpy) ones (clearances) -- and runs the golden-section searches for the least clearance
 * near the closest placement on those values (golden).  They are never the verdict: verification takes them
 * as bounds (value minus a margin far above that rounding) and asks shapely for the exact value wherever a
 * bound cannot decide (a contact, an interval to bisect); the minimum clearance reported is this module's
 * value where it is above the margin.  Without this module shapely is asked everywhere: same verdicts,
 * slower.
 *
 * The distance of the rectangle (an axis-aligned box in the body frame) to a segment: 0 when the segment
 * meets the box (Liang-Barsky clip; a segment inside the box meets it), else the least of the segment's
 * endpoints to the box and the box's corners to the segment (two convex sets that do not meet are closest at
 * a vertex of one of them), compared squared; a segment whose own bounding box is no nearer than the best
 * so far is not looked at further (its envelope's distance, a lower bound, is kept as its bound).  A
 * zero-length segment is a point obstacle.
 *
 * Placements in one window (consecutive k with the same win[k]) share a Lipschitz bound per segment: a
 * segment d_j from placement a is at least d_j - (trans[a] + ... + trans[k-1]) from placement k (no body
 * point moves further), so it is evaluated again only when that bound is below the best found for k.  The
 * result is the minimum over the window's segments all the same (a skipped segment is no nearer than it).
 * trans[k - 1] = inf, or a new window, evaluates every segment.
 *
 * Arrays come in through the buffer protocol (contiguous numpy arrays), as in _kernels.c.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

/* Segments per block of the skip test (see clearances). */
#define BLOCK 8

#include "buffers.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Squared distance from point (u, v) to the box [x0, x1] x [y0, y1] (0 inside). */
static inline double point_box2(double u, double v, double x0, double x1, double y0, double y1) {
    double dx = u < x0 ? x0 - u : (u > x1 ? u - x1 : 0.0);
    double dy = v < y0 ? y0 - v : (v > y1 ? v - y1 : 0.0);
    return dx * dx + dy * dy;
}

/* Squared distance from point (px, py) to the segment (ax, ay)-(ax + dx, ay + dy), len2 = dx^2 + dy^2 > 0. */
static inline double point_segment2(double px, double py, double ax, double ay, double dx, double dy, double len2) {
    double wx = px - ax, wy = py - ay;
    double t = (wx * dx + wy * dy) / len2;
    if (t <= 0.0) return wx * wx + wy * wy;
    if (t >= 1.0) {
        wx -= dx;
        wy -= dy;
        return wx * wx + wy * wy;
    }
    wx -= t * dx;
    wy -= t * dy;
    return wx * wx + wy * wy;
}

/* One Liang-Barsky boundary: p t <= q.  Returns 0 when the clipped interval is empty. */
static inline int clip(double p, double q, double *t0, double *t1) {
    if (p == 0.0) return q >= 0.0;
    double r = q / p;
    if (p < 0.0) {
        if (r > *t1) return 0;
        if (r > *t0) *t0 = r;
    } else {
        if (r < *t0) return 0;
        if (r < *t1) *t1 = r;
    }
    return 1;
}

/* Squared distance from the box [x0, x1] x [y0, y1] to the segment (u1, v1)-(u2, v2), both in the body frame,
 * or any value >= cut when the segment's own bounding box is already at least sqrt(cut) away. */
static double box_segment2(double u1, double v1, double u2, double v2, double x0, double x1, double y0, double y1,
                           double cut) {
    double lo = u1 < u2 ? u1 : u2, hi = u1 < u2 ? u2 : u1;
    double gx = lo > x1 ? lo - x1 : (hi < x0 ? x0 - hi : 0.0);
    lo = v1 < v2 ? v1 : v2;
    hi = v1 < v2 ? v2 : v1;
    double gy = lo > y1 ? lo - y1 : (hi < y0 ? y0 - hi : 0.0);
    double g = gx * gx + gy * gy;
    if (g >= cut) return g; /* the segment's envelope is no nearer than the cut: neither is the segment */
    double du = u2 - u1, dv = v2 - v1;
    double t0 = 0.0, t1 = 1.0;
    if (clip(-du, u1 - x0, &t0, &t1) && clip(du, x1 - u1, &t0, &t1) && clip(-dv, v1 - y0, &t0, &t1) &&
        clip(dv, y1 - v1, &t0, &t1))
        return 0.0;
    double len2 = du * du + dv * dv;
    double d = point_box2(u1, v1, x0, x1, y0, y1);
    double e = point_box2(u2, v2, x0, x1, y0, y1);
    if (e < d) d = e;
    if (!(len2 > 0.0)) return d;
    e = point_segment2(x0, y0, u1, v1, du, dv, len2);
    if (e < d) d = e;
    e = point_segment2(x1, y0, u1, v1, du, dv, len2);
    if (e < d) d = e;
    e = point_segment2(x1, y1, u1, v1, du, dv, len2);
    if (e < d) d = e;
    e = point_segment2(x0, y1, u1, v1, du, dv, len2);
    if (e < d) d = e;
    return d;
}

/* Squared distance of the rectangle at (x, y, heading cos c, sin s) to segment g (ax, ay, bx, by), or a value
 * >= cut (see box_segment2). */
static inline double seg_at(const double *g, double x, double y, double c, double s, double x0, double x1, double y0,
                            double y1, double cut) {
    const double ax = g[0] - x, ay = g[1] - y, qx = g[2] - x, qy = g[3] - y;
    return box_segment2(c * ax + s * ay, -s * ax + c * ay, c * qx + s * qy, -s * qx + c * qy, x0, x1, y0, y1, cut);
}

/* Signed clearance of the rectangle at (x, y, heading cos c, sin s) to the map's edges: the least of its corners'
 * distances inside the bounds (the corners are the rectangle's extreme points). */
static inline double edge_at(double x, double y, double c, double s, double x0, double x1, double y0, double y1,
                             double bx0, double by0, double bx1, double by1) {
    double e = INFINITY;
    const double cu[4] = {x0, x1, x1, x0}, cv[4] = {y0, y0, y1, y1};
    for (int i = 0; i < 4; i++) {
        const double X = x + c * cu[i] - s * cv[i], Y = y + s * cu[i] + c * cv[i];
        double q = X - bx0;
        if (bx1 - X < q) q = bx1 - X;
        if (Y - by0 < q) q = Y - by0;
        if (by1 - Y < q) q = by1 - Y;
        if (q < e) e = q;
    }
    return e;
}

/* 0 when every window index in win[0:n] is below W, ptr is a non-decreasing table into ids[0:nids] and every id
 * is below M; else -1 with a ValueError. */
static int check_table(const int64_t *win, Py_ssize_t n, const int64_t *ptr, Py_ssize_t W, const int64_t *ids,
                       Py_ssize_t nids, Py_ssize_t M, const char *who) {
    int bad = 0;
    for (Py_ssize_t k = 0; k < n && !bad; k++)
        if (win[k] < 0 || win[k] >= W) bad = 1;
    for (Py_ssize_t w = 0; w <= W && !bad; w++)
        if (ptr[w] < 0 || ptr[w] > nids || (w > 0 && ptr[w] < ptr[w - 1])) bad = 1;
    for (Py_ssize_t i = 0; i < nids && !bad; i++)
        if (ids[i] < 0 || ids[i] >= M) bad = 1;
    if (bad) PyErr_Format(PyExc_ValueError, "%s: window or segment index out of range", who);
    return bad ? -1 : 0;
}

/*
 * clearances(poses: float64[n*3], n, trans: float64[n-1], box: (x0, x1, y0, y1) body frame,
 *            segs: float64[M*4] (ax, ay, bx, by), M, win: int64[n], ptr: int64[W+1], ids: int64[ptr[W]],
 *            bounds: (xmin, ymin, xmax, ymax), out_obst: float64[n], out_edge: float64[n])
 * out_obst[k]: distance of placement k's rectangle to the segments ids[ptr[win[k]] : ptr[win[k] + 1]]
 * (inf when none); out_edge[k]: the least signed distance of its corners to the map's edges.
 */
static PyObject *clearances(PyObject *self, PyObject *args) {
    PyObject *o_poses, *o_trans, *o_segs, *o_win, *o_ptr, *o_ids, *o_obst, *o_edge;
    Py_ssize_t n, M, W;
    double x0, x1, y0, y1, bx0, by0, bx1, by1;
    if (!PyArg_ParseTuple(args, "OnO(dddd)OnOOnO(dddd)OO", &o_poses, &n, &o_trans, &x0, &x1, &y0, &y1, &o_segs, &M,
                          &o_win, &o_ptr, &W, &o_ids, &bx0, &by0, &bx1, &by1, &o_obst, &o_edge))
        return NULL;
    Py_buffer b[8];
    PyObject *objs[8] = {o_poses, o_trans, o_segs, o_win, o_ptr, o_ids, o_obst, o_edge};
    const char *names[8] = {"poses", "trans", "segs", "win", "ptr", "ids", "out_obst", "out_edge"};
    Py_ssize_t sizes[8] = {3 * n, n > 0 ? n - 1 : 0, 4 * M, n, W + 1, 0, n, n};
    Py_ssize_t items[8] = {8, 8, 8, 8, 8, 8, 8, 8};
    int got = 0;
    for (; got < 8; got++)
        if (get_buffer(objs[got], &b[got], items[got], sizes[got], got >= 6, names[got]) < 0) break;
    double *lb = NULL;
    if (got == 8) {
        const int64_t *ptr = (const int64_t *)b[4].buf;
        if (check_table((const int64_t *)b[3].buf, n, ptr, W, (const int64_t *)b[5].buf, b[5].len / 8, M,
                        "clearances") < 0)
            got = -1;
        else {
            Py_ssize_t most = 1;
            for (Py_ssize_t w = 0; w < W; w++)
                if (ptr[w + 1] - ptr[w] > most) most = (Py_ssize_t)(ptr[w + 1] - ptr[w]);
            if ((lb = (double *)malloc((size_t)most * 6 * sizeof(double))) == NULL) {
                PyErr_NoMemory();
                got = -1;
            }
        }
    }
    if (got != 8) {
        for (int i = 0; i < (got < 0 ? 8 : got); i++) PyBuffer_Release(&b[i]);
        free(lb);
        return NULL;
    }
    const double *poses = (const double *)b[0].buf, *trans = (const double *)b[1].buf;
    const double *segs = (const double *)b[2].buf;
    const int64_t *win = (const int64_t *)b[3].buf, *ptr = (const int64_t *)b[4].buf, *ids = (const int64_t *)b[5].buf;
    double *obst = (double *)b[6].buf, *edge = (double *)b[7].buf;
    Py_BEGIN_ALLOW_THREADS
    /* The window's segments copied side by side (ws), and per segment key = (its distance when last evaluated)
     * + (the window's running travel then): its bound at placement k is key - travel(k). */
    double *key = lb, *ws = lb, *bkey = lb;
    int64_t nearest = -1, m = 0;
    double travel = 0.0;
    for (Py_ssize_t k = 0; k < n; k++) {
        const double x = poses[3 * k], y = poses[3 * k + 1], c = cos(poses[3 * k + 2]), s = sin(poses[3 * k + 2]);
        edge[k] = edge_at(x, y, c, s, x0, x1, y0, y1, bx0, by0, bx1, by1);
        const int64_t w = win[k];
        const int moved = k == 0 || win[k - 1] != w;
        if (moved || !(trans[k - 1] < INFINITY)) {
            const int64_t lo = ptr[w];
            m = ptr[w + 1] - lo;
            ws = lb + m;
            bkey = lb + 5 * m;
            for (int64_t i = 0; i < m; i++) {
                if (moved) {
                    const double *g = segs + 4 * ids[lo + i];
                    ws[4 * i] = g[0];
                    ws[4 * i + 1] = g[1];
                    ws[4 * i + 2] = g[2];
                    ws[4 * i + 3] = g[3];
                }
                key[i] = -INFINITY;
            }
            if (moved) nearest = -1;
            travel = 0.0;
            for (int64_t blk = 0; blk * BLOCK < m; blk++) bkey[blk] = -INFINITY;
        } else {
            travel += trans[k - 1];
        }
        double best = INFINITY, best2 = INFINITY;
        int64_t best_i = -1;
        /* the segment nearest to the previous placement first: a good bound to skip the others by */
        if (nearest >= 0) {
            best2 = seg_at(ws + 4 * nearest, x, y, c, s, x0, x1, y0, y1, INFINITY);
            best = sqrt(best2);
            key[nearest] = best + travel;
            best_i = nearest;
        }
        /* blocks of BLOCK segments: bkey[b] <= every key in block b; a block whose bkey proves each of its
         * segments no nearer than the best so far is skipped whole (the same decisions as testing each) */
        for (int64_t blk = 0; blk * BLOCK < m; blk++) {
            if (!(bkey[blk] - travel < best)) continue;
            const int64_t end = (blk + 1) * BLOCK < m ? (blk + 1) * BLOCK : m;
            double low = INFINITY;
            for (int64_t i = blk * BLOCK; i < end; i++) {
                if (i != nearest && key[i] - travel < best) {
                    const double d2 = seg_at(ws + 4 * i, x, y, c, s, x0, x1, y0, y1, best2);
                    const double d = sqrt(d2);
                    key[i] = d + travel;
                    if (d2 < best2) {
                        best2 = d2;
                        best = d;
                        best_i = i;
                    }
                }
                if (key[i] < low) low = key[i];
            }
            bkey[blk] = low;
        }
        if (nearest >= 0 && key[nearest] < bkey[nearest / BLOCK]) bkey[nearest / BLOCK] = key[nearest];
        obst[k] = best;
        nearest = best_i;
    }
    Py_END_ALLOW_THREADS
    free(lb);
    for (int i = 0; i < 8; i++) PyBuffer_Release(&b[i]);
    Py_RETURN_NONE;
}

/* The pose at fraction t of a step (as hastar_cli.verify.motion.Motion.poses): m = x0, y0, psi0, s, k, dx, dy,
 * dpsi, arc (1: the arc of length s and curvature k plus t * (dx, dy, dpsi); 0: p0 plus t * (dx, dy, dpsi)). */
static inline void step_pose(const double *m, double t, double *out) {
    double x = m[0], y = m[1], psi = m[2];
    if (m[8] != 0.0) {
        const double st = m[3] * t, half = 0.5 * m[4] * st, u = M_PI * (half / M_PI);
        const double chord = u == 0.0 ? st : st * (sin(u) / u), mid = m[2] + half;
        x += chord * cos(mid);
        y += chord * sin(mid);
        psi += m[4] * st;
    }
    out[0] = x + t * m[5];
    out[1] = y + t * m[6];
    out[2] = psi + t * m[7];
}

/* Distance of the rectangle at (x, y, psi) to the segments segs[ids[0:m]] (inf when m = 0), or its map-edge
 * clearance when !obst. */
static double clearance_at(const double *p, int obst, const double *segs, const int64_t *ids, int64_t m,
                           const double *box, const double *bounds) {
    const double c = cos(p[2]), s = sin(p[2]);
    if (!obst) return edge_at(p[0], p[1], c, s, box[0], box[1], box[2], box[3], bounds[0], bounds[1], bounds[2], bounds[3]);
    double best2 = INFINITY;
    for (int64_t i = 0; i < m; i++) {
        const double d2 = seg_at(segs + 4 * ids[i], p[0], p[1], c, s, box[0], box[1], box[2], box[3], best2);
        if (d2 < best2) best2 = d2;
    }
    return sqrt(best2);
}

/*
 * golden(searches: float64[q*12] (x0, y0, psi0, s, k, dx, dy, dpsi, arc, obst, a, b per search), q,
 *        win: int64[q], box: (x0, x1, y0, y1), segs: float64[M*4], M, ptr: int64[W+1], W, ids,
 *        bounds: (xmin, ymin, xmax, ymax), out: float64[q*10])
 * Golden-section search for the least clearance on fraction [a, b] of a step, as the interpreted
 * hastar_cli.verify.sweep.golden does it (30 iterations after the first two points), with clearance_at's values
 * (to window win[i]'s segments, or to the map edge).  out per search: tau_c, f(tau_c), pose at tau_c (3),
 * tau_d, f(tau_d), pose at tau_d (3): the final bracket's two points.
 */
static PyObject *golden(PyObject *self, PyObject *args) {
    PyObject *o_q, *o_win, *o_segs, *o_ptr, *o_ids, *o_out;
    Py_ssize_t q, M, W;
    double box[4], bounds[4];
    if (!PyArg_ParseTuple(args, "OnO(dddd)OnOnO(dddd)O", &o_q, &q, &o_win, &box[0], &box[1], &box[2], &box[3],
                          &o_segs, &M, &o_ptr, &W, &o_ids, &bounds[0], &bounds[1], &bounds[2], &bounds[3], &o_out))
        return NULL;
    Py_buffer b[6];
    PyObject *objs[6] = {o_q, o_win, o_segs, o_ptr, o_ids, o_out};
    const char *names[6] = {"searches", "win", "segs", "ptr", "ids", "out"};
    Py_ssize_t sizes[6] = {12 * q, q, 4 * M, W + 1, 0, 10 * q};
    int got = 0;
    for (; got < 6; got++)
        if (get_buffer(objs[got], &b[got], 8, sizes[got], got == 5, names[got]) < 0) break;
    if (got == 6 && check_table((const int64_t *)b[1].buf, q, (const int64_t *)b[3].buf, W,
                                (const int64_t *)b[4].buf, b[4].len / 8, M, "golden") < 0)
        got = -1;
    if (got != 6) {
        for (int i = 0; i < (got < 0 ? 6 : got); i++) PyBuffer_Release(&b[i]);
        return NULL;
    }
    const double *sq = (const double *)b[0].buf, *segs = (const double *)b[2].buf;
    const int64_t *win = (const int64_t *)b[1].buf, *ptr = (const int64_t *)b[3].buf, *ids = (const int64_t *)b[4].buf;
    double *out = (double *)b[5].buf;
    Py_BEGIN_ALLOW_THREADS
    const double g = (sqrt(5.0) - 1.0) / 2.0;
    for (Py_ssize_t i = 0; i < q; i++) {
        const double *m = sq + 12 * i;
        const int obst = m[9] != 0.0;
        const int64_t *wid = ids + ptr[win[i]];
        const int64_t nw = ptr[win[i] + 1] - ptr[win[i]];
        double a = m[10], bb = m[11];
        double c = bb - g * (bb - a), d = a + g * (bb - a);
        double pc[3], pd[3];
        step_pose(m, c, pc);
        step_pose(m, d, pd);
        double fc = clearance_at(pc, obst, segs, wid, nw, box, bounds);
        double fd = clearance_at(pd, obst, segs, wid, nw, box, bounds);
        for (int it = 0; it < 30; it++) {
            if (fc < fd) {
                bb = d;
                d = c;
                fd = fc;
                pd[0] = pc[0], pd[1] = pc[1], pd[2] = pc[2];
                c = bb - g * (bb - a);
                step_pose(m, c, pc);
                fc = clearance_at(pc, obst, segs, wid, nw, box, bounds);
            } else {
                a = c;
                c = d;
                fc = fd;
                pc[0] = pd[0], pc[1] = pd[1], pc[2] = pd[2];
                d = a + g * (bb - a);
                step_pose(m, d, pd);
                fd = clearance_at(pd, obst, segs, wid, nw, box, bounds);
            }
        }
        double *o = out + 10 * i;
        o[0] = c, o[1] = fc, o[2] = pc[0], o[3] = pc[1], o[4] = pc[2];
        o[5] = d, o[6] = fd, o[7] = pd[0], o[8] = pd[1], o[9] = pd[2];
    }
    Py_END_ALLOW_THREADS
    for (int i = 0; i < 6; i++) PyBuffer_Release(&b[i]);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"clearances", clearances, METH_VARARGS,
     "Per placement: distance to the window's segments and signed map-edge clearance (bounds for verify)."},
    {"golden", golden, METH_VARARGS, "Golden-section searches for the least clearance on steps (the same values)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_verify", "hastar compiled verification kernel", -1,
                                    methods};

PyMODINIT_FUNC PyInit__verify(void) { return PyModule_Create(&module); }
