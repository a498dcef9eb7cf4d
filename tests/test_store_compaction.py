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
    assert reopened.read("numbers")["x"].to_pylist() == list(range(10)) and reopened.read("flat")["x"].to_pylist() == list(
        range(10, 15)
    )


def test_a_tables_current_part_is_replaced_alone_and_never_merged(tmp_path):
    """A snapshot's settled rows are appended once; its current part (the rows that still change)
    replaces the one before at each commit, and compaction merges only the appended segments."""
    store = DeviceStore(tmp_path, "1")
    store.load()
    settled: list[int] = []
    for commit in range(store_device.COMPACT_AFTER + 4):
        store.stage("snap", _segment(commit * 10, 3))  # settled since the last commit
        settled.extend(range(commit * 10, commit * 10 + 3))
        store.stage("snap", _segment(1000, 1), current=True)  # staged twice: the newer one holds
        store.stage("snap", _segment(1000 + commit, 2), current=True)
        assert store.read("snap")["x"].to_pylist() == [*settled, 1000 + commit, 1001 + commit]  # before the commit as after
        store.compact()
        store.commit({}, {})
        assert store.read("snap")["x"].to_pylist() == [*settled, 1000 + commit, 1001 + commit]
    entries = store.segments("snap")
    assert sum(e.get("current", False) for e in entries) == 1 and entries[-1].get("current") and entries[-1]["rows"] == 2
    assert len(entries) < store_device.COMPACT_AFTER  # the appended ones were merged
    store.stage("snap", _segment(5000, 1), replace=True)  # written whole: the current part goes too
    store.commit({}, {})
    reopened = DeviceStore(tmp_path, "1")
    reopened.load()
    assert reopened.read("snap")["x"].to_pylist() == [5000]
