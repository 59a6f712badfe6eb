"""The fsyncs of a write, done together (hastar_cli.io.folders._sync_all): each descriptor synced and closed,
errors raised in the caller, and no thread needed."""

from __future__ import annotations

import os
import threading

import pytest

import hastar_cli.io.folders as folders
from hastar_cli.errors import OutputError


def test_every_file_and_the_folder_are_synced_and_closed(tmp_path, monkeypatch):
    synced: list[int] = []
    real_fsync = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(fd), real_fsync(fd))[1])
    fds = [folders._write_unsynced(tmp_path / f"f{k}", b"x" * k) for k in range(4)]
    folders._sync_all(fds, tmp_path)
    assert set(fds) <= set(synced) and len(synced) == 5  # four files and the folder
    for fd in fds:
        with pytest.raises(OSError):
            os.fstat(fd)  # closed


def test_an_fsync_error_in_a_thread_fails_the_write_and_leaves_the_old_run(tmp_path, monkeypatch):
    folders.write_files(tmp_path, {"path.csv": "old\n"})
    real_fsync = os.fsync

    def failing(fd):
        if threading.current_thread() is not threading.main_thread():
            raise OSError(5, "Input/output error")
        return real_fsync(fd)

    monkeypatch.setattr(os, "fsync", failing)
    with pytest.raises(OutputError, match="Input/output error"):
        folders.write_files(tmp_path, {"path.csv": "new\n"})
    monkeypatch.setattr(os, "fsync", real_fsync)
    assert (tmp_path / "path.csv").read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["manifest.json", "path.csv"]


def test_without_threads_the_files_are_synced_in_turn(tmp_path, monkeypatch):
    def no_thread(self):
        raise RuntimeError("can't start new thread")

    monkeypatch.setattr(threading.Thread, "start", no_thread)
    folders.write_files(tmp_path, {"a.csv": "x\n", "b.csv": "y\n"})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "b.csv", "manifest.json"]
    assert (tmp_path / "b.csv").read_text() == "y\n"
