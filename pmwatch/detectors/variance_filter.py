"""The paper's variance filter (SPEC §4 step 4): PM_idx whose residuals spread the most."""

from __future__ import annotations

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import Detector, PMGroup, Population, Verdicts, check_number


def residual_spread(group: PMGroup) -> np.ndarray:
    """σ of the motion residuals of a PM_idx per channel (population σ); NaN below 2 residuals."""
    mr = group.results["median_residual"].details["residual"]
    valid = ~np.isnan(mr)
    n = valid.sum(axis=0)
    x = np.where(valid, mr, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = x.sum(axis=0) / n
        var = np.where(valid, (x - mean) ** 2, 0.0).sum(axis=0) / n
    return np.where(n >= 2, np.sqrt(var), np.nan)


class VarianceFilter(Detector):
    """A PM_idx is a candidate on a channel when σ(MR) is in the top ``variance_top`` fraction of
    all PM_idx of the device on that channel (ceil; σ = 0 never is). Every execution of a
    candidate PM_idx is flagged; the score is σ. With fewer than ``min_groups`` PM_idx on a
    channel the top fraction filters nothing (the top 10 % of two runs is one whole run), so
    none is a candidate there yet and its executions are not judged by this filter."""

    name = "variance_filter"
    label = "variance"
    role = "filter"
    description = "PM_idx with the largest spread of motion residuals (paper step 4)"
    requires = ("median_residual",)
    population = True

    def __init__(self, variance_top: float = 0.10, min_groups: int = 10) -> None:
        check_number("variance_top", variance_top, above=0, at_most=1)
        check_number("min_groups", min_groups, at_least=1, integer=True)
        self.variance_top, self.min_groups = variance_top, min_groups

    def measure(self, group: PMGroup) -> np.ndarray:
        return residual_spread(group)

    def _cut(self, population: Population | None, width: int) -> np.ndarray:
        """Per channel the σ a candidate needs (NaN: too few PM_idx to filter)."""
        if population is None:
            return np.full(width, np.nan)
        cut = population.top_cut(self.variance_top)[:width]
        groups = (~np.isnan(population.values[:, :width])).sum(axis=0)
        return np.where(groups >= self.min_groups, cut, np.nan)

    def summary(self, population: Population) -> np.ndarray:
        return self._cut(population, population.values.shape[1])

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        sigma = residual_spread(group)
        cut = self._cut(population, len(sigma))
        candidate = np.nan_to_num(sigma, nan=-1.0) >= np.nan_to_num(cut, nan=np.inf)
        n = len(group)
        score = np.where(np.isnan(cut), np.nan, sigma)
        return Verdicts(
            np.broadcast_to(score, (n, len(sigma))),
            np.broadcast_to(candidate, (n, len(sigma))),
            {"sigma": np.broadcast_to(sigma, (n, len(sigma))), "cut": np.broadcast_to(cut, (n, len(cut)))},
        )


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [VarianceFilter]
