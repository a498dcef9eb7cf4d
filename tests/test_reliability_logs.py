"""Logs misbehaving: rotation at high rates under a live writer (every logrotate scheme, compressed
archives half written), files deleted while being read, a new file on a reused inode, empty and tiny files, files with identical first records, records
completed only after a restart, a sensing log minutes ahead of or behind its operation log.

Each scenario ends with the store one clean run over the same bytes gives (tests/faultkit.py
compares every table bit for bit), or says why it cannot."""

from __future__ import annotations

import gzip
import json
import os
import re
import shutil
import time
from collections import defaultdict, deque
from pathlib import Path

import pytest
from faultkit import differences, run_pmwatch, store_content, verdict_view
from helpers import device_doc, follow_a_live_writer, make_ingest, run_once, table

from pmwatch.parse.readers import InlineReaders
from pmwatch.report import summary
from pmwatch.sim import SimOptions, simulate
from pmwatch.sim.rotation import compress
from pmwatch.tail import archive as archive_module
from pmwatch.tail import opening as opening_module
from pmwatch.tail.follower import Follower
from pmwatch.tail.stream import Lent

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


#: Every rotation scheme of logrotate that users run (as the simulator's directives, pmwatch/sim/rotation.py).
ROTATIONS = [
    "rename",
    "copytruncate",
    "compress",
    "compress delaycompress",
    "copytruncate compress",
    "dateext compress delaycompress dateformat -%Y%m%d-%H%M%S",
    "dateext extension .xml compress dateformat -%Y%m%d-%H%M%S",
]


def _follow_rotating(tmp_path: Path, options: SimOptions, rotation: str, rotate_bytes: int) -> int:
    """The simulator writes live at 100 times real time and rotates every ``rotate_bytes`` by
    ``rotation`` while ``Ingest.follow`` reads. Then written = indexed (the truth's counts), and
    the follower's store equals a fresh read of the final files: every table bit for bit, and
    what ``--once --json --all`` reports of each after a restart (counts, problems, anomalies,
    variances), with no ``duplicate_file``. (A record's file is named as it was when read: a
    live run read it from ``x``, a fresh one from ``x.3.gz``.) Returns the rotations of the
    sensing log."""
    logs, store, clean = tmp_path / "logs", tmp_path / "store", tmp_path / "clean"
    ingest = follow_a_live_writer(logs, store, options, speed=100.0, rotate_bytes=rotate_bytes, rotation=rotation)
    ingest.close()
    truth = json.loads((logs / "truth.json").read_text())["devices"][0]["counts"]
    assert device_doc(run_once(logs, clean))["counts"] == truth
    got, want = store_content(store, without=("file",)), store_content(clean, without=("file",))
    assert got == want, differences(got, want)
    fresh, followed = (json.loads(run_pmwatch(logs, s, "--once", "--json", "--all").stdout) for s in (tmp_path / "fresh", store))
    assert verdict_view(followed) == verdict_view(fresh)  # the same problems too: those the logs have
    assert not any("duplicate_file" in d["problems"] for d in followed["devices"]) and not followed["refused_files"], followed
    return sum(1 for p in logs.iterdir() if p.name.startswith("Sensing") and p.name != SENSE)


@pytest.mark.parametrize("rotation", ROTATIONS)
def test_rotation_every_few_hundred_records_under_a_live_writer(tmp_path, rotation):
    """100 frames a second of robot time at 100 times real time, rotated every 120 kB (a
    rotation about every 0.1 s); compressed rotation gzips each rotated file while the follower
    may still be reading it, so it sees archives half written, and originals deleted before it
    looked at them."""
    options = SimOptions(seed=43, boots_per_day=(2, 2), runs_per_boot=(1, 1), iterations=(2, 2), power_loss_rate=0.0)
    rotated = _follow_rotating(tmp_path, options, rotation, 120_000)
    assert rotated >= 20, f"only {rotated} rotations"


@pytest.mark.slow
@pytest.mark.parametrize("seed", [43, 9, 77])
@pytest.mark.parametrize("rotation", ROTATIONS[2:])
def test_compressed_rotation_at_150_kb_under_a_longer_live_writer(tmp_path, rotation, seed):
    """The scenario of the report that found the losses: rotated every 150 kB, six boots of two
    program runs; before the fix the follower's store had hundreds of thousands of late samples
    and a false ``duplicate_file`` for every archive."""
    options = SimOptions(seed=seed, boots_per_day=(6, 6), runs_per_boot=(2, 2), iterations=(3, 3))
    rotated = _follow_rotating(tmp_path, options, rotation, 150_000)
    assert rotated >= 100, f"only {rotated} rotations"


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
    halves = [
        (op[:cut_op] + close_op, sense[:cut_sense] + close_sense),
        (_header(op) + op[cut_op:], _header(sense) + sense[cut_sense:]),
    ]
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


