"""The incremental record reader: complete records only, exact offsets, safe, resumable."""

from __future__ import annotations

import gc
import time
import tracemalloc
import weakref

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.parse.xmlstream import HostileDocument, RecordStream

pytestmark = pytest.mark.unit  # in-process and quick: `python -m pytest -m unit` runs in seconds

DOC = (
    b'<?xml version="1.0" encoding="UTF-8"?>\n<OperationData device="7">\n'
    b"  <DataFrame><DateTime>2020-05-19 14:22:30.001</DateTime><Message>Boot:ON &amp; more</Message></DataFrame>\n"
    b"  <DataFrame><DateTime>2020-05-19 14:22:31.001</DateTime><Message><![CDATA[a <b>]]></Message></DataFrame>\n"
    b"  <DataFrame/>\n"
    b"  <!-- a comment --><DataFrame><Message>\xc3\xa9t\xc3\xa9</Message></DataFrame>\n"
)


def _read_all(data: bytes, sizes: list[int]) -> tuple[list, list, RecordStream]:
    stream = RecordStream("f", ("DataFrame",))
    records, skipped, pos = [], [], 0
    i = 0
    while pos < len(data):
        n = sizes[i % len(sizes)] if sizes else len(data)
        i += 1
        r, k = stream.feed(data[pos : pos + n])
        records += r
        skipped += k
        pos += n
    return records, skipped, stream


def test_records_offsets_and_text():
    records, skipped, stream = _read_all(DOC, [])
    assert not skipped
    assert [r.tag for r in records] == ["DataFrame"] * 4
    assert records[0].children[1][2] == "Boot:ON & more"
    assert records[1].children[1][2] == "a <b>"
    assert records[3].children[0][2] == "été"
    for r in records:
        assert DOC[r.start : r.start + 10] == b"<DataFrame"
        assert DOC[r.end - 1 : r.end] == b">"
    assert stream.committed == records[-1].end
    assert stream.root_attrs == {"device": "7"}
    assert stream.header == b'<?xml version="1.0" encoding="UTF-8"?>\n<OperationData device="7">'


def test_a_closed_stream_is_freed_without_the_garbage_collector():
    """A finished file's stream goes with its parser and buffers as soon as it is dropped (the
    parser's handlers would otherwise hold it in a cycle until a full collection)."""
    records, _, stream = _read_all(DOC + b"</OperationData>\n", [])
    assert stream.finished and len(records) == 4
    gone = weakref.ref(stream)
    gc.disable()
    try:
        stream.close()
        del stream
        assert gone() is None
    finally:
        gc.enable()


def test_half_written_record_is_held_until_complete():
    cut = DOC.index(b"<Message><![CDATA") + 5
    stream = RecordStream("f", ("DataFrame",))
    first, _ = stream.feed(DOC[:cut])
    assert len(first) == 1 and stream.pending_bytes > 0
    rest, _ = stream.feed(DOC[cut:])
    assert len(rest) == 3


@settings(max_examples=200, deadline=None)
@given(st.lists(st.integers(min_value=1, max_value=40), min_size=1, max_size=20), st.integers(min_value=0, max_value=3))
def test_chunking_and_resuming_give_the_same_records(sizes, restart_after):
    whole, _, _ = _read_all(DOC, [])
    expected = [(r.start, r.end, r.children) for r in whole]
    # feed in the given chunk sizes, resuming from the committed offset with a new reader
    stream = RecordStream("f", ("DataFrame",))
    got, pos, i, restarted_at = [], 0, 0, -1
    while pos < len(DOC):
        n = sizes[i % len(sizes)]
        i += 1
        records, _ = stream.feed(DOC[pos : pos + n])
        got += [(r.start, r.end, r.children) for r in records]
        pos += n
        # a restart re-reads from the committed offset (a half-read record is read again)
        if restart_after and i % (restart_after + 1) == 0 and stream.header is not None and stream.committed > restarted_at:
            pos = restarted_at = stream.committed
            stream = RecordStream("f", ("DataFrame",), header=stream.header, offset=pos)
    assert got == expected


def test_damaged_records_are_skipped_and_reading_goes_on():
    bad = (
        b"<Op><DataFrame><A>1</A></DataFrame>"
        b"<DataFrame><A>\xff\xfe</A></DataFrame>"  # invalid UTF-8
        b"<DataFrame><A>2</A><DataFrame><A>3</A></DataFrame>"  # unclosed, then a good one
        b"<DataFrame><A>&undefined;</A></DataFrame>"
        b"\x00\x01garbage<<<"
        b"<DataFrame><A>4</A></DataFrame>"
    )
    records, skipped, _ = _read_all(bad, [7])
    assert [r.children[0][2] for r in records] == ["1", "3", "4"]
    assert len(skipped) == 3  # the record with the undefined entity and the garbage after it are one gap
    reasons = " ".join(k.reason for k in skipped)
    assert "invalid token" in reasons and "inside another record" in reasons and "undefined entity" in reasons
    for k in skipped:
        assert bad[k.end : k.end + 10] == b"<DataFrame"


@pytest.mark.parametrize(
    "doc",
    [
        b'<?xml version="1.0"?><!DOCTYPE l [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">'
        b'<!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;"><!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">]><Op><DataFrame>&d;&d;&d;</DataFrame></Op>',
        b'<?xml version="1.0"?><!DOCTYPE l [<!ENTITY x "'
        + b"x" * 100_000
        + b'">]><Op><DataFrame>'
        + b"&x;" * 1000
        + b"</DataFrame></Op>",
        b'<?xml version="1.0"?><!DOCTYPE l [<!ENTITY x SYSTEM "file:///etc/passwd">]><Op><DataFrame>&x;</DataFrame></Op>',
        b'<?xml version="1.0"?><!DOCTYPE Op SYSTEM "http://example.invalid/op.dtd"><Op><DataFrame/></Op>',
    ],
    ids=["billion-laughs", "quadratic-blowup", "xxe-local-file", "external-dtd"],
)
def test_hostile_documents_are_refused_quickly_and_cheaply(doc):
    tracemalloc.start()
    started = time.perf_counter()
    with pytest.raises(HostileDocument):
        RecordStream("f", ("DataFrame",)).feed(doc)
    elapsed = time.perf_counter() - started
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert elapsed < 1.0
    assert peak < 10 * 1024 * 1024


def test_huge_text_node_and_deep_nesting_are_bounded():
    huge = b"<Op><DataFrame><A>" + b"x" * (5 << 20) + b"</A></DataFrame><DataFrame><A>ok</A></DataFrame></Op>"
    tracemalloc.start()
    records, skipped, _ = _read_all(huge, [1 << 20])
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert [r.children[0][2] for r in records] == ["ok"]
    assert len(skipped) == 1
    assert peak < 24 * 1024 * 1024
    deep = b"<Op><DataFrame>" + b"<a>" * 100 + b"</a>" * 100 + b"</DataFrame><DataFrame><A>ok</A></DataFrame></Op>"
    records, skipped, _ = _read_all(deep, [50])
    assert [r.children[0][2] for r in records] == ["ok"] and len(skipped) == 1
