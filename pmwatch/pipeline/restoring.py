"""Restoring a device's pipeline from its store: the index's state, the detection engine, the
verdicts saved at the last commit, and what settled runs left (read a segment at a time)."""

from __future__ import annotations

import json
import time
from collections import deque
from collections.abc import Callable
from functools import partial
from typing import TYPE_CHECKING, Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from pmwatch import __version__
from pmwatch.channels import Channels
from pmwatch.detect.execution import Execution
from pmwatch.errors import StoreDamaged
from pmwatch.index.checkpoint import restore_indexer
from pmwatch.index.join import PROFILE_BINS, Features
from pmwatch.parse.sensing import Samples
from pmwatch.pipeline.judged import Unreadable, read_judged
from pmwatch.pipeline.settled_view import SettledAnomalies
from pmwatch.store.migrate import migrate
from pmwatch.store.settled import read_settled
from pmwatch.tables import SCHEMAS, RowLog, table_rows

JUDGED_FORMAT = 1  # of the ``judged`` table (pmwatch/pipeline/judged.py)
#: the engine's settled rows by kind: the store's table, and the schema of the columns it keeps
_SETTLED_KINDS = {"anomalies": ("settled_anomalies", "settled_anomalies"), "variance": ("settled_variance", "pm_variance")}
#: the detection snapshots that settled rows are part of, and their kind
_SNAPSHOTS = {"anomalies": "anomalies", "pm_variance": "variance"}
#: what a live run keeps in memory of the rows settled groups left (the rest is in the store): the
#: newest anomalies of each detector, and the newest variance rows and intervals (the views show
#: 2,000 of each)
LIVE_ANOMALIES = 2_000
LIVE_VARIANCE_ROWS = 60_000
LIVE_INTERVALS = 2_000


if TYPE_CHECKING:
    from pmwatch.pipeline.device import DevicePipeline


def load(p: DevicePipeline, check_logs: Callable[[list[dict[str, Any]], str], str | None] | None = None) -> list[dict[str, Any]]:
    """Restore from the store; return the persisted streams for the follower. ``check_logs``:
    see :meth:`DeviceStore.load`."""
    checkpoint, held, notes = p.store.load(check_logs)
    p.notes.extend(notes)
    if checkpoint is None:
        return []
    p.notes.extend(migrate(p.store, checkpoint.get("store_schema", 1)))
    p.channels = Channels([tuple(k) for k in checkpoint["channels"]])
    restore_indexer(p.indexer, checkpoint["indexer"], held.get("join", Samples.empty()))
    p.faults.restore(checkpoint.get("faults", {}), held)
    if p.style is None:
        p.style = checkpoint.get("style")
    p.tick_ms = checkpoint.get("tick_ms", 10)
    p.problems.counts.update(checkpoint.get("problem_counts", {}))
    if p.engine is not None:
        _load_engine(p, checkpoint.get("detection", {}))
    return checkpoint.get("streams", [])


def _load_engine(p: DevicePipeline, state: dict[str, Any]) -> None:
    """Give the engine what the store holds: what settled runs left, and the executions of
    the runs that have not settled (judged afresh) and of the history references."""
    engine = p.engine
    assert engine is not None
    engine.tick_ms = p.tick_ms
    engine.set_channels(p.channels.keys)
    read = lambda name: p.store.read(name, SCHEMAS[name]).to_pylist()  # noqa: E731
    engine.add_identities(read("programs"), read("motions"), read("pm_idx"))
    events = p.store.read("events", SCHEMAS["events"])
    engine.add_events(table_rows(events.filter(pc.greater_equal(events["level"], 2))))
    settled = set(state.get("settled_runs", [])) if engine.settle_after else set()
    pmis = p.store.read("pmis", SCHEMAS["pmis"])
    history = pmis.schema.empty_table()
    if settled:
        _restore_settled(p, settled)
        old = pc.is_in(pmis["program_idx"], value_set=pa.array(sorted(settled), pa.int32()))
        engine.superseded = set(state.get("superseded", []))
        kept = pc.invert(pc.is_in(pmis["program_id"], value_set=pa.array(sorted(engine.superseded), pa.int32())))
        history = history_tail(pmis.filter(pc.and_(old, kept)), engine.history_window)
        pmis = pmis.filter(pc.invert(old))
    executions = [Execution(row) for row in table_rows(pa.concat_tables([history, pmis]))]
    engine.features_source = partial(_fill_features, p)  # read when first needed: verdicts saved at the last commit may do
    engine.add_history(executions[: history.num_rows], filled=False)
    engine.add_executions(executions[history.num_rows :], filled=False)
    runs = read("program_runs")
    engine.add_runs([r for r in runs if r["program_idx"] in settled])
    p._runs_waiting = [ms_row(r) for r in runs if r["program_idx"] not in settled]  # given on as their executions are released
    p._release_runs(p.indexer.join.released_upto if p.indexer.expects_sensing else p.indexer.last_ms)
    engine.intervals = RowLog("intervals", p.device, first=partial(_stored_intervals, p))  # 280 k rows on the paper-scale store
    for name, per_channel in state.get("stream_state", {}).items():
        if name in engine.stream_state:
            engine.stream_state[name] = {int(c): st for c, st in per_channel.items()}
    known = state.get("snapshot_settled", {})
    p._snapshot_settled = {name: known.get(name, None if p.store.segments(name) else 0) for name in _SNAPSHOTS}
    _take_judged(p, state.get("judged"))


