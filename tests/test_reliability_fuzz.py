"""Fuzzing (hypothesis) of the two parsers that see untrusted log text: the incremental record
reader (pmwatch/parse/xmlstream.py) and the message rules (pmwatch/parse/rules.py).

The record reader, given any bytes in any chunks, never raises (but for a refused DTD), hands
out records and skipped gaps that tile the file in order, does not depend on how the bytes were
chunked, and resumes from its committed offset to the same records. The message rules classify
any text without raising, the same however white space is wrapped, in bounded time, and read
the names, versions and commands of both shipped styles back."""

from __future__ import annotations

import time
from pathlib import Path

from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from pmwatch.config import load_config
from pmwatch.errors import PmwatchError
from pmwatch.parse.rules import ACTIONS, MAX_MESSAGE, MessageRules
from pmwatch.parse.xmlstream import HostileDocument, RecordStream

TAGS = ("DataFrame", "Frame")
DOC = (
    b'<?xml version="1.0" encoding="UTF-8"?>\n<OperationData device="1">\n'
    + b"".join(
        b"  <DataFrame><DateTime>2020-05-19 06:00:%02d.000</DateTime><Level>INFO</Level><Identifier>#MOTION</Identifier>"
        b"<Message>Motion%d:START &amp; more</Message></DataFrame>\n" % (i, i)
        for i in range(12)
    )
    + b'  <Frame tick="160040839975"><Joint id="1" angle="0.12" current="0.5"/><Pose x="1" y="2"/></Frame>\n'
    + b"  <DataFrame/>\n"
)
NOISE = [b"<", b">", b"</DataFrame>", b"<DataFrame>", b"\xff", b"\x00", b"&", b"&amp;", b'"', b"<a>" * 20, b"]]>", b"<!--", b"\n"]
SETTINGS = settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def damaged_documents(draw) -> bytes:
    """The document with a few bytes replaced, inserted or deleted somewhere after its header."""
    data = bytearray(DOC)
    header = DOC.index(b">", DOC.index(b"<OperationData")) + 1
    for _ in range(draw(st.integers(0, 4))):
        at = draw(st.integers(header, len(data)))
        op = draw(st.sampled_from(["replace", "insert", "delete"]))
        piece = draw(st.one_of(st.sampled_from(NOISE), st.binary(min_size=1, max_size=8)))
        if op == "insert":
            data[at:at] = piece
        elif op == "replace":
            data[at : at + len(piece)] = piece
        else:
            del data[at : at + draw(st.integers(1, 40))]
    return bytes(data)


def _read(data: bytes, sizes: list[int], max_record: int = 4096) -> tuple[list, list, RecordStream]:
    """Feed ``data`` in chunks of ``sizes`` (cycled); return (records, skipped, stream)."""
    stream = RecordStream("fuzz.xml", TAGS, max_record_bytes=max_record)
    records, skipped, pos, i = [], [], 0, 0
    while pos < len(data):
        n = sizes[i % len(sizes)]
        i += 1
        r, k = stream.feed(data[pos : pos + n])
        records += [(x.start, x.end, x.tag, x.children) for x in r]
        skipped += [(x.start, x.end) for x in k]
        pos += n
    return records, skipped, stream


@SETTINGS
@given(
    damaged_documents(),
    st.lists(st.integers(1, 300), min_size=1, max_size=6),
    st.lists(st.integers(1, 300), min_size=1, max_size=6),
)
def test_the_record_reader_survives_any_damage_and_any_chunking(data, sizes, other_sizes):
    try:
        records, skipped, stream = _read(data, sizes)
    except HostileDocument:
        assert b"<!" in data  # only a declaration can make it refuse the document
        return
    _check_tiling(data, records, skipped, stream)
    assert _read(data, other_sizes)[:2] == (records, skipped), "the records depend on how the bytes were chunked"


def _check_tiling(data: bytes, records: list, skipped: list, stream: RecordStream) -> None:
    """Records and skipped gaps lie in the file, in order, without overlapping; each record spans
    its own start tag to its end; the committed offset is the end of what was handed out."""
    spans = sorted([(a, b) for a, b, _, _ in records] + skipped)
    for (a, b), (c, _) in zip(spans, spans[1:]):
        assert a < b <= c, "records and gaps overlap or run backwards"
    assert all(0 <= a < b <= len(data) for a, b in spans)
    assert stream.committed <= len(data) and stream.pending_bytes == len(data) - stream.committed
    assert not spans or spans[-1][1] <= stream.committed
    for start, end, tag, _ in records:
        assert data[start:end].lstrip(b"<").lower().startswith(tag.lower().encode()) and data[end - 1 : end] == b">"


@SETTINGS
@given(damaged_documents(), st.integers(1, 200), st.integers(0, 2))
def test_resuming_at_the_committed_offset_gives_the_same_records(data, step, restarts):
    try:
        whole, _, _ = _read(data, [len(data)])
    except HostileDocument:
        return
    stream = RecordStream("fuzz.xml", TAGS, max_record_bytes=4096)
    got, pos, done = [], 0, 0
    while pos < len(data):
        records, _ = stream.feed(data[pos : pos + step])
        got += [(x.start, x.end, x.tag, x.children) for x in records]
        pos += step
        if done < restarts and stream.header is not None and stream.committed > 0 and not stream.broken:
            done += 1  # a restart: a new reader from the committed offset, as after a checkpoint
            pos = stream.committed
            stream = RecordStream("fuzz.xml", TAGS, header=stream.header, offset=pos, max_record_bytes=4096)
    assert got == whole


