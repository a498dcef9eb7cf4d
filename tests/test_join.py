"""The reorder window of the join: whatever the chunks (in order, jittered, tiny as live frames
or large as a backlog's), samples come out in time order, each once, and a window takes exactly
the released samples it covers."""

from __future__ import annotations

import warnings

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.index.join import SampleJoin, features
from pmwatch.parse.sensing import Samples

REORDER_MS = 30


@settings(max_examples=120, deadline=None, derandomize=True)
@given(st.integers(1, 30_000), st.lists(st.integers(1, 30_000), min_size=1, max_size=12), st.integers(0, 25), st.integers(0, 2**32 - 1))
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
