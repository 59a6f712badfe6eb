"""Typed failures.  The library raises these; the CLI alone prints them and picks exit codes."""

from __future__ import annotations


class HastarError(Exception):
    """Base class.  ``exit_code`` is what the CLI exits with."""

    exit_code = 2


class ScenarioError(HastarError):
    """The scenario file is unreadable or invalid.  ``str()`` is one line: ``file: field: problem``."""

    def __init__(self, source: str, field: str, message: str):
        self.source = source
        self.field = field
        self.message = message
        where = f"{source}: {field}: " if field else f"{source}: "
        super().__init__(where + message)


class PoseInCollision(ScenarioError):
    """The start or goal pose fails the planner's collision check."""

    def __init__(self, source: str, which: str, message: str, clearance: float, required: float):
        self.which = which
        self.clearance = clearance
        self.required = required
        super().__init__(source, which, message)


class OutputError(HastarError):
    """An output folder cannot be written as asked."""

    def __init__(self, message: str):
        super().__init__(message)


class RenderError(HastarError):
    """A saved plan folder cannot be drawn: a file is missing or unreadable.  ``str()`` is one line."""

    def __init__(self, message: str):
        super().__init__(message)


def num(v: float) -> str:
    """A coordinate for a message: the shortest text that reads back as the same float (``22``, ``5401234.5``).

    ``:g`` keeps six digits, which at UTM-sized coordinates hides the very difference a message is about.
    """
    v = float(v)
    if v.is_integer() and abs(v) < 1e16:
        return str(int(v))
    return repr(v)
