"""Features where faults live, each in units of the motion's own variability."""

from __future__ import annotations

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import (
    MAD_TO_SIGMA,
    Detector,
    PMGroup,
    Population,
    Verdicts,
    above,
    check_number,
    floors_of,
    nan_median,
    parameter_mask,
    quiet_nan,
)

#: The features, in the order of ``details["feature"]``.
FEATURES = ("mean", "start", "end", "peak", "path", "settle")
#: The mean absolute second difference of white noise of standard deviation σ is about 1.95 σ.
WHITE_NOISE_ROUGHNESS = 1.95
#: Fewer samples per profile bin than this (a 1 Hz recording), and the first bin is no start
#: pose: the channel is not judged (its mean is the paper's and the history's business).
MIN_PER_BIN = 2


def motion_features(group: PMGroup) -> np.ndarray:
    """Per execution and channel, the features of :data:`FEATURES`, (n, C, F), from the group's
    arrays: the mean (E_PMI); the start and end values (the first and last non-empty bins of the
    profile: at a rate of about one sample per bin or less, the first and last samples); the
    peak |value| (of the extremes); the path (the sum
    of |change| between non-empty bins, the path length of a position); the settle (|change| over
    the last step, how still it ends). NaN where the channel has no sample."""
    profile = np.asarray(group.profile, np.float64)
    n, c, bins = profile.shape
    seen = ~np.isnan(profile)
    some = seen.any(axis=2)
    first = np.argmax(seen, axis=2)
    last = bins - 1 - np.argmax(seen[..., ::-1], axis=2)
    rows, cols = np.indices((n, c))
    start = np.where(some, profile[rows, cols, first], np.nan)
    end = np.where(some, profile[rows, cols, last], np.nan)
    with quiet_nan():
        peak = np.fmax(np.abs(group.minimum), np.abs(group.maximum))
        path = _path(profile, seen)
        before = _before_last(profile, seen, last)
        settle = np.where(np.isnan(before), np.nan, np.abs(end - before))
    out = np.stack([group.mean, start, end, peak, path, settle], axis=2)
    return np.where((group.count > 0)[..., None], out, np.nan)


def _path(profile: np.ndarray, seen: np.ndarray) -> np.ndarray:
    """The sum of |change| between consecutive non-empty bins (0 for one bin; NaN for none)."""
    bins = profile.shape[2]
    last_seen = np.maximum.accumulate(np.where(seen, np.arange(bins), 0), axis=2)
    filled = np.take_along_axis(profile, last_seen, axis=2)  # empty bins carry the last value
    steps = np.abs(np.diff(filled, axis=2))
    total = np.where(np.isnan(steps), 0.0, steps).sum(axis=2)
    return np.where(seen.any(axis=2), total, np.nan)


def _before_last(profile: np.ndarray, seen: np.ndarray, last: np.ndarray) -> np.ndarray:
    """The value of the last non-empty bin before ``last`` (NaN where there is none)."""
    bins = profile.shape[2]
    before = np.where(np.arange(bins)[None, None, :] < last[..., None], seen, False)
    some = before.any(axis=2)
    at = bins - 1 - np.argmax(before[..., ::-1], axis=2)
    rows, cols = np.indices(last.shape)
    return np.where(some, profile[rows, cols, at], np.nan)


