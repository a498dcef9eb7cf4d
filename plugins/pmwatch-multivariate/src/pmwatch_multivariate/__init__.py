"""pmwatch-multivariate: a pmwatch detector that judges every channel of a motion execution at once.

Written only against pmwatch's public plugin API (``pmwatch.hookimpl`` and ``pmwatch.detect``).
Within one PM_idx, every feature of an execution — each channel's mean (E_PMI) and spread (σ), and
the execution's duration — is standardised robustly against the executions whose section saw only
INFO records (median and MAD, the MAD never below ``min_spread`` of the feature's level), and the
execution is scored by the root mean square of those z-scores. Small deviations on many channels
add up, and so do faults that leave the means alone (a vibration raises σ, a rushed or stretched
motion changes the duration).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np
import pmwatch
from pmwatch.detect import MAD_TO_SIGMA, Detector, PMGroup, Population, Verdicts, floors_of

__version__ = "0.1.0"

FEATURES = ("mean", "std", "duration")
DURATION_FLOOR_MS = 1.0


class Multivariate(Detector):
    """Robust RMS distance of an execution's features from the median execution of its PM_idx.

    For each feature f (``features`` of every channel; the duration is one more feature), over the
    reference executions R (``info_only``; at least ``min_reference`` with a value, else f is not
    used): med_f = median_R, scale_f = max(1.4826 · MAD_R, ``min_spread`` · max(|med_f|, floor_f)),
    z_f = (x_f − med_f) / scale_f. Score: sqrt(mean_f z_f²) over the features the execution has
    (a truncated execution has no duration); NaN when it has none. Anomalous above ``threshold``.
    ``floors`` are per-parameter levels (the configuration's ``[floors]`` table; 1 ms for the
    duration).
    """

    name = "multivariate"
    description = "robust RMS z-score of all channel means, spreads and the duration against the PM_idx's median"
    version = __version__

    def __init__(
        self,
        threshold: float = 1.5,
        min_spread: float = 0.02,
        min_reference: int = 3,
        features: Iterable[str] = FEATURES,
        floors: Mapping[str, float] | None = None,
    ) -> None:
        self.threshold = threshold
        self.min_spread = min_spread
        self.min_reference = min_reference
        self.features = (features,) if isinstance(features, str) else tuple(features)
        self.floors = dict(floors or {})
        unknown = [f for f in self.features if f not in FEATURES]
        if unknown or not self.features or len(set(self.features)) != len(self.features):
            raise ValueError(f"features must be distinct names among {', '.join(FEATURES)}, got {list(self.features)}")
        if not threshold > 0 or not min_spread > 0:
            raise ValueError(f"threshold and min_spread must be positive, got {threshold} and {min_spread}")
        if min_reference < 3:
            raise ValueError(f"min_reference must be at least 3, got {min_reference}")

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        n, c = len(group), len(group.channels)
        level = floors_of(self.floors, group.channels)  # per channel, the floor of its parameter
        duration = np.where(group.truncated, np.nan, group.duration_ms.astype(float))  # no END, no duration
        values = {"mean": group.mean, "std": group.std, "duration": duration[:, None]}
        blocks, owner, feature = [], [], []
        for k, name in enumerate(self.features):
            floor = np.array([DURATION_FLOOR_MS]) if name == "duration" else level
            blocks.append(self._standardise(values[name], floor, group.info_only))
            owner += [-1] if name == "duration" else list(range(c))
            feature += [k] * blocks[-1].shape[1]
        if not owner:  # no channel and no duration: one column that is never judged
            blocks, owner, feature = [np.full((n, 1), np.nan)], [-1], [-1]
        z = np.concatenate(blocks, axis=1)
        judged = ~np.isnan(z)
        used = judged.sum(axis=1)
        squares = np.where(judged, z * z, 0.0)
        total = squares.sum(axis=1)
        top, rows = squares.argmax(axis=1), np.arange(n)
        with np.errstate(invalid="ignore", divide="ignore"):
            score = np.where(used > 0, np.sqrt(total / np.maximum(used, 1)), np.nan)
            share = np.where(total > 0, squares[rows, top] / total, 0.0)
        judgeable = used > 0
        return Verdicts(
            score,
            np.nan_to_num(score, nan=0.0) > self.threshold,
            {
                "top_channel": np.where(judgeable, np.asarray(owner, dtype=np.int64)[top], -1),
                "top_feature": np.where(judgeable, np.asarray(feature, dtype=np.int64)[top], -1),
                "top_z": np.where(judgeable, z[rows, top], np.nan),
                "top_share": np.where(judgeable, share, np.nan),
                "n_features": used,
            },
        )

    def _standardise(self, x: np.ndarray, floor: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """Robust z-scores of the columns of ``x`` against its ``reference`` rows (NaN where unusable)."""
        ref = np.where(reference[:, None], x, np.nan)
        cols = np.flatnonzero((~np.isnan(ref)).sum(axis=0) >= self.min_reference)
        z = np.full(x.shape, np.nan)
        if len(cols):
            med = np.nanmedian(ref[:, cols], axis=0)
            mad = MAD_TO_SIGMA * np.nanmedian(np.abs(ref[:, cols] - med), axis=0)
            scale = np.maximum(mad, self.min_spread * np.maximum(np.abs(med), floor[cols]))
            with np.errstate(invalid="ignore", divide="ignore"):
                z[:, cols] = np.where(scale > 0, (x[:, cols] - med) / scale, np.nan)
        return z


@pmwatch.hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [Multivariate]
