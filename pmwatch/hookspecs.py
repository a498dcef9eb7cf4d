"""Hook specifications: how plugins extend pmwatch (see docs/plugins.md).

A plugin is a module or object with functions marked ``@pmwatch.hookimpl`` named after these
specifications. Hooks are called with keyword arguments only, so an implementation may accept
fewer arguments than the specification lists; it keeps working when a specification grows.
pmwatch's own detectors are plugins registered through exactly these hooks.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import pluggy

if TYPE_CHECKING:
    from pmwatch.detect import DetectorClass


hookspec = pluggy.HookspecMarker("pmwatch")


@hookspec
def pmwatch_register_detectors() -> list[DetectorClass]:
    """Return the detector classes this plugin provides (subclasses of
    :class:`pmwatch.detect.Detector` or :class:`pmwatch.detect.StreamDetector`).

    Called once when the plugin manager starts. The results of all plugins are concatenated; a
    detector name used twice is an error. Each detector's parameters and their defaults are its
    constructor's: they become the configuration's ``[detectors.<name>]`` defaults.
    """


@hookspec
def pmwatch_config_defaults() -> dict[str, dict[str, Any]]:
    """Return configuration defaults this plugin adds, as ``{section: {key: value}}``.

    Called once after the configuration file is read; a key the user already set keeps the
    user's value. A detector's parameters need no entry here (its constructor's defaults are
    taken); this hook is for settings of the plugin's own, e.g. ``{"my_plugin": {"cache": 100}}``.
    """
