"""Which detectors' verdicts the outputs show, by the role each detector declares (``role``).

The core names no detector: a combined verdict (``role = "verdict"``) gives the alerts when it
runs; without one, every detector no other one requires does. A filter's candidates
(``"filter"``, the paper's variance filter) are a table of their own, not anomalies; a baseline
(``"baseline"``, the paper's static window) is shown on request.
"""

from __future__ import annotations

from collections.abc import Sequence

from pmwatch.detect.base import Detector, StreamDetector

ROLES = ("detector", "verdict", "filter", "baseline")


def of_role(detectors: Sequence[Detector | StreamDetector], role: str) -> list[str]:
    """The names of ``detectors`` of ``role``, in their order."""
    return [d.name for d in detectors if d.role == role]


def headline(detectors: Sequence[Detector | StreamDetector], selected: Sequence[str] = ()) -> list[str]:
    """Whose anomalies are the alerts: those ``selected`` (``--detector``) but filters; else the
    combined verdicts if any runs, else every PM detector that no other one requires (and that
    is neither a filter nor a baseline)."""
    if selected:
        return [d.name for d in detectors if d.name in selected and d.role != "filter"]
    verdicts = of_role(detectors, "verdict")
    if verdicts:
        return verdicts
    required = {name for d in detectors for name in getattr(d, "requires", ())}
    return [d.name for d in detectors if isinstance(d, Detector) and d.role == "detector" and d.name not in required]


def reported(detectors: Sequence[Detector | StreamDetector], selected: Sequence[str] = (), every: bool = False) -> set[str]:
    """Whose anomalies a report lists: the :func:`headline` ones, or with ``every``
    (``--all-detectors``) every detector's but a filter's, whose candidates are no anomalies."""
    if every:
        return {d.name for d in detectors if d.role != "filter"}
    return set(headline(detectors, selected))


def relative_threshold(detectors: Sequence[Detector | StreamDetector]) -> float | None:
    """The paper's relative threshold the run uses (``--threshold``): that of the last PM detector
    in dependency order that declares one (the one whose verdicts use it last), else a stream
    detector's."""
    for d in [
        *reversed([d for d in detectors if isinstance(d, Detector)]),
        *[d for d in detectors if not isinstance(d, Detector)],
    ]:
        if d.relative_threshold is not None:
            return float(getattr(d, d.relative_threshold))
    return None
