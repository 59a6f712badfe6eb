"""Gear segments and their exact integration, against answers checkable by hand."""

from __future__ import annotations

import math

import numpy as np

from hastar_cli.trajectory.segments import integrate, split_segments


def test_quarter_circle_at_full_lock():
    L, delta = 2.8, 0.75
    R = L / math.tan(delta)
    n = 200
    s = np.full(n, math.pi * R / 2 / n)
    end = integrate(np.zeros(3), s, np.full(n, 1.0 / R))[-1]
    assert np.allclose(end, [R, R, math.pi / 2], atol=1e-12)


def test_segments_reproduce_the_path_rows(paper_result):
    path = paper_result.path.copy()
    segs = split_segments(path, 2.896, 0.05)
    assert len(segs) == 1 and segs[0].gear == -1  # the paper's path: reverse only, one gear
    poses = segs[0].poses()
    # every row of the path is a node of the segment (steps subdivided to at most 5 cm)
    node_s = np.concatenate([[0.0], np.cumsum(segs[0].h)])
    row_s = np.concatenate([[0.0], np.cumsum(np.abs(path[:-1, 4]) * np.diff(path[:, 0]))])
    idx = np.searchsorted(node_s, row_s - 1e-9)
    assert np.abs(poses[idx] - path[:, 1:4]).max() < 1e-6
    assert segs[0].h.max() <= 0.05 + 1e-12


def test_gear_changes_split_segments():
    rows = np.array(
        [[0.0, 0, 0, 0, 1.0, 0.3], [1.0, 0, 0, 0, 1.0, 0.0], [2.0, 0, 0, 0, -1.0, -0.3], [3.0, 0, 0, 0, -1, 0]]
    )
    rows[1, 1:4] = integrate(rows[0, 1:4], np.array([1.0]), np.array([math.tan(0.3) / 2.8]))[-1]
    rows[2, 1:4] = integrate(rows[1, 1:4], np.array([1.0]), np.array([0.0]))[-1]
    segs = split_segments(rows, 2.8, 0.05)
    assert [s.gear for s in segs] == [1, -1]
    assert abs(segs[0].length - 2.0) < 1e-12 and abs(segs[1].length - 1.0) < 1e-12
