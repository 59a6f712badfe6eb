"""How the benchmark scripts run the ``hastar`` command: its installed console-script entry point.

Resolved through the package metadata, so it follows wherever the package puts ``main`` (the entry
point moved from ``hastar_cli.cli:main`` to ``hastar_cli.cli.app:main`` in the layout change).
"""

from __future__ import annotations

import sys
from collections.abc import Callable

_RUN = (
    "import sys; from importlib.metadata import entry_points; "
    "(ep,) = entry_points(group='console_scripts', name='hastar'); sys.argv[0] = 'hastar'; sys.exit(ep.load()())"
)


def hastar_command(*args: str) -> list[str]:
    """argv that runs ``hastar ARGS`` with this interpreter (a subprocess; any venv)."""
    return [sys.executable, "-c", _RUN, *args]


def hastar_main() -> Callable[[], object]:
    """The console script's function itself (reads ``sys.argv``; exits through ``SystemExit``)."""
    from importlib.metadata import entry_points

    (ep,) = entry_points(group="console_scripts", name="hastar")
    return ep.load()
