"""Each execution against its PM_id's history: the same motion in earlier program runs."""

from __future__ import annotations

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import MAD_TO_SIGMA, Detector, PMGroup, Population, Verdicts, above, check_number, floors_of, parameter_mask


class HistoryResidual(Detector):
    """Robust z-score of E_PMI against the PM_id's reference from earlier runs (median and MAD
    of its last INFO-only executions): |E_PMI − median| / max(1.4826·MAD, ``min_spread`` ·
    max(|median|, floor)). It judges the first execution of a run at once, sees an overload that
    lasts a whole run (which a comparison within the run cannot) and, run after run, drift. A
    new program version is a new PM_id and starts without history (not judged). Parameters in
    ``ignore`` (slow ones such as temperature, which drift between runs by nature) keep their
    drift in the details but are not judged."""

    name = "history_residual"
    label = "history"
    description = "execution mean against the same motion in earlier program runs (median/MAD)"

    def __init__(
        self,
        threshold: float = 6.0,
        min_spread: float = 0.02,
        min_history: int = 5,
        ignore: list[str] | tuple[str, ...] = ("temperature",),
        floors: dict[str, float] | None = None,
    ) -> None:
        check_number("threshold", threshold, above=0)
        check_number("min_spread", min_spread, above=0)
        check_number("min_history", min_history, at_least=1, integer=True)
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
        return Verdicts(
            score,
            above(score, self.threshold),
            {"e_pmi": group.mean, "history_median": np.broadcast_to(median, (n, c)), "drift": drift},
            cut=self.threshold,
        )


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [HistoryResidual]
