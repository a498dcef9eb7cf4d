"""``pmwatch export``: the store's tables as Parquet or CSV, partitioned by device and date (Hive style).

``OUT/<table>/device=<device>/date=<YYYY-MM-DD>/part-0.parquet``: DuckDB, polars, pandas, pyarrow
and Spark read each table as one dataset, with ``device`` and ``date`` as columns. Executions,
anomalies and program runs carry their program's name and version and their motion's name and
command, so that most questions need no join.

OUT is a new or empty directory, or an earlier export, recognised by its manifest
(``OUT/pmwatch-export.json``, which lists the files it wrote): an export replaces the files of
its manifest and nothing else, so what users keep beside them stays. Anything else at OUT is
refused. The files are written into a hidden folder in OUT, synced, and renamed into place, so no
file under its final name is ever half written; the manifest lists them before they are moved
(``complete`` false), so that an export cut short leaves nothing it would not know as its own.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path, PurePosixPath
from typing import Any

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.dataset as ds

from pmwatch import __version__
from pmwatch.errors import PmwatchError
from pmwatch.pipeline import Ingest
from pmwatch.store.segments import fsync_dir, seal_bytes
from pmwatch.tables import SCHEMAS

MARKER = "pmwatch-export.json"
MANIFEST_VERSION = 1  # the manifest's format; a change that older pmwatch cannot read bumps it
STAGING = ".pmwatch-export.partial"  # inside OUT: the files being written
FORMATS = ("parquet", "csv")
# Each exported table and the column whose UTC date partitions it.
TABLES: dict[str, str] = {
    "boots": "start_time",
    "programs": "first_seen",
    "motions": "first_seen",
    "program_runs": "start_time",
    "pmis": "start_time",
    "features": "start_time",
    "anomalies": "start_time",
    "pm_variance": "start_time",
    "events": "time",
    "faults": "time",
    "fault_records": "time",
    "fault_samples": "time",
}
_PARTITIONING = ds.partitioning(pa.schema([("device", pa.string()), ("date", pa.string())]), flavor="hive")


def _plain(table: pa.Table) -> pa.Table:
    """Dictionary columns as plain strings (CSV has no dictionaries; partitions need one type)."""
    for i, f in enumerate(table.schema):
        if pa.types.is_dictionary(f.type):
            table = table.set_column(i, f.name, table.column(i).cast(pa.string()))
    return table


def _lookup(table: pa.Table, key: str, source: pa.Table, source_key: str, columns: dict[str, str]) -> pa.Table:
    """``table`` with ``columns`` (source name → new name) of the ``source`` row whose
    ``source_key`` equals its ``key`` (null where none does)."""
    where = pc.index_in(table.column(key), value_set=source.column(source_key))
    for name, new in columns.items():
        table = table.append_column(new, pc.take(source.column(name), where))
    return table


def device_tables(read: Any) -> dict[str, pa.Table]:
    """One device's tables, ready to export; ``read(name)`` returns a stored table."""
    t = {name: _plain(read(name)) for name in (*TABLES, "pm_idx")}
    names = {"name": "program", "version": "version"}
    motion = {"name": "motion", "command": "command"}
    for name in ("pmis", "anomalies"):
        t[name] = _lookup(
            _lookup(t[name], "program_id", t["programs"], "program_id", names), "motion_id", t["motions"], "motion_id", motion
        )
    t["program_runs"] = _lookup(t["program_runs"], "program_id", t["programs"], "program_id", names)
    t["features"] = _lookup(t["features"], "pmi_idx", t["pmis"], "pmi_idx", {"start_time": "start_time"})
    first = _lookup(t["pm_idx"], "first_pmi_idx", t["pmis"], "pmi_idx", {"start_time": "start_time"})
    t["pm_variance"] = _lookup(t["pm_variance"], "pm_idx", first, "pm_idx", {"start_time": "start_time"})
    del t["pm_idx"]
    return t


def _with_date(table: pa.Table, column: str) -> pa.Table:
    dates = (
        pc.fill_null(pc.strftime(table.column(column), "%Y-%m-%d"), "unknown") if table.num_rows else pa.array([], pa.string())
    )
    return table.append_column("date", dates)


def export(ingest: Ingest, out: Path, fmt: str) -> dict[str, int]:
    """Write every device's tables under ``out`` in ``fmt``; return the rows per table."""
    if fmt not in FORMATS:
        raise PmwatchError(f"--format {fmt!r}: choose one of {', '.join(FORMATS)}")
    owned = earlier_files(out)
    per_device = [device_tables(lambda name, p=p: p.store.read(name, SCHEMAS[name])) for _, p in sorted(ingest.pipelines.items())]
    staging = out / STAGING
    try:
        out.mkdir(parents=True, exist_ok=True)
        shutil.rmtree(staging, ignore_errors=True)  # left by an export cut short
        staging.mkdir()
        rows = _write_tables(per_device, staging, fmt)
        files = sorted(p.relative_to(staging).as_posix() for p in staging.rglob("*") if p.is_file())
        _refuse_foreign_paths(out, files, owned)
        info = {
            "manifest": MANIFEST_VERSION,
            "format": fmt,
            "pmwatch": __version__,
            "logdir": str(ingest.logdir.resolve()),
            "store": str(ingest.store.path),
            "rows": rows,
        }
        _write_manifest(out, {**info, "complete": False, "files": sorted(owned | set(files))})
        _move_into_place(staging, out, files)
        _remove(out, owned - set(files))
        _write_manifest(out, {**info, "complete": True, "files": files})
    except OSError as exc:
        raise PmwatchError(f"cannot write the export {out}: {exc.strerror or exc}") from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return rows


