"""Writing and reading a plan's output folder: one whole run at any moment, crash or not.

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
* ``manifest.json`` -- the files hastar wrote here and their SHA-256.

How a run replaces another (:func:`write_files`), so that a ``kill -9`` or a power cut at any
moment leaves the old run or the new one, never a mix:

1. every new file, and the new manifest, is written in full under a hidden temporary name
   (``.path.csv.<token>.tmp``); the files it replaces or removes get a second, hidden name
   (a hard link, ``.path.csv.<token>.bak``); the journal is written under a temporary name
   too; all of them, and the folder's entries, are then fsync'd at once (one wait for the
   disk).  Until step 2 the folder is the old run, untouched;
2. the journal (``.hastar-journal.json``) naming all of them is renamed into place and the
   folder fsync'd: from this moment the new run is committed;
3. the old run's files the new one does not have are removed, the new files renamed into
   place, the manifest last; then the backups and the journal are removed.

The next hastar command on the folder (plan, render, verify of a file in it) first
finishes a journal it finds (:func:`recover`): forward when every new file is there, else
back from the backups; a write that fails in-process (disk full, Ctrl-C) is rolled back on
the spot.  Readers accept a folder only when :func:`open_run` proves it whole: no journal,
a complete manifest, and every file read back with the SHA-256 the manifest recorded.

hastar replaces or removes only files its manifest lists *with the content it recorded*:
a file hastar did not write, or one edited since, is never overwritten or deleted (the
write is refused before anything changes).  One hastar command writes a folder at a
time (an exclusive ``flock`` on the folder).

Numbers are written with Python's shortest round-trip repr, so the same
input gives byte-identical CSV files.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import math
import os
import re
import secrets
import stat
import threading
import zipfile
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import NoReturn

import numpy as np

try:
    import fcntl
except ImportError:  # not POSIX: no folder lock
    fcntl = None  # type: ignore[assignment]

from hastar_cli.errors import OutputError
from hastar_cli.scenario.loader import MAX_FILE_BYTES, decode_text, read_text

PATH_HEADER = ["t", "x", "y", "psi", "v", "delta"]
STEERING_HEADER = ["index", "t_start", "t_end", "delta", "v"]
MANIFEST = "manifest.json"
#: Present only while a run is being replaced (see the module docstring).
JOURNAL = ".hastar-journal.json"
#: Largest file of a saved run a reader takes into memory (a 10 km path at 0.1 s rows is about 10 MB;
#: branches.npz of a 10^6-expansion search about 300 MB).
MAX_RUN_FILE_BYTES = 1024 * 1024 * 1024

_FILE_MODE = 0o666  # os.open applies the umask
_TOKEN = re.compile(r"^[0-9a-f]{12}$")
#: The random part of the temporary names hastar 0.1 wrote (``tempfile.mkstemp``).
_OLD_TOKEN = re.compile(r"^[a-z0-9_]{8}$")


class FolderNotWhole(OutputError):
    """A saved run that cannot be proven whole (unfinished replacement, missing or changed file)."""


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


# --------------------------------------------------------------------------- low-level file operations


def _raw(data: bytes | str) -> bytes:
    return data.encode("utf-8") if isinstance(data, str) else data


def _sha(raw: bytes) -> str:
    return hashlib.sha256(raw).hexdigest()


def _write_unsynced(path: Path, raw: bytes) -> int:
    """Create ``path`` (which must not exist) and write ``raw``; the descriptor, still open, for the caller
    to fsync and close."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, _FILE_MODE)
    try:
        view = memoryview(raw)
        while view:
            n = os.write(fd, view)
            view = view[n:]
    except BaseException:
        os.close(fd)
        raise
    return fd


def _write_new(path: Path, raw: bytes) -> None:
    """Create ``path`` (which must not exist), write ``raw`` and fsync it."""
    _sync_all([_write_unsynced(path, raw)])


