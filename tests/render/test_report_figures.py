"""Report-grade figures: the stills as PNG, SVG or PDF, legends that explain the lot, the path coloured by
driving direction, "no path" in the titles, steering labels that fit, sweep.png one panel per heading."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import PAPER, SCENARIOS
from typer.testing import CliRunner

import hastar_cli
from hastar_cli.cli.app import app
from hastar_cli.io.folders import read_manifest, write_files
from hastar_cli.io.plan_files import plan_files
from hastar_cli.render import figures as render
from hastar_cli.render import sweep_plot

SMALL = render.RenderOptions(dpi=30, frames=3)
CASE1 = SCENARIOS / "tpcap" / "case1.yaml"


def _plan(folder: Path, scenario) -> Path:
    write_files(folder, plan_files(hastar_cli.plan(scenario), scenario))
    return folder


@pytest.fixture(scope="module")
def case1(tmp_path_factory) -> Path:
    """TPCAP case 1: forward, reverse, forward (two gear changes)."""
    return _plan(tmp_path_factory.mktemp("case1"), hastar_cli.load_scenario(CASE1))


@pytest.fixture(scope="module")
def paper(tmp_path_factory) -> Path:
    return _plan(tmp_path_factory.mktemp("paper"), hastar_cli.load_scenario(PAPER))


@pytest.mark.slow
@pytest.mark.parametrize(("fmt", "magic"), [("svg", b"<?xml"), ("pdf", b"%PDF-")])
def test_vector_stills_are_written_and_reproducible(paper, tmp_path, fmt, magic):
    folder = tmp_path / "p"
    shutil.copytree(paper, folder)
    res = CliRunner().invoke(app, ["render", str(folder), "--format", fmt, "--dpi", "30", "--frames", "3", "-q"])
    assert res.exit_code == 0, res.output
    names = render.picture_names(fmt)
    assert names == ("maneuver.gif", f"map.{fmt}", f"primitives.{fmt}", f"path.{fmt}", f"steering.{fmt}")
    assert set(names) <= read_manifest(folder)
    first = {n: (folder / n).read_bytes() for n in names[1:]}
    assert all(b.startswith(magic) for b in first.values())
    render.render_folder(folder, render.RenderOptions(dpi=30, frames=3, still_format=fmt))
    assert {n: (folder / n).read_bytes() for n in names[1:]} == first  # no date stamp, fixed ids


def test_an_unknown_format_is_one_line(paper):
    res = CliRunner().invoke(app, ["render", str(paper), "--format", "jpg"])
    assert res.exit_code == 2 and res.stderr.strip() == "format 'jpg' is not one of png, svg, pdf"


def _legend(fig) -> list[str]:
    return [t.get_text() for lg in fig.legends for t in lg.get_texts()]


def test_a_forward_and_reverse_path_is_coloured_by_direction(case1):
    scene = render.Scene(render.load_plan(case1))
    runs = render.path_directions(scene.saved.path)
    assert [s for _, _, s in runs] == [1, -1, 1]
    for build in (render.figure_path, render.figure_primitives):
        fig = build(scene, 30)
        labels = _legend(fig)
        assert any(t.endswith(", forward") for t in labels) and any(t.endswith(", reverse") for t in labels)
        assert "gear change (2)" in labels and "obstacles" in labels
        lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
        fwd = next(ln for k, ln in lines.items() if k.endswith(", forward"))
        rev = next(ln for k, ln in lines.items() if k.endswith(", reverse"))
        assert fwd.get_color() != rev.get_color()
        # The stretches cover the path: the reverse one is exactly the rows driven with v < 0 (and its ends).
        i, j, _ = runs[1]
        assert np.array_equal(rev.get_xydata(), scene.saved.path[i : j + 1, 1:3])
        assert np.all(scene.saved.path[i:j, 4] < 0)


def test_a_reverse_only_path_keeps_one_colour_and_names_the_inflation(paper):
    scene = render.Scene(render.load_plan(paper))
    labels = _legend(render.figure_path(scene, 30))
    assert "rear-axle trajectory" in labels and not any("forward" in t for t in labels)
    assert any(t.startswith("inflated (R = 1.02 m)") for t in labels) and "obstacles" in labels
    assert any(t.startswith("inflated band") for t in _legend(render.figure_map(scene, 30)))


@pytest.mark.slow
def test_no_path_says_so_in_every_title(tmp_path, paper_scenario):
    planner = paper_scenario.planner.model_copy(update={"max_expansions": 40})
    sc = paper_scenario.model_copy(update={"planner": planner, "name": "np"})
    scene = render.Scene(render.load_plan(_plan(tmp_path / "np", sc)))
    titles = [
        render.figure_path(scene, 30).axes[0].get_title(),
        render.figure_primitives(scene, 30).axes[0].get_title(),
        render.figure_steering(scene, 30).axes[0].get_title(),
        render.figure_map(scene, 30)._suptitle.get_text(),
    ]
    assert all(t.startswith("np: NO PATH FOUND: ") for t in titles), titles


@pytest.mark.slow
def test_steering_direction_labels_stay_inside_their_stretch(case1):
    """TPCAP case 1 ends with a 0.7 s forward stretch: its label used to run past the axes."""
    scene = render.Scene(render.load_plan(case1))
    fig = render.figure_steering(scene, 100)
    fig.canvas.draw()
    ax = fig.axes[0]
    box = ax.get_window_extent()
    runs = render.direction_runs(scene.saved.steering)
    texts = [t for t in ax.texts if t.get_text() in ("forward", "reverse", "fwd", "rev")]
    assert texts
    to_px = ax.transData.transform
    for t in texts:
        ext = t.get_window_extent()
        assert box.x0 - 0.5 <= ext.x0 and ext.x1 <= box.x1 + 0.5, t.get_text()
        t0, t1, _ = next(r for r in runs if r[0] <= t.get_position()[0] <= r[1])
        assert to_px((t0, 0))[0] - 0.5 <= ext.x0 and ext.x1 <= to_px((t1, 0))[0] + 0.5, t.get_text()


def _rows(xs, ys, psis, status="success"):
    return [
        {"x0": str(x), "y0": str(y), "psi0": str(p), "status": status, "planning_time_s": "0.01"}
        for x in xs
        for y in ys
        for p in psis
    ]


@pytest.mark.slow
def test_sweep_picture_one_panel_per_heading_legend_outside(paper_scenario, tmp_path):
    rows = _rows([16, 18, 20], [7, 9], [-0.4, 0.0, 0.4]) + _rows([22], [6], [0.0], "invalid_start")
    groups = sweep_plot.heading_groups(rows)
    assert [psi for psi, _ in groups] == [-0.4, 0.0, 0.4]
    assert [len(g) for _, g in groups] == [6, 7, 6]
    fig = sweep_plot.sweep_figure(paper_scenario, rows)
    assert len(fig.axes) == 4  # three headings + the histogram
    assert len(fig.legends) == 1 and not any(ax.get_legend() for ax in fig.axes)
    fig.canvas.draw()
    legend_box = fig.legends[0].get_window_extent()
    assert all(legend_box.y1 <= ax.get_window_extent().y0 for ax in fig.axes)  # below every panel
    assert sweep_plot.COLORS["invalid_start"] != sweep_plot.OBSTACLE
    assert "invalid_start (1)" in [t.get_text() for t in fig.legends[0].get_texts()]
    path = sweep_plot.render_sweep(paper_scenario, rows, tmp_path / "sweep.png", dpi=40)
    assert path.read_bytes().startswith(b"\x89PNG")


def test_random_sweeps_keep_one_panel(paper_scenario):
    rng = np.random.default_rng(0)
    rows = [
        {"x0": str(x), "y0": "8", "psi0": str(p), "status": "no_path", "planning_time_s": "0.02"}
        for x, p in zip(rng.uniform(15, 25, 20), rng.uniform(-0.4, 0.4, 20))
    ]
    assert [psi for psi, _ in sweep_plot.heading_groups(rows)] == [None]
    assert len(sweep_plot.sweep_figure(paper_scenario, rows).axes) == 2


@pytest.mark.slow
def test_sweep_csv_rows_render(tmp_path):
    out = tmp_path / "s"
    res = CliRunner().invoke(
        app,
        ["sweep", str(PAPER), "--x", "18:20:2", "--y", "8.75", "--psi", "-0.2:0.2:2", "-j", "1", "-q", "-o", str(out)],
    )
    assert res.exit_code == 0, res.output
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert len(rows) == 4 and (out / "sweep.png").is_file()
