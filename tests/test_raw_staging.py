"""Staging raw samples: split by UTC day as the released parts come, then built and sealed in
the background (``DeviceStore.stage_soon``) — listed in the order staged, waited for by every
read and commit, and a failed write fails the commit as a failed write in the main thread does."""

from __future__ import annotations

import errno
import os
import random
import threading
import time

import numpy as np
import pyarrow as pa
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.channels import Channels
from pmwatch.errors import PmwatchError
from pmwatch.parse.sensing import Samples
from pmwatch.store import device as store_device
from pmwatch.store import segments
from pmwatch.store.device import DeviceStore
from pmwatch.store.tables import RAW_CHUNK_SAMPLES, raw_days, raw_table, samples_table


def _slow_segment(start: int, rows: int, delay: float, built_on: list[str]):
    def make() -> pa.Table:
        time.sleep(delay)
        built_on.append(threading.current_thread().name)
        return pa.table({"x": pa.array(range(start, start + rows), pa.int64())})

    return make


def test_segments_staged_in_the_background_keep_their_order_and_reach_the_checkpoint(tmp_path):
    rng = random.Random(7)
    store = DeviceStore(tmp_path, "1")
    store.load()
    built_on: list[str] = []
    total = 0
    for i in range(12):
        rows = rng.randint(0, 30)  # an empty table stages nothing
        store.stage_soon("numbers", _slow_segment(total, rows, rng.uniform(0, 0.02), built_on), f"date=2020-05-{19 + i % 2}")
        total += rows
        if i == 5:  # a plain stage in between waits for those before it
            store.stage("numbers", pa.table({"x": pa.array([], pa.int64())}))
            assert store.read("numbers")["x"].to_pylist() == list(range(total))
    assert len(store._writing) <= store_device.WRITES_AHEAD
    assert store.has_staged  # listed or still being sealed
    store.commit({}, {})
    assert not store.has_staged
    assert all(name.startswith("pmwatch-store") for name in built_on)
    assert store.read("numbers")["x"].to_pylist() == list(range(total))
    reopened = DeviceStore(tmp_path, "1")
    reopened.load()
    assert [e["name"] for e in reopened.segments("numbers")] == [e["name"] for e in store.segments("numbers")]
    assert reopened.read("numbers")["x"].to_pylist() == list(range(total))


def test_a_background_write_that_fails_fails_the_commit_and_every_later_write(tmp_path, monkeypatch):
    store = DeviceStore(tmp_path, "1")
    store.load()
    store.stage("numbers", pa.table({"x": pa.array([1, 2], pa.int64())}))
    store.commit({}, {})

    def no_space(fd: int) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(segments.os, "fsync", no_space)
    store.stage_soon("numbers", _slow_segment(3, 5, 0.01, []))
    with pytest.raises(PmwatchError, match="cannot write the store .*No space left.*checkpoint 1"):
        store.commit({}, {})
    monkeypatch.undo()
    with pytest.raises(PmwatchError, match="cannot write the store"):
        store.stage_soon("numbers", _slow_segment(8, 1, 0, []))
    assert not list(tmp_path.rglob(".*.tmp")), "a half-written file was left behind"
    reopened = DeviceStore(tmp_path, "1")
    checkpoint, _, notes = reopened.load()
    assert checkpoint is not None and checkpoint["seq"] == 1 and not notes
    assert reopened.read("numbers")["x"].to_pylist() == [1, 2]


DAY = 86_400_000


@settings(max_examples=150, deadline=None, derandomize=True)
@given(
    st.lists(st.integers(0, 3 * DAY // 2), min_size=0, max_size=60),
    st.lists(st.integers(0, 8), max_size=12),
    st.integers(17_000, 20_000),
)
def test_raw_samples_split_by_day_as_each_sample_says(steps, cuts, first_day):
    t = first_day * DAY - DAY // 2 + np.cumsum(np.array(steps, np.int64))
    t[len(t) // 2 :] = np.maximum(t[len(t) // 2 :], (first_day + 1) * DAY)  # a sample on midnight
    samples = Samples(t, np.arange(len(t), dtype=np.int32), t.astype(float))
    bounds = sorted({min(c * 7, len(t)) for c in cuts} | {0, len(t)})
    parts = [samples.take(slice(lo, hi)) for lo, hi in zip(bounds, bounds[1:])]
    days = raw_days(parts)
    assert all(np.shares_memory(piece.t, samples.t) for _, pieces in days for piece in pieces)  # views, not copies
    got = {day: Samples.concat(ps).t.tolist() for day, ps in days}
    want: dict[str, list[int]] = {}
    for ms in t.tolist():
        want.setdefault(time.strftime("%Y-%m-%d", time.gmtime(ms // 1000)), []).append(ms)
    assert got == want
    assert list(got) == sorted(got)


def test_a_days_raw_table_is_its_large_parts_without_a_copy_and_its_small_ones_joined():
    """A day's raw samples are sealed from its large parts as they are (a commit's raw samples
    are about 10 MB, and were copied once more to be joined), while the small parts live reading
    releases, a few frames each, are joined: a chunk each made sealing take a second. The table
    holds the same rows as the parts joined."""
    channels = Channels()
    for key in ((1, "current"), (2, "angle")):
        channels.id(*key)
    rng = np.random.default_rng(4)
    n = 3 * RAW_CHUNK_SAMPLES + 2001
    t = np.sort(rng.integers(0, DAY, n)).astype(np.int64)
    samples = Samples(t, rng.integers(0, 2, n).astype(np.int32), rng.normal(0, 1, n))
    big = RAW_CHUNK_SAMPLES
    cuts = [0, big, big + 1, *range(2 * big + 1, 2 * big + 2002, 40), n]  # large, 1, large, 50 of 40, large
    parts = [samples.take(slice(lo, hi)) for lo, hi in zip(cuts, cuts[1:])]
    table = raw_table("1", channels, parts)
    assert table.equals(samples_table("raw", "1", channels, samples))
    chunks = table["value"].chunks
    assert [len(c) for c in chunks] == [big, 1, big, 2000, big]  # the 50 small parts are one chunk
    assert chunks[0].buffers()[1].address == parts[0].val.ctypes.data  # large parts: their own memory
    assert (
        chunks[2].buffers()[1].address == parts[2].val.ctypes.data and chunks[4].buffers()[1].address == parts[-1].val.ctypes.data
    )
