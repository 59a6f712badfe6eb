/*
 * Optional compiled kernels for hastar (see hastar_cli/native/kernels.py, which falls back to numpy when this
 * module is not built).  Every function reproduces the numpy code's floating-point arithmetic operation
 * for operation: the build uses -ffp-contract=off (no fused multiply-add) and never -ffast-math (only
 * -fno-trapping-math and -fno-math-errno, which let comparisons and sqrt vectorise without changing any
 * value), and expressions keep numpy's grouping, so the answers are the same bits.
 *
 * Arrays come in through the buffer protocol (contiguous numpy arrays), so no numpy headers are needed.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "buffers.h"
#include "length_api.h"

/*
 * chebyshev_field(occupied: uint8[H*W], H, W, out: uint8[H*W])
 * out[i, j] = Chebyshev (chessboard) distance in cells from (i, j) to the nearest occupied cell, capped at 255;
 * cells past the array count as occupied.  Two passes of the unit-weight 8-neighbour chamfer, which is exact
 * for this metric.
 */
static PyObject *chebyshev_field(PyObject *self, PyObject *args) {
    PyObject *o_occ, *o_out;
    Py_ssize_t H, W;
    if (!PyArg_ParseTuple(args, "OnnO", &o_occ, &H, &W, &o_out)) return NULL;
    Py_buffer occ, out;
    if (get_buffer(o_occ, &occ, 1, H * W, 0, "occupied") < 0) return NULL;
    if (get_buffer(o_out, &out, 1, H * W, 1, "out") < 0) {
        PyBuffer_Release(&occ);
        return NULL;
    }
    const uint8_t *a = (const uint8_t *)occ.buf;
    uint8_t *dst = (uint8_t *)out.buf;
    const Py_ssize_t W2 = W + 2;
    /* (H+2) x (W+2) work array whose border ring is 0: the outside counts as occupied. */
    uint8_t *d = (uint8_t *)calloc((size_t)((H + 2) * W2), 1);
    if (d == NULL) {
        PyBuffer_Release(&occ);
        PyBuffer_Release(&out);
        return PyErr_NoMemory();
    }
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t i = 1; i <= H; i++) {
        uint8_t *row = d + i * W2, *up = row - W2;
        const uint8_t *arow = a + (i - 1) * W;
        for (Py_ssize_t j = 1; j <= W; j++) {
            int m = up[j - 1] < up[j] ? up[j - 1] : up[j];
            m = m < up[j + 1] ? m : up[j + 1];
            m = m < row[j - 1] ? m : row[j - 1];
            m = m < 254 ? m + 1 : 255;
            row[j] = arow[j - 1] ? 0 : (uint8_t)m;
        }
    }
    for (Py_ssize_t i = H; i >= 1; i--) {
        uint8_t *row = d + i * W2, *dn = row + W2;
        for (Py_ssize_t j = W; j >= 1; j--) {
            int m = dn[j - 1] < dn[j] ? dn[j - 1] : dn[j];
            m = m < dn[j + 1] ? m : dn[j + 1];
            m = m < row[j + 1] ? m : row[j + 1];
            m = m < 254 ? m + 1 : 255;
            row[j] = row[j] < m ? row[j] : (uint8_t)m;
        }
        memcpy(dst + (i - 1) * W, row + 1, (size_t)W);
    }
    Py_END_ALLOW_THREADS
    free(d);
    PyBuffer_Release(&occ);
    PyBuffer_Release(&out);
    Py_RETURN_NONE;
}

/* floor() for finite |x| < 2^62, exact (the libm call is the slow part of a lookup otherwise). */
static inline double exact_floor(double x) {
    double t = (double)(int64_t)x; /* truncation towards zero, exact for such x */
    return (t > x) ? t - 1.0 : t;
}

/*
 * first_hits(field: uint8[ny*nx], nx, ny, lx: f64[P*K*C], ly: f64[P*K*C], P, K, C, inv_res, step_sample,
 *            x0, y0, psi, c, s) -> tuple of P ints;  free_primitives(same) -> list
 *
 * For every primitive p: the index of its first checked pose k with a centerline sample in an occupied cell
 * (K when none).  Sample (p, k, i) sits at lx/ly[(p*K + k)*C + i] in the vehicle frame; a world point
 * (wx, wy) is in cell (ix, iy) = (floor(wx * inv_res), floor(wy * inv_res)), occupied when off the grid or
 * when field[iy*nx + ix] = 0; otherwise field holds the Chebyshev distance d (cells) to the nearest occupied
 * cell (chebyshev_field).  Every sample looked up uses exactly the numpy check's arithmetic
 * (wx = x0 + c*lx - s*ly, wy = y0 + s*lx + c*ly, floor of the product with inv_res).
 *
 * Samples proven free are not looked up.  step_sample bounds (in cells) the distance between samples i and
 * i+1 of one pose (rigid-motion invariant, computed in the vehicle frame), so sample j is within
 * |j - i| step_sample cells of sample i.  When sample i has distance d >= 1 and that bound is <= d - 1 - 2e-6,
 * the computed coordinates differ by less than d - 1 in each axis (their rounding errors are far below 1e-6
 * cell); for reals |a - b| < n implies |floor(a) - floor(b)| <= n, so the cell of sample j is within
 * Chebyshev distance d - 1 of the cell of sample i: on the grid and free, as the dense check would find it.
 */
typedef struct {
    const uint8_t *f;
    Py_ssize_t nx, ny;
    const double *lx, *ly;
    Py_ssize_t P, K, C;
    double x0, y0, c, s, inv, sc;
    /* Optional (NULL = none) covering discs, triples (ax, ay, need) in the vehicle frame: discs[3p..] covers
     * every sample of primitive p (in open space one lookup then proves the whole branch free). */
    const double *discs;
} hits_args;

/*
 * Covering discs.  A disc of centre a and radius r (vehicle frame) holding a group of samples is stored with
 * need = M + 1, M = floor(r / res + 1e-6) + 1 (or 256, never met, when that exceeds the field's cap).  When
 * the field value d at a's cell (computed with the samples' arithmetic) is >= need, every cell within
 * Chebyshev distance d - 1 >= M of a's cell is free and on the grid.  Every sample q of the group has
 * computed cell coordinates u_q with |u_q - u_a| < r / res + 1e-6 < M in each axis (rigid transform; the
 * rounding of a few-hundred-metre coordinates is far below 1e-6 cell), so |floor(u_q) - floor(u_a)| <= M:
 * q's cell is free, as the dense check would find it, and the group needs no lookup.
 */
static inline int field_at(const hits_args *a, double px, double py) {
    const double wx = a->x0 + a->c * px - a->s * py;
    const double wy = a->y0 + a->s * px + a->c * py;
    const double fx = exact_floor(wx * a->inv);
    const double fy = exact_floor(wy * a->inv);
    if (fx >= 0.0 && fx < (double)a->nx && fy >= 0.0 && fy < (double)a->ny)
        return a->f[(Py_ssize_t)fy * a->nx + (Py_ssize_t)fx];
    return 0;
}

static inline int disc_free(const hits_args *a, Py_ssize_t i) {
    const double *d = a->discs + 3 * i;
    return (double)field_at(a, d[0], d[1]) >= d[2];
}

#define LANES 8

/* The loop described above; writes the first colliding pose of every primitive into first[P].
 * Each lookup's result decides the next sample, so one walk is a chain of dependent latencies; up to LANES
 * primitives are walked side by side (independent chains the CPU overlaps), each pose after pose, stopping
 * at its first colliding pose exactly as a walk on its own would.
 * any_order: only "is the whole branch free" is wanted (first[p] == K exactly when it is; otherwise first[p]
 * is some colliding pose, not necessarily the first).  The last pose is then checked first: a branch that
 * collides anywhere usually collides there, which ends its walk early. */
static int first_hits_core(const hits_args *a, Py_ssize_t *first, int any_order) {
    const Py_ssize_t K = a->K, C = a->C, nx = a->nx;
    const double dnx = (double)a->nx, dny = (double)a->ny, inv = a->inv;
    const double x0 = a->x0, y0 = a->y0, c = a->c, s = a->s, inv_sc = 1.0 / a->sc;
    const double *lx = a->lx, *ly = a->ly;
    const uint8_t *f = a->f;
    Py_ssize_t skip[256]; /* samples proven free after one at distance d: n with n step_sample <= d - 1 - 2e-6 */
    for (int d = 0; d < 256; d++) {
        const double slack = (double)d - 1.0 - 2e-6;
        skip[d] = slack > 0.0 ? (Py_ssize_t)(slack * inv_sc * (1.0 - 1e-12)) : 0;
    }
    for (Py_ssize_t p0 = 0; p0 < a->P; p0 += LANES) {
        const int nl = (int)(a->P - p0 < LANES ? a->P - p0 : LANES);
        Py_ssize_t q[LANES], end[LANES], k[LANES];
        int active = nl;
        for (int l = 0; l < nl; l++) {
            k[l] = 0; /* poses done; the pose being walked is pose_at(k) */
            q[l] = ((p0 + l) * K + (any_order ? K - 1 : 0)) * C; /* flat index of the lane's next sample */
            end[l] = q[l] + C;                                  /* one past the last sample of its pose */
            if (a->discs != NULL && disc_free(a, p0 + l)) { /* the whole branch is proven free */
                first[p0 + l] = K;
                k[l] = -1;
                active--;
            }
        }
        while (active > 0) {
            for (int l = 0; l < nl; l++) {
                if (k[l] < 0) continue; /* finished */
                if (q[l] < end[l]) {
                    const double px = lx[q[l]], py = ly[q[l]];
                    const double wx = x0 + c * px - s * py;
                    const double wy = y0 + s * px + c * py;
                    const double fx = exact_floor(wx * inv);
                    const double fy = exact_floor(wy * inv);
                    /* off the grid = occupied, as in the dense check */
                    int d = 0;
                    if (fx >= 0.0 && fx < dnx && fy >= 0.0 && fy < dny) d = f[(Py_ssize_t)fy * nx + (Py_ssize_t)fx];
                    if (d == 0) {
                        first[p0 + l] = any_order ? (k[l] == 0 ? K - 1 : k[l] - 1) : k[l];
                        k[l] = -1;
                        active--;
                        continue;
                    }
                    q[l] += skip[d] + 1;
                }
                while (q[l] >= end[l]) { /* pose free: on to the next (past those their disc proves free) */
                    k[l]++;
                    if (k[l] == K) break;
                    /* natural order: pose k; any_order: K-1, then 0, 1, ..., K-2 */
                    const Py_ssize_t pose = any_order ? k[l] - 1 : k[l];
                    q[l] = ((p0 + l) * K + pose) * C;
                    end[l] = q[l] + C;
                }
                if (k[l] == K) {
                    first[p0 + l] = K;
                    k[l] = -1;
                    active--;
                }
            }
        }
    }
    return 0;
}

/* Parse (field, nx, ny, lx, ly, P, K, C, inv_res, step_sample, x0, y0, psi, c, s) into a; 0 on success.
 * (psi is not used: c and s are its cosine and sine as the caller computed them.) */
static int parse_hits(PyObject *args, hits_args *a, Py_buffer *bufs) {
    PyObject *o_field, *o_lx, *o_ly;
    double psi;
    if (!PyArg_ParseTuple(args, "OnnOOnnnddddddd", &o_field, &a->nx, &a->ny, &o_lx, &o_ly, &a->P, &a->K, &a->C,
                          &a->inv, &a->sc, &a->x0, &a->y0, &psi, &a->c, &a->s))
        return -1;
    if (!(a->sc > 0.0) || a->C <= 0 || a->K <= 0 || a->P < 0 || a->nx <= 0 || a->ny <= 0) {
        PyErr_SetString(PyExc_ValueError, "first_hits: bad sizes or steps");
        return -1;
    }
    if (get_buffer(o_field, &bufs[0], 1, a->nx * a->ny, 0, "field") < 0) return -1;
    if (get_buffer(o_lx, &bufs[1], 8, a->P * a->K * a->C, 0, "lx") < 0) {
        PyBuffer_Release(&bufs[0]);
        return -1;
    }
    if (get_buffer(o_ly, &bufs[2], 8, a->P * a->K * a->C, 0, "ly") < 0) {
        PyBuffer_Release(&bufs[1]);
        PyBuffer_Release(&bufs[0]);
        return -1;
    }
    a->f = (const uint8_t *)bufs[0].buf;
    a->lx = (const double *)bufs[1].buf;
    a->ly = (const double *)bufs[2].buf;
    a->discs = NULL;
    return 0;
}

/* first_hits(...) -> tuple of P ints: the first colliding checked pose of each primitive, K when none. */
static PyObject *first_hits(PyObject *self, PyObject *args) {
    hits_args a;
    Py_buffer bufs[3];
    if (parse_hits(args, &a, bufs) < 0) return NULL;
    Py_ssize_t *first = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)(a.P > 0 ? a.P : 1));
    int rc = first == NULL ? -1 : first_hits_core(&a, first, 0);
    for (int i = 2; i >= 0; i--) PyBuffer_Release(&bufs[i]);
    if (rc < 0) {
        PyMem_Free(first);
        return PyErr_NoMemory();
    }
    PyObject *out = PyTuple_New(a.P);
    for (Py_ssize_t p = 0; out != NULL && p < a.P; p++) PyTuple_SET_ITEM(out, p, PyLong_FromSsize_t(first[p]));
    PyMem_Free(first);
    return out;
}

/* free_primitives(...) -> list of the primitives whose whole branch is free (first hit == K), ascending. */
static PyObject *free_primitives(PyObject *self, PyObject *args) {
    hits_args a;
    Py_buffer bufs[3];
    if (parse_hits(args, &a, bufs) < 0) return NULL;
    Py_ssize_t *first = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)(a.P > 0 ? a.P : 1));
    int rc = first == NULL ? -1 : first_hits_core(&a, first, 1);
    for (int i = 2; i >= 0; i--) PyBuffer_Release(&bufs[i]);
    if (rc < 0) {
        PyMem_Free(first);
        return PyErr_NoMemory();
    }
    PyObject *out = PyList_New(0);
    for (Py_ssize_t p = 0; out != NULL && p < a.P; p++) {
        if (first[p] == a.K) {
            PyObject *v = PyLong_FromSsize_t(p);
            if (v == NULL || PyList_Append(out, v) < 0) {
                Py_XDECREF(v);
                Py_CLEAR(out);
                break;
            }
            Py_DECREF(v);
        }
    }
    PyMem_Free(first);
    return out;
}

/* ===== mapfast: map building (the columns of an edge's band per row, for polygon_clearance) ================ */

/*
 * capsule_columns: for an edge at least a quarter as tall as it is long, narrow [*lo, *hi] (x, metres) to the
 * row's chord of the edge's capsule of radius r (every point within r of the edge): the two end discs'
 * chords and the part of the strip |perpendicular distance| <= r whose foot falls on the edge (its parameter t
 * in [0, 1]; that second bound only when the edge is not nearly vertical), all widened by `res`.  A point
 * within r of the edge has its nearest edge point at an end (a disc holds it) or at a foot (the strip does).
 * Rounding in these few operations is ~1e-15 m against the res of widening.  Shallower edges keep the band
 * (dividing by their small height would be the imprecise part).
 */
static inline void capsule_columns(double ax, double ay, double bx, double by, double py, double r, double res,
                                   double *lo, double *hi) {
    const double ex = bx - ax, ey = by - ay, L = sqrt(ex * ex + ey * ey);
    if (!(fabs(ey) >= 0.25 * L) || !(L > 0.0)) return;
    const double dya = py - ay, dyb = py - by;
    double clo = INFINITY, chi = -INFINITY;
    if (fabs(dya) <= r) {
        const double w = sqrt(r * r - dya * dya);
        clo = ax - w < clo ? ax - w : clo;
        chi = ax + w > chi ? ax + w : chi;
    }
    if (fabs(dyb) <= r) {
        const double w = sqrt(r * r - dyb * dyb);
        clo = bx - w < clo ? bx - w : clo;
        chi = bx + w > chi ? bx + w : chi;
    }
    /* strip: |(x - ax) ey - dya ex| <= r L */
    double s0 = ax + (dya * ex - r * L) / ey, s1 = ax + (dya * ex + r * L) / ey;
    if (s0 > s1) { const double t = s0; s0 = s1; s1 = t; }
    if (fabs(ex) >= 1e-3 * L) { /* foot on the edge: 0 <= (x - ax) ex + dya ey <= L^2 */
        double f0 = ax + (-dya * ey) / ex, f1 = ax + (L * L - dya * ey) / ex;
        if (f0 > f1) { const double t = f0; f0 = f1; f1 = t; }
        s0 = f0 > s0 ? f0 : s0;
        s1 = f1 < s1 ? f1 : s1;
    }
    if (s0 <= s1) {
        clo = s0 < clo ? s0 : clo;
        chi = s1 > chi ? s1 : chi;
    }
    clo -= res;
    chi += res;
    if (clo > *lo) *lo = clo;
    if (chi < *hi) *hi = chi;
}

/*
 * band_columns: narrow the window columns [*j0, *j1) of one row (cell centres at height py) to those whose
 * centre can be within `reach` of the edge a-b: a superset, so leaving the others out changes no value (they
 * are farther than `reach`, see polygon_clearance).  A point (x, py) within reach of the edge has its nearest
 * edge point q with |q_y - py| <= reach, so q lies on the part of the edge inside the band
 * |y - py| <= reach + res (clipped by its parameter t), and |x - q_x| <= reach.  The band is a cell wider than
 * needed and the columns are rounded outwards by a further cell, so rounding (~1e-15 m) cannot drop a cell.
 */
static inline void band_columns(double ax, double ay, double bx, double by, double py, double reach, double res,
                                Py_ssize_t ix0, Py_ssize_t *j0, Py_ssize_t *j1) {
    const double ey = by - ay, half = reach + res;
    double t0 = 0.0, t1 = 1.0;
    if (ey != 0.0) {
        double ta = (py - half - ay) / ey, tb = (py + half - ay) / ey;
        if (ta > tb) { const double tt = ta; ta = tb; tb = tt; }
        t0 = ta > 0.0 ? ta : 0.0;
        t1 = tb < 1.0 ? tb : 1.0;
        if (!(t0 <= t1)) { *j1 = *j0; return; } /* the edge does not reach the band */
    }
    const double xa = ax + t0 * (bx - ax), xb = ax + t1 * (bx - ax);
    double lo = (xa < xb ? xa : xb) - half, hi = (xa > xb ? xa : xb) + half;
    capsule_columns(ax, ay, bx, by, py, half, res, &lo, &hi);
    if (!(lo <= hi)) { *j1 = *j0; return; }
    const Py_ssize_t c0 = (Py_ssize_t)floor(lo / res) - 1 - ix0, c1 = (Py_ssize_t)ceil(hi / res) + 1 - ix0;
    if (c0 > *j0) *j0 = c0;
    if (c1 < *j1) *j1 = c1;
    if (*j1 < *j0) *j1 = *j0;
}

/* ===== end mapfast (band_columns); polygon_clearance below is mapfast's row-by-row rewrite; more after rs_lengths */

/*
 * polygon_clearance(clearance: f64[ny*nx] (updated), nx, ny, res, reach, vertices: f64[2*V], starts: int64[n+1],
 *                   windows: int64[4*n])
 *
 * For polygon g (vertices[starts[g]:starts[g+1]], x y interleaved) and its window of cells
 * windows[4g:4g+4] = (iy0, iy1, ix0, ix1): clearance[iy, ix] = min(clearance[iy, ix], distance from the cell
 * centre ((ix + 0.5) res, (iy + 0.5) res) to the polygon, 0 inside).  The same numbers as
 * occupancy.polygon_window_distances, hence as geometry.point_polygon_distance: per edge
 * t = clip(((px - ax) ex + (py - ay) ey) / ee, 0, 1) (t = 0 for a zero-length edge), d2 = dx^2 + dy^2 with
 * dx = px - (ax + t ex), dy = py - (ay + t ey), the minimum d2 over the edges evaluated, sqrt once; even-odd
 * crossings of a ray towards +x with xint = ax + (py - ay) ex / ey.  An edge is evaluated on the cells of its
 * bounding box grown by `reach` (rounded outwards by a cell), and in each row only on the columns band_columns
 * keeps; elsewhere it is farther than `reach`, and the caller passes reach > the clearance cap, so it could not
 * lower a clearance value.
 */
static int cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* First j in [0, W) with pxs[j] >= x (pxs increasing), W when none: the cells the ray test counts as left of x. */
static inline Py_ssize_t first_at_or_right(const double *pxs, Py_ssize_t W, double x) {
    Py_ssize_t lo = 0, hi = W;
    while (lo < hi) {
        const Py_ssize_t mid = lo + (hi - lo) / 2;
        if (pxs[mid] < x) lo = mid + 1; else hi = mid;
    }
    return lo;
}

/*
 * Row by row (mapfast): each row keeps the squared distances of the columns its edges' bands touch in one
 * row buffer, then writes sqrt of them, and zero on its inside spans.  The crossings of a row, sorted, give
 * those spans: the ray test toggles cell j once per crossing with pxs[j] < xint, so j is inside when the
 * number of crossings right of pxs[j] is odd -- the same comparisons, counted instead of toggled.  Writing the
 * distances first and zero after gives the same minimum as writing `inside ? 0 : sqrt` (every value is >= 0).
 */
/* x86-64 with GCC or clang: also an AVX2 build of polygon_clearance, picked at load time when the CPU has it
 * (wider vectors for the band loop; the same IEEE operations, no FMA, so the same bits). */
#if defined(__x86_64__) && defined(__GNUC__) && defined(__GLIBC__)
#define MAPFAST_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define MAPFAST_CLONES
#endif

