"""Each execution's duration against its PM_idx's (or, early in a run, its PM_id's) reference."""

from __future__ import annotations

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import Detector, PMGroup, Population, Verdicts, above, check_number, nan_median, quiet_nan


class DurationResidual(Detector):
    """(|duration − reference| − resolution) / reference, anomalous above ``threshold``.

    The reference is the PM_id's history median (the same command in earlier runs) when it
    holds at least ``min_history`` executions — a commanded motion lasts the same from run to
    run, and a run full of stops cannot bias it — else the median duration (lower middle) of
    the run's INFO-only executions when there are at least ``min_run``. The resolution is
    one sampling period (an execution's duration over its samples): a difference smaller than
    that is measurement, not evidence (at 1 Hz a cycle lasts 24 or 25 samples for nothing). It
    catches a rushed or stretched execution, a stop-and-go and an interruption, which leave
    the mean almost unchanged."""

    name = "duration_residual"
    label = "duration"
    description = "execution time against the median execution time of the motion"

    def __init__(self, threshold: float = 0.10, min_run: int = 3, min_history: int = 5) -> None:
        check_number("threshold", threshold, above=0)
        check_number("min_run", min_run, at_least=1, integer=True)
        check_number("min_history", min_history, at_least=1, integer=True)
        self.threshold, self.min_run, self.min_history = threshold, min_run, min_history

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        d = group.duration_ms.astype(float)
        trusted = np.sort(d[group.info_only])
        if group.history is not None and group.history.n >= self.min_history:
            reference = group.history.duration_median
        elif len(trusted) >= self.min_run:
            reference = trusted[(len(trusted) - 1) // 2]
        else:
            reference = np.nan
        with quiet_nan():
            samples = np.nanmax(group.count, axis=1) if group.count.size else np.full(len(d), np.nan)
            period = nan_median(d / samples) if np.isfinite(samples).any() else 0.0
            excess = np.maximum(np.abs(d - reference) - np.nan_to_num(period), 0.0)
            relative = excess / reference if reference and reference > 0 else np.full(len(d), np.nan)
        relative = np.where(group.truncated, np.nan, relative)  # a cut-off execution has no duration to judge
        return Verdicts(
            relative,
            above(relative, self.threshold),
            {"duration_ms": d, "reference_ms": np.full(len(d), reference)},
            cut=self.threshold,
        )


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [DurationResidual]
