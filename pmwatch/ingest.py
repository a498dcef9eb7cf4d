"""Ingest: follow a log directory and keep its PM index and features in the store.

One :class:`DevicePipeline` per device reads its operation and sensing streams in time order,
parses them, feeds the indexer and seals the results into the device's store. Neither stream of a
device may run more than ``max_lead_ms`` of log time ahead of the other, which bounds what the
indexer must hold while it waits for the slower one.
"""

from __future__ import annotations

import json
import re
import sys
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import UTC, datetime
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from pmwatch import __version__
from pmwatch.allocator import release_freed_memory
from pmwatch.channels import Channels
from pmwatch.config import Config
from pmwatch.detect.configure import DetectorSet
from pmwatch.detect.engine import Change, DetectionEngine, Execution
from pmwatch.errors import PmwatchError
from pmwatch.index.faults import FaultCollector
from pmwatch.index.indexer import DeviceIndexer, Outbox
from pmwatch.index.join import PROFILE_BINS, Features, coalesce
from pmwatch.parse.operation import SECTION_IDENTIFIERS, OpEvent, op_event
from pmwatch.parse.process import Started, second_core
from pmwatch.parse.rules import Action, MessageRules
from pmwatch.parse.sensing import Samples
from pmwatch.parse.sensing_reader import Parsed, SensingFile
from pmwatch.parse.workers import InlineReaders, ProcessReaders, ReaderLost, SensingReaders
from pmwatch.parse.xmlstream import HostileDocument, RecordStream
from pmwatch.problems import Problem, ProblemLog, skipped_record
from pmwatch.settled_view import SettledAnomalies
from pmwatch.store import Store
from pmwatch.store.device import DeviceStore
from pmwatch.store.judged import Unreadable, judged_table, read_judged
from pmwatch.store.migrate import migrate
from pmwatch.store.schema import PARAMETER, SCHEMAS, TS, RowLog, rows_to_table, settled_variance_table, table_rows
from pmwatch.store.segments import read_table
from pmwatch.store.settled import read_settled, settled_table
from pmwatch.tail.discover import OPERATION, SENSING
from pmwatch.tail.follower import Follower, Stream
from pmwatch.tail.watch import Rescans, Wakeup
from pmwatch.timebase import parse_datetime_ms, tick_unit_ms, zone

#: Raw samples are handed to the store's writer this many at a time. The batch is held several
#: times over while it is partitioned, built and compressed beside the next one: on a 4-day log
#: (549 MB) the main process peaks at 254 MB with 1 M samples, 229 MB with 500 k (1-day log: 216
#: and 188 MB), for the same CPU time and store size (the writer's segments are compacted later).
RAW_FLUSH_SAMPLES = 500_000
#: raw parts at least this large are sealed as they are; smaller ones in a row are joined first
RAW_CHUNK_SAMPLES = 65_536
#: fault samples are sealed (on the writer thread) once this many wait, not only at the commit:
#: a 128 MB commit of the 16-day log gathered 4-12 MB of them
FAULT_FLUSH_SAMPLES = 250_000
COMMIT_DEFER_S = 1.0  # a due live commit waits up to this long for ended motions to be judged first
_UNSUPPORTED_ENCODING = re.compile(rb"""encoding\s*=\s*["'](utf-?16|utf-?32|ucs-?2|ucs-?4)""", re.IGNORECASE)
JUDGED_FORMAT = 1  # of the ``judged`` table (pmwatch/store/judged.py)
_ROW_TABLES = ("boots", "programs", "program_runs", "motions", "pm_idx", "pmis", "events")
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


