"""The compiled parts are optional at install (setup.py marks them so, and a compile error only prints a
warning): a build that silently lost them would still pass every other test, only 10-100x slower.  CI sets
``HASTAR_REQUIRE_COMPILED=1`` (``.ci/run``) on a machine with a C compiler, so there a missing part fails."""

import os

import pytest

from hastar_cli.native import kernels


@pytest.mark.skipif(
    os.environ.get("HASTAR_REQUIRE_COMPILED", "") in ("", "0") or kernels.pure_requested(),
    reason="only where the build must have compiled everything (HASTAR_REQUIRE_COMPILED=1)",
)
def test_every_compiled_part_was_built():
    assert kernels.missing_compiled() == [], kernels.backend_name()
    assert kernels.backend_warning() is None


def test_backend_line_names_what_is_missing(monkeypatch):
    monkeypatch.setattr(kernels, "VERIFY", None)
    monkeypatch.setattr(kernels, "pure_requested", lambda: False)
    assert "verification kernel" in kernels.missing_compiled()
    assert "verification kernel" in kernels.backend_name()
    note = kernels.backend_warning()
    assert note is not None and note.startswith("note: partly interpreted")