def _sync_all(fds: list[int], folder: Path | None = None) -> None:
    """fsync every descriptor in ``fds`` (and ``folder``'s entries) and close them; returns when all are on the
    disk, else raises the first error.  They are synced at the same time, one thread each (fsync releases the
    GIL): the file system commits them together (ext4 joins concurrent fsyncs into one journal commit), one
    wait for the disk instead of one per file.  Each thread closes its own descriptor (also when the caller
    is interrupted while waiting), and an error of its fsync or close is raised here."""
    if folder is not None:
        try:
            fds = [*fds, os.open(folder, os.O_RDONLY)]
        except OSError:  # where directories cannot be opened (as _fsync_dir)
            folder = None
    errors: list[BaseException] = []

    def sync(fd: int, is_dir: bool) -> None:
        try:
            try:
                os.fsync(fd)
            finally:
                os.close(fd)  # a write error the file system reports only now (NFS) is an error too
        except OSError as exc:
            if not is_dir:  # a folder that cannot be synced is not an error (as _fsync_dir)
                errors.append(exc)
        except BaseException as exc:  # raised again by the caller's thread
            errors.append(exc)

    if len(fds) == 1:
        sync(fds[0], folder is not None)
    else:
        last = len(fds) - 1
        threads = [
            threading.Thread(target=sync, args=(fd, folder is not None and i == last), daemon=True)
            for i, fd in enumerate(fds)
        ]
        started = []
        for t in threads:
            try:
                t.start()
                started.append(t)
            except RuntimeError:  # no thread to be had (a process limit): synced here instead, in turn
                t.run()
        for t in started:
            t.join()
    if errors:
        raise errors[0]


def _fsync_dir(folder: Path) -> None:
    """Make renames and removals in ``folder`` durable (a no-op where directories cannot be opened)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _hidden(name: str, kind: str) -> str:
    return f".{name}.{secrets.token_hex(6)}.{kind}"


def atomic_write(path: Path, data: bytes | str) -> None:
    """Write to a temporary file beside ``path``, fsync, rename over it, fsync the folder."""
    path = Path(path)
    tmp = path.parent / _hidden(path.name, "tmp")
    try:
        _write_new(tmp, _raw(data))
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    _fsync_dir(path.parent)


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
    if os.path.lexists(path) and not path.is_symlink() and not path.is_file():
        raise OutputError(f"{path}: is in the way (not a regular file); give another file name")
    prepare_out_dir(path.parent if str(path.parent) else Path("."))
    try:
        atomic_write(path, text)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None


def _read_regular(path: Path, max_bytes: int = MAX_RUN_FILE_BYTES) -> bytes:
    """The bytes of a regular file, without ever blocking on a FIFO or device (raises OSError / _NotRegular)."""
    st = os.lstat(path)
    if not stat.S_ISREG(st.st_mode):
        raise _NotRegular(path, st.st_mode)
    fd = os.open(
        path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NOCTTY", 0)
    )
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise _NotRegular(path, st.st_mode)
        if st.st_size > max_bytes:
            raise _TooLarge(path, max_bytes)
        chunks = []
        total = 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            total += len(chunk)
            if total > max_bytes:
                raise _TooLarge(path, max_bytes)
            chunks.append(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)


class _NotRegular(OSError):
    def __init__(self, path: Path, mode: int):
        kind = (
            "a folder"
            if stat.S_ISDIR(mode)
            else "a FIFO (named pipe)"
            if stat.S_ISFIFO(mode)
            else "a symbolic link"
            if stat.S_ISLNK(mode)
            else "a device"
            if stat.S_ISCHR(mode) or stat.S_ISBLK(mode)
            else "a socket"
            if stat.S_ISSOCK(mode)
            else "not a regular file"
        )
        super().__init__(f"is {kind}, not a regular file")
        self.kind = kind


class _TooLarge(OSError):
    def __init__(self, path: Path, limit: int):
        super().__init__(f"larger than {limit // (1024 * 1024)} MB")


def _file_sha(path: Path) -> str | None:
    """SHA-256 of a regular file (not following links), or None when it is missing or not one."""
    try:
        return _sha(_read_regular(path))
    except OSError:
        return None


@contextlib.contextmanager
def _locked(out: Path) -> Iterator[None]:
    """An exclusive lock on the folder for one hastar command's write (none where flock is missing)."""
    if fcntl is None:  # not POSIX
        yield
        return
    try:
        fd = os.open(out, os.O_RDONLY)
    except OSError:
        yield
        return
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            raise OutputError(
                f"{out}: another hastar command is writing this folder; try again when it has finished"
            ) from None
        yield
    finally:
        with contextlib.suppress(OSError):
            os.close(fd)  # releases the lock


# --------------------------------------------------------------------------- the manifest


def _manifest(names: list[str], hashes: dict[str, str]) -> str:
    return json_text(
        {
            "written_by": "hastar",
            "complete": True,
            "files": names,
            "sha256": {n: hashes[n] for n in names if n in hashes},
        }
    )


