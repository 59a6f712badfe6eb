"""What defines a sweep, recorded beside its ``sweep.csv`` so that ``--resume`` never mixes two sweeps.

A sweep's rows mean something only for the scenario they were planned on and the poses it was asked
for.  :func:`sweep_identity` records both when a sweep starts (``sweep_definition.json``): a SHA-256 of
the scenario as used -- everything but its name, start pose and ``sweep:`` section, which only choose
poses -- and a SHA-256 of the pose list as written in the CSV (the grid or random form resolved, every
pose exactly).  The scenario itself is kept too, so a refused resume can say what changed
(:func:`what_changed`: "the goal moved 0.25 m", "planner.speed changed (1.0 -> 2.0)").
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Sequence

from hastar_cli import __version__
from hastar_cli.scenario.spec import Scenario

RECORD_NAME = "sweep_definition.json"
#: Scenario fields that do not change what a pose's row means (they only name or choose poses).
NOT_DEFINING = ("name", "start", "sweep")


def _sha(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)


def sweep_identity(scenario: Scenario, definition: dict, keys: Sequence[tuple[str, str, str]]) -> dict:
    """The record of one sweep: ``definition`` is :meth:`SweepDefinition.as_dict`, ``keys`` the poses as
    written in ``sweep.csv`` (:func:`~hastar_cli.sweep.runner.pose_key`), in sweep order."""
    used = {k: v for k, v in scenario.model_dump(mode="json").items() if k not in NOT_DEFINING}
    return {
        "written_by": "hastar",
        "hastar_version": __version__,
        "scenario_sha256": _sha(_canonical(used)),
        "poses_sha256": _sha("\n".join(",".join(k) for k in keys)),
        "definition": definition,
        "scenario": used,
    }


def what_changed(old: dict, new: dict) -> str | None:
    """None when ``old`` and ``new`` define the same sweep, else a short phrase saying what changed."""
    if old.get("scenario_sha256") != new["scenario_sha256"]:
        return _scenario_change(old.get("scenario"), new["scenario"])
    if old.get("poses_sha256") != new["poses_sha256"]:
        return _poses_change(old.get("definition"), new["definition"])
    return None


def _num(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def _scenario_change(old, new: dict) -> str:
    if not isinstance(old, dict):
        return "the scenario changed"
    og, ng = old.get("goal"), new.get("goal")
    if og != ng and isinstance(og, dict) and isinstance(ng, dict):
        try:
            dist = math.hypot(float(ng["x"]) - float(og["x"]), float(ng["y"]) - float(og["y"]))
            parts = [f"{k} {_num(og[k])} -> {_num(ng[k])}" for k in ("x", "y", "psi") if og.get(k) != ng.get(k)]
        except (KeyError, TypeError, ValueError):
            return "the goal changed"
        what = f"the goal moved {dist:.3g} m" if dist > 0 else "the goal turned"
        return f"{what} ({', '.join(parts)})"
    om, nm = old.get("map"), new.get("map")
    if isinstance(om, dict) and isinstance(nm, dict) and om.get("obstacles") != nm.get("obstacles"):
        a, b = om.get("obstacles") or [], nm.get("obstacles") or []
        if len(a) != len(b):
            return f"the obstacles changed ({len(a)} -> {len(b)} obstacles)"
        first = next(i for i, (p, q) in enumerate(zip(a, b)) if p != q)
        return f"obstacle {first} changed"
    where = _first_difference(old, new, "")
    return f"{where[0]} changed ({where[1]} -> {where[2]})" if where else "the scenario changed"


def _first_difference(a, b, path: str) -> tuple[str, str, str] | None:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in list(b) + [k for k in a if k not in b]:
            if a.get(k) != b.get(k):
                return _first_difference(a.get(k), b.get(k), f"{path}.{k}" if path else str(k))
        return None
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (p, q) in enumerate(zip(a, b)):
            if p != q:
                return _first_difference(p, q, f"{path}[{i}]")
        return None
    if a == b:
        return None
    show = [json.dumps(v)[:40] if not isinstance(v, float) else _num(v) for v in (a, b)]
    return path or "the scenario", show[0], show[1]


def _poses_change(old, new: dict) -> str:
    if isinstance(old, dict):
        parts = [
            f"{k} {old.get(k)} -> {new.get(k)}"
            for k in ("mode", "x", "y", "psi", "samples", "seed")
            if old.get(k) != new.get(k)
        ]
        if parts:
            return f"the start poses changed ({', '.join(parts)})"
    return "the start poses changed"
