"""Logs misbehaving: rotation at high rates under a live writer, files deleted while being read, a
new file on a reused inode, empty and tiny files, files with identical first records, records
completed only after a restart, a sensing log minutes ahead of or behind its operation log.

Each scenario ends with the store one clean run over the same bytes gives (tests/faultkit.py
compares every table bit for bit), or says why it cannot."""

from __future__ import annotations

import json
import os
import re
import shutil
import time
from collections import defaultdict, deque
from pathlib import Path

import pytest
from faultkit import differences, store_content
from helpers import device_doc, follow_a_live_writer, make_ingest, run_once, table

from pmwatch.parse.workers import InlineReaders
from pmwatch.report import summary
from pmwatch.sim import SimOptions, simulate
from pmwatch.tail import follower as follower_module
from pmwatch.tail.follower import Follower, Lent

OP, SENSE = "OperationData.xml", "SensingData.xml"


@pytest.fixture(scope="module")
def day(simulated) -> Path:
    """One day of a small simulated robot: an operation and a sensing file, both complete."""
    return simulated(seed=41, fault_rate=0.1)[0]


def _pair(logdir: Path) -> tuple[bytes, bytes]:
    return next(logdir.glob("Operation*.xml")).read_bytes(), next(logdir.glob("Sensing*.xml")).read_bytes()


@pytest.fixture(scope="module")
def day_clean(day, tmp_path_factory) -> dict:
    logs = tmp_path_factory.mktemp("dayclean") / "logs"
    logs.mkdir()
    op, sense = _pair(day)
    (logs / OP).write_bytes(op)
    (logs / SENSE).write_bytes(sense)
    store = logs.parent / "store"
    run_once(logs, store)
    return store_content(store)


@pytest.mark.parametrize("rotation", ["rename", "copytruncate"])
def test_rotation_every_few_hundred_records_under_a_live_writer(tmp_path, rotation):
    """The simulator writes 100 frames a second of robot time, 100 times faster than real time,
    and rotates every 120 kB (a rotation about every 0.1 s); pmwatch follows."""
    logs, store = tmp_path / "logs", tmp_path / "store"
    options = SimOptions(seed=43, boots_per_day=(2, 2), runs_per_boot=(1, 1), iterations=(2, 2), power_loss_rate=0.0)
    ingest = follow_a_live_writer(logs, store, options, speed=100.0, rotate_bytes=120_000, rotation=rotation)
    ingest.close()
    rotated = len(list(logs.glob(f"{SENSE}.*")))
    assert rotated >= 20, f"only {rotated} rotations"
    truth = json.loads((logs / "truth.json").read_text())["devices"][0]["counts"]
    clean = tmp_path / "clean"
    assert device_doc(run_once(logs, clean))["counts"] == truth
    got, want = store_content(store), store_content(clean)
    assert got == want, differences(got, want)


