"""The benchmark entry point still runs (once, N = 1; no timing is asserted)."""

from __future__ import annotations

import json

from conftest import PAPER

from hastar_cli.tools import bench


def test_bench_json_once_on_paper(capsys):
    assert bench.main([str(PAPER), "-n", "1", "--warmup", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    (row,) = out["scenarios"]
    assert row["status"] == "success"
    assert row["runs"] == 1
    assert row["expansions"] == 241
    assert row["grid_shape"] == [460, 600]
    assert abs(row["path_length_m"] - 12.70) < 0.005
    for key in ("map_ms", "grid_ms", "search_ms", "total_ms", "plan_ms"):
        st = row[key]
        assert 0 < st["min"] <= st["median"] <= st["max"]
    assert row["total_ms"]["median"] >= row["search_ms"]["median"]
    assert out["cli"] is None
    assert isinstance(out["compiled_kernels"], bool) and out["cpus"] >= 1


def test_bench_table_and_invalid_scenario(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("map: {bounds: [0, 0, 1]}\n")
    assert bench.main([str(PAPER), str(bad), "-n", "1", "--warmup", "0"]) == 2
    text = capsys.readouterr().out
    assert "paper_reverse_parking" in text and "success" in text
    assert "bad" in text and "invalid" in text


def test_default_scenarios_finds_the_paper_lot():
    assert any(p.name == PAPER.name for p in bench.default_scenarios())