def _parse_manifest(raw: bytes) -> dict | None:
    try:
        data = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):
        return None
    if not isinstance(data, dict) or data.get("written_by") != "hastar":
        return None
    files = data.get("files")
    data["files"] = [f for f in files if isinstance(f, str)] if isinstance(files, list) else []
    hashes = data.get("sha256")
    data["sha256"] = {k: v for k, v in hashes.items() if isinstance(v, str)} if isinstance(hashes, dict) else {}
    return data


def read_manifest_data(out: Path) -> dict | None:
    """The folder's manifest when hastar wrote it (``files`` a list of names, ``sha256`` a dict), else None."""
    try:
        return _parse_manifest(_read_regular(Path(out) / MANIFEST, 64 * 1024 * 1024))
    except OSError:
        return None


def read_manifest(out: Path) -> set[str]:
    """Names hastar recorded as written in ``out`` (empty when there is no hastar manifest)."""
    data = read_manifest_data(out)
    return set(data["files"]) if data is not None else set()


def _plain(name: str) -> bool:
    return bool(name) and Path(name).name == name and not name.startswith(".") and name not in (".", "..")


# --------------------------------------------------------------------------- the journal


def _journal_path(out: Path) -> Path:
    return out / JOURNAL


def _valid_hidden(name: str, hidden: object, kind: str) -> bool:
    if not isinstance(hidden, str) or not hidden.startswith(f".{name}.") or not hidden.endswith(f".{kind}"):
        return False
    return bool(_TOKEN.match(hidden[len(name) + 2 : -len(kind) - 1]))


def _read_journal(out: Path) -> dict | None:
    """The pending journal, checked entry by entry; None when there is none.  Raises OutputError when
    one is there but cannot be trusted (then nothing is touched)."""
    p = _journal_path(out)
    if not os.path.lexists(p):
        return None
    bad = OutputError(
        f"{p}: an unfinished hastar write left a journal that cannot be read; "
        "nothing was changed: move the folder aside and plan again"
    )
    try:
        j = json.loads(_read_regular(p, 16 * 1024 * 1024).decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError):
        raise bad from None
    try:
        assert isinstance(j, dict) and j.get("written_by") == "hastar" and j.get("state") in ("forward", "back")
        install, remove, backups = j["install"], j["remove"], j["backups"]
        assert isinstance(install, list) and isinstance(remove, list) and isinstance(backups, dict)
        for item in install:
            name, tmp, sha = item
            assert (_plain(name) or name == MANIFEST) and _valid_hidden(name, tmp, "tmp") and isinstance(sha, str)
        for name in remove:
            assert _plain(name) and name != MANIFEST
        for name, entry in backups.items():
            bak, sha = entry
            assert (_plain(name) or name == MANIFEST) and _valid_hidden(name, bak, "bak") and isinstance(sha, str)
    except (AssertionError, KeyError, TypeError, ValueError):
        raise bad from None
    return j


def _forward_ready(out: Path, j: dict) -> bool:
    """Every new file is still under its temporary name or already in place."""
    return all((out / tmp).is_file() or _file_sha(out / name) == sha for name, tmp, sha in j["install"])


def _roll_forward(out: Path, j: dict) -> None:
    """Finish a committed replacement (idempotent: a kill anywhere in here is finished by the next call)."""
    _install(out, j)
    _clean_up(out, j)


def _install(out: Path, j: dict) -> None:
    """Remove the old run's files the new one lacks, rename the new ones into place (the manifest last)."""
    for name in j["remove"]:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(out / name)
    for name, tmp, _ in j["install"]:  # summary.json after the other files, the manifest last
        if os.path.lexists(out / tmp):
            os.replace(out / tmp, out / name)
    _fsync_dir(out)


def _clean_up(out: Path, j: dict) -> None:
    """After :func:`_install`: drop the backups, then the journal (the new run stands either way).  Not
    fsync'd: should a power cut undo these removals, the journal found again is finished forward by the next
    command (every new file is in place, durably, since :func:`_install`) and its backups removed then."""
    for bak, _ in j["backups"].values():
        with contextlib.suppress(FileNotFoundError):
            os.unlink(out / bak)
    os.unlink(_journal_path(out))


