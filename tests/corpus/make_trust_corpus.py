"""Writes tests/corpus/trust/*: scenario + path CSV pairs `hastar verify` must NOT verify, and expected.yaml
(run from tests/corpus; the output is committed).  One case per class of issue 14's soundness holes, from
this project's own cases (the reporters' originals are held back):

* spike_*       a wall drawn as a spike out and back, the return edge crossing the outgoing one by eps;
                the path crosses the spike's far half (the old repair reached only half-way)
* thin_*        a rectangle whose width is a float's dust (1e-300 ... 1e-16) beside other obstacles;
                the path drives through it (the old union of obstacles dropped it)
* arc_*         a forward full-lock arc of more than half a turn between two rows, in a reverse-only lot
                (the old check compared the chord with the wrapped heading change)
* longway_*     rows whose own arc misses the next row (delta written rounded) and whose v says forward:
                the car drove the long way round the circle, through a block the short way misses
* against_v     a straight step backwards whose v says forward
* poses_*       the same holes with pose-only rows (x, y, psi [+ direction])
"""

import math
import pathlib

import yaml

root = pathlib.Path("trust")
root.mkdir(exist_ok=True)
L, D = 2.896, 0.75
K = math.tan(D) / L
R = 1.0 / K
VEH = {"wheelbase": L, "length": 4.878, "width": 1.935}
cases = {}  # name -> (scenario dict, rows, header, failing check)


def lot(obstacles, start, goal, **planner):
    return {
        "name": "trust",
        "map": {"bounds": [0, 0, 40, 40], "resolution": 0.1, "obstacles": obstacles},
        "vehicle": VEH,
        "planner": {"speed": 1.0, "directions": "both", **planner},
        "start": {"x": start[0], "y": start[1], "psi": start[2]},
        "goal": {"x": goal[0], "y": goal[1], "psi": goal[2]},
    }


def straight(x0, x1, y, v=1.0, dt=0.1):
    n = int(round(abs(x1 - x0) / (abs(v) * dt)))
    return [[i * dt, x0 + i * dt * abs(v), y, 0.0, v, 0.0] for i in range(n + 1)]


def arc(turn, v, delta, x0=20.0, y0=20.0):
    k = math.tan(delta) / L
    s = turn / abs(k) * (1 if v > 0 else -1)
    half = 0.5 * k * s
    chord = s * math.sin(half) / half
    end = (x0 + chord * math.cos(half), y0 + chord * math.sin(half), k * s)
    return [[0.0, x0, y0, 0.0, v, delta], [abs(s / v), *end, v, delta]]


for eps in (1e-13, 1e-11, 0.0):
    wall = [[19, 0.5], [21, 0.5], [21, 1.5], [20, 1.5], [20, 39], [20 + eps, 39], [20 - eps, 1.5], [19, 1.5]]
    rows = straight(5.0, 35.0, 30.0)
    cases[f"spike_{eps:g}"] = (lot([wall], (5, 30, 0), (35, 30, 0)), rows, None, "collision")
for w in (1e-300, 1e-30, 1e-16):
    obs = [
        {"center": [20, 20], "size": [w, 40], "heading": 0.0},
        {"center": [2, 38], "size": [1, 1]},
        [[36, 36], [38, 36], [38, 38], [36, 38]],
    ]
    cases[f"thin_{w:g}"] = (lot(obs, (5, 20, 0), (35, 20, 0)), straight(5.0, 35.0, 20.0), None, "collision")
for deg in (200, 270, 359):
    rows = arc(math.radians(deg), 1.0, D)
    cases[f"arc_{deg}"] = (
        lot([[[1, 1], [2, 1], [2, 2]]], rows[0][1:4], rows[-1][1:4], speed=-1.0, directions="reverse"),
        rows,
        None,
        "direction",
    )
rows = arc(math.radians(270), 1.0, D)
for r in rows:
    r[5] = 0.7499  # rounded in the file: the row's own arc misses the next row by 2.5 cm
block = [
    [20 + R - 0.3, 20 + R - 0.3],
    [20 + R + 0.3, 20 + R - 0.3],
    [20 + R + 0.3, 20 + R + 0.3],
    [20 + R - 0.3, 20 + R + 0.3],
]
cases["longway_270"] = (lot([block], rows[0][1:4], rows[-1][1:4]), rows, None, "collision")
rows = straight(10.0, 20.0, 20.0)
xs = [r[1] for r in rows][::-1]
for r, x in zip(rows, xs):
    r[1] = x
cases["against_v"] = (lot([[[1, 1], [2, 1], [2, 2]]], rows[0][1:4], rows[-1][1:4]), rows, None, "direction")
# pose-only versions
sc, rows, _, _ = cases["spike_1e-13"]
cases["poses_spike"] = (sc, [r[1:4] for r in rows], ["x", "y", "psi"], "collision")
sc, rows, _, _ = cases["thin_1e-300"]
cases["poses_thin"] = (sc, [r[1:4] for r in rows], ["x", "y", "psi"], "collision")
sc, rows, _, _ = cases["arc_270"]
dense = []
for i in range(31):  # the same forward arc as 31 poses
    s = (math.radians(270) / K) * i / 30
    dense.append([20 + math.sin(K * s) / K, 20 + (1 - math.cos(K * s)) / K, K * s])
cases["poses_forward_in_reverse_lot"] = (sc, dense, ["x", "y", "psi"], "direction")
cases["poses_direction_contradicts"] = (
    lot([[[1, 1], [2, 1], [2, 2]]], dense[0], dense[-1]),
    [p + [-1] for p in dense],
    ["x", "y", "psi", "direction"],
    "direction",
)

expected = {}
for name, (sc, rows, header, check) in cases.items():
    (root / f"{name}.yaml").write_text(yaml.safe_dump(sc, sort_keys=False, default_flow_style=None, width=140))
    header = header or ["t", "x", "y", "psi", "v", "delta"]
    text = ",".join(header) + "\n" + "".join(",".join(repr(float(v)) for v in row) + "\n" for row in rows)
    (root / f"{name}.csv").write_text(text)
    expected[name] = {"fails": check}
with open(root / "expected.yaml", "w") as fh:
    fh.write("# case -> the check `hastar verify trust/CASE.yaml trust/CASE.csv` must FAIL (exit 1, NOT verified).\n")
    yaml.safe_dump(expected, fh, sort_keys=True)
print(len(expected), "cases")
