"""What a reader takes from a plan folder is bounded before it is built: a forged but 'whole' folder (its
manifest re-recorded to match) holding an .npz that declares gigabytes is refused from the array headers,
without allocating them."""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from hastar_cli.cli.app import app
from hastar_cli.io.folders import MANIFEST, npz_array_bytes, npz_bytes

SMALL = """
name: small
map:
  bounds: [0, 0, 20, 10]
  resolution: 0.1
  obstacles:
    - [[8, 6], [12, 6], [12, 10], [8, 10]]
planner: {speed: 1.0, max_expansions: 2000}
start: {x: 3, y: 3, psi: 0}
goal: {x: 14, y: 4.5, psi: 0}
"""


def bomb(shape: tuple[int, ...]) -> bytes:
    """An .npz of a few hundred bytes whose one array header declares ``shape`` float64 values."""
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(header, {"descr": "<f8", "fortran_order": False, "shape": shape})
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("samples.npy", header.getvalue())
        zf.writestr("path.npy", header.getvalue())
    return out.getvalue()


def test_declared_sizes_are_read_from_the_headers():
    assert npz_array_bytes(npz_bytes(a=np.zeros((3, 4, 3)), b=np.arange(5, dtype=np.int32))) == 3 * 4 * 3 * 8 + 5 * 4
    raw = bomb((100_000, 10_000, 3))
    assert len(raw) < 1000 and npz_array_bytes(raw) == 2 * 100_000 * 10_000 * 3 * 8


def test_render_refuses_an_npz_bomb_in_a_whole_looking_folder(tmp_path):
    scen = tmp_path / "s.yaml"
    scen.write_text(SMALL)
    out = tmp_path / "out"
    assert CliRunner().invoke(app, ["plan", str(scen), "--out", str(out), "--no-render", "-q"]).exit_code == 0
    (out / "branches.npz").write_bytes(bomb((100_000, 10_000, 3)))
    man = json.loads((out / MANIFEST).read_text())
    man["sha256"]["branches.npz"] = hashlib.sha256((out / "branches.npz").read_bytes()).hexdigest()
    (out / MANIFEST).write_text(json.dumps(man))
    before = sorted(p.name for p in Path(out).iterdir())
    r = CliRunner().invoke(app, ["render", str(out), "-q"])
    assert r.exit_code == 2 and r.stdout == ""
    assert r.stderr == f"{out / 'branches.npz'}: its arrays would take 44.7 GiB in memory; refusing to load it\n"
    assert sorted(p.name for p in Path(out).iterdir()) == before
