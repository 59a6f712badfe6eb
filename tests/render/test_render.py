"""Pictures of a saved plan (hastar_cli.render.figures, `hastar render`): structure, not pixels.

Renders use a small dpi and few frames so the whole file runs in seconds.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from typer.testing import CliRunner

import hastar_cli
from hastar_cli.cli.app import app
from hastar_cli.errors import RenderError
from hastar_cli.geometry.vehicle import Vehicle
from hastar_cli.io.folders import MANIFEST, read_manifest, write_files
from hastar_cli.io.plan_files import plan_files
from hastar_cli.render import figures as render

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "scenarios" / "paper_reverse_parking.yaml"
SMALL = render.RenderOptions(fps=10, dpi=30, frames=6, pause_s=1.0)
SMALL_ARGS = ["--fps", "10", "--dpi", "30", "--frames", "6"]
DATA_FILES = {"scenario.yaml", "summary.json", "steering.csv", "branches.npz"}


def _saved_plan(folder: Path, scenario) -> Path:
    write_files(folder, plan_files(hastar_cli.plan(scenario), scenario))
    return folder


@pytest.fixture(scope="module")
def paper_scenario():
    return hastar_cli.load_scenario(PAPER)


@pytest.fixture(scope="module")
def plan_only(tmp_path_factory, paper_scenario) -> Path:
    """A folder as `hastar plan --no-render` leaves it (never modified by tests)."""
    return _saved_plan(tmp_path_factory.mktemp("plan_only"), paper_scenario)


@pytest.fixture(scope="module")
def rendered(tmp_path_factory, plan_only) -> Path:
    folder = tmp_path_factory.mktemp("rendered") / "paper"
    shutil.copytree(plan_only, folder)
    # The GIF uses pause_s=1.0 (not reachable from the CLI) to check the final-frame pause.
    assert render.render_folder(folder, SMALL) == list(render.PICTURES)
    return folder


@pytest.fixture(scope="module")
def no_path(tmp_path_factory, paper_scenario) -> Path:
    planner = paper_scenario.planner.model_copy(update={"max_expansions": 40})
    sc = paper_scenario.model_copy(update={"planner": planner, "name": "paper_no_path"})
    folder = _saved_plan(tmp_path_factory.mktemp("no_path"), sc)
    render.render_folder(folder, SMALL)
    return folder


def _copy(src: Path, dst: Path, with_pictures: bool = False) -> Path:
    shutil.copytree(src, dst)
    if not with_pictures:
        for name in render.PICTURES:
            (dst / name).unlink(missing_ok=True)
    return dst


# --------------------------------------------------------------------------- the files


@pytest.mark.slow
def test_gif_frames_size_and_timing(rendered):
    data = (rendered / "maneuver.gif").read_bytes()
    frames = iio.imread(data, index=None, extension=".gif")
    view = render.Scene(render.load_plan(rendered)).view
    w, h = render.gif_frame_size(view, SMALL.dpi)
    assert w == round(render.GIF_WIDTH_IN * 30) == 192
    assert frames.shape[:3] == (6, h, w)
    assert len({f.tobytes() for f in frames}) == 6  # the vehicle moves in every frame
    durations = [iio.immeta(data, index=i, extension=".gif")["duration"] for i in range(6)]
    assert durations == [100] * 5 + [100 + 1000]  # 10 fps, then a 1 s pause on the final frame
    assert iio.immeta(data, extension=".gif")["loop"] == 0


@pytest.mark.slow
def test_default_gif_frame_count_does_not_follow_path_length(rendered):
    assert len(render.gif_times(12.7, 80)) == 80  # paper path: 128 rows
    assert len(render.gif_times(127.0, 80)) == 80
    t = render.gif_times(12.7, 80)
    assert t[0] == 0.0 and t[-1] == pytest.approx(12.7)  # the full maneuver
    assert len(render.gif_times(0.05, 80)) == 6  # shorter than 80 caption steps of 0.01 s
    assert len(render.gif_times(0.0, 80)) == 1


@pytest.mark.parametrize(
    "name, width_in", [("map.png", 13.0), ("primitives.png", 8.0), ("path.png", 8.0), ("steering.png", 8.0)]
)
def test_pngs_read_back_with_the_configured_size(rendered, name, width_in):
    img = iio.imread(rendered / name)
    assert img.ndim == 3 and img.shape[2] in (3, 4)
    assert img.shape[1] == round(width_in * SMALL.dpi)
    assert 0.2 * img.shape[1] < img.shape[0] < 1.5 * img.shape[1]
    assert img[..., :3].std() > 10  # not a blank canvas


def test_pictures_join_the_manifest_and_a_new_plan_removes_them(rendered, tmp_path, paper_scenario):
    names = read_manifest(rendered)
    assert set(render.PICTURES) | DATA_FILES | {"path.csv", MANIFEST} == names
    folder = _copy(rendered, tmp_path / "again", with_pictures=True)
    (folder / "notes.txt").write_text("mine")
    _saved_plan(folder, paper_scenario)  # `hastar plan --no-render` into the same folder
    assert not any((folder / n).exists() for n in render.PICTURES)  # no pictures of an older plan
    assert (folder / "notes.txt").read_text() == "mine"


def test_write_files_merge_keeps_entries(tmp_path):
    write_files(tmp_path, {"a.txt": "1", "b.txt": "2"})
    (tmp_path / "b.txt").unlink()
    names = write_files(tmp_path, {"c.txt": "3"}, merge=True)
    assert names == ["a.txt", "c.txt", MANIFEST]  # b.txt is gone, so it leaves the manifest
    assert (tmp_path / "a.txt").read_text() == "1"
    assert write_files(tmp_path, {"c.txt": "4"}) == ["c.txt", MANIFEST]
    assert not (tmp_path / "a.txt").exists()


# --------------------------------------------------------------------------- the CLI


@pytest.mark.slow
def test_cli_render_reproduces_the_files(rendered, tmp_path):
    folder = _copy(rendered, tmp_path / "copy")
    res = CliRunner().invoke(app, ["render", str(folder), *SMALL_ARGS])
    assert res.exit_code == 0, res.output
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        f"drew maneuver.gif, map.png, primitives.png, path.png, steering.png in {folder}/ ("
    )
    for name in ("map.png", "primitives.png", "path.png", "steering.png"):
        assert (folder / name).read_bytes() == (rendered / name).read_bytes(), name
    # Same frames as the library call; only the final pause differs (the CLI's is 2 s).
    a = iio.imread(folder / "maneuver.gif", index=None)
    b = iio.imread(rendered / "maneuver.gif", index=None)
    assert np.array_equal(a, b)


def _rehash(folder: Path) -> None:
    """Re-record the manifest after a test edited the folder by hand, as a forger would: the folder is
    then 'whole' again and what is left to catch is the damage inside the files."""
    man = json.loads((folder / MANIFEST).read_text())
    man["files"] = [n for n in man["files"] if (folder / n).exists()]
    man["sha256"] = {n: hashlib.sha256((folder / n).read_bytes()).hexdigest() for n in man["files"] if n != MANIFEST}
    (folder / MANIFEST).write_text(json.dumps(man))


def _corrupt(folder: Path, how: str) -> None:
    _damage(folder, how)
    _rehash(folder)


def _damage(folder: Path, how: str) -> None:
    if how == "no summary":
        (folder / "summary.json").unlink()
    elif how == "summary not json":
        (folder / "summary.json").write_text("{status: success")
    elif how == "summary status":
        (folder / "summary.json").write_text(json.dumps({"status": "maybe"}))
    elif how == "no path":
        (folder / "path.csv").unlink()
    elif how == "path not numbers":
        text = (folder / "path.csv").read_text().splitlines()
        text[3] = "0.2,oops,1,2,3,4"
        (folder / "path.csv").write_text("\n".join(text))
    elif how == "path wrong header":
        (folder / "path.csv").write_text("a,b\n1,2\n")
    elif how == "branches garbage":
        (folder / "branches.npz").write_bytes(b"PK\x03\x04 not really a zip")
    elif how == "branches missing array":
        np.savez(folder / "branches.npz", other=np.zeros(3))
    elif how == "branches bad index":
        with np.load(folder / "branches.npz") as z:
            arrays = dict(z)
        arrays["path"] = np.array([0, 10_000])
        np.savez(folder / "branches.npz", **arrays)
    elif how == "scenario invalid":
        (folder / "scenario.yaml").write_text("map: {bounds: [0, 0, 1]}\n")
    elif how == "no scenario":
        (folder / "scenario.yaml").unlink()
    else:  # pragma: no cover
        raise AssertionError(how)


CORRUPTIONS = {
    "no summary": "summary.json: no such file",
    "summary not json": "summary.json: not valid JSON",
    "summary status": "summary.json: status must be one of",
    "no path": "path.csv: no such file (summary.json says status success)",
    "path not numbers": "path.csv: line 4, column x: not a number ('oops')",
    "path wrong header": "path.csv: missing column(s)",
    "branches garbage": "branches.npz: not a readable .npz archive",
    "branches missing array": "branches.npz: missing array(s) samples, path",
    "branches bad index": "branches.npz: path refers to branches outside",
    "scenario invalid": "scenario.yaml: ",
    "no scenario": "scenario.yaml: no such file",
}


@pytest.mark.slow
@pytest.mark.parametrize("how", sorted(CORRUPTIONS))
def test_cli_render_bad_input_is_one_line_exit_2(plan_only, tmp_path, how):
    folder = _copy(plan_only, tmp_path / "bad")
    _corrupt(folder, how)
    res = CliRunner().invoke(app, ["render", str(folder), *SMALL_ARGS])
    assert res.exit_code == 2
    assert res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert CORRUPTIONS[how] in lines[0]
    assert "Traceback" not in res.output
    assert not any((folder / n).exists() for n in render.PICTURES)


@pytest.mark.parametrize("how", ["path not numbers", "no scenario", "summary status"])
def test_cli_render_refuses_a_folder_it_cannot_prove_whole(plan_only, tmp_path, how):
    # The same damage without the manifest re-recorded: caught before any file is parsed, one line.
    folder = _copy(plan_only, tmp_path / "bad")
    _damage(folder, how)
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    res = CliRunner().invoke(app, ["render", str(folder), *SMALL_ARGS])
    assert res.exit_code == 2 and res.stdout == ""
    assert res.stderr.count("\n") == 1 and "the folder is not one whole run" in res.stderr, res.stderr
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before  # and nothing was written


@pytest.mark.parametrize("target", ["missing", "file"])
def test_cli_render_not_a_plan_folder(tmp_path, target):
    path = tmp_path / "x"
    if target == "file":
        path.write_text("hello")
    res = CliRunner().invoke(app, ["render", str(path)])
    assert res.exit_code == 2
    assert res.stderr.strip() == f"{path}: " + (
        "no such folder" if target == "missing" else "not a folder (expected a folder written by `hastar plan`)"
    )


@pytest.mark.slow
def test_render_options_are_checked(plan_only):
    with pytest.raises(RenderError, match="fps 0"):
        render.RenderOptions(fps=0)
    res = CliRunner().invoke(app, ["render", "anywhere", "--frames", "1"])
    assert res.exit_code == 2
    before = sorted(p.name for p in plan_only.iterdir())
    res = CliRunner().invoke(app, ["render", str(plan_only), "--dpi", "600", "--frames", "1000"])
    assert res.exit_code == 2
    assert res.stderr.startswith(f"{plan_only / 'maneuver.gif'}: 1000 frames of 3840x") and res.stderr.count("\n") == 1
    assert sorted(p.name for p in plan_only.iterdir()) == before


@pytest.mark.slow
def test_bad_input_in_a_real_process(plan_only, tmp_path):
    folder = _copy(plan_only, tmp_path / "bad")
    _corrupt(folder, "branches garbage")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli.app", "render", str(folder)],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "branches.npz: not a readable .npz archive" in proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.slow
def test_plan_renders_after_planning(tmp_path, monkeypatch):
    monkeypatch.setattr(render, "RenderOptions", lambda **kw: dataclasses.replace(SMALL, **kw))
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["plan", str(PAPER), "--out", str(out), "--quiet"])
    assert res.exit_code == 0, res.output
    assert res.output == ""
    assert all((out / n).is_file() for n in render.PICTURES)


def test_plan_keeps_its_files_when_rendering_fails(tmp_path, monkeypatch):
    def broken(folder, options=None, progress=None):
        raise RenderError(f"{folder}/maneuver.gif: cannot draw")

    monkeypatch.setattr(render, "render_folder", broken)
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["plan", str(PAPER), "--out", str(out)])
    assert res.exit_code == 2
    assert res.stderr.strip() == f"{out}/maneuver.gif: cannot draw"
    assert res.stdout.startswith("success: ")
    assert read_manifest(out) == DATA_FILES | {"path.csv", MANIFEST}
    assert not any((out / n).exists() for n in render.PICTURES)


# --------------------------------------------------------------------------- no path, and the drawing's geometry


@pytest.mark.slow
def test_no_path_renders_the_partial_path_marked_as_such(no_path):
    saved = render.load_plan(no_path)
    assert saved.status == "no_path" and saved.path_file == "partial_path.csv"
    assert all((no_path / n).is_file() for n in render.PICTURES)
    scene = render.Scene(saved)
    legend = [t.get_text() for t in render.figure_primitives(scene, 30).legends[0].get_texts()]
    assert any(t.startswith("best partial path (no path found)") for t in legend)
    assert any(t.startswith("collision-free branches (") for t in legend)
    title = render.figure_steering(scene, 30).axes[0].get_title()
    assert "best partial path" in title
    frames = iio.imread(no_path / "maneuver.gif", index=None)
    assert len(frames) == SMALL.frames


@pytest.mark.slow
def test_a_partial_path_that_never_left_the_start(no_path, tmp_path):
    folder = _copy(no_path, tmp_path / "start_only")
    rows = (folder / "partial_path.csv").read_text().splitlines()
    (folder / "partial_path.csv").write_text("\n".join(rows[:2]) + "\n")
    (folder / "steering.csv").write_text("index,t_start,t_end,delta,v\n")
    np.savez(folder / "branches.npz", samples=np.zeros((0, 11, 3)), path=np.zeros(0, dtype=np.int64))
    _rehash(folder)
    assert render.render_folder(folder, SMALL) == list(render.PICTURES)
    assert len(iio.imread(folder / "maneuver.gif", index=None)) == 1


def test_vehicle_shapes_by_hand():
    v = Vehicle(wheelbase=2.0, length=4.0, width=2.0, rear_overhang=1.0, max_steer=0.75)
    s = render.vehicle_shapes(v, (0.0, 0.0, 0.0), 0.0)
    assert np.allclose(s["body"], [[-1, -1], [3, -1], [3, 1], [-1, 1]])
    assert np.allclose(s["rear_axle"][:, 0], 0.0) and np.allclose(s["front_axle"][:, 0], 2.0)
    fl = s["wheel_fl"]
    assert np.allclose(fl.mean(axis=0), [2.0, s["rear_axle"][1, 1]])  # front-left wheel on the front axle
    assert np.ptp(fl[:, 0]) > np.ptp(fl[:, 1])  # straight: the wheel's long side along x
    turned = render.vehicle_shapes(v, (0.0, 0.0, 0.0), math.pi / 2)["wheel_fl"]
    assert np.allclose(turned.mean(axis=0), fl.mean(axis=0))
    assert np.allclose(np.ptp(turned[:, 1]), np.ptp(fl[:, 0]))  # turned 90 degrees: now along y
    moved = render.vehicle_shapes(v, (5.0, 1.0, math.pi), 0.0)["body"]
    assert np.allclose(moved, [[6, 2], [2, 2], [2, 0], [6, 0]])  # rotated half a turn about the rear axle


def test_direction_runs_merge_contiguous_actions():
    st = np.array([[0, 0, 1, 0.1, -1], [1, 1, 2, 0.2, -1], [2, 2, 3, 0.0, 1], [3, 3, 3.5, 0.0, -1]])
    assert render.direction_runs(st) == [(0, 2, -1), (2, 3, 1), (3, 3.5, -1)]
    assert render.direction_runs(np.zeros((0, 5))) == []


def test_footprint_times_are_regular():
    assert np.allclose(render.footprint_times(12.7, 1.0), list(range(13)) + [12.7])
    assert np.allclose(render.footprint_times(3.1, 1.0), [0, 1, 2, 3.1])  # 0.1 s left: moved to the end
    assert len(render.footprint_times(1000.0, 1.0)) <= 26


@pytest.mark.slow
def test_planning_never_imports_matplotlib():
    code = (
        "import sys, hastar_cli\n"
        f"r = hastar_cli.plan(hastar_cli.load_scenario({str(PAPER)!r}))\n"
        "assert r.status == 'success', r.status\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('matplotlib', 'imageio', 'PIL')))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


def test_cli_defaults_are_the_render_options_defaults():
    import typer.main

    params = {p.name: p.default for p in typer.main.get_command(app).commands["render"].params}
    d = render.RenderOptions()
    assert (params["fps"], params["dpi"], params["frames"]) == (d.fps, d.dpi, d.frames)


@pytest.mark.slow
def test_progress_counts_every_frame_and_picture(rendered, tmp_path):
    calls = []
    render.render_files(render.load_plan(rendered), SMALL, lambda done, total: calls.append((done, total)))
    assert calls == [(k, SMALL.frames + 4) for k in range(1, SMALL.frames + 5)]


def test_caption_reads_as_one_line():
    fig = render._figure(6.4, 1.0, 50)
    cap = render.Caption(fig, 10.0, 20.0, duration=12.7, max_speed=1.0)
    assert cap.text(4.82, -1.0, 0.75) == "t =  4.82 s    v = -1.00 m/s    δ = +0.750 rad (+43.0°)"
    assert cap.text(12.7, -1.0, -0.35) == "t = 12.70 s    v = -1.00 m/s    δ = -0.350 rad (-20.1°)"


@pytest.mark.slow
def test_quiet_render_of_a_wide_lot_prints_nothing(tmp_path):
    """The GIF keeps a wide lot's aspect by moving its data limits; matplotlib's log line about it used to reach
    stderr through -q (found by the probe)."""
    import subprocess
    import sys

    scen = tmp_path / "wide.yaml"
    scen.write_text(
        "map: {bounds: [0, 0, 60, 8], resolution: 0.1, obstacles: [[[20, 0], [22, 0], [22, 5], [20, 5]]]}\n"
        "planner: {max_expansions: 300}\n"
        "start: {x: 50, y: 4, psi: 0}\ngoal: {x: 10, y: 4, psi: 0}\n"
    )
    r = subprocess.run(
        [sys.executable, "-m", "hastar_cli.cli", "plan", str(scen), "-q", "-o", str(tmp_path / "out")],
        capture_output=True,
        text=True,
    )
    assert (tmp_path / "out" / "maneuver.gif").is_file(), r.stderr
    # (a no_path result still prints its line on stdout, and the paper configuration's hint on stderr)
    assert [ln for ln in r.stderr.splitlines() if not ln.startswith("hint: ")] == []
