"""A clock set back for good: the next time segment, on the operation side and in the join.

The operation log's step back is confirmed by the record after it (one record stamped behind is a
``bad_time``); the sensing values after the step wait for the operation log to reach the next
segment, then are keyed in it (``segment × SEGMENT_MS + t``). What the join gets depends on the
order of the values and records only: not on the chunks, a restart, or which log reached the step
first."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.index.guard import TimeGuard
from pmwatch.index.indexer import DeviceIndexer
from pmwatch.index.join import SampleJoin
from pmwatch.parse.operation import OpEvent
from pmwatch.parse.rules import Action
from pmwatch.parse.sensing import Samples
from pmwatch.parse.sensing_reader import cut
from pmwatch.problems import ProblemLog
from pmwatch.timebase import SEGMENT_MS, iso_utc

pytestmark = pytest.mark.unit

REORDER_MS, JUMP_MS = 30, 3_600_000
T0 = 1_600_000_000_000


def _guarded(samples: Samples, cuts: list[int], op_step: int, restart_at: int | None) -> tuple[Samples, int, int]:
    """``samples`` read in the chunks ``cuts`` makes, through the reader's cut and the guard into
    a join, the operation log reaching the next segment before chunk ``op_step`` (and before it
    at the sensing log's start); a restart from the state after chunk ``restart_at``.
    Every value released, how many were late, how many frames dropped."""
    join = SampleJoin(REORDER_MS)
    guard = TimeGuard(join, JUMP_MS)
    released, late, dropped = [], 0, 0
    bounds = [0, *cuts, len(samples)]
    for i, (lo, hi) in enumerate(zip(bounds, bounds[1:])):
        if i == op_step:
            gone, lost = guard.op_at(1, SEGMENT_MS + int(samples.t[lo:].max()))
        else:  # before: at the start of the sensing log
            gone, lost = guard.op_at(0, T0) if i < op_step else (0, [])
        pieces, early = cut(samples.take(slice(lo, hi)), REORDER_MS, JUMP_MS, "f", lambda t: 0, -1)
        more, lost_more = guard.add(pieces)
        late, dropped = late + gone + early + more, dropped + len(lost) + len(lost_more)
        released += join.release()
        if i == restart_at:
            state, held = guard.state()
            pending = Samples.concat(join.pending)
            join = SampleJoin(REORDER_MS, join.sense_wm, join.released_upto, [], [pending] if len(pending) else [])
            guard = TimeGuard(join, JUMP_MS)
            guard.restore(state, held)
    if op_step >= len(bounds) - 1:
        gone, lost = guard.op_at(1, SEGMENT_MS + int(samples.t.max()))
        late, dropped = late + gone, dropped + len(lost)
    late += guard.flush()
    released += join.release(upto=join.sense_wm)
    return Samples.concat(released), late, dropped


@settings(max_examples=150, deadline=None, derandomize=True)
@given(st.integers(4, 300), st.integers(2, 298), st.integers(2, 30), st.data())
def test_values_after_a_clock_set_back_join_the_next_segment_however_chunked_or_restarted(n, at, hours, data):
    """One frame stamped far off, before or after the step, is dropped whichever way."""
    at = min(at, n - 2)  # two values on either side of the step (one alone is a frame stamped wrong)
    t = T0 + np.arange(n, dtype=np.int64) * 10
    t[at:] -= hours * JUMP_MS
    t += np.array(data.draw(st.lists(st.integers(0, 20), min_size=n, max_size=n)), np.int64)
    spots = [g for g in range(2, n - 2) if abs(g - at) >= 3]  # two values on either side of it too
    glitch = data.draw(st.none() | st.sampled_from(spots)) if spots else None
    if glitch is not None:
        t[glitch] += 50 * JUMP_MS
    samples = Samples(t, (np.arange(n) % 6).astype(np.int32), np.arange(n, dtype=float))
    cuts = sorted(set(data.draw(st.lists(st.integers(1, n - 1), max_size=10))))
    op_step = data.draw(st.integers(0, len(cuts) + 1))
    restart = data.draw(st.none() | st.integers(0, len(cuts)))
    whole, late, dropped = _guarded(samples, [], 0, None)
    chunked, late_chunked, dropped_chunked = _guarded(samples, cuts, op_step, restart)
    kept = np.arange(n) != glitch
    assert (late, dropped) == (0, int(glitch is not None)) and len(whole) == kept.sum()  # every other value kept, none late
    keyed = t + SEGMENT_MS * (np.arange(n) >= at)  # the values set back, in segment 1
    assert np.array_equal(whole.t, np.sort(keyed[kept]))
    assert np.array_equal(chunked.t, whole.t) and np.array_equal(chunked.val, whole.val)
    assert (late_chunked, dropped_chunked) == (late, dropped)


def test_values_wait_for_the_operation_log_and_go_on_late_if_it_has_no_step_back():
    t = T0 + np.arange(100, dtype=np.int64) * 10
    t[50:] -= 3 * JUMP_MS
    join = SampleJoin(REORDER_MS)
    guard = TimeGuard(join, JUMP_MS)
    pieces, _ = cut(Samples(t, np.zeros(100, np.int32), np.arange(100.0)), REORDER_MS, JUMP_MS, "f", lambda t: 0, -1)
    guard.op_at(0, T0)
    guard.add(pieces)
    assert len(guard.waiting) == 1 and join.sense_wm == int(t[49])
    assert guard.op_at(0, int(t[49]) + JUMP_MS) == (0, []) and guard.waiting  # the operation log is not past them yet
    assert guard.op_at(0, int(t[49]) + JUMP_MS + 1) == (50, []) and not guard.waiting  # it went on without a step: late


def test_without_an_operation_record_the_values_set_back_go_on_late_at_once():
    t = T0 + np.arange(100, dtype=np.int64) * 10
    t[50:] -= 3 * JUMP_MS
    guard = TimeGuard(SampleJoin(REORDER_MS), JUMP_MS)
    pieces, _ = cut(Samples(t, np.zeros(100, np.int32), np.arange(100.0)), REORDER_MS, JUMP_MS, "f", lambda t: 0, -1)
    assert guard.add(pieces) == (50, []) and not guard.waiting  # nothing to join them to: nothing held for it


def _op(t_ms: int, message: str, identifier: str = "#BOOT") -> OpEvent:
    return OpEvent(t_ms, 1, identifier, message, "OperationData.xml", t_ms - T0)


def _boot(indexer: DeviceIndexer, t_ms: int) -> None:
    indexer.take(_op(t_ms, "Boot:ON"), Action("boot_on"))
    indexer.take(_op(t_ms + 1000, "Prog:ON", "#PROGRAM"), Action("program_on", name="Prog"))


def test_a_boot_stamped_before_the_last_one_starts_the_next_segment():
    problems = ProblemLog()
    indexer = DeviceIndexer("1", REORDER_MS, problems)
    _boot(indexer, T0)
    indexer.take(_op(T0 + 50_000, "Prog:OFF", "#PROGRAM"), Action("program_off", name="Prog"))
    indexer.take(_op(T0 + 60_000, "Boot:OFF"), Action("boot_off"))
    _boot(indexer, T0 - 2 * JUMP_MS)
    assert indexer.segment == 1 and indexer.boot is not None
    assert indexer.boot.start_ms == SEGMENT_MS + T0 - 2 * JUMP_MS and iso_utc(indexer.boot.start_ms) == iso_utc(T0 - 2 * JUMP_MS)
    assert problems.counts == {}


def test_one_record_stamped_hours_behind_is_counted_and_taken_at_the_next_records_time():
    problems = ProblemLog()
    indexer = DeviceIndexer("1", REORDER_MS, problems)
    _boot(indexer, T0)
    indexer.take(_op(T0 + 50_000, "Prog:OFF", "#PROGRAM"), Action("program_off", name="Prog"))
    indexer.take(_op(T0 + 60_000, "Boot:OFF"), Action("boot_off"))
    indexer.take(_op(T0 - 5 * JUMP_MS, "Boot:ON"), Action("boot_on"))
    indexer.take(_op(T0 + 70_000, "Prog:ON", "#PROGRAM"), Action("program_on", name="Prog"))
    assert indexer.segment == 0 and indexer.boot is not None and indexer.boot.start_ms == T0 + 70_000
    assert problems.counts == {"bad_time": 1}
