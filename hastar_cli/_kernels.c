/*
 * Optional compiled kernels for hastar (see hastar_cli/kernels.py, which falls back to numpy when this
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

static int get_buffer(PyObject *obj, Py_buffer *view, Py_ssize_t itemsize, Py_ssize_t count, int writable,
                      const char *name) {
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | (writable ? PyBUF_WRITABLE : 0)) < 0) return -1;
    if (view->itemsize != itemsize || (count >= 0 && view->len < count * itemsize)) {
        PyErr_Format(PyExc_ValueError, "%s: expected at least %zd items of %zd bytes", name, count, itemsize);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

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
} hits_args;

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
        }
        while (active > 0) {
            for (int l = 0; l < nl; l++) {
                if (k[l] < 0) continue; /* finished */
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
                if (q[l] >= end[l]) { /* pose free: on to the next */
                    k[l]++;
                    if (k[l] == K) {
                        first[p0 + l] = K;
                        k[l] = -1;
                        active--;
                        continue;
                    }
                    /* natural order: pose k; any_order: K-1, then 0, 1, ..., K-2 */
                    const Py_ssize_t pose = any_order ? k[l] - 1 : k[l];
                    q[l] = ((p0 + l) * K + pose) * C;
                    end[l] = q[l] + C;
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
 * bounding box grown by `reach` (rounded outwards by a cell); elsewhere it is farther than `reach`, and the
 * caller passes reach > the clearance cap, so it could not lower a clearance value.
 */
static PyObject *polygon_clearance(PyObject *self, PyObject *args) {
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
        double *best = (double *)malloc(sizeof(double) * (size_t)(H * W));
        unsigned char *inside = (unsigned char *)calloc((size_t)(H * W), 1);
        double *pxs = (double *)malloc(sizeof(double) * (size_t)W);
        if (!best || !inside || !pxs) { free(best); free(inside); free(pxs); nomem = 1; break; }
        for (Py_ssize_t k = 0; k < H * W; k++) best[k] = INFINITY;
        for (Py_ssize_t j = 0; j < W; j++) pxs[j] = ((double)(ix0 + j) + 0.5) * res;
        const Py_ssize_t m0 = st[g], m = st[g + 1] - st[g];
        for (Py_ssize_t e = 0; e < m; e++) {
            const double ax = v[2 * (m0 + e)], ay = v[2 * (m0 + e) + 1];
            const Py_ssize_t e2 = m0 + (e + 1) % m;
            const double bx = v[2 * e2], by = v[2 * e2 + 1];
            const double ex = bx - ax, ey = by - ay;
            const double ee = ex * ex + ey * ey;
            /* the edge's bounding box grown by reach, in window cells (a superset) */
            Py_ssize_t c0 = (Py_ssize_t)floor(((ax < bx ? ax : bx) - reach) / res) - 1 - ix0;
            Py_ssize_t c1 = (Py_ssize_t)ceil(((ax > bx ? ax : bx) + reach) / res) + 1 - ix0;
            Py_ssize_t r0 = (Py_ssize_t)floor(((ay < by ? ay : by) - reach) / res) - 1 - iy0;
            Py_ssize_t r1 = (Py_ssize_t)ceil(((ay > by ? ay : by) + reach) / res) + 1 - iy0;
            if (c0 < 0) c0 = 0;
            if (r0 < 0) r0 = 0;
            if (c1 > W) c1 = W;
            if (r1 > H) r1 = H;
            const double ee_div = ee > 0.0 ? ee : 1.0, t_on = ee > 0.0 ? 1.0 : 0.0; /* ee = 0: t = 0 */
            for (Py_ssize_t r = r0; r < r1; r++) {
                const double py = ((double)(iy0 + r) + 0.5) * res;
                const double Y = (py - ay) * ey;
                double *brow = best + r * W;
                for (Py_ssize_t j = c0; j < c1; j++) { /* branch-free, so the compiler can vectorise it */
                    const double px = pxs[j];
                    double t = ((px - ax) * ex + Y) / ee_div;
                    t = t < 0.0 ? 0.0 : t;
                    t = t > 1.0 ? 1.0 : t;
                    t = t * t_on;
                    const double dx = px - (t * ex + ax);
                    const double dy = py - (t * ey + ay);
                    const double d2 = dx * dx + dy * dy;
                    brow[j] = d2 < brow[j] ? d2 : brow[j];
                }
            }
            /* even-odd crossings */
            for (Py_ssize_t r = 0; r < H; r++) {
                const double py = ((double)(iy0 + r) + 0.5) * res;
                if ((ay > py) == (by > py)) continue;
                const double xint = ax + (py - ay) * ex / ey;
                unsigned char *irow = inside + r * W;
                for (Py_ssize_t j = 0; j < W && pxs[j] < xint; j++) irow[j] ^= 1;
            }
        }
        for (Py_ssize_t r = 0; r < H; r++) {
            double *crow = clr + (iy0 + r) * nx + ix0;
            const double *brow = best + r * W;
            const unsigned char *irow = inside + r * W;
            for (Py_ssize_t j = 0; j < W; j++) {
                const double root = sqrt(brow[j]);
                const double d = irow[j] ? 0.0 : root;
                crow[j] = d < crow[j] ? d : crow[j];
            }
        }
        free(best);
        free(inside);
        free(pxs);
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
 * CenterlineKernel(field, nx, ny, lx, ly, P, K, C, inv_res, step_sample): the same two calls with the tables
 * bound once (their buffers are held until the object goes away), taking only (x0, y0, psi, c, s) -- the
 * search calls this once per expansion, where argument parsing would otherwise be a fair share of the cost.
 */
typedef struct {
    PyObject_HEAD
    Py_buffer bufs[3];
    int held;
    hits_args a;
    Py_ssize_t *first;
} KernelObject;

static void Kernel_dealloc(KernelObject *self) {
    if (self->held)
        for (int i = 2; i >= 0; i--) PyBuffer_Release(&self->bufs[i]);
    PyMem_Free(self->first);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int Kernel_init(KernelObject *self, PyObject *args, PyObject *kwds) {
    PyObject *o_field, *o_lx, *o_ly;
    hits_args *a = &self->a;
    if (self->held) {
        PyErr_SetString(PyExc_RuntimeError, "CenterlineKernel is already initialised");
        return -1;
    }
    if (!PyArg_ParseTuple(args, "OnnOOnnndd", &o_field, &a->nx, &a->ny, &o_lx, &o_ly, &a->P, &a->K, &a->C, &a->inv,
                          &a->sc))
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
    self->first = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)(a->P > 0 ? a->P : 1));
    if (self->first == NULL) {
        for (int i = 2; i >= 0; i--) PyBuffer_Release(&self->bufs[i]);
        PyErr_NoMemory();
        return -1;
    }
    a->f = (const uint8_t *)self->bufs[0].buf;
    a->lx = (const double *)self->bufs[1].buf;
    a->ly = (const double *)self->bufs[2].buf;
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
    .tp_name = "hastar_cli._kernels.CenterlineKernel",
    .tp_basicsize = sizeof(KernelObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The centerline check with its tables bound (see first_hits).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Kernel_init,
    .tp_dealloc = (destructor)Kernel_dealloc,
    .tp_methods = Kernel_methods,
};

static PyMethodDef methods[] = {
    {"chebyshev_field", chebyshev_field, METH_VARARGS, "Capped chessboard distance to the nearest occupied cell."},
    {"first_hits", first_hits, METH_VARARGS, "First colliding checked pose per primitive (centerline check)."},
    {"polygon_clearance", polygon_clearance, METH_VARARGS, "Exact cell-centre distances to polygons (map build)."},
    {"free_primitives", free_primitives, METH_VARARGS, "Primitives whose whole branch is free (centerline check)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_kernels", "hastar compiled kernels", -1, methods};

PyMODINIT_FUNC PyInit__kernels(void) {
    if (PyType_Ready(&KernelType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    Py_INCREF(&KernelType);
    if (PyModule_AddObject(m, "CenterlineKernel", (PyObject *)&KernelType) < 0) {
        Py_DECREF(&KernelType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