@SETTINGS
@given(st.binary(max_size=3000), st.lists(st.integers(1, 500), min_size=1, max_size=4))
def test_the_record_reader_never_raises_on_arbitrary_bytes(data, sizes):
    data = b'<OperationData device="1">' + data
    try:
        records, skipped, stream = _read(data, sizes)
    except HostileDocument:
        return
    _check_tiling(data, records, skipped, stream)


RULES = MessageRules(load_config(Path("/dev/null")).get("styles"))
IDENTIFIERS = st.sampled_from(["#BOOT", "#PROGRAM", "#MOTION", "#EVENT", "", "#motion"])
NAME = st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,15}", fullmatch=True)
NUMBER = st.from_regex(r"-?[0-9]{1,3}(\.[0-9]{1,3})?", fullmatch=True)


@SETTINGS
@given(IDENTIFIERS, st.text(max_size=400))
def test_message_rules_classify_any_text_without_raising(identifier, message):
    for style in RULES.styles:
        action = RULES.classify(style, identifier, message)
        assert action is None or action.kind in ACTIONS
    style = RULES.detect(identifier, message)
    assert style is None or RULES.classify(style, identifier, message) is not None


@SETTINGS
@given(IDENTIFIERS, st.text(alphabet=st.sampled_from("ab:=(),_ "), max_size=200), st.sampled_from([" ", "\n", "\t  ", "\r\n  "]))
def test_message_rules_do_not_depend_on_how_white_space_is_wrapped(identifier, message, blank):
    assume(" " in message)
    wrapped = blank + message.replace(" ", blank) + blank
    for style in RULES.styles:
        assert RULES.classify(style, identifier, wrapped) == RULES.classify(style, identifier, message)


def test_message_rules_take_bounded_time_on_adversarial_messages():
    """Long runs of blanks and repeated near-matches: each classified in well under a second
    (before white space was normalised, 4,000 blanks took over a minute)."""
    n = 64 * 1024  # the longest text a record may carry
    messages = [
        " " * n,
        " a" * (n // 2),
        "m:info" + " motion=f(" * (MAX_MESSAGE // 10),
        "a:info" + " programName=a programVersion" * (n // 28),
        "on: " + "a" * n + " x",
        "start: " + " " * n + "x",
        "m : " * (n // 4),
        "off: x(" + "a" * n,
    ]
    for message in messages:
        for identifier in ("#BOOT", "#PROGRAM", "#MOTION"):
            started = time.perf_counter()
            for style in RULES.styles:
                RULES.classify(style, identifier, message)
            assert time.perf_counter() - started < 1.0, (identifier, message[:40])


@SETTINGS
@given(
    NAME,
    NAME,
    st.integers(1, 255),
    st.lists(NUMBER, min_size=6, max_size=6),
    st.from_regex(r"[0-9]\.[0-9]\.[0-9]", fullmatch=True),
)
def test_both_styles_read_their_fields_back(program, motion, run, pose, version):
    command = f"movePose({','.join(pose)})"
    a = {
        ("#PROGRAM", f"{program}:ON({run}/255)"): ("program_on", {"name": program, "run": f"{run}/255"}),
        ("#PROGRAM", f"{program}:INFO, programName={program}, programVersion={version}"): (
            "program_info",
            {"name": program, "version": version},
        ),
        ("#MOTION", f"{motion}:START"): ("motion_start", {"name": motion}),
        ("#MOTION", f"{motion}:INFO, motion={command}, startPos=(0,0,0,0,0,0), targetPos=({','.join(pose)})"): (
            "motion_info",
            {"name": motion, "command": command, "target_pos": f"({','.join(pose)})"},
        ),
        ("#MOTION", f"{motion}:END"): ("motion_end", {"name": motion}),
        ("#PROGRAM", f"{program}:OFF"): ("program_off", {"name": program}),
    }
    b = {
        ("#PROGRAM", f"ON: {program}({run}) ver_{version}"): (
            "program_on",
            {"name": program, "run": str(run), "version": version},
        ),
        ("#MOTION", f"START: {command.lower()}"): ("motion_start", {"command": command.lower()}),
        ("#MOTION", f"END: {command.lower()}"): ("motion_end", {"command": command.lower()}),
        ("#PROGRAM", f"OFF: {program}({run})"): ("program_off", {"name": program}),
    }
    for style, table in (("A", a), ("B", b)):
        for (identifier, message), (kind, fields) in table.items():
            action = RULES.classify(style, identifier, message)
            assert action is not None and action.kind == kind, (style, message)
            for key, value in fields.items():
                assert getattr(action, key) == value, (style, message, key)


RULE_TABLES = st.dictionaries(
    st.sampled_from([*ACTIONS, "bogus"]),
    st.one_of(
        st.fixed_dictionaries(
            {
                "identifier": st.sampled_from(["#BOOT", "#MOTION", 3]),
                "pattern": st.text(alphabet=st.sampled_from(r"ab()[]?*+\:P<>{}^$"), max_size=12),
            }
        ),
        st.text(max_size=5),
        st.integers(),
    ),
    max_size=3,
)


@SETTINGS
@given(RULE_TABLES)
def test_a_configured_style_is_accepted_or_refused_with_a_message(table):
    try:
        config = load_config(Path("/dev/null"), {"styles.C": table})
    except PmwatchError as exc:
        assert "styles" in str(exc)
        return
    rules = MessageRules(config.get("styles"))
    for identifier, message in (("#BOOT", "Boot:ON"), ("#MOTION", "ab"), ("#MOTION", "")):
        action = rules.classify("C", identifier, message)
        assert action is None or action.kind in table
