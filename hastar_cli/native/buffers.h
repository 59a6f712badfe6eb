/* The buffer check every kernel entry point makes (shared by _kernels.c and _verify.c). */
#ifndef HASTAR_BUFFERS_H
#define HASTAR_BUFFERS_H

#include <Python.h>

/* A C-contiguous buffer of `obj` with items of `itemsize` bytes, at least `count` of them (count < 0: any
 * number); writable when asked.  0 on success, -1 with a ValueError naming `name` otherwise. */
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

#endif