def _take_judged(p: DevicePipeline, settings: dict[str, Any] | None) -> None:
    """Take over the verdicts the last commit saved (the ``judged`` table), if they were made
    by the same detectors with the same settings; groups they do not cover are judged as usual."""
    engine = p.engine
    assert engine is not None
    p._judged_settings = settings
    if settings != settings_now(p):
        return
    try:
        summaries, judged = read_judged(p.store.read("judged", SCHEMAS["judged"]))
    except (Unreadable, OSError, ValueError, StoreDamaged) as exc:
        p.notes.append(f"the verdicts saved at the last commit cannot be used ({exc}); the PM_idx in memory are judged again")
        return
    p.changes.extend(engine.take_judged(summaries, judged, report=p.keep_changes))
    p._staged_revision = engine.revision  # the store's snapshots hold these verdicts


def settings_now(p: DevicePipeline) -> dict[str, Any]:
    """What verdicts depend on besides the data: the detectors and their parameters, the
    channels, the history and profile windows and settling (as JSON reads them back)."""
    engine = p.engine
    assert engine is not None
    return json.loads(
        json.dumps(
            {
                "format": JUDGED_FORMAT,
                "pmwatch": __version__,
                "detectors": [[d.name, d.version, repr(d)] for d in engine.detectors],
                "channels": engine.channels,
                "history_window": engine.history_window,
                "profile_window": engine.profile_window,
                "settle_after": engine.settle_after,
            }
        )
    )


def _stored_intervals(p: DevicePipeline) -> pa.Table:
    """The stored intervals of the stream detectors that run."""
    return _of_stream_detectors(p, p.store.read("intervals", SCHEMAS["intervals"]))


def _of_stream_detectors(p: DevicePipeline, intervals: pa.Table) -> pa.Table:
    assert p.engine is not None
    return intervals.filter(pc.is_in(intervals["detector"], value_set=pa.array(sorted(p.engine.stream_state), pa.string())))


def _stored_settled(p: DevicePipeline, kind: str) -> pa.Table:
    """What the settled runs left of ``kind`` (``anomalies``, ``variance``) in the store, in
    the columns the engine keeps."""
    name, schema = _SETTLED_KINDS[kind]
    return _of_settled_runs(
        p, p.store.read(name, SCHEMAS[name], columns=SCHEMAS[schema].names)
    )  # a variance row's text: read by a report


def _of_settled_runs(p: DevicePipeline, table: pa.Table) -> pa.Table:
    assert p.engine is not None
    ours = pc.is_in(table["program_idx"], value_set=pa.array(sorted(p.engine.settled_runs), pa.int32()))
    return table if pc.all(ours).as_py() is not False else table.filter(ours)  # (all, but for a crash)


def leave_stored_rows(p: DevicePipeline, live: bool) -> None:
    """Let the rows the store now holds for reports go from memory until a report asks for
    them: what settled runs left, and the intervals (``live``: but the newest, which the live
    views show)."""
    assert p.engine is not None
    p.engine.settled["anomalies"].leave(partial(_stored_settled, p, "anomalies"))
    p.engine.settled["variance"].leave(partial(_stored_settled, p, "variance"), keep=LIVE_VARIANCE_ROWS if live else 0)
    p.engine.intervals.leave(partial(_stored_intervals, p), keep=LIVE_INTERVALS if live else 0)


