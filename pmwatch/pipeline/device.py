"""One device's pipeline: its streams read in time order, parsed, indexed, handed to detection and
committed to its store.

One :class:`DevicePipeline` per device reads its operation and sensing streams in time order,
parses them, feeds the indexer and seals the results into the device's store. Neither stream of a
device may run more than ``max_lead_ms`` of log time ahead of the other, which bounds what the
indexer must hold while it waits for the slower one.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pyarrow as pa

from pmwatch.channels import Channels
from pmwatch.config import Config
from pmwatch.detect.configure import DetectorSet
from pmwatch.detect.engine import Change, DetectionEngine
from pmwatch.glibc_heap import release_freed_memory
from pmwatch.index.faults import FaultCollector
from pmwatch.index.indexer import DeviceIndexer
from pmwatch.index.join import coalesce
from pmwatch.lifecycle import FINAL
from pmwatch.parse.operation import SECTION_IDENTIFIERS, OpEvent, op_event
from pmwatch.parse.readers import InlineReaders, SensingReaders
from pmwatch.parse.rules import Action, MessageRules
from pmwatch.parse.sensing_reader import Parsed, SensingFile
from pmwatch.parse.xmlstream import HostileDocument, RecordStream
from pmwatch.pipeline import committing, restoring
from pmwatch.pipeline.restoring import _SNAPSHOTS, execution
from pmwatch.pipeline.settled_view import SettledAnomalies
from pmwatch.problems import Problem, ProblemLog, skipped_record
from pmwatch.store.device import DeviceStore
from pmwatch.store.tables import RAW_FLUSH_SAMPLES
from pmwatch.tables import settled_variance_table
from pmwatch.tail.discover import OPERATION, SENSING
from pmwatch.tail.follower import Follower
from pmwatch.tail.stream import Stream
from pmwatch.timebase import parse_datetime_ms, tick_unit_ms, zone

#: fault samples are sealed (on the writer thread) once this many wait, not only at the commit:
#: a 128 MB commit of the 16-day log gathered 4-12 MB of them
FAULT_FLUSH_SAMPLES = 250_000
_UNSUPPORTED_ENCODING = re.compile(rb"""encoding\s*=\s*["'](utf-?16|utf-?32|ucs-?2|ucs-?4)""", re.IGNORECASE)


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
        self.indexer = DeviceIndexer(
            self.device, self.reorder_ms, self.problems, int(float(self.config.get("ingest.max_time_jump_s")) * 1000)
        )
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
            settle = (
                self.settle_after_runs
                if self.settle_after_runs is not None
                else int(self.config.get("detection.settle_after_runs"))
            )
            self.engine = DetectionEngine(
                self.device,
                list(self.detectors.pm),
                list(self.detectors.stream),
                self.tick_ms,
                self.curve,
                settle_after=settle,
                on_settle=self._settled,
                level_runs=int(self.config.get("drift.window")),
            )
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
    def add_stream(self, s: Stream) -> None:
        if s not in self.streams:
            self.streams.append(s)
            if s.kind == SENSING and not self.indexer.has_sensing:
                unjoined = self.indexer.counts()["pmi_idx"] - len(self.indexer.awaiting) - (self.indexer.motion is not None)
                if unjoined:  # a device's first sensing log, after executions that did not wait for it
                    self.problems.add(
                        Problem(
                            "sensing_after_operation",
                            s.rel,
                            0,
                            f"the device's first sensing log appeared after {unjoined} executions were indexed "
                            "without samples; their samples are kept in the raw table, those executions stay "
                            "judged by their duration only",
                        )
                    )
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
            # sensing values after a clock set back wait for the operation log to reach its next
            # time segment (pmwatch.index.guard): it reads on while the sensing log waits
            waiting = bool(self.indexer.guard.waiting)
            if op and (not sense or waiting or op_time <= sense_time + self.max_lead_ms):
                got += self._read(follower, op, min(chunk, 1 << 20))
            if sense and (not op or not waiting and sense_time <= op_time + self.max_lead_ms):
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
                committing.stage_raw(self)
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
            reader = RecordStream(
                s.rel, ("DataFrame",), header=header, offset=s.committed, max_record_bytes=self.max_record, damaged=s.damaged
            )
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
                start = SensingFile(
                    s.rel,
                    self.device,
                    header,
                    s.committed,
                    s.damaged,
                    self._tick_of(s),
                    self.max_record,
                    tuple(self.channels.keys),
                    self.reorder_ms,
                    self.indexer.max_jump_ms,
                )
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
        self.samples_read += sum(len(p.samples) for p in parsed.pieces)
        late = parsed.late + self.indexer.add_pieces(parsed.pieces)
        if late:
            self.problems.add(
                Problem(
                    "late_sample",
                    s.rel,
                    max(parsed.last_start, 0),
                    f"{late} values arrived more than {self.reorder_ms} ms out of order and were dropped",
                ),
                late,
            )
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
            committing.stage_fault_samples(self)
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
        while ready < len(self._runs_waiting) and (
            not self.indexer.expects_sensing or self._runs_waiting[ready]["end_ms"] <= sense_upto
        ):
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
        from pmwatch.detect.records import settled_anomaly_table, variance_rows

        engine = self.engine
        assert engine is not None
        left = {
            "anomalies": settled_anomaly_table(engine, groups),
            "variance": settled_variance_table(self.device, variance_rows(engine, groups=groups)),
        }
        if self.settled_view is not None:
            self.settled_view.add(left["anomalies"])
        if self.keep_changes:  # their records, for the changes their last judging made: the rows leave memory at the next commit
            from pmwatch.detect.records import group_anomaly_records

            before, after = int(self.config.get("faults.before_ms")), int(self.config.get("faults.after_ms"))
            self.settled_records.extend(dict(r, state=FINAL) for r in group_anomaly_records(engine, set(groups), before, after))
        for kind, table in left.items():
            engine.settled[kind].add_table(
                table.drop_columns(["json"]) if kind == "variance" else table
            )  # the texts stay in the store
            self._settled_tables.setdefault(f"settled_{kind}", []).append(table)
        for g in groups:
            row = engine.pm_rows[g]
            base = {"pm_idx": g, "pm_id": row["pm_id"], "program_idx": row["program_idx"], "time_ms": 0, "width": 0, "values": []}
            for name, measures in engine.measures.items():
                m = np.asarray(measures[g], dtype=np.float64)
                self._settled_rows.append(
                    dict(base, kind=f"measure:{name}", width=m.shape[-1] if m.ndim == 2 else -1, values=m.ravel().tolist())
                )
        for pm_id in {engine.pm_rows[g]["pm_id"] for g in groups}:
            run, t_ms, level = engine.levels.get(pm_id, [(None, 0, None)])[-1]
            if run == engine.pm_rows[groups[0]]["program_idx"] and level is not None:
                self._settled_rows.append(
                    {
                        "pm_idx": -1,
                        "pm_id": pm_id,
                        "program_idx": run,
                        "time_ms": t_ms,
                        "width": -1,
                        "values": level.tolist(),
                        "kind": "level",
                    }
                )

    def curve(self, start_ms: int, end_ms: int, channel: int, joint: int) -> tuple[np.ndarray, np.ndarray]:
        """Raw samples of one channel in [start_ms, end_ms), from the store and from memory."""
        joint, parameter = self.channels.keys[channel]
        ts, vs = [], []
        for t in self.store.read_raw_between(start_ms, end_ms):
            times = t["time"].cast(pa.int64()).to_numpy()
            sel = (
                (times >= start_ms)
                & (times < end_ms)
                & (t["joint"].to_numpy() == joint)
                & (t["parameter"].cast(pa.string()).to_numpy(zero_copy_only=False) == parameter)
            )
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
                self.problems.add(
                    Problem(
                        "unrecognized_message",
                        s.rel,
                        event.offset,
                        f"{event.identifier} message {event.message[:80]!r} matches no rule of style {self.style or '(none recognised yet)'}",
                    )
                )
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

    # --- the steps the parts do (restoring, committing) ------------------------------------------
    def load(self, check_logs: Callable[[list[dict[str, Any]], str], str | None] | None = None) -> list[dict[str, Any]]:
        """Take up the store where its last commit left off (:func:`pmwatch.pipeline.restoring.load`)."""
        return restoring.load(self, check_logs)

    def start_following(self) -> None:
        """Let go of what a backlog's report needs and keep what the live views show (:func:`pmwatch.pipeline.restoring.start_following`)."""
        restoring.start_following(self)

    def commit(self, follower: Follower, raw_days: int, snapshots: bool = True, read_ahead: int = 0) -> None:
        """Stage what was read and judged and commit it (:func:`pmwatch.pipeline.committing.commit`)."""
        committing.commit(self, follower, raw_days, snapshots, read_ahead)

    def files(self, follower: Follower) -> list[dict[str, Any]]:
        """The device's files and how far each is read (:func:`pmwatch.pipeline.committing.files`)."""
        return committing.files(self, follower)
