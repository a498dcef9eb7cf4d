"""Each execution against its PM_id's history: the same motion in earlier program runs."""

from __future__ import annotations

import numpy as np

from pmwatch.detect.base import Detector, Population, Verdicts, above, floors_of, parameter_mask
from pmwatch.detect.group import PMGroup
from pmwatch.hookspecs import hookimpl

MAD_TO_SIGMA = 1.4826


class HistoryResidual(Detector):
    """Robust z-score of E_PMI against the PM_id's reference from earlier runs (median and MAD
    of its last INFO-only executions): |E_PMI − median| / max(1.4826·MAD, ``min_spread`` ·
    max(|median|, floor)). It judges the first execution of a run at once, sees an overload that
    lasts a whole run (which a comparison within the run cannot) and, run after run, drift. A
    new program version is a new PM_id and starts without history (not judged). Parameters in
    ``ignore`` (slow ones such as temperature, which drift between runs by nature) keep their
    drift in the details but are not judged."""

    name = "history_residual"
    description = "execution mean against the same motion in earlier program runs (median/MAD)"

    def __init__(self, threshold: float = 6.0, min_spread: float = 0.02, min_history: int = 5,
                 ignore: list[str] | tuple[str, ...] = ("temperature",), floors: dict[str, float] | None = None) -> None:
        if threshold <= 0 or min_spread <= 0 or min_history < 1:
            raise ValueError("threshold and min_spread must be positive, min_history at least 1")
        self.threshold, self.min_spread, self.min_history = threshold, min_spread, min_history
        self.ignore = list(ignore)
        self.floors = dict(floors or {})

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        n, c = group.mean.shape
        h = group.history
        if h is None or h.n < self.min_history:
            nan = np.full((n, c), np.nan)
            return Verdicts(nan, np.zeros((n, c), bool), {"drift": nan}, cut=self.threshold)
        median, mad = h.mean_median[:c], h.mean_mad[:c]
        level = np.maximum(np.abs(median), floors_of(self.floors, group.channels))
        scale = np.maximum(MAD_TO_SIGMA * mad, self.min_spread * level)
        with np.errstate(invalid="ignore", divide="ignore"):
            drift = (group.mean - median) / scale
        score = np.abs(drift)
        score[:, parameter_mask(self.ignore, group.channels)] = np.nan
        return Verdicts(score, above(score, self.threshold),
                        {"e_pmi": group.mean, "history_median": np.broadcast_to(median, (n, c)), "drift": drift}, cut=self.threshold)


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [HistoryResidual]


@hookimpl
def pmwatch_config_defaults() -> dict:
    return {"detectors": {"history_residual": {"threshold": 6.0, "min_spread": 0.02, "min_history": 5, "ignore": ["temperature"]}}}
