"""The combined verdict: one answer per execution from several detectors."""

from __future__ import annotations

from typing import Any

import numpy as np

from pmwatch import hookimpl
from pmwatch.detect import Detector, PMGroup, Population, Verdicts, above, check_number, nan_median, quiet_nan

DEFAULT_COMPONENTS = (
    "pm_method",
    "history_residual",
    "duration_residual",
    "shape_residual",
    "spread_residual",
    "feature_residual",
)
MODES = ("pvalue", "any", "calibrated")
#: The parameter of a joint's angle, read for the start and end poses that link a consequence
#: to its cause; joints 1..JOINTS.
POSE_PARAMETER, JOINTS = "angle", 6
#: A consequence follows its cause by at most this many PMIs (a held gripper command may sit
#: between an interrupted move and the next move), and starts at least MIN_OFFSET (rad, norm
#: over the joints) off its usual start.
LINK_BACK, MIN_OFFSET = 3, 0.01
#: The tail probabilities of the body's two quantiles, which anchor each component's tail.
BODY = (0.5, 0.1)


class Verdict(Detector):
    """Combines ``components`` (detectors whose verdicts give a ``cut``) into one verdict per
    execution.

    - ``mode = "pvalue"`` (the default): each component's score (over its cut) becomes a tail
      probability p_k against its reference, the device's executions that saw only INFO
      records and that no component flags at its own cut: the median q50 and the 90th percentile q90 of their scores anchor a Pareto tail,
      p_k = 0.1 · (s / q90)^−a with a = ln 5 / ln(q90 / q50) (so p_k = 0.5 at q50, 0.1 at q90),
      at most 1. A component whose normal scores have no spread (q50 = 0 or q90 = q50) keeps its
      own cut: p_k = α / K / s. The execution's p-value is Bonferroni's, p = min(1, K · min_k p_k)
      over the K components that judged it, and it is anomalous when p ≤ α = ``false_alarm``: a
      normal execution is flagged with probability at most α — or when a component named in ``keep``
      (none by default; ``["pm_method"]`` puts the paper's method at the operator's threshold into
      the verdict, with its false alarms) calls it anomalous at its own cut. The score is −log10 p (cut −log10 α), at least the kept
      component's score over its cut times that cut where it flags. The quantiles are kept to
      two significant digits, so that they settle.
    - ``mode = "any"``: anomalous when any component says so at its own threshold; the score is
      the largest component score over its cut (above 1: anomalous).
    - ``mode = "calibrated"``: each component's scores are divided by their ``quantile`` over
      the executions of the device that saw only INFO records (normal executions), so that a
      threshold means the same false-alarm rate for every component; anomalous when the largest
      calibrated score exceeds ``margin``.

    ``details["reason"]`` is the index (in ``components``) of the component behind the score."""

    name = "verdict"
    role = "verdict"
    description = "one verdict per execution, combining the detectors' (Bonferroni of tail probabilities, any, or calibrated)"
    population = True

    def __init__(
        self,
        components: list[str] | tuple[str, ...] = DEFAULT_COMPONENTS,
        mode: str = "pvalue",
        false_alarm: float = 0.01,
        keep: list[str] | tuple[str, ...] = (),
        quantile: float = 0.995,
        margin: float = 1.0,
    ) -> None:
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        check_number("false_alarm", false_alarm, above=0, below=1)
        check_number("quantile", quantile, above=0, below=1)
        check_number("margin", margin, above=0)
        if not components:
            raise ValueError("components must name at least one detector")
        self.components, self.mode, self.quantile, self.margin = list(components), mode, quantile, margin
        self.false_alarm = false_alarm
        self.keep = list(keep)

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
        if self.mode == "calibrated":
            return scores[group.info_only]
        if self.mode == "any":
            return np.zeros((0, len(self.components)))
        # pvalue: the reference (kind 0), and what may cause a later execution's fault (kind 1)
        width = len(self.components) + 3 + JOINTS
        over = np.nan_to_num(scores, nan=0.0).max(axis=1, initial=0.0) > 1.0  # over some component's own cut
        clean = group.info_only & ~over
        reference = np.full((int(clean.sum()), width), np.nan)
        reference[:, 0], reference[:, 1 : len(self.components) + 1] = 0.0, scores[clean]
        kept = self._kept(group)
        suspect = np.flatnonzero(over | kept)
        ends = pose_at(group, last=True)[suspect]
        where = np.column_stack([group.pmi_idx[suspect], np.full(len(suspect), group.context.program_idx)])
        causes = np.hstack([1.0 + kept[suspect, None], scores[suspect], where, ends])  # kind 2: a kept component's
        return np.vstack([reference, causes]) if len(causes) else reference

    def summary(self, population: Population) -> np.ndarray:
        if self.mode == "pvalue":
            body = self._body(population)
            return np.concatenate([body.ravel(), self._causes(population, body).ravel()])
        return self._scales(population) if self.mode == "calibrated" else np.zeros(0)

    def _body(self, population: Population) -> np.ndarray:
        """(2, components): the median and the 90th percentile of each component's scores over
        the reference, to two significant digits (NaN: no reference)."""
        k = len(self.components)
        rows = population.values
        values: np.ndarray = rows[rows[:, 0] == 0, 1 : k + 1] if rows.shape[1] > k else np.zeros((0, k))
        if not len(values):
            return np.full((2, k), np.nan)
        with quiet_nan():  # all-NaN columns: components never judged
            q = np.nanquantile(values, [1 - BODY[0], 1 - BODY[1]], axis=0)
        out: np.ndarray = np.array([[float(f"{x:.2g}") for x in row] for row in q])
        return out

    def _pvalues(self, scores: np.ndarray, body: np.ndarray) -> np.ndarray:
        """(n, components) tail probabilities of the scores (over their cuts) against ``body``."""
        q50, q90 = body
        k = len(self.components)
        with quiet_nan():
            spread = (q50 > 0) & (q90 > q50)
            a = np.where(spread, np.log(BODY[0] / BODY[1]) / np.log(np.where(spread, q90 / q50, 2.0)), np.nan)
            tail = BODY[1] * (np.maximum(scores, 0.0) / np.where(spread, q90, 1.0)) ** -a
            own = self.false_alarm / k / np.maximum(scores, 0.0)
            p = np.where(spread, tail, own)
        out: np.ndarray = np.where(np.isnan(scores) | np.isnan(q90), np.nan, np.minimum(p, 1.0))
        return out

    def _kept(self, group: PMGroup) -> np.ndarray:
        """Per execution: whether a component of ``keep`` calls it anomalous at its own cut."""
        out = np.zeros(len(group), bool)
        for name in self._kept_names():
            out |= group.results[name].pmi_anomalous()
        return out

    def _kept_names(self) -> list[str]:
        """The components named in ``keep`` (others are not combined, so not kept)."""
        return [name for name in self.keep if name in self.components]

    def _combined(self, scores: np.ndarray, body: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per execution, Bonferroni's p-value (NaN: no component judged it), and the components'."""
        p = self._pvalues(scores, body)
        judged = ~np.isnan(p)
        count = judged.sum(axis=1)
        lowest = np.where(judged, p, 1.0).min(axis=1, initial=1.0)
        return np.where(count > 0, np.minimum(1.0, count * lowest), np.nan), p

    def _causes(self, population: Population, body: np.ndarray) -> np.ndarray:
        """(m, 2 + joints): pmi_idx, program_idx and end pose of the anomalous executions among the
        population's suspects, in PMI order."""
        k, width = len(self.components), len(self.components) + 3 + JOINTS
        values = population.values
        if values.shape[1] < width:
            return np.zeros((0, 2 + JOINTS))
        rows = values[values[:, 0] >= 1]
        combined, _ = self._combined(rows[:, 1 : k + 1], body)
        rows = rows[(np.nan_to_num(combined, nan=1.0) <= self.false_alarm) | (rows[:, 0] == 2), k + 1 : width]
        out: np.ndarray = rows[np.argsort(rows[:, 0], kind="stable")]
        return out

    def _follows(self, group: PMGroup, flags: np.ndarray, causes: np.ndarray) -> np.ndarray:
        """Per execution, the PMI_idx of the anomalous execution it is the consequence of (-1:
        none): an anomalous execution that starts off its usual start pose, nearer to where an
        anomalous execution at most ``LINK_BACK`` PMIs earlier in the same program run ended."""
        out = np.full(len(group), -1.0)
        if not len(causes) or not flags.any():
            return out
        starts = pose_at(group, last=False)
        usual = usual_start(group)
        same_run = causes[causes[:, 1] == group.context.program_idx] if len(causes) else causes
        for i in np.flatnonzero(flags):
            earlier = same_run[(same_run[:, 0] < group.pmi_idx[i]) & (same_run[:, 0] >= group.pmi_idx[i] - LINK_BACK)]
            if not len(earlier):
                continue
            cause = earlier[-1]
            end = cause[2:]
            both = ~np.isnan(starts[i]) & ~np.isnan(usual) & ~np.isnan(end)
            off = float(np.linalg.norm(starts[i, both] - usual[both]))
            if both.any() and off > MIN_OFFSET and np.linalg.norm(starts[i, both] - end[both]) < off / 2:
                out[i] = cause[0]
        return out

    def _scales(self, population: Population) -> np.ndarray:
        values = population.values
        with quiet_nan():  # all-NaN columns: components never judged
            q = np.nanquantile(values, self.quantile, axis=0) if len(values) else np.full(len(self.components), np.nan)
        return np.where(np.isnan(q) | (q <= 0), 1.0, q)

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        v = self._judge(group, population)
        if not group.truncated.any():
            return v
        # an interrupted execution is reported as such, never judged (see PMGroup)
        return Verdicts(np.where(group.truncated, np.nan, v.score), v.anomalous & ~group.truncated, v.details, cut=v.cut)

    def _judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        scores = self._normalised(group)
        if self.mode == "pvalue":
            return self._judge_pvalues(group, scores, population)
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

    def _judge_pvalues(self, group: PMGroup, scores: np.ndarray, population: Population | None) -> Verdicts:
        n, k = scores.shape
        body = self._body(population) if population is not None else np.full((2, k), np.nan)
        combined, p = self._combined(scores, body)
        judged = ~np.isnan(combined)
        reason = np.where(judged, np.argmin(np.where(np.isnan(p), np.inf, p), axis=1), -1)
        with quiet_nan():
            score = np.where(judged, -np.log10(np.maximum(combined, 1e-300)), np.nan)
        kept = self._kept(group)
        flags = np.asarray(np.nan_to_num(combined, nan=1.0) <= self.false_alarm) | kept
        cut = -float(np.log10(self.false_alarm))
        kept_score = np.nan_to_num(scores[:, [self.components.index(name) for name in self._kept_names()]], nan=0.0)
        score = np.where(kept, np.fmax(score, cut * kept_score.max(axis=1, initial=0.0)), score)
        causes = self._causes(population, body) if population is not None else np.zeros((0, 2 + JOINTS))
        details: dict[str, Any] = {
            "reason": reason.astype(float),
            "p_value": combined,
            "follows_pmi": self._follows(group, flags, causes),
        }
        for j, name in enumerate(self.components):
            details[f"{name}_score"] = scores[:, j]
            details[f"{name}_p"] = p[:, j]
        return Verdicts(score, flags, details, cut=cut)


def pose_at(group: PMGroup, last: bool) -> np.ndarray:
    """(n, JOINTS): each execution's first (or last) joint angles, the first (last) non-empty
    profile bin of each joint's angle channel (NaN where it has none)."""
    out = np.full((len(group), JOINTS), np.nan)
    profile = np.asarray(group.profile, np.float64)
    for c, (joint, parameter) in enumerate(group.channels):
        if parameter != POSE_PARAMETER or not 1 <= joint <= JOINTS or not profile.shape[2]:
            continue
        curve = profile[:, c, ::-1] if last else profile[:, c, :]
        seen = ~np.isnan(curve)
        at = np.argmax(seen, axis=1)
        out[:, joint - 1] = np.where(seen.any(axis=1), curve[np.arange(len(group)), at], np.nan)
    return out


def usual_start(group: PMGroup) -> np.ndarray:
    """(JOINTS,): the median start pose of the group's INFO-only executions (NaN where none)."""
    starts = pose_at(group, last=False)[group.info_only]
    if not len(starts):
        return np.full(JOINTS, np.nan)
    with quiet_nan():
        out: np.ndarray = nan_median(starts)
    return out


@hookimpl
def pmwatch_register_detectors() -> list[type]:
    return [Verdict]
