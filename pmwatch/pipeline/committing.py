"""Committing a device's pipeline: the rows, raw samples, features and detection results staged
into the store, the checkpoint that makes them one step, and retention."""

from __future__ import annotations

import json
from datetime import UTC, datetime
from functools import partial
from typing import TYPE_CHECKING, Any

import pyarrow as pa

from pmwatch.channels import Channels
from pmwatch.detect.engine import interval_rows
from pmwatch.glibc_heap import release_freed_memory
from pmwatch.index.checkpoint import indexer_state
from pmwatch.index.sections import Outbox
from pmwatch.parse.sensing import Samples
from pmwatch.pipeline import restoring
from pmwatch.pipeline.judged import judged_table
from pmwatch.pipeline.restoring import _SNAPSHOTS
from pmwatch.store.settled import settled_table
from pmwatch.store.tables import features_table, raw_days, raw_table, samples_table
from pmwatch.tables import SCHEMAS, rows_to_table
from pmwatch.tail.follower import Follower

_ROW_TABLES = ("boots", "programs", "program_runs", "motions", "pm_idx", "pmis", "events")


if TYPE_CHECKING:
    from pmwatch.pipeline.device import DevicePipeline


def _channels_now(p: DevicePipeline) -> Channels:
    """The device's channels as they are now, for a table built on the writer thread (the main
    thread may add more meanwhile)."""
    return Channels(list(p.channels.keys))


def stage_raw(p: DevicePipeline) -> None:
    out = p.indexer.out
    if not out.raw:
        return
    days = raw_days(out.raw)
    out.raw = []
    p._fed["raw"] = 0
    p._raw_pending = 0
    channels = _channels_now(p)
    for day, parts in days:
        p.store.stage_soon(
            "raw",
            partial(raw_table, p.device, channels, parts),
            f"date={day}",
            min_ms=int(parts[0].t[0]),
            max_ms=int(parts[-1].t[-1]),
        )


def commit(p: DevicePipeline, follower: Follower, raw_days: int, snapshots: bool = True, read_ahead: int = 0) -> None:
    """Seal everything indexed since the last commit, then the checkpoint (nothing, when the
    checkpoint in force already says all of it: a restart that found nothing new).

    Without ``snapshots`` the detection snapshots (current anomalies, PM_idx variances,
    saved verdicts) wait for a later commit: the commits inside a ``--once`` backlog, whose
    verdicts nobody reads before its last one, and which a restart judges again where they
    differ from the saved ones. ``read_ahead``: the chunk size of a backlog's reading, whose
    next chunks the reading process reads during the commit."""
    out = p.indexer.out
    p.drain()
    p._hand_on()
    if _unchanged(p):
        return
    for s in p.streams:
        follower.seal(s)
    streams = [s.persisted() for s in p.streams]  # as used: what is read ahead is not
    if read_ahead:
        p._read_ahead(follower, read_ahead, {})
    stage_raw(p)
    _stage_detection(p, snapshots)
    for name in _ROW_TABLES:
        rows = getattr(out, name)
        if rows:
            p.store.stage(name, rows_to_table(name, p.device, rows))
    if out.features:
        p.store.stage(
            "features",
            features_table(p.device, p.channels, out.features),
            min_pmi=min(pmi for pmi, _ in out.features),
            max_pmi=max(pmi for pmi, _ in out.features),
        )
    new_problems = p.problems.take_new()
    if new_problems:
        rows = [{"kind": p.kind, "file": p.file, "offset": p.offset, "message": p.message} for p in new_problems]
        p.store.stage("problems", rows_to_table("problems", p.device, rows))
    if raw_days > 0:
        _retention(p, raw_days)
    p.store.compact()
    checkpoint, held = _checkpoint(p, streams)
    p.store.commit(checkpoint, held)
    if p.engine is not None and (not snapshots or p.settled_view is not None):
        restoring.leave_stored_rows(
            p, live=p.settled_view is not None
        )  # (a backlog's report reads them back after its last commit)
    p.indexer.out = Outbox()
    p._fed = {}
    p.bytes_since_commit = 0
    release_freed_memory()


def _checkpoint(p: DevicePipeline, streams: list[dict[str, Any]] | None = None) -> tuple[dict[str, Any], dict[str, Samples]]:
    """The checkpoint of the state now (without its segments; ``streams``: the streams'
    persisted state, if not now) and the samples it holds."""
    state, held = indexer_state(p.indexer)
    fault_state, fault_held = p.faults.state()
    checkpoint = {
        "indexer": state,
        "channels": [list(k) for k in p.channels.keys],
        "style": p.style,
        "tick_ms": p.tick_ms,
        "streams": streams if streams is not None else [s.persisted() for s in p.streams],
        "problem_counts": dict(p.problems.counts),
        "faults": fault_state,
        "detection": {
            "stream_state": {n: {str(c): st for c, st in per.items()} for n, per in p.engine.stream_state.items()},
            "settled_runs": sorted(p.engine.settled_runs),
            "superseded": sorted(p.engine.superseded),
            "judged": p._judged_settings,
            "snapshot_settled": p._snapshot_settled,
        }
        if p.engine
        else {},
    }
    return checkpoint, {"join": held, **fault_held}