@dataclass
class DevicePipeline:
    """Parsing, indexing and storing of one device's logs."""

    device: str
    config: Config
    rules: MessageRules
    store: DeviceStore
    detectors: DetectorSet | None = None
    settle_after_runs: int | None = None  # None: the config's detection.settle_after_runs
    #: keep the verdict changes in ``changes`` for live output, which takes them as it prints
    #: (``--jsonl``); without a reader they would pile up for as long as pmwatch runs
    keep_changes: bool = False
    problems: ProblemLog = field(default_factory=ProblemLog)
    notes: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        settings = self.config.device(self.device)
        self.tz = zone(settings.get("timezone", "UTC"))
        self.style: str | None = None if settings.get("style", "auto") == "auto" else settings["style"]
        self.reorder_ms = int(self.config.get("ingest.reorder_window_ms"))
        self.max_lead_ms = int(self.config.get("ingest.max_lead_ms"))
        self.max_record = int(self.config.get("ingest.max_record_bytes"))
        self.channels = Channels()
        self.indexer = DeviceIndexer(self.device, self.reorder_ms, self.problems, int(float(self.config.get("ingest.max_time_jump_s")) * 1000))
        self.streams: list[Stream] = []
        self._first_ms: dict[tuple[str, int], int] = {}  # (stream, tick_ms) -> its first record's time: streams are ordered often
        self.tick_ms = 10
        self._readers: dict[str, RecordStream] = {}
        self.sensing: SensingReaders = InlineReaders()  # the readers of its sensing files (set by Ingest)
        self.read_bytes = 0  # bytes of the files read, each counted once
        self._counted_to: dict[str, int] = {}  # per stream: the offset read_bytes has counted up to
        self.bytes_since_commit = 0
        self.records = 0
        self.samples_read = 0
        self._raw_pending = 0
        self.need_scan = False  # a stream's file moved since the last scan
        self._sensing_wait_until = 0.0  # while following without a sensing log (start_following)
        self.faults = FaultCollector(int(self.config.get("faults.before_ms")), int(self.config.get("faults.after_ms")))
        self.engine: DetectionEngine | None = None
        if self.detectors is not None:
            settle = self.settle_after_runs if self.settle_after_runs is not None else int(self.config.get("detection.settle_after_runs"))
            self.engine = DetectionEngine(self.device, list(self.detectors.pm), list(self.detectors.stream), self.tick_ms, self.curve,
                                          settle_after=settle, on_settle=self._settled, level_runs=int(self.config.get("drift.window")))
        self._runs_waiting: list[dict[str, Any]] = []  # ended runs whose executions are not all released yet
        self._settled_rows: list[dict[str, Any]] = []  # rows of the settled table not yet staged
        self._settled_tables: dict[str, list[pa.Table]] = {}  # settled anomalies and variances not yet staged
        self._fed: dict[str, int] = {}
        self.changes: list[Change] = []  # verdicts first made or changed, for live output (``keep_changes``)
        self._detected: dict[str, list] = {"intervals": [], "faults": [], "fault_records": [], "fault_samples": []}
        self._staged_revision: int | None = None  # the engine's revision the store's detection snapshots hold
        #: per detection snapshot, how many settled rows the store's holds (None: not known, an older store's)
        self._snapshot_settled: dict[str, int | None] = dict.fromkeys(_SNAPSHOTS, 0)
        self.settled_view: SettledAnomalies | None = None  # a live run's (see :meth:`start_following`)
        self.settled_records: list[dict[str, Any]] = []  # ``--jsonl``: the anomaly records of groups settled since taken
        self._judged_settings: dict[str, Any] | None = None  # what the store's ``judged`` table was made with

    # --- state -------------------------------------------------------------------------------------
    def load(self) -> list[dict[str, Any]]:
        """Restore from the store; return the persisted streams for the follower."""
        checkpoint, held, notes = self.store.load()
        self.notes.extend(notes)
        if checkpoint is None:
            return []
        self.notes.extend(migrate(self.store, checkpoint.get("store_schema", 1)))
        self.channels = Channels([tuple(k) for k in checkpoint["channels"]])
        self.indexer.restore(checkpoint["indexer"], held.get("join", Samples.empty()))
        self.faults.restore(checkpoint.get("faults", {}), held)
        if self.style is None:
            self.style = checkpoint.get("style")
        self.tick_ms = checkpoint.get("tick_ms", 10)
        self.problems.counts.update(checkpoint.get("problem_counts", {}))
        if self.engine is not None:
            self._load_engine(checkpoint.get("detection", {}))
        return checkpoint.get("streams", [])

    def _load_engine(self, state: dict[str, Any]) -> None:
        """Give the engine what the store holds: what settled runs left, and the executions of
        the runs that have not settled (judged afresh) and of the history references."""
        engine = self.engine
        assert engine is not None
        engine.tick_ms = self.tick_ms
        engine.set_channels(self.channels.keys)
        read = lambda name: self.store.read(name, SCHEMAS[name]).to_pylist()  # noqa: E731
        engine.add_identities(read("programs"), read("motions"), read("pm_idx"))
        events = self.store.read("events", SCHEMAS["events"])
        engine.add_events(table_rows(events.filter(pc.greater_equal(events["level"], 2))))
        settled = set(state.get("settled_runs", [])) if engine.settle_after else set()
        pmis = self.store.read("pmis", SCHEMAS["pmis"])
        history = pmis.schema.empty_table()
        if settled:
            self._restore_settled(settled)
            old = pc.is_in(pmis["program_idx"], value_set=pa.array(sorted(settled), pa.int32()))
            engine.superseded = set(state.get("superseded", []))
            kept = pc.invert(pc.is_in(pmis["program_id"], value_set=pa.array(sorted(engine.superseded), pa.int32())))
            history = _history_tail(pmis.filter(pc.and_(old, kept)), engine.history_window)
            pmis = pmis.filter(pc.invert(old))
        executions = [Execution(row) for row in table_rows(pa.concat_tables([history, pmis]))]
        engine.features_source = self._fill_features  # read when first needed: verdicts saved at the last commit may do
        engine.add_history(executions[: history.num_rows], filled=False)
        engine.add_executions(executions[history.num_rows :], filled=False)
        runs = read("program_runs")
        engine.add_runs([r for r in runs if r["program_idx"] in settled])
        self._runs_waiting = [_ms_row(r) for r in runs if r["program_idx"] not in settled]  # given on as their executions are released
        self._release_runs(self.indexer.join.released_upto if self.indexer.expects_sensing else self.indexer.last_ms)
        engine.intervals = RowLog("intervals", self.device, first=self._stored_intervals)  # 280 k rows on the paper-scale store
        for name, per_channel in state.get("stream_state", {}).items():
            if name in engine.stream_state:
                engine.stream_state[name] = {int(c): st for c, st in per_channel.items()}
        known = state.get("snapshot_settled", {})
        self._snapshot_settled = {name: known.get(name, None if self.store.segments(name) else 0) for name in _SNAPSHOTS}
        self._take_judged(state.get("judged"))

    def _take_judged(self, settings: dict[str, Any] | None) -> None:
        """Take over the verdicts the last commit saved (the ``judged`` table), if they were made
        by the same detectors with the same settings; groups they do not cover are judged as usual."""
        engine = self.engine
        assert engine is not None
        self._judged_settings = settings
        if settings != self._settings_now():
            return
        try:
            summaries, judged = read_judged(self.store.read("judged", SCHEMAS["judged"], verify=True))
        except (Unreadable, OSError, ValueError) as exc:
            self.notes.append(f"the verdicts saved at the last commit cannot be used ({exc}); the PM_idx in memory are judged again")
            return
        self.changes.extend(engine.take_judged(summaries, judged, report=self.keep_changes))
        self._staged_revision = engine.revision  # the store's snapshots hold these verdicts

    def _settings_now(self) -> dict[str, Any]:
        """What verdicts depend on besides the data: the detectors and their parameters, the
        channels, the history and profile windows and settling (as JSON reads them back)."""
        engine = self.engine
        assert engine is not None
        return json.loads(json.dumps({
            "format": JUDGED_FORMAT, "pmwatch": __version__, "detectors": [[d.name, d.version, repr(d)] for d in engine.detectors],
            "channels": engine.channels, "history_window": engine.history_window, "profile_window": engine.profile_window,
            "settle_after": engine.settle_after,
        }))

    def _stored_intervals(self) -> pa.Table:
        """The stored intervals of the stream detectors that run."""
        return self._of_stream_detectors(self.store.read("intervals", SCHEMAS["intervals"]))

    def _of_stream_detectors(self, intervals: pa.Table) -> pa.Table:
        assert self.engine is not None
        return intervals.filter(pc.is_in(intervals["detector"], value_set=pa.array(sorted(self.engine.stream_state), pa.string())))

    def _stored_settled(self, kind: str) -> pa.Table:
        """What the settled runs left of ``kind`` (``anomalies``, ``variance``) in the store, in
        the columns the engine keeps."""
        name, schema = _SETTLED_KINDS[kind]
        return self._of_settled_runs(self.store.read(name, SCHEMAS[name], columns=SCHEMAS[schema].names))  # a variance row's text: read by a report

    def _of_settled_runs(self, table: pa.Table) -> pa.Table:
        assert self.engine is not None
        ours = pc.is_in(table["program_idx"], value_set=pa.array(sorted(self.engine.settled_runs), pa.int32()))
        return table if pc.all(ours).as_py() is not False else table.filter(ours)  # (all, but for a crash)

    def _leave_stored_rows(self, live: bool) -> None:
        """Let the rows the store now holds for reports go from memory until a report asks for
        them: what settled runs left, and the intervals (``live``: but the newest, which the live
        views show)."""
        assert self.engine is not None
        self.engine.settled["anomalies"].leave(partial(self._stored_settled, "anomalies"))
        self.engine.settled["variance"].leave(partial(self._stored_settled, "variance"), keep=LIVE_VARIANCE_ROWS if live else 0)
        self.engine.intervals.leave(self._stored_intervals, keep=LIVE_INTERVALS if live else 0)

    def start_following(self) -> None:
        """From now on the logs are followed (the UI, ``--jsonl``): keep in memory only what the
        live views show of the rows settled groups left. A restart's rows, which only the store
        holds, are read one segment at a time, never all at once: a store of months holds
        millions of them. (The view counts each segment's executions as new: an execution's rows
        settle together, a commit stages them in one segment, and a merge never splits one.)

        A device without a sensing log holds its ended executions ``ingest.sensing_wait_s`` for
        one to appear (:meth:`end_sensing_wait`)."""
        if not self.indexer.has_sensing:
            self.indexer.hold_for_sensing = True
            self._sensing_wait_until = time.monotonic() + float(self.config.get("ingest.sensing_wait_s"))
        engine = self.engine
        if engine is None or self.settled_view is not None:
            return
        view = self.settled_view = SettledAnomalies(LIVE_ANOMALIES)
        anomalies, variance = engine.settled["anomalies"], engine.settled["variance"]
        if anomalies.unread:
            engine.settled["anomalies"] = self._newest_stored("settled_anomalies", "settled_anomalies", self._of_settled_runs, 0,
                                                              partial(self._stored_settled, "anomalies"), view.add)
        else:
            view.add(anomalies.table())
        if variance.unread:
            engine.settled["variance"] = self._newest_stored("settled_variance", "pm_variance", self._of_settled_runs, LIVE_VARIANCE_ROWS,
                                                             partial(self._stored_settled, "variance"))
        if engine.intervals.unread:
            engine.intervals = self._newest_stored("intervals", "intervals", self._of_stream_detectors, LIVE_INTERVALS, self._stored_intervals)
        self._leave_stored_rows(live=True)

    def _newest_stored(self, name: str, schema: str, ours: Callable[[pa.Table], pa.Table], keep: int, stored: Callable[[], pa.Table],
                       each: Callable[[pa.Table], None] | None = None) -> RowLog:
        """A :class:`RowLog` of schema ``schema`` of the rows of table ``name`` that ``ours``
        keeps, read one segment at a time (``each`` sees every one, in order): it holds the
        newest ``keep`` of them, and ``stored`` reads the rest when they are next needed."""
        count, held, newest = 0, 0, deque[pa.Table]()
        columns = SCHEMAS[schema].names
        for entry in self.store.segments(name):
            part = ours(self.store.read(name, SCHEMAS[name], where=lambda e, at=entry["name"]: e["name"] == at, columns=columns))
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
        return RowLog(schema, self.device, tail.take(pa.array(np.arange(kept))) if tail is not None else None, first=stored, first_rows=count - kept)

    def _fill_features(self, executions: list[Execution]) -> None:
        """Give executions restored from the ``pmis`` table their features (the engine's
        ``features_source``)."""
        fill_features(executions, self._features_of(np.array([e.row["pmi_idx"] for e in executions], np.int64)), self.channels)

    def _features_of(self, pmi_idx: np.ndarray) -> pa.Table:
        """The features of these executions, read from the segments whose PMI range holds one."""
        wanted = np.unique(pmi_idx.astype(np.int64))

        def holds(entry: dict[str, Any]) -> bool:
            if "min_pmi" not in entry:
                return True
            at = np.searchsorted(wanted, entry["min_pmi"])
            return bool(at < len(wanted) and wanted[at] <= entry["max_pmi"])

        features = self.store.read("features", SCHEMAS["features"], holds)
        return features.filter(pc.is_in(features["pmi_idx"], value_set=pa.array(wanted, pa.int32())))

    def _restore_settled(self, runs: set[int]) -> None:
        """Give the engine what the settled ``runs`` left (the newest measure and level of each)."""
        engine = self.engine
        assert engine is not None
        engine.settled_runs = set(runs)
        keep = pa.array(sorted(runs), pa.int32())
        for kind, (_, schema) in _SETTLED_KINDS.items():
            engine.settled[kind] = RowLog(schema, self.device, first=partial(self._stored_settled, kind))  # read when first needed
        table = self.store.read("settled", SCHEMAS["settled"])
        measures, engine.levels = read_settled(table.filter(pc.is_in(table["program_idx"], value_set=keep)), engine.level_runs)
        for name, rows in measures.items():
            engine.add_settled_rows(name, rows)

    def add_stream(self, s: Stream) -> None:
        if s not in self.streams:
            self.streams.append(s)
            if s.kind == SENSING and not self.indexer.has_sensing:
                unjoined = self.indexer.counts()["pmi_idx"] - len(self.indexer.awaiting) - (self.indexer.motion is not None)
                if unjoined:  # a device's first sensing log, after executions that did not wait for it
                    self.problems.add(Problem("sensing_after_operation", s.rel, 0,
                                              f"the device's first sensing log appeared after {unjoined} executions were indexed "
                                              "without samples; their samples are kept in the raw table, those executions stay "
                                              "judged by their duration only"))
                self.indexer.has_sensing = True
                self.indexer.hold_for_sensing = False
            if s.kind == SENSING and s.tick_unit:
                try:
                    self.tick_ms = tick_unit_ms(s.tick_unit)
                except ValueError:
                    pass

    def _order(self, s: Stream) -> tuple:
        key = (s.key, self.tick_ms)
        t = self._first_ms.get(key)
        if t is None:
            t = self._first_ms[key] = self._first_time(s)
        return (t, s.rel)

    def _first_time(self, s: Stream) -> int:
        """The time (ms) of the stream's first record, or 0 when it cannot be read."""
        try:
            if s.kind == OPERATION:
                return parse_datetime_ms(s.first_stamp, self.tz) if s.first_stamp else 0
            return int(s.first_stamp) * self._tick_of(s)
        except ValueError:
            return 0

    def _tick_of(self, s: Stream) -> int:
        try:
            return tick_unit_ms(s.tick_unit)
        except ValueError:
            return self.tick_ms

    def ordered(self, kind: str) -> list[Stream]:
        return sorted((s for s in self.streams if s.kind == kind), key=self._order)

    # --- reading --------------------------------------------------------------------------------------
    def pump(self, follower: Follower, chunk: int, budget: int) -> int:
        """Read and index up to ``budget`` bytes of what the files hold now (bytes written
        meanwhile wait for the next call), keeping the two kinds of stream in step; then hand
        what the indexer released on, once for all of it.

        Returns the bytes read."""
        read = 0
        now: dict[str, int] = {}  # per stream: its size when first looked at in this call
        while read < budget:
            op, sense = self._next(follower, OPERATION, now), self._next(follower, SENSING, now)
            got = 0
            op_time, sense_time = self.indexer.last_ms, self.indexer.join.sense_wm
            if op and (not sense or op_time <= sense_time + self.max_lead_ms):
                got += self._read(follower, op, min(chunk, 1 << 20))
            if sense and (not op or sense_time <= op_time + self.max_lead_ms):
                got += self._read(follower, sense, chunk)
            if not got:
                break
            read += got
            if got >= chunk and read < budget:
                # before the next chunk's arrays are made: what this one's freed is not resident
                # beside them (16-day log, six interleaved runs: peak 201 -> 193 MB); after the
                # last, the hand-on below frees more, and is followed by a release of its own
                release_freed_memory()
        if read:
            self._read_ahead(follower, chunk, now)
            self._hand_on()
            if self._raw_pending > RAW_FLUSH_SAMPLES:
                self._stage_raw()
            if read >= chunk:
                # a backlog: what reading and handing on freed lies in fragments between
                # long-lived blocks, resident until returned (paper scale: peak 320 -> 298 MB)
                release_freed_memory()
        return read

    def _next(self, follower: Follower, kind: str, now: dict[str, int]) -> Stream | None:
        """The oldest stream of ``kind`` with bytes to read below its size in ``now`` (noted
        the first time it is looked at; archives have no such bound). A newer one is never read
        while an older one's state is unknown (renamed since the last scan): that waits for a
        rescan. A sensing stream with chunks in flight comes first: at most one has any at a time."""
        streams = self.ordered(kind)
        if kind == SENSING:
            busy = next((s for s in streams if self.sensing.pending(s.key)), None)
            if busy is not None:
                return busy
        for s in streams:
            unread = follower.has_unread(s)
            if unread is None:
                self.need_scan = True
                return None
            if unread:
                return s if s.compressed or s.read_pos < now.setdefault(s.key, s.size) else None
        return None

    def _read(self, follower: Follower, s: Stream, chunk: int) -> int:
        """Read the next chunk of ``s`` and index what it completes; returns the bytes used."""
        return self._read_operation(follower, s, chunk) if s.kind == OPERATION else self._read_sensing(follower, s, chunk)

    def _read_operation(self, follower: Follower, s: Stream, chunk: int) -> int:
        reader = self._readers.get(s.key)
        if reader is None or s.moved:
            if reader is not None:
                reader.close()
            s.moved = False
            header = s.header if s.committed > 0 else None
            reader = RecordStream(s.rel, ("DataFrame",), header=header, offset=s.committed, max_record_bytes=self.max_record, damaged=s.damaged)
            self._readers[s.key] = reader
            s.rewind()
        data = follower.read(s, chunk)
        if not data:
            return 0
        self._count_read(s, s.read_pos, len(data))
        if self._refused_encoding(s):
            return len(data)
        try:
            records, skipped = reader.feed(data)
        except HostileDocument as exc:
            self._refuse(s, str(exc))
            return len(data)
        for k in skipped:
            self.problems.add(skipped_record(s.rel, k.start, k.end, k.reason))
        self.records += len(records)
        self._operation(s, records)
        s.committed, s.damaged, s.finished = reader.committed, reader.broken, reader.finished
        if reader.finished and s is self.ordered(OPERATION)[-1]:  # the newest log ended: no next record will come
            for applied, row in self.indexer.release_held():
                self._fault_op(applied, row)
        if reader.finished:
            # a complete document: its parser (about 0.75 MB) goes; should the file grow after
            # all, a new reader takes it up from the committed offset, as after a restart
            self._readers.pop(s.key).close()
        self.indexer.advance(sensing_ended=self.sensing_ended())
        return len(data)

    def _read_sensing(self, follower: Follower, s: Stream, chunk: int) -> int:
        """Hand the sensing reader of ``s`` up to its depth of chunks, then use the oldest result.
        A stream that moved has what is in flight used first, then is read again from its
        committed offset by a new reader."""
        readers = self.sensing
        if not readers.pending(s.key):
            if s.moved or not readers.is_open(s.key):
                s.moved = False
                header = s.header if s.committed > 0 else None
                start = SensingFile(s.rel, self.device, header, s.committed, s.damaged, self._tick_of(s), self.max_record, tuple(self.channels.keys),
                                    self.reorder_ms)
                readers.open(s.key, self.device, start)
                s.rewind()
            if self._refused_encoding(s):
                data = follower.read(s, chunk)
                self._count_read(s, s.read_pos, len(data))
                return len(data)
        self._hand_over(follower, s, chunk)
        if not readers.pending(s.key):
            return 0
        return self._take(s)

    def _hand_over(self, follower: Follower, s: Stream, chunk: int) -> None:
        """Hand the open reader of ``s`` chunks until it has its depth of them: of a plain file,
        where to read them (the reading process reads them itself); of an archive, its bytes."""
        readers = self.sensing
        while not s.moved and readers.pending(s.key) < readers.depth:
            if s.compressed:
                data = follower.read(s, chunk)
                if not data:
                    break
                readers.submit(s.key, data)
            else:
                lent = follower.lend(s, chunk)
                if lent is None:
                    break
                readers.lend(s.key, *lent)

    def _take(self, s: Stream) -> int:
        """Use the oldest chunk in flight of ``s``; returns its bytes. If its file no longer held
        the stream when it was read (a copy-truncate), it is dropped with the chunks after it, and
        the stream is read again from its committed offset by a new reader (from the copy, once
        a scan has found it: the next look at the file lets it go)."""
        parsed = self.sensing.take(s.key)
        if parsed is not None:
            return self._use_sensing(s, parsed)
        while self.sensing.pending(s.key):
            self.sensing.take(s.key)
        s.rewind()
        s.moved = True
        return 0

    def _read_ahead(self, follower: Follower, chunk: int, now: dict[str, int]) -> None:
        """Before work that reads nothing (handing on, a commit): give the reading process the
        next chunks of the sensing stream it reads, to read meanwhile. In a commit, only once the
        checkpoint's view of the streams has been taken: nothing read ahead is used before."""
        if not self.sensing.concurrent:
            return  # a chunk handed over here would be read at once
        s = self._next(follower, SENSING, now)
        if s is not None and self.sensing.is_open(s.key) and not s.refused:
            self._hand_over(follower, s, chunk)

    def _use_sensing(self, s: Stream, parsed: Parsed) -> int:
        """Index what a chunk of ``s`` gave; returns its bytes."""
        self._count_read(s, parsed.end, parsed.size)
        if s.refused:
            return parsed.size  # chunks read before the file was refused
        if parsed.refused:
            self._refuse(s, parsed.refused)
            return parsed.size
        for key in parsed.new_channels:
            self.channels.id(*key)
        for p in parsed.problems:
            self.problems.add(p)
        self.records += parsed.records
        self.samples_read += len(parsed.samples)
        late = parsed.late + self.indexer.add_samples(parsed.samples)
        if late:
            self.problems.add(Problem("late_sample", s.rel, max(parsed.last_start, 0),
                                      f"{late} values arrived more than {self.reorder_ms} ms out of order and were dropped"), late)
        s.committed, s.damaged, s.finished = parsed.committed, parsed.broken, parsed.finished
        if s.finished and not self.sensing.pending(s.key):
            # a complete document: its reader (parser, templates, buffers) goes, as an
            # operation file's does; the reading process kept every day's until it ended
            self.sensing.release(s.key)
        self.indexer.advance(sensing_ended=self.sensing_ended())
        return parsed.size

    def drain(self) -> None:
        """Use every sensing chunk still in flight (before a commit, or before readers change)."""
        for s in self.streams:
            while self.sensing.pending(s.key):
                self._take(s)

    def _count_read(self, s: Stream, end: int, size: int) -> None:
        """Count a chunk of ``size`` bytes of ``s`` that ends at offset ``end``. A new reader of a
        stream (the reading process taking over, or a move) reads again from the committed offset
        what the old one had read past it: ``read_bytes`` counts those bytes once."""
        counted = self._counted_to.get(s.key, 0)
        self._counted_to[s.key] = max(counted, end)
        self.read_bytes += min(size, max(0, end - counted))
        self.bytes_since_commit += size

    def _refused_encoding(self, s: Stream) -> bool:
        """Refuse a file (before its first record) that is not in an ASCII-compatible encoding."""
        if s.committed == 0 and not s.refused and _UNSUPPORTED_ENCODING.search(s.header):
            self._refuse(s, "the file is not in an ASCII-compatible encoding (UTF-8 expected)")
        return bool(s.refused)

    def _new(self, name: str) -> list:
        """Rows of the indexer's outbox not yet handed to detection."""
        rows = getattr(self.indexer.out, name)
        start = self._fed.get(name, 0)
        self._fed[name] = len(rows)
        return rows[start:]

    def _hand_on(self) -> None:
        """Give what the indexer finished to the fault collector and the detection engine (the
        samples released since the last call in the parts they were read in, small ones joined:
        both take them in any chunks)."""
        released = coalesce(self._new("raw"))
        for part in released:
            self._raw_pending += len(part)
            self.faults.samples(part, self.indexer.last_ms)
        sense_upto = self.indexer.join.released_upto if self.indexer.expects_sensing else self.indexer.last_ms
        for row, records, samples in self.faults.complete(self.indexer.last_ms, sense_upto):
            self._detected["faults"].append(row)
            self._detected["fault_records"].extend(dict(r, fault_id=row["fault_id"]) for r in records)
            if len(samples):
                self._detected["fault_samples"].append((row["fault_id"], samples))
        if sum(len(samples) for _, samples in self._detected["fault_samples"]) > FAULT_FLUSH_SAMPLES:
            self._stage_fault_samples()
        engine = self.engine
        if engine is None:
            for name in ("programs", "motions", "pm_idx", "events", "pmis", "features", "program_runs"):
                self._new(name)
            return
        engine.tick_ms = self.tick_ms
        engine.set_channels(self.channels.keys)
        engine.add_identities(self._new("programs"), self._new("motions"), self._new("pm_idx"))
        engine.add_events(self._new("events"))
        pmis, feats = self._new("pmis"), self._new("features")
        engine.add_executions([execution(row, f) for row, (_, f) in zip(pmis, feats)])
        # a run ends (for the engine) once every execution of it is released: what settles when
        # then depends on the logs only, not on how far the sensing had been read
        self._runs_waiting.extend(self._new("program_runs"))
        self._release_runs(sense_upto)
        for part in released:
            self._detected["intervals"].extend(engine.add_samples(part.t, part.ch, part.val))
        if engine.settle_due:
            # runs settle as soon as they are due, while the reading goes on (not all at the next
            # commit or at the end of a --once run), and leave memory; the rest is judged by the
            # next judge() (a live round, or the end of a --once run)
            self._keep(engine.run(settle_only=True))

    def _release_runs(self, sense_upto: int) -> None:
        """Give the engine, in order, the ended runs whose executions are all released."""
        assert self.engine is not None
        ready = 0
        while ready < len(self._runs_waiting) and (not self.indexer.expects_sensing or self._runs_waiting[ready]["end_ms"] <= sense_upto):
            ready += 1
        self.engine.add_runs(self._runs_waiting[:ready])
        del self._runs_waiting[:ready]

    def judge(self) -> list[Change]:
        """Run detection over what changed; return (and keep for live output) verdict changes."""
        if self.engine is None:
            return []
        changes = self.engine.run()
        self._keep(changes)
        return changes

    def _keep(self, changes: list[Change]) -> None:
        if self.keep_changes:
            self.changes.extend(changes)

    def _settled(self, groups: list[int]) -> None:
        """Keep what settling groups leave for reports and for the next start (see the engine)."""
        from pmwatch.traceback import settled_anomaly_table, variance_rows

        engine = self.engine
        assert engine is not None
        left = {"anomalies": settled_anomaly_table(engine, groups), "variance": settled_variance_table(self.device, variance_rows(engine, groups=groups))}
        if self.settled_view is not None:
            self.settled_view.add(left["anomalies"])
        if self.keep_changes:  # their records, for the changes their last judging made: the rows leave memory at the next commit
            from pmwatch.traceback import anomaly_records

            before, after = int(self.config.get("faults.before_ms")), int(self.config.get("faults.after_ms"))
            self.settled_records.extend(anomaly_records(engine, before, after, groups=set(groups)))
        for kind, table in left.items():
            engine.settled[kind].add_table(table.drop_columns(["json"]) if kind == "variance" else table)  # the texts stay in the store
            self._settled_tables.setdefault(f"settled_{kind}", []).append(table)
        for g in groups:
            row = engine.pm_rows[g]
            base = {"pm_idx": g, "pm_id": row["pm_id"], "program_idx": row["program_idx"], "time_ms": 0, "width": 0, "values": []}
            for name, measures in engine.measures.items():
                m = np.asarray(measures[g], dtype=np.float64)
                self._settled_rows.append(dict(base, kind=f"measure:{name}", width=m.shape[-1] if m.ndim == 2 else -1, values=m.ravel().tolist()))
        for pm_id in {engine.pm_rows[g]["pm_id"] for g in groups}:
            run, t_ms, level = engine.levels.get(pm_id, [(None, 0, None)])[-1]
            if run == engine.pm_rows[groups[0]]["program_idx"]:
                self._settled_rows.append({"pm_idx": -1, "pm_id": pm_id, "program_idx": run, "time_ms": t_ms, "width": -1,
                                           "values": level.tolist(), "kind": "level"})

    def curve(self, start_ms: int, end_ms: int, channel: int, joint: int) -> tuple[np.ndarray, np.ndarray]:
        """Raw samples of one channel in [start_ms, end_ms), from the store and from memory."""
        joint, parameter = self.channels.keys[channel]
        ts, vs = [], []
        for path in self.store.raw_segments_between(start_ms, end_ms):
            t = read_table(path)
            times = t["time"].cast(pa.int64()).to_numpy()
            sel = (times >= start_ms) & (times < end_ms) & (t["joint"].to_numpy() == joint) & (t["parameter"].cast(pa.string()).to_numpy(zero_copy_only=False) == parameter)
            ts.append(times[sel])
            vs.append(t["value"].to_numpy()[sel])
        for part in self.indexer.out.raw:
            sel = (part.t >= start_ms) & (part.t < end_ms) & (part.ch == channel)
            ts.append(part.t[sel])
            vs.append(part.val[sel])
        if not ts:
            return np.empty(0, np.int64), np.empty(0)
        t_all, v_all = np.concatenate(ts), np.concatenate(vs)
        order = np.argsort(t_all, kind="stable")
        return t_all[order], v_all[order]

    def _refuse(self, s: Stream, reason: str) -> None:
        s.refused = reason
        s.close()
        self.problems.add(Problem("refused_file", s.rel, 0, f"refused: {reason}"))

    def end_sensing_wait(self, now: float) -> bool:
        """Once the wait for a sensing log (:meth:`start_following`) is over and none came, index
        the held executions without samples. True if it ended now."""
        if not self.indexer.hold_for_sensing or now < self._sensing_wait_until:
            return False
        self.indexer.hold_for_sensing = False
        self.indexer.advance()
        self._hand_on()
        self.bytes_since_commit = max(self.bytes_since_commit, 1)  # what it indexed is due for a commit
        return True

    def sensing_ended(self) -> bool:
        """Has the device's sensing log ended for now? True when its newest file is a complete
        document (rotated files often keep an open root; they do not grow any more)."""
        sens = [s for s in self.ordered(SENSING) if not s.refused]
        return bool(sens) and sens[-1].finished

    def _operation(self, s: Stream, records: list) -> None:
        for rec in records:
            event = op_event(rec, s.rel, self.tz, self.tick_ms)
            if isinstance(event, Problem):
                self.problems.add(event)
                continue
            if event.doubt is not None:
                self.problems.add(event.doubt)
            if event.identifier not in SECTION_IDENTIFIERS:
                self._apply(event, None)
                continue
            if self.style is None:
                self.style = self.rules.detect(event.identifier, event.message)
            action = self.rules.classify(self.style, event.identifier, event.message) if self.style else None
            if action is None:
                self.problems.add(Problem("unrecognized_message", s.rel, event.offset,
                                          f"{event.identifier} message {event.message[:80]!r} matches no rule of style {self.style or '(none recognised yet)'}"))
                continue
            self._apply(event, action)

    def _apply(self, event: OpEvent, action: Action | None) -> None:
        """Index an operation record (the indexer may hold one that jumps far ahead in time) and
        hand each record it applies to the fault collector."""
        for applied, row in self.indexer.take(event, action):
            self._fault_op(applied, row)

    def _fault_op(self, event: OpEvent, row: dict | None) -> None:
        self.faults.op(event, row["event_idx"] if row else None, row["pmi_idx"] if row else None)

    # --- committing --------------------------------------------------------------------------------------
    def _channels_now(self) -> Channels:
        """The device's channels as they are now, for a table built on the writer thread (the main
        thread may add more meanwhile)."""
        return Channels(list(self.channels.keys))

    def _stage_raw(self) -> None:
        out = self.indexer.out
        if not out.raw:
            return
        days = raw_days(out.raw)
        out.raw = []
        self._fed["raw"] = 0
        self._raw_pending = 0
        channels = self._channels_now()
        for day, parts in days:
            self.store.stage_soon("raw", partial(raw_table, self.device, channels, parts), f"date={day}",
                                  min_ms=int(parts[0].t[0]), max_ms=int(parts[-1].t[-1]))

    def commit(self, follower: Follower, raw_days: int, snapshots: bool = True, read_ahead: int = 0) -> None:
        """Seal everything indexed since the last commit, then the checkpoint (nothing, when the
        checkpoint in force already says all of it: a restart that found nothing new).

        Without ``snapshots`` the detection snapshots (current anomalies, PM_idx variances,
        saved verdicts) wait for a later commit: the commits inside a ``--once`` backlog, whose
        verdicts nobody reads before its last one, and which a restart judges again where they
        differ from the saved ones. ``read_ahead``: the chunk size of a backlog's reading, whose
        next chunks the reading process reads during the commit."""
        out = self.indexer.out
        self.drain()
        self._hand_on()
        if self._unchanged():
            return
        for s in self.streams:
            follower.seal(s)
        streams = [s.persisted() for s in self.streams]  # as used: what is read ahead is not
        if read_ahead:
            self._read_ahead(follower, read_ahead, {})
        self._stage_raw()
        self._stage_detection(snapshots)
        for name in _ROW_TABLES:
            rows = getattr(out, name)
            if rows:
                self.store.stage(name, rows_to_table(name, self.device, rows))
        if out.features:
            self.store.stage("features", features_table(self.device, self.channels, out.features),
                             min_pmi=min(pmi for pmi, _ in out.features), max_pmi=max(pmi for pmi, _ in out.features))
        new_problems = self.problems.take_new()
        if new_problems:
            rows = [{"kind": p.kind, "file": p.file, "offset": p.offset, "message": p.message} for p in new_problems]
            self.store.stage("problems", rows_to_table("problems", self.device, rows))
        if raw_days > 0:
            self._retention(raw_days)
        self.store.compact()
        checkpoint, held = self._checkpoint(streams)
        self.store.commit(checkpoint, held)
        if self.engine is not None and (not snapshots or self.settled_view is not None):
            self._leave_stored_rows(live=self.settled_view is not None)  # (a backlog's report reads them back after its last commit)
        self.indexer.out = Outbox()
        self._fed = {}
        self.bytes_since_commit = 0
        release_freed_memory()

    def _checkpoint(self, streams: list[dict[str, Any]] | None = None) -> tuple[dict[str, Any], dict[str, Samples]]:
        """The checkpoint of the state now (without its segments; ``streams``: the streams'
        persisted state, if not now) and the samples it holds."""
        state, held = self.indexer.state()
        fault_state, fault_held = self.faults.state()
        checkpoint = {
            "indexer": state,
            "channels": [list(k) for k in self.channels.keys],
            "style": self.style,
            "tick_ms": self.tick_ms,
            "streams": streams if streams is not None else [s.persisted() for s in self.streams],
            "problem_counts": dict(self.problems.counts),
            "faults": fault_state,
            "detection": {"stream_state": {n: {str(c): st for c, st in per.items()} for n, per in self.engine.stream_state.items()},
                          "settled_runs": sorted(self.engine.settled_runs), "superseded": sorted(self.engine.superseded),
                          "judged": self._judged_settings, "snapshot_settled": self._snapshot_settled} if self.engine else {},
        }
        return checkpoint, {"join": held, **fault_held}

    def _unchanged(self) -> bool:
        """Would a commit write nothing new? Nothing read, found or staged since the one in force
        (nor since the load), no verdict changed, and its checkpoint would say the same."""
        if self.bytes_since_commit or not self.indexer.out.empty() or self.store.has_staged or self.problems.has_new:
            return False
        if any(self._detected.values()) or self._settled_rows or self._settled_tables:
            return False
        if self.engine is not None and self.engine.revision != self._staged_revision:
            return False
        checkpoint, _ = self._checkpoint()  # held samples change only with what is read
        in_force = self.store.extra
        return bool(in_force) and json.loads(json.dumps(checkpoint)) == json.loads(json.dumps({k: in_force.get(k) for k in checkpoint}))

    def _stage_detection(self, snapshots: bool) -> None:
        """Seal detection output: the intervals and fault records found since the last commit,
        what settled runs left, and (``snapshots``) the current anomalies, PM_idx variances and
        saved verdicts if they changed."""
        d = self._detected
        if d["faults"]:
            self.store.stage("faults", rows_to_table("faults", self.device, d["faults"]))
            self.store.stage("fault_records", rows_to_table("fault_records", self.device, [dict(r, t_ms=r.pop("time")) for r in d["fault_records"]]))
        self._stage_fault_samples()
        if d["intervals"]:
            rows = [{"detector": name, "joint": i.joint, "parameter": i.parameter, "start_ms": i.start_ms, "end_ms": i.end_ms, "score": i.score} for name, i in d["intervals"]]
            self.store.stage("intervals", rows_to_table("intervals", self.device, rows))
        self._detected = {k: [] for k in d}
        if self._settled_rows:
            self.store.stage("settled", settled_table(self.device, self._settled_rows))
            self._settled_rows = []
        for name, tables in self._settled_tables.items():
            self.store.stage(name, pa.concat_tables(tables).combine_chunks())
        self._settled_tables = {}
        if snapshots and self.engine is not None and self.engine.revision != self._staged_revision:
            from pmwatch.traceback import anomaly_rows, variance_rows

            engine = self.engine
            live = sorted(engine.groups)
            self._stage_snapshot("anomalies", rows_to_table("anomalies", self.device, anomaly_rows(engine, live)))
            self._stage_snapshot("pm_variance", rows_to_table("pm_variance", self.device, variance_rows(engine, groups=live)))
            self.store.stage("judged", judged_table(engine), replace=True)
            self._judged_settings, self._staged_revision = self._settings_now(), engine.revision

    def _stage_snapshot(self, name: str, live: pa.Table) -> None:
        """Stage a detection snapshot (``anomalies``, ``pm_variance``): the rows settled groups
        left since the last one, appended (they do not change), then the rows of the groups in
        memory as the table's current part. A snapshot that does not say how many settled rows
        it holds (an older store's), or holds more than settled here, is written whole."""
        assert self.engine is not None
        settled = self.engine.settled[_SNAPSHOTS[name]]
        held = self._snapshot_settled[name]
        whole = held is None or held > len(settled)
        start = 0 if whole else held
        # a live run holds the rows since the last snapshot; a backlog's report reads them all next
        rows = settled.since(start) if self.settled_view is not None else settled.table().slice(start)
        self.store.stage(name, rows.select(SCHEMAS[name].names), replace=whole)
        self.store.stage(name, live, current=True)
        self._snapshot_settled[name] = len(settled)

    def _stage_fault_samples(self) -> None:
        """Seal the fault samples gathered so far as one segment, on the writer thread (a segment
        per fault cost a file, an fsync and a later merge each)."""
        gathered, self._detected["fault_samples"] = self._detected["fault_samples"], []
        if gathered:
            channels = self._channels_now()
            self.store.stage_soon("fault_samples", lambda: pa.concat_tables(
                [samples_table("fault_samples", self.device, channels, samples, fault_id=fault_id) for fault_id, samples in gathered]))

    def _retention(self, raw_days: int) -> None:
        days = sorted({e["name"].split("/", 1)[0][5:] for e in self.store.segments("raw")})
        if days:
            newest = datetime.strptime(days[-1], "%Y-%m-%d").replace(tzinfo=UTC)
            cutoff = datetime.fromordinal(newest.toordinal() - raw_days + 1).strftime("%Y-%m-%d")
            self.store.drop_raw_before(cutoff)

    def files(self, follower: Follower) -> list[dict[str, Any]]:
        out = []
        for s in sorted(self.streams, key=lambda s: (s.kind, self._order(s))):
            out.append({
                "path": s.rel, "kind": s.kind, "committed_bytes": s.committed, "size": s.size if not s.compressed else None,
                "compressed": s.compressed, "complete": s.finished, "refused": s.refused or None, "present": s.attached,
                "pending_bytes": max(0, s.read_pos - s.committed) if not s.refused else 0,
            })
        return out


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
            pa.DictionaryArray.from_arrays(pa.array([index[keys[c][1]] for c in ch_all], pa.int16()), pa.array(names, pa.string())),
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
    """Raw samples (in time order, as the indexer releases them, in parts) split by UTC day
    (YYYY-MM-DD), as views of the parts: a part that spans midnight is cut where the day ends
    (found by bisection), and none is copied."""
    day_ms = 86_400_000
    days: dict[int, list[Samples]] = {}
    for part in parts:
        if not len(part):
            continue
        first, last = int(part.t[0]) // day_ms, int(part.t[-1]) // day_ms
        edges = np.searchsorted(part.t, np.arange(first + 1, last + 1, dtype=np.int64) * day_ms, side="left").tolist()
        for day, lo, hi in zip(range(first, last + 1), [0, *edges], [*edges, len(part)]):
            if hi > lo:
                days.setdefault(day, []).append(part if hi - lo == len(part) else part.take(slice(lo, hi)))
    return [(datetime.fromtimestamp(day * 86_400, UTC).strftime("%Y-%m-%d"), ps) for day, ps in sorted(days.items())]


