"""The planning core: occupancy map, primitives, collision checks, cost and heuristics, search, plan()."""
