"""``pmwatch plugins new NAME [DIR]``: a detector plugin to start from, that passes its own tests.

The template is an installable distribution ``pmwatch-NAME``: a ``pyproject.toml`` with the
``pmwatch`` entry point, a package ``pmwatch_NAME`` with one detector written with the kit
(``pmwatch.detect``: ``check_number``, ``nan_median``, ``floors_of``, ``above``, ``quiet_nan``),
and a test that runs ``pmwatch.testing.check_detector`` on it and judges a hand-made group.
"""

from __future__ import annotations

import keyword
import re
from pathlib import Path

from pmwatch import __version__
from pmwatch.errors import PmwatchError

PYPROJECT = """\
[build-system]
requires = ["setuptools>=77"]
build-backend = "setuptools.build_meta"

[project]
name = "pmwatch-{dist}"
version = "0.1.0"
description = "A pmwatch detector plugin: {name}"
requires-python = ">=3.11"
dependencies = ["pmwatch>={pmwatch}", "numpy>=1.26"]

[project.optional-dependencies]
test = ["pytest>=8"]

# pmwatch finds its plugins through this entry-point group; the name is what
# `[plugins] disable = ["{name}"]` blocks.
[project.entry-points.pmwatch]
{name} = "{package}"

[tool.setuptools.packages.find]
where = ["src"]

[tool.pytest.ini_options]
testpaths = ["tests"]
pythonpath = ["src"]
"""

README = """\
# pmwatch-{dist}

A [pmwatch](https://pypi.org/project/pmwatch/) detector plugin: `{name}`.

    pip install -e '.[test]'     # pmwatch finds it through its entry point
    pytest                       # its tests, pmwatch's conformance check among them
    pmwatch plugins check {name}  # the same check, on the installed plugin
    pmwatch LOGDIR --once --detector {name}

Its parameters are `[detectors.{name}]` in pmwatch's configuration (`pmwatch config --show`).
"""

MODULE = '''\
"""pmwatch-{dist}: the `{name}` detector (a template made by `pmwatch plugins new`: change the
judging, keep the contract; docs/plugins.md of pmwatch describes it)."""

from __future__ import annotations

import numpy as np
import pmwatch
from pmwatch.detect import MAD_TO_SIGMA, Detector, PMGroup, Population, Verdicts, above, check_number, floors_of, nan_median, quiet_nan


class {cls}(Detector):
    """Each execution's mean per channel against the median of its PM_idx's INFO-only executions.

    Robust z = |E_PMI - median| / max(1.4826 * MAD, ``min_spread`` * max(|median|, floor)), the
    floor of the channel's parameter from ``floors`` (pmwatch's ``[floors]`` table); anomalous
    above ``threshold``. A channel without a sample has no score (NaN), and so is not anomalous.
    """

    name = "{name}"
    description = "robust z of each channel's mean against the PM_idx's median"
    version = "0.1.0"

    def __init__(self, threshold: float = 6.0, min_spread: float = 0.02, floors: dict[str, float] | None = None) -> None:
        check_number("threshold", threshold, above=0)
        check_number("min_spread", min_spread, above=0)
        self.threshold = threshold
        self.min_spread = min_spread
        self.floors = dict(floors or {{}})

    def judge(self, group: PMGroup, population: Population | None) -> Verdicts:
        mean = group.mean  # n x C, NaN where a channel had no sample
        reference = mean[group.info_only] if group.info_only.any() else mean
        with quiet_nan():  # all-NaN channels stay NaN
            median = nan_median(reference)
            mad = nan_median(np.abs(reference - median))
            scale = np.maximum(MAD_TO_SIGMA * mad, self.min_spread * np.maximum(np.abs(median), floors_of(self.floors, group.channels)))
            score = np.abs(mean - median) / scale
        return Verdicts(score, above(score, self.threshold), details={{"median": np.broadcast_to(median, mean.shape).copy()}})


@pmwatch.hookimpl
def pmwatch_register_detectors() -> list[type[Detector]]:
    return [{cls}]
'''

TEST = '''\
"""The `{name}` detector: pmwatch's detector contract, and a hand-made PM group."""

from __future__ import annotations

from pmwatch.testing import check_detector, make_group

from {package} import {cls}


def test_keeps_the_detector_contract():
    check_detector({cls}, params=({{}}, {{"threshold": 2.0}}))


def test_flags_the_odd_one():
    g = make_group([[1.0, 5.0], [1.01, 5.0], [0.99, 5.1], [1.0, 4.9], [1.6, 5.0]], channels=[(1, "angle"), (2, "current")])
    assert {cls}().judge(g, None).pmi_anomalous().tolist() == [False, False, False, False, True]
'''


def _names(name: str) -> dict[str, str]:
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name) or keyword.iskeyword(name):
        raise PmwatchError(
            f"plugins new {name!r}: a detector name is a lower-case identifier (letters, digits, _), e.g. spike_current"
        )
    return {
        "name": name,
        "dist": name.replace("_", "-"),
        "package": f"pmwatch_{name}",
        "cls": "".join(part.capitalize() for part in name.split("_")),
        "pmwatch": __version__,
    }


def write_template(name: str, out: Path) -> list[Path]:
    """Write the plugin template for detector ``name`` into ``out`` (absent or empty); the files written."""
    names = _names(name)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise PmwatchError(f"plugins new: {out} exists and is not an empty directory; choose another DIR")
    package = out / "src" / names["package"]
    files = {
        out / "pyproject.toml": PYPROJECT,
        out / "README.md": README,
        package / "__init__.py": MODULE,
        out / "tests" / f"test_{name}.py": TEST,
    }
    try:
        for path, text in files.items():
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text.format(**names), encoding="utf-8")
        (package / "py.typed").write_text("", encoding="utf-8")
    except OSError as exc:
        raise PmwatchError(f"plugins new: cannot write {exc.filename or out}: {exc.strerror or exc}") from None
    return [*files, package / "py.typed"]
