"""The detector contract: what a detector is given, and what it must return.

Two kinds of detector exist:

- a :class:`Detector` judges the executions of one motion within one program run (a *PM
  group*: all PMIs of one PM_idx, with their features and index context). It returns
  :class:`Verdicts`: a score per execution (or per execution and channel) — higher is more
  anomalous — and whether each is anomalous. It may require other detectors' verdicts
  (``requires``), and it may compare groups with each other through a *population* statistic
  (``measure``), as the paper's variance filter does;
- a :class:`StreamDetector` reads the raw sensing stream, one channel at a time, in time
  order, and reports flagged time :class:`Interval` s; it does not use the PM index.

Parameters are constructor arguments stored under the same names, so a detector's ``repr``,
``params()`` and ``clone()`` come for free. Detectors keep no persistent state of their own: the
engine owns state, persistence and output.
"""

from __future__ import annotations

import inspect
import math
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import lru_cache
from typing import TYPE_CHECKING, Any, ClassVar, Self, TypeAlias

import numpy as np

if TYPE_CHECKING:
    from pmwatch.detect.group import PMGroup

#: A normal distribution's standard deviation over its median absolute deviation.
MAD_TO_SIGMA = 1.4826


class _Parameters:
    """Parameters are the constructor's arguments, kept as attributes of the same names."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    version: ClassVar[str] = "1"
    #: The parameter that ``--threshold`` (the paper's relative threshold) sets, if any. A
    #: detector whose threshold is in other units (a z-score, a duration ratio) leaves it None.
    relative_threshold: ClassVar[str | None] = None
    #: What its verdicts are to the outputs (see :mod:`pmwatch.detect.roles`): ``"detector"``,
    #: ``"verdict"`` (a combined verdict: its anomalies are the alerts), ``"filter"`` (it marks
    #: candidates for other detectors; its verdicts are not anomalies) or ``"baseline"`` (a
    #: reference method, shown on request).
    role: ClassVar[str] = "detector"
    #: The short name tables show where space is scarce (the UI's "why" column); default: the name.
    label: ClassVar[str] = ""

    @classmethod
    def short_name(cls) -> str:
        """:attr:`label`, or the name when it has none."""
        return cls.label or cls.name

    @classmethod
    def param_names(cls) -> list[str]:
        kinds = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
        return [p.name for p in inspect.signature(cls.__init__).parameters.values() if p.name != "self" and p.kind in kinds]

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        """Each parameter's default, from the constructor's signature (``None`` for one without):
        the configuration's ``[detectors.<name>]`` defaults and ``pmwatch plugins`` come from
        here, so a detector states its defaults once."""
        signature = inspect.signature(cls.__init__).parameters
        return {
            name: None if signature[name].default is inspect.Parameter.empty else signature[name].default
            for name in cls.param_names()
        }

    def params(self) -> dict[str, Any]:
        """The parameters this instance was made with."""
        return {name: getattr(self, name) for name in self.param_names()}

    def clone(self, **changes: Any) -> Self:
        """A new detector with the same parameters, except ``changes``."""
        return type(self)(**{**self.params(), **changes})

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params().items())
        return f"{type(self).__name__}({args})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Parameters) and type(self) is type(other) and self.params() == other.params()

    def __hash__(self) -> int:
        return hash((type(self), repr(self)))


@dataclass(eq=False)
class Verdicts:
    """A detector's judgement of one PM group's executions.

    ``score`` and ``anomalous`` are (n,) for a judgement per execution, or (n, C) per execution
    and channel; NaN scores mean "not judged" (e.g. no representative). ``details`` holds further
    arrays of the same shape, shown in tracebacks (``e_rep``, ``residual`` …). ``cut``, when
    given, is the score above which the detector calls an execution anomalous: it puts the
    scores of different detectors on one scale (score / cut) for a combined verdict.
    """

    score: np.ndarray
    anomalous: np.ndarray
    details: dict[str, np.ndarray] = field(default_factory=dict)
    cut: float | None = None
    _per_pmi: dict[str, np.ndarray] = field(
        default_factory=dict, init=False, repr=False
    )  # pmi_score and pmi_anomalous, once made

    @property
    def per_channel(self) -> bool:
        return self.score.ndim == 2

    def pmi_score(self) -> np.ndarray:
        """One score per execution: the largest over channels (read-only)."""
        if not self.per_channel:
            return self.score
        out = self._per_pmi.get("score")
        if out is None:
            nan = np.isnan(self.score)
            out = self._per_pmi["score"] = np.where(
                nan.all(axis=1), np.nan, np.where(nan, -np.inf, self.score).max(axis=1, initial=-np.inf)
            )
            out.flags.writeable = False
        return out

    def pmi_anomalous(self) -> np.ndarray:
        """One verdict per execution: anomalous on any channel (read-only)."""
        if not self.per_channel:
            return self.anomalous
        out = self._per_pmi.get("anomalous")
        if out is None:
            out = self._per_pmi["anomalous"] = np.asarray(self.anomalous.any(axis=1))
            out.flags.writeable = False
        return out


class Detector(_Parameters):
    """Judges PM groups (see the module docstring). Subclasses set ``name`` and implement
    :meth:`judge`; those that compare groups set ``population = True`` and implement
    :meth:`measure`."""

    requires: ClassVar[tuple[str, ...]] = ()
    needs_curves: ClassVar[bool] = False
    population: ClassVar[bool] = False

    def measure(self, group: PMGroup) -> np.ndarray:
        """A statistic of the group per channel, (C,), collected over all groups of the device
        and given back to :meth:`judge` as a :class:`Population`."""
        raise NotImplementedError

    def summary(self, population: Population) -> np.ndarray:
        """What of the population this detector's verdicts depend on. While it stays the same,
        groups that did not change are not judged again (default: all of it)."""
        return population.values

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        """The verdicts of ``group``'s executions (``population``: every group's
        :meth:`measure`, for a detector with ``population = True``; else None)."""
        raise NotImplementedError


@dataclass(eq=False)
class Population:
    """The ``measure`` of every PM group of a device, as a (G, C) array (NaN where undefined)."""

    values: np.ndarray
    _cuts: dict[float, np.ndarray] = field(default_factory=dict, repr=False)

    def top_cut(self, fraction: float) -> np.ndarray:
        """Per channel, the smallest value among the top ``fraction`` of groups (ceil): values at
        or above it are in the top fraction. Zero never is (+inf where no value is positive)."""
        cached = self._cuts.get(fraction)
        if cached is not None:
            return cached
        g, c = self.values.shape
        out = np.full(c, np.inf)
        for j in range(c):
            col = self.values[:, j]
            col = col[~np.isnan(col)]
            if len(col) == 0:
                continue
            k = max(1, int(np.ceil(fraction * len(col) - 1e-9)))
            cut = np.partition(col, len(col) - k)[len(col) - k]
            if cut <= 0:
                positive = col[col > 0]
                cut = positive.min() if len(positive) else np.inf
            out[j] = cut
        self._cuts[fraction] = out
        return out


@dataclass(frozen=True)
class Interval:
    """A flagged stretch of one channel's signal: [start_ms, end_ms) and its score."""

    start_ms: int
    end_ms: int
    joint: int
    parameter: str
    score: float


