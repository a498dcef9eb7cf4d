"""Configuration: one TOML file over pmwatch's documented defaults, with where each value came from.

The defaults live in ``pmwatch/defaults.toml`` (every setting, commented). A user's file is the
one given with ``--config``, else ``$XDG_CONFIG_HOME/pmwatch/config.toml``, else
``/etc/pmwatch.toml``. Plugins add their own sections of defaults through a hook.
"""

from __future__ import annotations

import copy
import difflib
import functools
import math
import os
import re
import stat
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pmwatch import package_files
from pmwatch.errors import PmwatchError
from pmwatch.parse.rules import ACTIONS

SYSTEM_CONFIG = Path("/etc/pmwatch.toml")
#: The largest configuration file read (the documented defaults are about 6 KiB).
MAX_CONFIG_BYTES = 1 << 20


@dataclass(frozen=True)
class Range:
    """Where a numeric setting must lie: ``lo`` to ``hi`` inclusive (None: unbounded), or above
    ``lo`` when ``above`` is set."""

    lo: float | None
    hi: float | None = None
    above: bool = False

    def __contains__(self, value: float) -> bool:
        if self.lo is not None and (value <= self.lo if self.above else value < self.lo):
            return False
        return self.hi is None or value <= self.hi

    def __str__(self) -> str:
        if self.above:
            return f"greater than {self.lo}" + (f" and at most {self.hi}" if self.hi is not None else "")
        if self.hi is None:
            return f"at least {self.lo}"
        return f"{self.lo} to {self.hi}"


# Numeric settings and the ranges they must lie in.
RANGES: dict[str, Range] = {
    "ingest.reorder_window_ms": Range(0, 60_000),
    "ingest.max_lead_ms": Range(1_000),
    "ingest.max_record_bytes": Range(1024, 1 << 30),
    "ingest.chunk_bytes": Range(4096, 1 << 30),
    "ingest.commit_interval_s": Range(0.05, 3600),
    "ingest.commit_bytes": Range(1 << 20),
    "ingest.reader_process_bytes": Range(0),
    "ingest.poll_interval_s": Range(0.01, 3600),
    "ingest.sensing_wait_s": Range(0, 86_400),
    "ingest.max_time_jump_s": Range(1),
    "ingest.close_inactive_s": Range(1),
    "ingest.lock_wait_s": Range(0, 3600),
    "retention.raw_days": Range(0),
    "faults.before_ms": Range(0, 3_600_000),
    "faults.after_ms": Range(0, 3_600_000),
    "drift.min_runs": Range(2),
    "drift.min_change": Range(0, above=True),
    "drift.window": Range(2),
    "detection.settle_after_runs": Range(0),
    "alerts.critical_relative_residual": Range(0),
    "progress.after_s": Range(0, 3600),
}
# Ranges of the values of a table, whatever their keys (a detector's parameters are checked by its
# constructor: pmwatch.detect.check_number).
TABLE_RANGES: dict[str, Range] = {"floors": Range(0, above=True)}
# Tables whose keys are free (names chosen by the user or by plugins).
OPEN_TABLES = ("devices", "styles", "detectors", "floors")


def user_config_path() -> Path:
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "pmwatch" / "config.toml"


@functools.cache
def _defaults_text() -> str:
    """The shipped defaults, read once per process like the code they come with."""
    return package_files.read_text("defaults.toml")


def _defaults() -> dict[str, Any]:
    return tomllib.loads(_defaults_text())


def _flatten(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in data.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict) and not _is_rule(value):
            out.update(_flatten(value, dotted + "."))
        else:
            out[dotted] = value
    return out


def _is_rule(value: dict) -> bool:
    return set(value) <= {"identifier", "pattern"} and "pattern" in value


