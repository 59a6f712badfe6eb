"""Every frozen scenario variant plans to the same result as before the speed work."""

from __future__ import annotations

import json

import pytest
from golden_cases import GOLDEN, cases, run_case
from reference_impl import backend_params

EXPECTED = json.loads(GOLDEN.read_text())
CASES = cases()


def test_case_list_matches_golden_file():
    assert sorted(CASES) == sorted(EXPECTED)


@pytest.mark.slow
@pytest.mark.parametrize("backend", backend_params())
@pytest.mark.parametrize("name", sorted(CASES))
def test_case_unchanged(name, backend, monkeypatch):
    import hastar_cli.native.kernels

    monkeypatch.setattr(hastar_cli.native.kernels, "KERNELS", backend)
    got, want = run_case(CASES[name]), EXPECTED[name]
    # the readable fields first, so a failure says what changed; then the digest of every byte a user sees
    assert {k: v for k, v in got.items() if k != "sha256"} == {k: v for k, v in want.items() if k != "sha256"}
    assert got.get("sha256") == want.get("sha256")
