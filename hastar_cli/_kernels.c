/*
 * Optional compiled kernels for hastar (see hastar_cli/kernels.py, which falls back to numpy when this
 * module is not built).  Every function reproduces the numpy code's floating-point arithmetic operation
 * for operation: the build uses -ffp-contract=off (no fused multiply-add) and never -ffast-math, and
 * expressions keep numpy's grouping, so the answers are the same bits.
 *
 * Arrays come in through the buffer protocol (contiguous numpy arrays), so no numpy headers are needed.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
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
    uint8_t *d = (uint8_t *)out.buf;
    Py_BEGIN_ALLOW_THREADS
    for (Py_ssize_t i = 0; i < H; i++) {
        for (Py_ssize_t j = 0; j < W; j++) {
            Py_ssize_t k = i * W + j;
            if (a[k]) { d[k] = 0; continue; }
            int v = 255;
            /* neighbours already final in this pass; past the array = occupied (distance 0) */
            int up = (i > 0) ? d[k - W] : 0;
            int left = (j > 0) ? d[k - 1] : 0;
            int ul = (i > 0 && j > 0) ? d[k - W - 1] : 0;
            int ur = (i > 0 && j + 1 < W) ? d[k - W + 1] : 0;
            int m = up < left ? up : left;
            m = m < ul ? m : ul;
            m = m < ur ? m : ur;
            if (m + 1 < v) v = m + 1;
            d[k] = (uint8_t)v;
        }
    }
    for (Py_ssize_t i = H - 1; i >= 0; i--) {
        for (Py_ssize_t j = W - 1; j >= 0; j--) {
            Py_ssize_t k = i * W + j;
            int v = d[k];
            if (v == 0) continue;
            int down = (i + 1 < H) ? d[k + W] : 0;
            int right = (j + 1 < W) ? d[k + 1] : 0;
            int dr = (i + 1 < H && j + 1 < W) ? d[k + W + 1] : 0;
            int dl = (i + 1 < H && j > 0) ? d[k + W - 1] : 0;
            int m = down < right ? down : right;
            m = m < dr ? m : dr;
            m = m < dl ? m : dl;
            if (m + 1 < v) v = m + 1;
            d[k] = (uint8_t)v;
        }
    }
    Py_END_ALLOW_THREADS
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
 * first_hits(field: uint8[ny*nx], nx, ny, lx: f64[P*K*C], ly: f64[P*K*C], P, K, C, x0, y0, c, s, inv_res,
 *            step_sample, step_pose) -> tuple of P ints;  free_primitives(same) -> list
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
 * (step_pose, the same bound between poses, is accepted for a future cross-pose proof and checked > 0.)
 */
typedef struct {
    const uint8_t *f;
    Py_ssize_t nx, ny;
    const double *lx, *ly;
    Py_ssize_t P, K, C;
    double x0, y0, c, s, inv, sc, dc;
} hits_args;

#define LANES 8

/* The loop described above; writes the first colliding pose of every primitive into first[P].
 * Each lookup's result decides the next sample, so one walk is a chain of dependent latencies; up to LANES
 * primitives are walked side by side (independent chains the CPU overlaps), each pose after pose, stopping
 * at its first colliding pose exactly as a walk on its own would. */
static int first_hits_core(const hits_args *a, Py_ssize_t *first) {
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
            k[l] = 0;
            q[l] = (p0 + l) * K * C; /* flat index of the lane's next sample */
            end[l] = q[l] + C;       /* one past the last sample of its current pose */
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
                    first[p0 + l] = k[l];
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
                    q[l] = end[l];
                    end[l] += C;
                }
            }
        }
    }
    return 0;
}

/* Parse (field, nx, ny, lx, ly, P, K, C, x0, y0, c, s, inv_res, step_sample, step_pose) into a; 0 on success. */
static int parse_hits(PyObject *args, hits_args *a, Py_buffer *bufs, PyObject **rest) {
    PyObject *o_field, *o_lx, *o_ly;
    if (!PyArg_ParseTuple(args, "OnnOOnnnddddddd|O", &o_field, &a->nx, &a->ny, &o_lx, &o_ly, &a->P, &a->K, &a->C,
                          &a->x0, &a->y0, &a->c, &a->s, &a->inv, &a->sc, &a->dc, rest))
        return -1;
    if (!(a->sc > 0.0) || !(a->dc > 0.0) || a->C <= 0 || a->K <= 0 || a->P < 0 || a->nx <= 0 || a->ny <= 0) {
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
    PyObject *rest = NULL;
    if (parse_hits(args, &a, bufs, &rest) < 0) return NULL;
    Py_ssize_t *first = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)(a.P > 0 ? a.P : 1));
    int rc = first == NULL ? -1 : first_hits_core(&a, first);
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
    PyObject *rest = NULL;
    if (parse_hits(args, &a, bufs, &rest) < 0) return NULL;
    Py_ssize_t *first = (Py_ssize_t *)PyMem_Malloc(sizeof(Py_ssize_t) * (size_t)(a.P > 0 ? a.P : 1));
    int rc = first == NULL ? -1 : first_hits_core(&a, first);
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

static PyMethodDef methods[] = {
    {"chebyshev_field", chebyshev_field, METH_VARARGS, "Capped chessboard distance to the nearest occupied cell."},
    {"first_hits", first_hits, METH_VARARGS, "First colliding checked pose per primitive (centerline check)."},
    {"free_primitives", free_primitives, METH_VARARGS, "Primitives whose whole branch is free (centerline check)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_kernels", "hastar compiled kernels", -1, methods};

PyMODINIT_FUNC PyInit__kernels(void) { return PyModule_Create(&module); }
