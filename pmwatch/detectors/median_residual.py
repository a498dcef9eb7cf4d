"""The paper's median residual (SPEC §4 steps 1–3): each execution against its PM_idx's median one."""

from __future__ import annotations

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import Detector, PMGroup, Population, Verdicts, check_number, floors_of


def representative(group: PMGroup) -> tuple[np.ndarray, np.ndarray]:
    """Per channel, the row of the representative execution and its E_PMI (-1, NaN if none).

    Among the executions whose section saw only INFO records, the one whose E_PMI is the median;
    for an even count the lower middle one, so that it is a real execution. Ties keep PMI order.
    """
    e = np.where(group.info_only[:, None], group.mean, np.nan)
    order = np.argsort(e, axis=0, kind="stable")  # NaN sort last
    k = (~np.isnan(e)).sum(axis=0)
    pick = np.where(k > 0, (k - 1) // 2, 0)
    rows = order[pick, np.arange(e.shape[1])]
    rows = np.where(k > 0, rows, -1)
    e_rep = np.where(k > 0, group.mean[np.maximum(rows, 0), np.arange(e.shape[1])], np.nan)
    return rows, e_rep


class MedianResidual(Detector):
    """Motion residual MR = E_PMI − E_rep, relative to max(|E_rep|, floor); anomalous above
    ``threshold`` (this is the paper's residual alone, without the variance filter)."""

    name = "median_residual"
    label = "median"
    relative_threshold = "threshold"
    description = "execution mean against the median execution of its PM_idx (paper Eq. 1-3)"

    def __init__(self, threshold: float = 0.15, floors: dict[str, float] | None = None) -> None:
        check_number("threshold", threshold, above=0)
        self.threshold = threshold
        self.floors = dict(floors or {})

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        rows, e_rep = representative(group)
        residual = group.mean - e_rep[None, :]
        scale = np.maximum(np.abs(e_rep), floors_of(self.floors, group.channels))
        with np.errstate(invalid="ignore", divide="ignore"):
            relative = np.abs(residual) / scale[None, :]
        anomalous = np.nan_to_num(relative, nan=0.0) > self.threshold
        rep_pmi = np.where(rows >= 0, group.pmi_idx[np.maximum(rows, 0)], -1)
        n = len(group)
        return Verdicts(
            relative,
            anomalous,
            {
                "e_pmi": group.mean,
                "e_rep": np.broadcast_to(e_rep, (n, len(e_rep))),
                "rep_pmi_idx": np.broadcast_to(rep_pmi, (n, len(rep_pmi))),
                "residual": residual,
                "relative_residual": relative,
            },
            cut=self.threshold,
        )


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [MedianResidual]
