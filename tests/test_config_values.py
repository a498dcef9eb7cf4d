"""A bad configuration value is one line naming the file, the key, the value and what it takes,
exit 3: never "internal error" nor a traceback. The cases are made from every shipped detector's
``defaults()`` and constructor hints, and from every core setting of ``defaults.toml``."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from pmwatch.cli import main
from pmwatch.config import _defaults, _flatten
from pmwatch.detect.hints import parameter_hints
from pmwatch.plugins import detector_classes, plugin_manager

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"
CLASSES = detector_classes(plugin_manager(autoload=False))


def _bad_values(default: Any, hint: Any) -> list[str]:
    """TOML values of the wrong kind (or out of range) for a parameter of this default and hint."""
    if isinstance(default, bool):
        return ['"abc"', "1"]
    if isinstance(default, (int, float)):
        return ['"abc"', "[1, 2]", "-1", "nan", "{a = 1}"]
    if isinstance(default, (list, tuple)):
        return ['"abc"', "5", "[1, 2]"]
    if isinstance(default, str):
        return ["5", "[1]"]
    if "dict" in str(hint):
        return ['"abc"', "5", "[1]", '{current = "x"}']
    raise AssertionError(f"no bad values for a parameter defaulting to {default!r} ({hint})")


DETECTOR_CASES = [
    (name, key, value)
    for name, cls in sorted(CLASSES.items())
    for key, default in cls.defaults().items()
    for value in _bad_values(default, parameter_hints(cls).get(key))
]
CORE_CASES = [
    (key, value)
    for key, default in sorted(_flatten(_defaults()).items())
    if "." in key and not key.startswith(("styles.", "devices.", "detectors."))
    for value in (
        ['"abc"', "[1, 2]", "-1"] if isinstance(default, (int, float)) and not isinstance(default, bool) else ["5", "[1]"]
    )
]


def _shown(config: Path, capsys) -> tuple[int, str]:
    status = main(["config", "--show", "--config", str(config)])
    return status, capsys.readouterr().err


@pytest.mark.unit
@pytest.mark.parametrize("name, key, value", DETECTOR_CASES)
def test_a_bad_detector_value_is_one_line_naming_file_key_and_value(name, key, value, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PMWATCH_DISABLE_PLUGIN_AUTOLOAD", "1")
    config = tmp_path / "c.toml"
    config.write_text(f"[detectors.{name}]\n{key} = {value}\n")
    status, err = _shown(config, capsys)
    assert status == 3 and len(err.strip().splitlines()) == 1, err
    line = err.strip()
    assert str(config) in line and key in line and ("must be" in line or "out of range" in line), line
    assert "internal error" not in line and "Traceback" not in line


@pytest.mark.unit
@pytest.mark.parametrize("key, value", CORE_CASES)
def test_a_bad_core_value_is_one_line_naming_file_key_and_value(key, value, tmp_path, capsys):
    section, _, name = key.rpartition(".")
    config = tmp_path / "c.toml"
    config.write_text(f"[{section}]\n{name} = {value}\n")
    status, err = _shown(config, capsys)
    assert status == 3 and len(err.strip().splitlines()) == 1, err
    assert str(config) in err and key in err and ("must be" in err or "out of range" in err), err


@pytest.mark.unit
@pytest.mark.parametrize(
    "text, message",
    [
        ("[detectors.spread_residual]\nthresold = 3\n", "unknown parameter 'thresold' (did you mean 'threshold'?)"),
        ("[detection]\nsettle_after = 1\n", "unknown setting 'detection.settle_after'"),
        ("[detectors.static_window]\nwindow_ticks = -40\n", "window_ticks must be an integer at least 1, got -40"),
        ("[detectors.median_residual]\nfloors = {current = -1}\n", "floors.current = -1 is out of range"),
    ],
)
def test_unknown_keys_and_negative_windows_are_named(text, message, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PMWATCH_DISABLE_PLUGIN_AUTOLOAD", "1")
    config = tmp_path / "c.toml"
    config.write_text(text)
    status, err = _shown(config, capsys)
    assert status == 3 and message in err and str(config) in err and len(err.strip().splitlines()) == 1, err


def test_once_with_a_value_of_the_wrong_kind_exits_3_in_one_line(tmp_path):
    config = tmp_path / "c.toml"
    config.write_text('[detectors.history_residual]\nthreshold = "abc"\n')
    env = dict(os.environ, PMWATCH_DISABLE_PLUGIN_AUTOLOAD="1")
    run = subprocess.run(
        [sys.executable, "-m", "pmwatch", str(SAMPLE), "--once", "--store", str(tmp_path / "s"), "--config", str(config)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert run.returncode == 3 and run.stderr.strip().splitlines() == [
        f"pmwatch: {config}: detectors.history_residual.threshold must be a number, got 'abc'"
    ], run.stderr