def _roll_back(out: Path, j: dict) -> None:
    """Put the old run back from the backups (idempotent like :func:`_roll_forward`)."""
    if j["state"] != "back":
        j = {**j, "state": "back"}
        atomic_write(_journal_path(out), json_text(j))  # from here on a crash finishes the way back
    for _, tmp, _ in j["install"]:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(out / tmp)
    names = [n for n, _, _ in j["install"]] + list(j["remove"])
    for name in names:
        entry = j["backups"].get(name)
        if entry is None:  # it did not exist before: remove what this write put there
            with contextlib.suppress(FileNotFoundError):
                os.unlink(out / name)
            continue
        bak = out / entry[0]
        if not os.path.lexists(bak):
            continue  # already restored
        if os.path.lexists(out / name) and os.path.samefile(bak, out / name):
            os.unlink(bak)  # never replaced (renaming between two links of one file does nothing)
        else:
            os.replace(bak, out / name)
    _fsync_dir(out)
    os.unlink(_journal_path(out))
    _fsync_dir(out)


def _finish(out: Path, j: dict, back: bool = False) -> None:
    """Complete a journal: forward when it is committed and every new file is there (unless ``back``),
    else back to the old run."""
    if not back and j["state"] == "forward" and _forward_ready(out, j):
        _roll_forward(out, j)
        return
    missing = [
        entry[0]
        for name, entry in j["backups"].items()
        if not os.path.lexists(out / entry[0]) and _file_sha(out / name) != entry[1]
    ]
    if missing:
        raise OutputError(
            f"{out}: an unfinished hastar write cannot be finished or undone "
            f"({missing[0]} is gone); nothing was changed: move the folder aside and plan again"
        )
    _roll_back(out, j)


def _recover_locked(out: Path, names: Iterable[str] = ()) -> bool:
    """Finish a pending journal and delete temporaries a killed run left (``names``: besides the
    manifest's, whose old-style temporaries go too); True when a journal was found."""
    j = _read_journal(out)
    if j is not None:
        try:
            _finish(out, j)
        except OSError as exc:
            raise OutputError(f"{out}: cannot finish an interrupted hastar write: {exc.strerror or exc}") from None
    data = read_manifest_data(out)
    _remove_leftovers(out, (set(data["files"]) if data is not None else set()) | set(names) | {MANIFEST})
    return j is not None


def recover(out: Path) -> bool:
    """Bring ``out`` back to one whole run after a crash: finish (or undo) an interrupted write and delete
    its temporaries.  True when an interrupted write was found.  A folder hastar never wrote is untouched."""
    out = Path(out)
    if not out.is_dir():
        return False
    if not os.path.lexists(_journal_path(out)) and not _has_leftovers(out):
        return False
    with _locked(out):
        return _recover_locked(out)


def _leftover(n: str, names: set[str] | None) -> bool:
    """``n`` is a hidden ``.name.<token>.tmp`` / ``.bak`` a hastar write creates: any name with this
    version's 12-hex token; with hastar 0.1's ``mkstemp`` token only for ``names`` (None: any)."""
    if not n.startswith(".") or not (n.endswith((".tmp", ".bak"))):
        return False
    stem, _, token = n[1:-4].rpartition(".")
    if not stem:
        return False
    if _TOKEN.match(token):
        return True
    return bool(_OLD_TOKEN.match(token)) and n.endswith(".tmp") and (names is None or stem in names)


def _has_leftovers(out: Path) -> bool:
    try:
        return any(_leftover(p.name, None) for p in out.iterdir())
    except OSError:
        return False


def _remove_leftovers(out: Path, names: set[str]) -> None:
    """Delete hidden temporaries and backups a killed hastar write left (never while a journal needs them);
    harmless if they stay (a read-only folder), so failing to delete them is not an error."""
    try:
        for p in out.iterdir():
            if _leftover(p.name, names) and p.is_file() and not p.is_symlink():
                p.unlink(missing_ok=True)
    except OSError:
        pass


# --------------------------------------------------------------------------- writing a run


