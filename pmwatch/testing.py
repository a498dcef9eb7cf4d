"""The detector conformance checks, for pmwatch's own detectors and for third parties'.

A plugin tests its detector in a few lines::

    from pmwatch.testing import check_detector, make_group

    def test_conforms():
        check_detector(MyDetector)

    def test_flags_the_odd_one():
        g = make_group([[1.0], [1.0], [1.4]], channels=[(2, "current")])
        assert MyDetector().judge(g, None).anomalous.tolist() == [False, False, True]

:func:`check_detector` raises ``AssertionError`` naming what a detector does wrong. It needs no test
framework (and imports none), so a plugin may call it from pytest, unittest or a script.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from functools import partial
from typing import Any

import numpy as np

from pmwatch.detect import Context, Detector, DetectorClass, PMGroup, Population, StreamDetector, Verdicts
from pmwatch.detect.engine import dependency_order
from pmwatch.detect.population import stack
from pmwatch.detect.roles import ROLES
from pmwatch.plugins import detector_classes, plugin_manager

#: What a PM_idx can hold: regular data, and the edges real robots reach (a robot whose sensing
#: logger is off has no channels; a sensor dropout leaves executions without samples).
SHAPES = ("regular", "no channels", "no samples", "a channel all NaN")
CHANNELS = [(1, "angle"), (2, "current"), (0, "z")]


def make_group(
    means: Sequence[Sequence[float]] | np.ndarray,
    std: Sequence[Sequence[float]] | np.ndarray | None = None,
    duration_ms: Sequence[int] | None = None,
    n_warn: Sequence[int] | None = None,
    truncated: Sequence[bool] | None = None,
    channels: list[tuple[int, str]] | None = None,
    count: Sequence[Sequence[float]] | np.ndarray | None = None,
) -> PMGroup:
    """A PM group of hand-made executions, in PMI_idx order: ``means`` (n × C, E_PMI per channel;
    NaN where a channel had no sample), and optionally their spreads (default 10 % of the mean's
    magnitude), durations (1000 ms), WARN counts, truncation and sample counts (40 where a mean is
    given). ``channels`` name the columns (default joint 1 angle, joint 2 current, the pose's z,
    as many as the columns)."""
    mean = np.asarray(means, dtype=float).reshape(len(means), -1)
    n, c = mean.shape
    channels = CHANNELS[:c] if channels is None else channels
    if len(channels) != c:
        raise ValueError(f"{c} columns of means but {len(channels)} channels")
    spread = np.abs(mean) * 0.1 if std is None else np.asarray(std, dtype=float).reshape(n, c)
    samples = np.where(np.isnan(mean), 0.0, 40.0) if count is None else np.asarray(count, dtype=float).reshape(n, c)
    d = np.asarray(duration_ms if duration_ms is not None else [1000] * n, dtype=np.int64)
    start = np.arange(n, dtype=np.int64) * (int(d.max(initial=0)) + 1000)
    ctx = Context("1", 1, 1, 1, 1, 1, 1, "Program", "1.0", "Motion1", "movePose(1)")
    return PMGroup(
        ctx,
        list(channels),
        np.arange(1, n + 1),
        np.arange(1, n + 1),
        start,
        start + d,
        d,
        np.asarray(n_warn if n_warn is not None else [0] * n, dtype=np.int64),
        np.zeros(n, np.int64),
        np.asarray(truncated if truncated is not None else [False] * n, dtype=bool),
        mean,
        spread,
        samples,
        mean - spread,
        mean + spread,
    )


def _random_group(rng: np.random.Generator, n: int, shape: str) -> PMGroup:
    """A PM group of ``n`` executions of one of the :data:`SHAPES`."""
    channels = [] if shape == "no channels" else CHANNELS
    mean = rng.normal(1.0, 0.1, (n, len(channels)))
    mean[rng.random(mean.shape) < 0.05] = np.nan
    if shape == "no samples":
        mean[:] = np.nan
    elif shape == "a channel all NaN":
        mean[:, 1] = np.nan
    warn = (rng.integers(0, 2, n) * (rng.random(n) < 0.2)).tolist()
    # nothing measured: every execution as long as the others too, so that nothing can stand out
    duration = [500] * n if shape in ("no channels", "no samples") else rng.integers(400, 600, n).tolist()
    return make_group(mean, std=np.abs(mean) * 0.1, duration_ms=duration, n_warn=warn, channels=channels)


def check_detector(cls: DetectorClass, others: Sequence[DetectorClass] = (), params: Sequence[dict[str, Any]] = ({},)) -> None:
    """Check that detector class ``cls`` keeps pmwatch's detector contract (docs/plugins.md):

    - a name that is an identifier, a description, a known ``role``, parameters that are its constructor's
      arguments kept under the same names (``params``, ``clone``, ``repr``), defaults that work;
    - a PM detector: for 1, 2 and 7 executions of every shape in :data:`SHAPES`, verdicts of the
      right shapes and types, finite scores (but for population detectors), the same verdicts
      twice, its input untouched, and nothing anomalous where nothing was measured (no channel or
      no sample, every execution as long as the others);
    - a stream detector: the same intervals however the samples are chunked, and a JSON-able state.

    The verdicts and intervals are checked for each of ``params`` (parameters other than the
    defaults). Detectors ``cls`` requires are taken from ``others`` and pmwatch's own."""
    _check_parameters(cls)
    classes = {
        c.name: c for c in [*detector_classes(plugin_manager(autoload=False)).values(), *others] if issubclass(c, Detector)
    }
    for changes in params:
        if issubclass(cls, StreamDetector):
            _check_stream(cls.name, partial(cls, **changes))
        else:
            _check_pm(cls.name, partial(cls, **changes), classes)


