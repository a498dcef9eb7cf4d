"""Time as evidence: one sensing frame stamped far off is dropped, a clock that moved is followed.

The sensing reader cuts each chunk into pieces at every step of time larger than
``ingest.max_time_jump_s`` (:class:`pmwatch.parse.sensing_reader.Piece`). A piece after such a
step that holds one time only (one frame, or the records of one tick) is *held* until the piece
after it says what it was:

- the next piece continues it (no large step between them): the clock moved — a robot off for a
  while, a clock set forward — and both are kept;
- the next piece is back near the values before the held one: that one frame was stamped wrong,
  and is dropped and counted (``bad_time``) at its place;
- the next piece is far from both: the held frame is kept as it is.

A device's first piece of one time is held the same way: a log's first frame stamped far from
the values after it is dropped too.

A piece that goes on more than ``max_jump_ms`` *behind* the values before it (and is not dropped
as one frame) is a clock set back. Its values belong to the operation log's next time segment
(:data:`pmwatch.timebase.SEGMENT_MS`): once the operation log has reached that segment (a
confirmed step back of its own, :meth:`pmwatch.index.indexer.DeviceIndexer.take`), the piece and
every piece after it are keyed in the next segment; until then they *wait*. Should the operation
log go on more than ``max_jump_ms`` past the sensing values without a step back, or end, or have
given no record yet, the values go on in the segment they are in (and are late, as a clock set
back was before). The guard keeps the clock's times (of the held and the waiting pieces, and
of the last value handed on); a value gets its time key as it is handed to the join.

The decision depends on the order of the values in the files only, never on how they were cut
into chunks or when pmwatch restarted (the held piece is part of the checkpoint), so every reader
path keeps the same values. Without the guard, one frame a decade ahead would make every value
after it late by a decade and drop the rest of the log.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from pmwatch.index.join import NEVER, SampleJoin
from pmwatch.parse.sensing import Samples
from pmwatch.parse.sensing_reader import Piece
from pmwatch.timebase import SEGMENT_MS


@dataclass
class TimeGuard:
    """The pieces of one device's sensing values on their way into its :class:`SampleJoin`."""

    join: SampleJoin
    max_jump_ms: int
    last_t: int = NEVER  # clock time of the last value handed to the join, in file order
    held: Piece | None = None
    segment: int = 0  # the time segment of the values handed to the join
    op_segment: int = 0  # the operation log's, as the indexer last said
    op_ms: int = NEVER  # and the time key of its latest record
    op_ended: bool = False  # and whether its newest file has ended since
    #: pieces from a clock set back on, waiting for the operation log to reach the next segment
    waiting: list[Piece] = field(default_factory=list)

    def add(self, pieces: list[Piece]) -> tuple[int, list[tuple[Piece, int]]]:
        """Hand ``pieces`` (in file order, their times the clock's) on to the join, holding,
        dropping or keeping them waiting as the module docstring says. Returns the values the join
        found late, and each piece dropped with the time of the values it stood apart from."""
        late, dropped = 0, []
        for piece in pieces:
            if self.waiting and self.held is None:
                self.waiting.append(piece)
                continue
            held = self.held
            if held is not None:
                self.held = None
                if abs(piece.first_t - held.last_t) <= self.max_jump_ms:  # it goes on: one piece of two
                    piece, too_late = _joined(held, piece, self.join.reorder_ms)
                    late += too_late
                    if piece.single:
                        self.held = piece  # still one time: the next piece decides
                        continue
                    late += self._pass(piece)
                    continue
                if self.last_t != NEVER and abs(piece.first_t - self.last_t) <= self.max_jump_ms:  # back on the time before it
                    dropped.append((held, self.last_t))
                elif self.last_t == NEVER:  # the log's first frame, apart from what follows it
                    dropped.append((held, piece.first_t))
                else:
                    late += self._pass(held)
            if piece.single and (self.last_t == NEVER or abs(piece.first_t - self.last_t) > self.max_jump_ms):
                self.held = piece
                continue
            late += self._pass(piece)
        return late, dropped

    def op_at(self, segment: int, op_ms: int, ended: bool = False) -> tuple[int, list[tuple[Piece, int]]]:
        """Note where the operation log is (its time segment and latest time key, or that its
        newest file has ``ended``) and let waiting pieces go on as the module docstring says.
        Returns what :meth:`add` does for them."""
        self.op_segment, self.op_ms, self.op_ended = segment, op_ms, ended
        if not self.waiting or self._wait():
            return 0, []
        pieces, self.waiting = self.waiting, []
        return self.add(pieces)

    def flush(self) -> int:
        """Hand on a held piece as it is (the sensing log has ended: no piece comes after it).
        Returns the values the join found late."""
        held, self.held = self.held, None
        return 0 if held is None else self._pass(held)

    def _wait(self) -> bool:
        """Do values set back wait for the operation log (it has records, is in the same segment,
        not past them by more than ``max_jump_ms`` and not ended)?"""
        if self.op_ms == NEVER or self.op_ended or self.op_segment != self.segment:
            return False
        return self.op_ms - self.segment * SEGMENT_MS <= self.last_t + self.max_jump_ms

    def _pass(self, piece: Piece) -> int:
        if self.waiting:
            self.waiting.append(piece)
            return 0
        if self.last_t != NEVER and piece.first_t < self.last_t - self.max_jump_ms:  # a clock set back
            if self.op_segment > self.segment:
                self.segment += 1
            elif self._wait():
                self.waiting.append(piece)
                return 0
        self.last_t = piece.last_t
        samples = piece.samples
        if self.segment:
            samples = Samples(samples.t + self.segment * SEGMENT_MS, samples.ch, samples.val)
        return self.join.add(samples)

    # --- state ----------------------------------------------------------------------------------
    def state(self) -> tuple[dict, Samples]:
        """The guard's part of a checkpoint: JSON-able fields and the values of the held and the
        waiting pieces, one after the other."""
        pieces = ([] if self.held is None else [self.held]) + self.waiting
        fields = [_piece_state(p) for p in pieces]
        state = {
            "last_t": self.last_t,
            "held": None if self.held is None else fields[0],
            "waiting": fields[self.held is not None :],
            "segment": self.segment,
            "op_segment": self.op_segment,
            "op_ms": self.op_ms,
            "op_ended": self.op_ended,
        }
        return state, Samples.concat([p.samples for p in pieces])

    def restore(self, state: dict | None, samples: Samples) -> None:
        """Continue from :meth:`state` (``None``: a checkpoint from before the guard; one without
        ``waiting``, from before time segments)."""
        state = state or {"last_t": self.join.sense_wm, "held": None}
        self.last_t = state["last_t"]
        self.segment, self.op_segment = state.get("segment", 0), state.get("op_segment", 0)
        self.op_ms, self.op_ended = state.get("op_ms", NEVER), state.get("op_ended", False)
        at = 0
        pieces = []
        for h in ([] if state["held"] is None else [state["held"]]) + state.get("waiting", []):
            n = h.get("n", len(samples) - at)
            pieces.append(
                Piece(samples.take(slice(at, at + n)), h["first_t"], h["last_t"], h.get("single", True), h["file"], h["offset"])
            )
            at += n
        self.held = pieces.pop(0) if state["held"] is not None else None
        self.waiting = pieces


def _piece_state(p: Piece) -> dict:
    return {"first_t": p.first_t, "last_t": p.last_t, "single": p.single, "file": p.file, "offset": p.offset, "n": len(p.samples)}


def _joined(a: Piece, b: Piece, reorder_ms: int) -> tuple[Piece, int]:
    """Held piece ``a`` (of one time) continued by ``b``, the next chunk's first piece: as the
    reader would have made them in one chunk, ``b``'s values more than the reorder window older
    than ``a``'s dropped. Returns the piece and the number dropped."""
    late = b.samples.t < a.first_t - reorder_ms
    kept = b.samples.take(~late) if late.any() else b.samples
    samples = Samples.concat([a.samples, kept]).in_time_order()
    return replace(a, samples=samples, last_t=b.last_t, single=b.single and a.first_t == b.first_t), int(late.sum())
