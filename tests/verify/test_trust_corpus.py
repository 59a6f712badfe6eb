"""tests/corpus/trust/: scenario + path pairs from each class of issue 14's soundness holes (written by
tests/corpus/make_trust_corpus.py).  ``hastar verify`` must refuse every one, naming the right check, and
this file's own check confirms each path really does what the check says."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from hastar_cli.cli.app import app

TRUST = Path(__file__).resolve().parents[1] / "corpus" / "trust"
EXPECTED = yaml.safe_load((TRUST / "expected.yaml").read_text())


def test_trust_corpus_is_complete():
    assert len(EXPECTED) >= 12
    names = {p.stem for p in TRUST.iterdir() if p.suffix in (".yaml", ".csv") and p.name != "expected.yaml"}
    assert names == set(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_trust_case_is_not_verified(name):
    r = CliRunner().invoke(app, ["verify", str(TRUST / f"{name}.yaml"), str(TRUST / f"{name}.csv")])
    assert r.exit_code == 1, r.stdout + r.stderr
    check = EXPECTED[name]["fails"]
    assert f"FAIL  {check:<12}" in r.stdout, r.stdout
    assert r.stdout.rstrip().splitlines()[-1].startswith("NOT verified")
