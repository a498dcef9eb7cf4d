"""The ``settled`` table read back: the newest row of each key, decoded with numpy, against the
row-by-row decoding it replaces (whatever the widths, the duplicates a crash leaves, the kinds)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pmwatch.detect.population import stack
from pmwatch.store.settled import read_settled, settled_table


def _row_by_row(rows: list[dict], level_runs: int) -> tuple[dict[str, np.ndarray], dict[int, list]]:
    """The definition: the newest row of each key, in the order keys first appear; measures as
    their arrays stacked as the engine stacks a settling run's; a PM_id's last ``level_runs``
    levels by run."""
    latest: dict[tuple, dict] = {}
    for r in rows:
        latest[(r["kind"], r["pm_idx"], r["pm_id"], r["program_idx"])] = r
    measures: dict[str, list[np.ndarray]] = {}
    levels: dict[int, list] = {}
    for (kind, _, pm_id, run), r in latest.items():
        numbers = np.array(r["values"], dtype=np.float64)
        if kind.startswith("measure:"):
            measures.setdefault(kind[8:], []).append(numbers.reshape(-1, r["width"]) if r["width"] >= 0 else numbers)
        elif kind == "level":
            levels.setdefault(pm_id, []).append((run, r["time_ms"], numbers))
    return {name: stack(arrays, 0) for name, arrays in measures.items()}, {
        pm_id: sorted(kept, key=lambda x: x[0])[-level_runs:] for pm_id, kept in levels.items()
    }


@st.composite
def _settled_rows(draw) -> list[dict]:
    rows = []
    for _ in range(draw(st.integers(0, 25))):
        kind = draw(st.sampled_from(["measure:a", "measure:b", "level"]))
        key = {
            "pm_idx": -1 if kind == "level" else draw(st.integers(0, 4)),
            "pm_id": draw(st.integers(0, 3)),
            "program_idx": draw(st.integers(0, 3)),
        }
        if kind == "level" or draw(st.booleans()):  # a (C,) array
            values, width = draw(st.lists(st.floats(-1e3, 1e3), max_size=5)), -1
        else:  # an (m, k) array
            m, width = draw(st.integers(0, 3)), draw(st.integers(1, 4))
            values = draw(st.lists(st.floats(-1e3, 1e3), min_size=m * width, max_size=m * width))
        rows.append({"kind": kind, **key, "time_ms": draw(st.integers(0, 10**6)), "width": width, "values": values})
    return rows


@settings(max_examples=300, deadline=None)
@given(_settled_rows(), st.integers(1, 3))
def test_read_settled_is_the_newest_row_of_each_key_decoded_row_by_row(rows, level_runs):
    measures, levels = read_settled(settled_table("1", rows), level_runs)
    expected_measures, expected_levels = _row_by_row(rows, level_runs)
    assert measures.keys() == expected_measures.keys()
    for name, expected in expected_measures.items():
        got = measures[name]
        if len(expected) == 0:
            assert len(got) == 0  # (a block of no rows adds nothing, whatever its width)
        else:
            np.testing.assert_array_equal(got, expected)
    assert levels.keys() == expected_levels.keys()
    for pm_id, expected in expected_levels.items():
        assert [(run, t) for run, t, _ in levels[pm_id]] == [(run, t) for run, t, _ in expected]
        for (_, _, got), (_, _, want) in zip(levels[pm_id], expected):
            np.testing.assert_array_equal(got, want)


def test_read_settled_of_no_rows_is_empty():
    assert read_settled(settled_table("1", []), 50) == ({}, {})
