"""Tools of the fault-injection suite (tests/test_reliability_*.py): running a real pmwatch child,
reading a whole store back as comparable text, and canonical forms of what ``--once`` reports."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pyarrow as pa

from pmwatch.store.device import DeviceStore
from pmwatch.tables import SCHEMAS

#: Tables and the columns that order their rows; together they are everything pmwatch learned.
KEYS = {
    "boots": ["boot_idx"],
    "programs": ["program_id"],
    "program_runs": ["program_idx"],
    "motions": ["motion_id"],
    "pm_idx": ["pm_idx"],
    "pmis": ["pmi_idx"],
    "features": ["pmi_idx", "joint", "parameter"],
    "events": ["event_idx"],
    "raw": ["time", "joint", "parameter", "value"],
    "anomalies": ["detector", "pmi_idx", "joint", "parameter"],
    "pm_variance": ["pm_idx", "joint", "parameter"],
    "intervals": ["detector", "start_time", "joint", "parameter"],
    "faults": ["fault_id"],
    "fault_records": ["fault_id", "time", "message"],
    "fault_samples": ["fault_id", "time", "joint", "parameter"],
}

#: Small commits, so that a run of a few seconds seals the store many times.
SMALL_COMMITS = "[ingest]\ncommit_bytes = 1048576\nchunk_bytes = 65536\n"


def store_content(store: Path, device: str = "1", without: tuple[str, ...] = ()) -> dict[str, tuple[int, str]]:
    """Every table of a device's store as (rows, digest of its sorted rows): what must not depend
    on how, or in how many runs, the logs were read. Equal digests mean equal bits, NaN included.
    Columns named in ``without`` are left out (``file`` when the reference names files otherwise)."""
    ds = DeviceStore(store, device)
    ds.load()
    out = {}
    for name, keys in KEYS.items():
        t = ds.read(name, SCHEMAS[name])
        t = t.drop_columns([c for c in without if c in t.column_names])
        t = t.cast(
            pa.schema([pa.field(f.name, f.type.value_type if pa.types.is_dictionary(f.type) else f.type) for f in t.schema])
        )
        rest = [f.name for f in t.schema if f.name not in keys and not pa.types.is_list(f.type)]
        t = t.sort_by([(k, "ascending") for k in keys + rest]).combine_chunks()
        sink = pa.BufferOutputStream()
        with pa.ipc.new_stream(sink, t.schema) as writer:
            writer.write_table(t)
        out[name] = (t.num_rows, hashlib.sha256(sink.getvalue().to_pybytes()).hexdigest()[:16])
    return out


def differences(got: dict[str, tuple[int, str]], want: dict[str, tuple[int, str]]) -> list[str]:
    """The tables that differ, with their row counts (for assertion messages)."""
    return [f"{name}: {got[name][0]} rows vs {want[name][0]}" for name in want if got[name] != want[name]]


def pmwatch_command(logdir: Path, store: Path, *args: str, config: Path | None = None) -> list[str]:
    """The command line of a real pmwatch child."""
    cmd = [sys.executable, "-m", "pmwatch", str(logdir), "--store", str(store), *args]
    return cmd + ["--config", str(config)] if config is not None else cmd


def child_env() -> dict[str, str]:
    """The environment of a pmwatch child: no user configuration is picked up."""
    return {**os.environ, "XDG_CONFIG_HOME": "/nonexistent", "PYTHONDONTWRITEBYTECODE": "1"}


def run_pmwatch(
    logdir: Path, store: Path, *args: str, config: Path | None = None, timeout: float = 120
) -> subprocess.CompletedProcess:
    return subprocess.run(
        pmwatch_command(logdir, store, *args, config=config), capture_output=True, text=True, env=child_env(), timeout=timeout
    )


def anomaly_keys(doc: dict[str, Any]) -> list[tuple]:
    """What identifies each reported anomaly across runs: device, detector and execution, plus the
    channel of a per-channel verdict (a combined verdict's channel is its strongest reason's, which
    moves as its PM_idx grows) or the start of a stream interval."""
    keys = []
    for a in doc.get("anomalies", []):
        channel = (None, None) if "reasons" in a else (a.get("joint"), a.get("parameter"))
        keys.append((a["device"], a["detector"], a.get("pmi_idx"), *channel, a["start"] if a.get("pmi_idx") is None else None))
    return sorted(keys, key=repr)


def verdict_view(doc: dict[str, Any]) -> dict[str, Any]:
    """The parts of a ``--once --json`` document that must equal a clean run's."""
    return {
        "counts": {d["device"]: d["counts"] for d in doc["devices"]},
        "problems": {d["device"]: d["problems"] for d in doc["devices"]},
        "anomalies": sorted(json.dumps(a, sort_keys=True, default=str) for a in doc.get("anomalies", [])),
        "pm_variance": sorted(json.dumps(v, sort_keys=True, default=str) for v in doc.get("pm_variance", [])),
    }