MAPFAST_CLONES static PyObject *polygon_clearance(PyObject *self, PyObject *args) {
    PyObject *o_cl, *o_v, *o_st, *o_w;
    Py_ssize_t nx, ny;
    double res, reach;
    if (!PyArg_ParseTuple(args, "OnnddOOO", &o_cl, &nx, &ny, &res, &reach, &o_v, &o_st, &o_w)) return NULL;
    Py_buffer cl, vb, sb, wb;
    if (get_buffer(o_cl, &cl, 8, nx * ny, 1, "clearance") < 0) return NULL;
    if (get_buffer(o_st, &sb, 8, 1, 0, "starts") < 0) { PyBuffer_Release(&cl); return NULL; }
    const Py_ssize_t n = sb.len / 8 - 1;
    const int64_t *st = (const int64_t *)sb.buf;
    if (get_buffer(o_v, &vb, 8, 2 * (n >= 0 ? st[n] : 0), 0, "vertices") < 0) {
        PyBuffer_Release(&sb); PyBuffer_Release(&cl); return NULL;
    }
    if (get_buffer(o_w, &wb, 8, 4 * n, 0, "windows") < 0) {
        PyBuffer_Release(&vb); PyBuffer_Release(&sb); PyBuffer_Release(&cl); return NULL;
    }
    double *clr = (double *)cl.buf;
    const double *v = (const double *)vb.buf;
    const int64_t *win = (const int64_t *)wb.buf;
    int nomem = 0;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t g = 0; g < n && !nomem; g++) {
        const Py_ssize_t iy0 = win[4 * g], iy1 = win[4 * g + 1], ix0 = win[4 * g + 2], ix1 = win[4 * g + 3];
        const Py_ssize_t H = iy1 - iy0, W = ix1 - ix0;
        if (H <= 0 || W <= 0) continue;
        const Py_ssize_t m0 = st[g], m = st[g + 1] - st[g];
        double *best = (double *)malloc(sizeof(double) * (size_t)W);
        double *pxs = (double *)malloc(sizeof(double) * (size_t)W);
        double *xs = (double *)malloc(sizeof(double) * (size_t)(m > 0 ? m : 1));
        Py_ssize_t *box = (Py_ssize_t *)malloc(sizeof(Py_ssize_t) * 4 * (size_t)(m > 0 ? m : 1));
        if (!best || !pxs || !xs || !box) { free(best); free(pxs); free(xs); free(box); nomem = 1; break; }
        for (Py_ssize_t j = 0; j < W; j++) pxs[j] = ((double)(ix0 + j) + 0.5) * res;
        for (Py_ssize_t e = 0; e < m; e++) {
            const double ax = v[2 * (m0 + e)], ay = v[2 * (m0 + e) + 1];
            const Py_ssize_t e2 = m0 + (e + 1) % m;
            const double bx = v[2 * e2], by = v[2 * e2 + 1];
            /* the edge's bounding box grown by reach, in window cells (a superset) */
            Py_ssize_t c0 = (Py_ssize_t)floor(((ax < bx ? ax : bx) - reach) / res) - 1 - ix0;
            Py_ssize_t c1 = (Py_ssize_t)ceil(((ax > bx ? ax : bx) + reach) / res) + 1 - ix0;
            Py_ssize_t r0 = (Py_ssize_t)floor(((ay < by ? ay : by) - reach) / res) - 1 - iy0;
            Py_ssize_t r1 = (Py_ssize_t)ceil(((ay > by ? ay : by) + reach) / res) + 1 - iy0;
            box[4 * e] = c0 < 0 ? 0 : c0;
            box[4 * e + 1] = c1 > W ? W : c1;
            box[4 * e + 2] = r0 < 0 ? 0 : r0;
            box[4 * e + 3] = r1 > H ? H : r1;
        }
        for (Py_ssize_t r = 0; r < H; r++) {
            const double py = ((double)(iy0 + r) + 0.5) * res;
            double *crow = clr + (iy0 + r) * nx + ix0;
            Py_ssize_t lo = 0, hi = 0; /* best[lo:hi] holds this row's values (inf where no edge came) */
            Py_ssize_t nc = 0;
            for (Py_ssize_t e = 0; e < m; e++) {
                const double ax = v[2 * (m0 + e)], ay = v[2 * (m0 + e) + 1];
                const Py_ssize_t e2 = m0 + (e + 1) % m;
                const double bx = v[2 * e2], by = v[2 * e2 + 1];
                const double ex = bx - ax, ey = by - ay;
                if ((ay > py) != (by > py)) xs[nc++] = ax + (py - ay) * ex / ey; /* even-odd crossing */
                if (r < box[4 * e + 2] || r >= box[4 * e + 3]) continue;
                Py_ssize_t j0 = box[4 * e], j1 = box[4 * e + 1];
                band_columns(ax, ay, bx, by, py, reach, res, ix0, &j0, &j1);
                if (j0 >= j1) continue;
                if (hi <= lo) {
                    lo = j0;
                    hi = j0;
                }
                for (Py_ssize_t j = j0; j < lo; j++) best[j] = INFINITY;
                for (Py_ssize_t j = hi; j < j1; j++) best[j] = INFINITY;
                if (j0 < lo) lo = j0;
                if (j1 > hi) hi = j1;
                const double ee = ex * ex + ey * ey;
                const double ee_div = ee > 0.0 ? ee : 1.0, t_on = ee > 0.0 ? 1.0 : 0.0; /* ee = 0: t = 0 */
                const double Y = (py - ay) * ey;
                for (Py_ssize_t j = j0; j < j1; j++) { /* branch-free, so the compiler can vectorise it */
                    const double px = pxs[j];
                    double t = ((px - ax) * ex + Y) / ee_div;
                    t = t < 0.0 ? 0.0 : t;
                    t = t > 1.0 ? 1.0 : t;
                    t = t * t_on;
                    const double dx = px - (t * ex + ax);
                    const double dy = py - (t * ey + ay);
                    const double d2 = dx * dx + dy * dy;
                    best[j] = d2 < best[j] ? d2 : best[j];
                }
            }
            for (Py_ssize_t j = lo; j < hi; j++) {
                const double d = sqrt(best[j]);
                crow[j] = d < crow[j] ? d : crow[j];
            }
            if (nc == 0) continue;
            if (nc == 2) {
                if (xs[1] < xs[0]) { const double t = xs[0]; xs[0] = xs[1]; xs[1] = t; }
            } else {
                qsort(xs, (size_t)nc, sizeof(double), cmp_double);
            }
            /* cells with exactly c crossings right of them, c odd: pxs in [xs[nc-c-1], xs[nc-c]) */
            for (Py_ssize_t c = 1; c <= nc; c += 2) {
                const Py_ssize_t a = c < nc ? first_at_or_right(pxs, W, xs[nc - c - 1]) : 0;
                const Py_ssize_t b = first_at_or_right(pxs, W, xs[nc - c]);
                for (Py_ssize_t j = a; j < b; j++) crow[j] = 0.0 < crow[j] ? 0.0 : crow[j];
            }
        }
        free(best);
        free(pxs);
        free(xs);
        free(box);
    }
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&wb);
    PyBuffer_Release(&vb);
    PyBuffer_Release(&sb);
    PyBuffer_Release(&cl);
    if (nomem) return PyErr_NoMemory();
    Py_RETURN_NONE;
}

/*
 * CenterlineKernel(field, nx, ny, lx, ly, P, K, C, inv_res, step_sample[, discs]): the same two calls with the tables
 * bound once (their buffers are held until the object goes away), taking only (x0, y0, psi, c, s) -- the
 * search calls this once per expansion, where argument parsing would otherwise be a fair share of the cost.
 */
typedef struct {
    PyObject_HEAD
    Py_buffer bufs[4];
    int held, nbufs;
    hits_args a;
    Py_ssize_t *first;
} KernelObject;

static void Kernel_dealloc(KernelObject *self) {
    if (self->held)
        for (int i = self->nbufs - 1; i >= 0; i--) PyBuffer_Release(&self->bufs[i]);
    PyMem_Free(self->first);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int Kernel_init(KernelObject *self, PyObject *args, PyObject *kwds) {
    PyObject *o_field, *o_lx, *o_ly, *o_discs = Py_None;
    hits_args *a = &self->a;
    if (self->held) {
        PyErr_SetString(PyExc_RuntimeError, "CenterlineKernel is already initialised");
        return -1;
    }
    if (!PyArg_ParseTuple(args, "OnnOOnnndd|O", &o_field, &a->nx, &a->ny, &o_lx, &o_ly, &a->P, &a->K, &a->C, &a->inv,
                          &a->sc, &o_discs))
        return -1;
    if (!(a->sc > 0.0) || a->C <= 0 || a->K <= 0 || a->P < 0 || a->nx <= 0 || a->ny <= 0) {
        PyErr_SetString(PyExc_ValueError, "CenterlineKernel: bad sizes or step");
        return -1;
    }
    if (get_buffer(o_field, &self->bufs[0], 1, a->nx * a->ny, 0, "field") < 0) return -1;
    if (get_buffer(o_lx, &self->bufs[1], 8, a->P * a->K * a->C, 0, "lx") < 0) {
        PyBuffer_Release(&self->bufs[0]);
        return -1;
    }
    if (get_buffer(o_ly, &self->bufs[2], 8, a->P * a->K * a->C, 0, "ly") < 0) {
        PyBuffer_Release(&self->bufs[1]);
        PyBuffer_Release(&self->bufs[0]);
        return -1;
    }
    int nbufs = 3;
    a->discs = NULL;
    if (o_discs != Py_None) {
        if (get_buffer(o_discs, &self->bufs[3], 8, 3 * a->P, 0, "discs") < 0) {
            for (int i = 2; i >= 0; i--) PyBuffer_Release(&self->bufs[i]);
            return -1;
        }
        a->discs = (const double *)self->bufs[3].buf;
        nbufs = 4;
    }
    self->first = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)(a->P > 0 ? a->P : 1));
    if (self->first == NULL) {
        for (int i = nbufs - 1; i >= 0; i--) PyBuffer_Release(&self->bufs[i]);
        PyErr_NoMemory();
        return -1;
    }
    a->f = (const uint8_t *)self->bufs[0].buf;
    a->lx = (const double *)self->bufs[1].buf;
    a->ly = (const double *)self->bufs[2].buf;
    self->nbufs = nbufs;
    self->held = 1;
    return 0;
}

/* (x0, y0, psi, c, s) -> run the core on self->first; -1 on a bad call */
static int Kernel_run(KernelObject *self, PyObject *const *args, Py_ssize_t nargs, int any_order) {
    if (!self->held) {
        PyErr_SetString(PyExc_RuntimeError, "CenterlineKernel is not initialised");
        return -1;
    }
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "expected (x0, y0, psi, c, s)");
        return -1;
    }
    hits_args a = self->a;
    a.x0 = PyFloat_AsDouble(args[0]);
    a.y0 = PyFloat_AsDouble(args[1]);
    a.c = PyFloat_AsDouble(args[3]);
    a.s = PyFloat_AsDouble(args[4]);
    if (PyErr_Occurred()) return -1;
    return first_hits_core(&a, self->first, any_order);
}

static PyObject *Kernel_free_primitives(KernelObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (Kernel_run(self, args, nargs, 1) < 0) return NULL;
    PyObject *out = PyList_New(0);
    for (Py_ssize_t p = 0; out != NULL && p < self->a.P; p++) {
        if (self->first[p] == self->a.K) {
            PyObject *v = PyLong_FromSsize_t(p);
            if (v == NULL || PyList_Append(out, v) < 0) {
                Py_XDECREF(v);
                Py_CLEAR(out);
                break;
            }
            Py_DECREF(v);
        }
    }
    return out;
}

static PyObject *Kernel_first_hits(KernelObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (Kernel_run(self, args, nargs, 0) < 0) return NULL;
    PyObject *out = PyTuple_New(self->a.P);
    for (Py_ssize_t p = 0; out != NULL && p < self->a.P; p++)
        PyTuple_SET_ITEM(out, p, PyLong_FromSsize_t(self->first[p]));
    return out;
}


static PyMethodDef Kernel_methods[] = {
    {"free_primitives", (PyCFunction)(void (*)(void))Kernel_free_primitives, METH_FASTCALL,
     "free_primitives(x0, y0, psi, c, s) -> list of the primitives whose whole branch is free"},
    {"first_hits", (PyCFunction)(void (*)(void))Kernel_first_hits, METH_FASTCALL,
     "first_hits(x0, y0, psi, c, s) -> tuple: first colliding checked pose per primitive (K when none)"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject KernelType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hastar_cli.native._kernels.CenterlineKernel",
    .tp_basicsize = sizeof(KernelObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The centerline check with its tables bound (see first_hits).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Kernel_init,
    .tp_dealloc = (destructor)Kernel_dealloc,
    .tp_methods = Kernel_methods,
};

/*
 * FootprintKernel(...): the footprint check's per-pose test (hastar_cli/planning/collision/footprint.py, FootprintChecker._hits,
 * levels 1-3 of that module's docstring) in C, with the checker's tables bound once.
 *
 * Every number that decides a pose is computed with the numpy code's operations in the same order (no fused
 * multiply-add in this build): world points x + c*u - s*v and y + s*u + c*v; the grid bounds
 * fx = x*inv_res, ix = floor(fx), r = hypot((fx - ix) - 0.5, (fy - iy) - 0.5)*res (np.hypot is libm's hypot),
 * lo = lb - r, hi = clr + r when clr < cap (else +inf), off the grid lo = -inf and hi = 0; the exact
 * segment distances of footprint.segment_distance.  The cosines and sines of the headings are numpy's, passed
 * in.  So every comparison has the numpy code's outcome, and a pose is a hit here exactly when it is there:
 * the numpy code ORs the same per-pose conditions (a disc not clear, then a piece or sub-piece whose upper
 * bound is <= threshold, or an exact distance that is not > threshold over the sub-pieces not proven clear),
 * and an OR does not depend on the order it is evaluated in, so the walk below stops at the first true one.
 * Some of those conditions are settled without computing their numbers, each on a proof that the outcome
 * is the one the number would give: r's range and an estimate of r (fp_lo_above, fp_hi_within), and whole
 * pieces a disc proves clear (fp_pose_hits).
 * The padding edge of EdgeIndex's table (the last edge, 1e12 m away) is skipped: its distance to a
 * sub-piece inside the bounds is above any threshold, so it never decides a minimum that is compared with
 * one (a sub-piece not inside the bounds is a hit before any edge is looked at, as in the numpy code).
 *
 * first_hits(poses f64[3n], cos f64[n], sin f64[n], P, K, out int64[P]): poses are P runs of K; out[p] is
 * the index within run p of its first hit, K when none (FootprintChecker.free_prefix / first_collision):
 * the poses after a run's first hit are not tested, they cannot change that index.
 */
/* A point of the rectangle at one pose: its grid coordinates and its cell's values (see fp_gather). */
typedef struct {
    double fx, ix, fy, iy, lb, clr, r;
    int off, have_r; /* off the grid: lo = -inf, hi = 0; have_r: 0 none, 1 r estimated, 2 r exact */
} fp_point;

typedef struct {
    PyObject_HEAD
    Py_buffer bufs[14];
    int nbufs;
    const double *lb, *clear;
    Py_ssize_t nx, ny;
    double res, inv_res, cap, thr, disc_thr, rmax;
    const double *discs;
    Py_ssize_t nd;
    const double *piece_c, *piece_thr;
    Py_ssize_t npc;
    const double *sub_c, *sub_a, *sub_b, *sub_thr;
    Py_ssize_t ns;
    const double *ea, *eb;
    Py_ssize_t ne;
    const int64_t *table;
    Py_ssize_t tw, nbx, nby;
    double bucket, width, height;
    Py_ssize_t *near, *near_sub, *active;
    fp_point *pts; /* scratch: one per disc, piece or sub-piece */
    /* piece q is proven clear when disc piece_disc[q]'s lb - rmax - piece_reach[q] > thr + skip_margin */
    const int64_t *piece_disc;
    const double *piece_reach;
    double skip_margin;
    double *disc_lb; /* scratch: lb - rmax of each disc's cell (-inf off the grid) */
    /* the primitives' checked poses (set_branches): P runs of K poses, vehicle frame (u, v, cos, sin) */
    double *br;
    Py_ssize_t bP, bK;
    double step_move; /* set_branches: the largest move of a body point between consecutive checked poses */
    /* loop section (fp_branch_tables): the farthest any point of the rectangle moves from one checked pose of
     * primitive p to the next (the start pose to its first, too), rounded up: bstep[p]; scratch for
     * fp_branches_core: bhead[K] */
    double *bstep;
    int *bhead;
    /* set_box: the rectangle in the vehicle frame and the buckets of edges near its centre (fp_pose_box) */
    int have_box;
    double bx0, bx1, bh, bcx, brc, bbucket, bcap;
    Py_ssize_t bnbx, bnby, btw;
    int64_t *btable;
    /* fpcheck: each edge's line, (nx, ny, o): unit normal n and n . a (0, 0, 0 for a point), for fp_box_edge */
    double *eline;
} FootprintObject;

static int fp_branch_tables(FootprintObject *k); /* loop section, below */

static void Footprint_dealloc(FootprintObject *self) {
    for (int i = self->nbufs - 1; i >= 0; i--) PyBuffer_Release(&self->bufs[i]);
    PyMem_Free(self->near);
    PyMem_Free(self->near_sub);
    PyMem_Free(self->pts);
    PyMem_Free(self->active);
    PyMem_Free(self->disc_lb);
    PyMem_Free(self->br);
    PyMem_Free(self->btable);
    PyMem_Free(self->eline);
    PyMem_Free(self->bstep);
    PyMem_Free(self->bhead);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int Footprint_init(FootprintObject *self, PyObject *args, PyObject *kwds) {
    PyObject *o[14];
    if (self->nbufs) {
        PyErr_SetString(PyExc_RuntimeError, "FootprintKernel is already initialised");
        return -1;
    }
    /* lb, clear, nx, ny, res, inv_res, cap, threshold, disc_threshold, discs, nd, piece_c, piece_thr, npc,
     * sub_c, sub_a, sub_b, sub_thr, ns, edge_a, edge_b, ne, table, tw, nbx, nby, bucket, width, height,
     * piece_disc, piece_reach, skip_margin */
    if (!PyArg_ParseTuple(args, "OOnnddddd" "On" "OOn" "OOOOn" "OOn" "Onnnddd" "OOd", &o[0], &o[1], &self->nx, &self->ny,
                          &self->res, &self->inv_res, &self->cap, &self->thr, &self->disc_thr, &o[2], &self->nd, &o[3],
                          &o[4], &self->npc, &o[5], &o[6], &o[7], &o[8], &self->ns, &o[9], &o[10], &self->ne, &o[11],
                          &self->tw, &self->nbx, &self->nby, &self->bucket, &self->width, &self->height, &o[12],
                          &o[13], &self->skip_margin))
        return -1;
    if (self->nx <= 0 || self->ny <= 0 || self->nd < 0 || self->npc <= 0 || self->ns <= 0 || self->ne <= 0 ||
        self->tw <= 0 || self->nbx <= 0 || self->nby <= 0 || !(self->bucket > 0.0) || !(self->res > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "FootprintKernel: bad sizes");
        return -1;
    }
    const Py_ssize_t cells = self->nx * self->ny, subs = self->npc * self->ns;
    const Py_ssize_t items[14] = {cells, cells, 2 * self->nd, 2 * self->npc, self->npc, 2 * subs, 2 * subs,
                                  2 * subs, self->npc, 2 * self->ne, 2 * self->ne, self->nbx * self->nby * self->tw,
                                  self->npc, self->npc};
    const char *names[14] = {"lb", "clear", "discs", "piece_c", "piece_thr", "sub_c", "sub_a", "sub_b", "sub_thr",
                             "edge_a", "edge_b", "table", "piece_disc", "piece_reach"};
    if (!(self->skip_margin > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "FootprintKernel: skip_margin must be > 0");
        return -1;
    }
    for (int i = 0; i < 14; i++) {
        if (get_buffer(o[i], &self->bufs[i], 8, items[i], 0, names[i]) < 0) return -1; /* dealloc releases */
        self->nbufs = i + 1;
    }
    self->rmax = 0.71 * self->res;
    self->lb = (const double *)self->bufs[0].buf;
    self->clear = (const double *)self->bufs[1].buf;
    self->discs = (const double *)self->bufs[2].buf;
    self->piece_c = (const double *)self->bufs[3].buf;
    self->piece_thr = (const double *)self->bufs[4].buf;
    self->sub_c = (const double *)self->bufs[5].buf;
    self->sub_a = (const double *)self->bufs[6].buf;
    self->sub_b = (const double *)self->bufs[7].buf;
    self->sub_thr = (const double *)self->bufs[8].buf;
    self->ea = (const double *)self->bufs[9].buf;
    self->eb = (const double *)self->bufs[10].buf;
    self->table = (const int64_t *)self->bufs[11].buf;
    self->piece_disc = (const int64_t *)self->bufs[12].buf;
    self->piece_reach = (const double *)self->bufs[13].buf;
    for (Py_ssize_t i = 0; i < self->npc; i++)
        if (self->piece_disc[i] < 0 || self->piece_disc[i] >= self->nd) {
            PyErr_SetString(PyExc_ValueError, "FootprintKernel: disc index out of range");
            return -1;
        }
    for (Py_ssize_t i = 0; i < items[11]; i++)
        if (self->table[i] < 0 || self->table[i] >= self->ne) {
            PyErr_SetString(PyExc_ValueError, "FootprintKernel: edge index out of range");
            return -1;
        }
    self->near = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)self->npc);
    self->near_sub = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)subs);
    Py_ssize_t npts = subs > self->nd ? subs : self->nd;
    self->pts = (fp_point *)PyMem_Malloc(sizeof(fp_point) * (size_t)(npts > 0 ? npts : 1));
    self->active = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)self->npc);
    self->disc_lb = (double *)PyMem_Malloc(sizeof(double) * (size_t)(self->nd > 0 ? self->nd : 1));
    self->eline = (double *)PyMem_Malloc(sizeof(double) * 3 * (size_t)self->ne);
    if (self->near == NULL || self->near_sub == NULL || self->pts == NULL || self->active == NULL ||
        self->disc_lb == NULL || self->eline == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t i = 0; i < self->ne; i++) {
        const double ax = self->ea[2 * i], ay = self->ea[2 * i + 1];
        const double dx = self->eb[2 * i] - ax, dy = self->eb[2 * i + 1] - ay;
        const double len = sqrt(dx * dx + dy * dy);
        double *l = self->eline + 3 * i;
        l[0] = len > 0.0 && isfinite(len) ? -dy / len : 0.0;
        l[1] = len > 0.0 && isfinite(len) ? dx / len : 0.0;
        l[2] = l[0] * ax + l[1] * ay;
        if (!isfinite(l[2])) l[0] = l[1] = l[2] = 0.0;
    }
    return 0;
}