@dataclass
class Config:
    """The effective configuration and, for every setting, where its value came from."""

    data: dict[str, Any]
    sources: dict[str, str] = field(default_factory=dict)
    path: Path | None = None

    def get(self, dotted: str) -> Any:
        node: Any = self.data
        for part in dotted.split("."):
            node = node[part]
        return node

    def device(self, name: str) -> dict[str, Any]:
        """Settings of one device: ``[devices.default]`` overlaid with ``[devices."name"]``."""
        devices = self.data.get("devices", {})
        merged = dict(devices.get("default", {}))
        merged.update(devices.get(name, {}))
        return merged

    def flat(self) -> dict[str, Any]:
        return _flatten(self.data)

    def add_defaults(self, section: str, values: dict[str, Any], origin: str) -> None:
        """Add a plugin's defaults under ``section`` without overriding what the user set."""

        def merge(into: dict[str, Any], new: dict[str, Any], prefix: str) -> None:
            for key, value in new.items():
                if isinstance(value, dict) and isinstance(into.get(key), dict):
                    merge(into[key], value, f"{prefix}{key}.")
                elif key not in into:
                    into[key] = copy.deepcopy(value)
                    for flat_key in _flatten({key: value}, prefix):
                        self.sources[flat_key] = origin

        merge(self.data.setdefault(section, {}), values, f"{section}.")


def did_you_mean(word: str, choices: Any) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``choices``, or nothing."""
    close = difflib.get_close_matches(word, [str(c) for c in choices], n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _merge(base: dict[str, Any], over: dict[str, Any], sources: dict[str, str], origin: str, prefix: str = "") -> None:
    for key, value in over.items():
        dotted = f"{prefix}{key}"
        top = prefix.split(".")[0] if prefix else key
        if key not in base and top not in OPEN_TABLES:
            raise PmwatchError(f"{origin}: unknown setting {dotted!r}{did_you_mean(key, base)}")
        if isinstance(base.get(key), dict) and not isinstance(value, dict) and not _is_rule(base[key]):
            raise PmwatchError(f"{origin}: {dotted} is a table of settings ([{dotted}]), got {value!r}")
        if isinstance(value, dict) and isinstance(base.get(key), dict) and not _is_rule(value):
            _merge(base[key], value, sources, origin, dotted + ".")
        else:
            if key in base and not isinstance(base[key], dict):
                check_type(dotted, base[key], value, origin)
            base[key] = value
            for flat_key in _flatten({key: value}, prefix).keys():
                sources[flat_key] = origin


def check_type(dotted: str, default: Any, value: Any, origin: str) -> None:
    """Raise ``PmwatchError`` naming the key when ``value`` is not of the kind ``default`` is (a
    number for a number, a list for a list or tuple, …)."""
    if isinstance(default, bool) or isinstance(value, bool):
        ok = isinstance(default, bool) and isinstance(value, bool)
    elif isinstance(default, (int, float)):
        ok = isinstance(value, (int, float))
    elif isinstance(default, (list, tuple)):
        ok = isinstance(value, (list, tuple))
    else:
        ok = isinstance(value, type(default))
    if not ok:
        allowed = range_of(dotted)
        kind = {
            "str": "a string",
            "bool": "true or false",
            "list": "a list",
            "tuple": "a list",
            "dict": "a table",
            "int": "a number",
            "float": "a number",
        }.get(type(default).__name__, type(default).__name__)
        raise PmwatchError(f"{origin}: {dotted} must be {kind}" + (f" ({allowed})" if allowed else "") + f", got {value!r}")


def range_of(key: str) -> Range | None:
    """The allowed range of a numeric setting, if it has one."""
    if key in RANGES:
        return RANGES[key]
    table, _, rest = key.partition(".")
    return TABLE_RANGES.get(table) if rest else None


def validate(config: Config) -> None:
    """Check ranges, time zones and style patterns; raise ``PmwatchError`` naming the key."""
    from pmwatch.timebase import zone

    for key, value in config.flat().items():
        where = config.sources.get(key, "defaults")
        for number in value if isinstance(value, list) else [value]:
            if isinstance(number, float) and not math.isfinite(number):
                raise PmwatchError(f"{where}: {key} must be a finite number, got {number!r}")
        allowed = range_of(key)
        if allowed is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise PmwatchError(f"{where}: {key} must be a number ({allowed}), got {value!r}")
        if value not in allowed:
            raise PmwatchError(f"{where}: {key} = {value!r} is out of range (allowed: {allowed})")
    disabled = config.data.get("plugins", {}).get("disable", [])
    if not all(isinstance(name, str) for name in disabled):
        where = config.sources.get("plugins.disable", "defaults")
        raise PmwatchError(f"{where}: plugins.disable must be a list of plugin names (strings), got {disabled!r}")
    for name, settings in config.data.get("devices", {}).items():
        if "timezone" in settings:
            zone(settings["timezone"])
        style = settings.get("style", "auto")
        if style != "auto" and style not in config.data.get("styles", {}):
            raise PmwatchError(f"devices.{name}.style = {style!r}: no such style under [styles]")
    for style, rules in config.data.get("styles", {}).items():
        if not isinstance(rules, dict):
            raise PmwatchError(f"styles.{style} must be a table of actions ({', '.join(ACTIONS)})")
        for action, rule in rules.items():
            key = f"styles.{style}.{action}"
            if action not in ACTIONS:
                raise PmwatchError(f"{key}: unknown action (expected one of {', '.join(ACTIONS)})")
            if (
                not isinstance(rule, dict)
                or not isinstance(rule.get("pattern"), str)
                or not isinstance(rule.get("identifier", ""), str)
            ):
                raise PmwatchError(f"{key} must be a table with 'identifier' and 'pattern' (strings)")
            try:
                re.compile(rule["pattern"])
            except re.error as exc:
                raise PmwatchError(f"{key}: invalid pattern: {exc}") from None


def _read_config_file(path: Path) -> str:
    """The text of a configuration file, read within :data:`MAX_CONFIG_BYTES`; a FIFO, socket or
    directory is refused before it is opened (opening a FIFO waits for a writer)."""
    try:
        mode = path.stat().st_mode
        if stat.S_ISFIFO(mode) or stat.S_ISSOCK(mode) or stat.S_ISDIR(mode):
            raise PmwatchError(f"cannot read configuration {path}: not a regular file")
        with path.open("rb") as fh:
            data = fh.read(MAX_CONFIG_BYTES + 1)
    except OSError as exc:
        raise PmwatchError(f"cannot read configuration {path}: {exc.strerror or exc}") from None
    if len(data) > MAX_CONFIG_BYTES:
        raise PmwatchError(f"{path}: larger than {MAX_CONFIG_BYTES // 1024} KiB; not a pmwatch configuration")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise PmwatchError(f"{path}: not UTF-8 text (byte {exc.start}); a configuration is a TOML file") from None


def load_config(path: Path | None = None, overrides: dict[str, Any] | None = None) -> Config:
    """Defaults, then the user's file (explicit ``path`` or the usual places), then ``overrides``
    (dotted keys from the command line)."""
    data = _defaults()
    config = Config(data, {k: "default" for k in _flatten(data)})
    chosen = path
    if chosen is None:
        for candidate in (user_config_path(), SYSTEM_CONFIG):
            if candidate.is_file():
                chosen = candidate
                break
    if chosen is not None:
        text = _read_config_file(Path(chosen))
        try:
            user = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise PmwatchError(f"{chosen}: invalid TOML: {exc}") from None
        _merge(config.data, user, config.sources, str(chosen))
        config.path = Path(chosen)
    for dotted, value in (overrides or {}).items():
        node = config.data
        parts = dotted.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
        config.sources[dotted] = "command line"
    validate(config)
    return config


def toml_value(value: Any) -> str:
    """``value`` written as TOML (strings, numbers, booleans, lists and inline tables)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return (
            "'" + value + "'"
            if "'" not in value and "\n" not in value
            else '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
        )
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + " }"
    return repr(value)