def write_files(
    out: Path, files: Mapping[str, bytes | str], merge: bool = False, expect: dict[str, str] | None = None
) -> list[str]:
    """Replace the run in ``out`` by ``files`` (name -> contents) as one step; returns the manifest's list.

    ``merge``: keep the run's other files (``hastar render`` adding pictures to a plan).  ``expect``: the
    ``sha256`` of the manifest the caller read the run from; the write is refused when the folder has
    changed since (another command replaced the plan meanwhile).  See the module docstring for the
    guarantees.  Raises :class:`OutputError` (one line) before changing anything when a file in the way
    is not hastar's, and after putting the folder back as it was when writing fails.
    """
    out = Path(out)
    for name in files:
        if not _plain(name) or name == MANIFEST:
            raise OutputError(f"{name}: refusing to write outside {out}")
    out = prepare_out_dir(out)
    with _locked(out):
        _recover_locked(out, files)
        return _write_locked(out, {n: _raw(d) for n, d in files.items()}, merge, expect)


def _write_locked(out: Path, files: dict[str, bytes], merge: bool, expect: dict[str, str] | None) -> list[str]:
    old = read_manifest_data(out)
    if os.path.lexists(out / MANIFEST) and old is None:
        _refuse_in_the_way(out / MANIFEST)
        raise OutputError(
            f"{out / MANIFEST}: exists and was not written by hastar; "
            "refusing to overwrite it: move it or choose another --out"
        )
    owned = set(old["files"]) if old is not None else set()
    old_hashes: dict[str, str] = old["sha256"] if old is not None else {}
    if expect is not None and old_hashes != expect:
        raise FolderNotWhole(
            f"{out}: the saved plan changed while this command ran (another hastar command "
            "wrote the folder); nothing was written: run it again"
        )
    if merge:
        stale: list[str] = []
        keep = sorted(n for n in owned if _plain(n) and n not in files and n in old_hashes and os.path.lexists(out / n))
    else:
        # A listed name that is now a folder or a link is not hastar's file: left alone, dropped from the list.
        stale = sorted(
            n
            for n in owned
            if _plain(n) and n not in files and n != MANIFEST and (out / n).is_file() and not (out / n).is_symlink()
        )
        keep = []
    for name in sorted(files) + stale:
        _check_replaceable(out, name, old is not None, owned, old_hashes)
    hashes = {n: _sha(raw) for n, raw in files.items()}
    hashes.update({n: old_hashes[n] for n in keep})
    names = sorted(set(files) | set(keep)) + [MANIFEST]
    manifest_raw = _manifest(names, hashes).encode("utf-8")

    created: list[Path] = []  # hidden files of this write; deleted if it fails before the commit
    journal: dict | None = None
    try:
        pending, journal_tmp, fds = _stage(out, files, manifest_raw, stale, created)
        # Every new file, the backups' names and the journal on the disk, all in one wait; then the commit point:
        # the journal under its own name, durably (the same order as a file-by-file fsync, see the module doc).
        _sync_all(fds, out)
        journal = pending
        os.replace(journal_tmp, _journal_path(out))
        _fsync_dir(out)
    except BaseException as exc:
        if os.path.lexists(_journal_path(out)) and journal is not None:
            _undo_quietly(out, journal)
        else:
            for p in created:
                with contextlib.suppress(OSError):
                    os.unlink(p)
        _reraise(out, exc)
    try:
        _install(out, journal)
    except BaseException as exc:
        _undo_quietly(out, journal)
        _reraise(out, exc)
    try:
        _clean_up(out, journal)
    except OSError:
        pass  # the new run is in place; the next command deletes what is left (see recover)
    return names


def _stage(
    out: Path, files: dict[str, bytes], manifest_raw: bytes, stale: list[str], created: list[Path]
) -> tuple[dict, Path, list[int]]:
    """Step 1 of a write (module doc): every new file and the manifest under a hidden temporary name, the files
    they replace or remove set aside under a second name, the journal under a temporary name.  Nothing is
    fsync'd here: returns the journal, its temporary path and the open descriptors for :func:`_sync_all`.
    ``created`` collects every hidden file made, for the caller to delete should the write fail."""
    fds: list[int] = []
    try:
        install: list[list[str]] = []
        for name in sorted(files, key=lambda n: (n == "summary.json", n)) + [MANIFEST]:
            raw = manifest_raw if name == MANIFEST else files[name]
            tmp = _hidden(name, "tmp")
            created.append(out / tmp)
            fds.append(_write_unsynced(out / tmp, raw))
            install.append([name, tmp, _sha(raw)])
        backups: dict[str, list[str]] = {}
        for name in sorted(set(files) | set(stale) | {MANIFEST}):
            if os.path.lexists(out / name):
                bak = _hidden(name, "bak")
                created.append(out / bak)
                sha = _set_aside(out / name, out / bak)
                backups[name] = [bak, sha]
        journal = {"written_by": "hastar", "state": "forward", "install": install, "remove": stale, "backups": backups}
        journal_tmp = out / _hidden(JOURNAL, "tmp")
        created.append(journal_tmp)
        fds.append(_write_unsynced(journal_tmp, json_text(journal).encode("utf-8")))
    except BaseException:
        for fd in fds:
            with contextlib.suppress(OSError):
                os.close(fd)
        raise
    return journal, journal_tmp, fds


