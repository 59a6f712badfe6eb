"""``hastar export``: a saved plan's path in other tools' formats (the writers are :mod:`hastar_cli.io.exports`)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from hastar_cli.errors import OutputError, RenderError


def _saved_path(folder: Path):
    """The folder's path.csv as an array and the run it belongs to (provably whole, as `render` and `verify`
    read it); a plan without one (no path found) is refused, naming the reason."""
    from hastar_cli.io.exports import FORMATS
    from hastar_cli.io.folders import PATH_HEADER, open_run, parse_csv_table
    from hastar_cli.render.names import REDRAWN

    if not folder.is_dir():
        raise RenderError(
            f"{folder}: {'not a folder' if folder.exists() else 'no such folder'} "
            "(expected a folder written by `hastar plan`)"
        )
    run = open_run(folder, optional=[*REDRAWN, *(f.filename for f in FORMATS.values())])
    p = folder / "path.csv"
    if not run.has("path.csv"):
        status = None
        if run.has("summary.json"):
            try:
                status = json.loads(run.read("summary.json").decode("utf-8")).get("status")
            except (ValueError, AttributeError):
                pass
        why = (
            f"the plan's status is {status}: there is no path to export (partial_path.csv is the best partial path)"
            if status and status != "success"
            else "is this a folder written by `hastar plan`?"
        )
        raise RenderError(f"{p}: no such file ({why})")
    try:
        return parse_csv_table(run.read("path.csv").decode("utf-8"), PATH_HEADER), run
    except UnicodeDecodeError as exc:
        raise RenderError(f"{p}: cannot read: {exc}") from None
    except ValueError as exc:
        raise RenderError(f"{p}: {exc}") from None


def export_folder(folder: Path, formats: list[str], out: Path | None, frame_id: str) -> list[str]:
    """Write each format's file (into ``folder``, joining its manifest, or to ``out``); the lines to print."""
    from hastar_cli.io.exports import FORMATS, export_bytes
    from hastar_cli.io.folders import atomic_write, prepare_out_dir, write_files

    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise OutputError(f"--format {unknown[0]}: unknown format; choose from {', '.join(FORMATS)}")
    formats = list(dict.fromkeys(formats))
    if out is not None and len(formats) != 1:
        raise OutputError("--out takes one --format (without --out every format goes into the folder)")
    path, run = _saved_path(folder)
    name = folder.resolve().name
    files: dict[str, bytes | str] = {
        FORMATS[f].filename: export_bytes(path, f, name=name, frame_id=frame_id) for f in formats
    }
    if out is None:
        write_files(folder, files, merge=True, expect=run.hashes)
        return [f"wrote {folder / n} ({FORMATS[f].description})" for f, n in zip(formats, files)]
    data = export_bytes(path, formats[0], name=name, frame_id=frame_id)
    if str(out) == "-":
        if not FORMATS[formats[0]].text:
            raise OutputError(f"--format {formats[0]} is binary: give a file with --out, not '-'")
        sys.stdout.write(data.decode())
        sys.stdout.flush()
        return []
    prepare_out_dir(out.parent if str(out.parent) else Path("."))
    if out.is_dir():
        raise OutputError(f"{out}: is a folder; --out names the file to write")
    atomic_write(out, data)
    return [f"wrote {out} ({FORMATS[formats[0]].description})"]