def test_a_copy_with_the_same_first_record_is_still_a_duplicate(day, tmp_path, monkeypatch):
    """A copy that stays beside its original (here: at once) is a duplicate; until it has not
    changed for a while it may be a copy being made (copytruncate), and nothing is said."""
    op, sense = _pair(day)
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / OP).write_bytes(op)
    (logs / SENSE).write_bytes(sense)
    store = tmp_path / "store"
    run_once(logs, store)
    (logs / "OperationData.xml.bak").write_bytes(op[: len(op) // 2])  # a partial copy of what was read
    assert not device_doc(run_once(logs, store))["problems"]
    monkeypatch.setattr(archive_module, "SETTLE_S", 0.0)
    doc = device_doc(run_once(logs, store))
    assert doc["problems"].get("duplicate_file") == 1


def test_a_file_under_two_names_is_one_stream(day, day_clean, tmp_path):
    """A hard link, or what a scan sees of a directory rotated faster than it can be listed
    twice alike (the follower then takes the last listing as it is): one file under two names
    is read once, as one stream (found by the 150 kB compressed-rotation soak, where the stale
    second stream of an archive held every newer file of its device back for good)."""
    logs = tmp_path / "logs"
    logs.mkdir()
    op, sense = _pair(day)
    (logs / OP).write_bytes(op)
    (logs / SENSE).write_bytes(sense)
    os.link(logs / SENSE, logs / f"{SENSE}.1")
    doc = device_doc(run_once(logs, tmp_path / "store"))
    assert not doc["problems"], doc["messages"]
    got = store_content(tmp_path / "store")
    assert got == day_clean, differences(got, day_clean)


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
    real_open, rotated = opening_module.open_regular, []

    def open_during_a_rotation(path):
        if path.name == f"{SENSE}.1" and not rotated:
            rotated.append(path)
            for k in (2, 1):
                os.replace(logs / f"{SENSE}.{k}", logs / f"{SENSE}.{k + 1}")
            os.replace(logs / SENSE, logs / f"{SENSE}.1")
            (logs / SENSE).write_bytes(parts[3])
        return real_open(path)

    monkeypatch.setattr(opening_module, "open_regular", open_during_a_rotation)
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


def test_a_copy_that_missed_what_was_read_after_it_is_no_duplicate(day, tmp_path):
    """copytruncate copies ``x``, the writer appends, then ``x`` is truncated: the follower read
    the appended bytes from ``x``, which the copy lacks. The copy is the stream's rotated file
    with nothing new in it: not a duplicate, not read again."""
    logs, sense, cut = _first_half(day, tmp_path)
    ingest = make_ingest(logs, tmp_path / "store")
    try:
        ingest.scan()
        ingest.pump()
        (logs / f"{SENSE}.1").write_bytes(sense[: cut * 4 // 5])  # copied before the last fifth was written
        _second_half_in_place(logs / SENSE, sense, cut)
        doc = _read_on(ingest)
    finally:
        ingest.close()
    assert not doc["problems"], doc["messages"]
    read = {f["path"]: f["committed_bytes"] for f in doc["files"] if f["kind"] == "sensing"}
    assert read == {SENSE: len(_header(sense) + sense[cut:])}, read  # the first half's stream has no file of its own now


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


def _logrotate_compress(logs: Path, sense: bytes, cut: int, done: float) -> bytes:
    """logrotate's ``compress`` on the first half of the sensing log, stopped part of the way:
    ``x`` renamed ``x.1``, a new ``x`` with the second half, ``x.1.gz`` written to ``done`` of
    its bytes (``x.1`` stays until the archive is complete). Returns the whole archive."""
    os.replace(logs / SENSE, logs / f"{SENSE}.1")
    (logs / SENSE).write_bytes(_header(sense) + sense[cut:])
    archive = gzip.compress(sense[:cut])
    (logs / f"{SENSE}.1.gz").write_bytes(archive[: int(len(archive) * done)])
    return archive


def test_an_archive_written_beside_its_file_is_no_copy_and_carries_the_stream_on(day, tmp_path):
    """The follower has read part of ``x`` when logrotate rotates it and starts compressing
    ``x.1``: the half-written archive is not a duplicate, and once ``x.1`` is deleted the stream
    reads on in the archive from where it was."""
    logs, sense, cut = _first_half(day, tmp_path)
    ingest = make_ingest(logs, tmp_path / "store", ingest__chunk_bytes=1 << 16)
    try:
        ingest.scan()
        ingest.pump(budget=cut // 3)
        archive = _logrotate_compress(logs, sense, cut, 0.4)
        ingest.scan()
        (logs / f"{SENSE}.1.gz").write_bytes(archive)
        ingest.scan()  # complete, but x.1 is still there
        (logs / f"{SENSE}.1").unlink()
        doc = _read_on(ingest)
    finally:
        ingest.close()
    assert not doc["problems"], doc["messages"]
    assert {f["path"]: f["compressed"] for f in doc["files"] if f["kind"] == "sensing"} == {f"{SENSE}.1.gz": True, SENSE: False}
    _as_the_copy_and_the_new_file(day, tmp_path)


def test_an_archive_found_half_written_is_read_as_it_is_written_and_holds_newer_files_back(day, tmp_path):
    """An archive whose original is gone before pmwatch saw it, found half written: what it holds
    so far is read, the newer file waits (its samples must come after the archive's), and the
    rest is read once written; nothing is finished early, or read twice."""
    logs, sense, cut = _first_half(day, tmp_path)
    archive = _logrotate_compress(logs, sense, cut, 0.6)
    (logs / f"{SENSE}.1").unlink()  # not what logrotate does, but what a scan may see of another tool
    ingest = make_ingest(logs, tmp_path / "store", ingest__chunk_bytes=1 << 16)
    try:
        doc = _read_on(ingest)
        read = {f["path"]: f["committed_bytes"] for f in doc["files"]}
        assert 0 < read[f"{SENSE}.1.gz"] < cut and read[SENSE] == 0 and not doc["problems"], doc
        (logs / f"{SENSE}.1.gz").write_bytes(archive)
        doc = _read_on(ingest)
    finally:
        ingest.close()
    assert not doc["problems"], doc["messages"]
    _as_the_copy_and_the_new_file(day, tmp_path)


def test_an_archive_read_to_its_end_does_not_end_the_sensing_log(day, tmp_path):
    """A rotated file's archive holds an open document: read to its end, it says nothing about
    whether more samples come (found by the 150 kB soak: a scan between logrotate's rename and
    the new file's first write saw only archives, and the executions waiting for their samples
    were indexed without them as the operation log went on, 30 features short)."""
    op, sense = _pair(day)
    cut_op, cut = _split_by_time(op, sense, 0.5)
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / OP).write_bytes(op[:cut_op])
    (logs / f"{SENSE}.1.gz").write_bytes(gzip.compress(sense[:cut]))  # rotated and compressed; x not there yet
    ingest = make_ingest(logs, tmp_path / "store", ingest__chunk_bytes=1 << 16)
    try:
        _read_on(ingest)
        with open(logs / OP, "ab") as fh:  # the controller goes on logging
            fh.write(op[cut_op : cut_op + 4000])
        _read_on(ingest)
        (logs / SENSE).write_bytes(_header(sense) + sense[cut:])
        with open(logs / OP, "ab") as fh:
            fh.write(op[cut_op + 4000 :])
        doc = _read_on(ingest)
    finally:
        ingest.close()
    assert not doc["problems"], doc["messages"]
    _as_the_copy_and_the_new_file(day, tmp_path)


def test_an_archive_truncated_for_good_is_read_to_where_it_ends_and_reported(day, tmp_path, monkeypatch):
    """An archive that ends mid-data and no longer changes (here: at once) is read as far as it
    goes and named, and the newer files are read after it."""
    monkeypatch.setattr(archive_module, "SETTLE_S", 0.0)
    logs, sense, cut = _first_half(day, tmp_path)
    _logrotate_compress(logs, sense, cut, 0.6)
    (logs / f"{SENSE}.1").unlink()
    doc = run_once(logs, tmp_path / "store")
    [refused] = doc["refused_files"]  # exit status 1 on every run while it is there, as for any unreadable log
    assert refused.startswith(f"{SENSE}.1.gz: cannot read: a truncated gzip archive: its data ends after byte "), refused
    read = {f["path"]: f["committed_bytes"] for f in device_doc(doc)["files"]}
    assert 0 < read[f"{SENSE}.1.gz"] < cut and read[SENSE] == (logs / SENSE).stat().st_size


def test_an_archive_is_known_by_what_it_holds_not_by_its_first_record(day, tmp_path):
    """A closed operation log read whole, then gzipped (its original deleted): the archive is
    the same stream, nothing is read again and nothing is a duplicate. A second archive that
    only starts with the same record is another file, and is read."""
    op, sense = _pair(day)
    first_end = op.index(b"</DataFrame>") + len(b"</DataFrame>")
    cut_op = _split_by_time(op, sense, 0.5)[0]
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "OperationData-a.xml").write_bytes(op[:cut_op] + b"</OperationData>\n")
    (logs / SENSE).write_bytes(sense)
    store = tmp_path / "store"
    first = device_doc(run_once(logs, store))
    compress(logs / "OperationData-a.xml")
    again = device_doc(run_once(logs, store))
    assert again["counts"] == first["counts"] and not again["problems"], again["messages"]
    other = op[:first_end] + b"\n" + op[cut_op:]
    (logs / "OperationData-b.xml.gz").write_bytes(gzip.compress(other))
    doc = device_doc(run_once(logs, store))
    assert "duplicate_file" not in doc["problems"], doc["messages"]
    read = {f["path"]: f["committed_bytes"] for f in doc["files"]}
    assert read == {
        "OperationData-a.xml.gz": cut_op + len(b"</OperationData>\n"),
        "OperationData-b.xml.gz": len(other),
        SENSE: len(sense),
    }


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

    stamps = [
        (m.start(), parse_datetime_ms(m.group(1).decode(), zone("UTC")))
        for m in re.finditer(rb"<DataFrame>\s*<DateTime>([^<]+)<", op)
    ]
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
