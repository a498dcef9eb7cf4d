"""The combined verdict: one answer per execution from several detectors."""

from __future__ import annotations

from typing import Any

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import Detector, PMGroup, Population, Verdicts, above, check_number, quiet_nan

DEFAULT_COMPONENTS = ("pm_method", "history_residual", "duration_residual", "shape_residual", "spread_residual")
MODES = ("any", "calibrated")


class Verdict(Detector):
    """Combines ``components`` (detectors whose verdicts give a ``cut``) into one verdict per
    execution.

    - ``mode = "any"``: anomalous when any component says so at its own threshold; the score is
      the largest component score over its cut (above 1: anomalous).
    - ``mode = "calibrated"``: each component's scores are divided by their ``quantile`` over
      the executions of the device that saw only INFO records (normal executions), so that a
      threshold means the same false-alarm rate for every component; anomalous when the largest
      calibrated score exceeds ``margin``.

    ``details["reason"]`` is the index (in ``components``) of the component behind the score."""

    name = "verdict"
    role = "verdict"
    description = "one verdict per execution, combining the detectors' (any, or calibrated on normal executions)"
    population = True

    def __init__(
        self,
        components: list[str] | tuple[str, ...] = DEFAULT_COMPONENTS,
        mode: str = "any",
        quantile: float = 0.995,
        margin: float = 1.0,
    ) -> None:
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        check_number("quantile", quantile, above=0, below=1)
        check_number("margin", margin, above=0)
        if not components:
            raise ValueError("components must name at least one detector")
        self.components, self.mode, self.quantile, self.margin = list(components), mode, quantile, margin

    @property
    def requires(self) -> tuple[str, ...]:  # type: ignore[override]  # the base's class attribute: here the components chosen
        return tuple(self.components)

    def _normalised(self, group: PMGroup) -> np.ndarray:
        """(n, components) scores, each over its detector's cut (NaN: not judged)."""
        out = np.full((len(group), len(self.components)), np.nan)
        for k, name in enumerate(self.components):
            v = group.results[name]
            score = v.pmi_score()
            out[:, k] = score / v.cut if v.cut else np.where(v.pmi_anomalous(), 2.0, np.where(np.isnan(score), np.nan, 0.0))
        return out

    def measure(self, group: PMGroup) -> np.ndarray:
        scores = self._normalised(group)
        return scores[group.info_only] if self.mode == "calibrated" else np.zeros((0, len(self.components)))

    def summary(self, population: Population) -> np.ndarray:
        return self._scales(population) if self.mode == "calibrated" else np.zeros(0)

    def _scales(self, population: Population) -> np.ndarray:
        values = population.values
        with quiet_nan():  # all-NaN columns: components never judged
            q = np.nanquantile(values, self.quantile, axis=0) if len(values) else np.full(len(self.components), np.nan)
        return np.where(np.isnan(q) | (q <= 0), 1.0, q)

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        scores = self._normalised(group)
        if self.mode == "calibrated" and population is not None:
            scores = scores / self._scales(population)[None, :]
            cut = self.margin
        else:
            cut = 1.0
        judged = ~np.isnan(scores).all(axis=1)
        ranked = np.where(np.isnan(scores), -np.inf, scores)
        best = np.where(judged, np.nanmax(ranked, axis=1), np.nan)
        reason = np.where(judged, np.argmax(ranked, axis=1), -1)  # np.nanargmax's, as nothing is NaN
        if self.mode == "any":
            flags = np.zeros(len(group), dtype=bool)
            for name in self.components:
                flags |= group.results[name].pmi_anomalous()
        else:
            flags = above(best, cut)
        details: dict[str, Any] = {"reason": reason.astype(float)}
        for k, name in enumerate(self.components):
            details[f"{name}_score"] = scores[:, k]
        return Verdicts(best, flags, details, cut=cut)


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [Verdict]
