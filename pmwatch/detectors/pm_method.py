"""The paper's PMI verdict (SPEC §4 step 5): the median residual inside a candidate PM_idx."""

from __future__ import annotations

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import POSE_JOINT, Detector, ParameterError, PMGroup, Population, Verdicts, check_number


class PMMethod(Detector):
    """Anomalous where the relative residual exceeds ``threshold`` (or the parameter's entry in
    ``thresholds``, e.g. ``{"current": 0.25}``) in a PM_idx the variance filter made a candidate.
    Score: min(relative / threshold, σ / cut): anomalous executions score at least 1, and the
    score grows with the weaker of the two tests. The pose channels (the tool's position) are
    left out, as the paper leaves position out of its analysis (§VI-C), unless ``include_pose``."""

    name = "pm_method"
    label = "paper"
    relative_threshold = "threshold"
    description = "relative residual above the threshold in a candidate PM_idx (paper step 5)"
    requires = ("median_residual", "variance_filter")

    def __init__(self, threshold: float = 0.15, thresholds: dict[str, float] | None = None, include_pose: bool = False) -> None:
        check_number("threshold", threshold, above=0)
        if not isinstance(include_pose, bool):
            raise ParameterError(f"include_pose must be true or false, not {include_pose!r}")
        self.threshold = threshold
        self.include_pose = include_pose
        self.thresholds = dict(thresholds or {})
        for parameter, value in self.thresholds.items():
            check_number(f"thresholds.{parameter}", value, above=0)

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        mr = group.results["median_residual"]
        vf = group.results["variance_filter"]
        relative = mr.details["relative_residual"]
        sigma, cut = vf.details["sigma"], vf.details["cut"]
        limit = np.array([float(self.thresholds.get(p, self.threshold)) for _, p in group.channels])
        with np.errstate(invalid="ignore", divide="ignore"):
            # no cut (too few PM_idx to filter): not judged; an infinite cut: no candidate at all
            spread = np.where(np.isnan(cut), np.nan, np.where(np.isinf(cut), 0.0, sigma / cut))
            score = np.fmin(relative / limit, spread)
            score = np.where(np.isnan(spread), np.nan, score)
        anomalous = (np.nan_to_num(relative, nan=0.0) > limit) & vf.anomalous
        if not self.include_pose:
            pose = np.array([joint == POSE_JOINT for joint, _ in group.channels], dtype=bool)
            score = np.where(pose, np.nan, score)
            anomalous = anomalous & ~pose
        return Verdicts(score, anomalous, dict(mr.details, sigma=sigma), cut=1.0)


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [PMMethod]
