"""kill -9 at every point of an output folder's replacement: afterwards the folder is the old run or the new
one, whole, and the user's own files are untouched.

A forked child runs :func:`write_files` with every file-system call that creates, writes, syncs, renames,
links or deletes counted; it SIGKILLs itself just before call number ``k``.  ``k`` runs from 1 until the
write finishes untouched, so every point between two such calls is hit once.  The folder is then recovered
as the next hastar command would (:func:`recover`, also killed at each of its own points in the
double-fault test), and compared byte for byte with the two runs."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hastar_cli.io.folders as folders
from hastar_cli.errors import OutputError
from hastar_cli.io.folders import MANIFEST, FolderNotWhole, open_run, recover, write_files

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork() to kill a writer mid-way")

#: Every os function a write uses to change the disk (or make a change durable).
MUTATIONS = (
    "open",
    "write",
    "fsync",
    "close",
    "replace",
    "rename",
    "unlink",
    "remove",
    "link",
    "mkdir",
    "rmdir",
    "ftruncate",
)

OLD = {
    "path.csv": "t,x\n0.0,1.0\n",
    "steering.csv": "old steering\n",
    "summary.json": '{"status": "success"}\n',
    "branches.npz": b"\x00old-branches" * 50,
    "scenario.yaml": "name: old\n",
}
NEW = {
    "partial_path.csv": "t,x\n0.0,2.0\n",
    "steering.csv": "new steering\n",
    "summary.json": '{"status": "no_path"}\n',
    "branches.npz": b"\x01new-branches" * 70,
    "scenario.yaml": "name: new\n",
}
USER = {"mine.txt": b"the user's notes", ".hidden_by_user": b"also the user's"}


@pytest.fixture(autouse=True)
def no_disk_flush(monkeypatch):
    """fsync still counts as a kill point, but does not wait for the disk: a killed process loses nothing
    the kernel already has (durability across a power cut is the fsyncs' order, not testable here)."""
    monkeypatch.setattr(os, "fsync", lambda fd: None)


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every entry in the folder (hidden ones too): name -> bytes."""
    out = {}
    for p in sorted(folder.iterdir()):
        assert p.is_file() and not p.is_symlink(), p
        out[p.name] = p.read_bytes()
    return out


def make_run(folder: Path, files: dict) -> dict[str, bytes]:
    write_files(folder, files)
    for name, raw in USER.items():
        (folder / name).write_bytes(raw)
    return snapshot(folder)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("runs")
    old = make_run(base / "old", OLD)
    new_folder = base / "new"
    shutil.copytree(base / "old", new_folder)
    write_files(new_folder, NEW)
    new = snapshot(new_folder)
    assert old != new and set(USER) <= set(old) and set(USER) <= set(new)
    return base / "old", old, new


def _killed_at(k: int, action, fail_at: int = 0) -> bool:
    """Run ``action`` in a forked child that SIGKILLs itself before its k-th disk-changing os call (and,
    with ``fail_at``, has call number ``fail_at`` raise an I/O error first).  True when it was killed, False
    when it finished first."""
    pid = os.fork()
    if pid == 0:  # the child: never returns to pytest
        try:
            count = [0]

            def wrap(fn):
                def counted(*a, **kw):
                    count[0] += 1
                    if count[0] == k:
                        os.kill(os.getpid(), signal.SIGKILL)
                    if count[0] == fail_at:
                        raise OSError(5, "Input/output error")
                    return fn(*a, **kw)

                return counted

            for name in MUTATIONS:
                setattr(os, name, wrap(getattr(os, name)))
            action()
        except OutputError:
            os._exit(0 if fail_at else 3)
        except BaseException:  # any failure is a result the parent sees
            os._exit(3)
        os._exit(0)
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        assert os.WTERMSIG(status) == signal.SIGKILL
        return True
    assert os.WEXITSTATUS(status) == 0, "the write failed instead of finishing"
    return False


def _kill_points(folder_of, action, limit=500, fail_at=0):
    """Yield (k, folder) for every kill point of ``action`` on a fresh copy of the old run."""
    for k in range(fail_at + 1, limit):
        folder = folder_of(k)
        if not _killed_at(k, lambda folder=folder: action(folder), fail_at):
            return
        yield k, folder
    raise AssertionError("the write never finished")  # pragma: no cover


@pytest.mark.slow
def test_kill_at_every_point_leaves_the_old_or_the_new_run(runs, tmp_path):
    old_dir, old, new = runs
    outcomes = []

    def fresh(k):
        d = tmp_path / f"k{k}"
        shutil.copytree(old_dir, d)
        return d

    for k, folder in _kill_points(fresh, lambda d: write_files(d, NEW)):
        recover(folder)  # what the next hastar command does first
        after = snapshot(folder)
        assert after in (old, new), f"killed before call {k}: a mix of two runs: {sorted(after)}"
        outcomes.append("old" if after == old else "new")
        assert open_run(folder).hashes  # and it is provably whole
    # Early kills keep the old run, late ones the new; both happened, and the run has many kill points.
    assert len(outcomes) >= 30, outcomes
    assert outcomes[0] == "old" and outcomes[-1] == "new"
    assert outcomes == sorted(outcomes, key=lambda o: o == "new"), "once committed, always the new run"


@pytest.mark.slow
def test_kill_while_recovering_too(runs, tmp_path):
    """A second kill -9 during the recovery of the first: the next command still finishes the job.  First
    kills: just after the commit, half-way through the renames, and during the clean-up."""
    old_dir, old, new = runs
    journaled = []
    k = 0
    while True:
        k += 1
        first = tmp_path / f"first{k}"
        shutil.copytree(old_dir, first)
        if not _killed_at(k, lambda first=first: write_files(first, NEW)):
            break
        if os.path.lexists(first / folders.JOURNAL):
            journaled.append(first)
    assert len(journaled) >= 5
    checked = 0
    for first in (journaled[0], journaled[len(journaled) // 2], journaled[-1]):

        def copy_of_first(j, first=first):
            d = tmp_path / f"{first.name}_j{j}"
            shutil.copytree(first, d)
            return d

        for j, folder in _kill_points(copy_of_first, recover):
            recover(folder)
            after = snapshot(folder)
            assert after in (old, new), f"killed in {first.name}, then at {j} in recovery: {sorted(after)}"
            checked += 1
    assert checked >= 10


@pytest.mark.slow
def test_kill_while_rolling_back(runs, tmp_path):
    """An I/O error half-way through the renames starts a roll-back; a kill -9 at any point of that
    roll-back still ends, after the next command, in the old run (or the new one), whole."""
    old_dir, old, new = runs
    # Fail the second rename of a new file into place: one new file is in, the roll-back has work to do.
    probe = _fresh_copy(old_dir, tmp_path / "probe")
    calls = _call_log(lambda: write_files(probe, NEW))
    installs = [
        n
        for n, (fn, args) in enumerate(calls, start=1)
        if fn == "replace" and str(args[0]).endswith(".tmp") and Path(args[1]).name in NEW
    ]
    fail_at = installs[1]
    seen = set()

    def fresh(j):
        return _fresh_copy(old_dir, tmp_path / f"back{j}")

    for _, folder in _kill_points(fresh, lambda d: write_files(d, NEW), fail_at=fail_at):
        recover(folder)
        after = snapshot(folder)
        assert after in (old, new)
        seen.add(after == old)
    assert True in seen


def _fresh_copy(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    return dst


def _call_log(action) -> list[tuple[str, tuple]]:
    """The disk-changing os calls ``action`` makes, in order (call numbers as the kill hooks count them)."""
    log: list[tuple[str, tuple]] = []
    real = {name: getattr(os, name) for name in MUTATIONS}

    def wrap(name):
        def logged(*a, **kw):
            log.append((name, a))
            return real[name](*a, **kw)

        return logged

    try:
        for name in MUTATIONS:
            setattr(os, name, wrap(name))
        action()
    finally:
        for name in MUTATIONS:
            setattr(os, name, real[name])
    return log


@pytest.mark.slow
def test_kill_while_adding_pictures(runs, tmp_path):
    """``hastar render`` merging pictures into a plan is the same transaction."""
    old_dir, old, _ = runs
    pictures = {"map.png": b"\x89PNG map", "path.png": b"\x89PNG path"}
    done = tmp_path / "done"
    shutil.copytree(old_dir, done)
    write_files(done, pictures, merge=True)
    merged = snapshot(done)
    seen = set()

    def fresh(k):
        d = tmp_path / f"m{k}"
        shutil.copytree(old_dir, d)
        return d

    for k, folder in _kill_points(fresh, lambda d: write_files(d, pictures, merge=True)):
        recover(folder)
        after = snapshot(folder)
        assert after in (old, merged), k
        seen.add(after == merged)
    assert seen == {False, True}


def _failing_at(k: int, make, action) -> tuple[BaseException | None, int]:
    """Run ``action`` with its k-th disk-changing os call raising ``make()``: (what it raised, calls made)."""
    count = [0]
    real = {name: getattr(os, name) for name in MUTATIONS}

    def wrap(fn):
        def counted(*a, **kw):
            count[0] += 1
            if count[0] == k:
                raise make()
            return fn(*a, **kw)

        return counted

    try:
        for name in MUTATIONS:
            setattr(os, name, wrap(real[name]))
        try:
            action()
        except (OutputError, KeyboardInterrupt) as err:
            return err, count[0]
        return None, count[0]
    finally:
        for name in MUTATIONS:
            setattr(os, name, real[name])


@pytest.mark.slow
@pytest.mark.parametrize(
    "make", [lambda: OSError(28, "No space left on device"), KeyboardInterrupt], ids=["disk full", "Ctrl-C"]
)
def test_an_error_at_every_point_rolls_back_to_the_old_run(runs, tmp_path, make):
    """An in-process failure (disk full, I/O error, Ctrl-C) at any call: the old run at once (a failure
    that only hits the clean-up after the new run stands leaves the new run)."""
    old_dir, old, new = runs
    k = 0
    while True:
        k += 1
        folder = tmp_path / f"k{k}"
        shutil.copytree(old_dir, folder)
        err, calls = _failing_at(k, make, lambda folder=folder: write_files(folder, NEW))
        if err is None and calls < k:
            break  # every call has had its failure
        recover(folder)  # the next command finishes a failed roll-back or clean-up
        after = snapshot(folder)
        if isinstance(err, OutputError):
            assert "\n" not in str(err)
            assert after == old, f"failure at call {k}: the write failed, so the old run stays"
        elif err is None:
            assert after == new, f"failure at call {k} was swallowed, so the new run stood already"
        else:  # Ctrl-C while the backups are deleted: the new run already stood
            assert after in (old, new), f"interrupt at call {k}"
    assert k > 30


def test_a_changed_file_is_never_overwritten_or_deleted(runs, tmp_path):
    old_dir, old, _ = runs
    for victim in ("path.csv", "steering.csv"):  # one the new run drops, one it replaces
        folder = tmp_path / victim
        shutil.copytree(old_dir, folder)
        (folder / victim).write_text("edited by hand")
        before = snapshot(folder)
        with pytest.raises(OutputError, match=f"{victim}: changed since hastar wrote it"):
            write_files(folder, NEW)
        assert snapshot(folder) == before


def test_an_unlisted_file_with_a_hastar_name_is_the_users(runs, tmp_path):
    folder = tmp_path / "f"
    shutil.copytree(runs[0], folder)
    (folder / "partial_path.csv").write_text("the user's")
    before = snapshot(folder)
    with pytest.raises(OutputError, match=r"partial_path.csv: exists and is not one of hastar's files here"):
        write_files(folder, NEW)
    assert snapshot(folder) == before


@pytest.mark.parametrize("damage", ["edit", "delete", "incomplete", "no manifest", "journal garbage"])
def test_readers_refuse_a_folder_they_cannot_prove_whole(runs, tmp_path, damage):
    folder = tmp_path / "f"
    shutil.copytree(runs[0], folder)
    if damage == "edit":
        (folder / "steering.csv").write_text("changed")
    elif damage == "delete":
        (folder / "scenario.yaml").unlink()
    elif damage == "incomplete":  # what hastar 0.1 left when it was killed mid-way
        man = json.loads((folder / MANIFEST).read_text())
        man["complete"] = False
        (folder / MANIFEST).write_text(json.dumps(man))
    elif damage == "no manifest":
        (folder / MANIFEST).unlink()
    else:
        (folder / folders.JOURNAL).write_text("{not json")
    before = snapshot(folder)
    with pytest.raises(FolderNotWhole) as err:
        open_run(folder)
    assert "\n" not in str(err.value) and str(folder) in str(err.value)
    assert snapshot(folder) == before  # a reader changes nothing it cannot prove


def test_concurrent_change_between_read_and_write_is_refused(runs, tmp_path):
    folder = tmp_path / "f"
    shutil.copytree(runs[0], folder)
    run = open_run(folder)
    write_files(folder, NEW)  # another command replaced the plan meanwhile
    after = snapshot(folder)
    with pytest.raises(FolderNotWhole, match="changed while this command ran"):
        write_files(folder, {"map.png": b"old plan's picture"}, merge=True, expect=run.hashes)
    assert snapshot(folder) == after


def test_the_manifest_records_every_file(runs):
    man = json.loads((runs[0] / MANIFEST).read_text())
    assert man["complete"] is True
    for name in man["files"]:
        if name != MANIFEST:
            assert hashlib.sha256((runs[0] / name).read_bytes()).hexdigest() == man["sha256"][name]


NAMES = ["path.csv", "partial_path.csv", "steering.csv", "summary.json", "branches.npz", "scenario.yaml", "map.png"]
runs_of_files = st.dictionaries(st.sampled_from(NAMES), st.binary(max_size=40), min_size=1, max_size=len(NAMES))


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(old_files=runs_of_files, new_files=runs_of_files, merge=st.booleans(), data=st.data())
def test_any_two_runs_killed_anywhere(tmp_path_factory, old_files, new_files, merge, data):
    """Property: for any old and new file sets (overlapping or not, replacing or merging), a kill before any
    call of the write leaves, once recovered, exactly the old folder or exactly the new one."""
    base = tmp_path_factory.mktemp("prop")
    old_dir = base / "old"
    old = make_run(old_dir, old_files)
    expected_new = base / "expected"
    shutil.copytree(old_dir, expected_new)
    calls = len(_call_log(lambda: write_files(expected_new, new_files, merge=merge)))
    new = snapshot(expected_new)
    k = data.draw(st.integers(1, calls), label="kill before call")
    folder = _fresh_copy(old_dir, base / "killed")
    assert _killed_at(k, lambda: write_files(folder, new_files, merge=merge))
    recover(folder)
    assert snapshot(folder) in (old, new)
    assert open_run(folder).hashes