def start_following(p: DevicePipeline) -> None:
    """From now on the logs are followed (the UI, ``--jsonl``): keep in memory only what the
    live views show of the rows settled groups left. A restart's rows, which only the store
    holds, are read one segment at a time, never all at once: a store of months holds
    millions of them. (The view counts each segment's executions as new: an execution's rows
    settle together, a commit stages them in one segment, and a merge never splits one.)

    A device without a sensing log holds its ended executions ``ingest.sensing_wait_s`` for
    one to appear (:meth:`end_sensing_wait`)."""
    if not p.indexer.has_sensing:
        p.indexer.hold_for_sensing = True
        p._sensing_wait_until = time.monotonic() + float(p.config.get("ingest.sensing_wait_s"))
    engine = p.engine
    if engine is None or p.settled_view is not None:
        return
    view = p.settled_view = SettledAnomalies(LIVE_ANOMALIES)
    anomalies, variance = engine.settled["anomalies"], engine.settled["variance"]
    if anomalies.unread:
        engine.settled["anomalies"] = _newest_stored(
            p,
            "settled_anomalies",
            "settled_anomalies",
            partial(_of_settled_runs, p),
            0,
            partial(_stored_settled, p, "anomalies"),
            view.add,
        )
    else:
        view.add(anomalies.table())
    if variance.unread:
        engine.settled["variance"] = _newest_stored(
            p,
            "settled_variance",
            "pm_variance",
            partial(_of_settled_runs, p),
            LIVE_VARIANCE_ROWS,
            partial(_stored_settled, p, "variance"),
        )
    if engine.intervals.unread:
        engine.intervals = _newest_stored(
            p, "intervals", "intervals", partial(_of_stream_detectors, p), LIVE_INTERVALS, partial(_stored_intervals, p)
        )
    leave_stored_rows(p, live=True)


def _newest_stored(
    p: DevicePipeline,
    name: str,
    schema: str,
    ours: Callable[[pa.Table], pa.Table],
    keep: int,
    stored: Callable[[], pa.Table],
    each: Callable[[pa.Table], None] | None = None,
) -> RowLog:
    """A :class:`RowLog` of schema ``schema`` of the rows of table ``name`` that ``ours``
    keeps, read one segment at a time (``each`` sees every one, in order): it holds the
    newest ``keep`` of them, and ``stored`` reads the rest when they are next needed."""
    count, held, newest = 0, 0, deque[pa.Table]()
    columns = SCHEMAS[schema].names
    for entry in p.store.segments(name):
        part = ours(p.store.read(name, SCHEMAS[name], where=partial(_named, entry["name"]), columns=columns))
        if each is not None:
            each(part)
        count += part.num_rows
        newest.append(part)
        held += part.num_rows
        while newest and held - newest[0].num_rows >= keep:
            held -= newest.popleft().num_rows
    kept = min(keep, held)
    tail = pa.concat_tables(newest).slice(held - kept) if kept else None
    # a copy: a slice would hold on to every buffer it was cut from
    return RowLog(
        schema,
        p.device,
        tail.take(pa.array(np.arange(kept))) if tail is not None else None,
        first=stored,
        first_rows=count - kept,
    )


def _fill_features(p: DevicePipeline, executions: list[Execution]) -> None:
    """Give executions restored from the ``pmis`` table their features (the engine's
    ``features_source``)."""
    fill_features(executions, features_of(p, np.array([e.row["pmi_idx"] for e in executions], np.int64)), p.channels)


def features_of(p: DevicePipeline, pmi_idx: np.ndarray) -> pa.Table:
    """The features of these executions, read from the segments whose PMI range holds one."""
    wanted = np.unique(pmi_idx.astype(np.int64))

    def holds(entry: dict[str, Any]) -> bool:
        if "min_pmi" not in entry:
            return True
        at = np.searchsorted(wanted, entry["min_pmi"])
        return bool(at < len(wanted) and wanted[at] <= entry["max_pmi"])

    features = p.store.read("features", SCHEMAS["features"], holds)
    return features.filter(pc.is_in(features["pmi_idx"], value_set=pa.array(wanted, pa.int32())))


def _restore_settled(p: DevicePipeline, runs: set[int]) -> None:
    """Give the engine what the settled ``runs`` left (the newest measure and level of each)."""
    engine = p.engine
    assert engine is not None
    engine.settled_runs = set(runs)
    keep = pa.array(sorted(runs), pa.int32())
    for kind, (_, schema) in _SETTLED_KINDS.items():
        engine.settled[kind] = RowLog(schema, p.device, first=partial(_stored_settled, p, kind))  # read when first needed
    table = p.store.read("settled", SCHEMAS["settled"])
    measures, engine.levels = read_settled(table.filter(pc.is_in(table["program_idx"], value_set=keep)), engine.level_runs)
    for name, rows in measures.items():
        engine.add_settled_rows(name, rows)