class FeatureResidual(Detector):
    """Each execution's features (:data:`FEATURES`: mean, start and end value, peak |value|,
    path, settle) per channel, against those of the other executions of its PM_idx, in units of
    their own variability: z = |f − median| / spread.

    The median and MAD are over the run's INFO-only executions when there are at least
    ``min_run``, else the PM_id's history's (which keeps the mean's, and the profile's from which
    the start and end come; the other features are then not judged). The spread is 1.4826 · MAD
    — the larger of the run's and the history's where both are known — floored by the sensor's
    noise measured from the data (σ = the reference's median roughness / 1.95, over √ of the
    samples behind the feature) and by ``resolution`` · the parameter's floor (the ``[floors]``
    table). A start pose a few hundredths of a radian off is then tens of spreads away, where
    the paper's relative residual sees 2 %. Where the reference has fewer than ``MIN_PER_BIN``
    samples per profile bin (a 1 Hz recording), the first sample may come late in the motion and
    the channel is not judged (its mean is ``pm_method``'s and ``history_residual``'s
    business). Parameters in ``ignore`` (slow ones such as temperature) are left out.

    Score: the largest z over features and channels; anomalous above ``threshold``. ``details``
    name the ``channel`` and ``feature`` (indices into the channels and :data:`FEATURES`) and
    the ``value`` and ``reference`` of that feature."""

    name = "feature_residual"
    label = "features"
    description = "mean, start/end pose, peak, path and settle against the motion's own spread (robust z)"

    def __init__(
        self,
        threshold: float = 8.0,
        min_run: int = 3,
        resolution: float = 0.01,
        ignore: list[str] | tuple[str, ...] = ("temperature",),
        floors: dict[str, float] | None = None,
    ) -> None:
        check_number("threshold", threshold, above=0)
        check_number("min_run", min_run, at_least=2, integer=True)
        check_number("resolution", resolution, above=0)
        self.threshold, self.min_run, self.resolution = threshold, min_run, resolution
        self.ignore = list(ignore)
        self.floors = dict(floors or {})

    def _reference(self, group: PMGroup, feats: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per channel and feature, the reference median and MAD, (C, F) (NaN: no reference)."""
        n, c, f = feats.shape
        median, mad = np.full((c, f), np.nan), np.full((c, f), np.nan)
        trusted = feats[group.info_only]
        with quiet_nan():
            if len(trusted) >= self.min_run:
                median = nan_median(trusted)
                mad = nan_median(np.abs(trusted - median))
        h = group.history
        if h is None or h.mean_median.shape[0] < c:
            return median, mad
        hist_median, hist_mad = np.full((c, f), np.nan), np.full((c, f), np.nan)
        hist_median[:, 0], hist_mad[:, 0] = h.mean_median[:c], h.mean_mad[:c]
        if h.profile_median.shape == group.profile.shape[1:]:
            for k, b in ((1, 0), (2, -1)):  # the history's first and last bins: start and end
                hist_median[:, k], hist_mad[:, k] = h.profile_median[:, b], h.profile_mad[:, b]
        known = ~np.isnan(median)
        return np.where(known, median, hist_median), np.where(known, np.fmax(mad, hist_mad), hist_mad)

    def _noise(self, group: PMGroup) -> np.ndarray:
        """Per channel and feature, (C, F), the spread the sensor's noise alone would give."""
        n, c = group.mean.shape
        trusted = group.info_only
        if not trusted.any():
            return np.zeros((c, len(FEATURES)))
        bins = group.profile.shape[2]
        with quiet_nan():
            sigma = nan_median(group.rough[trusted]) / WHITE_NOISE_ROUGHNESS
            samples = np.maximum(nan_median(group.count[trusted].astype(float)), 1.0)
        per_bin = sigma / np.sqrt(np.maximum(samples / bins, 1.0))
        # mean, start, end, peak, path (bins steps), settle (one step)
        noise = np.stack(
            [sigma / np.sqrt(samples), per_bin, per_bin, sigma, per_bin * np.sqrt(bins), per_bin * np.sqrt(2.0)], axis=1
        )
        return np.nan_to_num(noise)

    def _resolved(self, group: PMGroup) -> np.ndarray:
        """Per channel: whether the reference's sampling resolves the curve (at least
        ``MIN_PER_BIN`` samples per profile bin), so that its first bin is the start."""
        trusted = group.info_only
        if not trusted.any():
            return np.zeros(group.mean.shape[1], bool)
        with quiet_nan():
            per_bin = nan_median(group.count[trusted].astype(float)) / group.profile.shape[2]
        out: np.ndarray = per_bin >= MIN_PER_BIN
        return out

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        n, c = group.mean.shape
        width = c * len(FEATURES)
        feats = motion_features(group)
        median, mad = self._reference(group, feats)
        least = self.resolution * floors_of(self.floors, group.channels)[:, None]
        spread = np.fmax(np.fmax(MAD_TO_SIGMA * mad, self._noise(group)), least)
        with quiet_nan():
            z = (np.abs(feats - median[None]) / spread[None]).reshape(n, width)
        z[:, np.repeat(parameter_mask(self.ignore, group.channels), len(FEATURES))] = np.nan
        z.reshape(n, c, len(FEATURES))[:, ~self._resolved(group), :] = np.nan
        judged = ~np.isnan(z).all(axis=1)
        pick = np.argmax(np.where(np.isnan(z), -1.0, z), axis=1) if width else np.zeros(n, np.intp)
        rows = np.arange(n)
        nothing = np.full(n, np.nan)
        score = np.where(judged, z[rows, pick], np.nan) if width else nothing
        channel, feature = np.divmod(pick, len(FEATURES))
        details = {
            "channel": np.where(judged, channel, -1).astype(float),
            "feature": np.where(judged, feature, -1).astype(float),
            "value": np.where(judged, feats.reshape(n, width)[rows, pick], np.nan) if width else nothing,
            "reference": np.where(judged, median.reshape(width)[pick], np.nan) if width else nothing,
        }
        return Verdicts(score, above(score, self.threshold), details, cut=self.threshold)


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [FeatureResidual]