def _check_parameters(cls: DetectorClass) -> None:
    assert isinstance(cls, type) and issubclass(cls, (Detector, StreamDetector)), (
        f"{cls!r} is not a Detector or StreamDetector class"
    )
    assert cls.name and cls.name.isidentifier(), f"{cls.__name__}.name must be an identifier, got {cls.name!r}"
    assert cls.description or cls.__doc__, f"{cls.name}: give the class a description or a docstring"
    assert cls.role in ROLES, f"{cls.name}: role must be one of {', '.join(ROLES)}, got {cls.role!r}"
    d = cls()
    missing = [key for key in cls.param_names() if not hasattr(d, key)]
    assert not missing, f"{cls.name}: parameter {missing[0]} is not kept under its name (an attribute of that name)"
    assert d.params() == {k: getattr(d, k) for k in cls.defaults()}, (
        f"{cls.name}: params() must give the constructor's parameters"
    )
    assert d.clone() == d and d.clone() is not d, f"{cls.name}: clone() must give an equal, new detector"
    assert repr(d).startswith(cls.__name__ + "("), f"{cls.name}: repr() must show the class and its parameters"
    json.dumps({k: v for k, v in cls.defaults().items() if v is not None}, default=list)  # the configuration holds them


def _chain(detector: Detector, classes: Mapping[str, Callable[[], Detector]]) -> list[Detector]:
    """``detector`` after new instances of what it requires, in dependency order (an instance's
    requirements: they may depend on its parameters)."""
    out: dict[str, Detector] = {}

    def add(d: Detector) -> None:
        for name in d.requires:
            assert name in classes, f"{detector.name} requires {name!r}, which is not given"
            if name not in out:
                add(classes[name]())
        out[d.name] = d

    add(detector)
    return dependency_order(list(out.values()))


def _judged(chain: list[Detector], groups: list[PMGroup]) -> dict[str, list[Verdicts]]:
    """Every detector of ``chain`` (in dependency order) run over ``groups`` as the engine runs them."""
    verdicts: dict[str, list[Verdicts]] = {}
    for det in chain:
        for i, g in enumerate(groups):
            g.results = {r: verdicts[r][i] for r in det.requires}
        population = Population(stack([det.measure(g) for g in groups], 0)) if det.population else None
        verdicts[det.name] = [det.judge(g, population) for g in groups]
    return verdicts


def _check_pm(name: str, made: Callable[[], Detector], classes: Mapping[str, Callable[[], Detector]]) -> None:
    population = made().population
    for shape in SHAPES:
        for n in (1, 2, 7):
            rng = np.random.default_rng(n)
            groups = [_random_group(rng, n, shape) for _ in range(5)]
            before = [(g.mean.copy(), g.std.copy(), g.duration_ms.copy()) for g in groups]
            case = f"{made()!r}, {n} executions, {shape}"
            try:
                first = _judged(_chain(made(), classes), groups)[name]
                again = _judged(_chain(made(), classes), groups)[name]
            except AssertionError:
                raise
            except Exception as exc:
                raise AssertionError(f"{case}: judging raised {type(exc).__name__}: {exc}") from exc
            c = len(groups[0].channels)
            for v, w, g, (mean, std, duration) in zip(first, again, groups, before):
                assert isinstance(v, Verdicts), f"{case}: judge() must return Verdicts, got {type(v).__name__}"
                assert v.score.shape in ((n,), (n, c)), f"{case}: score shape {v.score.shape}, expected ({n},) or ({n}, {c})"
                assert v.anomalous.shape == v.score.shape and v.anomalous.dtype == bool, (
                    f"{case}: anomalous must be booleans shaped as the score"
                )
                assert population or not np.isinf(v.score).any(), f"{case}: an infinite score"
                assert all(np.shape(a)[:1] == (n,) for a in v.details.values()), f"{case}: every detail needs a row per execution"
                assert v.pmi_score().shape == (n,) and v.pmi_anomalous().shape == (n,)
                if shape in ("no channels", "no samples"):
                    assert not v.pmi_anomalous().any(), f"{case}: anomalous with nothing measured"
                assert np.array_equal(v.score, w.score, equal_nan=True) and np.array_equal(v.anomalous, w.anomalous), (
                    f"{case}: not the same verdicts twice"
                )
                untouched = all(
                    np.array_equal(a, b, equal_nan=True) for a, b in ((g.mean, mean), (g.std, std), (g.duration_ms, duration))
                )
                assert untouched, f"{case}: judge() changed its input"


def _check_stream(name: str, made: Callable[[], StreamDetector]) -> None:
    for seed in range(12):
        rng = np.random.default_rng(seed)
        t = np.cumsum(rng.integers(8, 13, 400)).astype(np.int64)
        v = np.repeat(rng.normal(1.0, 0.4, 40), 10) + rng.normal(0, 0.01, 400)
        whole = made().feed(t, v, {"tick_ms": 10}, 2, "current")
        cuts = sorted(set(rng.integers(1, 400, int(rng.integers(0, 9))).tolist()))
        det, state, parts = made(), {"tick_ms": 10}, []
        for lo, hi in zip([0, *cuts], [*cuts, 400]):
            parts += det.feed(t[lo:hi], v[lo:hi], state, 2, "current")
            try:
                json.dumps(state)
            except TypeError as exc:
                raise AssertionError(f"{name}: its state must be JSON-able (the engine saves it): {exc}") from exc
        assert parts == whole, f"{name}: chunks {cuts} give other intervals than one feed"