/*
 * A point's cell for FootprintChecker.bounds.  The numpy code computes, for a point on the grid,
 * r = hypot(...) * res, lo = lb - r and hi = clr + r (clr < cap); every use of lo and hi is a comparison
 * with a threshold T.  Most comparisons are decided without r, by r's range: |(fx - ix) - 0.5| <= 0.5 and
 * likewise for y (fx - ix is exact, and rounding cannot take v - 0.5 past -0.5 for v in [0, 1)), so the
 * computed hypot is below 0.7072 (libm's hypot is within an ulp), and by the monotonicity of rounded
 * arithmetic 0 <= r <= rmax = fl(0.71 * res), lb - rmax <= lo <= lb and clr <= hi <= clr + rmax (each
 * side computed as the numpy code would with r replaced by the bound).  So lo > T is true when
 * lb - rmax > T, false when lb <= T; hi <= T is false when clr > T, true when clr + rmax <= T; r itself is
 * computed (exactly as numpy does) only in between.
 */
/* Locate n points u (vehicle frame, (n, 2)) of the pose (px, py, c, s) and load their cells' lb and clr.
 * The points are independent, so this loop has no data-dependent branch and the loads overlap; the
 * decisions come afterwards (a pose's tests are an OR, in any order). */
static inline void fp_gather(const FootprintObject *k, double px, double py, double c, double s, const double *u,
                             Py_ssize_t n, fp_point *out) {
    const double inv = k->inv_res, dnx = (double)k->nx, dny = (double)k->ny;
    for (Py_ssize_t j = 0; j < n; j++) {
        const double ux = u[2 * j], uy = u[2 * j + 1];
        fp_point *q = out + j;
        q->fx = (px + c * ux - s * uy) * inv;
        q->fy = (py + s * ux + c * uy) * inv;
        q->have_r = 0;
        /* floor: the integer conversion is exact below 2^62; a larger |f| (or NaN) is off the grid anyway */
        const int finite = fabs(q->fx) < 1e18 && fabs(q->fy) < 1e18;
        q->ix = exact_floor(finite ? q->fx : 0.0);
        q->iy = exact_floor(finite ? q->fy : 0.0);
        const int on = finite && q->ix >= 0.0 && q->ix < dnx && q->iy >= 0.0 && q->iy < dny;
        const Py_ssize_t idx = on ? (Py_ssize_t)(q->iy * dnx + q->ix) : 0;
        q->off = !on;
        q->lb = k->lb[idx];
        q->clr = k->clear[idx];
    }
}

/* r exactly as the numpy code computes it (libm's hypot, as np.hypot) */
static inline double fp_r(const FootprintObject *k, fp_point *q) {
    if (q->have_r < 2) {
        q->r = hypot((q->fx - q->ix) - 0.5, (q->fy - q->iy) - 0.5) * k->res;
        q->have_r = 2;
    }
    return q->r;
}

/* Bounds rl <= r <= rh without hypot: sqrt(a*a + b*b) is within a few ulps of the true length and so is
 * libm's hypot, so r = fl(hypot * res) lies within a relative 1e-9 of sqrt(a*a + b*b) * res (a margin
 * millions of times wider than the rounding errors involved); rl and rh are that product scaled by
 * 1 -+ 1e-9 (their own rounding is far inside the margin). */
static inline void fp_r_bounds(const FootprintObject *k, fp_point *q, double *rl, double *rh) {
    if (q->have_r == 0) {
        const double a = (q->fx - q->ix) - 0.5, b = (q->fy - q->iy) - 0.5;
        q->r = sqrt(a * a + b * b) * k->res; /* the estimate, until have_r == 2 */
        q->have_r = 1;
    }
    if (q->have_r == 2) {
        *rl = *rh = q->r;
        return;
    }
    *rl = q->r * (1.0 - 1e-9);
    *rh = q->r * (1.0 + 1e-9);
}

/* lo > T (for a point on the grid).  lo = fl(lb - r) is monotone in r: decided by a bound on r when both
 * ends agree, by r itself otherwise. */
static inline int fp_lo_above(const FootprintObject *k, fp_point *q, double T) {
    if (q->lb - k->rmax > T) return 1;
    if (!(q->lb > T)) return 0;
    double rl, rh;
    fp_r_bounds(k, q, &rl, &rh);
    if (q->lb - rh > T) return 1;
    if (!(q->lb - rl > T)) return 0;
    return q->lb - fp_r(k, q) > T;
}

/* hi <= T (for a point on the grid); hi = fl(clr + r), monotone in r likewise */
static inline int fp_hi_within(const FootprintObject *k, fp_point *q, double T) {
    const double clr = q->clr;
    if (!(clr < k->cap)) return 0; /* hi = +inf */
    if (clr > T) return 0;
    if (clr + k->rmax <= T) return 1;
    double rl, rh;
    fp_r_bounds(k, q, &rl, &rh);
    if (clr + rh <= T) return 1;
    if (!(clr + rl <= T)) return 0;
    return clr + fp_r(k, q) <= T;
}

/* The square of footprint.point_segment_distance for one point p and segment ab (before its sqrt). */
static inline double fp_point_segment2(double px, double py, double ax, double ay, double bx, double by) {
    const double abx = bx - ax, aby = by - ay, apx = px - ax, apy = py - ay;
    const double den = abx * abx + aby * aby;
    double t = den > 0.0 ? (apx * abx + apy * aby) / den : 0.0;
    if (t < 0.0) t = 0.0; /* np.clip(t, 0, 1); NaN stays NaN */
    else if (t > 1.0) t = 1.0;
    const double dx = apx - t * abx, dy = apy - t * aby;
    return dx * dx + dy * dy;
}

/* footprint.point_segment_distance for one point p and segment ab. */
static inline double fp_point_segment(double px, double py, double ax, double ay, double bx, double by) {
    return sqrt(fp_point_segment2(px, py, ax, ay, bx, by));
}