class StreamDetector(_Parameters):
    """Reads one channel's samples in time order and flags intervals (see the module docstring).

    ``feed`` receives the next samples of a channel and that channel's state (a JSON-able dict
    the engine keeps and saves between calls), and returns the intervals completed."""

    def feed(self, t: np.ndarray, v: np.ndarray, state: dict[str, Any], joint: int, parameter: str) -> list[Interval]:
        raise NotImplementedError


#: A detector class, as ``pmwatch_register_detectors`` returns them and
#: :func:`pmwatch.testing.check_detector` takes them.
DetectorClass: TypeAlias = type[Detector] | type[StreamDetector]


class ParameterError(ValueError):
    """A detector parameter out of its range; the message begins with the parameter's name."""


def check_number(
    name: str,
    value: Any,
    *,
    above: float | None = None,
    at_least: float | None = None,
    at_most: float | None = None,
    below: float | None = None,
    integer: bool = False,
) -> None:
    """Raise :class:`ParameterError` (a ``ValueError``) unless ``value`` is a finite number (an integer if ``integer``) in the
    range the bounds give: what a detector's constructor checks of each numeric parameter, so that
    a configuration's ``threshold = nan`` or ``min_run = 0.5`` is one line naming it."""
    bounds = [
        f"greater than {above}" if above is not None else "",
        f"at least {at_least}" if at_least is not None else "",
        f"at most {at_most}" if at_most is not None else "",
        f"less than {below}" if below is not None else "",
    ]
    wanted = ("an integer " if integer else "a number ") + " and ".join(b for b in bounds if b)
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not number or not math.isfinite(value) or (integer and value != int(value)):
        raise ParameterError(f"{name} must be {wanted.strip()}, got {value!r}")
    if (
        (above is not None and not value > above)
        or (at_least is not None and not value >= at_least)
        or (at_most is not None and not value <= at_most)
        or (below is not None and not value < below)
    ):
        raise ParameterError(f"{name} must be {wanted.strip()}, got {value!r}")


