"""What verification reports: one named :class:`Check` per rule, and the clearance found."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

CHECK_NAMES = (
    "format",
    "time",
    "start",
    "goal",
    "steering",
    "no_sideways",
    "curvature",
    "direction",
    "travel",
    "bounds",
    "collision",
)


@dataclass
class Check:
    name: str
    passed: bool
    detail: str


@dataclass
class VerificationReport:
    checks: list[Check] = field(default_factory=list)
    min_clearance: float = math.inf  # m, to any obstacle or the map boundary
    min_clearance_t: float = math.nan  # s, path time where it occurs
    min_clearance_xy: tuple[float, float] = (math.nan, math.nan)  # rear-axle position there (scenario frame)
    min_clearance_to: str = ""  # "obstacle" or "map edge"
    placements: int = 0  # placements proven clear or not (by a bound or exactly), refinements included
    distance_evaluations: int = 0  # of them, exact rectangle-to-obstacle distances computed (shapely)

    @property
    def passed(self) -> bool:
        return bool(self.checks) and all(c.passed for c in self.checks)

    def failures(self) -> list[Check]:
        return [c for c in self.checks if not c.passed]

    def check(self, name: str) -> Check:
        for c in self.checks:
            if c.name == name:
                return c
        raise KeyError(name)