static inline double fp_orient(double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/* 1 when footprint.segment_distance(p1p2, q1q2) is not > thr (np.minimum propagates NaN: so does this). */
static inline int fp_segments_within(double p1x, double p1y, double p2x, double p2y, double q1x, double q1y,
                                     double q2x, double q2y, double thr) {
    if (fp_orient(p1x, p1y, p2x, p2y, q1x, q1y) * fp_orient(p1x, p1y, p2x, p2y, q2x, q2y) < 0.0 &&
        fp_orient(q1x, q1y, q2x, q2y, p1x, p1y) * fp_orient(q1x, q1y, q2x, q2y, p2x, p2y) < 0.0)
        return 1; /* they cross: distance 0 */
    return !(fp_point_segment(p1x, p1y, q1x, q1y, q2x, q2y) > thr) ||
           !(fp_point_segment(p2x, p2y, q1x, q1y, q2x, q2y) > thr) ||
           !(fp_point_segment(q1x, q1y, p1x, p1y, p2x, p2y) > thr) ||
           !(fp_point_segment(q2x, q2y, p1x, p1y, p2x, p2y) > thr);
}

/* 1 when the pose (px, py) with heading cosine c and sine s fails the check (FootprintChecker._hits). */
static int fp_pose_hits(FootprintObject *k, double px, double py, double c, double s) {
    const double thr = k->thr;
    fp_point *pt = k->pts;
    /* level 1: discs */
    fp_gather(k, px, py, c, s, k->discs, k->nd, pt);
    int clear = 1;
    for (Py_ssize_t j = 0; j < k->nd; j++)
        if (pt[j].off || !fp_lo_above(k, &pt[j], k->disc_thr)) {
            clear = 0;
            break;
        }
    if (clear) return 0;
    /* Pieces proven clear by a disc: nothing the numpy code computes for them can make a hit.  lb of the
     * disc centre D's cell (centre C) is a lower bound on the distance from C to the obstacles or the outside
     * of the bounds (footprint.py), so a point X is farther than lb - |X - C| >= lb - rmax - |X - D| from
     * them; piece_reach[q] bounds |X - D| (vehicle frame, the transform is a rotation up to rounding) over
     * every point of piece q the check uses (piece and sub-piece centres, sub-piece segments).  When
     * lb - rmax - piece_reach > thr + skip_margin (skip_margin dwarfs every rounding error in these
     * quantities, see FootprintChecker), each such point is farther than thr from the obstacles and the
     * outside: on the grid, hi > thr at the centres (hi bounds the distance from above), every sub-piece
     * strictly inside the bounds and farther than thr from every edge, so no hi test fails and every exact
     * distance passes. */
    for (Py_ssize_t j = 0; j < k->nd; j++) k->disc_lb[j] = pt[j].off ? -INFINITY : pt[j].lb - k->rmax;
    Py_ssize_t na = 0;
    const double need_skip = thr + k->skip_margin;
    for (Py_ssize_t q = 0; q < k->npc; q++)
        if (!(k->disc_lb[k->piece_disc[q]] - k->piece_reach[q] > need_skip)) k->active[na++] = q;
    /* level 2: pieces */
    for (Py_ssize_t i = 0; i < na; i++) fp_gather(k, px, py, c, s, k->piece_c + 2 * k->active[i], 1, pt + i);
    Py_ssize_t nn = 0;
    for (Py_ssize_t i = 0; i < na; i++) {
        const Py_ssize_t q = k->active[i];
        if (pt[i].off || fp_hi_within(k, &pt[i], thr)) return 1;
        if (!fp_lo_above(k, &pt[i], k->piece_thr[q])) k->near[nn++] = q;
    }
    /* level 2b: sub-pieces of the near pieces */
    Py_ssize_t nm = 0;
    const Py_ssize_t ns = k->ns;
    for (Py_ssize_t i = 0; i < nn; i++) fp_gather(k, px, py, c, s, k->sub_c + 2 * ns * k->near[i], ns, pt + ns * i);
    for (Py_ssize_t i = 0; i < nn; i++) {
        const Py_ssize_t q = k->near[i];
        const double need = k->sub_thr[q];
        for (Py_ssize_t j = 0; j < ns; j++) {
            fp_point *e = pt + ns * i + j;
            if (e->off || fp_hi_within(k, e, thr)) return 1;
            if (!fp_lo_above(k, e, need)) k->near_sub[nm++] = q * ns + j;
        }
    }
    /* level 3: exact distances to the edges near each remaining sub-piece */
    const Py_ssize_t dummy = k->ne - 1;
    for (Py_ssize_t i = 0; i < nm; i++) {
        const Py_ssize_t m = k->near_sub[i];
        const double ax = k->sub_a[2 * m], ay = k->sub_a[2 * m + 1], bx = k->sub_b[2 * m], by = k->sub_b[2 * m + 1];
        const double pax = px + c * ax - s * ay, pay = py + s * ax + c * ay;
        const double pbx = px + c * bx - s * by, pby = py + s * bx + c * by;
        if (!(pax > 0.0 && pax < k->width && pay > 0.0 && pay < k->height && pbx > 0.0 && pbx < k->width &&
              pby > 0.0 && pby < k->height))
            return 1; /* not inside the bounds: distance 0 */
        double fx = floor(((pax + pbx) / 2.0) / k->bucket), fy = floor(((pay + pby) / 2.0) / k->bucket);
        /* np.clip(..., 0, n - 1) */
        fx = fx < 0.0 ? 0.0 : (fx > (double)(k->nbx - 1) ? (double)(k->nbx - 1) : fx);
        fy = fy < 0.0 ? 0.0 : (fy > (double)(k->nby - 1) ? (double)(k->nby - 1) : fy);
        const int64_t *row = k->table + ((Py_ssize_t)fy * k->nbx + (Py_ssize_t)fx) * k->tw;
        for (Py_ssize_t e = 0; e < k->tw; e++) {
            const Py_ssize_t id = (Py_ssize_t)row[e];
            if (id == dummy) break; /* the padding: the rest of the row */
            if (fp_segments_within(pax, pay, pbx, pby, k->ea[2 * id], k->ea[2 * id + 1], k->eb[2 * id],
                                   k->eb[2 * id + 1], thr))
                return 1;
        }
    }
    return 0;
}

static PyObject *Footprint_first_hits(FootprintObject *self, PyObject *args) {
    PyObject *o_poses, *o_c, *o_s, *o_out;
    Py_ssize_t P, K;
    if (!self->nbufs) {
        PyErr_SetString(PyExc_RuntimeError, "FootprintKernel is not initialised");
        return NULL;
    }
    if (!PyArg_ParseTuple(args, "OOOnnO", &o_poses, &o_c, &o_s, &P, &K, &o_out)) return NULL;
    if (P < 0 || K < 0) {
        PyErr_SetString(PyExc_ValueError, "first_hits: bad sizes");
        return NULL;
    }
    Py_buffer b[4];
    if (get_buffer(o_poses, &b[0], 8, 3 * P * K, 0, "poses") < 0) return NULL;
    if (get_buffer(o_c, &b[1], 8, P * K, 0, "cos") < 0) goto fail0;
    if (get_buffer(o_s, &b[2], 8, P * K, 0, "sin") < 0) goto fail1;
    if (get_buffer(o_out, &b[3], 8, P, 1, "out") < 0) goto fail2;
    const double *poses = (const double *)b[0].buf, *cs = (const double *)b[1].buf, *sn = (const double *)b[2].buf;
    int64_t *out = (int64_t *)b[3].buf;
    for (Py_ssize_t p = 0; p < P; p++) {
        Py_ssize_t k = 0;
        for (; k < K; k++) {
            const Py_ssize_t i = p * K + k;
            if (fp_pose_hits(self, poses[3 * i], poses[3 * i + 1], cs[i], sn[i])) break;
        }
        out[p] = (int64_t)k;
    }
    PyBuffer_Release(&b[3]);
    PyBuffer_Release(&b[2]);
    PyBuffer_Release(&b[1]);
    PyBuffer_Release(&b[0]);
    Py_RETURN_NONE;
fail2:
    PyBuffer_Release(&b[2]);
fail1:
    PyBuffer_Release(&b[1]);
fail0:
    PyBuffer_Release(&b[0]);
    return NULL;
}

/* free_prefix(x0, y0, psi, local f64[3n], cos f64[n], sin f64[n], P, K, out int64[P]): first_hits of the poses
 * model.transform(local, (x0, y0, psi)) gives, their positions computed here as transform computes them
 * (x0 + c*u - s*v, y0 + s*u + c*v with c, s = cos, sin(psi): libm's, as math.cos and math.sin are), and
 * cos / sin those of their headings as the caller computed them. */
static PyObject *Footprint_free_prefix(FootprintObject *self, PyObject *args) {
    PyObject *o_l, *o_c, *o_s, *o_out;
    Py_ssize_t P, K;
    double x0, y0, psi;
    if (!self->nbufs) {
        PyErr_SetString(PyExc_RuntimeError, "FootprintKernel is not initialised");
        return NULL;
    }
    if (!PyArg_ParseTuple(args, "dddOOOnnO", &x0, &y0, &psi, &o_l, &o_c, &o_s, &P, &K, &o_out)) return NULL;
    if (P < 0 || K < 0) {
        PyErr_SetString(PyExc_ValueError, "free_prefix: bad sizes");
        return NULL;
    }
    Py_buffer b[4];
    if (get_buffer(o_l, &b[0], 8, 3 * P * K, 0, "local") < 0) return NULL;
    if (get_buffer(o_c, &b[1], 8, P * K, 0, "cos") < 0) goto fail0;
    if (get_buffer(o_s, &b[2], 8, P * K, 0, "sin") < 0) goto fail1;
    if (get_buffer(o_out, &b[3], 8, P, 1, "out") < 0) goto fail2;
    const double *l = (const double *)b[0].buf, *cs = (const double *)b[1].buf, *sn = (const double *)b[2].buf;
    int64_t *out = (int64_t *)b[3].buf;
    const double c0 = cos(psi), s0 = sin(psi);
    for (Py_ssize_t p = 0; p < P; p++) {
        Py_ssize_t k = 0;
        for (; k < K; k++) {
            const Py_ssize_t i = p * K + k;
            const double u = l[3 * i], v = l[3 * i + 1];
            if (fp_pose_hits(self, x0 + c0 * u - s0 * v, y0 + s0 * u + c0 * v, cs[i], sn[i])) break;
        }
        out[p] = (int64_t)k;
    }
    PyBuffer_Release(&b[3]);
    PyBuffer_Release(&b[2]);
    PyBuffer_Release(&b[1]);
    PyBuffer_Release(&b[0]);
    Py_RETURN_NONE;
fail2:
    PyBuffer_Release(&b[2]);
fail1:
    PyBuffer_Release(&b[1]);
fail0:
    PyBuffer_Release(&b[0]);
    return NULL;
}

/* Distance from point (u, v) to the box [x0, x1] x [-h, h] (0 inside). */
static inline double fp_point_box2(double u, double v, double x0, double x1, double h) { /* squared */
    const double dx = u < x0 ? x0 - u : (u > x1 ? u - x1 : 0.0);
    const double av = fabs(v), dy = av > h ? av - h : 0.0;
    return dx * dx + dy * dy;
}

/* 1 when segment pq meets the box [x0, x1] x [-h, h] (Liang-Barsky clipping). */
static inline int fp_segment_meets_box(double px, double py, double qx, double qy, double x0, double x1, double h) {
    double t0 = 0.0, t1 = 1.0;
    const double dx = qx - px, dy = qy - py;
    const double pp[4] = {-dx, dx, -dy, dy}, qq[4] = {px - x0, x1 - px, py + h, h - py};
    for (int i = 0; i < 4; i++) {
        if (pp[i] == 0.0) {
            if (qq[i] < 0.0) return 0;
        } else {
            const double r = qq[i] / pp[i];
            if (pp[i] < 0.0) {
                if (r > t1) return 0;
                if (r > t0) t0 = r;
            } else {
                if (r < t0) return 0;
                if (r < t1) t1 = r;
            }
        }
    }
    return 1;
}

/* (fpcheck) The distance from the solid rectangle of set_box at pose (px, py) (heading cosine c, sine s) to
 * edge id, or a lower bound on it greater than lim: a gap between the two along one axis (the edge's normal, or
 * the rectangle's length or width) when it is greater than lim.  The rectangle and the edge are convex, so no
 * gap between their projections on a line exceeds their distance (rounding moves a gap by ~1e-15 of the map's
 * size, far inside EPS).  0 when they meet.  The exact distance is the least of the six point-to-box and
 * corner-to-segment distances, compared squared with one sqrt of the least (sqrt is correctly rounded and
 * monotone, so that is the least of the six square roots, bit for bit). */
static inline double fp_box_edge(const FootprintObject *k, Py_ssize_t id, double px, double py, double c, double s,
                                 double lim) {
    /* the gap between the rectangle and the edge's line: |n . centre - o| - the rectangle's half extent along n */
    const double *l = k->eline + 3 * id, hx = 0.5 * (k->bx1 - k->bx0);
    const double ctx = px + c * k->bcx, cty = py + s * k->bcx;
    double g = fabs(l[0] * ctx + l[1] * cty - l[2]) -
               (hx * fabs(l[0] * c + l[1] * s) + k->bh * fabs(l[1] * c - l[0] * s));
    if (g > lim) return g;
    const double ax = k->ea[2 * id] - px, ay = k->ea[2 * id + 1] - py;
    const double bx = k->eb[2 * id] - px, by = k->eb[2 * id + 1] - py;
    const double au = c * ax + s * ay, av = -s * ax + c * ay, bu = c * bx + s * by, bv = -s * bx + c * by;
    const double x0 = k->bx0, x1 = k->bx1, h = k->bh;
    /* the gap on each side (negative when the ends are not both beyond it) */
    double t = x0 - (au > bu ? au : bu);
    if (t > g) g = t;
    t = (au < bu ? au : bu) - x1;
    if (t > g) g = t;
    t = -h - (av > bv ? av : bv);
    if (t > g) g = t;
    t = (av < bv ? av : bv) - h;
    if (t > g) g = t;
    if (g > lim) return g;
    if (fp_segment_meets_box(au, av, bu, bv, x0, x1, h)) return 0.0;
    double v = fp_point_box2(au, av, x0, x1, h), w = fp_point_box2(bu, bv, x0, x1, h);
    if (w < v) v = w;
    const double cu[4] = {x0, x1, x1, x0}, cv[4] = {-h, -h, h, h};
    for (int i = 0; i < 4; i++) {
        w = fp_point_segment2(cu[i], cv[i], au, av, bu, bv);
        if (w < v) v = w;
    }
    return sqrt(v);
}

/* An edge near a checked pose of footprint_branches: its distance (or a lower bound) from the rectangle at the
 * pose it was last measured at, and the first checked pose that measurement does not prove clear of it (see
 * fp_branches_core). */
typedef struct {
    Py_ssize_t id, next;
    double d;
} fp_near;
/* At most this many edges are followed one by one from a pose; the rest are bounded together. */
#define FP_NEAR_MAX 32

/* The footprint test of one pose, exactly: the distance from the solid rectangle to every obstacle edge (and
 * every edge of the bounds) near it.  Returns 1 when some distance is <= thr (or the rectangle's centre is
 * off the map), else 0 with *bound = a lower bound on the distance from the rectangle to all of them:
 * min(the distances measured, bcap) -- an edge not listed in the centre's bucket is farther than
 * bcap = reach - (the centre's distance to the farthest corner) from every point of the rectangle.  Open
 * space is decided first on the grid: lb - rmax at the centre's cell, minus that corner distance, bounds the
 * distance from the whole rectangle to the obstacles and the outside of the bounds.
 * A rectangle wholly inside an obstacle fails (see the end).  A solid rectangle is no farther from an edge
 * than its boundary is, so this never passes a pose the boundary test of fp_pose_hits fails; it fails one
 * that test passes only when an edge lies wholly inside the rectangle, which no motion from a free start can
 * reach (footprint.py).
 * With nmax > 0 (footprint_branches), the nearest edges measured within *bound (at most nmax) are not counted
 * in it but returned in near[0..*n_near) with their distances (next unset): *bound is then a lower bound on the
 * distance to every edge but those.  The pass/fail outcome is the same. */
static int fp_pose_scan(FootprintObject *k, double px, double py, double c, double s, double *bound, fp_near *near,
                        int nmax, int *n_near) {
    const double cx = px + c * k->bcx, cy = py + s * k->bcx;
    if (n_near != NULL) *n_near = 0;
    if (!(cx > 0.0 && cx < k->width && cy > 0.0 && cy < k->height)) return 1;
    fp_point q;
    const double zero[2] = {k->bcx, 0.0};
    fp_gather(k, px, py, c, s, zero, 1, &q);
    if (!q.off) {
        const double b = q.lb - k->rmax - k->brc;
        if (b > k->thr + k->skip_margin) {
            *bound = b;
            return 0;
        }
    }
    Py_ssize_t ix = (Py_ssize_t)floor(cx / k->bbucket), iy = (Py_ssize_t)floor(cy / k->bbucket);
    if (ix >= k->bnbx) ix = k->bnbx - 1;
    if (iy >= k->bnby) iy = k->bnby - 1;
    const int64_t *row = k->btable + (iy * k->bnbx + ix) * k->btw;
    const Py_ssize_t dummy = k->ne - 1;
    double d = k->bcap;
    int n = 0, far = 0; /* near[far]: the farthest of the edges kept */
    for (Py_ssize_t e = 0; e < k->btw; e++) {
        const Py_ssize_t id = (Py_ssize_t)row[e];
        if (id == dummy) break;
        const double v = fp_box_edge(k, id, px, py, c, s, d);
        if (!(v <= d)) continue; /* (v > d: no change) */
        if (!(v > k->thr)) return 1;
        if (n < nmax) {
            near[n].id = id;
            near[n].d = v;
            if (n == 0 || v > near[far].d) far = n;
            n++;
        } else if (nmax > 0 && v < near[far].d) { /* keep the nearest: the farthest kept one joins the rest */
            d = near[far].d;
            near[far].id = id;
            near[far].d = v;
            for (int i = 0; i < n; i++)
                if (near[i].d > near[far].d) far = i;
        } else {
            d = v;
        }
    }
    /* No edge within d > thr: the rectangle is wholly outside every obstacle or wholly inside one, and its
     * centre is then more than h from the obstacles' boundary, so the centre cell's exact clearance (0 inside)
     * tells which: inside it is 0; outside it is at least h + d - rmax (or the cap). */
    if (!(q.clr >= 0.5 * k->bh)) return 1;
    *bound = d;
    if (n_near != NULL) *n_near = n;
    return 0;
}

static int fp_pose_box(FootprintObject *k, double px, double py, double c, double s, double *bound) {
    return fp_pose_scan(k, px, py, c, s, bound, NULL, 0, NULL);
}

/* set_box(x0, x1, h, bucket, nbx, nby, table int64[nbx*nby*tw], tw, reach): the rectangle [x0, x1] x [-h, h]
 * (vehicle frame) and the edge buckets for fp_pose_box: row i lists (padded with the dummy edge) every edge
 * within reach + bucket / sqrt(2) of bucket i's centre. */
static PyObject *Footprint_set_box(FootprintObject *self, PyObject *args) {
    double x0, x1, h, bucket, reach;
    Py_ssize_t nbx, nby, tw;
    PyObject *o_t;
    if (!PyArg_ParseTuple(args, "ddddnnOnd", &x0, &x1, &h, &bucket, &nbx, &nby, &o_t, &tw, &reach)) return NULL;
    if (!(x1 > x0) || !(h > 0.0) || !(bucket > 0.0) || nbx <= 0 || nby <= 0 || tw <= 0) {
        PyErr_SetString(PyExc_ValueError, "set_box: bad arguments");
        return NULL;
    }
    Py_buffer b;
    if (get_buffer(o_t, &b, 8, nbx * nby * tw, 0, "table") < 0) return NULL;
    int64_t *tab = (int64_t *)PyMem_Malloc(sizeof(int64_t) * (size_t)(nbx * nby * tw));
    if (tab == NULL) {
        PyBuffer_Release(&b);
        return PyErr_NoMemory();
    }
    memcpy(tab, b.buf, sizeof(int64_t) * (size_t)(nbx * nby * tw));
    PyBuffer_Release(&b);
    for (Py_ssize_t i = 0; i < nbx * nby * tw; i++)
        if (tab[i] < 0 || tab[i] >= self->ne) {
            PyMem_Free(tab);
            PyErr_SetString(PyExc_ValueError, "set_box: edge index out of range");
            return NULL;
        }
    PyMem_Free(self->btable);
    self->btable = tab;
    self->bx0 = x0;
    self->bx1 = x1;
    self->bh = h;
    self->bcx = 0.5 * (x0 + x1);
    self->brc = hypot(0.5 * (x1 - x0), h) * (1.0 + 1e-12);
    self->bbucket = bucket;
    self->bnbx = nbx;
    self->bnby = nby;
    self->btw = tw;
    self->bcap = reach - self->brc;
    self->have_box = 1;
    if (fp_branch_tables(self) < 0) return NULL;
    Py_RETURN_NONE;
}

/* set_branches(fine f64[3*P*K], P, K, step_move): the primitives' checked poses in the vehicle frame, and the
 * largest move of a body point between consecutive ones, for branch_hits. */
static PyObject *Footprint_set_branches(FootprintObject *self, PyObject *args) {
    PyObject *o_l;
    Py_ssize_t P, K;
    double step_move;
    if (!PyArg_ParseTuple(args, "Onnd", &o_l, &P, &K, &step_move)) return NULL;
    if (P <= 0 || K <= 0 || !(step_move > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "set_branches: bad sizes");
        return NULL;
    }
    Py_buffer b;
    if (get_buffer(o_l, &b, 8, 3 * P * K, 0, "fine") < 0) return NULL;
    double *br = (double *)PyMem_Malloc(sizeof(double) * 4 * (size_t)(P * K));
    if (br == NULL) {
        PyBuffer_Release(&b);
        return PyErr_NoMemory();
    }
    const double *l = (const double *)b.buf;
    for (Py_ssize_t i = 0; i < P * K; i++) {
        br[4 * i] = l[3 * i];
        br[4 * i + 1] = l[3 * i + 1];
        br[4 * i + 2] = cos(l[3 * i + 2]);
        br[4 * i + 3] = sin(l[3 * i + 2]);
    }
    PyBuffer_Release(&b);
    PyMem_Free(self->br);
    self->br = br;
    self->bP = P;
    self->bK = K;
    self->step_move = step_move;
    if (fp_branch_tables(self) < 0) return NULL;
    Py_RETURN_NONE;
}

/* ===== loop: the branch checks' hot path (footprint_branches, fp_branch_tables, fp_next) ===== */
/* The largest distance between a corner of the rectangle at pose qa and the same corner at pose qb (poses as
 * (u, v, cos, sin) in one frame), rounded up by a relative 1e-9 and 1e-12 m (far above the rounding of these few
 * operations): a rigid motion moves no point of the rectangle farther than one of its corners
 * (|(R - I) a + t| is convex in a). */
static double fp_corner_move(const FootprintObject *k, const double *qa, const double *qb) {
    const double cu[4] = {k->bx0, k->bx1, k->bx1, k->bx0}, cv[4] = {-k->bh, -k->bh, k->bh, k->bh};
    double m = 0.0;
    for (int j = 0; j < 4; j++) {
        const double dx = (qb[0] + qb[2] * cu[j] - qb[3] * cv[j]) - (qa[0] + qa[2] * cu[j] - qa[3] * cv[j]);
        const double dy = (qb[1] + qb[3] * cu[j] + qb[2] * cv[j]) - (qa[1] + qa[3] * cu[j] + qa[2] * cv[j]);
        const double r = sqrt(dx * dx + dy * dy);
        if (r > m) m = r;
    }
    return m * (1.0 + 1e-9) + 1e-12;
}

/* The step table of set_branches' poses for the rectangle of set_box (once both are given).  Returns -1 with
 * MemoryError set. */
static int fp_branch_tables(FootprintObject *k) {
    if (k->br == NULL || !k->have_box) return 0;
    const Py_ssize_t P = k->bP, K = k->bK;
    double *st = (double *)PyMem_Malloc(sizeof(double) * (size_t)P);
    int *head = (int *)PyMem_Malloc(sizeof(int) * (size_t)K);
    if (st == NULL || head == NULL) {
        PyMem_Free(st);
        PyMem_Free(head);
        PyErr_NoMemory();
        return -1;
    }
    const double origin[4] = {0.0, 0.0, 1.0, 0.0};
    for (Py_ssize_t p = 0; p < P; p++) {
        double m = 0.0;
        for (Py_ssize_t j = 0; j < K; j++) {
            const double *prev = j == 0 ? origin : k->br + 4 * (p * K + j - 1);
            const double v = fp_corner_move(k, prev, k->br + 4 * (p * K + j));
            if (v > m) m = v;
        }
        st[p] = m * (1.0 + 1e-9);
    }
    PyMem_Free(k->bstep);
    PyMem_Free(k->bhead);
    k->bstep = st;
    k->bhead = head;
    return 0;
}

/* The first checked pose after pose m (-1: the start pose) that a distance d measured at m does not prove
 * clear, capped at K: m + 1 + j for the largest j with j * step < d - need.  A point of the rectangle moves
 * at most step from one checked pose to the next (a rigid motion moves no point farther than one of the
 * corners, |(R - I) a + t| being convex in a; fp_corner_move), so at most i * step from pose m to pose m + i,
 * and the rectangle there stays farther than d - i * step > need from the edge.  inv_step = 1 / step: (d -
 * need) * inv_step is within a few ulps of the quotient, and step carries a relative 1e-9 over the table's
 * rounded-up moves, far above that rounding. */
static inline Py_ssize_t fp_next(Py_ssize_t m, Py_ssize_t K, double d, double need, double inv_step) {
    const double r = (d - need) * inv_step;
    const Py_ssize_t j = r > 0.0 ? (r < (double)K ? (Py_ssize_t)r : K) : 0;
    return m + 1 + j < K ? m + 1 + j : K;
}

/* Per primitive p of set_branches, how many of its checked poses pass before the first failing one (K when
 * all do), the branch started at (x0, y0) with heading cosine c0 and sine s0: out[p].  With free_only, stops a
 * branch at its first failing pose all the same, and out[p] is K or less (only "== K" is meant).
 * Pose k sits at (x0 + c0 u - s0 v, y0 + s0 u + c0 v) with the rotation (c0 ca - s0 sa, s0 ca + c0 sa) of
 * angle psi + a: the rotation's entries differ from cos/sin(psi + a) by a few ulps, which moves no point of
 * the rectangle by more than ~1e-15 of its size, far inside the check's EPS.
 * Certificates, edge by edge (fpcheck).  fp_pose_scan at a pose m (the start pose, then a branch's pose
 * whenever the one before no longer covers it) measures every edge listed near the rectangle: it returns the
 * near edges with their distances and a lower bound `rest` on the distance to all the others.  A distance d
 * measured at m proves the edge farther than d - D from the rectangle at any pose it reaches moving every
 * point by at most D, and D <= i * bstep[p] at the i-th checked pose after m (fp_next); so a checked pose k
 * is decided by measuring (fp_box_edge) only the near edges whose last measurement no longer covers it (each
 * filed under the pose it is due at), and the scan is repeated only where rest no longer covers k.  A pose
 * passes when every edge is proven farther than thr, exactly the condition of fp_pose_box: the near edges
 * are measured there, the others are farther than rest - D > need = thr + skip_margin -- the bounds' edges
 * among them, so the rectangle stays on the map -- and a rectangle moved in checked steps from a free pose,
 * its boundary never within thr of an edge, cannot have entered an obstacle (footprint.py).  The start pose
 * is scanned once (a node's pose passed when it was reached). */
static void fp_branches_core(FootprintObject *self, double x0, double y0, double c0, double s0, Py_ssize_t *out) {
    const Py_ssize_t P = self->bP, K = self->bK;
    const double need = self->thr + self->skip_margin, thr = self->thr;
    /* the edges followed: near[i], filed under the checked pose each must be measured at next (head[k], then
     * link[i]: a list per pose) */
    fp_near start[FP_NEAR_MAX], near[FP_NEAR_MAX];
    int link[FP_NEAR_MAX], *head = self->bhead;
    int n0 = 0;
    double rest0 = -INFINITY;
    if (fp_pose_scan(self, x0, y0, c0, s0, &rest0, start, FP_NEAR_MAX, &n0)) {
        rest0 = -INFINITY;
        n0 = 0;
    }
    for (Py_ssize_t p = 0; p < P; p++) {
        const double inv_step = 1.0 / self->bstep[p]; /* (a product per edge, not a division) */
        for (Py_ssize_t j = 0; j < K; j++) head[j] = -1;
        /* first the start pose's measurements (an edge proven clear of the whole branch is dropped) */
        int n = 0;
        Py_ssize_t rest_next = fp_next(-1, K, rest0, need, inv_step);
        for (int i = 0; i < n0; i++) {
            const Py_ssize_t next = fp_next(-1, K, start[i].d, need, inv_step);
            if (next >= K) continue;
            near[n] = start[i];
            link[n] = head[next];
            head[next] = n++;
        }
        Py_ssize_t k = 0;
        for (;;) {
            while (k < rest_next && head[k] < 0) k++; /* (head[K..] is never read: rest_next <= K) */
            if (k >= K) break;
            const double *q = self->br + 4 * (p * K + k);
            const double c = c0 * q[2] - s0 * q[3], s = s0 * q[2] + c0 * q[3];
            const double px = x0 + c0 * q[0] - s0 * q[1], py = y0 + s0 * q[0] + c0 * q[1];
            if (k >= rest_next) { /* a new scan: its edges replace the ones followed so far */
                double rest;
                if (fp_pose_scan(self, px, py, c, s, &rest, near, FP_NEAR_MAX, &n)) break;
                rest_next = fp_next(k, K, rest, need, inv_step);
                for (Py_ssize_t j = k; j < K; j++) head[j] = -1;
                int m = 0;
                for (int i = 0; i < n; i++) {
                    const Py_ssize_t next = fp_next(k, K, near[i].d, need, inv_step);
                    if (next >= K) continue;
                    near[m] = near[i];
                    link[m] = head[next];
                    head[next] = m++;
                }
                n = m;
            } else { /* the edges due here */
                int i = head[k], hit = 0;
                head[k] = -1;
                while (i >= 0) {
                    const int after = link[i];
                    /* (a gap above thr decides the pose: it serves as the measurement) */
                    const double v = fp_box_edge(self, near[i].id, px, py, c, s, thr);
                    if (!(v > thr)) {
                        hit = 1;
                        break;
                    }
                    near[i].d = v;
                    const Py_ssize_t next = fp_next(k, K, v, need, inv_step);
                    if (next < K) {
                        link[i] = head[next];
                        head[next] = i;
                    }
                    i = after;
                }
                if (hit) break;
            }
            k++;
        }
        out[p] = k;
    }
}

static PyObject *footprint_branches(FootprintObject *self, PyObject *const *args, Py_ssize_t nargs, int free_only) {
    if (!self->nbufs || self->br == NULL || !self->have_box || self->bstep == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "FootprintKernel: set_branches and set_box first");
        return NULL;
    }
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "branch_hits(x0, y0, psi, c0, s0)");
        return NULL;
    }
    double v[5];
    for (int i = 0; i < 5; i++) {
        v[i] = PyFloat_AsDouble(args[i]);
        if (v[i] == -1.0 && PyErr_Occurred()) return NULL;
    }
    const Py_ssize_t P = self->bP, K = self->bK;
    Py_ssize_t stack[64], *hits = P <= 64 ? stack : (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)P);
    if (hits == NULL) return PyErr_NoMemory();
    fp_branches_core(self, v[0], v[1], v[3], v[4], hits);
    PyObject *out = free_only ? PyList_New(0) : PyTuple_New(P);
    for (Py_ssize_t p = 0; out != NULL && p < P; p++) {
        if (free_only && hits[p] < K) continue;
        PyObject *n = PyLong_FromSsize_t(free_only ? p : hits[p]);
        if (n == NULL) {
            Py_CLEAR(out);
            break;
        }
        if (!free_only) {
            PyTuple_SET_ITEM(out, p, n);
        } else {
            const int bad = PyList_Append(out, n);
            Py_DECREF(n);
            if (bad < 0) Py_CLEAR(out);
        }
    }
    if (hits != stack) PyMem_Free(hits);
    return out;
}
/* ===== end loop ===== */

static PyObject *Footprint_branch_hits(FootprintObject *self, PyObject *const *args, Py_ssize_t nargs) {
    return footprint_branches(self, args, nargs, 0);
}

/* branch_free(x0, y0, psi, c0, s0) -> list: the primitives (ascending) whose whole branch passes. */
static PyObject *Footprint_branch_free(FootprintObject *self, PyObject *const *args, Py_ssize_t nargs) {
    return footprint_branches(self, args, nargs, 1);
}

