# The length heuristic's C interface (length_api.h) for the compiled search loop, hastar_cli/planning/search.py.

cdef extern from "length_api.h":
    ctypedef struct hastar_length_api:
        pass
    hastar_length_api *hastar_length_api_of(object h)
    double hastar_length_value(hastar_length_api *api, object h, double x, double y, double psi) except? -1.0
    double hastar_length_bound(hastar_length_api *api, object h, double x, double y, double psi,
                               double parent_curve, double arc, bint with_parent) except? -1.0
    double hastar_length_last_curve(hastar_length_api *api, object h)
