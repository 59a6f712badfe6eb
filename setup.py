"""Build hooks pyproject.toml cannot state: the optional compiled kernels and the bundled scenarios.

``hastar_cli.native._kernels`` (hastar_cli/native/_kernels.c) speeds up the collision check.  It is optional: when no C
compiler is available the build skips it and hastar runs its pure-numpy code, with the same results.

The scenarios under ``scenarios/`` (the paper's lot, its curb variant, TPCAP cases 1-10) are shipped in the wheel as
package data ``hastar_cli/examples/`` (``hastar examples`` lists and copies them), from the one copy in the repository.
"""

from setuptools import Extension, find_packages, setup

EXAMPLES = {
    "hastar_cli.examples": "scenarios",
    "hastar_cli.examples.stress": "scenarios/stress",
    "hastar_cli.examples.tpcap": "scenarios/tpcap",
}

setup(
    packages=[*find_packages(include=["hastar_cli", "hastar_cli.*"]), *EXAMPLES],
    package_dir=EXAMPLES,
    package_data={"hastar_cli": ["py.typed"], **{pkg: ["*.yaml"] for pkg in EXAMPLES}},
    exclude_package_data={pkg: ["__init__.py"] for pkg in EXAMPLES},
    ext_modules=[
        Extension(
            "hastar_cli.native._kernels",
            sources=["hastar_cli/native/_kernels.c"],
            # Same floating-point results as numpy: no fused multiply-add, no fast-math.  -fno-math-errno and
            # -fno-trapping-math only let sqrt and comparisons vectorise; they change no value.
            extra_compile_args=["-O3", "-ffp-contract=off", "-fno-fast-math", "-fno-math-errno", "-fno-trapping-math"],
            optional=True,
        )
    ],
)
