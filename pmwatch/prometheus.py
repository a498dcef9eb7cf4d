"""``--prom FILE``: a run's figures in the Prometheus text format, for node_exporter's textfile collector.

The file is sealed (written to a hidden temporary name, flushed, renamed), so the collector
never reads half of it; the temporary name does not end in ``.prom``, so it is never collected.
"""

from __future__ import annotations

from collections import Counter
from datetime import datetime
from pathlib import Path
from typing import Any

from pmwatch.errors import PmwatchError
from pmwatch.store.segments import seal_bytes


def _escape(value: Any) -> str:
    return str("" if value is None else value).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def _labels(**labels: Any) -> str:
    return "{" + ",".join(f'{k}="{_escape(v)}"' for k, v in labels.items()) + "}" if labels else ""


class _Family:
    def __init__(self, name: str, kind: str, help_text: str) -> None:
        self.lines = [f"# HELP {name} {help_text}", f"# TYPE {name} {kind}"]
        self.name = name

    def add(self, value: int | float, **labels: Any) -> None:
        self.lines.append(f"{self.name}{_labels(**labels)} {value!r}")


def metrics(doc: dict[str, Any], current: list[dict[str, Any]]) -> str:
    """The text of the metrics file for an envelope of :mod:`pmwatch.once` and the run's current
    anomalies (all of them, not only the newly reported)."""
    anomalies = _Family(
        "pmwatch_anomalies", "gauge", "Anomalies open now by device, detector, joint, parameter and state (provisional or final)."
    )
    by_channel = Counter((a["device"], a["detector"], a.get("joint"), a.get("parameter"), a["state"]) for a in current)
    for (device, detector, joint, parameter, state), n in sorted(by_channel.items(), key=lambda kv: tuple(map(str, kv[0]))):
        anomalies.add(n, device=device, detector=detector, joint="" if joint is None else joint, parameter=parameter, state=state)
    cleared = _Family(
        "pmwatch_cleared_anomalies", "gauge", "Anomalies an earlier run reported that the last run found no longer anomalous."
    )
    reported = _Family(
        "pmwatch_reported_anomalies", "gauge", "Anomalies reported by the last run (new ones, by default), by severity."
    )
    pmis = _Family("pmwatch_pmis_indexed_total", "counter", "Motion executions (PMI_idx) indexed.")
    problems = _Family("pmwatch_problems_total", "counter", "Input problems (skipped records, unreadable files, ...) by kind.")
    lag = _Family("pmwatch_lag_seconds", "gauge", "Seconds from the newest log record indexed to the end of the last run.")
    last = _Family("pmwatch_last_record_timestamp_seconds", "gauge", "Time of the newest log record indexed (Unix seconds).")
    for d in doc["devices"]:
        for severity in ("warning", "critical"):
            n = sum(a["severity"] == severity for a in doc.get("anomalies", []) if a["device"] == d["device"])
            reported.add(n, device=d["device"], severity=severity)
        cleared.add(d["anomalies"]["cleared"], device=d["device"])
        pmis.add(d["counts"]["pmi_idx"], device=d["device"])
        for kind, n in d["problems"].items():
            problems.add(n, device=d["device"], kind=kind)
        if d["lag_s"] is not None:
            lag.add(float(d["lag_s"]), device=d["device"])
            last.add(_unix(d["last_record"]), device=d["device"])
    for kind, n in doc["problems"].items():
        problems.add(n, device="", kind=kind)
    errors = _detector_errors(doc)
    status = _Family(
        "pmwatch_exit_status", "gauge", "Exit status of the last run: 0 nothing new, 1 warning, 2 critical, 3 unknown."
    )
    status.add(doc["exit_status"])
    finished = _Family("pmwatch_last_run_timestamp_seconds", "gauge", "When the last run finished (Unix seconds).")
    finished.add(_unix(doc["finished"]))
    duration = _Family("pmwatch_last_run_duration_seconds", "gauge", "How long the last run took.")
    duration.add(_unix(doc["finished"]) - _unix(doc["started"]))
    families = (anomalies, reported, cleared, pmis, problems, errors, lag, last, status, finished, duration)
    return "\n".join(line for f in families for line in f.lines) + "\n"


def _detector_errors(doc: dict[str, Any]) -> _Family:
    """Failures per detector: on each device (0 for every detector of the run), and of the run
    (device ""), for a detector that failed when it was made."""
    family = _Family(
        "pmwatch_detector_errors_total",
        "counter",
        "Times a detector raised (or gave no verdicts) and was left out, for a PM group or for the run.",
    )
    names = sorted({d["name"] for d in doc.get("detectors", [])})
    for d in doc["devices"]:
        counts = d.get("detector_errors", {})
        for name in sorted({*names, *counts}):
            family.add(counts.get(name, 0), device=d["device"], detector=name)
    for name, n in sorted(doc.get("detector_errors", {}).items()):
        family.add(n, device="", detector=name)
    return family


def _unix(iso: str) -> float:
    return datetime.fromisoformat(iso.replace("Z", "+00:00")).timestamp()


def check_writable(path: Path) -> None:
    """Refuse a ``--prom`` path whose directory is not there (the textfile collector reads a
    directory that exists; pmwatch does not make one up) or that names a directory."""
    if path.is_dir():
        raise PmwatchError(f"--prom {path}: is a directory; name the file to write (e.g. {path / 'pmwatch.prom'})")
    if not path.parent.is_dir():
        raise PmwatchError(
            f"--prom {path}: no such directory {path.parent}; create it, or point --prom into the textfile collector's directory"
        )


def write(path: Path, text: str) -> None:
    """Seal ``text`` at ``path`` (in an existing directory: see :func:`check_writable`)."""
    check_writable(path)
    try:
        seal_bytes(path, text.encode())
    except OSError as exc:
        raise PmwatchError(f"--prom {path}: cannot write: {exc.strerror or exc}") from None
