/* The length heuristic's C interface, for the compiled search loop (hastar_cli/planning/search.py, through
 * length_api.pxd): value, bound and last_curve of a LengthHeuristic (hastar_cli/native/_kernels.c) called with C
 * doubles, no Python floats made or parsed.  The table comes from the heuristic's _c_api capsule; a heuristic
 * without one (any other kind) gets NULL, and the loop calls its Python methods instead. */
#ifndef HASTAR_LENGTH_API_H
#define HASTAR_LENGTH_API_H

#include <Python.h>

#define HASTAR_LENGTH_API_NAME "hastar_cli.native._kernels.length_api"

typedef struct {
    /* value(x, y, psi); -1.0 with an exception set when it fails (memory) */
    double (*value)(PyObject *h, double x, double y, double psi);
    /* bound(x, y, psi[, parent_curve, arc]): with_parent says whether the last two are given; -1.0 as value */
    double (*bound)(PyObject *h, double x, double y, double psi, double parent_curve, double arc, int with_parent);
    /* last_curve: the Reeds-Shepp length the last value call computed in full, -inf when it did not */
    double (*last_curve)(PyObject *h);
} hastar_length_api;

/* h's table, or NULL (no _c_api capsule: not a LengthHeuristic; no exception is left set).  The table is static
 * in the kernels module, which is never unloaded. */
static inline hastar_length_api *hastar_length_api_of(PyObject *h) {
    hastar_length_api *api = NULL;
    PyObject *cap = PyObject_GetAttrString(h, "_c_api");
    if (cap != NULL) {
        api = (hastar_length_api *)PyCapsule_GetPointer(cap, HASTAR_LENGTH_API_NAME);
        Py_DECREF(cap);
    }
    if (api == NULL) PyErr_Clear();
    return api;
}

static inline double hastar_length_value(hastar_length_api *api, PyObject *h, double x, double y, double psi) {
    return api->value(h, x, y, psi);
}

static inline double hastar_length_bound(hastar_length_api *api, PyObject *h, double x, double y, double psi,
                                         double parent_curve, double arc, int with_parent) {
    return api->bound(h, x, y, psi, parent_curve, arc, with_parent);
}

static inline double hastar_length_last_curve(hastar_length_api *api, PyObject *h) { return api->last_curve(h); }

#endif