def execution(row: dict[str, Any], f: Features) -> Execution:
    """An engine execution from an indexer PMI row and its features.

    The profile is in float32, as the store keeps it (half the memory of an execution): one
    judged from memory and the same one judged from the store after a restart get the same
    scores. Its arrays are the features' own (neither is changed)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = f.sum / f.count
        std = np.sqrt(np.maximum(f.sumsq / f.count - mean * mean, 0.0))
    return Execution(row, f.channels, f.count.astype(float), mean, std, f.min, f.max, f.rough, f.profile)


def ms_row(row: dict[str, Any]) -> dict[str, Any]:
    """A stored row with its timestamps back in milliseconds (as the indexer writes them)."""
    out = dict(row)
    for stored, ms in (("start_time", "start_ms"), ("end_time", "end_ms"), ("time", "t_ms"), ("first_seen", "first_seen_ms")):
        if stored in out:
            value = out.pop(stored)
            out[ms] = int(value.timestamp() * 1000) if value is not None else None
    return out


def history_tail(pmis: pa.Table, window: int) -> pa.Table:
    """Per PM_id, the last ``window`` INFO-only executions of ``pmis`` (the history reference)."""
    trusted = pmis.filter(
        pc.and_(pc.and_(pc.equal(pmis["n_warn"], 0), pc.equal(pmis["n_error"], 0)), pc.invert(pmis["truncated"]))
    )
    pm_id, run, pmi = (trusted[k].to_numpy().astype(np.int64) for k in ("pm_id", "program_idx", "pmi_idx"))
    order = np.lexsort((pmi, run, pm_id))  # by PM_id, then in run order
    ends = np.searchsorted(pm_id[order], pm_id[order], "right")  # where each one's PM_id ends
    keep = np.sort(pmi[order][ends - np.arange(len(order)) <= window])
    return pmis.filter(pc.is_in(pmis["pmi_idx"], value_set=pa.array(keep, pa.int32())))


def fill_features(executions: list[Execution], features: pa.Table, channels: Channels) -> None:
    """Fill in the features of executions restored from the ``pmis`` table from the stored
    ``features`` table (the figures of :func:`execution`, computed for every row at once)."""
    if not executions:
        return
    order = np.argsort(features["pmi_idx"].to_numpy(), kind="stable")  # the rows of each PMI together, in stored order
    pmi = features["pmi_idx"].to_numpy()[order]
    ch = channel_ids(features, channels)[order]
    count, total, squares, lo, hi, rough = (
        features[n].to_numpy().astype(np.float64)[order] for n in ("count", "sum", "sumsq", "min", "max", "rough")
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = total / count
        std = np.sqrt(np.maximum(squares / count - mean * mean, 0.0))
    profiles = features.column("profile").combine_chunks()
    bins = int(profiles.value_lengths()[0].as_py()) if len(profiles) else PROFILE_BINS
    profile = profiles.flatten().to_numpy(zero_copy_only=False).reshape(len(profiles), bins)[order]
    wanted = np.array([e.row["pmi_idx"] for e in executions], np.int64)
    starts, stops = np.searchsorted(pmi, wanted, "left").tolist(), np.searchsorted(pmi, wanted, "right").tolist()
    # copies, so that an execution kept long (a history reference) does not keep the whole table alive
    for e, a, b in zip(executions, starts, stops):
        e.channels, e.count, e.mean, e.std = ch[a:b].copy(), count[a:b].copy(), mean[a:b].copy(), std[a:b].copy()
        e.minimum, e.maximum, e.rough, e.profile = lo[a:b].copy(), hi[a:b].copy(), rough[a:b].copy(), profile[a:b].copy()


def channel_ids(features: pa.Table, channels: Channels) -> np.ndarray:
    """The channel id of every row of a features table (new channels numbered in row order)."""
    if features.num_rows == 0:
        return np.empty(0, np.int32)
    parameter = features["parameter"].combine_chunks()
    names = parameter.dictionary.to_pylist()
    pair = features["joint"].to_numpy().astype(np.int64) * len(names) + parameter.indices.to_numpy()
    keys, first, inverse = np.unique(pair, return_index=True, return_inverse=True)
    ids = np.empty(len(keys), np.int32)
    for k in np.argsort(first, kind="stable"):
        ids[k] = channels.id(int(keys[k] // len(names)), names[keys[k] % len(names)])
    return ids[inverse.reshape(-1)]


def _named(name: str, entry: dict[str, Any]) -> bool:
    """Is ``entry`` (of a store's segment list) the segment ``name``?"""
    return bool(entry["name"] == name)
