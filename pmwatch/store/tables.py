"""The store's bulk tables built from what the index gives: features, raw samples by day, fault samples."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

import numpy as np
import pyarrow as pa

from pmwatch.channels import Channels
from pmwatch.index.join import coalesce
from pmwatch.parse.sensing import Samples
from pmwatch.tables import PARAMETER, SCHEMAS, TS
from pmwatch.timebase import SEGMENT_MS

#: Raw samples are handed to the store's writer this many at a time. The batch is held several
#: times over while it is partitioned, built and compressed beside the next one: on a 4-day log
#: (549 MB) the main process peaks at 254 MB with 1 M samples, 229 MB with 500 k (1-day log: 216
#: and 188 MB), for the same CPU time and store size (the writer's segments are compacted later).
RAW_FLUSH_SAMPLES = 500_000
#: raw parts at least this large are sealed as they are; smaller ones in a row are joined first
RAW_CHUNK_SAMPLES = 65_536


def features_table(device: str, channels: Channels, items: list) -> pa.Table:
    """The features table for (pmi_idx, Features) pairs."""

    def cat(arrays: list[np.ndarray], dtype: Any) -> np.ndarray:
        return np.concatenate(arrays) if arrays else np.empty(0, dtype)

    feats = [f for _, f in items]
    ch_all = cat([f.channels for f in feats], np.int32)
    pmi_all = cat([np.full(len(f.channels), pmi, np.int32) for pmi, f in items], np.int32)
    count_all = cat([f.count for f in feats], np.int64)
    sums = cat([f.sum for f in feats], np.float64)
    bins = feats[0].profile.shape[1] if feats else 0
    profile = cat([f.profile.reshape(-1) for f in feats], np.float32)
    keys = channels.keys
    names = sorted({keys[c][1] for c in ch_all})
    index = {n: i for i, n in enumerate(names)}
    n = len(ch_all)
    offsets = pa.array(np.arange(0, n * bins + 1, max(bins, 1))[: n + 1].astype(np.int32))
    return pa.Table.from_arrays(
        [
            pa.DictionaryArray.from_arrays(pa.array(np.zeros(n, np.int8)), pa.array([device])),
            pa.array(pmi_all),
            pa.array(np.array([keys[c][0] for c in ch_all], np.int8)),
            pa.DictionaryArray.from_arrays(
                pa.array([index[keys[c][1]] for c in ch_all], pa.int16()), pa.array(names, pa.string())
            ),
            pa.array(count_all),
            pa.array(sums),
            pa.array(cat([f.sumsq for f in feats], np.float64)),
            pa.array(cat([f.min for f in feats], np.float64)),
            pa.array(cat([f.max for f in feats], np.float64)),
            pa.array(sums / np.maximum(count_all, 1)),
            pa.array(cat([f.rough for f in feats], np.float64)),
            pa.ListArray.from_arrays(offsets, pa.array(profile, pa.float32())),
        ],
        schema=SCHEMAS["features"],
    )


def samples_table(name: str, device: str, channels: Channels, samples: Samples, **constants: int) -> pa.Table:
    """Samples as a table of schema ``name`` (``raw`` or ``fault_samples``)."""
    keys = channels.keys
    joints = np.array([k[0] for k in keys], np.int8)[samples.ch]
    names = sorted({k[1] for k in keys})
    index = np.array([names.index(k[1]) for k in keys], np.int16)[samples.ch]
    n = len(samples)
    columns = {
        "device": pa.DictionaryArray.from_arrays(pa.array(np.zeros(n, np.int8)), pa.array([device])),
        "time": pa.array(samples.t, pa.int64()).cast(TS),
        "joint": pa.array(joints),
        "parameter": pa.DictionaryArray.from_arrays(pa.array(index), pa.array(names, pa.string())).cast(PARAMETER),
        "value": pa.array(samples.val),
    }
    for key, value in constants.items():
        columns[key] = pa.array(np.full(n, value, np.int64))
    schema = SCHEMAS[name]
    return pa.Table.from_arrays([columns[f.name] for f in schema], schema=schema)


def raw_days(parts: list[Samples]) -> list[tuple[str, list[Samples]]]:
    """Raw samples (in time order, as the indexer releases them, in parts) split by UTC day of the
    clock (YYYY-MM-DD; ``YYYY-MM-DD+k`` in the time segment ``k`` after a clock set back, see
    :data:`~pmwatch.timebase.SEGMENT_MS`), in time order, as views of the parts: a part that
    spans midnight or a segment's start is cut there (found by bisection), and none is copied."""
    day_ms = 86_400_000
    days: dict[tuple[int, int], list[Samples]] = {}
    for part in parts:
        if not len(part):
            continue
        for segment in range(int(part.t[0]) // SEGMENT_MS, int(part.t[-1]) // SEGMENT_MS + 1):
            base = segment * SEGMENT_MS
            lo, hi = np.searchsorted(part.t, [base, base + SEGMENT_MS], side="left").tolist()
            if hi <= lo:
                continue
            clock = part.t[lo:hi] - base
            first, last = int(clock[0]) // day_ms, int(clock[-1]) // day_ms
            edges = (lo + np.searchsorted(clock, np.arange(first + 1, last + 1, dtype=np.int64) * day_ms, side="left")).tolist()
            for day, a, b in zip(range(first, last + 1), [lo, *edges], [*edges, hi]):
                if b > a:
                    days.setdefault((segment, day), []).append(part if b - a == len(part) else part.take(slice(a, b)))
    return [(_day_name(segment, day), ps) for (segment, day), ps in sorted(days.items())]


def _day_name(segment: int, day: int) -> str:
    name = datetime.fromtimestamp(day * 86_400, UTC).strftime("%Y-%m-%d")
    return f"{name}+{segment}" if segment else name


def raw_table(device: str, channels: Channels, parts: list[Samples]) -> pa.Table:
    """Samples of one day, in parts, as one table of the raw schema: a chunk per part of at least
    ``RAW_CHUNK_SAMPLES``, so that a backlog's are not copied once more (a staging holds about
    ``RAW_FLUSH_SAMPLES``, 10 MB); smaller ones in a row are joined into one, as live reading
    releases a few frames at a time (thousands of tiny chunks took a second to seal)."""
    return pa.concat_tables([samples_table("raw", device, channels, part) for part in coalesce(parts, RAW_CHUNK_SAMPLES)])