def test_a_file_deleted_while_being_read_is_read_to_its_end(day, day_clean, tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    op, sense = _pair(day)
    (logs / OP).write_bytes(op)
    (logs / SENSE).write_bytes(sense)
    ingest = make_ingest(logs, tmp_path / "store", ingest__chunk_bytes=1 << 16)
    ingest.scan()
    ingest.pump(budget=len(sense) // 3)
    (logs / SENSE).unlink()  # logrotate's "delete", or an operator cleaning up: the open handle still reads
    (logs / OP).unlink()
    ingest.scan()
    ingest.pump()
    ingest.commit()
    ingest.close()
    got = store_content(tmp_path / "store")
    assert got == day_clean, differences(got, day_clean)


def test_a_file_deleted_between_runs_keeps_what_was_read_and_invents_nothing(day, tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    op, sense = _pair(day)
    (logs / OP).write_bytes(op)
    (logs / SENSE).write_bytes(sense[: len(sense) // 2])
    store = tmp_path / "store"
    first = device_doc(run_once(logs, store))
    (logs / SENSE).unlink()
    second = device_doc(run_once(logs, store))
    assert second["counts"] == first["counts"]
    assert table(store, "raw").num_rows > 0
    assert [f["present"] for f in second["files"] if f["kind"] == "sensing"] == [False]


def _split_by_time(op: bytes, sense: bytes, t_fraction: float) -> tuple[int, int]:
    """Byte offsets cutting both files at the same log time (a fraction of the operation log's span)."""
    stamps = [(m.start(), m.group(1)) for m in re.finditer(rb"<DataFrame>\s*<DateTime>([^<]+)<", op)]
    cut_op, stamp = stamps[int(len(stamps) * t_fraction)]
    from pmwatch.timebase import parse_datetime_ms, zone

    t_ms = parse_datetime_ms(stamp.decode(), zone("UTC"))
    ticks = [(m.start(), int(m.group(1))) for m in re.finditer(rb'<Frame tick="(\d+)"', sense)]
    cut_sense = next((pos for pos, tick in ticks if tick * 10 >= t_ms), len(sense))
    return cut_op, cut_sense


def _header(data: bytes) -> bytes:
    start = data.index(b">", data.index(b"<", data.index(b"?>") + 2)) + 1
    return data[:start] + b"\n"


@pytest.mark.parametrize("mode", ["rewritten-in-place", "unlinked-and-recreated"])
def test_a_new_file_on_the_old_inode_is_a_new_stream(day, day_clean, tmp_path, mode):
    """The first half of the day is in one file pair; then each file is replaced by the second
    half, written on the same inode (truncated and rewritten, or deleted and created again,
    which the file system may give the same inode number)."""
    op, sense = _pair(day)
    cut_op, cut_sense = _split_by_time(op, sense, 0.5)
    close_op, close_sense = b"</OperationData>\n", b"</SensingData>\n"
    halves = [(op[:cut_op] + close_op, sense[:cut_sense] + close_sense),
              (_header(op) + op[cut_op:], _header(sense) + sense[cut_sense:])]
    logs = tmp_path / "logs"
    logs.mkdir()
    store = tmp_path / "store"
    inodes = []
    for op_part, sense_part in halves:
        for name, data in ((OP, op_part), (SENSE, sense_part)):
            if mode == "unlinked-and-recreated" and (logs / name).exists():
                (logs / name).unlink()
            with open(logs / name, "r+b" if (logs / name).exists() else "wb") as fh:
                fh.truncate(0)
                fh.write(data)
            inodes.append(os.stat(logs / name).st_ino)
        run_once(logs, store)
    if mode == "rewritten-in-place":
        assert inodes[0] == inodes[2] and inodes[1] == inodes[3]
    # The reference: both halves side by side, read in one run.
    ref = tmp_path / "ref"
    ref.mkdir()
    for i, (op_part, sense_part) in enumerate(halves):
        (ref / f"OperationData-{i}.xml").write_bytes(op_part)
        (ref / f"SensingData-{i}.xml").write_bytes(sense_part)
    run_once(ref, tmp_path / "refstore")
    got, want = store_content(store, without=("file",)), store_content(tmp_path / "refstore", without=("file",))
    assert got == want, differences(got, want)
    assert got["pmis"][0] == day_clean["pmis"][0] and got["raw"][0] == day_clean["raw"][0]


def test_empty_and_tiny_files_wait_until_their_first_record_is_complete(day, day_clean, tmp_path):
    op, sense = _pair(day)
    logs = tmp_path / "logs"
    logs.mkdir()
    store = tmp_path / "store"
    for op_part, sense_part in ((b"", b""), (b"<", b"<?xml"), (op[:60], sense[:90]), (op[:200], sense[:300]), (op, sense)):
        (logs / OP).write_bytes(op_part)
        (logs / SENSE).write_bytes(sense_part)
        doc = run_once(logs, store)
        assert not doc["problems"] and not any(d["problems"] for d in doc["devices"]), doc
    got = store_content(store)
    assert got == day_clean, differences(got, day_clean)


def test_files_with_identical_first_records_are_both_read(day, tmp_path):
    """Two operation files that start with the same record (a controller that logs the same
    Boot:ON after a restore, say) but go on differently are two streams, not one and a copy."""
    op, sense = _pair(day)
    first_end = op.index(b"</DataFrame>") + len(b"</DataFrame>")
    cut_op, cut_sense = _split_by_time(op, sense, 0.5)
    head = op[:first_end]
    later = op[cut_op:]
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "OperationData-a.xml").write_bytes(op[:cut_op] + b"</OperationData>\n")
    (logs / "OperationData-b.xml").write_bytes(head + b"\n" + later)
    (logs / SENSE).write_bytes(sense)
    doc = device_doc(run_once(logs, tmp_path / "store"))
    assert "duplicate_file" not in doc["problems"], doc["messages"]
    read = {f["path"]: f["committed_bytes"] for f in doc["files"]}
    assert read["OperationData-b.xml"] == (logs / "OperationData-b.xml").stat().st_size


def test_a_copy_with_the_same_first_record_is_still_a_duplicate(day, tmp_path):
    op, sense = _pair(day)
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / OP).write_bytes(op)
    (logs / SENSE).write_bytes(sense)
    store = tmp_path / "store"
    run_once(logs, store)
    (logs / "OperationData.xml.bak").write_bytes(op[: len(op) // 2])  # a partial copy of what was read
    doc = device_doc(run_once(logs, store))
    assert doc["problems"].get("duplicate_file") == 1


def test_a_rotation_while_a_scan_opens_the_files_hides_none_of_them(day, tmp_path, monkeypatch):
    """logrotate shifts ``x.1`` to ``x.2`` … while a scan is opening them: the listing said
    ``x.1``, but that name now holds the file that was ``x``, and the oldest file is only at a
    name the listing did not have. Read a scan later, its samples would come after newer ones
    and be dropped as late; the scan must look again until it sees every file."""
    op, sense = _pair(day)
    cuts = [0] + [_split_by_time(op, sense, f)[1] for f in (0.25, 0.5, 0.75)] + [len(sense)]
    head, foot = _header(sense), b"</SensingData>\n"
    parts = [(b"" if i == 0 else head) + sense[a:b] + (b"" if i == 3 else foot) for i, (a, b) in enumerate(zip(cuts, cuts[1:]))]
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / OP).write_bytes(op)
    for i, part in enumerate(parts[:3]):
        (logs / (SENSE + (f".{2 - i}" if i < 2 else ""))).write_bytes(part)
    real_open, rotated = follower_module.open_regular, []

    def open_during_a_rotation(path):
        if path.name == f"{SENSE}.1" and not rotated:
            rotated.append(path)
            for k in (2, 1):
                os.replace(logs / f"{SENSE}.{k}", logs / f"{SENSE}.{k + 1}")
            os.replace(logs / SENSE, logs / f"{SENSE}.1")
            (logs / SENSE).write_bytes(parts[3])
        return real_open(path)

    monkeypatch.setattr(follower_module, "open_regular", open_during_a_rotation)
    doc = device_doc(run_once(logs, tmp_path / "store"))
    assert rotated and "late_sample" not in doc["problems"], doc["messages"]
    monkeypatch.undo()
    run_once(logs, tmp_path / "clean")
    got, want = store_content(tmp_path / "store", without=("file",)), store_content(tmp_path / "clean", without=("file",))
    assert got == want, differences(got, want)


def test_a_copy_truncate_between_two_looks_of_one_scan_continues_in_the_copy(day, tmp_path, monkeypatch):
    """The scan finds the live file intact, then its copy ``x.1``; in between, logrotate has
    truncated the live file and the writer has started it again. Comparing the copy with the
    live file now shows a difference, which must not make the copy a new file read from its
    start (its records twice, or dropped as late)."""
    logs, sense, cut = _first_half(day, tmp_path)
    ingest = make_ingest(logs, tmp_path / "store")
    try:
        ingest.scan()
        ingest.pump()
        shutil.copy(logs / SENSE, logs / f"{SENSE}.1")
        real_still_same, truncated = Follower._still_same, []

        def still_same_then_truncated(self, s, c, st, fh):
            same = real_still_same(self, s, c, st, fh)
            if c.rel == SENSE and not truncated:
                truncated.append(c.rel)
                _second_half_in_place(logs / SENSE, sense, cut)
            return same

        monkeypatch.setattr(Follower, "_still_same", still_same_then_truncated)
        ingest.scan()
        monkeypatch.undo()
        doc = _read_on(ingest)
    finally:
        ingest.close()
    assert truncated and "late_sample" not in doc["problems"], doc["messages"]
    _as_the_copy_and_the_new_file(day, tmp_path)


def _read_on(ingest) -> dict:
    """After a rotation: a few rounds of scanning and reading, a commit; the device's summary."""
    for _ in range(3):
        ingest.scan()
        ingest.pump()
    ingest.commit()
    return device_doc(summary(ingest))


def _first_half(day: Path, tmp_path: Path) -> tuple[Path, bytes, int]:
    """A log directory with the day's operation log and the first half of its sensing log;
    the sensing log's bytes and where it is cut."""
    op, sense = _pair(day)
    cut = _split_by_time(op, sense, 0.5)[1]
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / OP).write_bytes(op)
    (logs / SENSE).write_bytes(sense[:cut])
    return logs, sense, cut


def _second_half_in_place(path: Path, sense: bytes, cut: int) -> None:
    """Truncate the file and write the second half after its header, as a writer after logrotate's copy-truncate."""
    with open(path, "r+b") as f:
        f.truncate(0)
        f.write(_header(sense) + sense[cut:])


def _as_the_copy_and_the_new_file(day: Path, tmp_path: Path) -> None:
    """The store in ``tmp_path / "store"`` is that of one clean run over the first half of the
    sensing log in ``x.1`` and the second half in ``x``."""
    op, sense = _pair(day)
    cut = _split_by_time(op, sense, 0.5)[1]
    clean = tmp_path / "clean"
    clean.mkdir()
    (clean / OP).write_bytes(op)
    (clean / f"{SENSE}.1").write_bytes(sense[:cut])
    (clean / SENSE).write_bytes(_header(sense) + sense[cut:])
    run_once(clean, tmp_path / "cleanstore")
    got, want = store_content(tmp_path / "store", without=("file",)), store_content(tmp_path / "cleanstore", without=("file",))
    assert got == want, differences(got, want)


class _ReadWhenTaken(InlineReaders):
    """Readers that read a lent chunk only when it is taken, as the reading process may: well
    after it was lent, through a file descriptor of their own."""

    depth = 4
    concurrent = True

    def __init__(self) -> None:
        super().__init__()
        self._lent: dict[str, deque[tuple[int, Lent]]] = defaultdict(deque)

    def lend(self, key: str, fd: int, lent: Lent) -> None:
        self._lent[key].append((os.dup(fd), lent))

    def pending(self, key: str) -> int:
        return len(self._lent[key]) + super().pending(key)

    def take(self, key: str):
        if not super().pending(key):
            fd, lent = self._lent[key].popleft()
            try:
                super().lend(key, fd, lent)
            finally:
                os.close(fd)
        return super().take(key)

    def close(self) -> None:
        for fd, _ in (lent for queue in self._lent.values() for lent in queue):
            os.close(fd)
        self._lent.clear()
        super().close()


def test_chunks_read_after_a_copy_truncate_are_dropped_and_the_copy_read_on(day, tmp_path):
    """Chunks lent to the reading process are read when it comes to them. If logrotate has
    copied and truncated the file meanwhile, and the writer has filled it again, what they hold
    is the middle of the new file: they are dropped, and the stream goes on in the copy from its
    last record used (without the check, the new file's records come in twice)."""
    logs, sense, cut = _first_half(day, tmp_path)
    ingest = make_ingest(logs, tmp_path / "store", ingest__chunk_bytes=1 << 15)
    readers = _ReadWhenTaken()
    try:
        ingest.scan()
        ingest._read_sensing_with(readers)
        ingest.pump(budget=cut // 3)
        assert any(readers._lent.values()), "no chunk was left in flight"
        shutil.copy(logs / SENSE, logs / f"{SENSE}.1")
        _second_half_in_place(logs / SENSE, sense, cut)
        doc = _read_on(ingest)
    finally:
        ingest.close()
    assert "late_sample" not in doc["problems"], doc["messages"]
    _as_the_copy_and_the_new_file(day, tmp_path)


def _cuts(data: bytes, n: int) -> list[int]:
    """``n`` positions inside records: in a tag, an attribute, a text, an end tag."""
    out = []
    for m in re.finditer(rb"<(?:DataFrame|Frame)\b", data):
        if len(out) >= n:
            break
        if m.start() > len(data) // 3 and (not out or m.start() > out[-1] + len(data) // (3 * n)):
            end = data.index(b">", data.index(b"</", m.start() + 5))
            out.append(m.start() + 1 + (end - m.start()) * (len(out) % 7 + 1) // 8)
    return out


def test_half_records_completed_only_after_a_restart_are_indexed_once(day, day_clean, tmp_path):
    op, sense = _pair(day)
    cuts = list(zip(_cuts(op, 6), _cuts(sense, 6)))
    for i, (cut_op, cut_sense) in enumerate(cuts):
        logs = tmp_path / f"logs{i}"
        logs.mkdir()
        (logs / OP).write_bytes(op[:cut_op])
        (logs / SENSE).write_bytes(sense[:cut_sense])
        store = tmp_path / f"store{i}"
        first = device_doc(run_once(logs, store))
        assert sum(f["pending_bytes"] for f in first["files"]) > 0  # the half records are held, not read as damage
        assert not first["problems"].get("skipped_record"), first["messages"]
        (logs / OP).write_bytes(op)
        (logs / SENSE).write_bytes(sense)
        run_once(logs, store)
        got = store_content(store)
        assert got == day_clean, (cut_op, cut_sense, differences(got, day_clean))
    assert len(cuts) == 6


@pytest.mark.parametrize("lead_s", [-240, 240])
def test_a_sensing_log_minutes_ahead_of_or_behind_its_operation_log(day, day_clean, tmp_path, lead_s):
    """The controller writes the sensing log ``lead_s`` seconds of log time ahead of (or behind)
    the operation log; pmwatch runs every few minutes and sees both at those uneven points."""
    op, sense = _pair(day)
    from pmwatch.timebase import parse_datetime_ms, zone

    stamps = [(m.start(), parse_datetime_ms(m.group(1).decode(), zone("UTC"))) for m in re.finditer(rb"<DataFrame>\s*<DateTime>([^<]+)<", op)]
    ticks = [(m.start(), int(m.group(1)) * 10) for m in re.finditer(rb'<Frame tick="(\d+)"', sense)]
    t0, t1 = stamps[0][1], stamps[-1][1]
    logs = tmp_path / "logs"
    logs.mkdir()
    store = tmp_path / "store"
    for step in range(1, 6):
        t = t0 + (t1 - t0) * step // 5
        at_op = next((pos for pos, ms in stamps if ms > t), len(op))
        at_sense = next((pos for pos, ms in ticks if ms > t + lead_s * 1000), len(sense))
        (logs / OP).write_bytes(op[:at_op] if step < 5 else op)
        (logs / SENSE).write_bytes(sense[:at_sense] if step < 5 else sense)
        run_once(logs, store)
    got = store_content(store)
    assert got == day_clean, differences(got, day_clean)


def test_handles_of_rotated_files_are_closed_once_idle(tmp_path):
    """Found by the soak: every rotated file kept its descriptor open for good (one more per
    rotation: weeks of hourly rotation exhaust the process's descriptors)."""
    logs = tmp_path / "logs"
    simulate(logs, SimOptions(seed=47, boots_per_day=(2, 2), runs_per_boot=(1, 1), iterations=(2, 2)), rotate_bytes=300_000)
    files = len(list(logs.glob("*Data.xml*")))
    assert files > 10
    ingest = make_ingest(logs, tmp_path / "store", ingest__close_inactive_s=1.0)
    ingest.scan()
    ingest.pump()
    assert ingest.follower.open_handles() > 2
    time.sleep(1.2)
    ingest.scan()
    assert ingest.follower.open_handles() == 0  # every file was read to its end
    ingest.close()
