"""The optional compiled kernels (hastar_cli/native/_kernels.c), or None.

Built by ``pip install`` when a C compiler is available (see setup.py); the
callers fall back to numpy (or scipy) otherwise, with the same results bit for
bit.  One caller checks first: the Reeds-Shepp solver calls libm's
trigonometric functions, which are numpy's only on some numpy builds, so
:func:`hastar_cli.planning.reeds_shepp._compiled_solver` uses it only after it has
returned numpy's bits on a fixed set of goals.
``HASTAR_PURE_NUMPY=1`` in the environment forces the numpy code (tests use
it to compare the two).
"""

from __future__ import annotations

import os


def load():
    if os.environ.get("HASTAR_PURE_NUMPY", "") not in ("", "0"):
        return None
    try:
        from hastar_cli.native import _kernels  # type: ignore[attr-defined]  # compiled, optional
    except ImportError:
        return None
    return _kernels


KERNELS = load()


def backend_name() -> str:
    """One line naming the backend in use (``hastar --version`` prints it)."""
    if KERNELS is not None:
        return "compiled kernels (hastar_cli.native._kernels)"
    if os.environ.get("HASTAR_PURE_NUMPY", "") not in ("", "0"):
        return "interpreted numpy code (HASTAR_PURE_NUMPY is set)"
    return "interpreted numpy code (the compiled kernels are not built: no C compiler at install?)"
