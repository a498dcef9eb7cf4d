"""Choosing and configuring detectors: plugins' classes, the configuration, the command line."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from pmwatch.config import Config, check_type, did_you_mean, range_of
from pmwatch.detect.base import Detector, DetectorClass, ParameterError, StreamDetector
from pmwatch.detect.engine import dependency_order
from pmwatch.detect.hints import described, fits, parameter_hints
from pmwatch.detect.isolation import Isolation
from pmwatch.detect.isolation import describe as describe_error
from pmwatch.errors import PmwatchError
from pmwatch.plugins import config_defaults, detector_classes, plugin_manager


@dataclass
class DetectorSet:
    """The detectors one run uses, with their parameters."""

    pm: list[Detector]
    stream: list[StreamDetector]
    #: the detectors left out of the run: one whose constructor raised, one requiring it
    isolation: Isolation = field(default_factory=Isolation)
    #: the detectors asked for by name (``--detector``), whose anomalies are the alerts; empty: all
    selected: tuple[str, ...] = ()

    @property
    def every(self) -> list[Detector | StreamDetector]:
        return [*self.pm, *self.stream]

    @property
    def names(self) -> list[str]:
        return [d.name for d in self.every]


def _instantiate(
    cls: DetectorClass, settings: dict[str, Any], floors: dict[str, float], threshold: float | None, sources: dict[str, str]
) -> Detector | StreamDetector:
    params = cls.param_names()
    unknown = set(settings) - set(params)
    if unknown:
        name = sorted(unknown)[0]
        where = sources.get(f"detectors.{cls.name}.{name}", "the configuration")
        raise PmwatchError(
            f"{where}: detectors.{cls.name}: unknown parameter {name!r}{did_you_mean(name, params)} "
            f"(it takes: {', '.join(params) or 'none'})"
        )
    # each value of the kind its constructor's hint (or default) names: a wrong one is one line
    # naming the key, not an error deep in judging
    defaults, hints = cls.defaults(), parameter_hints(cls)
    for key, value in settings.items():
        dotted = f"detectors.{cls.name}.{key}"
        where = sources.get(dotted) or next((v for k, v in sources.items() if k.startswith(dotted + ".")), "the configuration")
        if key in hints and not fits(hints[key], value):
            raise PmwatchError(f"{where}: {dotted} must be {described(hints[key])}, got {value!r}")
        if defaults.get(key) is not None:
            check_type(dotted, defaults[key], value, where)
        if key == "floors" and isinstance(value, dict):  # as the [floors] table's
            for parameter, floor in value.items():
                allowed = range_of(f"floors.{parameter}")
                if allowed is not None and isinstance(floor, (int, float)) and floor not in allowed:
                    raise PmwatchError(f"{where}: {dotted}.{parameter} = {floor!r} is out of range (allowed: {allowed})")
    kwargs = dict(settings)
    if "floors" in params and "floors" not in kwargs:
        kwargs["floors"] = dict(floors)
    if threshold is not None and cls.relative_threshold is not None and cls.relative_threshold in params:
        kwargs[cls.relative_threshold] = threshold
    try:
        return cls(**kwargs)
    except (TypeError, ValueError) as exc:
        prefix = f"detectors.{cls.name}."
        where = next(
            (src for key, src in sources.items() if key.startswith(prefix) and not src.startswith("plugin ")), "the configuration"
        )
        what = f"detectors.{cls.name}." if isinstance(exc, ParameterError) else f"detectors.{cls.name}: "
        raise PmwatchError(f"{where}: {what}{exc}") from None


def build_detectors(config: Config, selected: list[str] | None = None, threshold: float | None = None) -> DetectorSet:
    """Instantiate the enabled detectors from the plugins, with parameters from the
    configuration (``[detectors.<name>]``) and ``threshold`` (``--threshold``) for every detector
    whose ``relative_threshold`` names a parameter. ``selected`` (``--detector``) limits the set;
    what the chosen detectors require (which may depend on their parameters) is added."""
    if threshold is not None and not 0 < threshold < 1e6:
        raise PmwatchError(f"--threshold must be positive, got {threshold}")
    pm = plugin_manager(config.get("plugins.disable"))
    isolation, failed = Isolation(), set[str]()
    broken: dict[str, str] = {}  # plugins whose hook raised: the run goes on without them
    for plugin, defaults in config_defaults(pm, broken.setdefault):
        for section, values in defaults.items():
            config.add_defaults(section, values, f"plugin {plugin}")
    classes = detector_classes(pm, broken.setdefault)
    for plugin, message in broken.items():
        isolation.note(f"plugin {plugin}", message)
    settings = config.data.get("detectors", {})
    for name in settings:
        if name not in classes:
            where = next(
                (src for key, src in config.sources.items() if key.startswith(f"detectors.{name}.")), "the configuration"
            )
            raise PmwatchError(
                f"{where}: [detectors.{name}]: no detector of that name{did_you_mean(name, classes)}; "
                f"the installed and enabled ones: {', '.join(sorted(classes))}"
            )
    floors = config.data.get("floors", {})
    made: dict[str, Detector | StreamDetector] = {}

    def make(name: str, wanted_by: str | None = None) -> None:
        if name in made:
            return
        if name not in classes:
            who = f"detector {wanted_by!r} requires" if wanted_by else "no detector named"
            raise PmwatchError(
                f"{who} {name!r}"
                + ("" if wanted_by else f" (available: {', '.join(sorted(classes))})")
                + (", which is not enabled" if wanted_by else "")
            )
        try:
            made[name] = _instantiate(classes[name], dict(settings.get(name, {})), floors, threshold, config.sources)
        except PmwatchError:
            raise
        except Exception as exc:  # a plugin's bug: the run goes on without it
            isolation.note(name, f"raised {describe_error(exc)} when made; it is left out of the run")
            failed.add(name)
            return
        for req in getattr(made[name], "requires", ()):
            make(req, name)

    for name in selected or sorted(classes):
        make(name)
    while dropped := [n for n, d in made.items() if set(getattr(d, "requires", ())) & failed]:
        for n in dropped:
            missing = ", ".join(sorted(set(getattr(made.pop(n), "requires", ())) & failed))
            isolation.note(n, f"left out of the run: it requires {missing}, which failed")
            failed.add(n)
    pm_detectors = dependency_order([d for d in made.values() if not isinstance(d, StreamDetector)])
    streams = [d for d in made.values() if isinstance(d, StreamDetector)]
    return DetectorSet(pm_detectors, streams, isolation, tuple(selected or ()))


def describe(cls: DetectorClass) -> dict[str, Any]:
    """A detector class's name, kind, requirements and parameter defaults (for listings)."""
    error = {}
    try:
        requires = list(getattr(cls(), "requires", ()))  # (they may depend on the parameters)
    except Exception as exc:  # a plugin's bug: listed all the same, with it
        requires, error = [], {"error": f"raised {describe_error(exc)} when made with its defaults"}
    return {
        "name": cls.name,
        "kind": "stream" if issubclass(cls, StreamDetector) else "pm",
        "version": cls.version,
        "description": cls.description or (cls.__doc__ or "").strip().split("\n")[0],
        "requires": requires,
        "parameters": cls.defaults(),
        **error,
    }
