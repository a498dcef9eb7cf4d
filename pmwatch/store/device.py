"""The store of one device: sealed Arrow segments per table, and checkpoints that list them.

A commit seals the new rows of every table as new segment files, then the samples the indexer
still holds, then a checkpoint (JSON, with a checksum of its own) that lists every live segment
with its size and CRC-32, the indexer's state and the read offset of every log file. The
checkpoint is written last: a crash before it leaves the previous checkpoint in force, and the
files written since are removed on the next start. The last few checkpoints are kept, so that a
checkpoint or newest segment cut short or damaged falls back to the one before, and reading
resumes from its offsets. An older segment is checked when it is first read; a damaged one is
quarantined, and the next load, without it, falls back or rebuilds the store from the logs.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from pmwatch.errors import PmwatchError, StoreDamaged
from pmwatch.parse.sensing import Samples
from pmwatch.store.integrity import quarantine, quarantined, read_signed_json, seal_signed_json
from pmwatch.store.segments import Damaged, compression_of, crc32_file, read_table, seal_table
from pmwatch.tables import SCHEMA_VERSION

KEEP_CHECKPOINTS = 3
COMPACT_AFTER = 24  # small segments of one table (or raw partition) before they are merged
SMALL_SEGMENT = 16 << 20
# a merged segment at most (what a merge holds in memory): rows, and bytes of its inputs on disk
# (1 M samples are 20-25 MB decompressed: merging fault samples 0.9 M rows at a time, the final
# commit of a 16-day log took the main process 199 -> 221 MB; 250 k rows hold 5-6 MB)
COMPACT_ROWS = 250_000
COMPACT_BYTES = 8 << 20
_STATE_SCHEMA = pa.schema([("t", pa.int64()), ("ch", pa.int32()), ("val", pa.float64())])
WRITES_AHEAD = 2  # segments built and sealed in the background at most (each holds its rows)
_writer: ThreadPoolExecutor | None = None


def _background() -> ThreadPoolExecutor:
    """The one thread that builds and seals segments staged with :meth:`DeviceStore.stage_soon`
    (Arrow's encoding, zstd and fsync release the GIL: the main thread indexes meanwhile)."""
    global _writer
    if _writer is None:
        _writer = ThreadPoolExecutor(1, thread_name_prefix="pmwatch-store")
    return _writer


#: Longest directory name made for a device (file systems allow 255 bytes).
MAX_DIR_NAME = 120


def safe_name(device: str) -> str:
    """The directory name of a device: its name as data, never a path. Letters, digits and
    ``._-`` are kept, everything else %-encoded (so that two names never share a directory), and
    ``.`` and ``..`` encoded whole; an empty name is ``%``; a name longer than
    :data:`MAX_DIR_NAME` keeps its start and ends in a hash of the whole. The name itself is kept
    in the device's checkpoints."""
    if device in (".", ".."):
        return "%2E" * len(device)
    encoded = re.sub(
        r"[^A-Za-z0-9._-]", lambda m: "".join(f"%{b:02X}" for b in m.group().encode("utf-8", "surrogatepass")), device
    )
    if not encoded:
        return "%"
    if len(encoded) > MAX_DIR_NAME:
        digest = hashlib.sha256(device.encode("utf-8", "surrogatepass")).hexdigest()[:16]
        encoded = f"{encoded[: MAX_DIR_NAME - 18]}~{digest}"
    return encoded


class DeviceStore:
    """Tables and checkpoints of one device under ``root/devices/<device>``."""

    def __init__(self, root: Path, device: str, read_only: bool = False) -> None:
        """``read_only``: another pmwatch writes this store; read its newest checkpoint and
        change no file (what is staged stays in memory, see :meth:`stage`)."""
        self.device = device
        self.read_only = read_only
        self._memory: dict[str, pa.Table] = {}  # read-only: the segments staged, by ``table/name``
        self.root = root
        self.dir = root / "devices" / safe_name(device)
        self._checked: set[str] = set()  # segments (``table/name``) whose size and CRC-32 this store has checked, or wrote
        self.seq = 0
        self.manifest: dict[str, list[dict[str, Any]]] = {}
        self.extra: dict[str, Any] = {}  # the rest of the checkpoint (indexer state, files, …)
        self._staged: dict[str, list[dict[str, Any]]] = {}
        self._replaced: set[str] = set()
        self._replaced_current: set[str] = set()  # tables whose current part the next commit replaces
        self._counter = 0
        self._writing: list[tuple[str, Future[dict[str, Any] | None]]] = []  # (table, its entry), in the order staged
        self.failed = ""  # why an earlier write failed (then no more writes are tried)

    # --- loading -----------------------------------------------------------------------------
    def _checkpoints(self) -> list[Path]:
        folder = self.dir / "checkpoints"
        if not folder.is_dir():
            return []
        return sorted((p for p in folder.glob("*.json") if p.stem.isdigit()), key=lambda p: int(p.stem), reverse=True)

    def load(
        self, check_logs: Callable[[list[dict[str, Any]], str], str | None] | None = None
    ) -> tuple[dict[str, Any] | None, dict[str, Samples], list[str]]:
        """Recover the newest intact checkpoint; return (checkpoint, held samples by part, notes).

        A checkpoint, segment or held samples that fail their check are moved to the store's
        quarantine; files newer than the chosen checkpoint are deleted. Before the store falls
        back to an older checkpoint or is rebuilt, ``check_logs`` is given the streams that are
        then read again, and why: it raises if their logs are gone (and nothing is moved), or
        returns a note. ``notes`` say what recovery did. Read-only, the newest checkpoint whose
        files are intact is taken as it is, and nothing is moved or deleted."""
        if self.read_only:
            return self._load_as_reader()
        notes: list[str] = []
        damaged: list[tuple[Path, str]] = []
        newest: dict[str, Any] | None = None  # the newest checkpoint intact itself (its files may not be)
        lost_newer = False  # a checkpoint newer than that one is damaged: what it read is not known
        why_first = ""
        for path in self._checkpoints():
            checkpoint, why = self._read_checkpoint(path, damaged)
            if checkpoint is not None:
                newest = newest or checkpoint
                held, why = self._check_files(checkpoint, damaged, notes)
            elif newest is None:
                lost_newer = True
            if why:
                notes.append(f"{path.name}: {why}; falling back to an older checkpoint")
                why_first = why_first or f"{path.name}: {why}"
                continue
            assert checkpoint is not None
            if checkpoint.get("store_schema", 0) > SCHEMA_VERSION:
                raise PmwatchError(
                    f"store {self.dir} was written by a newer pmwatch (store schema {checkpoint['store_schema']}, "
                    f"this one reads {SCHEMA_VERSION}); use that version or a new --store"
                )
            if why_first and check_logs is not None and newest is not None:
                notes.extend(filter(None, [check_logs(_read_again(newest, checkpoint, lost_newer), why_first)]))
            self._set_aside(damaged, notes)
            self.seq = checkpoint["seq"]
            self.manifest = checkpoint["segments"]
            self.extra = checkpoint
            for newer in self._checkpoints():
                if int(newer.stem) > self.seq:
                    newer.unlink()
            self._collect_garbage()
            return checkpoint, held, list(dict.fromkeys(notes))  # (each checkpoint tried may note the same saved verdicts)
        if self._checkpoints():
            if newest is not None and check_logs is not None:
                notes.extend(filter(None, [check_logs(_read_again(newest, None, lost_newer), why_first)]))
            self._set_aside(damaged, notes)
            notes.append("no intact checkpoint: the store is rebuilt from the logs")
        self._reset()
        return None, {}, list(dict.fromkeys(notes))

    def _load_as_reader(self) -> tuple[dict[str, Any] | None, dict[str, Samples], list[str]]:
        """:meth:`load` beside the pmwatch that writes the store: its newest usable checkpoint
        (one it is writing or has just replaced is passed over, never repaired)."""
        checkpoints = self._checkpoints()
        for path in checkpoints:
            checkpoint, why = self._read_checkpoint(path, [])
            if checkpoint is None:
                continue
            held, why = self._check_files(checkpoint, [], [])
            if why:
                continue
            if checkpoint.get("store_schema", 0) != SCHEMA_VERSION:
                raise PmwatchError(
                    f"store {self.dir} is of store schema {checkpoint.get('store_schema', 1)} and in use by another "
                    f"pmwatch; this one reads schema {SCHEMA_VERSION} beside a writer only when they match"
                )
            self.seq, self.manifest, self.extra = checkpoint["seq"], checkpoint["segments"], checkpoint
            return checkpoint, held, []
        if checkpoints:
            raise PmwatchError(
                f"no checkpoint of {self.dir} can be read while another pmwatch writes it; "
                "run again, or `pmwatch store check` once it has stopped"
            )
        return None, {}, []

    def _read_checkpoint(self, path: Path, damaged: list[tuple[Path, str]]) -> tuple[dict[str, Any] | None, str]:
        """A checkpoint, checked (its own checksum; a damaged one is added to ``damaged``), or why not."""
        try:
            checkpoint = read_signed_json(path)
        except OSError as exc:
            return None, f"unreadable ({exc.strerror or exc})"
        except Damaged as exc:
            damaged.append((path, str(exc)))
            return None, f"damaged ({exc})"
        if not isinstance(checkpoint.get("seq"), int) or not isinstance(checkpoint.get("segments"), dict):
            damaged.append((path, "incomplete"))
            return None, "incomplete"
        return checkpoint, ""

    def _check_files(
        self, checkpoint: dict[str, Any], damaged: list[tuple[Path, str]], notes: list[str]
    ) -> tuple[dict[str, Samples], str]:
        """The held samples of ``checkpoint`` and, if a file it lists is missing or damaged, why
        it cannot be used (damaged files are added to ``damaged``). Every segment's size is
        checked, and the CRC-32 of those its commit wrote; the others are checked when read. The
        saved verdicts (``judged``) are not needed: without them the PM_idx are judged again."""
        seq = checkpoint["seq"]
        for table, entries in checkpoint["segments"].items():
            for entry in entries:
                file = self.dir / table / entry["name"]
                why = self._check_file(file, entry, entry.get("seq") == seq, damaged)
                if why and table == "judged":
                    notes.append(f"the saved verdicts judged/{entry['name']} {why}; the PM_idx in memory are judged again")
                    checkpoint["segments"]["judged"] = []
                    break
                if why:
                    return {}, f"segment {table}/{entry['name']} {why}"
        held: dict[str, Samples] = {}
        for part, entry in (checkpoint.get("held") or {}).items():
            file = self.dir / "state" / entry["name"]
            why = self._check_file(file, entry, True, damaged)
            if why:
                return {}, f"held samples state/{entry['name']} {why}"
            t = read_table(file)
            held[part] = Samples(t["t"].to_numpy(), t["ch"].to_numpy(), t["val"].to_numpy())
        return held, ""

    def _check_file(self, file: Path, entry: dict[str, Any], crc: bool, damaged: list[tuple[Path, str]]) -> str:
        """Why the sealed ``file`` of manifest ``entry`` cannot be used ("" if it can): missing, or
        of another size or (with ``crc``) CRC-32 than written, then added to ``damaged``."""
        try:
            size = file.stat().st_size
        except OSError:
            away = quarantined(self.root, file.relative_to(self.root).as_posix())
            return f"is missing (damaged: moved to {away.relative_to(self.root)} earlier)" if away else "is missing"
        why = f"has {size} bytes, not the {entry['size']} written" if size != entry["size"] else ""
        if not why and crc and crc32_file(file) != entry["crc32"]:
            why = "does not match its CRC-32"
        if why:
            damaged.append((file, why))
        elif crc:
            self._checked.add(file.relative_to(self.dir).as_posix())
        return f"is damaged ({why})" if why else ""

    def _set_aside(self, damaged: list[tuple[Path, str]], notes: list[str]) -> None:
        """Move the ``damaged`` files to the quarantine, noting each."""
        for file, why in dict(damaged).items():
            if file.exists():
                notes.append(
                    f"{file.relative_to(self.root)} is damaged ({why}): moved to {quarantine(self.root, file).relative_to(self.root)}"
                )

    def _reset(self) -> None:
        for child in list(self.dir.iterdir()) if self.dir.is_dir() else []:
            if child.is_dir():
                shutil.rmtree(child)
            else:
                child.unlink()
        self.seq, self.manifest, self.extra = 0, {}, {}

    def _referenced(self) -> set[str]:
        """Files some kept checkpoint still needs (paths relative to the device's directory)."""
        keep: set[str] = set()
        for path in self._checkpoints()[:KEEP_CHECKPOINTS]:
            try:
                checkpoint = read_signed_json(path)
            except (OSError, Damaged):
                continue
            for table, entries in checkpoint.get("segments", {}).items():
                keep.update(f"{table}/{e['name']}" for e in entries)
            for entry in (checkpoint.get("held") or {}).values():
                keep.add(f"state/{entry['name']}")
        for table, entries in self.manifest.items():
            keep.update(f"{table}/{e['name']}" for e in entries)
        return keep

    def _collect_garbage(self) -> None:
        """Delete segment files no kept checkpoint lists, and checkpoints beyond the last few.
        (Paths as strings: a paper-scale store has 5,000 files to check at every load.)"""
        for old in self._checkpoints()[KEEP_CHECKPOINTS:]:
            old.unlink()
        keep = self._referenced()
        top = str(self.dir)
        for folder, _, files in os.walk(top, topdown=False):
            rel = os.path.relpath(folder, top).replace(os.sep, "/")
            for name in files:
                if (name.endswith(".arrow") and f"{rel}/{name}" not in keep) or (name.startswith(".") and name.endswith(".tmp")):
                    os.unlink(os.path.join(folder, name))
            if os.path.basename(folder).startswith("date=") and not os.listdir(folder):
                os.rmdir(folder)

    # --- writing ---------------------------------------------------------------------------------
    def _write_failed(self, exc: OSError) -> PmwatchError:
        """The error for a store that cannot be written (disk full, failing fsync, read-only).

        What was staged since the checkpoint is incomplete, so this store object refuses every
        further write: a retry in the same process could seal rows twice. The next start loads
        the checkpoint still in force and reads the logs again from its offsets."""
        self.failed = (
            f"cannot write the store {self.dir}: {exc.strerror or exc}; it stays at checkpoint {self.seq}, "
            "and the next run reads the logs again from there"
        )
        return PmwatchError(self.failed)

    def _check_writable(self) -> None:
        if self.failed:
            raise PmwatchError(self.failed)

    def stage(
        self, table: str, data: pa.Table, partition: str | None = None, replace: bool = False, current: bool = False, **meta: Any
    ) -> None:
        """Seal a segment of ``table`` now; it becomes part of the store at the next commit.

        With ``replace`` the segment replaces the whole table at that commit (a snapshot). With
        ``current`` it is the table's *current part*: it replaces the segment staged so before
        (a snapshot's rows that change), and the table's other segments stay."""
        self._check_writable()
        self._finish_writes()
        if replace:
            self._replaced.add(table)
            self._staged.pop(table, None)
        if current:
            self._replaced_current.add(table)
            self._staged[table] = [e for e in self._staged.get(table, []) if not e.get("current")]
            meta = dict(meta, current=True)
        entry = self._seal(table, self._name(partition), data, meta)
        if entry is not None:
            self._staged.setdefault(table, []).append(entry)

    def stage_soon(self, table: str, make: Callable[[], pa.Table], partition: str | None = None, **meta: Any) -> None:
        """:meth:`stage` the table ``make()`` returns, built and sealed on a background thread.

        Segments staged so keep their order; every read of the store, stage and commit waits for
        them first (a write that failed fails that call). At most ``WRITES_AHEAD`` are pending."""
        self._check_writable()
        name = self._name(partition)
        self._writing.append((table, _background().submit(lambda: self._seal(table, name, make(), meta))))
        if len(self._writing) > WRITES_AHEAD:
            self._finish_writes(keep=WRITES_AHEAD)

    def _name(self, partition: str | None) -> str:
        self._counter += 1
        name = f"{self.seq + 1:08d}-{self._counter:04d}.arrow"
        return f"{partition}/{name}" if partition else name

    def _seal(self, table: str, name: str, data: pa.Table, meta: dict[str, Any]) -> dict[str, Any] | None:
        """Seal ``data`` as segment ``name`` of ``table``; its manifest entry (None if it has no rows)."""
        if data.num_rows == 0:
            return None
        if self.read_only:  # a reader's staged rows serve its own reads and are never written
            self._memory[f"{table}/{name}"] = data
            return dict(name=name, seq=self.seq + 1, rows=data.num_rows, **meta)
        try:
            entry = seal_table(self.dir / table / name, data, compression_of(table))
        except OSError as exc:
            raise self._write_failed(exc) from None
        entry.update(name=name, seq=self.seq + 1, rows=data.num_rows, **meta)
        self._checked.add(f"{table}/{name}")
        return entry

    def _finish_writes(self, keep: int = 0) -> None:
        """Wait for the background writes (all but the newest ``keep``) and list what they sealed."""
        while len(self._writing) > keep:
            table, future = self._writing.pop(0)
            entry = future.result()
            if entry is not None:
                self._staged.setdefault(table, []).append(entry)

    @property
    def has_staged(self) -> bool:
        """Is anything staged for the next commit (or being sealed in the background)?"""
        return bool(self._staged or self._replaced or self._replaced_current or self._writing)

    def commit(self, checkpoint: dict[str, Any], held: dict[str, Samples]) -> None:
        """Seal the held samples (by part) and a checkpoint listing every segment; clean up."""
        if self.read_only:
            raise PmwatchError(f"internal: a commit of {self.dir}, which this pmwatch only reads")
        self._check_writable()
        self._finish_writes()
        seq = self.seq + 1
        for table in self._replaced:
            self.manifest[table] = []
        for table in self._replaced_current:
            self.manifest[table] = [e for e in self.manifest.get(table, []) if not e.get("current")]
        for table, entries in self._staged.items():
            self.manifest.setdefault(table, []).extend(entries)
        self._staged, self._counter, self._replaced, self._replaced_current = {}, 0, set(), set()
        document = dict(checkpoint)
        document.update(store_schema=SCHEMA_VERSION, seq=seq, device=self.device, segments=self.manifest)
        document["held"] = {}
        for part, samples in held.items():
            if not len(samples):
                continue
            name = f"{seq:08d}-{part}.arrow"
            table = pa.Table.from_arrays([pa.array(samples.t), pa.array(samples.ch), pa.array(samples.val)], schema=_STATE_SCHEMA)
            try:
                entry = seal_table(self.dir / "state" / name, table, compression_of("state"))
            except OSError as exc:
                raise self._write_failed(exc) from None
            entry["name"] = name
            document["held"][part] = entry
        try:
            seal_signed_json(self.dir / "checkpoints" / f"{seq:08d}.json", document)
        except OSError as exc:
            raise self._write_failed(exc) from None
        self.seq, self.extra = seq, document
        self._collect_garbage()

    def compact(self) -> None:
        """Merge many small segments of a table (or raw partition) into one, for the next commit.

        Only neighbours are merged, and the merged segment takes their place: a table reads back
        in the order its rows were written."""
        for table, entries in list(self.manifest.items()):
            groups: dict[str, list[dict[str, Any]]] = {}
            for e in entries:
                groups.setdefault(e["name"].rpartition("/")[0], []).append(e)
            for partition, group in groups.items():
                if sum(e["size"] < SMALL_SEGMENT for e in group) < COMPACT_AFTER:
                    continue
                for batch in _batches(group, COMPACT_ROWS, COMPACT_BYTES):
                    merged = pa.concat_tables([self.read_segment(table, e) for e in batch])
                    self.stage(table, merged, partition or None, **_merged_meta(batch))
                    entry = self._staged[table].pop()
                    names = {e["name"] for e in batch}
                    at = next(i for i, e in enumerate(self.manifest[table]) if e["name"] in names)
                    self.manifest[table] = [e for e in self.manifest[table] if e["name"] not in names]
                    self.manifest[table].insert(at, entry)

    def drop_raw_before(self, day: str) -> None:
        """Retention: forget raw partitions of days before ``day`` (YYYY-MM-DD)."""
        entries = self.manifest.get("raw", [])
        self.manifest["raw"] = [e for e in entries if e["name"].split("/", 1)[0] >= f"date={day}"]

    # --- reading ------------------------------------------------------------------------------------
    def segments(self, table: str) -> list[dict[str, Any]]:
        self._finish_writes()
        committed = [] if table in self._replaced else list(self.manifest.get(table, []))
        if table in self._replaced_current:
            committed = [e for e in committed if not e.get("current")]
        return committed + list(self._staged.get(table, []))

    def read(
        self,
        table: str,
        schema: pa.Schema | None = None,
        where: Callable[[dict[str, Any]], bool] | None = None,
        columns: list[str] | None = None,
    ) -> pa.Table:
        """Every committed (and staged) row of ``table`` (of the segments ``where`` accepts, given
        their manifest entries; only ``columns``, if given), each segment checked as
        :meth:`read_segment` does."""
        parts = [self.read_segment(table, e, columns) for e in self.segments(table) if where is None or where(e)]
        if not parts:
            if schema is None:
                raise KeyError(table)
            return schema.empty_table() if columns is None else schema.empty_table().select(columns)
        return pa.concat_tables(parts, promote_options="permissive") if len(parts) > 1 else parts[0]

    def read_segment(self, table: str, entry: dict[str, Any], columns: list[str] | None = None) -> pa.Table:
        """The segment of ``table`` that manifest ``entry`` lists (only ``columns``, if given). The
        first read of a segment this store did not write checks its size and CRC-32: a damaged one
        is moved to the quarantine and :class:`StoreDamaged` raised, as it is for a missing one."""
        name = f"{table}/{entry['name']}"
        if name in self._memory:
            return self._memory[name].select(columns) if columns is not None else self._memory[name]
        path = f"{self.dir}/{name}"  # a string: a Path per segment costs 6 µs, and a store has thousands
        if name in self._checked:
            return read_table(path, columns)
        try:
            part = read_table(path, columns, sealed=entry)
        except FileNotFoundError:
            raise StoreDamaged(f"store segment {self.dir.relative_to(self.root)}/{name} is missing") from None
        except Damaged as exc:
            raise self._damaged(Path(path), str(exc)) from None
        self._checked.add(name)
        return part

    def _damaged(self, file: Path, why: str) -> PmwatchError:
        """The error for a store file found damaged when read: moved to the quarantine (or, if it
        cannot be moved, left where it is, with the command that repairs the store)."""
        rel = file.relative_to(self.root)
        if self.read_only:
            return PmwatchError(
                f"store file {rel} is damaged ({why}); another pmwatch writes this store: "
                "`pmwatch store check` once it has stopped names what to repair"
            )
        try:
            away = quarantine(self.root, file)
        except OSError as exc:
            return PmwatchError(
                f"store file {rel} is damaged ({why}) and cannot be moved to the quarantine "
                f"({exc.strerror or exc}); `pmwatch store repair` sets it aside and rebuilds the store from the logs"
            )
        return StoreDamaged(f"store file {rel} is damaged ({why}): moved to {away.relative_to(self.root)}")

    def read_raw_between(self, start_ms: int, end_ms: int) -> list[pa.Table]:
        """The raw segments that may hold samples with ``start_ms <= t < end_ms``, each checked."""
        return [
            self.read_segment("raw", e)
            for e in self.segments("raw")
            if e.get("min_ms", -np.inf) < end_ms and e.get("max_ms", np.inf) >= start_ms
        ]


def _read_again(newest: dict[str, Any], chosen: dict[str, Any] | None, lost_newer: bool) -> list[dict[str, Any]]:
    """The streams whose bytes are read again when the store goes back from checkpoint
    ``newest`` to ``chosen`` (None: to nothing): those ``newest`` had read further. If a newer
    checkpoint than ``newest`` is lost (``lost_newer``), also every stream ``chosen`` had not read
    to its end: how far that one had read is not known."""
    before = {s["key"]: s.get("committed", 0) for s in (chosen or {}).get("streams", [])}
    again = [s for s in newest.get("streams", []) if s.get("committed", 0) > before.get(s["key"], 0)]
    if lost_newer and chosen is not None:
        keys = {s["key"] for s in again}
        again += [s for s in chosen.get("streams", []) if not s.get("finished") and s["key"] not in keys]
    return again


def _batches(entries: list[dict[str, Any]], max_rows: int, max_bytes: int) -> list[list[dict[str, Any]]]:
    """Consecutive runs of small ``entries`` of at most ``max_rows`` rows and ``max_bytes`` bytes
    together (a large segment ends a run; runs of one are left out: there is nothing to merge)."""
    out: list[list[dict[str, Any]]] = [[]]
    rows = size = 0
    for e in entries:
        if e["size"] >= SMALL_SEGMENT or e.get("current"):  # (a current part is replaced whole)
            out.append([])
            rows = size = 0
            continue
        if out[-1] and (rows + e.get("rows", 0) > max_rows or size + e["size"] > max_bytes):
            out.append([])
            rows = size = 0
        out[-1].append(e)
        rows, size = rows + e.get("rows", 0), size + e["size"]
    return [b for b in out if len(b) > 1]


def _merged_meta(entries: list[dict[str, Any]]) -> dict[str, Any]:
    """The ranges a merged segment covers: of times (raw) or PMI_idx (features), when all its parts know theirs."""
    meta: dict[str, Any] = {}
    for lo, hi in (("min_ms", "max_ms"), ("min_pmi", "max_pmi")):
        if all(lo in e for e in entries):
            meta.update({lo: min(e[lo] for e in entries), hi: max(e[hi] for e in entries)})
    return meta
