"""Build hook for the optional compiled code; everything else is in pyproject.toml.

* ``hastar_cli.native._kernels`` (hastar_cli/native/_kernels.c): the collision checks, the map's distance
  fields and the length heuristics.
* ``hastar_cli.native._verify`` (hastar_cli/native/_verify.c): placement clearances that exact verification
  takes as bounds (hastar_cli/verify/sweep.py), deciding with shapely where they cannot.
* The search loop, ``hastar_cli/planning/search.py``: written in Cython's pure-Python mode, compiled by
  Cython into an extension module of the same name (a ``.py`` next to a ``.so``: Python imports the ``.so``).

Both are optional: without a C compiler (or without Cython, for the loop) the build skips them and hastar
runs the same source as Python (and numpy), only slower; ``hastar --version`` names the backend in use.

The scenarios under ``scenarios/`` (the paper's lot, its curb variant, TPCAP cases 1-10, the stress lots, other planners' demo scenes) are
shipped in the wheel as package data ``hastar_cli/examples/`` (``hastar examples`` lists and copies them), from
the one copy in the repository.
"""

from setuptools import Extension, find_packages, setup

#: No fused multiply-add, no fast-math: the same floating-point results as the interpreted code.
#: -fno-math-errno and -fno-trapping-math only let sqrt and comparisons vectorise; they change no value.
FLAGS = ["-O3", "-ffp-contract=off", "-fno-fast-math", "-fno-math-errno", "-fno-trapping-math"]

#: The C extensions under hastar_cli/native/ (the kernels of the checks and fields; the verification kernel).
C_MODULES = ["_kernels", "_verify"]

#: Modules written in Cython's pure-Python mode.
PURE_PYTHON_CORE = ["hastar_cli/planning/search.py"]


def extensions() -> list[Extension]:
    exts = [
        Extension(
            f"hastar_cli.native.{name}",
            sources=[f"hastar_cli/native/{name}.c"],
            depends=["hastar_cli/native/buffers.h"],
            extra_compile_args=FLAGS,
            optional=True,
        )
        for name in C_MODULES
    ]
    try:
        from Cython.Build import cythonize
    except ImportError:  # no Cython: the loop runs interpreted
        return exts
    core = [
        Extension(
            path[:-3].replace("/", "."),
            sources=[path],
            include_dirs=["hastar_cli/native"],  # length_api.h (the length heuristic's C interface)
            depends=["hastar_cli/native/length_api.h", "hastar_cli/native/length_api.pxd"],
            extra_compile_args=FLAGS,
            optional=True,
        )
        for path in PURE_PYTHON_CORE
    ]
    return exts + cythonize(
        core,
        language_level=3,
        quiet=True,
        compiler_directives={
            "cdivision": False,
            "boundscheck": False,
            "wraparound": False,
            "initializedcheck": False,
            "embedsignature": True,
        },
    )


#: The bundled scenarios as packages of the wheel (one copy in the repository, under scenarios/).
EXAMPLES = {
    "hastar_cli.examples": "scenarios",
    "hastar_cli.examples.maps": "scenarios/maps",
    "hastar_cli.examples.public": "scenarios/public",
    "hastar_cli.examples.public.maps": "scenarios/public/maps",
    "hastar_cli.examples.stress": "scenarios/stress",
    "hastar_cli.examples.tpcap": "scenarios/tpcap",
}

setup(
    packages=[*find_packages(include=["hastar_cli", "hastar_cli.*"]), *EXAMPLES],
    package_dir=EXAMPLES,
    package_data={"hastar_cli": ["py.typed"], **{pkg: ["*.yaml", "*.pgm", "*.png", "*.npy"] for pkg in EXAMPLES}},
    exclude_package_data={pkg: ["__init__.py"] for pkg in EXAMPLES},
    ext_modules=extensions(),
)
