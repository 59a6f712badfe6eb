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


def pure_requested() -> bool:
    """``HASTAR_PURE_NUMPY=1``: run without any compiled code (the tests and the bench use it to compare)."""
    return os.environ.get("HASTAR_PURE_NUMPY", "") not in ("", "0")


def _load(name: str):
    """The compiled module ``hastar_cli.native.<name>``, or None (not built, or HASTAR_PURE_NUMPY)."""
    if pure_requested():
        return None
    import importlib

    try:
        return importlib.import_module(f"hastar_cli.native.{name}")
    except ImportError:
        return None


def load():
    """The compiled kernels (hastar_cli/native/_kernels.c), or None."""
    return _load("_kernels")


KERNELS = load()


def load_verify():
    """The compiled verification kernel (hastar_cli/native/_verify.c), or None (not built, or HASTAR_PURE_NUMPY):
    :mod:`hastar_cli.verify.sweep` then asks shapely for every placement (same verdicts, slower)."""
    return _load("_verify")


VERIFY = load_verify()


#: Modules setup.py compiles from Cython pure-Python sources; without the build their ``.py`` runs as Python.
CORE_MODULES = ("hastar_cli.planning.search",)

#: How much slower planning runs without the compiled code (the search loop and these kernels), measured
#: with ``python -m hastar_cli.tools.bench -n 1`` with and without ``HASTAR_PURE_NUMPY=1`` on TPCAP cases
#: 1, 3, 6, 9 and the paper lot: 18x, 59x, 43x, 96x and 8x (same expansions, same paths).
INTERPRETED_SLOWDOWN = "10-100x"


def core_compiled() -> bool:
    """True when the search core was compiled at install (and is not switched off by HASTAR_PURE_NUMPY)."""
    import importlib.machinery
    import importlib.util

    if pure_requested():
        return False
    for name in CORE_MODULES:
        spec = importlib.util.find_spec(name)
        origin = "" if spec is None or spec.origin is None else spec.origin
        if not origin.endswith(tuple(importlib.machinery.EXTENSION_SUFFIXES)):
            return False
    return True


def missing_compiled() -> list[str]:
    """The compiled parts this install lacks (empty when everything was built)."""
    parts = (
        ("search loop", core_compiled()),
        ("kernels", KERNELS is not None),
        ("verification kernel", VERIFY is not None),
    )
    return [what for what, ok in parts if not ok]


def backend_name() -> str:
    """One line naming the backend in use (``hastar --version`` prints it)."""
    missing = missing_compiled()
    if not missing:
        return "compiled core (Cython search loop, C kernels, C verification kernel)"
    if pure_requested():
        return "interpreted Python and numpy (HASTAR_PURE_NUMPY is set)"
    return f"partly interpreted: no compiled {' or '.join(missing)} (no C compiler or Cython at install?)"


def backend_warning() -> str | None:
    """The one line ``hastar plan`` and the bench print when compiled code is missing, else None (also when
    HASTAR_PURE_NUMPY asked for the interpreted code: nothing is missing then; ``hastar --version`` says so)."""
    if not missing_compiled() or pure_requested():
        return None
    return (
        f"note: {backend_name()}; planning is about {INTERPRETED_SLOWDOWN} slower than with the compiled core "
        "(reinstall with a C compiler: pip install --force-reinstall --no-binary hastar-cli hastar-cli)"
    )


def import_source(name: str) -> None:
    """Import module ``name`` from its ``.py`` source even where a compiled build sits next to it (for
    ``HASTAR_PURE_NUMPY``: the interpreted core, measured and tested against the compiled one)."""
    import importlib.util
    import sys
    from pathlib import Path

    parent = importlib.util.find_spec(name.rpartition(".")[0])
    assert parent is not None and parent.submodule_search_locations
    path = Path(list(parent.submodule_search_locations)[0]) / (name.rpartition(".")[2] + ".py")
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
