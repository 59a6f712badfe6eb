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
  (:mod:`hastar_cli.render.figures`); absent after ``hastar plan --no-render``.
* ``manifest.json`` -- the files hastar wrote here and their SHA-256; a
  re-run removes only those of them it does not write again; without one,
  hastar overwrites nothing in the folder (see :func:`write_files`);
  ``hastar render`` adds its pictures to it.

Numbers are written with Python's shortest round-trip repr, so the same
input gives byte-identical CSV files.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import os
import secrets
import shutil
import tempfile
import zipfile
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from hastar_cli.errors import OutputError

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


def write_text_file(path: Path, text: str) -> None:
    """Write one file the user named (a scenario from ``new`` or ``import-tpcap``): its folder is created
    if missing, the file is replaced whole or not at all; a folder in the way or an unwritable place is an
    :class:`OutputError` naming the path."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{path}: is a folder; give the file name to write (e.g. {path / 'scenario.yaml'})")
    prepare_out_dir(path.parent if str(path.parent) else Path("."))
    try:
        atomic_write(path, text)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None


def write_files(out: Path, files: dict[str, bytes | str], merge: bool = False) -> list[str]:
    """Write a consistent set of files into ``out``; returns the manifest's file list.

    Nothing is lost and nothing is half-written:

    * a folder without a hastar manifest is the user's: no existing file in
      it is overwritten (a user's own ``summary.json`` is refused, before
      anything is touched); a folder with one is hastar's, and the names
      hastar writes may be replaced.  A directory or link where a file should
      go is always refused;
    * every file is first written in full (and fsync'd) to a hidden temporary
      name; a failure there leaves the folder exactly as it was;
    * the manifest is then rewritten to list the old and new files (so a run
      killed from here on leaves a folder the next run can still clean up),
      files of the previous run that this one does not produce are removed
      (unless ``merge``: adding pictures to a plan), the new files are renamed
      into place with ``summary.json`` last, and the final manifest records
      each file's SHA-256.

    Only files listed in the manifest are ever deleted.
    """
    out = prepare_out_dir(out)
    for name in files:
        if not name or Path(name).name != name or name.startswith(".") or name == MANIFEST:
            raise OutputError(f"{name}: refusing to write outside {out}")
    old_data = read_manifest_data(out)
    owned = set(old_data["files"]) if old_data is not None else set()
    for name in [*files, MANIFEST]:
        target = out / name
        if not os.path.lexists(target):
            continue
        if target.is_symlink() or not target.is_file():
            raise OutputError(f"{target}: is in the way (not a regular file); move it or choose another --out")
        if old_data is None:
            raise OutputError(
                f"{target}: exists and was not written by hastar (the folder has no hastar {MANIFEST}); "
                "refusing to overwrite it: move it or choose another --out"
            )
    _remove_leftovers(out, owned | set(files) | {MANIFEST})
    staged: dict[str, Path] = {}
    hashes: dict[str, str] = {}
    backups: dict[str, Path] = {}  # old files set aside until the new set is complete
    created: list[str] = []  # names that did not exist before this call
    try:
        for name, data in files.items():
            raw = data.encode("utf-8") if isinstance(data, str) else data
            hashes[name] = hashlib.sha256(raw).hexdigest()
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=out)
            staged[name] = Path(tmp)
            with os.fdopen(fd, "wb") as fh:
                fh.write(raw)
                fh.flush()
                os.fsync(fh.fileno())
            os.chmod(tmp, _FILE_MODE)
        if merge:
            keep = {n for n in owned if n != MANIFEST and n not in files and (out / n).is_file()}
            stale: set[str] = set()
        else:
            keep = set()
            stale = {n for n in owned - set(files) - {MANIFEST} if Path(n).name == n and not n.startswith(".")}
            stale = {n for n in stale if (out / n).is_file() and not (out / n).is_symlink()}
        names = sorted(set(files) | keep) + [MANIFEST]
        # Keep the old versions (hard links) so any failure below can put the folder back as it was.
        for name in sorted(set(files) | {MANIFEST}):
            if (out / name).is_file():
                backups[name] = _set_aside(out, name, move=False)
        if MANIFEST not in backups:
            created.append(MANIFEST)
        atomic_write(out / MANIFEST, _manifest(sorted((owned | set(files)) - {MANIFEST}) + [MANIFEST], {}, False))
        for name in sorted(stale):  # removed first: never an old path.csv beside a new summary.json
            backups[name] = _set_aside(out, name, move=True)
        for name in sorted(staged, key=lambda n: (n == "summary.json", n)):
            if name not in backups:
                created.append(name)
            os.replace(staged[name], out / name)
            del staged[name]
        old_hashes = old_data.get("sha256", {}) if old_data is not None else {}
        for name in keep:
            if isinstance(old_hashes.get(name), str):
                hashes[name] = old_hashes[name]
        atomic_write(out / MANIFEST, _manifest(names, hashes, True))
    except BaseException as exc:
        for staged_tmp in staged.values():
            staged_tmp.unlink(missing_ok=True)
        for name in created:
            (out / name).unlink(missing_ok=True)
        for name, bak in backups.items():
            try:
                if (out / name).exists() and os.path.samefile(bak, out / name):
                    bak.unlink()  # never replaced: rename() between two links of one file does nothing
                else:
                    os.replace(bak, out / name)
            except OSError:
                pass
        if isinstance(exc, OSError):
            raise OutputError(f"{out}: cannot write outputs: {exc.strerror or exc}") from None
        raise
    for bak in backups.values():
        bak.unlink(missing_ok=True)
    return names


def _remove_leftovers(out: Path, names: set[str]) -> None:
    """Delete hidden temporaries and backups a killed hastar run left for these names."""
    for p in out.iterdir():
        n = p.name
        if n.startswith(".") and n.endswith((".tmp", ".bak")) and p.is_file() and not p.is_symlink():
            stem = n[1:].rsplit(".", 2)[0]
            token = n[1:].rsplit(".", 2)[1] if n.count(".") >= 3 else ""
            if stem in names and token and all(c.isalnum() or c == "_" for c in token):
                p.unlink(missing_ok=True)


def _set_aside(out: Path, name: str, move: bool) -> Path:
    """A hidden second name for ``out/name``: moved there (``move``) or hard-linked (copied if links fail)."""
    bak = out / f".{name}.{secrets.token_hex(6)}.bak"
    if move:
        os.replace(out / name, bak)
    else:
        try:
            os.link(out / name, bak)
        except OSError:
            shutil.copy2(out / name, bak)
    return bak


def _manifest(names: list[str], hashes: dict[str, str], complete: bool) -> str:
    return json_text(
        {
            "written_by": "hastar",
            "complete": complete,
            "files": names,
            "sha256": {n: hashes[n] for n in names if n in hashes},
        }
    )


def read_manifest_data(out: Path) -> dict | None:
    """The folder's manifest when hastar wrote it (``files`` a list of names), else None."""
    try:
        data = json.loads((Path(out) / MANIFEST).read_text("utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("written_by") != "hastar":
        return None
    files = data.get("files")
    data["files"] = [f for f in files if isinstance(f, str)] if isinstance(files, list) else []
    if not isinstance(data.get("sha256"), dict):
        data["sha256"] = {}
    return data


def read_manifest(out: Path) -> set[str]:
    """Names hastar recorded as written in ``out`` (empty when there is no hastar manifest)."""
    data = read_manifest_data(out)
    return set(data["files"]) if data is not None else set()


def npz_bytes(**arrays: np.ndarray) -> bytes:
    """A compressed ``.npz`` (what :func:`numpy.savez_compressed` writes) with fixed zip timestamps.

    ``numpy.savez_compressed`` stamps each member with the current time, so
    two identical runs would differ byte for byte; this does not.
    """
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED, allowZip64=True) as zf:
        for key, value in arrays.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=False)
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, member.getvalue())
    return buf.getvalue()


def read_csv_table(path: Path, header: list[str], allow_empty: bool = False) -> np.ndarray:
    """Read a numeric CSV with exactly ``header``; raise ValueError with a clear message otherwise."""
    return parse_csv_table(Path(path).read_text("utf-8"), header, allow_empty)


def parse_csv_table(text: str, header: list[str], allow_empty: bool = False) -> np.ndarray:
    """Parse numeric CSV text whose header holds ``header`` (any order, extra columns ignored).

    ``allow_empty``: a header without data rows gives a (0, len(header)) array
    instead of an error (a steering.csv with no actions).
    """
    lines = [ln for ln in text.lstrip("\ufeff").splitlines() if ln.strip()]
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
        vals = []
        for name, i in zip(header, idx):
            cell = parts[i].strip()
            try:
                v = float(cell)
            except ValueError:
                raise ValueError(f"line {n}, column {name}: not a number ({cell[:30]!r})") from None
            if not math.isfinite(v):
                raise ValueError(f"line {n}, column {name}: {cell[:30]} is not a finite number")
            vals.append(v)
        rows.append(vals)
    if not rows:
        if allow_empty:
            return np.zeros((0, len(header)))
        raise ValueError("no data rows")
    return np.array(rows, dtype=float)