def _undo_quietly(out: Path, journal: dict) -> None:
    """After an in-process failure: put the old run back; if even that fails the journal stays for the
    next command to finish."""
    try:
        if os.path.lexists(_journal_path(out)):
            _finish(out, journal, back=True)
    except (OSError, OutputError):
        pass


def _reraise(out: Path, exc: BaseException) -> NoReturn:
    if isinstance(exc, OSError):
        raise OutputError(f"{out}: cannot write outputs: {exc.strerror or exc}") from None
    raise exc


def _refuse_in_the_way(target: Path) -> None:
    if target.is_symlink() or not target.is_file():
        raise OutputError(f"{target}: is in the way (not a regular file); move it or choose another --out")


def _check_replaceable(out: Path, name: str, hastar_folder: bool, owned: set[str], hashes: dict[str, str]) -> None:
    """Refuse (before anything changes) to replace or delete a file hastar did not write as it is now."""
    target = out / name
    if not os.path.lexists(target):
        return
    _refuse_in_the_way(target)
    if not hastar_folder:
        raise OutputError(
            f"{target}: exists and was not written by hastar (the folder has no hastar {MANIFEST}); "
            "refusing to overwrite it: move it or choose another --out"
        )
    if name not in owned:
        raise OutputError(
            f"{target}: exists and is not one of hastar's files here (not in {MANIFEST}); "
            "refusing to overwrite it: move it or choose another --out"
        )
    if name in hashes and _file_sha(target) != hashes[name]:
        raise OutputError(
            f"{target}: changed since hastar wrote it (its SHA-256 is not the one in {MANIFEST}); "
            "refusing to replace it: move it or choose another --out"
        )


def _set_aside(src: Path, bak: Path) -> str:
    """A hidden second name for ``src`` (a hard link, or an fsync'd copy where links fail); its SHA-256."""
    try:
        os.link(src, bak, follow_symlinks=False)
        return _file_sha(bak) or ""
    except OSError:
        raw = _read_regular(src)
        _write_new(bak, raw)
        return _sha(raw)


# --------------------------------------------------------------------------- reading a run


class SavedRun:
    """A folder proven to hold one whole run: read files through :meth:`read` (each checked again)."""

    def __init__(self, folder: Path, manifest: dict):
        self.folder = folder
        self.manifest = manifest
        self.hashes: dict[str, str] = dict(manifest["sha256"])

    @property
    def files(self) -> list[str]:
        return [n for n in self.manifest["files"] if n != MANIFEST]

    def has(self, name: str) -> bool:
        return name in self.hashes

    def read(self, name: str) -> bytes:
        """The bytes of ``name`` exactly as the manifest recorded them (else FolderNotWhole)."""
        p = self.folder / name
        if name not in self.hashes:
            raise FolderNotWhole(f"{p}: no such file in this run (not in {MANIFEST})")
        try:
            raw = _read_regular(p)
        except FileNotFoundError:
            raise FolderNotWhole(
                f"{p}: no such file, but {MANIFEST} lists it: the folder is not one whole run (plan again)"
            ) from None
        except OSError as exc:
            raise FolderNotWhole(f"{p}: cannot read: {exc.strerror or exc}") from None
        if _sha(raw) != self.hashes[name]:
            raise FolderNotWhole(
                f"{p}: not the file hastar wrote (its SHA-256 differs from {MANIFEST}): "
                "the folder is not one whole run; plan again"
            )
        return raw


