"""The reorder window of the join: whatever the chunks (in order, jittered, tiny as live frames
or large as a backlog's), samples come out in time order, each once, and a window takes exactly
the released samples it covers."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.index.guard import TimeGuard
from pmwatch.index.join import SampleJoin, features
from pmwatch.parse.sensing import Samples
from pmwatch.parse.sensing_reader import cut

pytestmark = pytest.mark.unit  # in-process and quick: `python -m pytest -m unit` runs in seconds

REORDER_MS = 30


@settings(max_examples=120, deadline=None, derandomize=True)
@given(
    st.integers(1, 30_000),
    st.lists(st.integers(1, 30_000), min_size=1, max_size=12),
    st.integers(0, 25),
    st.integers(0, 2**32 - 1),
)
def test_released_parts_are_the_samples_in_time_order_and_windows_take_what_they_cover(n, cuts, jitter, seed):
    rng = np.random.default_rng(seed)
    t = np.arange(n, dtype=np.int64) * 3 + rng.integers(0, jitter + 1, n)  # a frame now and then out of order
    samples = Samples(t, rng.integers(0, 5, n).astype(np.int32), np.arange(n, dtype=float))
    bounds = sorted({min(c, n) for c in cuts} | {0, n})
    join = SampleJoin(REORDER_MS)
    released: list[Samples] = []
    for lo, hi in zip(bounds, bounds[1:]):
        chunk = samples.take(slice(lo, hi))
        assert join.add(chunk.in_time_order()) == 0  # jitter stays inside the reorder window
        parts = join.release()
        released += parts
        assert all(len(p) for p in parts)
        upto = max(join.released_upto, 0)  # NEVER until the first release
        for start in rng.integers(max(0, upto - 20_000), upto + 1, 3).tolist():
            end = min(start + int(rng.integers(0, 20_000)), upto + 1)
            got = join.take(start, end)
            out = Samples.concat(released)
            want = out.take((out.t >= start) & (out.t < end))
            assert np.array_equal(got.t, want.t) and np.array_equal(got.val, want.val)
        join.discard_before(upto - 20_000)
    released += join.release(upto=join.sense_wm)
    out = Samples.concat(released)
    order = np.argsort(t, kind="stable")
    assert np.array_equal(out.t, t[order]) and np.array_equal(out.val, samples.val[order])
    assert np.array_equal(out.ch, samples.ch[order])
    assert join.held <= len(out)


def test_a_value_beyond_float32_gives_a_finite_profile_and_no_warning():
    """A damaged log can hold 1e308: the float32 profile clips it (numpy's overflow warning would
    reach the user's terminal, and an inf profile every detector that reads it)."""
    t = np.arange(100, dtype=np.int64)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        (f,) = features([(Samples(t, np.zeros(100, np.int32), np.full(100, 1e308)), 0, 100)])
    assert np.isfinite(f.profile).all() and f.profile.dtype == np.float32


@st.composite
def _stamped_values(draw) -> tuple[np.ndarray, list[int]]:
    """Times of a sensing log in file order (ms): frames 10 ms apart with jitter, and here and there
    one frame stamped hours off, a clock moved ahead or back for good, or a frame repeated; and the
    chunks they are read in (cut points)."""
    n = draw(st.integers(2, 400))
    t = 1_600_000_000_000 + np.arange(n, dtype=np.int64) * 10
    for _ in range(draw(st.integers(0, 4))):
        at, kind = (
            draw(st.integers(0, n - 1)),
            draw(st.sampled_from(["glitch ahead", "glitch behind", "moved ahead", "moved back", "repeat"])),
        )
        hours = draw(st.integers(2, 90_000)) * 3_600_000
        if kind == "glitch ahead":
            t[at] += hours
        elif kind == "glitch behind":
            t[at] -= hours
        elif kind == "moved ahead":
            t[at:] += hours
        elif kind == "moved back":
            t[at:] -= hours
        elif at:
            t[at] = t[at - 1]
    t += np.array(draw(st.lists(st.integers(0, 40), min_size=n, max_size=n)), np.int64)
    cuts = sorted(set(draw(st.lists(st.integers(1, n - 1), max_size=12))))
    return t, cuts


def _guarded(samples: Samples, cuts: list[int], restart_at: int | None) -> tuple[Samples, int, int]:
    """``samples`` read in the chunks ``cuts`` makes, through the reader's cut and the guard into a
    join (restarting from the state after chunk ``restart_at``); every value released, how many
    were late, how many frames dropped."""
    join = SampleJoin(REORDER_MS)
    guard = TimeGuard(join, 3_600_000)
    released, late, dropped = [], 0, 0
    bounds = [0, *cuts, len(samples)]
    for i, (lo, hi) in enumerate(zip(bounds, bounds[1:])):
        pieces, early = cut(samples.take(slice(lo, hi)), REORDER_MS, 3_600_000, "f", lambda t: 0, -1)
        gone, lost = guard.add(pieces)
        late, dropped = late + early + gone, dropped + len(lost)
        released += join.release()
        if i == restart_at:  # a checkpoint and a new process: the guard and the join as saved
            state, held = guard.state()
            pending = Samples.concat(join.pending)
            wm, upto = join.sense_wm, join.released_upto
            join = SampleJoin(REORDER_MS, wm, upto, [], [pending] if len(pending) else [])
            guard = TimeGuard(join, 3_600_000)
            guard.restore(state, held)
    late += guard.flush()
    released += join.release(upto=join.sense_wm)
    return Samples.concat(released), late, dropped


@settings(max_examples=150, deadline=None, derandomize=True)
@given(_stamped_values(), st.data())
def test_the_time_guard_keeps_the_same_values_however_the_log_is_chunked_or_restarted(case, data):
    """Which frames a step of time drops, and which values then arrive late, depends on the order of
    the values only: every chunking, with or without a restart, keeps exactly what one chunk does;
    one frame stamped hours off is dropped alone, and a clock moved ahead is followed."""
    t, cuts = case
    samples = Samples(t, (np.arange(len(t)) % 6).astype(np.int32), np.arange(len(t), dtype=float))
    whole, late, dropped = _guarded(samples, [], None)
    restart = data.draw(st.none() | st.integers(0, len(cuts)))
    chunked, late_chunked, dropped_chunked = _guarded(samples, cuts, restart)
    assert np.array_equal(chunked.t, whole.t) and np.array_equal(chunked.val, whole.val)
    assert (late_chunked, dropped_chunked) == (late, dropped)
    assert len(whole) + late + dropped <= len(t) and np.unique(whole.val).size == len(whole)  # nothing twice, nothing made up


def test_one_frame_stamped_a_decade_ahead_is_dropped_and_the_rest_kept():
    t = 1_600_000_000_000 + np.arange(100, dtype=np.int64) * 10
    t[[0, 40]] += 10 * 365 * 86_400_000  # the log's first frame too
    samples = Samples(t, np.zeros(100, np.int32), np.arange(100, dtype=float))
    for cuts in ([], [1], [40], [41], [40, 41], list(range(1, 100))):
        kept, late, dropped = _guarded(samples, cuts, None)
        assert (late, dropped) == (0, 2) and kept.val.tolist() == [v for v in range(100) if v not in (0, 40)], cuts


def test_a_clock_moved_ahead_is_followed():
    t = 1_600_000_000_000 + np.arange(100, dtype=np.int64) * 10
    t[60:] += 5 * 3_600_000
    samples = Samples(t, np.zeros(100, np.int32), np.arange(100, dtype=float))
    for cuts in ([], [60], [61], list(range(1, 100))):
        assert _guarded(samples, cuts, None)[1:] == (0, 0), cuts
        assert len(_guarded(samples, cuts, None)[0]) == 100
