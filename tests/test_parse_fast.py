"""Bulk reading of sensing records gives exactly what expat alone gives: samples, problems, skipped
regions, committed offsets, after every chunk, on regular and irregular logs; with the C scanner
and with the numpy and Arrow passes that stand in for it where it was not built."""

from __future__ import annotations

import re
from functools import partial

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pmwatch.channels import Channels
from pmwatch.parse import bulk as bulk_module
from pmwatch.parse.bulk import Block, BulkReader
from pmwatch.parse.sensing import RECORD_TAGS, SensingDecoder, layout
from pmwatch.parse.xmlstream import HostileDocument, RecordStream
from pmwatch.timebase import latest_tick

HEAD = b'<?xml version="1.0" encoding="UTF-8"?>\n<SensingData device="1" tickUnit="10ms">\n'
JOINT_PARAMS = ("angle", "current", "voltage", "temperature")
POSE_PARAMS = ("x", "y", "z", "roll", "pitch", "yaw")
#: Attribute values, numbers and not: Python's float and int are the judges of what they mean.
ODD_NUMBERS = [
    "1e5",
    "nan",
    "inf",
    "",
    "-",
    ".",
    "1-2",
    "1.2.3",
    "007",
    "-0",
    "-0.0",
    "5.",
    ".5",
    "-.5",
    "+1",
    "1_0",
    " 1",
    "1 ",
    "9" * 30,
    "0." + "1234567890" * 3,
    "&#49;.5",
    "1&amp;",
    "&undefined;",
    "\xc3\xa9",
    "0x10",
    "1" * 41,
]
ODD_TICKS = ["x", "1.5", "-5", "0007", "", "1" * 20, "1e3", "+5", " 15", "9" * 14, "-158986922868"]


