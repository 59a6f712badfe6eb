"""Stand-in for the ``cython`` module when Cython is not installed: the compiled core's source runs as Python.

The search loop (:mod:`hastar_cli.planning.search`) is written in Cython's pure-Python mode: one ``.py``
file, compiled on install when Cython and a C compiler are available (see setup.py), imported as plain
Python otherwise.  Its type declarations (``cython.double``, ``@cython.cclass`` ...) only mean something
to the compiler; interpreted, they must still evaluate, which is all this module provides.
"""

from __future__ import annotations

from typing import Any


class _Type:
    """A C type name: callable as a conversion, subscriptable for memoryview declarations."""

    def __init__(self, py: Any) -> None:
        self._py = py

    def __call__(self, value: Any) -> Any:
        return self._py(value)

    def __getitem__(self, item: Any) -> Any:
        return Any


def _identity(f: Any = None, *args: Any, **kwargs: Any) -> Any:
    if callable(f) and not args and not kwargs:
        return f
    return lambda g: g


class _Cython:
    compiled = False
    double = _Type(float)
    longlong = _Type(int)
    long = _Type(int)
    int = _Type(int)
    Py_ssize_t = _Type(int)
    bint = _Type(bool)
    cclass = staticmethod(_identity)
    ccall = staticmethod(_identity)
    cfunc = staticmethod(_identity)
    inline = staticmethod(_identity)
    final = staticmethod(_identity)
    locals = staticmethod(_identity)
    boundscheck = staticmethod(_identity)
    wraparound = staticmethod(_identity)
    cdivision = staticmethod(_identity)
    exceptval = staticmethod(_identity)

    @staticmethod
    def cast(t: Any, value: Any) -> Any:
        return t(value)

    @staticmethod
    def declare(t: Any = None, value: Any = None, **kwargs: Any) -> Any:
        return value


cython = _Cython()
