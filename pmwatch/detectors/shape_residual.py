"""Each execution's curve against the representative's: the shape the mean does not show."""

from __future__ import annotations

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import Detector, PMGroup, Population, Verdicts, check_number, floors_of, nan_median, parameter_mask, quiet_nan

#: The mean absolute second difference of white noise of standard deviation σ is about 1.95 σ.
WHITE_NOISE_ROUGHNESS = 1.95
MIN_PER_BIN = 3
MIN_BINS = 4


class ShapeResidual(Detector):
    """Per channel, two comparisons with a reference curve: the per-bin median of the run's
    INFO-only executions when there are at least ``min_run`` (a single vibrating or paused
    execution cannot shape it, as it could the mean's representative), else the PM_id's history.

    - Profile: each curve resampled to equal time bins over [START, END) (normalised time); the
      RMS of the difference to the reference's profile after removing the mean offset (the
      median residual's business). The difference must be both beyond the sensors' noise —
      RMS / (σ / √samples per bin), σ estimated from the roughness of both curves, above
      ``z_threshold`` — and material — RMS over max(range of the reference profile, floor)
      above ``threshold``. It catches interrupted, paused and shifted motions.
    - Roughness: the mean absolute second difference of the samples over the reference's, above
      ``rough_factor``. It catches a zero-mean vibration, which resampling averages away.
      Parameters in ``rough_ignore`` (slow, quantised ones such as temperature) are left out.

    Both need the sampling to resolve the motion: the profile is compared only with at least
    ``MIN_PER_BIN`` samples per bin (bins are merged in pairs for sparse curves, down to
    ``MIN_BINS``), the roughness only at ``min_rate_hz`` or more; otherwise not judged.

    Score: max(min(z / z_threshold, relative / threshold), roughness ratio / rough_factor);
    anomalous above 1."""

    name = "shape_residual"
    label = "shape"
    description = "resampled curve and roughness against the representative execution's"

    def __init__(
        self,
        threshold: float = 0.15,
        z_threshold: float = 4.0,
        rough_factor: float = 2.5,
        rough_ignore: list[str] | tuple[str, ...] = ("temperature",),
        min_rate_hz: float = 20.0,
        min_run: int = 3,
        floors: dict[str, float] | None = None,
    ) -> None:
        for name, value in (("threshold", threshold), ("z_threshold", z_threshold), ("min_rate_hz", min_rate_hz)):
            check_number(name, value, above=0)
        check_number("rough_factor", rough_factor, above=1)
        check_number("min_run", min_run, at_least=1, integer=True)
        self.threshold, self.z_threshold, self.rough_factor = threshold, z_threshold, rough_factor
        self.rough_ignore = list(rough_ignore)
        self.min_rate_hz, self.min_run = min_rate_hz, min_run
        self.floors = dict(floors or {})

    def _reference(self, group: PMGroup, profile: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per channel: the reference profile (C, bins), roughness (C,) and sample count (C,)."""
        n, c = group.mean.shape
        trusted = group.info_only
        with quiet_nan():
            if trusted.sum() >= self.min_run:
                return (nan_median(profile[trusted]), nan_median(group.rough[trusted]), nan_median(group.count[trusted]))
        h = group.history
        if h is not None and h.profile_median.shape == (c, profile.shape[2]):
            return h.profile_median, h.rough_median, np.full(c, np.nan)
        return np.full((c, profile.shape[2]), np.nan), np.full(c, np.nan), np.full(c, np.nan)

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        profile = np.asarray(group.profile, np.float64)  # the engine's is float32: medians and bin means in float64
        ref_profile, ref_rough, ref_count = self._reference(group, profile)
        # samples behind a bin: the fewer of the execution's and the reference's
        counts = np.fmin(group.count, np.where(np.isnan(ref_count), group.count, ref_count[None]))
        fewest = np.fmin.reduce(counts, axis=None) if counts.size else 0  # np.nanmin, without its all-NaN check
        while profile.shape[2] > MIN_BINS and profile.shape[2] % 2 == 0 and fewest / profile.shape[2] < MIN_PER_BIN:
            profile, ref_profile = _halve(profile), _halve(ref_profile)  # sparse curves: wider bins
        bins = profile.shape[2]
        sparse = counts / bins < MIN_PER_BIN
        with quiet_nan():
            rate_hz = group.count / np.maximum(group.duration_ms[:, None], 1) * 1000.0
            diff = profile - ref_profile[None]
            diff = diff - _nanmean_bins(diff)[..., None]
            rms = np.sqrt(_nanmean_bins(diff * diff))
            scale = np.maximum(
                np.nanmax(ref_profile, axis=1) - np.nanmin(ref_profile, axis=1), floors_of(self.floors, group.channels)
            )
            relative = rms / scale[None]
            sigma = np.sqrt(np.square(group.rough / WHITE_NOISE_ROUGHNESS) + np.square(ref_rough[None] / WHITE_NOISE_ROUGHNESS))
            per_bin = np.maximum(1.0, counts / bins)
            z = rms / np.maximum(sigma / np.sqrt(per_bin), 1e-12)
            profile_score = np.where(sparse, np.nan, np.fmin(z / self.z_threshold, relative / self.threshold))
            rough = group.rough / ref_rough[None]
            ignored = parameter_mask(self.rough_ignore, group.channels)
            rough[:, ignored] = np.nan
            rough[rate_hz < self.min_rate_hz] = np.nan
            score = np.fmax(profile_score, rough / self.rough_factor)
        return Verdicts(
            score,
            score > 1.0,  # np.nan_to_num(score) > 1: NaN is not anomalous
            {"profile_residual": relative, "profile_z": z, "rough_ratio": rough},
            cut=1.0,
        )


def _nanmean_bins(x: np.ndarray) -> np.ndarray:
    """``np.nanmean`` over the last axis, bit for bit (the same sums of the same contiguous
    copy), without its overhead and warnings."""
    nan = np.isnan(x)
    return np.where(nan, 0.0, x).sum(axis=-1) / (~nan).sum(axis=-1, dtype=np.intp)


def _halve(profile: np.ndarray) -> np.ndarray:
    """Merge neighbouring bins in pairs (the mean of the two, NaN only where both are): the
    ``np.nanmean`` of each pair, bit for bit (its sum of two zeros is +0), without its overhead."""
    a, b = profile[..., 0::2], profile[..., 1::2]
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    with np.errstate(all="ignore"):  # silent, as np.nanmean was in quiet_nan
        total = np.where(nan_a, 0.0, a) + np.where(nan_b, 0.0, b)
        total += 0.0
        return total / (2 - nan_a.astype(np.intp) - nan_b)


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [ShapeResidual]
