"""Writing and reading a plan's output folder.  Files are written whole or not at all.

Folder layout (``outputs/<name>/`` by default):

* ``path.csv`` -- ``t,x,y,psi,v,delta`` one row per time_step (success only);
  ``partial_path.csv`` instead when no path was found (the best partial path).
* ``steering.csv`` -- ``index,t_start,t_end,delta,v`` one row per primitive taken.
* ``summary.json`` -- status, timings, counts, errors, verification, parameters.
* ``branches.npz`` -- every collision-free branch the search generated (Fig. 9):
  ``samples`` (B, S+1, 3) x/y/psi, ``parent`` (B,) parent branch or -1,
  ``delta`` (B,), ``speed`` (B,), ``path`` indices of the branches on the path.
* ``scenario.yaml`` -- the scenario exactly as used (all defaults filled in),
  so the folder can be re-rendered or re-verified anywhere.
* ``maneuver.gif``, ``map.png``, ``primitives.png``, ``path.png``,
  ``steering.png`` -- pictures drawn from the files above by ``hastar render``
  (:mod:`hastar_cli.render`); absent after ``hastar plan --no-render``.
* ``manifest.json`` -- the files hastar wrote here; a re-run of ``hastar plan``
  removes those of them it does not write again (so pictures of an older plan
  never sit beside a newer path); ``hastar render`` adds its pictures to it.

Numbers are written with Python's shortest round-trip repr, so the same
input gives byte-identical CSV files.
"""

from __future__ import annotations

import io
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Iterable

import numpy as np

from .errors import OutputError

PATH_HEADER = ["t", "x", "y", "psi", "v", "delta"]
STEERING_HEADER = ["index", "t_start", "t_end", "delta", "v"]
MANIFEST = "manifest.json"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_umask()


def fmt(v: float) -> str:
    """Shortest round-trip decimal; -0.0 written as 0.0."""
    v = float(v)
    if v == 0.0:
        return "0.0"
    return repr(v)


def csv_text(header: list[str], rows: Iterable[Iterable[float]], int_cols: tuple[int, ...] = ()) -> str:
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    for row in rows:
        buf.write(",".join(str(int(v)) if i in int_cols else fmt(v) for i, v in enumerate(row)) + "\n")
    return buf.getvalue()


def json_text(obj) -> str:
    return json.dumps(obj, indent=2, sort_keys=False, allow_nan=False, default=_json_default) + "\n"


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def atomic_write(path: Path, data: bytes | str) -> None:
    """Write to a temporary file beside ``path``, fsync, then rename over it."""
    path = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, _FILE_MODE)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def prepare_out_dir(out: Path) -> Path:
    """Create ``out`` (and parents) or fail with an OutputError; refuse files in the way."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputError(f"{out}: exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{out}: cannot create the output folder: {exc.strerror or exc}") from None
    if not os.access(out, os.W_OK):
        raise OutputError(f"{out}: the output folder is not writable")
    return out


def write_files(out: Path, files: dict[str, bytes | str], merge: bool = False) -> list[str]:
    """Write a consistent set of files into ``out``; returns the manifest's file list.

    Every file is first written in full to a temporary name; only when all are
    written are they renamed into place.  Without ``merge``, files from a
    previous hastar run (listed in its manifest) that this run does not produce
    are removed.  With ``merge`` (adding files to an existing set, as
    ``hastar render`` does) nothing is removed and the manifest keeps its
    entries for files still present.  Nothing else in the folder is touched.
    """
    out = prepare_out_dir(out)
    for name in files:
        if Path(name).name != name or name.startswith("."):
            raise OutputError(f"{name}: refusing to write outside {out}")
    old = read_manifest(out)
    staged: list[tuple[str, Path]] = []
    try:
        for name, data in files.items():
            raw = data.encode("utf-8") if isinstance(data, str) else data
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=out)
            with os.fdopen(fd, "wb") as fh:
                fh.write(raw)
                fh.flush()
                os.fsync(fh.fileno())
            os.chmod(tmp, _FILE_MODE)
            staged.append((name, Path(tmp)))
    except BaseException as exc:
        for _, tmp in staged:
            tmp.unlink(missing_ok=True)
        for leftover in out.glob(".*.tmp"):
            if any(leftover.name.startswith(f".{n}.") for n in files):
                leftover.unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise OutputError(f"{out}: cannot write outputs: {exc.strerror or exc}") from None
        raise
    keep = {n for n in old if n != MANIFEST and (out / n).is_file()} if merge else set()
    names = sorted(set(files) | keep) + [MANIFEST]
    for name, tmp in staged:
        os.replace(tmp, out / name)
    for stale in set() if merge else old - set(names):
        target = out / stale
        if Path(stale).name == stale and target.is_file():
            target.unlink()
    atomic_write(out / MANIFEST, json_text({"written_by": "hastar", "files": names}))
    return names


def read_manifest(out: Path) -> set[str]:
    try:
        data = json.loads((Path(out) / MANIFEST).read_text("utf-8"))
        if data.get("written_by") == "hastar":
            return {str(f) for f in data.get("files", []) if isinstance(f, str)}
    except (OSError, ValueError, AttributeError):
        pass
    return set()


def npz_bytes(**arrays: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def read_csv_table(path: Path, header: list[str], allow_empty: bool = False) -> np.ndarray:
    """Read a numeric CSV with exactly ``header``; raise ValueError with a clear message otherwise.

    ``allow_empty``: a header without data rows gives a (0, len(header)) array
    instead of an error (a steering.csv with no actions).
    """
    text = Path(path).read_text("utf-8")
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines:
        raise ValueError("the file is empty")
    cols = [c.strip() for c in lines[0].split(",")]
    missing = [h for h in header if h not in cols]
    if missing:
        raise ValueError(f"missing column(s) {', '.join(missing)} (header must hold {','.join(header)})")
    idx = [cols.index(h) for h in header]
    rows = []
    for n, ln in enumerate(lines[1:], start=2):
        parts = ln.split(",")
        if len(parts) != len(cols):
            raise ValueError(f"line {n}: expected {len(cols)} values, found {len(parts)}")
        try:
            vals = [float(parts[i]) for i in idx]
        except ValueError:
            raise ValueError(f"line {n}: not a number") from None
        if not all(math.isfinite(v) for v in vals):
            raise ValueError(f"line {n}: NaN or infinite value")
        rows.append(vals)
    if not rows:
        if allow_empty:
            return np.zeros((0, len(header)))
        raise ValueError("no data rows")
    return np.array(rows, dtype=float)
