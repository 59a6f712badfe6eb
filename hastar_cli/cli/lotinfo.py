"""A short description of a scenario made ready for planning (what ``hastar validate`` prints).

Pure: reads a :class:`~hastar_cli.planning.planner.World`, computes numbers, returns text.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hastar_cli.geometry.vehicle import wrap_angle
from hastar_cli.planning.planner import World
from hastar_cli.scenario.spec import Rectangle, Scenario, num
from hastar_cli.verify.path import body_clearance


@dataclass(frozen=True)
class LotInfo:
    """Numbers about a lot; lengths in metres, areas in square metres."""

    name: str
    bounds: tuple[float, float, float, float]
    resolution: float
    nx: int
    ny: int
    rectangles: int
    polygons: int
    free_area: float  # free cells of the original (uninflated) occupancy map x cell area
    start_goal_distance: float  # between the rear axles
    heading_change: float  # rad, |goal psi - start psi| wrapped to [0, pi]
    inflation_radius: float
    half_width: float
    start_clearance: float  # exact body clearance to obstacles and bounds
    goal_clearance: float
    grid_map: str | None = None  # one line about a grid map (map.ros_map / image / array), None without

    @property
    def cells(self) -> int:
        return self.nx * self.ny

    @property
    def obstacles(self) -> int:
        return self.rectangles + self.polygons

    @property
    def area(self) -> float:
        xmin, ymin, xmax, ymax = self.bounds
        return (xmax - xmin) * (ymax - ymin)

    def lines(self) -> list[str]:
        xmin, ymin, xmax, ymax = self.bounds
        return [
            f"name        {self.name}",
            f"bounds      [{num(xmin)}, {num(ymin)}, {num(xmax)}, {num(ymax)}]: {xmax - xmin:g} x {ymax - ymin:g} m",
            f"grid        {self.nx} x {self.ny} = {self.cells} cells of {self.resolution:g} m",
            f"obstacles   {self.obstacles} ({_count(self.rectangles, 'rectangle')}, {_count(self.polygons, 'polygon')})",
            *([f"grid map    {self.grid_map}"] if self.grid_map else []),
            f"free area   {self.free_area:.1f} m^2 of {self.area:.1f} m^2 (original occupancy map)",
            f"start-goal  {self.start_goal_distance:.2f} m apart, heading change {self.heading_change:.3f} rad",
            f"clearance   start {self.start_clearance:.3f} m, goal {self.goal_clearance:.3f} m (exact, vehicle body)",
            f"inflation   {self.inflation_radius:.3f} m (half width {self.half_width:.3f} m"
            f" + sampling margin {self.inflation_radius - self.half_width:.3f} m)",
        ]


def _count(n: int, word: str) -> str:
    return f"{n} {word}{'' if n == 1 else 's'}"


def lot_info(world: World, sc: Scenario) -> LotInfo:
    """Describe ``sc`` made ready as ``world`` (call after the checks: it assumes nothing failed)."""
    occ = world.occupancy
    n_rect = sum(isinstance(o, Rectangle) for o in sc.map.obstacles)
    start, goal = sc.start.as_array(), sc.goal.as_array()
    local = np.stack([world.to_local(start), world.to_local(goal)])
    clear = body_clearance(
        local, world.vehicle, world.polygons, world.local_bounds, [d - world.origin for d in world.problem.drawn]
    )
    return LotInfo(
        name=sc.name or "",
        bounds=(sc.map.bounds[0], sc.map.bounds[1], sc.map.bounds[2], sc.map.bounds[3]),
        resolution=sc.map.resolution,
        nx=occ.grid.nx,
        ny=occ.grid.ny,
        rectangles=n_rect,
        polygons=len(sc.map.obstacles) - n_rect,
        free_area=float(np.count_nonzero(~occ.original)) * sc.map.resolution**2,
        start_goal_distance=math.hypot(goal[0] - start[0], goal[1] - start[1]),
        heading_change=abs(float(wrap_angle(goal[2] - start[2]))),
        inflation_radius=occ.inflation_radius,
        half_width=world.vehicle.half_width,
        start_clearance=float(clear[0]),
        goal_clearance=float(clear[1]),
        grid_map=_grid_line(sc),
    )


def _grid_line(sc: Scenario) -> str | None:
    """``lot.pgm: 600 x 460 cells of 0.05 m, 12.1 % occupied, 0.4 % unknown (counted as occupied), 310 rectangles``."""
    g = sc.map.grid
    if g is None:
        return None
    from pathlib import Path

    from hastar_cli.scenario.gridmap import OCCUPIED, UNKNOWN

    rows, cols = g.map.cells.shape
    occ = float(np.count_nonzero(g.map.cells == OCCUPIED)) / g.map.cells.size
    unk = float(np.count_nonzero(g.map.cells == UNKNOWN)) / g.map.cells.size
    yaw = g.map.origin[2]
    turn = f", turned {yaw:g} rad" if yaw else ""
    return (
        f"{Path(g.map.source).name}: {cols} x {rows} cells of {num(g.map.resolution)} m{turn}, {occ:.1%} occupied, "
        f"{unk:.1%} unknown (counted as {sc.map.unknown}), {_count(len(sc.map.cell_polygons()), 'rectangle')}"
    )
