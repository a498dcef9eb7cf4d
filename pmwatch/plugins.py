"""The plugin manager: pmwatch's own detectors and third-party plugins, loaded the same way.

Built-in plugins are the modules in ``DEFAULT_PLUGINS``, registered with ``pm.register`` — the
path a third party takes too. Third-party plugins are found through the ``pmwatch`` entry-point
group; ``PMWATCH_DISABLE_PLUGIN_AUTOLOAD=1`` turns that off, and a plugin can be blocked by name
(``[plugins] disable = ["name"]`` in the configuration).
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from importlib import metadata
from typing import Any

import pluggy

from pmwatch import hookspecs
from pmwatch.detect.base import Detector, DetectorClass, StreamDetector
from pmwatch.detect.isolation import describe
from pmwatch.errors import PmwatchError

ENTRY_POINT_GROUP = "pmwatch"
AUTOLOAD_ENV = "PMWATCH_DISABLE_PLUGIN_AUTOLOAD"
DEFAULT_PLUGINS = (
    "pmwatch.detectors.median_residual",
    "pmwatch.detectors.variance_filter",
    "pmwatch.detectors.pm_method",
    "pmwatch.detectors.static_window",
    "pmwatch.detectors.history_residual",
    "pmwatch.detectors.duration_residual",
    "pmwatch.detectors.shape_residual",
    "pmwatch.detectors.spread_residual",
    "pmwatch.detectors.feature_residual",
    "pmwatch.detectors.verdict",
)


def _short(name: str) -> str:
    return name.rsplit(".", 1)[-1]


@dataclass(frozen=True)
class PluginInfo:
    """A loaded plugin: its name, where it comes from, its version and its detectors."""

    name: str
    source: str  # "builtin" or the distribution that provides it
    version: str
    detectors: tuple[DetectorClass, ...]


def plugin_manager(blocked: list[str] | tuple[str, ...] = (), autoload: bool | None = None) -> pluggy.PluginManager:
    """A plugin manager with pmwatch's hooks, its built-in plugins and (unless switched off)
    the plugins of the ``pmwatch`` entry-point group; ``blocked`` names are not registered."""
    pm = pluggy.PluginManager("pmwatch")
    pm.add_hookspecs(hookspecs)
    blocked_set = set(blocked)
    for name in DEFAULT_PLUGINS:
        if name in blocked_set or _short(name) in blocked_set:
            pm.set_blocked(name)
            continue
        pm.register(importlib.import_module(name), name=name)
    if autoload is None:
        autoload = os.environ.get(AUTOLOAD_ENV, "").strip() in ("", "0")
    if autoload:
        for name in blocked_set:
            pm.set_blocked(name)
        try:
            pm.load_setuptools_entrypoints(ENTRY_POINT_GROUP)
        except Exception as exc:  # a broken third-party plugin must not take pmwatch down
            raise PmwatchError(f"a plugin of entry-point group {ENTRY_POINT_GROUP!r} failed to load: {exc}") from exc
    return pm


def _classes(returned: object) -> list[DetectorClass]:
    """What one plugin's ``pmwatch_register_detectors`` returned, checked: named Detector or
    StreamDetector classes (nothing for None); anything else is an error."""
    if not returned:
        return []
    if not isinstance(returned, Iterable):
        raise PmwatchError(f"plugin returned {returned!r}, which is not a list of detector classes")
    out: list[DetectorClass] = []
    for cls in returned:
        if not (isinstance(cls, type) and issubclass(cls, (Detector, StreamDetector)) and cls.name):
            raise PmwatchError(f"plugin returned {cls!r}, which is not a named Detector or StreamDetector class")
        out.append(cls)
    return out


def _defaults(returned: object, plugin: str) -> dict[str, dict[str, Any]]:
    """What one plugin's ``pmwatch_config_defaults`` returned, checked: ``{section: {key: value}}``
    (nothing for None); anything else is an error naming the plugin."""
    if not returned:
        return {}
    if not (isinstance(returned, dict) and all(isinstance(k, str) and isinstance(v, dict) for k, v in returned.items())):
        raise PmwatchError(
            f"plugin {plugin}: pmwatch_config_defaults returned {returned!r}, which is not {{section: {{key: value}}}}"
        )
    return returned


#: what is done with a plugin whose hook raised: (plugin, message) → None (the plugin is left out)
OnError = Callable[[str, str], object]


def _returned(pm: pluggy.PluginManager, impl: Any, hook: str, on_error: OnError | None) -> object:
    """What one plugin's implementation of ``hook`` returns. One that raises is a one-line error
    naming the plugin, or, with ``on_error``, handed to it and taken as returning nothing."""
    try:
        return impl.function()
    except Exception as exc:
        plugin = pm.get_name(impl.plugin) or "?"
        message = f"{hook} raised {describe(exc)}"
        if on_error is None:
            raise PmwatchError(f"plugin {plugin}: {message}") from None
        lost = "its configuration defaults" if hook == "pmwatch_config_defaults" else "its detectors"
        on_error(plugin, f"{message}; {lost} are left out of the run")
        return None


def detector_classes(pm: pluggy.PluginManager, on_error: OnError | None = None) -> dict[str, DetectorClass]:
    """Every registered detector class by name; a name given twice is an error (a plugin whose
    hook raised: see :func:`_returned`)."""
    found: dict[str, DetectorClass] = {}
    for impl in reversed(pm.hook.pmwatch_register_detectors.get_hookimpls()):  # in the order the hook calls them
        for cls in _classes(_returned(pm, impl, "pmwatch_register_detectors", on_error)):
            if cls.name in found and found[cls.name] is not cls:
                raise PmwatchError(f"two plugins register a detector named {cls.name!r}")
            found[cls.name] = cls
    return found


def config_defaults(pm: pluggy.PluginManager, on_error: OnError | None = None) -> list[tuple[str, dict[str, dict[str, Any]]]]:
    """(plugin name, defaults) of every plugin that adds configuration defaults: those its
    ``pmwatch_config_defaults`` returns, then its detectors' parameters as their constructors set
    them (``detectors.<name>``; a parameter without a default, or defaulting to None, has none)."""
    out = []
    for impl in pm.hook.pmwatch_config_defaults.get_hookimpls():
        name = pm.get_name(impl.plugin) or "?"
        result = _defaults(_returned(pm, impl, "pmwatch_config_defaults", on_error), name)
        if result:
            out.append((name, result))
    for impl in pm.hook.pmwatch_register_detectors.get_hookimpls():
        returned = _returned(pm, impl, "pmwatch_register_detectors", on_error)
        detectors = {cls.name: _toml(cls.defaults()) for cls in _classes(returned)}
        if detectors:
            out.append((pm.get_name(impl.plugin) or "?", {"detectors": detectors}))
    return out


def _toml(value: Any) -> Any:
    """``value`` as the configuration holds it: tuples as lists, None left out."""
    if isinstance(value, dict):
        return {k: _toml(v) for k, v in value.items() if v is not None}
    if isinstance(value, (list, tuple)):
        return [_toml(v) for v in value]
    return value


def plugin_infos(pm: pluggy.PluginManager) -> list[PluginInfo]:
    """What is loaded, for ``pmwatch plugins``."""
    dists = {pm.get_name(plugin): (dist.metadata["Name"], dist.version) for plugin, dist in pm.list_plugin_distinfo()}
    out = []
    for name, plugin in sorted(pm.list_name_plugin(), key=lambda item: item[0]):
        if plugin is None:
            continue
        impls = [i for i in pm.hook.pmwatch_register_detectors.get_hookimpls() if i.plugin is plugin]
        classes = tuple(c for i in impls for c in _classes(_returned(pm, i, "pmwatch_register_detectors", None)))
        if name in dists:
            source, version = dists[name]
        else:
            source, version = "builtin", _builtin_version()
        out.append(PluginInfo(name, source, version, classes))
    return out


def _builtin_version() -> str:
    try:
        return metadata.version("pmwatch")
    except metadata.PackageNotFoundError:
        from pmwatch import __version__

        return __version__
