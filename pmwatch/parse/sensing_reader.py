"""One sensing file read chunk by chunk into samples: records (in bulk where possible), decoded.

:class:`SensingReader` holds everything reading one sensing file needs, and nothing of the
device pipeline, so that it can run in this process or in a second one
(:mod:`pmwatch.parse.workers`): it starts from a :class:`SensingFile` and answers every chunk of
bytes with a :class:`Parsed`, all plain picklable data.
"""

from __future__ import annotations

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


@dataclass(slots=True)
class Parsed:
    """What one chunk of a sensing file gave: its samples and problems, the reader's position
    after it, and the channels it named for the first time (in the order numbered)."""

    size: int  # bytes of the chunk
    end: int  # file offset just past it
    samples: Samples
    problems: list[Problem]
    records: int
    last_start: int  # file offset of the last record read (-1: none)
    committed: int
    broken: bool
    finished: bool
    new_channels: list[tuple[int, str]] = field(default_factory=list)
    refused: str = ""  # why the file is refused (a DTD); nothing more is read from it
    late: int = 0  # values dropped as more than the reorder window older than one before them in the chunk


class SensingReader:
    """Reads one sensing file from a :class:`SensingFile` on (see the module docstring).

    ``channels`` is the device's numbering, shared by the readers of its files; it is brought up
    to the start's channels first."""

    def __init__(self, start: SensingFile, channels: Channels) -> None:
        for key in start.channels[len(channels) :]:
            channels.id(*key)
        self.channels = channels
        bulk = BulkReader(partial(layout, device=start.device), start.max_record, latest_tick(start.tick_ms))
        self.stream = RecordStream(start.rel, RECORD_TAGS, header=start.header, offset=start.offset,
                                   max_record_bytes=start.max_record, damaged=start.damaged, bulk=bulk)
        self.decoder = SensingDecoder(start.rel, start.device, start.tick_ms, self.channels)
        self.rel = start.rel
        self.reorder_ms = start.reorder_ms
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
            return Parsed(len(data), stream.received, Samples.empty(), [], 0, -1, stream.committed, stream.broken, stream.finished,
                          refused=self.refused)
        problems = [skipped_record(self.rel, k.start, k.end, k.reason) for k in skipped]
        samples, found = self.decoder.decode(items)
        # late against the values before them in the file: those of this chunk here, in file order
        # (the join checks against the chunks before), so that no chunking keeps what another drops
        late = late_in_order(samples.t, self.reorder_ms)
        if late.any():
            samples = samples.take(~late)
        samples = samples.in_time_order()  # here, in the reading process, rather than at the join
        last = items[-1] if items else None
        last_start = -1 if last is None else last.last_start if isinstance(last, Block) else last.start
        return Parsed(len(data), stream.received, samples, problems + found, record_count(items), last_start, stream.committed, stream.broken,
                      stream.finished, self.channels.keys[known:], late=int(late.sum()))


def late_in_order(t: np.ndarray, reorder_ms: int) -> np.ndarray:
    """Which of the times ``t`` (in file order) are more than ``reorder_ms`` older than a time
    before them."""
    if len(t) < 2:
        return np.zeros(len(t), bool)
    before = np.maximum.accumulate(t)[:-1]
    return np.concatenate([[False], t[1:] < before - reorder_ms])
