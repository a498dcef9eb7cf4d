"""Compaction: many small segments become few, none larger than a merge may hold in memory."""

from __future__ import annotations

import pyarrow as pa

from pmwatch.store import device as store_device
from pmwatch.store.device import DeviceStore


def _segment(start: int, rows: int) -> pa.Table:
    return pa.table({"x": pa.array(range(start, start + rows), pa.int64())})


def test_small_segments_merge_in_bounded_batches_and_keep_every_row(tmp_path, monkeypatch):
    monkeypatch.setattr(store_device, "COMPACT_ROWS", 250)
    store = DeviceStore(tmp_path, "1")
    store.load()
    total = 0
    for _ in range(store_device.COMPACT_AFTER + 6):
        store.stage("numbers", _segment(total, 40), "date=2020-05-19")
        total += 40
        store.commit({}, {})
    before = len(store.segments("numbers"))
    store.compact()
    store.commit({}, {})
    after = store.segments("numbers")
    assert before == store_device.COMPACT_AFTER + 6 and len(after) < before
    assert all(e["rows"] <= 250 for e in after)
    assert all(e["name"].startswith("date=2020-05-19/") for e in after)
    assert store.read("numbers")["x"].to_pylist() == list(range(total))  # in the order written
    reopened = DeviceStore(tmp_path, "1")
    reopened.load()
    assert reopened.read("numbers")["x"].to_pylist() == list(range(total))


def test_files_no_checkpoint_lists_are_removed_on_load_and_listed_ones_kept(tmp_path):
    store = DeviceStore(tmp_path, "1")
    store.load()
    store.stage("numbers", _segment(0, 10), "date=2020-05-19")
    store.stage("flat", _segment(10, 5))
    store.commit({}, {})
    stray = [store.dir / "numbers" / "date=2099-01-01" / "00000099-0001.arrow", store.dir / "flat" / "00000099-0001.arrow"]
    for path in stray:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(b"left by a run killed before its checkpoint")
    half = store.dir / "flat" / ".00000099-0002.arrow.tmp"
    half.write_bytes(b"half")
    reopened = DeviceStore(tmp_path, "1")
    reopened.load()
    assert not any(p.exists() for p in [*stray, half])
    assert not (store.dir / "numbers" / "date=2099-01-01").exists()  # an emptied day folder goes too
    assert reopened.read("numbers")["x"].to_pylist() == list(range(10)) and reopened.read("flat")["x"].to_pylist() == list(range(10, 15))
