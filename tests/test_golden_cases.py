"""Every frozen scenario variant plans to the same result as before the speed work."""

from __future__ import annotations

import json

import pytest

from golden_cases import GOLDEN, cases, run_case

EXPECTED = json.loads(GOLDEN.read_text())
CASES = cases()


def test_case_list_matches_golden_file():
    assert sorted(CASES) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(CASES))
def test_case_unchanged(name):
    assert run_case(CASES[name]) == EXPECTED[name]
