"""The multivariate detector on hand-made PM groups, and pmwatch's detector contract (pmwatch.testing)."""

from __future__ import annotations

import numpy as np
import pytest
from pmwatch.detect import PMGroup, Verdicts
from pmwatch.testing import check_detector, make_group

import pmwatch_multivariate
from pmwatch_multivariate import FEATURES, Multivariate

CHANNELS = [(1, "angle"), (2, "current"), (3, "current"), (2, "voltage"), (0, "z")]
FLOORS = {"angle": 0.05, "current": 0.1, "voltage": 1.0, "z": 0.05, "default": 0.01}
LEVEL = [0.8, 1.0, 0.5, 12.0, 0.2]


def group(
    means,
    std=None,
    duration: list[int] | None = None,
    warn: list[int] | None = None,
    truncated: list[bool] | None = None,
    channels: list[tuple[int, str]] | None = None,
) -> PMGroup:
    """A PM group of hand-made execution features (n × C means and spreads), in PMI_idx order."""
    e = np.asarray(means, dtype=float)
    return make_group(
        e,
        std=np.full_like(e, 0.1) if std is None else std,
        duration_ms=duration,
        n_warn=warn,
        truncated=truncated,
        channels=channels if channels is not None else CHANNELS[: e.shape[1]],
    )


def normal(n: int, rng: np.random.Generator, noise: float = 0.002) -> list[list[float]]:
    """n executions of the same motion: every channel at its level, with a little noise."""
    return (np.array(LEVEL) * (1 + rng.normal(0, noise, (n, len(LEVEL))))).tolist()


def judge(g: PMGroup, **params) -> Verdicts:
    return Multivariate(floors=FLOORS, **params).judge(g, None)


def test_score_is_the_rms_of_robust_z_scores():
    g = group([[1.0], [1.1], [1.3], [0.9], [3.0]], std=[[0.1]] * 5, channels=[(2, "current")])
    v = judge(g, features=("mean",))
    # median 1.1, MAD 0.2 → scale max(1.4826·0.2, 0.02·max(1.1, 0.1)) = 0.29652
    assert v.score == pytest.approx(np.abs(np.array([1.0, 1.1, 1.3, 0.9, 3.0]) - 1.1) / 0.29652)
    assert list(v.anomalous) == [False, False, False, False, True]
    two = judge(g, features=("mean", "std"))  # σ is the same everywhere: z 0 on the second feature
    assert two.score == pytest.approx(v.score / np.sqrt(2))
    assert list(two.details["n_features"]) == [2] * 5


def test_small_deviations_on_many_channels_add_up():
    rng = np.random.default_rng(1)
    means = normal(7, rng)
    means[4] = (np.array(means[4]) * 1.06).tolist()  # 6 % on every channel: below the paper's 15 %
    v = judge(group(means))
    assert v.anomalous.tolist() == [False, False, False, False, True, False, False]
    one = normal(7, rng)
    one[4][1] *= 1.06  # the same 6 % on one channel only counts for less
    w = judge(group(one))
    assert w.score[4] < v.score[4] and w.details["top_channel"][4] == 1


def test_floor_keeps_near_constant_channels_from_exploding():
    means = [[0.003, 12.0], [0.0031, 12.0], [0.0029, 12.0], [0.0030, 12.0001], [0.0036, 11.9999]]
    g = group(means, std=[[0.0, 0.0]] * 5, channels=[(1, "angle"), (2, "voltage")])
    v = judge(g, features=("mean", "std"))
    # angle scale 0.02·max(0.003, 0.05) = 0.001: a 0.0006 rad shift is 0.6, not a 300-σ outlier
    assert v.details["top_z"][4] == pytest.approx(0.6)
    assert np.all(v.score < 1) and not v.anomalous.any()
    bare = judge(g, features=("mean", "std"), min_spread=1e-9)  # next to no floor: the voltage's MAD is 0
    assert bare.score[4] > 1000 and bare.details["top_channel"][4] == 1


def test_warn_and_error_executions_do_not_shape_the_reference():
    rng = np.random.default_rng(2)
    means = normal(6, rng)
    for i in (1, 3, 5):
        means[i] = (np.array(means[i]) * 1.5).tolist()  # half the executions are off, and they logged a WARN
    v = judge(group(means, warn=[0, 1, 0, 1, 0, 1]))
    assert v.anomalous.tolist() == [False, True, False, True, False, True]
    assert np.all(v.score[[0, 2, 4]] < 0.5)
    blind = judge(group(means))  # were they trusted, the median would be unsure which half is normal
    assert not np.array_equal(blind.anomalous, v.anomalous)


