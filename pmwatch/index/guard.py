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

The decision depends on the order of the values in the files only, never on how they were cut
into chunks or when pmwatch restarted (the held piece is part of the checkpoint), so every reader
path keeps the same values. Without the guard, one frame a decade ahead would make every value
after it late by a decade and drop the rest of the log.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from pmwatch.index.join import NEVER, SampleJoin
from pmwatch.parse.sensing import Samples
from pmwatch.parse.sensing_reader import Piece


@dataclass
class TimeGuard:
    """The pieces of one device's sensing values on their way into its :class:`SampleJoin`."""

    join: SampleJoin
    max_jump_ms: int
    last_t: int = NEVER  # time of the last value handed to the join, in file order
    held: Piece | None = None

    def add(self, pieces: list[Piece]) -> tuple[int, list[tuple[Piece, int]]]:
        """Hand ``pieces`` (in file order) on to the join, holding or dropping as the module
        docstring says. Returns the values the join found late, and each piece dropped with the
        time of the values it stood apart from."""
        late, dropped = 0, []
        for piece in pieces:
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

    def flush(self) -> int:
        """Hand on a held piece as it is (the sensing log has ended: no piece comes after it).
        Returns the values the join found late."""
        held, self.held = self.held, None
        return 0 if held is None else self._pass(held)

    def _pass(self, piece: Piece) -> int:
        self.last_t = piece.last_t
        return self.join.add(piece.samples)

    # --- state ----------------------------------------------------------------------------------
    def state(self) -> tuple[dict, Samples]:
        """The guard's part of a checkpoint: JSON-able fields and the held piece's values."""
        held = self.held
        fields = (
            None if held is None else {"first_t": held.first_t, "last_t": held.last_t, "file": held.file, "offset": held.offset}
        )
        return {"last_t": self.last_t, "held": fields}, held.samples if held is not None else Samples.empty()

    def restore(self, state: dict | None, samples: Samples) -> None:
        """Continue from :meth:`state` (``None``: a checkpoint from before the guard)."""
        state = state or {"last_t": self.join.sense_wm, "held": None}
        self.last_t = state["last_t"]
        h = state["held"]
        self.held = None if h is None else Piece(samples, h["first_t"], h["last_t"], True, h["file"], h["offset"])


def _joined(a: Piece, b: Piece, reorder_ms: int) -> tuple[Piece, int]:
    """Held piece ``a`` (of one time) continued by ``b``, the next chunk's first piece: as the
    reader would have made them in one chunk, ``b``'s values more than the reorder window older
    than ``a``'s dropped. Returns the piece and the number dropped."""
    late = b.samples.t < a.first_t - reorder_ms
    kept = b.samples.take(~late) if late.any() else b.samples
    samples = Samples.concat([a.samples, kept]).in_time_order()
    return replace(a, samples=samples, last_t=b.last_t, single=b.single and a.first_t == b.first_t), int(late.sum())