@pytest.fixture(params=["compiled", "numpy"], autouse=True)
def scanner(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Each test reads with the C scanner, and again with the passes that stand in for it."""
    if request.param == "numpy":
        monkeypatch.setattr(bulk_module, "_scan", None)
    elif bulk_module._scan is None:
        pytest.skip("pmwatch was built without its C scanner")
    return request.param


def _num(draw: st.DrawFn) -> str:
    kind = draw(st.integers(0, 9))
    if kind == 0:
        return draw(st.sampled_from(ODD_NUMBERS))
    value = draw(st.floats(-1e4, 1e4, allow_nan=False))
    digits = draw(st.integers(0, 9))
    return f"{value:.{digits}f}" if kind > 2 else repr(value)


@st.composite
def frame(draw: st.DrawFn, tick: int) -> bytes:
    """A frame-shape record, usually regular, sometimes not in one of many ways."""
    odd = draw(st.integers(0, 7)) == 0
    tick_text = draw(st.sampled_from(ODD_TICKS)) if odd and draw(st.booleans()) else str(tick)
    joints = 7 if odd and draw(st.booleans()) else 6
    params = list(JOINT_PARAMS)
    if odd and draw(st.booleans()):
        params.append(draw(st.sampled_from(["torque", "speed", "foo"])))
    lines = [f'  <Frame tick="{tick_text}">\n']
    for j in range(1, joints + 1):
        names = list(params)
        if odd and draw(st.booleans()):
            names = draw(st.permutations(names))
        if draw(st.integers(0, 30)) == 0:
            names = names[: draw(st.integers(0, len(names)))]  # a gap
        attrs = " ".join(f'{p}="{_num(draw) if odd else f"{draw(st.floats(-50, 50)):.4f}"}"' for p in names)
        ident = draw(st.sampled_from(["a", "1.0", "-1", "", "07"])) if odd and draw(st.integers(0, 3)) == 0 else str(j)
        lines.append(f'    <Joint id="{ident}" {attrs}/>\n')
    pose = " ".join(f'{p}="{draw(st.floats(-1, 1)):.6f}"' for p in POSE_PARAMS if draw(st.integers(0, 40)))
    lines.append(f"    <Pose {pose}/>\n  </Frame>\n")
    text = "".join(lines)
    if odd:
        text = draw(
            st.sampled_from(
                [
                    text,
                    text.replace("\n", "\r\n"),
                    text.replace('"', "'"),
                    text.replace("<Pose", "<!-- a comment 1.5 --><Pose"),
                    text.replace("  </Frame>", "  12.5</Frame>"),
                    text.replace("</Frame>", "</Frame >"),
                    text.replace("<Joint", "<Joint1", 1),
                    text.replace('tick="', 'tick="1', 1),
                    text.replace("<Frame", "<frame").replace("</Frame", "</frame"),
                    text[: len(text) // 2],  # cut: the rest is damage
                    text.replace("<Pose", "<Pose \udcff"),
                    text.replace("<Pose", "<Frame><Pose").replace("</Frame>", "</Frame></Frame>"),
                    text.replace("<Pose", "<Pose><Sub x='1'/></Pose><Pose"),
                    f'  <Frame tick="{tick}"/>\n',
                    "  junk 42 <?pi 1?>\n" + text,
                ]
            )
        )
    return text.encode("utf-8", "surrogateescape")


@st.composite
def value_record(draw: st.DrawFn, tick: int) -> bytes:
    """A value-shape record, usually regular, sometimes not."""
    joint, sensor = draw(st.sampled_from([(1, "angle"), (2, "current"), (3, "voltage"), (0, "x"), (0, "yaw"), ("pose", "z")]))
    fields = [
        ("tickCount", str(tick)),
        ("deviceId", "1"),
        ("jointId", str(joint)),
        ("sensorId", sensor),
        ("unit", "rad"),
        ("sensingValue", f"{draw(st.floats(-50, 50)):.5f}"),
    ]
    if draw(st.integers(0, 6)) == 0:
        i = draw(st.integers(0, len(fields) - 1))
        change = draw(st.sampled_from(["drop", "odd", "pad", "dup", "device", "unit2"]))
        if change == "drop":
            del fields[i]
        elif change == "odd":
            fields[i] = (fields[i][0], draw(st.sampled_from(ODD_NUMBERS + ODD_TICKS + ["tcp", "2"])))
        elif change == "pad":
            fields[i] = (fields[i][0], f" {fields[i][1]} ")
        elif change == "dup":
            fields.append((fields[i][0], draw(st.sampled_from(["3", "0.5", "angle"]))))
        elif change == "device":
            fields[1] = ("deviceId", draw(st.sampled_from(["2", "01", "robot"])))
        else:
            fields[4] = ("unit", "m/s2")
    body = "".join(f"<{k}>{v}</{k}>" for k, v in fields)
    return f"  <DataFrame>{body}</DataFrame>\n".encode("utf-8", "surrogateescape")


@st.composite
def document(draw: st.DrawFn) -> bytes:
    shape = draw(st.sampled_from(["frame", "value", "mixed"]))
    n = draw(st.integers(1, 80))
    tick = 158986922868
    parts = [HEAD]
    for _ in range(n):
        tick += draw(st.sampled_from([1, 1, 1, 0, -1, 2]))
        use_frame = shape == "frame" or (shape == "mixed" and draw(st.booleans()))
        parts.append(draw(frame(tick)) if use_frame else draw(value_record(tick)))
    if draw(st.booleans()):
        parts.append(draw(st.sampled_from([b"</SensingData>\n", b"</SensingData>\n  junk", b"</SensingData>  \n"])))
    return b"".join(parts)


def _read(doc: bytes, sizes: list[int], restarts: set[int], bulk: bool, max_record: int) -> tuple[list, list]:
    """Feed ``doc`` in chunks of ``sizes``, restarting from the committed offset after the feeds in
    ``restarts``; return what every feed gave (decoded) and the channels."""
    channels = Channels()
    decoder = SensingDecoder("f", "1", 10, channels)

    def stream(header: bytes | None = None, offset: int = 0, damaged: bool = False) -> RecordStream:
        reader = BulkReader(partial(layout, device="1"), max_record, latest_tick(10)) if bulk else None
        return RecordStream(
            "f", RECORD_TAGS, header=header, offset=offset, max_record_bytes=max_record, damaged=damaged, bulk=reader
        )

    s = stream()
    out, pos, i = [], 0, 0
    while pos < len(doc):
        n = sizes[i % len(sizes)]
        items, skipped = s.feed(doc[pos : pos + n])
        pos += n
        samples, problems = decoder.decode(items)
        out.append(
            (
                s.committed,
                s.pending_bytes,
                s.broken,
                s.finished,
                [(k.start, k.end, k.reason) for k in skipped],
                samples.t.tolist(),
                samples.ch.tolist(),
                samples.val.view(np.int64).tolist(),
                [(p.kind, p.offset, p.message) for p in problems],
            )
        )
        if i in restarts and s.header is not None:
            pos = s.committed
            s = stream(s.header, s.committed, s.broken)
        i += 1
    return out, channels.keys


@settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.function_scoped_fixture],
)
@given(
    document(),
    st.lists(st.integers(1, 5000), min_size=1, max_size=8),
    st.sets(st.integers(0, 30), max_size=3),
    st.sampled_from([1 << 20, 1 << 20, 1200]),
)
def test_bulk_reading_equals_expat(doc, sizes, restarts, max_record):
    assert _read(doc, sizes, restarts, True, max_record) == _read(doc, sizes, restarts, False, max_record)


def _blocks(doc: bytes) -> list[Block]:
    s = RecordStream("f", RECORD_TAGS, bulk=BulkReader(partial(layout, device="1"), 1 << 20, latest_tick(10)))
    items, _ = s.feed(doc)
    return [i for i in items if isinstance(i, Block)]


def test_regular_logs_are_read_in_bulk():
    frames = b"".join(
        f'  <Frame tick="{t}">\n    <Joint id="1" angle="0.{t % 97:05d}" current="-1.5"/>\n    <Pose x="0.2"/>\n  </Frame>\n'.encode()
        for t in range(1000, 3000)
    )
    blocks = _blocks(HEAD + frames)
    assert sum(len(b) for b in blocks) > 1900
    values = b"".join(
        f"  <DataFrame><tickCount>{t // 3}</tickCount><deviceId>1</deviceId><jointId>{t % 3}</jointId>"
        f"<sensorId>{['angle', 'current', 'x'][t % 3]}</sensorId><unit>A</unit><sensingValue>{t}.5</sensingValue></DataFrame>\n".encode()
        for t in range(3000, 9000)
    )
    blocks = _blocks(HEAD + values)
    assert sum(len(b) for b in blocks) > 5900 and len(blocks[-1].templates) == 3


def _regular_frame(t: int) -> bytes:
    joints = "".join(
        f'    <Joint id="{j}" angle="{(t * j) % 1000 / 997:.5f}" current="-{j}.{t % 10}" voltage="11.9{t % 7}" temperature="24.0000"/>\n'
        for j in range(1, 7)
    )
    return f'  <Frame tick="{t}">\n{joints}    <Pose x="0.2{t % 5}" y="-0.00{t % 3}" z="0.1" roll="0" pitch="-0" yaw="1.5"/>\n  </Frame>\n'.encode()


def _regular_value(t: int) -> bytes:
    joint, sensor = [(1, "angle"), (2, "current"), (0, "yaw")][t % 3]
    return (
        f"  <DataFrame><tickCount>{t // 3}</tickCount><deviceId>1</deviceId><jointId>{joint}</jointId>"
        f"<sensorId>{sensor}</sensorId><unit>rad</unit><sensingValue>{t % 17}.25</sensingValue></DataFrame>\n"
    ).encode()


def _frame_without(t: int, dropped: str) -> bytes:
    """A regular frame whose joints lack the attribute ``dropped`` ("": none): another layout."""
    return re.sub(f' {dropped}="[^"]*"'.encode(), b"", _regular_frame(t)) if dropped else _regular_frame(t)


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.function_scoped_fixture],
)
@given(
    st.lists(st.tuples(st.sampled_from(["", "current", "voltage"]), st.integers(1, 70)), min_size=1, max_size=12),
    st.sampled_from([[1 << 20], [5000], [777, 4096]]),
)
def test_runs_of_layouts_equal_expat(runs, sizes):
    """Runs of records of a few layouts, long and short, in any order: read in bulk (runs of one
    layout compared as one, the rest looked up record by record) exactly as expat reads them."""
    t, records = 158986922868, []
    for dropped, count in runs:
        records += [_frame_without(t + i, dropped) for i in range(count)]
        t += count
    doc = HEAD + b"".join(records) + b"</SensingData>\n"
    assert _read(doc, sizes, set(), True, 1 << 20) == _read(doc, sizes, set(), False, 1 << 20)
    if sizes == [1 << 20] and len(records) > 20:
        assert sum(len(b) for b in _blocks(doc)) >= len(records) // 2


FRAME_CHANGES = [
    (b"<Joint", b"<Joint1"),
    (b"angle=", b"angle2="),
    (b'angle="0', b'angle="'),
    (b'current="-', b'current="1e5'),
    (b'current="-', b'current="nan'),
    (b'current="-', b'current="--'),
    (b'current="-', b'current="1-'),
    (b'current="-', b'current="00'),
    (b'voltage="11.9', b'voltage="11.'),
    (b'temperature="24.0000"', b'temperature=".5"'),
    (b'temperature="24.0000"', b'temperature=""'),
    (b'temperature="24.0000"', b'temperature="5."'),
    (b'temperature="24.0000"', b'temperature="+1"'),
    (b'id="2"', b'id="07"'),
    (b'id="2"', b'id="1.0"'),
    (b'id="2"', b'id="-1"'),
    (b'id="2"', b'id="200"'),
    (b'id="2"', b'id="a"'),
    (b"  </Frame>\n", b"  </Frame>\n12"),
    (b"  </Frame>\n", b"  7</Frame>\n"),
    (b"\n    <Pose", b"\n 5  <Pose"),
    (b'x="0.2', b'x="&#49;'),
    (b"<Pose", b"<!-- 1 --><Pose"),
    (b'yaw="1.5"', b'yaw="' + b"1" * 41 + b'"'),
    (b'tick="', b'tick="99999999999999999999'),
    (b'tick="', b'tick="9'),
    (b'tick="', b'tick="-'),
    (b'">\n    <Joint id="1"', b'.0">\n    <Joint id="1"'),
    (b'    <Joint id="3"', b'    <Joint id="3" torque="1"'),
    (b'yaw="1.5"', b'yaw="1\xff"'),
    (b"  </Frame>\n", b""),
    (b"/>\n  </Frame>", b">\n  </Frame>"),
    (b'roll="0"', b"roll='0'"),
    (b"<Pose", b"<Pose><Sub a='1'/></Pose><Pose"),
    (b"  <Frame", b"  <Frame><Frame"),
    (b"  <Frame", b'  <Frame x="1"'),
]
VALUE_CHANGES = [
    (b"<deviceId>1<", b"<deviceId>2<"),
    (b"<deviceId>1<", b"<deviceId>01<"),
    (b"<jointId>1<", b"<jointId>tcp<"),
    (b"<jointId>1<", b"<jointId>200<"),
    (b"<sensingValue>", b"<sensingValue> "),
    (b".25</sensingValue>", b"e5</sensingValue>"),
    (b"</tickCount>", b".5</tickCount>"),
    (b"<unit>rad</unit>", b"<unit>m2</unit>"),
    (b"<tickCount>", b"<tickCount>99"),
    (b"<sensorId>angle</sensorId>", b""),
    (b"<sensorId>angle", b"<sensorId>angle1"),
    (b"</DataFrame>", b"<sensingValue>7</sensingValue></DataFrame>"),
    (b"<tickCount>", b"<tickCount>-"),
]


@pytest.mark.parametrize("shape, change", [("frame", c) for c in FRAME_CHANGES] + [("value", c) for c in VALUE_CHANGES])
def test_irregular_records_among_regular_ones(shape, change):
    make = _regular_frame if shape == "frame" else _regular_value
    records = [make(t) for t in range(158986922868, 158986922868 + 600)]
    for i in (3, 300, 301, 450):  # early (while learning) and amid bulk runs
        old, new = change
        records[i] = records[i].replace(old, new, 1)
    doc = HEAD + b"".join(records) + b"</SensingData>\n"
    for sizes in ([len(doc)], [777], [4096, 13]):
        assert _read(doc, sizes, {2}, True, 1 << 20) == _read(doc, sizes, {2}, False, 1 << 20)
    assert sum(len(b) for b in _blocks(doc)) > 400


@pytest.mark.parametrize("bulk", [True, False])
def test_hostile_documents_are_refused_in_bulk_too(bulk):
    doc = (
        HEAD.replace(b"<SensingData", b'<!DOCTYPE s [<!ENTITY a "1">]><SensingData')
        + b'  <Frame tick="1"><Pose x="&a;"/></Frame>\n' * 50
    )
    with pytest.raises(HostileDocument):
        _read(doc, [100], set(), bulk, 1 << 20)


EMPTY_FRAMES = ['  <Frame tick="{t}"></Frame>\n', '  <Frame tick="{t}"/>\n', '  <Frame tick="{t}">\n  </Frame>\n']


@pytest.mark.parametrize("form", EMPTY_FRAMES)
@pytest.mark.parametrize("every", [37, 5, 2])
def test_empty_frames_among_regular_ones(form, every):
    """A sensor dropout writes frames without a joint: a template with no samples. Blocks that hold
    it beside one template with samples were read as if every record were of that template (the
    numbers of the next records, ticks among them, taken for joint ids and values)."""
    t0 = 158986922868
    records = [
        form.format(t=t).encode() if i % every == every - 1 else _regular_frame(t) for i, t in enumerate(range(t0, t0 + 900))
    ]
    records[600:606] = [form.format(t=t0 + 600 + i).encode() for i in range(6)]  # a dropout of several frames
    doc = HEAD + b"".join(records) + b"</SensingData>\n"
    for sizes in ([len(doc)], [777], [4096, 13]):
        bulk, expat = _read(doc, sizes, {2}, True, 1 << 20), _read(doc, sizes, {2}, False, 1 << 20)
        assert bulk == expat
    assert sum(len(b) for b in _blocks(doc)) > 400  # read in bulk, empty frames and all
