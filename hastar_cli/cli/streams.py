"""A standard output that a closed pipe cannot turn into a failure (``hastar plan ... | head``, ``| grep -q``).

When the reader of a pipe goes away, writing to it fails with EPIPE.  Click then exits with status 1,
whatever the command did, so ``hastar plan lot.yaml | grep -q success`` would report a failure although the
plan succeeded and its files were written.  :func:`guard_stdout` makes further output to a closed pipe go
nowhere instead, so the command finishes its work (the pictures too) and exits with its own status.  Python
already ignores SIGPIPE (the signal would kill the process before it could finish).
"""

from __future__ import annotations

import io
import os
import sys


class _PipeSafeRaw(io.RawIOBase):
    """File descriptor ``fd`` as a raw stream whose writes succeed (and are dropped) once the pipe is closed."""

    def __init__(self, fd: int):
        super().__init__()
        self._fd = fd
        self.broken = False

    def writable(self) -> bool:
        return True

    def fileno(self) -> int:
        return self._fd

    def isatty(self) -> bool:
        return os.isatty(self._fd)

    def write(self, data) -> int:
        n = len(memoryview(data))
        if self.broken:
            return n
        try:
            return os.write(self._fd, data)
        except BrokenPipeError:
            self.broken = True
            return n


def guard_stdout() -> None:
    """Replace ``sys.stdout`` by the same descriptor behind :class:`_PipeSafeRaw` (text mode, same encoding
    and buffering).  Does nothing when stdout has no descriptor (an embedding host, a test runner)."""
    out = sys.stdout
    try:
        fd = out.fileno()
    except (AttributeError, OSError, ValueError):
        return
    raw = _PipeSafeRaw(fd)
    sys.stdout = io.TextIOWrapper(
        io.BufferedWriter(raw),
        encoding=out.encoding,
        errors=out.errors,
        line_buffering=bool(out.line_buffering or raw.isatty()),
    )