def _unchanged(p: DevicePipeline) -> bool:
    """Would a commit write nothing new? Nothing read, found or staged since the one in force
    (nor since the load), no verdict changed, and its checkpoint would say the same."""
    if p.bytes_since_commit or not p.indexer.out.empty() or p.store.has_staged or p.problems.has_new:
        return False
    if any(p._detected.values()) or p._settled_rows or p._settled_tables:
        return False
    if p.engine is not None and p.engine.revision != p._staged_revision:
        return False
    checkpoint, _ = _checkpoint(p)  # held samples change only with what is read
    in_force = p.store.extra
    return bool(in_force) and json.loads(json.dumps(checkpoint)) == json.loads(
        json.dumps({k: in_force.get(k) for k in checkpoint})
    )


def _stage_detection(p: DevicePipeline, snapshots: bool) -> None:
    """Seal detection output: the intervals and fault records found since the last commit,
    what settled runs left, and (``snapshots``) the current anomalies, PM_idx variances and
    saved verdicts if they changed."""
    d = p._detected
    if d["faults"]:
        p.store.stage("faults", rows_to_table("faults", p.device, d["faults"]))
        p.store.stage(
            "fault_records", rows_to_table("fault_records", p.device, [dict(r, t_ms=r.pop("time")) for r in d["fault_records"]])
        )
    stage_fault_samples(p)
    if d["intervals"]:
        p.store.stage("intervals", rows_to_table("intervals", p.device, interval_rows(d["intervals"])))
    p._detected = {k: [] for k in d}
    if p._settled_rows:
        p.store.stage("settled", settled_table(p.device, p._settled_rows))
        p._settled_rows = []
    for name, tables in p._settled_tables.items():
        p.store.stage(name, pa.concat_tables(tables).combine_chunks())
    p._settled_tables = {}
    if snapshots and p.engine is not None and p.engine.revision != p._staged_revision:
        from pmwatch.detect.records import anomaly_rows, variance_rows

        engine = p.engine
        live = sorted(engine.groups)
        _stage_snapshot(p, "anomalies", rows_to_table("anomalies", p.device, anomaly_rows(engine, live)))
        _stage_snapshot(p, "pm_variance", rows_to_table("pm_variance", p.device, variance_rows(engine, groups=live)))
        p.store.stage("judged", judged_table(engine), replace=True)
        p._judged_settings, p._staged_revision = restoring.settings_now(p), engine.revision


def _stage_snapshot(p: DevicePipeline, name: str, live: pa.Table) -> None:
    """Stage a detection snapshot (``anomalies``, ``pm_variance``): the rows settled groups
    left since the last one, appended (they do not change), then the rows of the groups in
    memory as the table's current part. A snapshot that does not say how many settled rows
    it holds (an older store's), or holds more than settled here, is written whole."""
    assert p.engine is not None
    settled = p.engine.settled[_SNAPSHOTS[name]]
    held = p._snapshot_settled[name]
    whole = held is None or held > len(settled)
    start = 0 if held is None or whole else held
    # a live run holds the rows since the last snapshot; a backlog's report reads them all next
    rows = settled.since(start) if p.settled_view is not None else settled.table().slice(start)
    p.store.stage(name, rows.select(SCHEMAS[name].names), replace=whole)
    p.store.stage(name, live, current=True)
    p._snapshot_settled[name] = len(settled)


def stage_fault_samples(p: DevicePipeline) -> None:
    """Seal the fault samples gathered so far as one segment, on the writer thread (a segment
    per fault cost a file, an fsync and a later merge each)."""
    gathered, p._detected["fault_samples"] = p._detected["fault_samples"], []
    if gathered:
        channels = _channels_now(p)
        p.store.stage_soon(
            "fault_samples",
            lambda: pa.concat_tables(
                [samples_table("fault_samples", p.device, channels, samples, fault_id=fault_id) for fault_id, samples in gathered]
            ),
        )


def _retention(p: DevicePipeline, raw_days: int) -> None:
    """Forget raw days more than ``raw_days`` before the newest day of the newest time segment
    (a day ``YYYY-MM-DD+k`` is one of segment ``k``, see :func:`pmwatch.store.tables.raw_days`)."""
    days = sorted(
        (int(segment or 0), day)
        for day, _, segment in (e["name"].split("/", 1)[0][5:].partition("+") for e in p.store.segments("raw"))
    )
    if days:
        newest = datetime.strptime(days[-1][1], "%Y-%m-%d").replace(tzinfo=UTC)
        cutoff = datetime.fromordinal(newest.toordinal() - raw_days + 1).strftime("%Y-%m-%d")
        p.store.drop_raw_before(cutoff)


def files(p: DevicePipeline, follower: Follower) -> list[dict[str, Any]]:
    """Per stream of the device: its file, kind, and how far it is read and committed."""
    out = []
    for s in sorted(p.streams, key=lambda s: (s.kind, p._order(s))):
        out.append(
            {
                "path": s.rel,
                "kind": s.kind,
                "committed_bytes": s.committed,
                "size": s.size if not s.compressed else None,
                "compressed": s.compressed,
                "complete": s.finished,
                "refused": s.refused or None,
                "present": s.attached,
                "pending_bytes": max(0, s.read_pos - s.committed) if not s.refused else 0,
            }
        )
    return out