def floor_vector(floors: dict[str, float], channels: list[tuple[int, str]]) -> np.ndarray:
    """Per-channel floors from a parameter → floor table (``default`` for others)."""
    return _floor_vector(tuple(floors.items()), tuple(channels)).copy()


@lru_cache(maxsize=64)
def _floor_vector(floors: tuple[tuple[str, float], ...], channels: tuple[tuple[int, str], ...]) -> np.ndarray:
    table = dict(floors)
    default = float(table.get("default", 0.01))
    out = np.array([float(table.get(p, table.get(p.rsplit(".", 1)[-1], default))) for _, p in channels], dtype=float)
    out.flags.writeable = False
    return out


def floors_of(floors: dict[str, float], channels: list[tuple[int, str]]) -> np.ndarray:
    """:func:`floor_vector`, read-only: made once for the same floors and channels."""
    return _floor_vector(tuple(floors.items()), tuple(channels))


def parameter_mask(parameters: list[str] | tuple[str, ...], channels: list[tuple[int, str]]) -> np.ndarray:
    """Per channel: whether its parameter is one of ``parameters`` (read-only)."""
    return _parameter_mask(tuple(parameters), tuple(channels))


@lru_cache(maxsize=64)
def _parameter_mask(parameters: tuple[str, ...], channels: tuple[tuple[int, str], ...]) -> np.ndarray:
    out = np.array([p in parameters for _, p in channels], dtype=bool)
    out.flags.writeable = False
    return out


_LARGEST = float(np.finfo(np.float64).max)


def above(score: np.ndarray, cut: float) -> np.ndarray:
    """``np.nan_to_num(score) > cut`` for a positive ``cut`` (NaN is not above), without its copies."""
    out = np.asarray(score > cut)
    if cut == _LARGEST:  # nan_to_num makes +inf the largest float, which is not above itself
        out &= score != np.inf
    return out


@contextmanager
def quiet_nan() -> Iterator[None]:
    """Silence numpy's warnings about empty or all-NaN slices and divisions by zero: channels a
    PM has no sample on, or references not yet known, stay NaN (not judged) by design."""
    with np.errstate(invalid="ignore", divide="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        yield


def nan_median(a: np.ndarray, axis: int = 0) -> np.ndarray:
    """The median along ``axis`` ignoring NaN (NaN where a slice has no number): ``np.nanmedian``'s
    result, without its per-slice cost on the many short columns detection reduces."""
    a = np.asarray(a, dtype=np.float64)
    axis %= max(a.ndim, 1)
    length = a.shape[axis]
    if length == 0:
        return np.full(np.delete(a.shape, axis), np.nan)
    n = length - np.isnan(a).sum(axis=axis)  # counted across the axis, not along many short rows
    ordered = a.transpose([d for d in range(a.ndim) if d != axis] + [axis]).copy()  # the axis last and contiguous sorts faster
    ordered.sort(axis=-1)  # NaN sort last
    if ((n == length) | (n == 0)).all():  # usually: a channel has a number everywhere or nowhere
        lo, hi = ordered[..., (length - 1) // 2], ordered[..., length // 2]
    else:
        lo = np.take_along_axis(ordered, np.maximum((n - 1) // 2, 0)[..., None], axis=-1)[..., 0]
        hi = np.take_along_axis(ordered, np.minimum(n // 2, length - 1)[..., None], axis=-1)[..., 0]
    with np.errstate(invalid="ignore"):
        return np.where(n > 0, (lo + hi) / 2, np.nan)
