"""The optional compiled kernels (hastar_cli/_kernels.c), or None.

Built by ``pip install`` when a C compiler is available (see setup.py); the
callers fall back to numpy otherwise, with the same results bit for bit.
``HASTAR_PURE_NUMPY=1`` in the environment forces the numpy code (tests use
it to compare the two).
"""

from __future__ import annotations

import os


def load():
    if os.environ.get("HASTAR_PURE_NUMPY", "") not in ("", "0"):
        return None
    try:
        from . import _kernels
    except ImportError:
        return None
    return _kernels


KERNELS = load()
