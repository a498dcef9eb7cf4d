"""Each execution's spread per channel against the reference's: the amplitude the mean hides."""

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
    log_spread,
    nan_median,
    parameter_mask,
    quiet_nan,
)


class SpreadResidual(Detector):
    """How far the pattern of an execution's spreads (the standard deviation of each channel's
    samples over the execution) lies from the usual one.

    Spreads are compared as log ratios: per channel, z = |log s − median log s| / max(1.4826 ·
    MAD, ``min_spread``), the median and MAD taken over the run's INFO-only executions when
    there are at least ``min_run``, else over the PM_id's history. The score is the root mean
    square of z over the judged channels (parameters in ``ignore``, slow ones such as
    temperature, are left out): the evidence of all joints at once, so that a lost payload —
    which lowers the current swing of several joints a little each — stands out, and so that
    one noisy channel does not. Anomalous above ``threshold``.

    It needs only a few samples per execution, so it sees at 1 Hz what the shape detector
    cannot resolve: a lost grip or a heavier payload (the current swing), a vibration (more
    spread), a rushed or truncated motion (the speed swing). ``details`` name the channel with
    the largest z (an index into the group's channels), its z and its spread over the usual."""

    name = "spread_residual"
    label = "spread"
    description = "spread of each channel over the execution against the usual spread (RMS of robust z)"

    def __init__(
        self,
        threshold: float = 3.0,
        min_spread: float = 0.10,
        min_run: int = 3,
        min_history: int = 5,
        ignore: list[str] | tuple[str, ...] = ("temperature",),
    ) -> None:
        check_number("threshold", threshold, above=0)
        check_number("min_spread", min_spread, above=0)
        check_number("min_run", min_run, at_least=1, integer=True)
        check_number("min_history", min_history, at_least=1, integer=True)
        self.threshold, self.min_spread, self.min_run, self.min_history = threshold, min_spread, min_run, min_history
        self.ignore = list(ignore)

    def _reference(self, group: PMGroup, spreads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per channel, the median and MAD of the log spread (NaN when there is no reference)."""
        c = spreads.shape[1]
        trusted = spreads[group.info_only]
        with quiet_nan():
            if len(trusted) >= self.min_run:
                median = nan_median(trusted)
                return median, nan_median(np.abs(trusted - median))
        h = group.history
        if h is not None and h.n >= self.min_history and h.spread_median.shape[0] >= c:
            return h.spread_median[:c], h.spread_mad[:c]
        return np.full(c, np.nan), np.full(c, np.nan)

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        if not group.channels:  # no sensing log (yet): no spread to judge
            nothing = np.full(len(group), np.nan)
            return Verdicts(
                nothing,
                np.zeros(len(group), bool),
                {"channel": nothing, "spread_ratio": nothing, "spread_z": nothing},
                cut=self.threshold,
            )
        counted = group.count >= 2  # a spread needs two samples
        spreads = np.where(counted, log_spread(np.nan_to_num(group.std)), np.nan)
        median, mad = self._reference(group, spreads)
        with quiet_nan():
            z = np.abs(spreads - median) / np.maximum(MAD_TO_SIGMA * mad, self.min_spread)
            z[:, parameter_mask(self.ignore, group.channels)] = np.nan
            judged = ~np.isnan(z).all(axis=1)
            score = np.where(judged, np.sqrt(np.nanmean(z * z, axis=1)), np.nan)
            strongest = np.where(judged, np.argmax(np.nan_to_num(z, nan=-1.0), axis=1), -1)
            rows = np.arange(len(z))
            ratio = np.where(judged, np.exp(spreads[rows, strongest] - median[strongest]), np.nan)
        details = {
            "channel": strongest.astype(float),
            "spread_ratio": ratio,
            "spread_z": np.where(judged, z[rows, strongest], np.nan),
        }
        return Verdicts(score, above(score, self.threshold), details, cut=self.threshold)


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [SpreadResidual]
