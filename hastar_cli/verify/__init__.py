"""Exact, grid-independent verification of a path against the obstacles as drawn.

:func:`verify_path` checks a path; :func:`body_clearance` measures poses; :class:`ObstacleSet` is the
obstacles as verification sees them (also for the planner's messages).  See :mod:`hastar_cli.verify.path`.
"""

from hastar_cli.verify.obstacles import ObstacleSet
from hastar_cli.verify.path import STEP, body_clearance, rectangles, verify_path
from hastar_cli.verify.report import CHECK_NAMES, Check, VerificationReport

__all__ = [
    "CHECK_NAMES",
    "STEP",
    "Check",
    "ObstacleSet",
    "VerificationReport",
    "body_clearance",
    "rectangles",
    "verify_path",
]