static PyMethodDef Footprint_methods[] = {
    {"set_box", (PyCFunction)Footprint_set_box, METH_VARARGS,
     "set_box(x0, x1, h, bucket, nbx, nby, table, tw, reach): the rectangle and its edge buckets for branch_hits"},
    {"set_branches", (PyCFunction)Footprint_set_branches, METH_VARARGS,
     "set_branches(fine, P, K): the primitives' checked poses (vehicle frame) for branch_hits"},
    {"branch_free", (PyCFunction)(void (*)(void))Footprint_branch_free, METH_FASTCALL,
     "branch_free(x0, y0, psi, c0, s0) -> list: the primitives whose whole branch passes"},
    {"branch_hits", (PyCFunction)(void (*)(void))Footprint_branch_hits, METH_FASTCALL,
     "branch_hits(x0, y0, psi, c0, s0) -> tuple: per primitive, checked poses that pass before the first failing one"},
    {"free_prefix", (PyCFunction)Footprint_free_prefix, METH_VARARGS,
     "free_prefix(x0, y0, psi, local, cos, sin, P, K, out): first_hits of local's poses placed at (x0, y0, psi)"},
    {"first_hits", (PyCFunction)Footprint_first_hits, METH_VARARGS,
     "first_hits(poses, cos, sin, P, K, out): first failing pose of each of P runs of K poses (K when none)"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject FootprintType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hastar_cli.native._kernels.FootprintKernel",
    .tp_basicsize = sizeof(FootprintObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The footprint check's per-pose test with its tables bound (see first_hits).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Footprint_init,
    .tp_dealloc = (destructor)Footprint_dealloc,
    .tp_methods = Footprint_methods,
};

/*
 * Reeds-Shepp / Dubins candidate lengths (hastar_cli/planning/reeds_shepp.py, _solve and path_length) in C.
 *
 * The candidates of a set are passed as a program: RS_W doubles each, in _solve's order (see
 * reeds_shepp._compiled_program): kind (0 a word with a straight, 1 LRL, 2 L R_u L_-u R, 3 L R_u L_u R),
 * transform (0-3), and the block constants of that candidate.  For every goal the transformed goals, zm,
 * zp, r2 and th are computed as _solve computes its (4, n) arrays, then every candidate's t, u, v and total
 * with _solve's operations in the same order (no fused multiply-add in this build); np.remainder is
 * reproduced exactly (fmod, then the divisor's sign, +0 for a zero result), np.clip and the NaN rules of
 * _acos and of the tangency fixes likewise.  The transcendental functions are libm's (cos, sin, atan2,
 * asin, acos; sqrt is exact everywhere): the same numbers as numpy's only where numpy calls libm for them,
 * so reeds_shepp.py uses this code only after checking that it returns numpy's bits on a fixed set of
 * goals (see reeds_shepp._compiled_solver).
 *
 * rs_solve(x, y, phi f64[n], n, program f64[RS_W*C], C, flip, rep, t, u, v, total f64[C*n] (written))
 * rs_lengths(poses f64[3n], n, gx, gy, gpsi, radius, program, C, flip, rep, out f64[n] (written)):
 *   path_length(poses, goal, radius): _relative of every pose to the goal, then
 *   np.fmin.reduce(total, axis=0) * radius (fmin skips NaN; the minimum does not depend on the order).
 * flip: the dubins set for reverse-only (goal (-x, y, -phi), every segment negated); rep: 0 both,
 * 1 forward, 2 reverse (the restriction of _rep).
 */
#define RS_W 18
#define RS_PI 3.141592653589793
#define RS_TWO_PI (2.0 * RS_PI)
#define RS_HALF_PI (0.5 * RS_PI)
#define RS_DISC_EPS 1e-10
#define RS_SIGN_EPS 1e-10

/* fmod(x, y) for y > 0, exactly (fmod's result is exact; these are too): |x| < y gives x itself, and for
 * y <= |x| < 2y the quotient is +-1 and x -+ y is exact by Sterbenz's lemma.  Otherwise libm's fmod. */
static inline double exact_fmod(double x, double y) {
    const double ax = fabs(x);
    if (ax < y) return x;
    if (ax < 2.0 * y) return x > 0.0 ? x - y : x + y;
    return fmod(x, y);
}

static inline double np_remainder(double a, double b) { /* np.remainder for b > 0 (npy_divmod) */
    double mod = exact_fmod(a, b);
    if (mod != 0.0) {
        if ((b < 0.0) != (mod < 0.0)) mod += b;
    } else {
        mod = copysign(0.0, b);
    }
    return mod;
}

static inline double rs_rep(double a, int rep) {
    if (rep == 0) return np_remainder(a + RS_PI, RS_TWO_PI) - RS_PI;
    double m = np_remainder(rep == 1 ? a : -a, RS_TWO_PI);
    if (m > RS_TWO_PI - RS_SIGN_EPS) m = 0.0;
    return rep == 1 ? m : -m;
}

static inline double rs_acos(double c) { /* reeds_shepp._acos */
    if (fabs(c) > 1.0 + RS_DISC_EPS) return NAN; /* (what it returns there, without the call) */
    double cl = c < -1.0 ? -1.0 : (c > 1.0 ? 1.0 : c); /* np.clip; NaN stays NaN */
    return acos(cl);
}

/* One goal (x, y, phi already flipped when flip): every candidate's t, u, v, total; strided stores.
 * slack: < 0 computes every candidate; >= 0 may skip a candidate whose total is provably above the smallest
 * so far plus slack (see below; a skipped candidate's total is stored as NaN), so the minimum and every
 * candidate within slack of it are still computed exactly.
 * (loop) Only the minimum wanted (min_out, no t_out): returns as soon as scale * (the minimum so far) <= stop,
 * *min_out then a total whose scale * total <= stop (so is the minimum's); stop = -inf never stops early.
 * (lazyh) Two passes: every candidate's u and a lower bound of its total first (no atan2: rs_tv_both and
 * rs_tv_one, from an estimate of t); then, when pruning, the candidate of the smallest bound, and the others whose
 * bound is not above its total plus slack, each skipped if its bound is above the best total so far plus slack
 * (in both directions a bound is within a few 1e-6 of its total: pass 2 computes one or two). */
#define RS_MAXC 64
/* A program with its straight-segment candidates (kind 0, most of them) also laid out column by column, so the
 * first pass over them runs as one loop the compiler vectorises (rs_straight_pass).  c0 = beta * beta - a2 (the
 * first two operations of the discriminant, in the same order), zt = z * 4 + transform.  Candidates are
 * numbered straight ones first (j < n0, program index k0[j]), then the others (kinds 1-3, k1[j - n0]); jk[k]:
 * program index k's number. */
typedef struct {
    const double *prog;
    Py_ssize_t C, n0, n1;
    int k0[RS_MAXC], zt[RS_MAXC], k1[RS_MAXC], jk[RS_MAXC];
    double c0[RS_MAXC], beta[RS_MAXC], sign[RS_MAXC], q3[RS_MAXC], q4[RS_MAXC], q5[RS_MAXC], q6[RS_MAXC],
        q12[RS_MAXC], q13[RS_MAXC], q14[RS_MAXC], q15[RS_MAXC], q16[RS_MAXC], q17[RS_MAXC];
} rs_plan;

static void rs_plan_init(rs_plan *pl, const double *prog, Py_ssize_t C) { /* C <= RS_MAXC (rs_program) */
    pl->prog = prog;
    pl->C = C;
    pl->n0 = pl->n1 = 0;
    for (Py_ssize_t k = 0; k < C; k++) {
        const double *q = prog + RS_W * k;
        if ((int)q[0] != 0) {
            pl->k1[pl->n1++] = (int)k;
            continue;
        }
        const Py_ssize_t j = pl->n0++;
        pl->k0[j] = (int)k;
        pl->zt[j] = (int)q[2] * 4 + (int)q[1];
        pl->c0[j] = q[7] * q[7] - q[8];
        pl->beta[j] = q[7];
        pl->sign[j] = q[9];
        pl->q3[j] = q[3];
        pl->q4[j] = q[4];
        pl->q5[j] = q[5];
        pl->q6[j] = q[6];
        pl->q12[j] = q[12];
        pl->q13[j] = q[13];
        pl->q14[j] = q[14];
        pl->q15[j] = q[15];
        pl->q16[j] = q[16];
        pl->q17[j] = q[17];
    }
    for (Py_ssize_t j = 0; j < pl->n0; j++) pl->jk[pl->k0[j]] = (int)j;
    for (Py_ssize_t j = 0; j < pl->n1; j++) pl->jk[pl->k1[j]] = (int)(pl->n0 + j);
}

/* 2^52 + 2^51: (r + RS_RINT) - RS_RINT is r rounded to the nearest integer, ties to even (nearbyint in the
 * default rounding mode), for |r| < 2^51 */
#define RS_RINT 6755399441055744.0

/* atan2(y, x) within RS_ATAN_ERR, without a libm call (a polynomial, so it vectorises), for rs_goal's bounds;
 * 0 when |x| and |y| are both below 1e-290 (0 / 0, or too few digits left to tell an angle: rs_tv_both and
 * rs_tv_one are bounds with 0, see there).  atan on [0, 1] is an odd polynomial of degree 15 fitted to it (its
 * largest error, sampled at 2e7 points of [0, 1], 3.8e-8); the octant's reflections add a few ulps.  RS_ATAN_ERR
 * allows 25 times that. */
#define RS_ATAN_ERR 1e-6
/* whether rs_atan2_approx(y, x) estimates the argument (else it returns 0) */
static inline int rs_arg_known(double y, double x) { return fabs(x) >= 1e-290 || fabs(y) >= 1e-290; }

static inline double rs_atan2_approx(double y, double x) {
    const double ax = fabs(x), ay = fabs(y), mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
    const int ok = rs_arg_known(y, x);
    const double a = ok ? mn / mx : 0.0, q = a * a;
    const double p = a * (0.9999993355885218 +
                          q * (-0.33329860804316813 +
                               q * (0.19946565770204347 +
                                    q * (-0.13908629830662622 +
                                         q * (0.0964219753208728 +
                                              q * (-0.055912324778275596 +
                                                   q * (0.02186295414430328 + q * -0.004054565706394536)))))));
    const double r1 = ay > ax ? RS_HALF_PI - p : p, r2 = x < 0.0 ? RS_PI - r1 : r1, r3 = y < 0.0 ? -r2 : r2;
    return ok ? r3 : 0.0;
}

/* |the representative of x mod 2 pi nearest 0| for |x| < 2^51 (RS_RINT: nearbyint's integer) */
static inline double rs_wrap_abs(double x) {
    const double r = x * (1.0 / RS_TWO_PI);
    return fabs(x - RS_TWO_PI * ((r + RS_RINT) - RS_RINT));
}

/* A lower bound of |t| + |v| (v = rep(alpha t + w), alpha = +-1) from an estimate te of t within et of the t
 * pass 2 computes, modulo 2 pi, less et's share (the caller takes 1e-9 more off).  rep 0: |rep(te)| +
 * |rep(alpha te + w)|: both terms are 1-Lipschitz and 2 pi-periodic in t, so each is within et of the true one.
 * rep 1, 2 (one direction): the larger of d(w) (the distance from w to the nearest multiple of 2 pi: |t| + |v|
 * >= |v - alpha rep(t)| >= d(w)) and |wrap(te)| - et (|rep(t)| >= |wrap(t)|).  With te = 0 (no estimate) both
 * stay bounds whatever t is: d(w) - 2 et <= |wrap(t)| + |wrap(alpha t + w)| by the triangle inequality. */
static inline double rs_tv_both(double te, double et, double alpha, double w) {
    return rs_wrap_abs(te) + rs_wrap_abs(alpha * te + w) - 2.0 * et;
}

static inline double rs_tv_one(double te, double et, double w) {
    const double dw = rs_wrap_abs(w), tw = rs_wrap_abs(te) - et;
    return tw > dw ? tw : dw;
}

/* rs_goal's first pass over the straight-segment candidates: u, and the lower bound of the total (n_u |u| +
 * const + rs_tv_*, less 1e-9; +inf where u is NaN), from the transformed goals' r2, zr, zi (r2f[z * 4 + tr], ...)
 * and phi.  u's operations are the scalar code's, in its order (no FMA in this build: the same bits in vector
 * registers).  t's estimate: pass 2's t = arg(z) - arg(b + i a) (z = zr + i zi of the candidate's z and
 * transform, a and b atan2's arguments there) is the argument of z conj(b + i a) = dot + i cross (dot = zr b +
 * zi a, cross = zi b - zr a) modulo 2 pi; their rounding moves that argument by a few ulps of a radian
 * (|(dot, cross)| = |z| |b + i a| exactly), and rs_atan2_approx adds RS_ATAN_ERR at most. */
#define RS_STRAIGHT_U                                                                                                \
    double disc = c0[j] + r2k[j];                                                                                    \
    disc = (disc < 0.0 && disc > -RS_DISC_EPS) ? 0.0 : disc;                                                         \
    const double u = sign[j] * sqrt(disc) - beta[j];                                                                 \
    const double w = q13[j] * u + q14[j] * phi + q15[j];                                                             \
    const double ay = q4[j] + u * q6[j], bx = q3[j] + u * q5[j];                                                     \
    const double te = rs_atan2_approx(zik[j] * bx - zrk[j] * ay, zrk[j] * bx + zik[j] * ay);
MAPFAST_CLONES static void rs_straight_pass(const rs_plan *pl, const double *r2f, const double *zrf, const double *zif,
                                            double phi, int rep, double *restrict uu, double *restrict lb) {
    const Py_ssize_t n = pl->n0;
    double r2k[RS_MAXC], zrk[RS_MAXC], zik[RS_MAXC];
    for (Py_ssize_t j = 0; j < n; j++) {
        r2k[j] = r2f[pl->zt[j]];
        zrk[j] = zrf[pl->zt[j]];
        zik[j] = zif[pl->zt[j]];
    }
    const double *restrict c0 = pl->c0, *restrict beta = pl->beta, *restrict sign = pl->sign;
    const double *restrict q3 = pl->q3, *restrict q4 = pl->q4, *restrict q5 = pl->q5, *restrict q6 = pl->q6;
    const double *restrict q12 = pl->q12, *restrict q13 = pl->q13, *restrict q14 = pl->q14, *restrict q15 = pl->q15;
    const double *restrict q16 = pl->q16, *restrict q17 = pl->q17;
    if (rep == 0) {
        for (Py_ssize_t j = 0; j < n; j++) {
            RS_STRAIGHT_U
            const double b = q16[j] * fabs(u) + q17[j] + rs_tv_both(te, RS_ATAN_ERR, q12[j], w) - 1e-9;
            uu[j] = u;
            lb[j] = u == u ? b : INFINITY;
        }
    } else {
        for (Py_ssize_t j = 0; j < n; j++) {
            RS_STRAIGHT_U
            const double b = q16[j] * fabs(u) + q17[j] + rs_tv_one(te, RS_ATAN_ERR, w) - 1e-9;
            uu[j] = u;
            lb[j] = u == u ? b : INFINITY;
        }
    }
}
#undef RS_STRAIGHT_U

/* The smallest of l[0..C) (+inf if none is smaller); rs_not_above: the mask of those not above T (bit i: l[i]),
 * C <= 64.  With SSE2 (every x86-64) two at a time.  l holds no NaN. */
static inline double rs_min(const double *l, Py_ssize_t C) {
    double lo = INFINITY;
    Py_ssize_t i = 0;
#ifdef __SSE2__
    __m128d m = _mm_set1_pd(INFINITY);
    for (; i + 2 <= C; i += 2) m = _mm_min_pd(m, _mm_loadu_pd(l + i));
    const double lo2 = _mm_cvtsd_f64(_mm_min_sd(m, _mm_unpackhi_pd(m, m)));
    lo = lo2 < lo ? lo2 : lo;
#endif
    for (; i < C; i++) lo = l[i] < lo ? l[i] : lo;
    return lo;
}

static inline uint64_t rs_not_above(const double *l, Py_ssize_t C, double T) {
    uint64_t mask = 0;
    Py_ssize_t i = 0;
#ifdef __SSE2__
    const __m128d t = _mm_set1_pd(T);
    for (; i + 2 <= C; i += 2) mask |= (uint64_t)_mm_movemask_pd(_mm_cmpngt_pd(_mm_loadu_pd(l + i), t)) << i;
#endif
    for (; i < C; i++) mask |= (uint64_t)!(l[i] > T) << i;
    return mask;
}

/* the index of the lowest set bit of a non-zero mask */
static inline int rs_low_bit(uint64_t mask) {
#if defined(__GNUC__)
    return __builtin_ctzll(mask);
#else
    int i = 0;
    while (!(mask & 1u)) {
        mask >>= 1;
        i++;
    }
    return i;
#endif
}

static void rs_goal(double x, double y, double phi, const rs_plan *pl, int flip, int rep,
                    double *t_out, double *u_out, double *v_out, double *tot_out, Py_ssize_t stride,
                    double *min_out, double slack, double stop, double scale) {
    const double *prog = pl->prog;
    const Py_ssize_t C = pl->C, n0 = pl->n0;
    const int prune = slack >= 0.0;
    const double c = cos(phi), s = sin(phi);
    /* sin and cos of P = (phi, -phi, phi, -phi): libm's sin is odd and its cos even, bit for bit (glibc computes
     * both on |phi| and sets the sign), so those of -phi are -s and c */
    const double sn = -s, cn = c;
    double X[4], Y[4], zr[2][4], zi[2][4], r2[2][4], th[2][4];
    X[0] = X[1] = x;
    X[2] = X[3] = x * c + y * s;
    Y[0] = y;
    Y[1] = -y;
    Y[2] = x * s - y * c;
    Y[3] = -Y[2];
    for (int tr = 0; tr < 4; tr++) {
        const double sp = (tr & 1) ? sn : s, cp = (tr & 1) ? cn : c;
        zr[0][tr] = X[tr] - sp;
        zr[1][tr] = X[tr] + sp;
        zi[0][tr] = Y[tr] - 1.0 + cp;
        zi[1][tr] = Y[tr] - 1.0 - cp;
        for (int z = 0; z < 2; z++) r2[z][tr] = zr[z][tr] * zr[z][tr] + zi[z][tr] * zi[z][tr];
    }
    /* Computed once when first needed (as _solve computes them once per block), so a pruned candidate costs
     * no transcendental call: th (the arguments of zm, zp), LRL's a, the roots of the LRLR words. */
    int have_th[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};
#define RS_TH(z, tr) (have_th[z][tr] ? th[z][tr] : (have_th[z][tr] = 1, th[z][tr] = atan2(zi[z][tr], zr[z][tr])))
    /* per transform, for the other kinds: LRL's a (kind 1), the LRLR words' roots u1, u2 (kind 2) and u0 with its
     * clipped cosine cu0 (kind 3), and (pruning) the estimates of the arguments of zm (tha0) and zp (tha1) and of
     * kind 3's atan2(sin u0, cos u0 - 2) (a3), each computed once for a transform that has such candidates */
    double lrl_a[4], u1[4], u2[4], u0[4], tha0[4], tha1[4], a3[4];
    int have1[4] = {0, 0, 0, 0}, have2[4] = {0, 0, 0, 0}, known0[4] = {0, 0, 0, 0}, known1[4] = {0, 0, 0, 0};
    double uj[RS_MAXC], lbj[RS_MAXC]; /* by candidate number (rs_plan) */
    /* Pass 1: u, and (pruning) a lower bound of the total.  total = ((|t| + |v|) + n_u |u|) + const with
     * v = rep(alpha t + w), w = beta u + gamma phi + delta, alpha = +-1 (every program's), and t's rep
     * congruent to t mod 2 pi (rs_rep: up to its 1e-10 snap to 0), so |t| + |v| >= |v - alpha rep(t)| >= the
     * distance d(w) from w to the nearest multiple of 2 pi; with an estimate of t, |t| + |v| itself, less what
     * the estimate may be off (rs_tv_both, rs_tv_one).  1e-9 more comes off (far more than the snaps and the
     * rounding of both sides), so a candidate is skipped only when its total as computed is above the best total
     * so far plus slack.  A candidate whose u is NaN (no such word for this goal) has a NaN total, which no
     * minimum takes (fmin) and no caller reads: skipped.  The minimum does not depend on which other candidates
     * were computed. */
    {
        double r2f[8], zrf[8], zif[8];
        for (int z = 0; z < 2; z++)
            for (int tr = 0; tr < 4; tr++) {
                r2f[z * 4 + tr] = r2[z][tr];
                zrf[z * 4 + tr] = zr[z][tr];
                zif[z * 4 + tr] = zi[z][tr];
            }
        rs_straight_pass(pl, r2f, zrf, zif, phi, rep, uj, lbj);
    }
    /* the other kinds' u (and, pruning, bound; t's estimate from pass 2's formulas with rs_atan2_approx for
     * atan2, and for kind 3 sin u, cos u as sqrt(1 - c^2), c: c the clipped cosine whose acos u is, within
     * 2e-8 of libm's near c = +-1; et allows for each; 0 where an argument has no estimate, see
     * rs_atan2_approx) */
    for (Py_ssize_t i = 0; i < pl->n1; i++) {
        const double *q = prog + RS_W * pl->k1[i];
        const int kind = (int)q[0], tr = (int)q[1];
        double u, te, et = RS_ATAN_ERR;
        if (kind == 1) {
            if (!have1[tr]) {
                double qq = sqrt(r2[0][tr]) / 4.0;
                if (qq > 1.0 && qq < 1.0 + RS_DISC_EPS) qq = 1.0;
                lrl_a[tr] = qq > 1.0 ? NAN : 2.0 * asin(qq); /* (asin's NaN, without the call) */
                known0[tr] = prune && rs_arg_known(zi[0][tr], zr[0][tr]);
                tha0[tr] = known0[tr] ? rs_atan2_approx(zi[0][tr], zr[0][tr]) : 0.0;
                have1[tr] = 1;
            }
            u = q[9] * lrl_a[tr] + q[10];
            te = known0[tr] ? tha0[tr] + 0.5 * u + q[11] : 0.0;
        } else {
            if (!have2[tr]) {
                const double rr = sqrt(r2[1][tr]), ca = (20.0 - rr * rr) / 16.0;
                u1[tr] = rs_acos((2.0 + rr) / 4.0);
                u2[tr] = rs_acos((2.0 - rr) / 4.0);
                u0[tr] = rs_acos(ca);
                known1[tr] = prune && rs_arg_known(zi[1][tr], zr[1][tr]);
                if (known1[tr]) {
                    const double cu = ca < -1.0 ? -1.0 : (ca > 1.0 ? 1.0 : ca), su2 = 1.0 - cu * cu;
                    tha1[tr] = rs_atan2_approx(zi[1][tr], zr[1][tr]) - RS_HALF_PI;
                    a3[tr] = rs_atan2_approx(sqrt(su2 > 0.0 ? su2 : 0.0), cu - 2.0);
                } else {
                    tha1[tr] = a3[tr] = 0.0; /* (no estimate, or no bound wanted) */
                }
                have2[tr] = 1;
            }
            const int j = (int)q[9];
            if (kind == 2) {
                u = j == 0 ? u1[tr] : (j == 1 ? -u1[tr] : (j == 2 ? u2[tr] : -u2[tr]));
                te = known1[tr] ? u + tha1[tr] + (j < 2 ? RS_PI : 0.0) : 0.0;
            } else {
                u = j == 0 ? u0[tr] : -u0[tr];
                te = known1[tr] ? tha1[tr] + (u < 0.0 ? -a3[tr] : a3[tr]) : 0.0;
                et = 2.0 * RS_ATAN_ERR + 1e-7;
            }
        }
        uj[n0 + i] = u;
        if (prune) {
            if (u != u) {
                lbj[n0 + i] = INFINITY; /* never computed */
            } else {
                const double w = q[13] * u + q[14] * phi + q[15];
                const double tv = rep == 0 ? rs_tv_both(te, et, q[12], w) : rs_tv_one(te, et, w);
                lbj[n0 + i] = q[16] * fabs(u) + q[17] + tv - 1e-9;
            }
        }
    }
    /* Pass 2: t, v and the total of the candidates in ord (candidate numbers).  Not pruning: all, in program
     * order.  Pruning: the smallest bound's first; once its total is known, the others whose bound is not above
     * it plus slack, each skipped if its bound is above the best total so far plus slack. */
    Py_ssize_t ord[RS_MAXC], nord = 0;
    if (prune) {
        const double lo = rs_min(lbj, C);
        if (lo < INFINITY) { /* else no word reaches this goal: NaN */
            Py_ssize_t j = 0;
            while (lbj[j] != lo) j++;
            ord[0] = j; /* the first of the smallest */
            nord = 1;
        }
        if (t_out != NULL)
            for (Py_ssize_t k = 0; k < C; k++) tot_out[k * stride] = NAN; /* until computed */
    } else {
        for (Py_ssize_t k = 0; k < C; k++) ord[k] = pl->jk[k];
        nord = C;
    }
    double best = NAN;
    for (Py_ssize_t n = 0; n < nord; n++) {
        const Py_ssize_t j = ord[n], k = j < n0 ? pl->k0[j] : pl->k1[j - n0];
        if (prune && n > 0 && lbj[j] > best + slack) continue;
        const double *q = prog + RS_W * k;
        const int kind = (int)q[0], tr = (int)q[1];
        const double u = uj[j], n_u = q[16], cst = q[17];
        double t;
        if (kind == 0) {
            const int z = (int)q[2];
            t = RS_TH(z, tr) - atan2(q[4] + u * q[6], q[3] + u * q[5]);
        } else if (kind == 1) {
            t = RS_TH(0, tr) + 0.5 * u + q[11];
        } else {
            const double arg_w = RS_TH(1, tr) - RS_HALF_PI;
            if (kind == 2)
                t = u + arg_w + ((int)q[9] < 2 ? RS_PI : 0.0);
            else
                t = arg_w + atan2(sin(u), cos(u) - 2.0);
        }
        const double alpha = q[12], beta = q[13], gamma = q[14], delta = q[15];
        const double v = rs_rep(alpha * t + beta * u + gamma * phi + delta, rep);
        const double tt = rs_rep(t, rep);
        const double total = fabs(tt) + fabs(v) + n_u * fabs(u) + cst;
        if (t_out != NULL) {
            t_out[k * stride] = flip ? -tt : tt;
            u_out[k * stride] = flip ? -u : u;
            v_out[k * stride] = flip ? -v : v;
            tot_out[k * stride] = total;
        }
        best = fmin(best, total);
        if (t_out == NULL && scale * best <= stop) break;
        if (prune && n == 0) { /* the others a skip test could pass, in candidate order (C <= 64 bits) */
            const double T = best + slack;
            uint64_t mask = rs_not_above(lbj, C, T) & ~((uint64_t)1 << j);
            for (; mask != 0; mask &= mask - 1) ord[nord++] = rs_low_bit(mask);
        }
    }
    if (min_out != NULL) *min_out = best;
#undef RS_TH
}

static int rs_program(PyObject *o, Py_buffer *b, Py_ssize_t C) {
    if (C <= 0 || C > RS_MAXC) {
        PyErr_SetString(PyExc_ValueError, C <= 0 ? "rs: no candidates" : "rs: more than RS_MAXC (64) candidates");
        return -1;
    }
    return get_buffer(o, b, 8, RS_W * C, 0, "program");
}

static PyObject *rs_solve(PyObject *self, PyObject *args) {
    PyObject *o[8], *o_prog;
    Py_ssize_t n, C;
    int flip, rep;
    if (!PyArg_ParseTuple(args, "OOOnOnpiOOOO", &o[0], &o[1], &o[2], &n, &o_prog, &C, &flip, &rep, &o[3], &o[4],
                          &o[5], &o[6]))
        return NULL;
    Py_buffer b[8], pb;
    rs_plan pl;
    if (n < 0 || rs_program(o_prog, &pb, C) < 0) {
        if (n < 0) PyErr_SetString(PyExc_ValueError, "rs_solve: n < 0");
        return NULL;
    }
    int nb = 0;
    for (; nb < 7; nb++)
        if (get_buffer(o[nb], &b[nb], 8, nb < 3 ? n : C * n, nb >= 3, "rs_solve array") < 0) break;
    if (nb == 7) {
        const double *x = (const double *)b[0].buf, *y = (const double *)b[1].buf, *ph = (const double *)b[2].buf;
        rs_plan_init(&pl, (const double *)pb.buf, C);
        for (Py_ssize_t i = 0; i < n; i++) {
            const double xi = flip ? -x[i] : x[i], pi_ = flip ? -ph[i] : ph[i];
            rs_goal(xi, y[i], pi_, &pl, flip, rep, (double *)b[3].buf + i,
                    (double *)b[4].buf + i, (double *)b[5].buf + i, (double *)b[6].buf + i, n, NULL, -1.0, -INFINITY, 1.0);
        }
    }
    for (int i = nb - 1; i >= 0; i--) PyBuffer_Release(&b[i]);
    PyBuffer_Release(&pb);
    if (nb < 7) return NULL;
    Py_RETURN_NONE;
}

/* path_length from pose p (x, y, psi) to the goal: reeds_shepp._relative, then the minimum total * radius;
 * (loop) or, once that is known to be <= stop, some length <= stop (stop = -inf: always the minimum). */
static double rs_length_one(const double *p, double gx, double gy, double gp, double radius, const rs_plan *pl,
                            int flip, int rep, double stop) {
    const double c = cos(p[2]), sn = sin(p[2]);
    const double dx = gx - p[0], dy = gy - p[1];
    double x = (c * dx + sn * dy) / radius;
    const double y = (c * dy - sn * dx) / radius;
    double phi = np_remainder(gp - p[2] + RS_PI, RS_TWO_PI) - RS_PI;
    if (flip) {
        x = -x;
        phi = -phi;
    }
    double m;
    rs_goal(x, y, phi, pl, flip, rep, NULL, NULL, NULL, NULL, 0, &m, 0.0, stop, radius);
    return m * radius;
}

static PyObject *rs_lengths(PyObject *self, PyObject *args) {
    PyObject *o_poses, *o_prog, *o_out;
    Py_ssize_t n, C;
    double gx, gy, gp, radius;
    int flip, rep;
    if (!PyArg_ParseTuple(args, "OnddddOnpiO", &o_poses, &n, &gx, &gy, &gp, &radius, &o_prog, &C, &flip, &rep,
                          &o_out))
        return NULL;
    if (n < 0 || !(radius > 0.0) || rep < 0 || rep > 2) {
        PyErr_SetString(PyExc_ValueError, "rs_lengths: bad arguments");
        return NULL;
    }
    Py_buffer bp, bo, pb;
    if (rs_program(o_prog, &pb, C) < 0) return NULL;
    if (get_buffer(o_poses, &bp, 8, 3 * n, 0, "poses") < 0) {
        PyBuffer_Release(&pb);
        return NULL;
    }
    if (get_buffer(o_out, &bo, 8, n, 1, "out") < 0) {
        PyBuffer_Release(&bp);
        PyBuffer_Release(&pb);
        return NULL;
    }
    const double *p = (const double *)bp.buf;
    double *out = (double *)bo.buf;
    rs_plan pl;
    rs_plan_init(&pl, (const double *)pb.buf, C);
    for (Py_ssize_t i = 0; i < n; i++) out[i] = rs_length_one(p + 3 * i, gx, gy, gp, radius, &pl, flip, rep, -INFINITY);
    PyBuffer_Release(&bo);
    PyBuffer_Release(&bp);
    PyBuffer_Release(&pb);
    Py_RETURN_NONE;
}

/* =============================================================================================================
 * Analytic expansion ("shots", hastar_cli/planning/analytic.py): the shortest Reeds-Shepp / Dubins curve from
 * a popped pose to the goal and the planner's own collision check along it, in one call.
 *
 * ShotKernel(gx, gy, gpsi, radius, program, C, words, flip, rep, sign, step, speed_factor, footprint, field, nx,
 *            ny, res, inv_res, offsets)
 *   program, C, flip, rep: the candidate set as rs_solve takes it (reeds_shepp._CompiledSolver).
 *   words f64[SHOT_WORD_W*C]: per candidate its segments in driving order (reeds_shepp._Candidate.segments,
 *     the transforms applied): count, then per segment (letter +1 L / -1 R / 0 S, source 0 t / 1 u / 2 v, coef,
 *     const); a u-segment's value is coef * u + const.
 *   sign: the restriction's sign filter (0 both, +1 forward, -1 reverse).  step: the primitives' pose step (m).
 *   speed_factor: the largest speed of a checked body point per unit of rear-axle arc at the curve's curvature
 *     (with a margin), so two checked poses dS of arc apart have every point within dS * speed_factor.
 *   footprint: a FootprintKernel with set_box done (footprint mode), or None: the centerline mode on the
 *     Chebyshev field of the inflated map (chebyshev_field; 0 = occupied) of nx x ny cells of size res, cell of a
 *     point floor(coordinate * inv_res) (the primitives' centerline check), samples at offsets f64[m] along the
 *     heading (ascending, evenly spaced).
 *
 * path(x, y, psi) -> segments: reeds_shepp.shortest_path's choice, as ((curvature 1/m, signed length m,
 *   letter), ...): the candidates' t, u, v and totals from rs_goal (the compiled solver the module uses, same
 *   numbers), then among those within 1e-9 of the shortest (normalised) the first with the fewest segments,
 *   then the fewest cusps, after the same sign filter, zero-segment drop (|s| <= 1e-12) and merge.
 * check(x, y, psi, pieces) -> bool: every pose along the pieces ((curvature, signed length), ...) driven from
 *   (x, y, psi), at most step apart with every piece's end a pose (analytic.sampled_curve_free's poses: per
 *   piece n = max(1, ceil(|len| / step - 1e-9)) steps at np.linspace's arc values, each pose from the piece's
 *   start by geometry.vehicle.arc_poses' formula), passes the check (the start pose itself is not checked).
 * shot(x, y, psi) -> segments or None: path, then check; None when the curve collides.
 *
 * The order poses are tested in does not change the answer (the curve is free when every pose is), so it is
 * chosen to reject early: first every SHOT_STRIDE-th pose and the last, then the poses between them.  A pose
 * is not tested when an already tested one proves it free: the test returns a bound b on its clearance
 * (footprint: fp_pose_box's lower bound on the distance from the rectangle to every edge; centerline:
 * (d - 1 - 2e-6) res - h from the field value d at the cell of the centerline's midpoint, h the largest offset
 * from the midpoint), and a pose dS of arc away (either side) has every body point within dS * speed_factor
 * of where it is at the tested one.  Footprint: b - dS * speed_factor > thr + skip_margin proves it as in
 * branch_hits.  Centerline: b - dS * speed_factor > 0 means each of its samples is within
 * h + dS * speed_factor < (d - 1 - 1e-6) res of the tested pose's midpoint, so its computed cell coordinates
 * differ from the midpoint's by less than d - 1 in each axis (rounding is far below 1e-6 cell) and its cell is
 * within Chebyshev distance d - 2 of the midpoint's cell: free and on the grid (covering discs, above).  A
 * centerline pose not proven by its midpoint has every sample looked up, skipping the samples of the pose
 * that the previous lookup proves (first_hits' rule).
 * ============================================================================================================= */
#define SHOT_MAXSEG 5
#define SHOT_WORD_W (1 + 4 * SHOT_MAXSEG)
#define SHOT_STRIDE 8

typedef struct {
    PyObject_HEAD
    Py_buffer bufs[4]; /* program, words, offsets, field */
    int nbufs;
    const double *prog, *words;
    Py_ssize_t C;
    rs_plan plan; /* prog's */
    int flip, rep, sign;
    double gx, gy, gp, radius, step, per_m, need;
    double *t, *u, *v, *tot; /* scratch, C each */
    double *bound;           /* scratch: bounds of the first pass's poses */
    Py_ssize_t nbound;
    FootprintObject *fp; /* footprint mode (a reference is held), else NULL */
    const uint8_t *field;
    Py_ssize_t nx, ny, m;
    double res, inv_res, amid, half;
    const double *offs;
    Py_ssize_t skip[256];
    long long tested; /* poses tested, over the kernel's life (a diagnostic) */
} ShotObject;

typedef struct {
    double x, y, p, kappa, len, ds, S0;
    Py_ssize_t n, first;
} shot_piece;

static void Shot_dealloc(ShotObject *self) {
    for (int i = self->nbufs - 1; i >= 0; i--) PyBuffer_Release(&self->bufs[i]);
    PyMem_Free(self->t);
    PyMem_Free(self->bound);
    Py_XDECREF((PyObject *)self->fp);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int Shot_init(ShotObject *self, PyObject *args, PyObject *kwds) {
    PyObject *o_prog, *o_words, *o_fp, *o_field, *o_offs;
    if (self->nbufs || self->t != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "ShotKernel is already initialised");
        return -1;
    }
    if (!PyArg_ParseTuple(args, "ddddOnOiiiddOOnnddO", &self->gx, &self->gy, &self->gp, &self->radius, &o_prog,
                          &self->C, &o_words, &self->flip, &self->rep, &self->sign, &self->step, &self->per_m, &o_fp,
                          &o_field, &self->nx, &self->ny, &self->res, &self->inv_res, &o_offs))
        return -1;
    if (!(self->radius > 0.0) || !(self->step > 0.0) || !(self->per_m >= 1.0) || self->rep < 0 || self->rep > 2 ||
        self->sign < -1 || self->sign > 1) {
        PyErr_SetString(PyExc_ValueError, "ShotKernel: bad radius, step, speed factor or restriction");
        return -1;
    }
    if (rs_program(o_prog, &self->bufs[0], self->C) < 0) return -1;
    self->nbufs = 1;
    if (get_buffer(o_words, &self->bufs[1], 8, SHOT_WORD_W * self->C, 0, "words") < 0) return -1;
    self->nbufs = 2;
    self->prog = (const double *)self->bufs[0].buf;
    rs_plan_init(&self->plan, self->prog, self->C);
    self->words = (const double *)self->bufs[1].buf;
    for (Py_ssize_t k = 0; k < self->C; k++) {
        const double *w = self->words + SHOT_WORD_W * k;
        if (!(w[0] >= 1.0 && w[0] <= SHOT_MAXSEG)) {
            PyErr_SetString(PyExc_ValueError, "ShotKernel: a word has 1 to 5 segments");
            return -1;
        }
    }
    self->t = (double *)PyMem_Malloc(sizeof(double) * 4 * (size_t)self->C);
    if (self->t == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    self->u = self->t + self->C;
    self->v = self->u + self->C;
    self->tot = self->v + self->C;
    if (o_fp != Py_None) {
        if (!PyObject_TypeCheck(o_fp, &FootprintType) || !((FootprintObject *)o_fp)->nbufs ||
            !((FootprintObject *)o_fp)->have_box) {
            PyErr_SetString(PyExc_TypeError, "ShotKernel: footprint must be a FootprintKernel after set_box");
            return -1;
        }
        Py_INCREF(o_fp);
        self->fp = (FootprintObject *)o_fp;
        self->need = self->fp->thr + self->fp->skip_margin;
        return 0;
    }
    /* centerline */
    if (self->nx <= 0 || self->ny <= 0 || !(self->res > 0.0) || !(self->inv_res > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "ShotKernel: bad grid");
        return -1;
    }
    if (get_buffer(o_offs, &self->bufs[2], 8, 1, 0, "offsets") < 0) return -1;
    self->nbufs = 3;
    if (get_buffer(o_field, &self->bufs[3], 1, self->nx * self->ny, 0, "field") < 0) return -1;
    self->nbufs = 4;
    self->offs = (const double *)self->bufs[2].buf;
    self->m = self->bufs[2].len / 8;
    self->field = (const uint8_t *)self->bufs[3].buf;
    const double a0 = self->offs[0], a1 = self->offs[self->m - 1];
    double gap = 0.0;
    for (Py_ssize_t i = 0; i + 1 < self->m; i++) {
        const double g = self->offs[i + 1] - self->offs[i];
        if (!(g >= 0.0)) {
            PyErr_SetString(PyExc_ValueError, "ShotKernel: offsets must be ascending");
            return -1;
        }
        if (g > gap) gap = g;
    }
    self->amid = 0.5 * (a0 + a1);
    double h = 0.0;
    for (Py_ssize_t i = 0; i < self->m; i++) h = fmax(h, fabs(self->offs[i] - self->amid));
    self->half = h * (1.0 + 1e-12) + 1e-12;
    /* first_hits' skip table: after a sample at field value d, the next skip[d] samples of the pose are free */
    const double sc = fmax(gap, 1e-9) * self->inv_res * (1.0 + 1e-9) + 1e-12;
    for (int d = 0; d < 256; d++) {
        const double slack = (double)d - 1.0 - 2e-6;
        self->skip[d] = slack > 0.0 ? (Py_ssize_t)(slack / sc * (1.0 - 1e-12)) : 0;
    }
    self->need = 0.0;
    return 0;
}

/* Field value at the cell of (wx, wy), the primitives' centerline arithmetic; 0 (occupied) off the grid. */
static inline int shot_field(const ShotObject *k, double wx, double wy) {
    const double fx = exact_floor(wx * k->inv_res), fy = exact_floor(wy * k->inv_res);
    if (fx >= 0.0 && fx < (double)k->nx && fy >= 0.0 && fy < (double)k->ny)
        return k->field[(Py_ssize_t)fy * k->nx + (Py_ssize_t)fx];
    return 0;
}

/* 1 when the pose fails the check; else 0 with *bound (see the section's comment). */
static int shot_pose_hits(ShotObject *k, double px, double py, double p, double *bound) {
    const double c = cos(p), s = sin(p);
    k->tested++;
    if (k->fp != NULL) return fp_pose_box(k->fp, px, py, c, s, bound);
    if (!(fabs(px) < 1e15 && fabs(py) < 1e15)) return 1; /* (exact_floor's range) */
    const int dm = shot_field(k, px + c * k->amid, py + s * k->amid);
    *bound = ((double)dm - 1.0 - 2e-6) * k->res - k->half;
    if (*bound > 0.0) return 0;
    for (Py_ssize_t i = 0; i < k->m;) {
        const double a = k->offs[i];
        const int d = shot_field(k, px + c * a, py + s * a);
        if (d == 0) return 1;
        i += k->skip[d] + 1;
    }
    return 0;
}

/* geometry.vehicle.arc_poses for one arc value s from (x0, y0, p0) (np.sinc as numpy computes it) */
static inline void shot_arc(double x0, double y0, double p0, double kappa, double s, double *out) {
    const double half = 0.5 * kappa * s;
    const double xs = half / RS_PI;
    const double yy = RS_PI * (xs == 0.0 ? 1.0e-20 : xs);
    const double chord = s * (sin(yy) / yy);
    const double mid = p0 + half;
    out[0] = x0 + chord * cos(mid);
    out[1] = y0 + chord * sin(mid);
    out[2] = p0 + kappa * s;
}

/* pose g (0-based, after the start) of the curve: its pose and its arc from the start */
static inline void shot_pose(const shot_piece *pc, Py_ssize_t np_, Py_ssize_t g, double *out, double *S) {
    Py_ssize_t i = 0;
    while (i + 1 < np_ && g >= pc[i + 1].first) i++;
    const shot_piece *q = pc + i;
    const Py_ssize_t j = g - q->first + 1;
    const double s = j == q->n ? q->len : (double)j * q->ds + 0.0; /* np.linspace(0, len, n + 1)[j] */
    if (out != NULL) shot_arc(q->x, q->y, q->p, q->kappa, s, out);
    *S = q->S0 + fabs(s);
}

/* Lay out the pieces from (x, y, p): their start poses, steps, arcs; returns the number of poses (-1: error). */
static Py_ssize_t shot_layout(const ShotObject *k, double x, double y, double p, const double *kl, Py_ssize_t np_,
                              shot_piece *pc) {
    Py_ssize_t total = 0;
    double S = 0.0;
    for (Py_ssize_t i = 0; i < np_; i++) {
        const double kappa = kl[2 * i], len = kl[2 * i + 1];
        if (!isfinite(kappa) || !isfinite(len)) return -1;
        const double nn = ceil(fabs(len) / k->step - 1e-9);
        if (!(nn < 1e7)) return -1;
        const Py_ssize_t n = nn >= 1.0 ? (Py_ssize_t)nn : 1;
        pc[i] = (shot_piece){x, y, p, kappa, len, len / (double)n, S, n, total};
        double end[3];
        shot_arc(x, y, p, kappa, len, end);
        x = end[0];
        y = end[1];
        p = end[2];
        S += fabs(len);
        total += n;
    }
    return total;
}

/* 1 free, 0 collides, -1 error (set).  kl: np_ pieces (curvature, signed length). */
static int shot_check(ShotObject *k, double x, double y, double p, const double *kl, Py_ssize_t np_) {
    shot_piece pc[SHOT_MAXSEG];
    if (np_ > SHOT_MAXSEG) {
        PyErr_SetString(PyExc_ValueError, "ShotKernel: at most 5 pieces");
        return -1;
    }
    const Py_ssize_t N = shot_layout(k, x, y, p, kl, np_, pc);
    if (N < 0) {
        PyErr_SetString(PyExc_ValueError, "ShotKernel: bad pieces");
        return -1;
    }
    if (N == 0) return 1;
    /* first pass: poses SHOT_STRIDE-1, 2 SHOT_STRIDE-1, ... and the last (index i of the pass: pose pass1(i)) */
    const Py_ssize_t n1 = (N + SHOT_STRIDE - 1) / SHOT_STRIDE;
    if (n1 > k->nbound) {
        double *b = (double *)PyMem_Realloc(k->bound, sizeof(double) * (size_t)n1);
        if (b == NULL) {
            PyErr_NoMemory();
            return -1;
        }
        k->bound = b;
        k->nbound = n1;
    }
    double *bd = k->bound;
    const double need = k->need, f = k->per_m;
    double pose[3], Sa = 0.0, ba = -INFINITY;
    for (Py_ssize_t i = 0; i < n1; i++) {
        const Py_ssize_t g = i + 1 < n1 ? (i + 1) * SHOT_STRIDE - 1 : N - 1;
        double S;
        shot_pose(pc, np_, g, NULL, &S);
        const double derived = ba - (S - Sa) * f;
        if (derived > need) {
            bd[i] = derived;
            continue;
        }
        shot_pose(pc, np_, g, pose, &S);
        if (shot_pose_hits(k, pose[0], pose[1], pose[2], &bd[i])) return 0;
        Sa = S;
        ba = bd[i];
    }
    /* second pass: the poses between, each proven by its nearest tested neighbours or tested */
    for (Py_ssize_t i = 0; i < n1; i++) {
        const Py_ssize_t hi = i + 1 < n1 ? (i + 1) * SHOT_STRIDE - 1 : N - 1, lo = i * SHOT_STRIDE - 1;
        double SL = 0.0, SR, bL = -INFINITY;
        const double bR = bd[i];
        shot_pose(pc, np_, hi, NULL, &SR);
        if (lo >= 0) {
            shot_pose(pc, np_, lo, NULL, &SL);
            bL = bd[i - 1];
        }
        for (Py_ssize_t g = lo + 1; g < hi; g++) {
            double S;
            shot_pose(pc, np_, g, NULL, &S);
            if (bL - (S - SL) * f > need || bR - (SR - S) * f > need) continue;
            shot_pose(pc, np_, g, pose, &S);
            double b;
            if (shot_pose_hits(k, pose[0], pose[1], pose[2], &b)) return 0;
            SL = S;
            bL = b;
        }
    }
    return 1;
}

/* reeds_shepp._Candidate.segments for candidate c: (letter, normalised signed length), returns the count */
static int shot_segments(const ShotObject *k, Py_ssize_t c, double seg[SHOT_MAXSEG][2]) {
    const double *w = k->words + SHOT_WORD_W * c;
    const int n = (int)w[0];
    int out = 0;
    for (int i = 0; i < n; i++) {
        const double *q = w + 1 + 4 * i;
        const int src = (int)q[1];
        double x = src == 0 ? k->t[c] : (src == 2 ? k->v[c] : q[2] * k->u[c] + q[3]);
        if (k->sign != 0 && !((double)k->sign * x > 0.0)) x = 0.0; /* the wrong sign (within eps) is zero */
        if (!(fabs(x) > 1e-12)) continue;                            /* _ZERO_SEG */
        if (out > 0 && seg[out - 1][0] == q[0] && (seg[out - 1][1] > 0.0) == (x > 0.0)) {
            seg[out - 1][1] = seg[out - 1][1] + x; /* _merge */
        } else {
            seg[out][0] = q[0];
            seg[out][1] = x;
            out++;
        }
    }
    return out;
}

/* shortest_path's segments from (x, y, p): kl (curvature, signed length) and letters; returns the count. */
static int shot_path(ShotObject *k, double x, double y, double p, double *kl, double *letters) {
    const double c = cos(p), sn = sin(p);
    const double dx = k->gx - x, dy = k->gy - y;
    double X = (c * dx + sn * dy) / k->radius;
    const double Y = (c * dy - sn * dx) / k->radius;
    double phi = np_remainder(k->gp - p + RS_PI, RS_TWO_PI) - RS_PI;
    if (k->flip) {
        X = -X;
        phi = -phi;
    }
    rs_goal(X, Y, phi, &k->plan, k->flip, k->rep, k->t, k->u, k->v, k->tot, 1, NULL, 1e-9, -INFINITY, 1.0);
    double lo = NAN;
    for (Py_ssize_t i = 0; i < k->C; i++) lo = fmin(lo, k->tot[i]); /* np.nanmin */
    int best_n = -1, best_cusps = 0;
    double best[SHOT_MAXSEG][2];
    for (Py_ssize_t i = 0; i < k->C; i++) {
        if (!(k->tot[i] <= lo + 1e-9)) continue;
        double seg[SHOT_MAXSEG][2];
        const int n = shot_segments(k, i, seg);
        int cusps = 0;
        for (int j = 0; j + 1 < n; j++) cusps += (seg[j][1] > 0.0) != (seg[j + 1][1] > 0.0);
        if (best_n < 0 || n < best_n || (n == best_n && cusps < best_cusps)) {
            best_n = n;
            best_cusps = cusps;
            memcpy(best, seg, sizeof(seg));
        }
    }
    if (best_n < 0) return -1;
    for (int j = 0; j < best_n; j++) {
        letters[j] = best[j][0];
        kl[2 * j] = best[j][0] / k->radius;
        kl[2 * j + 1] = best[j][1] * k->radius;
    }
    return best_n;
}

static int shot_args(PyObject *const *args, Py_ssize_t nargs, Py_ssize_t want, double *v) {
    if (nargs != want) {
        PyErr_Format(PyExc_TypeError, "ShotKernel: expected %zd arguments", want);
        return -1;
    }
    for (int i = 0; i < 3; i++) {
        v[i] = PyFloat_AsDouble(args[i]);
        if (v[i] == -1.0 && PyErr_Occurred()) return -1;
    }
    return 0;
}

static PyObject *shot_tuple(const double *kl, const double *letters, int n) {
    PyObject *out = PyTuple_New(n);
    for (int j = 0; out != NULL && j < n; j++) {
        PyObject *item = Py_BuildValue("(ddi)", kl[2 * j], kl[2 * j + 1], (int)letters[j]);
        if (item == NULL) {
            Py_CLEAR(out);
            break;
        }
        PyTuple_SET_ITEM(out, j, item);
    }
    return out;
}

static PyObject *Shot_path(ShotObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double v[3], kl[2 * SHOT_MAXSEG], letters[SHOT_MAXSEG];
    if (shot_args(args, nargs, 3, v) < 0) return NULL;
    const int n = shot_path(self, v[0], v[1], v[2], kl, letters);
    if (n < 0) {
        PyErr_SetString(PyExc_ArithmeticError, "ShotKernel: no candidate has a length");
        return NULL;
    }
    return shot_tuple(kl, letters, n);
}

static PyObject *Shot_shot(ShotObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double v[3], kl[2 * SHOT_MAXSEG], letters[SHOT_MAXSEG];
    if (shot_args(args, nargs, 3, v) < 0) return NULL;
    const int n = shot_path(self, v[0], v[1], v[2], kl, letters);
    if (n < 0) {
        PyErr_SetString(PyExc_ArithmeticError, "ShotKernel: no candidate has a length");
        return NULL;
    }
    const int free = shot_check(self, v[0], v[1], v[2], kl, n);
    if (free < 0) return NULL;
    if (!free) Py_RETURN_NONE;
    return shot_tuple(kl, letters, n);
}

static PyObject *Shot_check(ShotObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double v[3], kl[2 * SHOT_MAXSEG];
    if (shot_args(args, nargs, 4, v) < 0) return NULL;
    PyObject *seq = PySequence_Fast(args[3], "ShotKernel.check: pieces must be a sequence");
    if (seq == NULL) return NULL;
    const Py_ssize_t np_ = PySequence_Fast_GET_SIZE(seq);
    if (np_ > SHOT_MAXSEG) {
        Py_DECREF(seq);
        PyErr_SetString(PyExc_ValueError, "ShotKernel.check: at most 5 pieces");
        return NULL;
    }
    for (Py_ssize_t i = 0; i < np_; i++) {
        if (!PyArg_ParseTuple(PySequence_Fast_GET_ITEM(seq, i), "dd", &kl[2 * i], &kl[2 * i + 1])) {
            Py_DECREF(seq);
            return NULL;
        }
    }
    Py_DECREF(seq);
    const int free = shot_check(self, v[0], v[1], v[2], kl, np_);
    if (free < 0) return NULL;
    return PyBool_FromLong(free);
}

static PyObject *Shot_tested(ShotObject *self, void *closure) { return PyLong_FromLongLong(self->tested); }

static PyGetSetDef Shot_getset[] = {
    {"tested", (getter)Shot_tested, NULL, "poses tested so far (the others were proven free by a neighbour)", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

static PyMethodDef Shot_methods[] = {
    {"shot", (PyCFunction)(void (*)(void))Shot_shot, METH_FASTCALL,
     "shot(x, y, psi) -> segments ((curvature, length, letter), ...) of the shortest curve, or None if it collides"},
    {"path", (PyCFunction)(void (*)(void))Shot_path, METH_FASTCALL,
     "path(x, y, psi) -> the shortest curve's segments, unchecked"},
    {"check", (PyCFunction)(void (*)(void))Shot_check, METH_FASTCALL,
     "check(x, y, psi, pieces) -> bool: every pose along the pieces passes"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject ShotType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hastar_cli.native._kernels.ShotKernel",
    .tp_basicsize = sizeof(ShotObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Analytic expansion: the shortest Reeds-Shepp / Dubins curve to the goal and its collision check.",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Shot_init,
    .tp_dealloc = (destructor)Shot_dealloc,
    .tp_methods = Shot_methods,
    .tp_getset = Shot_getset,
};

/* Adds ShotKernel to the module (called from PyInit__kernels). */
static int shots_register(PyObject *m) {
    if (PyType_Ready(&ShotType) < 0) return -1;
    Py_INCREF(&ShotType);
    if (PyModule_AddObject(m, "ShotKernel", (PyObject *)&ShotType) < 0) {
        Py_DECREF(&ShotType);
        return -1;
    }
    return 0;
}
/* ============================================================================== end of analytic expansion == */

/* ===== mapfast: EdgeIndex's bucket lists ================================================================== */

/*
 * edge_buckets(a: f64[2*ne], b: f64[2*ne], ne, nbx, nby, bucket, radius, slack) -> (width, bytearray)
 * EdgeIndex's table, int64[nbx * nby, width] row-major: row iy * nbx + ix lists, ascending, every edge within
 * `radius` of the bucket centre ((ix + 0.5) bucket, (iy + 0.5) bucket), with footprint.point_segment_distance's
 * arithmetic (fp_point_segment), padded with ne (the dummy edge); width = max(1, the longest list).  Only the
 * buckets whose centre lies in an edge's bounding box grown by `slack` (>= radius, grown against rounding) are
 * measured: a centre within radius of an edge lies there.  Edges are visited in ascending order, so each
 * bucket's list comes out sorted (a counting sort of the (bucket, edge) pairs).
 */
static PyObject *edge_buckets(PyObject *self, PyObject *args) {
    PyObject *o_a, *o_b;
    Py_ssize_t ne, nbx, nby;
    double bucket, radius, slack;
    if (!PyArg_ParseTuple(args, "OOnnnddd", &o_a, &o_b, &ne, &nbx, &nby, &bucket, &radius, &slack)) return NULL;
    if (ne < 0 || nbx <= 0 || nby <= 0 || !(bucket > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "edge_buckets: bad sizes");
        return NULL;
    }
    Py_buffer ba, bb;
    if (get_buffer(o_a, &ba, 8, 2 * ne, 0, "a") < 0) return NULL;
    if (get_buffer(o_b, &bb, 8, 2 * ne, 0, "b") < 0) {
        PyBuffer_Release(&ba);
        return NULL;
    }
    const double *a = (const double *)ba.buf, *e = (const double *)bb.buf;
    const Py_ssize_t nb = nbx * nby;
    size_t n = 0, cap = 1024;
    int64_t *pairs = (int64_t *)malloc(sizeof(int64_t) * 2 * cap);
    Py_ssize_t *count = (Py_ssize_t *)calloc((size_t)nb, sizeof(Py_ssize_t));
    int nomem = pairs == NULL || count == NULL;
    for (Py_ssize_t k = 0; k < ne && !nomem; k++) {
        const double ax = a[2 * k], ay = a[2 * k + 1], bx = e[2 * k], by = e[2 * k + 1];
        const double x0 = (ax < bx ? ax : bx) - slack, x1 = (ax > bx ? ax : bx) + slack;
        const double y0 = (ay < by ? ay : by) - slack, y1 = (ay > by ? ay : by) + slack;
        /* centres (i + 0.5) bucket in [x0, x1], with a bucket more each way */
        Py_ssize_t i0 = 0, i1 = nbx - 1, j0 = 0, j1 = nby - 1;
        if (x0 == x0 && x1 == x1 && y0 == y0 && y1 == y1) { /* (always: the vertices are finite) */
            const double fi0 = floor(x0 / bucket - 0.5) - 1.0, fi1 = ceil(x1 / bucket - 0.5) + 1.0;
            const double fj0 = floor(y0 / bucket - 0.5) - 1.0, fj1 = ceil(y1 / bucket - 0.5) + 1.0;
            if (fi0 > 0.0) i0 = fi0 < (double)nbx ? (Py_ssize_t)fi0 : nbx;
            if (fj0 > 0.0) j0 = fj0 < (double)nby ? (Py_ssize_t)fj0 : nby;
            if (fi1 < (double)(nbx - 1)) i1 = fi1 > -1.0 ? (Py_ssize_t)fi1 : -1;
            if (fj1 < (double)(nby - 1)) j1 = fj1 > -1.0 ? (Py_ssize_t)fj1 : -1;
        }
        for (Py_ssize_t iy = j0; iy <= j1 && !nomem; iy++) {
            const double cy = ((double)iy + 0.5) * bucket;
            for (Py_ssize_t ix = i0; ix <= i1; ix++) {
                const double cx = ((double)ix + 0.5) * bucket;
                if (!(fp_point_segment(cx, cy, ax, ay, bx, by) <= radius)) continue;
                if (n == cap) {
                    int64_t *grown = (int64_t *)realloc(pairs, sizeof(int64_t) * 4 * cap);
                    if (grown == NULL) { nomem = 1; break; }
                    pairs = grown;
                    cap *= 2;
                }
                const Py_ssize_t id = iy * nbx + ix;
                pairs[2 * n] = (int64_t)id;
                pairs[2 * n + 1] = (int64_t)k;
                count[id]++;
                n++;
            }
        }
    }
    PyBuffer_Release(&bb);
    PyBuffer_Release(&ba);
    PyObject *table = NULL;
    Py_ssize_t width = 1;
    if (!nomem) {
        for (Py_ssize_t i = 0; i < nb; i++) width = count[i] > width ? count[i] : width;
        table = PyByteArray_FromStringAndSize(NULL, (Py_ssize_t)sizeof(int64_t) * nb * width);
    }
    if (table != NULL) {
        int64_t *t = (int64_t *)PyByteArray_AS_STRING(table);
        for (Py_ssize_t i = 0; i < nb * width; i++) t[i] = (int64_t)ne;
        memset(count, 0, sizeof(Py_ssize_t) * (size_t)nb);
        for (size_t q = 0; q < n; q++) {
            const Py_ssize_t id = (Py_ssize_t)pairs[2 * q];
            t[id * width + count[id]++] = pairs[2 * q + 1];
        }
    }
    free(pairs);
    free(count);
    if (nomem) return PyErr_NoMemory();
    if (table == NULL) return NULL;
    PyObject *res = Py_BuildValue("(nN)", width, table);
    return res;
}

/* ===== end mapfast (edge_buckets) =========================================================================== */

/* ===== mapfast: map building (continued) ================================================================== */

/*
 * coarse_free(clearance: f64[ny*nx], ny, nx, k, add, need, out: uint8[cy*cx]), cy = ceil(ny / k), cx = ceil(nx / k)
 * out[I, J] = 1 when some fine cell (iy, ix) of the k x k block (I, J) has clearance + add > need, else 0
 * (HolonomicHeuristic's coarse grid: the numpy code pads, compares and reduces the same sums).  A block stops at
 * its first such cell, so open ground costs about one read per block.
 */
static PyObject *coarse_free(PyObject *self, PyObject *args) {
    PyObject *o_cl, *o_out;
    Py_ssize_t ny, nx, k;
    double add, need;
    if (!PyArg_ParseTuple(args, "OnnnddO", &o_cl, &ny, &nx, &k, &add, &need, &o_out)) return NULL;
    if (ny <= 0 || nx <= 0 || k <= 0) {
        PyErr_SetString(PyExc_ValueError, "coarse_free: bad sizes");
        return NULL;
    }
    const Py_ssize_t cy = (ny + k - 1) / k, cx = (nx + k - 1) / k;
    Py_buffer cb, ob;
    if (get_buffer(o_cl, &cb, 8, ny * nx, 0, "clearance") < 0) return NULL;
    if (get_buffer(o_out, &ob, 1, cy * cx, 1, "out") < 0) {
        PyBuffer_Release(&cb);
        return NULL;
    }
    const double *c = (const double *)cb.buf;
    uint8_t *out = (uint8_t *)ob.buf;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t I = 0; I < cy; I++) {
        const Py_ssize_t y0 = I * k, y1 = (y0 + k < ny) ? y0 + k : ny;
        for (Py_ssize_t J = 0; J < cx; J++) {
            const Py_ssize_t x0 = J * k, x1 = (x0 + k < nx) ? x0 + k : nx;
            uint8_t f = 0;
            for (Py_ssize_t iy = y0; iy < y1 && !f; iy++) {
                const double *row = c + iy * nx;
                for (Py_ssize_t ix = x0; ix < x1; ix++)
                    if (row[ix] + add > need) {
                        f = 1;
                        break;
                    }
            }
            out[I * cx + J] = f;
        }
    }
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&ob);
    PyBuffer_Release(&cb);
    Py_RETURN_NONE;
}

/*
 * bounds_clearance(dx: f64[nx], dy: f64[ny], out: f64[ny*nx]): out[i, j] = min(dy[i], dx[j]), as
 * np.minimum(dy[:, None], dx[None, :]) (no NaN comes in: these are distances to the bounds), in a loop the
 * compiler vectorises; numpy's broadcast minimum runs at a third of the speed.
 */
static PyObject *bounds_clearance(PyObject *self, PyObject *args) {
    PyObject *o_dx, *o_dy, *o_out;
    if (!PyArg_ParseTuple(args, "OOO", &o_dx, &o_dy, &o_out)) return NULL;
    Py_buffer bx, by, bo;
    if (get_buffer(o_dx, &bx, 8, -1, 0, "dx") < 0) return NULL;
    if (get_buffer(o_dy, &by, 8, -1, 0, "dy") < 0) {
        PyBuffer_Release(&bx);
        return NULL;
    }
    const Py_ssize_t nx = bx.len / 8, ny = by.len / 8;
    if (get_buffer(o_out, &bo, 8, nx * ny, 1, "out") < 0) {
        PyBuffer_Release(&by);
        PyBuffer_Release(&bx);
        return NULL;
    }
    const double *dx = (const double *)bx.buf, *dy = (const double *)by.buf;
    double *out = (double *)bo.buf;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t i = 0; i < ny; i++) {
        const double y = dy[i];
        double *row = out + i * nx;
        for (Py_ssize_t j = 0; j < nx; j++) row[j] = y < dx[j] ? y : dx[j];
    }
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&bo);
    PyBuffer_Release(&by);
    PyBuffer_Release(&bx);
    Py_RETURN_NONE;
}

/* ===== end mapfast ========================================================================================== */

/* A binary min-heap of (distance, cell) for LengthHeuristic's lazy Dijkstra (lazy deletion: a cell may be
 * pushed more than once; the first pop settles it). */
typedef struct { double d; int64_t v; } dj_item;

static void dj_push(dj_item *h, size_t *n, dj_item it) {
    size_t i = (*n)++;
    while (i > 0) {
        size_t p = (i - 1) / 2;
        if (h[p].d <= it.d) break;
        h[i] = h[p];
        i = p;
    }
    h[i] = it;
}

/* The top, removed: its hole goes down to a leaf along the smaller children (one comparison a level), then the
 * last item climbs from there (rarely far) -- the same heap order as sifting the last item down from the top. */
static dj_item dj_pop(dj_item *h, size_t *n) {
    const dj_item top = h[0];
    const size_t N = --(*n);
    if (N == 0) return top;
    const dj_item last = h[N];
    size_t i = 0;
    for (;;) {
        const size_t l = 2 * i + 1;
        if (l >= N) break;
        const size_t m = (l + 1 < N && h[l + 1].d < h[l].d) ? l + 1 : l;
        h[i] = h[m];
        i = m;
    }
    while (i > 0) {
        const size_t p = (i - 1) / 2;
        if (h[p].d <= last.d) break;
        h[i] = h[p];
        i = p;
    }
    h[i] = last;
    return top;
}

static inline double np_maximum(double a, double b) { return (a >= b || a != a) ? a : b; }


/*
 * LengthHeuristic(rs, grid, weight): the planner's length heuristic for one pose at a time (value(x, y, psi),
 * the search's Heuristic interface), weight * max(curve length, obstacle distance).
 *
 * rs: None or (gx, gy, gpsi, radius, program, C, flip, rep): the shortest Reeds-Shepp / Dubins length to the
 *     goal, obstacles ignored (rs_length_one).
 * grid: None or (clearance f64[ny*nx], ny, nx, k, add, need, cell, source, scale, offset): the shortest
 *     distance from the pose's cell to the goal's (source) over free cells, 16-connected (the 8 neighbours, and
 *     the knight moves (2, 1) whose two middle cells are free too), each move costing its length; the value is
 *     max(0, d * scale - offset).  The cells are the k x k blocks of the fine clearance grid (cy = ceil(ny / k),
 *     cx = ceil(nx / k)); a block is free when one of its fine cells has clearance + add > need (coarse_free's
 *     rule), the source always.  Everything is computed lazily: a search from the goal runs only until the
 *     cell asked for is settled (length_grid_distance), and a block is tested when that search first looks
 *     at it, so a plan pays for the part of the map its search visits.  Off the grid, or unreachable: +inf.
 *     Two more numbers (shift_d, shift_f), optional: the grid part of a pose is measured at the point shift_d
 *     ahead of it along its heading and divided by shift_f >= 1 (heuristics.ShiftedHeuristic).
 */
/* the grid's 16 moves: the 8 neighbours, then the knight moves (2, 1) */
static const int length_moves[16][2] = {{1, 0},  {-1, 0}, {0, 1},  {0, -1}, {1, 1},  {1, -1}, {-1, 1}, {-1, -1},
                                        {2, 1},  {2, -1}, {-2, 1}, {-2, -1}, {1, 2}, {1, -2}, {-1, 2}, {-1, -2}};

typedef struct {
    PyObject_HEAD
    int use_rs, use_grid;
    double gx, gy, gp, radius;
    double *prog;
    Py_ssize_t C;
    rs_plan plan; /* prog's */
    int flip, rep;
    double cell, scale, offset, weight;
    Py_ssize_t cy, cx;
    uint8_t *free, *done; /* free: 0 not tested yet, 1 free, 2 blocked */
    Py_buffer clb;        /* the fine clearance grid (held while the object lives) */
    const double *cl;
    Py_ssize_t ny, nx, k;
    double add, need;
    double *dist;
    dj_item *heap;
    size_t hn, hcap;
    Py_ssize_t settled;
    double last_curve; /* (loop) the Reeds-Shepp length of the last value() call, -inf when not known exactly */
    Py_ssize_t tx, ty; /* the cell the lazy search is aimed at (the first asked for); tx < 0: not yet */
    double shift_d, shift_f; /* the grid part measured shift_d ahead along the heading, divided by shift_f */
    Py_ssize_t off[16], mid1[16], mid2[16]; /* the 16 moves as index offsets; a knight move's two middle cells */
} LengthObject;

static void Length_dealloc(LengthObject *self) {
    PyMem_Free(self->prog);
    PyMem_Free(self->free);
    if (self->cl != NULL) PyBuffer_Release(&self->clb);
    PyMem_Free(self->done);
    PyMem_Free(self->dist);
    PyMem_Free(self->heap);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int Length_init(LengthObject *self, PyObject *args, PyObject *kwds) {
    PyObject *o_rs, *o_grid;
    double w;
    if (self->prog != NULL || self->free != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "LengthHeuristic is already initialised");
        return -1;
    }
    if (!PyArg_ParseTuple(args, "OOd", &o_rs, &o_grid, &w)) return -1;
    self->weight = w;
    self->last_curve = -INFINITY;
    self->tx = self->ty = -1;
    self->use_rs = o_rs != Py_None;
    self->use_grid = o_grid != Py_None;
    if (!self->use_rs && !self->use_grid) {
        PyErr_SetString(PyExc_ValueError, "LengthHeuristic: nothing to compute");
        return -1;
    }
    if (self->use_rs) {
        PyObject *o_prog;
        if (!PyArg_ParseTuple(o_rs, "ddddOnpi", &self->gx, &self->gy, &self->gp, &self->radius, &o_prog, &self->C,
                              &self->flip, &self->rep))
            return -1;
        if (!(self->radius > 0.0) || self->rep < 0 || self->rep > 2) {
            PyErr_SetString(PyExc_ValueError, "LengthHeuristic: bad Reeds-Shepp arguments");
            return -1;
        }
        Py_buffer pb;
        if (rs_program(o_prog, &pb, self->C) < 0) return -1;
        self->prog = (double *)PyMem_Malloc(sizeof(double) * RS_W * (size_t)self->C);
        if (self->prog == NULL) {
            PyBuffer_Release(&pb);
            PyErr_NoMemory();
            return -1;
        }
        memcpy(self->prog, pb.buf, sizeof(double) * RS_W * (size_t)self->C);
        rs_plan_init(&self->plan, self->prog, self->C);
        PyBuffer_Release(&pb);
    }
    if (self->use_grid) {
        PyObject *o_cl;
        Py_ssize_t source;
        self->shift_d = 0.0;
        self->shift_f = 1.0;
        if (!PyArg_ParseTuple(o_grid, "Onnndddndd|dd", &o_cl, &self->ny, &self->nx, &self->k, &self->add, &self->need,
                              &self->cell, &source, &self->scale, &self->offset, &self->shift_d, &self->shift_f))
            return -1;
        if (self->ny <= 0 || self->nx <= 0 || self->k <= 0 || !(self->cell > 0.0) || !(self->shift_f >= 1.0) ||
            !isfinite(self->shift_d)) {
            PyErr_SetString(PyExc_ValueError, "LengthHeuristic: bad grid arguments");
            return -1;
        }
        self->cy = (self->ny + self->k - 1) / self->k;
        self->cx = (self->nx + self->k - 1) / self->k;
        for (int m = 0; m < 16; m++) {
            const int dx = length_moves[m][0], dy = length_moves[m][1];
            self->off[m] = dy * self->cx + dx;
            if (m >= 8) { /* the two cells the move passes between its ends */
                const int ax = abs(dx) == 2, sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
                self->mid1[m] = (ax ? 0 : sy) * self->cx + (ax ? sx : 0);
                self->mid2[m] = (ax ? dy : sy) * self->cx + (ax ? sx : dx);
            }
        }
        const Py_ssize_t n = self->cy * self->cx;
        if (source < 0 || source >= n) {
            PyErr_SetString(PyExc_ValueError, "LengthHeuristic: the source is off the grid");
            return -1;
        }
        if (get_buffer(o_cl, &self->clb, 8, self->ny * self->nx, 0, "clearance") < 0) return -1;
        self->cl = (const double *)self->clb.buf;
        self->free = (uint8_t *)PyMem_Calloc((size_t)n, 1);
        self->done = (uint8_t *)PyMem_Calloc((size_t)n, 1);
        self->dist = (double *)PyMem_Malloc(sizeof(double) * (size_t)n);
        self->hcap = 1024;
        self->heap = (dj_item *)PyMem_Malloc(sizeof(dj_item) * self->hcap);
        if (self->free == NULL || self->done == NULL || self->dist == NULL || self->heap == NULL) {
            PyErr_NoMemory();
            return -1;
        }
        for (Py_ssize_t i = 0; i < n; i++) self->dist[i] = INFINITY;
        self->free[source] = 1;
        self->dist[source] = 0.0;
        dj_item s = {0.0, (int64_t)source};
        dj_push(self->heap, &self->hn, s);
    }
    return 0;
}

/* Coarse cell v is free (coarse_free's rule on its k x k block, tested once and remembered). */
static inline int length_free(LengthObject *k, Py_ssize_t v) {
    if (k->free[v] == 0) {
        const Py_ssize_t I = v / k->cx, J = v % k->cx, K = k->k;
        const Py_ssize_t y0 = I * K, y1 = y0 + K < k->ny ? y0 + K : k->ny;
        const Py_ssize_t x0 = J * K, x1 = x0 + K < k->nx ? x0 + K : k->nx;
        uint8_t f = 2;
        for (Py_ssize_t iy = y0; iy < y1 && f == 2; iy++) {
            const double *row = k->cl + iy * k->nx;
            for (Py_ssize_t ix = x0; ix < x1; ix++)
                if (row[ix] + k->add > k->need) {
                    f = 1;
                    break;
                }
        }
        k->free[v] = f;
    }
    return k->free[v] == 1;
}

/* The lazy search's estimate of the distance from cell v to the target cell: the straight line between their
 * centres, less a relative 1e-9.  The moves cost their lengths, so it never exceeds a move's cost plus the
 * estimate at the move's far end, by at least 1e-9 of the move (far above the rounding of these sums). */
static inline double length_aim(const LengthObject *k, Py_ssize_t v) {
    const double dx = (double)(v % k->cx - k->tx), dy = (double)(v / k->cx - k->ty);
    return sqrt(dx * dx + dy * dy) * k->cell * (1.0 - 1e-9);
}

/* Settle cells until cell i is (or the queue runs dry): its distance, +inf when unreachable.
 * An A* search from the goal's cell aimed at the first cell asked for (the search's start: the cells it asks for
 * later lie mostly between the two), queued by distance + length_aim: that estimate is consistent, so a cell's
 * distance is final when it is settled, as in Dijkstra's search, and a cell asked for later is settled by going
 * on.  It settles the cells near the straight line to the target first instead of a whole disc around the goal. */
static double length_grid_distance(LengthObject *k, Py_ssize_t i) {
    const int(*mv)[2] = length_moves;
    const double axis = k->cell, diag = k->cell * sqrt(2.0), knight = k->cell * sqrt(5.0);
    const Py_ssize_t cx = k->cx, cy = k->cy;
    if (k->tx < 0 && !k->done[i]) { /* aim at this cell: the queued cells' keys get its estimate */
        k->tx = i % cx;
        k->ty = i / cx;
        for (size_t j = 0; j < k->hn; j++) k->heap[j].d = k->dist[k->heap[j].v] + length_aim(k, (Py_ssize_t)k->heap[j].v);
        for (size_t j = k->hn; j-- > 0;) { /* heapify (sift each parent down) */
            size_t a = j;
            const dj_item it = k->heap[a];
            for (;;) {
                size_t l = 2 * a + 1, r = l + 1, m = a;
                double md = it.d;
                if (l < k->hn && k->heap[l].d < md) { m = l; md = k->heap[l].d; }
                if (r < k->hn && k->heap[r].d < md) m = r;
                if (m == a) break;
                k->heap[a] = k->heap[m];
                a = m;
            }
            k->heap[a] = it;
        }
    }
    while (!k->done[i] && k->hn > 0) {
        const dj_item it = dj_pop(k->heap, &k->hn);
        const Py_ssize_t u = (Py_ssize_t)it.v;
        if (k->done[u]) continue;
        k->done[u] = 1;
        k->settled++;
        const double du = k->dist[u];
        const Py_ssize_t ux = u % cx, uy = u / cx;
        const int inside = ux >= 2 && ux + 2 < cx && uy >= 2 && uy + 2 < cy; /* every move stays on the grid */
        for (int m = 0; m < 16; m++) {
            if (!inside) {
                const Py_ssize_t vx = ux + mv[m][0], vy = uy + mv[m][1];
                if (vx < 0 || vx >= cx || vy < 0 || vy >= cy) continue;
            }
            const Py_ssize_t v = u + k->off[m];
            if (k->done[v] || !length_free(k, v)) continue;
            double w;
            if (m < 4) w = axis;
            else if (m < 8) w = diag;
            else {
                if (!length_free(k, u + k->mid1[m]) || !length_free(k, u + k->mid2[m])) continue;
                w = knight;
            }
            const double nd = du + w;
            if (nd < k->dist[v]) {
                k->dist[v] = nd;
                if (k->hn == k->hcap) {
                    dj_item *r = (dj_item *)PyMem_Realloc(k->heap, sizeof(dj_item) * 2 * k->hcap);
                    if (r == NULL) return -1.0; /* the caller raises MemoryError */
                    k->heap = r;
                    k->hcap *= 2;
                }
                dj_item nit = {k->tx < 0 ? nd : nd + length_aim(k, v), (int64_t)v};
                dj_push(k->heap, &k->hn, nit);
            }
        }
    }
    return k->done[i] ? k->dist[i] : INFINITY;
}

/* The grid part of value for pose (x, y, psi): max(0, d * scale - offset), +inf off the grid or unreachable;
 * -1.0 when memory ran out (the caller raises MemoryError).  With a shift (heuristics.ShiftedHeuristic): d at
 * the point shift_d ahead along the heading, that value divided by shift_f. */
static double length_grid_part(LengthObject *k, double x, double y, double psi) {
    if (k->shift_d != 0.0) {
        x += k->shift_d * cos(psi);
        y += k->shift_d * sin(psi);
    }
    const double fx = floor(x / k->cell), fy = floor(y / k->cell);
    if (!(fx >= 0.0 && fx < (double)k->cx && fy >= 0.0 && fy < (double)k->cy)) return INFINITY;
    const double d = length_grid_distance(k, (Py_ssize_t)fy * k->cx + (Py_ssize_t)fx);
    if (d == -1.0) return -1.0;
    double h = d * k->scale - k->offset;
    if (!(h > 0.0)) h = d == INFINITY ? INFINITY : 0.0;
    return k->shift_d != 0.0 ? h / k->shift_f : h;
}

/* 0, or -1 with RuntimeError set when __init__ has not run (value and bound read the tables it makes) */
static int length_ready(const LengthObject *self) {
    if (self->prog == NULL && self->free == NULL) {
        PyErr_SetString(PyExc_RuntimeError, "LengthHeuristic is not initialised");
        return -1;
    }
    return 0;
}

static int length_args(LengthObject *self, PyObject *const *args, Py_ssize_t nargs, double *p, const char *name) {
    if (length_ready(self) < 0) return -1;
    const int bound = name[0] == 'b'; /* bound also takes (parent_curve, arc) */
    if (nargs != 3 && !(bound && nargs == 5)) {
        PyErr_Format(PyExc_TypeError, bound ? "%s(x, y, psi[, parent_curve, arc])" : "%s(x, y, psi)", name);
        return -1;
    }
    for (int i = 0; i < nargs; i++) {
        p[i] = PyFloat_AsDouble(args[i]);
        if (p[i] == -1.0 && PyErr_Occurred()) return -1;
    }
    return 0;
}

/* value(x, y, psi) as a C double: -1.0 with an exception set when it fails (length_api.h's value) */
static double length_value(PyObject *o, double x, double y, double psi) {
    LengthObject *self = (LengthObject *)o;
    if (length_ready(self) < 0) return -1.0;
    const double p[3] = {x, y, psi};
    double h = -INFINITY, v = 0.0;
    self->last_curve = -INFINITY;
    if (self->use_grid) {
        h = length_grid_part(self, p[0], p[1], p[2]);
        if (h == -1.0) {
            PyErr_NoMemory();
            return -1.0;
        }
        if (h == INFINITY) return self->weight * h; /* max(rs, inf) */
    }
    /* (loop) max(rs, h) is h once any candidate's length is <= h: the Reeds-Shepp search stops there */
    if (self->use_rs) {
        v = rs_length_one(p, self->gx, self->gy, self->gp, self->radius, &self->plan, self->flip, self->rep, h);
        if (v > h) self->last_curve = v; /* no early stop: the minimum over every candidate (NaN: none, -inf kept) */
    }
    if (self->use_grid) v = self->use_rs ? np_maximum(v, h) : h;
    return self->weight * v;
}

static PyObject *Length_value(LengthObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double p[3];
    if (length_args(self, args, nargs, p, "value") < 0) return NULL;
    const double v = length_value((PyObject *)self, p[0], p[1], p[2]);
    if (v == -1.0 && PyErr_Occurred()) return NULL;
    return PyFloat_FromDouble(v);
}

/* ===== loop: the search's cheap lower bound of value (hastar_cli/planning/search.py) ===== */
/* bound(x, y, psi) -> float, never above value(x, y, psi) and +inf exactly when value is: weight * (the grid
 * part, with Reeds-Shepp the larger of it and of the straight-line distance to the goal and radius * the heading
 * change, rounded down).  value = weight * max(rs, grid) and rounding is
 * monotone, so weight * grid <= value as computed (weight > 0; with weight <= 0 the bound is -inf).  The
 * search compares it with a cell's best cost before paying for the Reeds-Shepp length.  As a C double (length_api.h's
 * bound): -1.0 with an exception set when it fails; with_parent: parent_curve and arc are given. */
static double length_bound(PyObject *o, double x, double y, double psi, double parent_curve, double arc,
                           int with_parent) {
    LengthObject *self = (LengthObject *)o;
    if (length_ready(self) < 0) return -1.0;
    if (!(self->weight > 0.0)) return -INFINITY;
    double h = 0.0;
    if (self->use_grid) {
        h = length_grid_part(self, x, y, psi);
        if (h == -1.0) {
            PyErr_NoMemory();
            return -1.0;
        }
    }
    if (self->use_rs && h != INFINITY) {
        /* a Reeds-Shepp curve is no shorter than the straight line between its ends.  The computed length can
         * fall short of the true one by the tangency fixes (a discriminant in (-1e-10, 0) read as 0, an acos
         * argument within 1e-10 of +-1 clamped: ~1e-5 radius at most) and by rounding (~1e-13 relative); this
         * takes off 1e-3 radius and a relative 1e-9, far more than both. */
        const double dx = self->gx - x, dy = self->gy - y, d = sqrt(dx * dx + dy * dy); /* (hypot's to an ulp) */
        /* (lazyh) nor shorter than radius * the heading change (its curvature is at most 1 / radius: every
         * radian of heading costs radius metres of arc), the change taken the short way round (mod 2 pi) */
        const double turn = fabs(np_remainder(self->gp - psi + RS_PI, RS_TWO_PI) - RS_PI) * self->radius;
        double e = (d > turn ? d : turn) * (1.0 - 1e-9) - 1e-3 * self->radius;
        /* (loop) nor shorter than the parent's Reeds-Shepp length less the arc from the parent to this pose
         * (bound's 4th and 5th arguments; last_curve of the parent's value call, and the rear axle's arc length):
         * that arc, curvature at most 1 / radius (curve_radius), followed by this pose's shortest curve is a
         * curve from the parent, so RS(parent) <= arc + RS(here) -- the triangle inequality of the Reeds-Shepp
         * length, which is symmetric (both directions only: curve_radius is 0 otherwise).  Both computed
         * lengths may differ from the true ones by the tangency fixes and rounding (see above): 2e-3 radius
         * and a relative 1e-9 come off, far more than both. */
        if (with_parent && self->rep == 0 && !self->flip && parent_curve > -INFINITY) {
            const double f = parent_curve * (1.0 - 1e-9) - arc * (1.0 + 1e-9) - 2e-3 * self->radius;
            if (f > e) e = f;
        }
        if (e > h) h = e;
    }
    return self->weight * h;
}
/* ===== end loop ===== */

static PyObject *Length_bound(LengthObject *self, PyObject *const *args, Py_ssize_t nargs) {
    double p[5];
    if (length_args(self, args, nargs, p, "bound") < 0) return NULL;
    const double b = length_bound((PyObject *)self, p[0], p[1], p[2], nargs == 5 ? p[3] : 0.0,
                                  nargs == 5 ? p[4] : 0.0, nargs == 5);
    if (b == -1.0 && PyErr_Occurred()) return NULL;
    return PyFloat_FromDouble(b);
}

static double length_last_curve(PyObject *o) { return ((LengthObject *)o)->last_curve; }

static hastar_length_api length_api = {length_value, length_bound, length_last_curve};

/* the C interface's table (length_api.h), for the compiled search loop */
static PyObject *Length_c_api(LengthObject *self, void *closure) {
    return PyCapsule_New(&length_api, HASTAR_LENGTH_API_NAME, NULL);
}

static PyObject *Length_settled(LengthObject *self, void *closure) { return PyLong_FromSsize_t(self->settled); }
static PyObject *Length_last_curve(LengthObject *self, void *closure) { return PyFloat_FromDouble(self->last_curve); }
/* the radius of bound's parent term when it applies (Reeds-Shepp in both directions), else 0 */
static PyObject *Length_curve_radius(LengthObject *self, void *closure) {
    return PyFloat_FromDouble(self->use_rs && self->rep == 0 && !self->flip ? self->radius : 0.0);
}

static PyGetSetDef Length_getset[] = {
    {"settled", (getter)Length_settled, NULL, "grid cells the lazy distance search has settled so far", NULL},
    {"last_curve", (getter)Length_last_curve, NULL,
     "the Reeds-Shepp length (m) the last value() call computed in full, -inf when it did not", NULL},
    {"curve_radius", (getter)Length_curve_radius, NULL,
     "bound's (parent_curve, arc) term holds for arcs of at most 1 / curve_radius curvature; 0: not used", NULL},
    {"_c_api", (getter)Length_c_api, NULL, "a capsule of value, bound and last_curve as C functions (length_api.h)",
     NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

static PyMethodDef Length_methods[] = {
    {"value", (PyCFunction)(void (*)(void))Length_value, METH_FASTCALL, "value(x, y, psi) -> float"},
    {"bound", (PyCFunction)(void (*)(void))Length_bound, METH_FASTCALL,
     "bound(x, y, psi[, parent_curve, arc]) -> float: a cheap lower bound of value (+inf exactly where value is)"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject LengthType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "hastar_cli.native._kernels.LengthHeuristic",
    .tp_basicsize = sizeof(LengthObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "weight * max(Reeds-Shepp length, lazy grid distance) of one pose (see value).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Length_init,
    .tp_dealloc = (destructor)Length_dealloc,
    .tp_methods = Length_methods,
    .tp_getset = Length_getset,
};

static PyMethodDef methods[] = {
    {"chebyshev_field", chebyshev_field, METH_VARARGS, "Capped chessboard distance to the nearest occupied cell."},
    {"first_hits", first_hits, METH_VARARGS, "First colliding checked pose per primitive (centerline check)."},
    {"polygon_clearance", polygon_clearance, METH_VARARGS, "Exact cell-centre distances to polygons (map build)."},
    {"free_primitives", free_primitives, METH_VARARGS, "Primitives whose whole branch is free (centerline check)."},
    {"edge_buckets", edge_buckets, METH_VARARGS, "The buckets within a radius of each edge (EdgeIndex)."},
    {"bounds_clearance", bounds_clearance, METH_VARARGS, "Distances to the bounds' outside on the grid (map build)."},
    {"coarse_free", coarse_free, METH_VARARGS, "Coarse blocks holding a fine cell above a clearance (heuristic grid)."},
    {"rs_solve", rs_solve, METH_VARARGS, "Reeds-Shepp / Dubins candidates t, u, v, total (reeds_shepp._solve)."},
    {"rs_lengths", rs_lengths, METH_VARARGS, "Shortest Reeds-Shepp / Dubins lengths from poses to a goal."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_kernels", "hastar compiled kernels", -1, methods};

PyMODINIT_FUNC PyInit__kernels(void) {
    if (PyType_Ready(&KernelType) < 0 || PyType_Ready(&FootprintType) < 0 || PyType_Ready(&LengthType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    Py_INCREF(&KernelType);
    if (PyModule_AddObject(m, "CenterlineKernel", (PyObject *)&KernelType) < 0) {
        Py_DECREF(&KernelType);
        Py_DECREF(m);
        return NULL;
    }
    Py_INCREF(&FootprintType);
    if (PyModule_AddObject(m, "FootprintKernel", (PyObject *)&FootprintType) < 0) {
        Py_DECREF(&FootprintType);
        Py_DECREF(m);
        return NULL;
    }
    Py_INCREF(&LengthType);
    if (PyModule_AddObject(m, "LengthHeuristic", (PyObject *)&LengthType) < 0) {
        Py_DECREF(&LengthType);
        Py_DECREF(m);
        return NULL;
    }
    if (shots_register(m) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
