"""Command-line edits of a scenario: ``--start X,Y,PSI``, ``--goal X,Y,PSI``, ``--set KEY=VALUE``.

They change the scenario's data before it is validated, so an edited value gets exactly the checks (and the
messages) the file's own would, and the scenario the command then uses -- the one ``hastar plan`` writes to
``scenario.yaml`` -- holds the edited values.  A problem with an edited field names the option, e.g.
``--set planner.heuristic=fast: planner.heuristic: Input should be 'quadratic', ...``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from hastar_cli.errors import HastarError, ScenarioError


@dataclass(frozen=True)
class Edit:
    """One edit: the option as typed (for messages), the dotted key path, the new value."""

    flag: str
    keys: tuple[str, ...]
    value: Any


@dataclass
class Overrides:
    edits: list[Edit] = field(default_factory=list)

    def __bool__(self) -> bool:
        return bool(self.edits)

    @classmethod
    def parse(cls, start: str | None = None, goal: str | None = None, sets: list[str] | None = None) -> Overrides:
        edits = [_pose_edit("--start", "start", start)] if start is not None else []
        if goal is not None:
            edits.append(_pose_edit("--goal", "goal", goal))
        edits += [_set_edit(s) for s in sets or []]
        return cls(edits)

    def apply(self, data: dict) -> dict:
        """``data`` (a scenario as plain data) with every edit made, in order; ``data`` is not changed."""
        import copy

        data = copy.deepcopy(data)
        for e in self.edits:
            node = data
            for depth, k in enumerate(e.keys[:-1]):
                nxt = node.get(k)
                if nxt is None:
                    nxt = node[k] = {}
                elif not isinstance(nxt, dict):
                    where = ".".join(e.keys[: depth + 1])
                    raise ScenarioError(e.flag, where, f"is not a section (it holds {type(nxt).__name__})")
                node = nxt
            node[e.keys[-1]] = e.value
        return data

    def blame(self, exc: HastarError) -> HastarError:
        """``exc`` re-addressed to the option that set its field, when one did (else ``exc`` itself)."""
        if not isinstance(exc, ScenarioError) or not exc.field:
            return exc
        for e in reversed(self.edits):
            key = ".".join(e.keys)
            if exc.field == key or exc.field.startswith(key + ".") or exc.field.startswith(key + "["):
                return ScenarioError(e.flag, exc.field, exc.message)
        return exc


def _pose_edit(flag: str, key: str, text: str) -> Edit:
    parts = [p.strip() for p in text.split(",")]
    usage = f"expected X,Y,PSI (three numbers: metres, metres, radians), got {text!r}"
    if len(parts) != 3:
        raise ScenarioError(f"{flag} {text}", "", usage)
    try:
        x, y, psi = (float(p) for p in parts)
    except ValueError:
        raise ScenarioError(f"{flag} {text}", "", usage) from None
    if not all(math.isfinite(v) for v in (x, y, psi)):
        raise ScenarioError(f"{flag} {text}", "", "the pose must be finite numbers")
    return Edit(f"{flag} {text}", (key,), {"x": x, "y": y, "psi": psi})


def _set_edit(text: str) -> Edit:
    import yaml

    flag = f"--set {text}"
    key, sep, raw = text.partition("=")
    keys = tuple(k.strip() for k in key.split("."))
    if not sep or not all(keys):
        raise ScenarioError(flag, "", "expected KEY=VALUE with a dotted key, e.g. --set planner.heuristic=max")
    from hastar_cli.scenario.loader import parse_value

    try:
        value = parse_value(raw) if raw.strip() else None
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ScenarioError(flag, key.strip(), f"the value is not valid YAML: {problem}") from None
    if value is None:
        raise ScenarioError(flag, key.strip(), "no value after '=' (write e.g. --set planner.time_limit=10)")
    return Edit(flag, keys, value)