def earlier_files(out: Path) -> set[str]:
    """The files (relative POSIX paths) of the earlier export at ``out``: none for an absent or
    empty directory. Refuses anything else, and a manifest that cannot be trusted."""
    if not out.exists():
        return set()
    if not out.is_dir():
        raise PmwatchError(f"{out} exists and is not a directory; choose a new directory")
    if not any(p.name != STAGING for p in out.iterdir()):
        return set()
    manifest = out / MARKER
    if not manifest.is_file():
        raise PmwatchError(
            f"{out} is not empty and is not an earlier pmwatch export (it has no {MARKER}); choose a new or empty directory"
        )
    try:
        info = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, ValueError):  # (UnicodeDecodeError is a ValueError)
        info = None
    version, files = (info.get("manifest"), info.get("files")) if isinstance(info, dict) else (None, None)
    if isinstance(version, int) and version > MANIFEST_VERSION:
        raise PmwatchError(
            f"{manifest}: written by a newer pmwatch (manifest {version}, this one writes {MANIFEST_VERSION}); "
            "use that version or choose a new directory"
        )
    if version != MANIFEST_VERSION or not isinstance(files, list) or not all(isinstance(f, str) and _ours(f) for f in files):
        raise PmwatchError(
            f"{manifest}: damaged, or not a manifest this pmwatch writes (no list of the files it wrote); "
            "choose a new directory, or remove the earlier export yourself"
        )
    return set(files)


def _ours(name: str) -> bool:
    """May a manifest name this file? A relative path inside OUT, not the manifest, not staging."""
    path = PurePosixPath(name)
    return (
        not path.is_absolute()
        and all(part not in ("", ".", "..") for part in name.split("/"))
        and name != MARKER
        and path.parts[0] != STAGING
    )


def _write_tables(per_device: list[dict[str, pa.Table]], into: Path, fmt: str) -> dict[str, int]:
    rows: dict[str, int] = {}
    for name, column in TABLES.items():
        parts = [_with_date(tables[name], column) for tables in per_device if tables[name].num_rows]
        rows[name] = sum(p.num_rows for p in parts)
        if not parts:
            continue
        table = pa.concat_tables(parts, promote_options="permissive")
        if fmt == "csv":
            table = table.drop_columns([c for c in table.column_names if pa.types.is_list(table.schema.field(c).type)])
        ds.write_dataset(
            table,
            into / name,
            format=fmt,
            partitioning=_PARTITIONING,
            basename_template=f"part-{{i}}.{fmt}",
            existing_data_behavior="overwrite_or_ignore",
        )
    return rows


def _refuse_foreign_paths(out: Path, files: list[str], owned: set[str]) -> None:
    """Refuse, before anything in ``out`` changes, to write where something not of the earlier
    export is: a file at one of the new files' names, or one where their folders go."""
    for name in files:
        target = out / name
        foreign = name not in owned and (target.exists() or target.is_symlink())
        blocked = next((p for p in target.parents if p != out and out in p.parents and p.exists() and not p.is_dir()), None)
        if foreign or blocked is not None:
            raise PmwatchError(
                f"{blocked or target} is in the way of the export and is not of an earlier one; "
                "move it away or choose a new directory"
            )


def _move_into_place(staging: Path, out: Path, files: list[str]) -> None:
    """Sync each staged file and rename it to its place in ``out``; sync the folders renamed into."""
    folders = set()
    for name in files:
        source, target = staging / name, out / name
        with open(source, "rb") as fh:
            os.fsync(fh.fileno())
        target.parent.mkdir(parents=True, exist_ok=True)
        os.replace(source, target)
        folders.add(target.parent)
    for folder in folders:
        fsync_dir(folder)


def _remove(out: Path, names: set[str]) -> None:
    """Remove the earlier export's files that this one did not write, and the folders they leave empty."""
    for name in sorted(names):
        target = out / name
        target.unlink(missing_ok=True)
        for folder in target.parents:
            if folder == out or out not in folder.parents:
                break
            try:
                folder.rmdir()
            except OSError:  # not empty: something else is in it
                break


def _write_manifest(out: Path, info: dict[str, Any]) -> None:
    seal_bytes(out / MARKER, (json.dumps(info, indent=1) + "\n").encode())
