"""Build hook for the optional compiled kernels; everything else is in pyproject.toml.

``hastar_cli.native._kernels`` (hastar_cli/native/_kernels.c) speeds up the collision check.  It is optional: when no C
compiler is available the build skips it and hastar runs its pure-numpy code, with the same results.
"""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension(
            "hastar_cli.native._kernels",
            sources=["hastar_cli/native/_kernels.c"],
            # Same floating-point results as numpy: no fused multiply-add, no fast-math.  -fno-math-errno and
            # -fno-trapping-math only let sqrt and comparisons vectorise; they change no value.
            extra_compile_args=["-O3", "-ffp-contract=off", "-fno-fast-math", "-fno-math-errno", "-fno-trapping-math"],
            optional=True,
        )
    ]
)
