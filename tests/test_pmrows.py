"""The engine's PM_idx rows as columns: they read as the dictionaries they were given."""

from __future__ import annotations

import tracemalloc

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pmwatch.detect.pmrows import FIELDS, PMRows

pytestmark = pytest.mark.unit  # in-process and quick: `python -m pytest -m unit` runs in seconds


def _row(g: int, k: int) -> dict[str, int]:
    return {
        "pm_idx": g,
        "program_idx": k,
        "motion_id": 40 + k,
        "pm_id": 40 + k,
        "program_id": 7,
        "boot_idx": 300 + g,
        "first_pmi_idx": 5 * g,
    }


@given(st.lists(st.tuples(st.integers(0, 60), st.integers(0, 1 << 40)), max_size=80))
def test_rows_read_as_a_dictionary_by_pm_idx_whatever_the_order_they_came_in(given_rows):
    """Mostly in ascending order (the indexer numbers them so), but a restart gives some again."""
    rows, want = PMRows(), {}
    for g, k in given_rows:
        rows.add(_row(g, k))
        want[g] = {name: _row(g, k)[name] for name in FIELDS}
    assert len(rows) == len(want)
    assert list(rows) == sorted(want)
    assert list(rows.values()) == [want[g] for g in sorted(want)]
    for g in range(-1, 62):
        assert (g in rows) == (g in want)
        assert rows.get(g) == want.get(g)
        assert rows.get(g, "none") == want.get(g, "none")


def test_a_read_row_is_a_copy_and_a_missing_one_a_key_error():
    rows = PMRows([_row(1, 1), _row(2, 1)])
    rows[1]["pm_id"] = -1
    assert rows[1]["pm_id"] == 41
    with pytest.raises(KeyError):
        rows[3]


def test_ten_thousand_rows_take_less_than_an_eighth_of_what_their_dictionaries_took():
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        as_dicts = {g: _row(g, g // 9) for g in range(100_000, 110_000)}
        dicts = tracemalloc.get_traced_memory()[0] - before
        before = tracemalloc.get_traced_memory()[0]
        rows = PMRows(as_dicts.values())
        columns = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert list(rows.values()) == [{name: r[name] for name in FIELDS} for r in as_dicts.values()]
    assert columns * 8 < dicts, (columns, dicts)
