"""Detection's shortcuts for numpy's NaN-aware functions give numpy's results bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.detect.base import above, quiet_nan
from pmwatch.detect.group import History
from pmwatch.detectors.shape_residual import _halve, _nanmean_bins

pytestmark = pytest.mark.unit  # in-process and quick: `python -m pytest -m unit` runs in seconds

SPECIAL = [0.0, -0.0, np.nan, np.inf, -np.inf, 1.5, -2.25, 1e-300, np.finfo(float).max]


def arrays(draw: st.DrawFn, width: int) -> np.ndarray:
    shape = (draw(st.integers(1, 3)), draw(st.integers(1, 3)), width)
    values = draw(
        st.lists(st.sampled_from(SPECIAL) | st.floats(-10, 10), min_size=int(np.prod(shape)), max_size=int(np.prod(shape)))
    )
    return np.array(values, dtype=float).reshape(shape)


@settings(max_examples=80, deadline=None, derandomize=True)
@given(st.data(), st.sampled_from([2, 4, 8, 32]))
def test_halve_and_the_bin_mean_are_numpys_nanmean(data, bins):
    a = arrays(data.draw, bins)
    with quiet_nan(), np.errstate(all="ignore"):
        halved = np.nanmean(a.reshape(a.shape[:-1] + (bins // 2, 2)), axis=-1)
        mean = np.nanmean(a, axis=-1)
        assert _nanmean_bins(a).tobytes() == mean.tobytes()
    assert _halve(a).tobytes() == halved.tobytes()  # signed zeros and NaN bits included


@settings(max_examples=80, deadline=None, derandomize=True)
@given(
    st.lists(st.sampled_from(SPECIAL) | st.floats(0, 10), min_size=1, max_size=12),
    st.sampled_from([1e-9, 1.0, 3.0, np.finfo(float).max, np.inf]),
)
def test_above_is_nan_to_num_over_a_positive_cut(values, cut):
    score = np.array(values)
    assert np.array_equal(above(score, cut), np.nan_to_num(score) > cut)


def test_history_computes_its_profile_statistics_once_when_first_read():
    calls = []

    def profiles() -> tuple[np.ndarray, np.ndarray]:
        calls.append(1)
        return np.ones((2, 4)), np.zeros((2, 4))

    z = np.zeros(2)
    h = History(5, 2, z, z, z, z, z, None, None, 1000.0, 5.0, profiles)
    assert not calls
    assert (h.profile_median == 1).all() and (h.profile_mad == 0).all() and h.profile_median.shape == (2, 4)
    assert len(calls) == 1
    given_now = History(5, 2, z, z, z, z, z, np.full((2, 4), 3.0), np.full((2, 4), 0.5), 1000.0, 5.0)
    assert (given_now.profile_median == 3).all() and (given_now.profile_mad == 0.5).all()
