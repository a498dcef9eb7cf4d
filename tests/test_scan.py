"""The C scanner (``pmwatch/parse/_scan.c``) against what it replaces: the skeleton and runs of
the numpy passes, and each run's value as Python's ``float`` reads it, bit for bit."""

from __future__ import annotations

import math
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from pmwatch.parse import bulk

_scan = bulk._scan
pytestmark = pytest.mark.skipif(_scan is None, reason="pmwatch was built without its C scanner")

EDGES = [
    "0",
    "-0",
    "-0.0",
    "00.000",
    ".5",
    "-.5",
    "5.",
    "-",
    ".",
    "-.",
    "1-2",
    "--1",
    "1..2",
    "1.2.3",
    "0" * 30,
    "0." + "0" * 30 + "1",
    "9007199254740992",
    "9007199254740993",
    "-9007199254740993.5",
    "1" * 19,
    "1" * 20,
    "1" * 400,
    "0.1",
    "0.2",
    "0.30000000000000004",
    "1.7976931348623157",
    "2.2250738585072014",
    "4.9406564584124654",
    "123456789012345678.9",
    "0." + "1" * 22,
    "0." + "1" * 23,
]


def _float_or_none(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _bits(x: float) -> bytes:
    return struct.pack("<d", x)


@st.composite
def numeric_text(draw: st.DrawFn) -> str:
    """Runs of numeric characters: numbers as logs write them, and anything else of -.0-9."""
    kind = draw(st.integers(0, 5))
    if kind == 0:
        return draw(st.sampled_from(EDGES))
    if kind == 1:
        return draw(st.text("-.0123456789", min_size=1, max_size=45))
    value = draw(st.floats(allow_nan=False, allow_infinity=False))
    text = repr(value) if kind == 2 else f"{value:.{draw(st.integers(0, 25))}f}"
    return text if "e" not in text else str(draw(st.integers(-(10**25), 10**25)))


@settings(max_examples=2000, deadline=None)
@given(numeric_text())
@example("-1.5")
def test_a_run_is_read_as_float_reads_it(text):
    skeleton, start, length, value, bad = _scan.scan(f'<a v="{text}"/>'.encode())
    assert skeleton == b'<a v=""/>'
    assert np.frombuffer(start, np.int64).tolist() == [6] and np.frombuffer(length, np.int64).tolist() == [len(text)]
    want = _float_or_none(text)
    assert bad == (b"\x01" if want is None else b"\x00")
    got = np.frombuffer(value, np.float64)[0]
    assert _bits(got) == _bits(want if want is not None else 0.0)  # -0.0 and 0.0 differ


@settings(max_examples=500, deadline=None)
@given(st.lists(st.one_of(numeric_text(), st.text(' <>/="\nxyzé', min_size=1, max_size=8)), max_size=40))
def test_a_window_splits_as_the_numpy_passes_split_it(parts):
    data = "".join(parts).encode()
    if not data:
        return
    compiled = bulk.runs_of(data)
    skeleton, start, length, _, _ = _scan.scan(data)
    assert compiled.skeleton == skeleton
    saved, bulk._scan = bulk._scan, None
    try:
        plain = bulk.runs_of(data)
    finally:
        bulk._scan = saved
    assert plain.value is None
    assert compiled.skeleton == plain.skeleton == data.translate(None, bulk.NUMERIC)
    assert compiled.start.tolist() == plain.start.tolist() and compiled.length.tolist() == plain.length.tolist()
    for at, size, v, b in zip(compiled.start, compiled.length, compiled.value, compiled.bad):
        want = _float_or_none(data[at : at + size].decode())
        assert bool(b) == (want is None)
        assert want is None or _bits(v) == _bits(want) or (math.isnan(v) and math.isnan(want))


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=3000))
def test_any_bytes_split_as_the_numpy_passes_split_them(data):
    if not data:
        return
    skeleton, start, length, value, bad = _scan.scan(data)
    assert skeleton == data.translate(None, bulk.NUMERIC)
    saved, bulk._scan = bulk._scan, None
    try:
        plain = bulk.runs_of(data)
    finally:
        bulk._scan = saved
    assert np.frombuffer(start, np.int64).tolist() == plain.start.tolist()
    assert np.frombuffer(length, np.int64).tolist() == plain.length.tolist()
    assert len(value) == 8 * len(plain.start) and len(bad) == len(plain.start)


def test_a_window_of_many_runs_keeps_every_one():
    """Far more runs than the scanner's first arrays hold (they grow as it goes)."""
    data = b"".join(b'<v x="%d.%d"/>' % (i, i % 7) for i in range(50_000))
    skeleton, start, length, value, bad = _scan.scan(data)
    assert skeleton == b'<v x=""/>' * 50_000 and bad == b"\x00" * 50_000
    assert np.frombuffer(value, np.float64).tolist() == [float(f"{i}.{i % 7}") for i in range(50_000)]
    assert np.frombuffer(start, np.int64)[-1] == data.rindex(b'x="') + 3


def test_a_window_of_nothing_but_numbers_or_none():
    assert _scan.scan(b"") == (b"", b"", b"", b"", b"")
    skeleton, start, length, value, bad = _scan.scan(b"12.5")
    assert skeleton == b"" and np.frombuffer(value, np.float64).tolist() == [12.5] and bad == b"\x00"
    assert _scan.scan(b"abc")[0] == b"abc"
    with pytest.raises(TypeError):
        _scan.scan("12.5")


def test_the_reading_process_reads_without_loading_arrow():
    """With the scanner, reading a sensing file needs numpy only: the reading process does not
    load Arrow (0.06 s of its start, and about 10 MB)."""
    code = (
        "import sys\n"
        "from pmwatch.channels import Channels\n"
        "from pmwatch.parse.sensing_reader import SensingFile, SensingReader\n"
        "import pmwatch.parse.readers\n"
        "reader = SensingReader(SensingFile('f', '1', None, 0, False, 10, 1 << 20, ()), Channels())\n"
        "parsed = reader.feed(open(sys.argv[1], 'rb').read())\n"
        "assert len(parsed.samples) > 10_000 and not parsed.problems, parsed.problems\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'pyarrow'))\n"
    )
    root = Path(__file__).resolve().parents[1]
    out = subprocess.run(
        [sys.executable, "-c", code, str(root / "sample_logs" / "SensingData.xml")],
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.strip() == "[]"
