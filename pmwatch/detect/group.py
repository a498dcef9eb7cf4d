"""PM groups: the executions of one motion within one program run, as detectors see them."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from pmwatch.detect.base import Verdicts


@dataclass
class Context:
    """Where a PM group sits in the PM index, and what the logs call its program and motion."""

    device: str
    pm_idx: int
    pm_id: int
    motion_id: int
    program_id: int
    program_idx: int
    boot_idx: int
    program: str
    version: str
    motion: str
    command: str


#: Spreads below this (in the channel's unit) count as this: a motionless channel's log spread
#: would otherwise swing with quantisation noise.
SPREAD_FLOOR = 1e-6


def log_spread(std: np.ndarray) -> np.ndarray:
    """The natural log of a standard deviation (floored): spreads are compared as ratios."""
    spread: np.ndarray = np.log(np.maximum(std, SPREAD_FLOOR))
    return spread


class History:
    """The robust reference of a PM_id from earlier program runs: over its last ``n`` executions
    that saw only INFO records (at most the engine's ``history_window``), per channel the median
    and MAD of E_PMI, of the log spread (see :func:`log_spread`) and of the roughness, and of the
    duration; over the last of them (at most its ``profile_window``), of each profile bin.

    The profile's median and MAD, the costliest and the least used (a run with executions enough
    of its own does not need them), may be left None and given as ``profiles``: a function that
    computes both when they are first read."""

    def __init__(
        self,
        n: int,
        runs: int,
        mean_median: np.ndarray,
        mean_mad: np.ndarray,
        spread_median: np.ndarray,
        spread_mad: np.ndarray,
        rough_median: np.ndarray,
        profile_median: np.ndarray | None,
        profile_mad: np.ndarray | None,
        duration_median: float,
        duration_mad: float,
        profiles: Callable[[], tuple[np.ndarray, np.ndarray]] | None = None,
    ) -> None:
        self.n, self.runs = n, runs
        self.mean_median, self.mean_mad, self.spread_median, self.spread_mad = mean_median, mean_mad, spread_median, spread_mad
        self.rough_median, self.duration_median, self.duration_mad = rough_median, duration_median, duration_mad
        self._profile = None if profile_median is None or profile_mad is None else (profile_median, profile_mad)
        self._profiles = profiles

    def _profile_stats(self) -> tuple[np.ndarray, np.ndarray]:
        if self._profile is None:
            assert self._profiles is not None, "a History needs its profile statistics or a function computing them"
            self._profile, self._profiles = self._profiles(), None
        return self._profile

    @property
    def profile_median(self) -> np.ndarray:
        """(C, bins)."""
        return self._profile_stats()[0]

    @property
    def profile_mad(self) -> np.ndarray:
        """(C, bins)."""
        return self._profile_stats()[1]


#: Where a PM group's raw curves come from: (start_ms, end_ms, channel, joint) → (times in ms, values).
CurveSource = Callable[[int, int, int, int], tuple[np.ndarray, np.ndarray]]


@dataclass(eq=False, init=False)
class PMGroup:
    """All executions (so far) of one PM_idx.

    Arrays have one row per execution, in PMI_idx order; per-channel arrays have one column per
    entry of ``channels`` ((joint, parameter) pairs; joint 0 is the pose), NaN where the channel
    has no sample and on every channel of a truncated execution (cut by a power loss or without
    END: not a complete motion, so detectors find nothing there to judge). ``results`` holds the
    verdicts of the detectors this one requires.
    """

    context: Context
    channels: list[tuple[int, str]]
    pmi_idx: np.ndarray
    iteration: np.ndarray
    start_ms: np.ndarray
    end_ms: np.ndarray
    duration_ms: np.ndarray
    n_warn: np.ndarray
    n_error: np.ndarray
    truncated: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    count: np.ndarray
    minimum: np.ndarray
    maximum: np.ndarray
    rough: np.ndarray  # (n, C)
    profile: np.ndarray  # (n, C, bins), float32: each curve resampled to equal time bins
    closed: bool
    history: History | None
    results: dict[str, Verdicts]
    curve_source: CurveSource | None = field(repr=False)

    def __init__(
        self,
        context: Context,
        channels: list[tuple[int, str]],
        pmi_idx: np.ndarray,
        iteration: np.ndarray,
        start_ms: np.ndarray,
        end_ms: np.ndarray,
        duration_ms: np.ndarray,
        n_warn: np.ndarray,
        n_error: np.ndarray,
        truncated: np.ndarray,
        mean: np.ndarray,
        std: np.ndarray,
        count: np.ndarray,
        minimum: np.ndarray,
        maximum: np.ndarray,
        rough: np.ndarray | None = None,
        profile: np.ndarray | None = None,
        closed: bool = False,
        history: History | None = None,
        results: dict[str, Verdicts] | None = None,
        curve_source: CurveSource | None = None,
    ) -> None:
        """``rough`` and ``profile`` not given (None) are NaN, (n, C) and (n, C, 1): a detector
        always finds arrays there."""
        self.context, self.channels = context, channels
        self.pmi_idx, self.iteration, self.start_ms, self.end_ms, self.duration_ms = (
            pmi_idx,
            iteration,
            start_ms,
            end_ms,
            duration_ms,
        )
        self.n_warn, self.n_error, self.truncated = n_warn, n_error, truncated
        n, c = mean.shape
        rough = np.full((n, c), np.nan) if rough is None else rough
        profile = np.full((n, c, 1), np.nan) if profile is None else profile
        if truncated.any():  # an interrupted execution is not a complete motion: no channel of it is judged
            cut = truncated[:, None]
            mean, std, count, minimum, maximum, rough = (
                np.where(cut, np.nan, x) for x in (mean, std, count, minimum, maximum, rough)
            )
            profile = np.where(cut[:, :, None], np.nan, profile).astype(profile.dtype)
        self.mean, self.std, self.count, self.minimum, self.maximum = mean, std, count, minimum, maximum
        self.rough, self.profile = rough, profile
        self.closed, self.history, self.curve_source = closed, history, curve_source
        self.results = {} if results is None else results

    def __len__(self) -> int:
        return len(self.pmi_idx)

    @cached_property
    def info_only(self) -> np.ndarray:
        """Executions whose section saw only INFO records (and that ended properly): the only
        ones that may serve as representative (made once: a group's arrays do not change)."""
        out: np.ndarray = (self.n_warn == 0) & (self.n_error == 0) & ~self.truncated
        out.flags.writeable = False
        return out

    def channel(self, joint: int, parameter: str) -> int:
        return self.channels.index((joint, parameter))

    def curve(self, row: int, channel: int) -> tuple[np.ndarray, np.ndarray]:
        """Raw samples (times in ms, values) of execution ``row`` on ``channel``."""
        if self.curve_source is None:
            raise RuntimeError("raw curves are not available to this detector (set needs_curves = True)")
        joint, _ = self.channels[channel]
        return self.curve_source(int(self.start_ms[row]), int(self.end_ms[row]), channel, joint)
