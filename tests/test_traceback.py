"""Tracebacks' batched parts: the events near many anomalies and their ISO times, against the
one-at-a-time definitions they replace in reports."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.detect.engine import DetectionEngine
from pmwatch.detect.records import events_near_each
from pmwatch.results.trace import events_near
from pmwatch.timebase import iso_utc, iso_utc_many

BEFORE_MS, AFTER_MS = 50, 30


def _near_one_by_one(events: list[dict], start_ms: int, end_ms: int, pmi_idx: int | None) -> list[tuple[int, bool]]:
    """The definition: every event inside the execution (by PMI_idx) or within the window, in
    the events' order, as (event_idx, inside)."""
    out = []
    for e in events:
        inside = pmi_idx is not None and e.get("pmi_idx") == pmi_idx
        if inside or start_ms - BEFORE_MS <= e["t_ms"] < end_ms + AFTER_MS:
            out.append((e["event_idx"], inside))
    return out


_event = st.fixed_dictionaries(
    {"t_ms": st.integers(0, 2_000), "pmi_idx": st.one_of(st.none(), st.integers(0, 5)), "level": st.sampled_from([2, 3])}
)
_span = st.tuples(st.integers(0, 2_000), st.integers(0, 300), st.one_of(st.none(), st.integers(0, 5)))


@settings(max_examples=200, deadline=None)
@given(st.lists(_event, max_size=30), st.lists(_span, max_size=12))
def test_events_near_each_is_events_near_of_each_span_whatever_the_events_order(events, spans):
    # logged events are in the log's order, which a clock set back leaves out of time order
    engine = DetectionEngine("1", [])
    engine.add_events([dict(e, event_idx=i, identifier="W1", message=f"m{i}") for i, e in enumerate(events)])
    spans = [(start, start + length, pmi) for start, length, pmi in spans]
    found = events_near_each(engine, spans, BEFORE_MS, AFTER_MS)
    assert len(found) == len(spans)
    for (start, end, pmi), near in zip(spans, found):
        assert [(e["event_idx"], e["inside"]) for e in near] == _near_one_by_one(engine.events, start, end, pmi)
        assert near == events_near(engine, start, end, BEFORE_MS, AFTER_MS, pmi)
        assert all(e["time"] == iso_utc(engine.events[e["event_idx"]]["t_ms"]) and e["level"] in ("WARN", "ERROR") for e in near)


@given(st.lists(st.integers(-(10**12), 4 * 10**12), max_size=50))
def test_iso_utc_many_is_iso_utc_of_each(times):
    assert iso_utc_many(times) == [iso_utc(t) for t in times]
