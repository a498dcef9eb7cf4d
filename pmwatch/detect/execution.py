"""An execution as detection holds it: its ``pmis`` row and its features per channel."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

NO_FEATURES = np.empty(0)  # of an execution whose features are not given yet (shared: it has nothing to change)
#: what a settled history execution keeps of its ``pmis`` row (see ``HistoryReferences.slim``)
HISTORY_KEYS = ("pmi_idx", "pm_id", "program_id", "program_idx", "duration_ms", "n_warn", "n_error", "truncated")


def _unfilled() -> Any:
    return field(default_factory=lambda: NO_FEATURES)


@dataclass
class Execution:
    """One completed PMI: its ``pmis`` row (times in ms) and its features per channel id (given
    later for one restored from the store: see ``DetectionEngine.features_source``). One kept
    as history after its run settled keeps only part of them (see ``HistoryReferences.slim``)."""

    row: dict[str, Any]
    channels: np.ndarray = _unfilled()
    count: np.ndarray = _unfilled()
    mean: np.ndarray = _unfilled()
    std: np.ndarray = _unfilled()
    minimum: np.ndarray = _unfilled()
    maximum: np.ndarray = _unfilled()
    rough: np.ndarray = _unfilled()
    profile: np.ndarray = _unfilled()  # (channels, bins), float32 (as stored)


def info_only(row: dict[str, Any]) -> bool:
    """The execution logged no WARN or ERROR and was not cut short: it may serve as a reference."""
    return row["n_warn"] == 0 and row["n_error"] == 0 and not row["truncated"]