def effective(config: Config, environ: dict[str, str] | None = None) -> list[tuple[str, Any, str]]:
    """Every setting as (dotted key, value, where it came from), ``$PMWATCH_LOGDIR`` included."""
    env = os.environ if environ is None else environ
    rows = [(key, value, config.sources.get(key, "default")) for key, value in sorted(config.flat().items())]
    if env.get("PMWATCH_LOGDIR"):
        rows = [
            ("logdir", env["PMWATCH_LOGDIR"], "environment PMWATCH_LOGDIR") if k == "logdir" else (k, v, s) for k, v, s in rows
        ]
    return rows


def show(config: Config, environ: dict[str, str] | None = None) -> str:
    """The effective configuration as TOML with dotted keys, each value's origin in a comment."""
    lines = [f"# configuration file: {config.path if config.path else 'none (defaults only)'}"]
    rows = effective(config, environ)
    width = min(max(len(f"{k} = {toml_value(v)}") for k, v, _ in rows), 72)
    for key, value, source in rows:
        quoted = ".".join(part if re.fullmatch(r"[A-Za-z0-9_-]+", part) else f'"{part}"' for part in key.split("."))
        text = f"{quoted} = {toml_value(value)}"
        lines.append(f"{text:<{width}}  # {source}")
    return "\n".join(lines)
