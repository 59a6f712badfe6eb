"""The planning core: occupancy map, primitives, collision checks, cost and heuristics, search, plan()."""

from hastar_cli.native.kernels import CORE_MODULES, import_source, pure_requested

if pure_requested():  # HASTAR_PURE_NUMPY=1: the search loop from its Python source, like the kernels' numpy code
    for _name in CORE_MODULES:
        import_source(_name)