def test_cannot_judge_below_min_reference():
    rng = np.random.default_rng(3)
    for n in (1, 2):
        v = judge(group(normal(n, rng)))
        assert np.isnan(v.score).all() and not v.anomalous.any()
        assert (v.details["top_channel"] == -1).all() and (v.details["n_features"] == 0).all()
    v = judge(group(normal(4, rng), warn=[1, 1, 0, 0]))  # only two trusted executions
    assert np.isnan(v.score).all()
    v = judge(group(normal(4, rng), warn=[1, 0, 0, 0]))
    assert not np.isnan(v.score).any()
    assert np.isnan(judge(group(normal(4, rng)), min_reference=5).score).all()


def test_a_channel_without_samples_is_left_out():
    rng = np.random.default_rng(4)
    means = np.array(normal(5, rng))
    means[:, 2] = np.nan  # joint 3 was not sampled at all
    means[0, 1] = np.nan  # and one execution missed the current of joint 2
    v = judge(group(means.tolist(), std=np.where(np.isnan(means), np.nan, 0.1).tolist()))
    assert not np.isnan(v.score).any()
    assert list(v.details["n_features"]) == [2 * 3 + 1] + [2 * 4 + 1] * 4


def test_duration_and_spread_catch_what_the_means_miss():
    rng = np.random.default_rng(5)
    means = normal(6, rng)
    std = [[0.1] * len(LEVEL) for _ in range(6)]
    std[2][1] = 0.3  # a vibration: same mean, three times the spread on joint 2's current
    v = judge(group(means, std=std, duration=[1000, 1010, 990, 600, 1000, 1005]))
    assert v.anomalous.tolist() == [False, False, True, True, False, False]
    top = {i: (int(v.details["top_channel"][i]), FEATURES[v.details["top_feature"][i]]) for i in (2, 3)}
    assert top == {2: (1, "std"), 3: (-1, "duration")}  # the rushed execution: duration, no channel
    assert v.details["top_z"][3] < 0 < v.details["top_z"][2] and v.details["top_share"][3] > 0.9
    means_only = judge(group(means, std=std, duration=[1000, 1010, 990, 600, 1000, 1005]), features=("mean",))
    assert not means_only.anomalous.any()


def test_a_truncated_execution_is_not_judged():
    rng = np.random.default_rng(6)
    v = judge(group(normal(5, rng), duration=[1000, 1000, 1000, 1000, 9_000_000], truncated=[False] * 4 + [True]))
    # pmwatch gives a truncated execution (a power loss) no features at all: nothing of it to judge
    assert not v.anomalous.any() and v.details["n_features"][4] == 0 and v.details["n_features"][0] > 0


def test_threshold_is_the_knob():
    rng = np.random.default_rng(7)
    means = normal(6, rng)
    means[3] = (np.array(means[3]) * 1.04).tolist()
    score = judge(group(means)).score[3]
    assert judge(group(means), threshold=score * 0.99).anomalous[3]
    assert not judge(group(means), threshold=score * 1.01).anomalous[3]


# --- pmwatch's detector contract ---------------------------------------------------------------


def test_keeps_pmwatchs_detector_contract():
    check_detector(Multivariate, params=[{}, {"features": ["mean"]}, {"features": ["duration"]}])


def test_hooks_register_the_detector_and_its_defaults_are_the_constructors():
    assert pmwatch_multivariate.pmwatch_register_detectors() == [Multivariate]
    assert Multivariate.defaults() == {
        "threshold": 1.5,
        "min_spread": 0.02,
        "min_reference": 3,
        "features": FEATURES,
        "floors": None,
    }
    assert Multivariate(features=list(FEATURES)) == Multivariate()  # as pmwatch builds it from the configuration (a TOML list)


def test_parameters_round_trip():
    d = Multivariate(threshold=2.0, features=["mean", "duration"], floors=FLOORS)
    assert Multivariate.name.isidentifier() and Multivariate.description
    assert set(d.params()) == set(Multivariate.param_names())
    assert d.clone() == d and d.clone() is not d and d.clone(threshold=3.0).threshold == 3.0
    assert repr(d).startswith("Multivariate(") and eval(repr(d), {"Multivariate": Multivariate}) == d
    assert Multivariate(features="std").features == ("std",)  # a single name, as a TOML string
    for key, value in d.params().items():
        assert getattr(d, key) == value


@pytest.mark.parametrize(
    "bad",
    [
        {"features": ["mean", "jerk"]},
        {"features": []},
        {"features": ["std", "std"]},
        {"threshold": 0},
        {"min_spread": -1.0},
        {"min_reference": 2},
    ],
)
def test_bad_parameters_are_refused(bad):
    with pytest.raises(ValueError):
        Multivariate(**bad)


def test_no_channels_at_all():
    g = group([[]] * 4, std=[[]] * 4, channels=[])
    assert np.isnan(Multivariate(features=("mean", "std")).judge(g, None).score).all()
    assert not np.isnan(Multivariate().judge(g, None).score).any()  # the duration is still there
