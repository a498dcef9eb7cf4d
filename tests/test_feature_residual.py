"""The feature residual: features where faults live, in units of the motion's own spread."""

from __future__ import annotations

import numpy as np
import pytest

from pmwatch.detectors.feature_residual import FEATURES, FeatureResidual, motion_features
from pmwatch.detectors.median_residual import MedianResidual
from pmwatch.testing import check_detector, make_group

pytestmark = pytest.mark.unit

BINS = 32


def ramps(starts: list[float], target: float = 1.0, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Profiles of one angle channel moving from each start to ``target``, with a little noise,
    and their means."""
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, BINS)
    curves = np.array([a + (target - a) * s + rng.normal(0, 1e-4, BINS) for a in starts])
    return curves[:, None, :].astype(np.float32), curves.mean(axis=1)[:, None]


def ramp_group(starts: list[float]):
    profile, means = ramps(starts)
    g = make_group(means, channels=[(1, "angle")], count=np.full((len(starts), 1), 320.0))
    g.profile = profile
    g.rough = np.full((len(starts), 1), 2e-4)
    return g


def test_keeps_the_detector_contract():
    check_detector(FeatureResidual, params=({}, {"threshold": 4.0, "min_run": 5}))


def test_features_are_read_from_the_profile():
    g = ramp_group([0.0, 0.0, 0.0])
    f = motion_features(g)
    assert f.shape == (3, 1, len(FEATURES))
    start, end, path = (f[0, 0, FEATURES.index(k)] for k in ("start", "end", "path"))
    assert start == pytest.approx(0.0, abs=1e-3) and end == pytest.approx(1.0, abs=1e-3)
    assert path == pytest.approx(1.0, abs=0.02)


def test_a_start_pose_offset_the_relative_residual_misses_is_many_spreads_away():
    starts = [0.0, 0.0005, -0.0004, 0.0002, 0.03, -0.0001, 0.0003]
    g = ramp_group(starts)
    v = FeatureResidual().judge(g, None)
    assert v.anomalous.tolist() == [False, False, False, False, True, False, False]
    assert FEATURES[int(v.details["feature"][4])] in ("start", "path")
    assert not MedianResidual().judge(g, None).anomalous.any()  # its mean moves 1.5 %, under 15 %


def test_the_sensor_noise_floors_the_spread_of_identical_executions():
    g = ramp_group([0.0] * 5)
    g.rough = np.full((5, 1), 0.02)  # noisy sensor: the same tiny differences are within its noise
    g.profile[2, 0, 0] += 0.003
    assert not FeatureResidual().judge(g, None).anomalous.any()