def raw_table(device: str, channels: Channels, parts: list[Samples]) -> pa.Table:
    """Samples of one day, in parts, as one table of the raw schema: a chunk per part of at least
    ``RAW_CHUNK_SAMPLES``, so that a backlog's are not copied once more (a staging holds about
    ``RAW_FLUSH_SAMPLES``, 10 MB); smaller ones in a row are joined into one, as live reading
    releases a few frames at a time (thousands of tiny chunks took a second to seal)."""
    return pa.concat_tables([samples_table("raw", device, channels, part) for part in coalesce(parts, RAW_CHUNK_SAMPLES)])


def execution(row: dict[str, Any], f: Features) -> Execution:
    """An engine execution from an indexer PMI row and its features.

    The profile is in float32, as the store keeps it (half the memory of an execution): one
    judged from memory and the same one judged from the store after a restart get the same
    scores. Its arrays are the features' own (neither is changed)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = f.sum / f.count
        std = np.sqrt(np.maximum(f.sumsq / f.count - mean * mean, 0.0))
    return Execution(row, f.channels, f.count.astype(float), mean, std, f.min, f.max, f.rough, f.profile)


def _ms_row(row: dict[str, Any]) -> dict[str, Any]:
    """A stored row with its timestamps back in milliseconds (as the indexer writes them)."""
    out = dict(row)
    for stored, ms in (("start_time", "start_ms"), ("end_time", "end_ms"), ("time", "t_ms"), ("first_seen", "first_seen_ms")):
        if stored in out:
            value = out.pop(stored)
            out[ms] = int(value.timestamp() * 1000) if value is not None else None
    return out


def _history_tail(pmis: pa.Table, window: int) -> pa.Table:
    """Per PM_id, the last ``window`` INFO-only executions of ``pmis`` (the history reference)."""
    trusted = pmis.filter(pc.and_(pc.and_(pc.equal(pmis["n_warn"], 0), pc.equal(pmis["n_error"], 0)), pc.invert(pmis["truncated"])))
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
    ch = _channel_ids(features, channels)[order]
    count, total, squares, lo, hi, rough = (features[n].to_numpy().astype(np.float64)[order] for n in ("count", "sum", "sumsq", "min", "max", "rough"))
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


def _channel_ids(features: pa.Table, channels: Channels) -> np.ndarray:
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


class Ingest:
    """Follows one log directory into one store (see the module docstring)."""

    def __init__(self, logdir: Path, store: Store, config: Config, detectors: DetectorSet | None = None,
                 settle_after_runs: int | None = None, reading_process: Started | None = None, verdict_changes: bool = False) -> None:
        """``reading_process``: one started before pmwatch was loaded, for a backlog (see
        :func:`~pmwatch.parse.process.start_for_backlog`); the first look at the backlog takes it
        up or ends it, and :meth:`close` ends it if nothing looked. ``verdict_changes``: keep each
        device's verdict changes for live output, which takes them (:func:`pmwatch.report.live_lines`)."""
        if not logdir.is_dir():
            raise PmwatchError(f"{logdir}: no such log directory" if not logdir.exists() else f"{logdir}: not a directory")
        try:
            next(logdir.iterdir(), None)
        except PermissionError:
            raise PmwatchError(f"{logdir}: permission denied") from None
        self.logdir, self.store, self.config, self.detectors = logdir, store, config, detectors
        self._wake: Wakeup | None = None
        self.rules = MessageRules(config.get("styles"))
        self.follower = Follower(logdir, float(config.get("ingest.close_inactive_s")))
        self.pipelines: dict[str, DevicePipeline] = {}
        self.problems = ProblemLog()  # problems with no device (unreadable files)
        self.chunk = int(config.get("ingest.chunk_bytes"))
        self.commit_bytes = int(config.get("ingest.commit_bytes"))
        self.raw_days = int(config.get("retention.raw_days"))
        self.settle_after_runs = settle_after_runs
        self.following = False  # follow() runs: its commits stage the detection snapshots
        self.verdict_changes = verdict_changes
        self.sensing: SensingReaders = InlineReaders()  # every device's sensing readers
        self._starting: ProcessReaders | None = None  # a second process, until it has started
        self._early = reading_process
        self.waiting: list[str] = []  # files whose first record was not complete at the last scan
        for name in store.devices():
            self._pipeline(name)

    def _pipeline(self, device: str) -> DevicePipeline:
        p = self.pipelines.get(device)
        if p is None:
            p = self.pipelines[device] = DevicePipeline(device, self.config, self.rules, self.store.device(device), self.detectors,
                                                        self.settle_after_runs, keep_changes=self.verdict_changes)
            p.sensing = self.sensing
            persisted = p.load()
            self.follower.restore(persisted)
            for d in persisted:
                p.add_stream(self.follower.streams[d["key"]])
            if self.following:
                p.start_following()
        return p

    def scan(self) -> bool:
        """Look for new, renamed, rotated and vanished files; return whether a stream is new."""
        report = self.follower.scan()
        self.waiting = report.waiting
        for s in report.new:
            self._pipeline(s.device).add_stream(s)
        self._unreadable(report.errors)
        for rel, original in report.duplicates:
            device = next((s.device for s in self.follower.streams.values() if s.rel == original), None)
            log = self.pipelines[device].problems if device in self.pipelines else self.problems
            log.add(Problem("duplicate_file", rel, 0, f"a copy of {original}, which is already read; ignored"))
        return bool(report.new)

    def _unreadable(self, errors: list[tuple[str, str]]) -> None:
        for rel, reason in errors:
            self.problems.add(Problem("unreadable_file", rel, 0, f"cannot read: {reason}"))

    def pump(self, budget: int | None = None, on_progress: Callable[[int], None] | None = None) -> int:
        """Read what the files hold (up to ``budget`` bytes), pass after pass until a pass finds
        nothing new; commit after large amounts."""
        total = 0
        limit = budget if budget is not None else 1 << 62
        while total < limit:
            step = self._step_reading(limit - total)
            total += step
            if on_progress is not None and step:
                on_progress(step)
            if not step:
                break
        return total

    def _step_reading(self, budget: int) -> int:
        """:meth:`step`, with the reading process once it has started; if it is lost, read on here."""
        self._take_up_reader_process()
        try:
            return self.step(budget)
        except ReaderLost as exc:
            print(f"pmwatch: {exc}; reading on in this process", file=sys.stderr)
            self._read_sensing_with(InlineReaders())
            return self.step(budget)

    def step(self, budget: int) -> int:
        """One pass over the devices: each reads what its files hold when its turn comes (up to
        ``budget`` bytes and ``4 × chunk`` each); commit after large amounts."""
        read = 0
        for p in list(self.pipelines.values()):
            read += p.pump(self.follower, self.chunk, min(self.chunk * 4, budget))
            if p.bytes_since_commit >= self.commit_bytes:
                p.commit(self.follower, self.raw_days, snapshots=self.following, read_ahead=self.chunk)
        self._unreadable(self.follower.take_errors())  # archives found truncated or damaged
        return read

    def _read_sensing_with(self, readers: SensingReaders) -> None:
        """Read sensing files with ``readers`` from now on. What the old ones had in flight is
        dropped unused: each file is read again from its committed offset."""
        old, self.sensing = self.sensing, readers
        for p in self.pipelines.values():
            p.sensing = readers
        old.close()

    def _take_up_reader_process(self) -> None:
        """Read with the second process once it has started; until then reading goes on here."""
        starting = self._starting
        if starting is None or any(s.damaged for s in self.follower.streams.values() if s.kind == SENSING):
            return  # a reader resuming inside damage would not report it (as after a restart): wait
        try:
            if not starting.ready():
                return
        except ReaderLost as exc:
            print(f"pmwatch: {exc}; reading on in this process", file=sys.stderr)
            starting.close()
        else:
            self._read_sensing_with(starting)
        self._starting = None

    def _start_reader_process(self) -> None:
        """Start a second process to read a large sensing backlog (or take up the one started
        early); it takes over once started."""
        early, self._early = self._early, None
        if not self._reader_process_pays():
            if early is not None:
                early.close()
            return
        try:
            self._starting = ProcessReaders(early)
        except OSError as exc:
            print(f"pmwatch: cannot start a reading process ({exc}); reading in this process", file=sys.stderr)

    def _stop_reader_process(self) -> None:
        """Read here again (the backlog is read): end the second process, started or starting."""
        if self._starting is not None:
            self._starting.close()
            self._starting = None
        if isinstance(self.sensing, ProcessReaders):
            self._read_sensing_with(InlineReaders())

    def _reader_process_pays(self) -> bool:
        """Is the unread sensing backlog large enough for a second process, and is there a
        second core to run it on?"""
        least = int(self.config.get("ingest.reader_process_bytes"))
        backlog = sum(max(0, s.size - s.read_pos) for s in self.follower.streams.values() if s.kind == SENSING and s.readable)
        return least > 0 and backlog >= least and second_core()

    def commit(self) -> None:
        for p in self.pipelines.values():
            p.commit(self.follower, self.raw_days)

    def run_once(self, on_progress: Callable[[int], None] | None = None) -> None:
        """Ingest everything present now (a large sensing backlog is read by a second process,
        :mod:`pmwatch.parse.workers`), judge, then commit."""
        self.scan()
        self._start_reader_process()
        try:
            self.pump(on_progress=on_progress)
        finally:
            self._stop_reader_process()
        self.judge()
        self.commit()

    def judge(self) -> list[tuple[str, Change]]:
        """Run detection on every device; return (device, change) pairs."""
        return [(name, c) for name, p in self.pipelines.items() for c in p.judge()]

    def backlog_bytes(self) -> int:
        """Bytes present in the files but not read yet (for progress display)."""
        total = 0
        for s in self.follower.streams.values():
            if s.readable and not s.compressed and s.attached:
                total += max(0, s.size - s.read_pos)
        return total

    def follow(
        self,
        stop: threading.Event,
        on_step: Callable[[Ingest], None] | None = None,
        step_bytes: int | None = None,
        control: Callable[[Ingest], bool] | None = None,
    ) -> None:
        """Follow the logs until ``stop`` is set: read new bytes when notified (or polled),
        rescan when files appear, move or vanish, or a file that is not read yet is written
        (:class:`~pmwatch.tail.watch.Rescans`: a follower with nothing new does next to
        nothing, whatever LOGDIR holds), judge, and commit each
        device that read something every ``commit_interval_s`` (one device a round, so that the
        commits of many devices do not hold up one round). A large sensing backlog found at the
        start is read by a second process, as by :meth:`run_once`, until a round finds nothing
        new; from then on everything is read here (a live append is a few frames).

        ``on_step`` is called after every round that read something, and after commits.
        ``control`` is called every round; returning False pauses reading for that round (the
        caller's own requests, such as a new threshold, are served there). :meth:`nudge` wakes
        a waiting round at once."""
        self.following = True
        for p in self.pipelines.values():
            p.start_following()
        wake = self._wake = Wakeup(self.logdir, float(self.config.get("ingest.poll_interval_s")))
        interval = float(self.config.get("ingest.commit_interval_s"))
        rescans = Rescans(wake, max(interval, 2.0))
        last_commit: dict[str, float] = {}
        try:
            self._rescan(rescans)
            self._start_reader_process()  # for the backlog; live appends are read here
            while not stop.is_set():
                reading = control(self) if control is not None else True
                now = time.monotonic()
                rescan = any(p.need_scan for p in self.pipelines.values())
                if reading and (rescan or rescans.due(now)):
                    self._rescan(rescans)
                got = self._step_reading(step_bytes or 1 << 62) if reading else 0
                if reading and not got:
                    self._stop_reader_process()  # caught up: nothing is in flight
                got += sum(p.end_sensing_wait(now) for p in self.pipelines.values())
                if got:
                    self.judge()
                    if on_step is not None:
                        on_step(self)  # before any commit: verdicts do not wait for it
                committed = self._commit_oldest(last_commit, interval)
                if committed and on_step is not None:
                    on_step(self)
                if not got and not committed:  # another device may be due too
                    wake.wait(rescans.timeout(time.monotonic()))
        finally:
            wake.close()
            self._wake = None
            try:
                if any(p.bytes_since_commit for p in self.pipelines.values()):
                    self.commit()
            finally:
                self._stop_reader_process()

    def _rescan(self, rescans: Rescans) -> None:
        started = time.monotonic()
        rescans.begin()
        found = self.scan()
        for p in self.pipelines.values():
            p.need_scan = False
        streams = frozenset(str(s.path) for s in self.follower.streams.values() if s.attached)
        rescans.done(started, time.monotonic() - started, self.waiting, streams, found)

    def _commit_oldest(self, last_commit: dict[str, float], interval: float) -> bool:
        """Commit the device that read something and whose last commit (``last_commit``, noted
        here; a device not in it counts from now) is the oldest, if that is ``interval`` ago,
        and no device has an ended motion waiting for its sensing (its verdict is due within
        moments and would wait for the commit) or the commit is ``COMMIT_DEFER_S`` overdue."""
        now = time.monotonic()
        for name in self.pipelines:
            last_commit.setdefault(name, now)
        dirty = [name for name, p in self.pipelines.items() if p.bytes_since_commit]
        name = min(dirty, key=last_commit.__getitem__, default=None)
        if name is None or now - last_commit[name] < interval:
            return False
        if now - last_commit[name] < interval + COMMIT_DEFER_S and any(p.indexer.awaiting for p in self.pipelines.values()):
            return False
        self.pipelines[name].commit(self.follower, self.raw_days)
        last_commit[name] = time.monotonic()
        return True

    def nudge(self) -> None:
        """Wake :meth:`follow` from its wait (thread-safe)."""
        wake = self._wake
        if wake is not None:
            wake.event.set()

    def set_detectors(self, detectors: DetectorSet) -> None:
        """Judge everything again with other detectors (or parameters), e.g. a new threshold."""
        self.detectors = detectors
        for p in self.pipelines.values():
            if p.engine is not None:
                p.engine.replace_detectors(list(detectors.pm))
                p.judge()

    def close(self) -> None:
        if self._early is not None:
            self._early.close()
            self._early = None
        self.sensing.close()
        self.follower.close_all()

