"""One sensing file read chunk by chunk into samples: records (in bulk where possible), decoded.

:class:`SensingReader` holds everything reading one sensing file needs, and nothing of the
device pipeline, so that it can run in this process or in a second one
(:mod:`pmwatch.parse.readers`): it starts from a :class:`SensingFile` and answers every chunk of
bytes with a :class:`Parsed`, all plain picklable data.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from pmwatch.channels import Channels
from pmwatch.parse.bulk import Block, BulkReader, record_count
from pmwatch.parse.sensing import RECORD_TAGS, Samples, SensingDecoder, layout
from pmwatch.parse.xmlstream import HostileDocument, RecordStream
from pmwatch.problems import Problem, skipped_record
from pmwatch.timebase import latest_tick


@dataclass(frozen=True, slots=True)
class SensingFile:
    """Where reading of one sensing file starts: the file (``rel`` names it in messages), its
    header once known, the committed offset, and the device's channels numbered so far."""

    rel: str
    device: str
    header: bytes | None
    offset: int
    damaged: bool
    tick_ms: int
    max_record: int
    channels: tuple[tuple[int, str], ...]
    reorder_ms: int = 30  # the device's reorder window (ingest.reorder_window_ms)
    max_jump_ms: int = 3_600_000  # a step of time that splits a chunk into pieces (ingest.max_time_jump_s)


@dataclass(frozen=True, slots=True)
class Piece:
    """Consecutive values of one chunk, in file order between two steps of time larger than
    ``max_jump_ms`` (a chunk without such a step is one piece). Whether a step is a clock that
    moved or one frame stamped wrong is for the join to say (:class:`pmwatch.index.guard.TimeGuard`):
    it needs the values before and after the piece, which may lie in other chunks."""

    samples: Samples  # in time order; those late against the values before them in the piece dropped
    first_t: int  # time of the piece's first value in file order
    last_t: int  # and of its last
    single: bool  # all its values of one time: one frame, or the records of one tick
    file: str
    offset: int  # file offset of a piece of one time's record (else, or if not found, the chunk's last record)


@dataclass(slots=True)
class Parsed:
    """What one chunk of a sensing file gave: its samples and problems, the reader's position
    after it, and the channels it named for the first time (in the order numbered)."""

    size: int  # bytes of the chunk
    end: int  # file offset just past it
    pieces: list[Piece]
    problems: list[Problem]
    records: int
    last_start: int  # file offset of the last record read (-1: none)
    committed: int
    broken: bool
    finished: bool
    new_channels: list[tuple[int, str]] = field(default_factory=list)
    refused: str = ""  # why the file is refused (a DTD); nothing more is read from it
    late: int = 0  # values dropped as more than the reorder window older than one before them in their piece

    @property
    def samples(self) -> Samples:
        """All the chunk's values kept, piece after piece."""
        return Samples.concat([p.samples for p in self.pieces])


class SensingReader:
    """Reads one sensing file from a :class:`SensingFile` on (see the module docstring).

    ``channels`` is the device's numbering, shared by the readers of its files; it is brought up
    to the start's channels first."""

    def __init__(self, start: SensingFile, channels: Channels) -> None:
        for key in start.channels[len(channels) :]:
            channels.id(*key)
        self.channels = channels
        bulk = BulkReader(partial(layout, device=start.device), start.max_record, latest_tick(start.tick_ms))
        self.stream = RecordStream(
            start.rel,
            RECORD_TAGS,
            header=start.header,
            offset=start.offset,
            max_record_bytes=start.max_record,
            damaged=start.damaged,
            bulk=bulk,
        )
        self.decoder = SensingDecoder(start.rel, start.device, start.tick_ms, self.channels)
        self.rel = start.rel
        self.reorder_ms, self.max_jump_ms, self.tick_ms = start.reorder_ms, start.max_jump_ms, start.tick_ms
        self.refused = ""

    def close(self) -> None:
        """Let go of the file's parser now (see :meth:`RecordStream.close`)."""
        self.stream.close()

    def feed(self, data: bytes) -> Parsed:
        """Read the next bytes of the file."""
        known = len(self.channels)
        stream = self.stream
        if not self.refused:
            try:
                items, skipped = stream.feed(data)
            except HostileDocument as exc:
                self.refused = str(exc)
        if self.refused:
            return Parsed(
                len(data), stream.received, [], [], 0, -1, stream.committed, stream.broken, stream.finished, refused=self.refused
            )
        problems = [skipped_record(self.rel, k.start, k.end, k.reason) for k in skipped]
        samples, found = self.decoder.decode(items)
        last = items[-1] if items else None
        last_start = -1 if last is None else last.last_start if isinstance(last, Block) else last.start
        start = stream.received - len(data)
        pieces, late = cut(
            samples,
            self.reorder_ms,
            self.max_jump_ms,
            self.rel,
            lambda t_ms: self._record_of(t_ms, data, start, last_start),
            last_start,
        )
        return Parsed(
            len(data),
            stream.received,
            pieces,
            problems + found,
            record_count(items),
            last_start,
            stream.committed,
            stream.broken,
            stream.finished,
            self.channels.keys[known:],
            late=late,
        )

    def _record_of(self, t_ms: int, data: bytes, start: int, fallback: int) -> int:
        """File offset of the first record of the chunk ``data`` (which begins at ``start``)
        stamped ``t_ms``: where a problem with a piece is told; ``fallback`` if not found."""
        at = data.find(str(t_ms // self.tick_ms).encode())
        if at < 0:
            return fallback
        tag = max(data.rfind(b"<" + tag.encode(), 0, at) for tag in RECORD_TAGS)
        return start + tag if tag >= 0 else fallback


def cut(
    samples: Samples, reorder_ms: int, max_jump_ms: int, file: str, record_of: Callable[[int], int], last_start: int
) -> tuple[list[Piece], int]:
    """A chunk's values (in file order) as pieces, cut at each step of time over ``max_jump_ms``;
    in each piece, those more than ``reorder_ms`` older than a value before them in it dropped
    (the join checks each piece against the pieces and chunks before it, so that no chunking keeps
    what another drops), the rest sorted here, in the reading process, rather than at the join.
    ``record_of(t)`` is the file offset of the record of a piece's first time ``t``, looked up
    for a piece of one time only (the only kind a problem names; the others get the chunk's last
    record, ``last_start``): a search of the chunk's bytes stays off the path of regular reading.
    Returns the pieces and the number of values dropped."""
    t = samples.t
    if not len(t):
        return [], 0
    bounds = [0, *(np.flatnonzero(np.abs(np.diff(t)) > max_jump_ms) + 1).tolist(), len(t)]
    pieces, dropped = [], 0
    for lo, hi in zip(bounds, bounds[1:]):
        part = samples.take(slice(lo, hi)) if hi - lo < len(t) else samples
        late = late_in_order(part.t, reorder_ms)
        if late.any():
            part = part.take(~late)
            dropped += int(late.sum())
        times = t[lo:hi]
        single = bool(times.min() == times.max())
        offset = record_of(int(times[0])) if single else last_start
        pieces.append(Piece(part.in_time_order(), int(times[0]), int(times[-1]), single, file, offset))
    return pieces, dropped


def late_in_order(t: np.ndarray, reorder_ms: int) -> np.ndarray:
    """Which of the times ``t`` (in file order) are more than ``reorder_ms`` older than a time
    before them."""
    if len(t) < 2:
        return np.zeros(len(t), bool)
    before = np.maximum.accumulate(t)[:-1]
    return np.concatenate([[False], t[1:] < before - reorder_ms])