def open_run(folder: Path, needed: Iterable[str] = (), optional: Iterable[str] = ()) -> SavedRun:
    """Finish an interrupted write in ``folder`` (:func:`recover`), then prove it holds one whole run: a
    complete hastar manifest, every file it lists present with its recorded SHA-256 (``needed``: names that
    must be among them; ``optional``: listed names that may be missing, e.g. pictures the caller is about
    to redraw).  Raises :class:`FolderNotWhole` (one line) otherwise."""
    folder = Path(folder)
    try:
        recover(folder)
    except OutputError as exc:
        raise FolderNotWhole(str(exc)) from None
    p = folder / MANIFEST
    try:
        data = _parse_manifest(_read_regular(p, 64 * 1024 * 1024))
    except FileNotFoundError:
        raise FolderNotWhole(
            f"{p}: no such file: cannot prove {folder} holds one whole run (is it a folder written by `hastar plan`?)"
        ) from None
    except OSError as exc:
        raise FolderNotWhole(f"{p}: cannot read: {exc.strerror or exc}") from None
    if data is None:
        raise FolderNotWhole(f"{p}: not a hastar manifest: cannot prove {folder} holds one whole run")
    if data.get("complete") is not True:
        raise FolderNotWhole(
            f"{folder}: an earlier hastar write to this folder never finished (manifest.json "
            "says complete: false): the folder may mix two runs; plan again"
        )
    run = SavedRun(folder, data)
    for name in run.files:
        if not _plain(name) or name not in run.hashes:
            raise FolderNotWhole(f"{p}: lists {name!r} without a SHA-256: cannot prove the folder whole")
    for name in needed:
        if name not in run.hashes:
            raise FolderNotWhole(f"{folder / name}: no such file in this run (not in {MANIFEST})")
    skip = set(optional)
    for name in run.files:
        p = folder / name
        try:
            sha = _sha(_read_regular(p))
        except FileNotFoundError:
            if name in skip:
                continue
            raise FolderNotWhole(
                f"{p}: no such file, but {MANIFEST} lists it: the folder is not one whole run (plan again)"
            ) from None
        except OSError as exc:
            raise FolderNotWhole(f"{p}: cannot read: {exc.strerror or exc}") from None
        if sha != run.hashes[name]:
            raise FolderNotWhole(
                f"{p}: not the file hastar wrote (its SHA-256 differs from {MANIFEST}): the "
                "folder is not one whole run; plan again"
            )
    return run


def run_file(path: Path) -> bytes | None:
    """``path``'s bytes when it is one of the files of a hastar run (its folder has a hastar manifest
    listing it, or an interrupted write), checked like :func:`open_run`; None for any other file."""
    path = Path(path)
    folder = path.parent
    if not os.path.lexists(folder / MANIFEST) and not os.path.lexists(folder / JOURNAL):
        return None
    if not os.path.lexists(folder / JOURNAL):
        data = read_manifest_data(folder)
        if data is None or path.name not in data["files"]:
            return None
    run = open_run(folder)
    if not run.has(path.name):
        return None
    return run.read(path.name)


def read_input_text(path: Path, what: str = "file", max_bytes: int = MAX_FILE_BYTES) -> str:
    """A file a command was given to read (``hastar verify``'s scenario and CSV).  When it is one of the
    files of a hastar run (:func:`run_file`), the folder must be provably whole and the text is the bytes
    checked against the manifest; any other file is read as :func:`~hastar_cli.scenario.loader.read_text`
    does (regular files only, size-capped).  Failures are one-line errors naming the file."""
    raw = run_file(Path(path))
    if raw is None:
        return read_text(path, what, max_bytes)
    if len(raw) > max_bytes:
        return read_text(path, what, max_bytes)  # the same "larger than" refusal
    return decode_text(raw, str(path))


# --------------------------------------------------------------------------- formats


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


def npz_array_bytes(raw: bytes) -> int:
    """The memory the arrays of ``.npz`` bytes would take once loaded, from their ``.npy`` headers alone
    (nothing is decompressed past a header): a small archive may declare gigabytes of zeros.  Raises
    ValueError / zipfile.BadZipFile for what is not an ``.npz``."""
    total = 0
    with zipfile.ZipFile(io.BytesIO(raw)) as zf:
        for info in zf.infolist():
            with zf.open(info) as fh:
                version = np.lib.format.read_magic(fh)
                read_header = (
                    np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
                )
                shape, _, dtype = read_header(fh)
            total += math.prod(shape) * dtype.itemsize
    return total


def read_csv_table(path: Path, header: list[str], allow_empty: bool = False) -> np.ndarray:
    """Read a numeric CSV with exactly ``header``; raise ValueError with a clear message otherwise."""
    return parse_csv_table(_read_regular(Path(path)).decode("utf-8"), header, allow_empty)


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
