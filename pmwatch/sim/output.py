"""Rendering a simulated history into log files: whole days at once, or live in real time."""

from __future__ import annotations

import gzip
import json
import os
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from datetime import UTC, date, datetime, tzinfo
from pathlib import Path
from typing import BinaryIO

import numpy as np

from pmwatch.sim import robot, xmlwrite
from pmwatch.sim.rotation import Rotation
from pmwatch.sim.scenario import Boot, History
from pmwatch.sim.sensing import Thermal, boot_signals
from pmwatch.sim.truth import truth_document
from pmwatch.timebase import zone

DROP_RATE = 3e-4  # frames the recorder loses
SWAP_RATE = 2e-4  # adjacent frames written out of order
GAP_RATE = 1e-4  # single values missing from a frame


@dataclass
class BootOutput:
    """What one boot writes: operation records (file order) and sensing samples (file order)."""

    boot: Boot
    op_times: list[int]
    op_texts: list[str]
    ticks: np.ndarray
    values: np.ndarray

    def sensing_text(self, device: str, shape: str, lo: int, hi: int) -> str:
        if shape == "frame":
            return xmlwrite.frames(self.ticks[lo:hi], self.values[lo:hi])
        return xmlwrite.value_records(device, self.ticks[lo:hi], self.values[lo:hi])


def _glitches(ticks: np.ndarray, values: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """The recorder's imperfections: lost frames, a value missing, two frames swapped."""
    n = len(ticks)
    keep = rng.random(n) >= DROP_RATE
    values = values.copy()
    values[rng.random(values.shape) < GAP_RATE] = np.nan
    order = np.arange(n)
    for i in np.flatnonzero(rng.random(n - 1) < SWAP_RATE):
        order[i], order[i + 1] = order[i + 1], order[i]
    order = order[keep[order]]
    return ticks[order], values[order]


def render(history: History) -> Iterator[BootOutput]:
    """Every boot's records and samples, in order (signals are computed one boot at a time)."""
    o = history.options
    tz = zone(o.timezone)
    seeds = np.random.SeedSequence(o.seed).spawn(2)
    physics_rng, writer_rng = (np.random.default_rng(s) for s in seeds)
    thermal = Thermal(np.full(6, 24.0), float(history.boots[0].on_ms) if history.boots else 0.0)
    for boot in history.boots:
        records = history.records[boot.records]
        odd = writer_rng.random(len(records)) < (0.01 if o.quirks else 0.0)
        tags = writer_rng.integers(0, 5, len(records))
        texts = [xmlwrite.operation_record(r, tz, int(t) if q else -1) for r, q, t in zip(records, odd, tags)]
        signals = boot_signals(boot, physics_rng, thermal, robot.MODELS[o.robot])
        if o.tick_unit_ms == 1:
            ticks = np.round(signals.t_sampled).astype(np.int64)  # a 1 ms clock shows the jitter
        else:
            ticks = signals.t_ms // o.tick_unit_ms
        ticks, values = _glitches(ticks, signals.values, writer_rng)
        yield BootOutput(boot, [r.t_ms for r in records], texts, ticks, values)


def _day_of(t_ms: int, tz) -> date:
    return datetime.fromtimestamp(t_ms / 1000, UTC).astimezone(tz).date()


def _shift_rotated(path: Path, suffix: str) -> Path:
    """Make room for a new ``.1``: ``x.1`` → ``x.2`` …; return the ``.1`` path."""
    n = 1
    while path.with_name(f"{path.name}.{n}{suffix}").exists():
        n += 1
    for k in range(n, 1, -1):
        os.replace(path.with_name(f"{path.name}.{k - 1}{suffix}"), path.with_name(f"{path.name}.{k}{suffix}"))
    return path.with_name(f"{path.name}.1{suffix}")


class _BatchFile:
    """A closed log file; rotated by size like logrotate (rotated copies optionally gzipped)."""

    def __init__(
        self, path: Path, header: str, footer: str, compress: bool = False, rotate_bytes: int = 0, compress_rotated: bool = False
    ) -> None:
        self.path, self.header, self.footer = path, header, footer
        self.compress, self.rotate_bytes, self.compress_rotated = compress, rotate_bytes, compress_rotated
        self._open()

    def _open(self) -> None:
        target = self.path.with_name(self.path.name + ".gz") if self.compress else self.path
        self._raw = open(target, "wb")
        self.fh: gzip.GzipFile | BinaryIO = (
            gzip.GzipFile(filename="", mode="wb", fileobj=self._raw, mtime=0) if self.compress else self._raw
        )
        self.size = 0
        self.write(self.header)

    def write(self, text: str) -> None:
        data = text.encode("utf-8")
        self.fh.write(data)
        self.size += len(data)

    def maybe_rotate(self) -> None:
        """Rotate at a record boundary once the file has reached its size limit."""
        if self.rotate_bytes and self.size >= self.rotate_bytes:
            self.close()
            if self.compress_rotated:
                with open(self.path, "rb") as src:
                    data = src.read()
                with (
                    open(_shift_rotated(self.path, ".gz"), "wb") as raw,
                    gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0) as gz,
                ):
                    gz.write(data)
                self.path.unlink()
            else:
                os.replace(self.path, _shift_rotated(self.path, ""))
            self._open()

    def close(self) -> None:
        self.write(self.footer)
        self.fh.close()
        if self.fh is not self._raw:
            self._raw.close()


def write_batch(history: History, outdir: Path, rotate_bytes: int = 0) -> dict:
    """Write closed log files into ``outdir`` and return the truth document.

    Without ``rotate_bytes`` there is one file pair per day (``OperationData-YYYY-MM-DD.xml``),
    older days gzipped with ``gzip_archives``. With it, one file pair rotated by size
    (``OperationData.xml``, ``.1``, ``.2`` …, gzipped with ``gzip_archives``).
    """
    o = history.options
    tz = zone(o.timezone)
    outdir.mkdir(parents=True, exist_ok=True)
    op_header, sense_header = xmlwrite.operation_header(o.device), xmlwrite.sensing_header(o.device, o.tick_unit_ms)
    op_footer, sense_footer = xmlwrite.operation_footer(), xmlwrite.sensing_footer()
    current: date | None = None
    files: tuple[_BatchFile, _BatchFile] | None = None
    if rotate_bytes:
        files = (
            _BatchFile(
                outdir / "OperationData.xml", op_header, op_footer, rotate_bytes=rotate_bytes, compress_rotated=o.gzip_archives
            ),
            _BatchFile(
                outdir / "SensingData.xml",
                sense_header,
                sense_footer,
                rotate_bytes=rotate_bytes,
                compress_rotated=o.gzip_archives,
            ),
        )
    for out in render(history):
        day = _day_of(out.boot.on_ms, tz)
        if not rotate_bytes and day != current:
            if files is not None:
                for f in files:
                    f.close()
            compress = o.gzip_archives and day != history.days[-1]
            files = (
                _BatchFile(outdir / f"OperationData-{day.isoformat()}.xml", op_header, op_footer, compress),
                _BatchFile(outdir / f"SensingData-{day.isoformat()}.xml", sense_header, sense_footer, compress),
            )
            current = day
        assert files is not None
        op_file, sense_file = files
        for text in out.op_texts:
            op_file.write(text)
            op_file.maybe_rotate()
        for lo in range(0, len(out.ticks), 500):
            sense_file.write(out.sensing_text(o.device, o.shape, lo, lo + 500))
            sense_file.maybe_rotate()
    if files is not None:
        for f in files:
            f.close()
    truth = truth_document(history, history.orphan_ends)
    write_truth(truth, outdir / "truth.json")
    return truth


def write_truth(truth: dict, path: Path) -> None:
    """Write the truth file whole or not at all: a live run's reader may open it the moment it
    appears (it is written to a hidden name, then renamed)."""
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(truth, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    os.replace(tmp, path)


class _LiveFile:
    """A growing log file whose root element stays open; rotated by size (:mod:`pmwatch.sim.rotation`)."""

    def __init__(self, path: Path, header: str, rotate_bytes: int, rotation: Rotation, tz: tzinfo) -> None:
        self.path, self.header, self.rotate_bytes, self.rotation, self.tz = path, header, rotate_bytes, rotation, tz
        self.fh = open(path, "ab")
        if self.fh.tell() == 0:
            self.fh.write(header.encode())

    def write(self, text: str) -> None:
        self.fh.write(text.encode("utf-8"))

    def flush(self, t_ms: float) -> None:
        """Flush; rotate once the file has reached its size (``t_ms``: the robot's clock)."""
        self.fh.flush()
        if self.rotate_bytes and self.fh.tell() >= self.rotate_bytes:
            self.fh.close()
            rotated = self.rotation.rotate(self.path, datetime.fromtimestamp(t_ms / 1000, UTC).astimezone(self.tz))
            self.fh = open(self.path, "ab")  # a new file, the truncated one, or (rotation skipped) the same
            if self.fh.tell() == 0:
                self.fh.write(self.header.encode())
            if rotated is not None:
                self.rotation.after_create(rotated)

    def close(self) -> None:
        self.fh.close()


def write_live(
    history: History,
    outdir: Path,
    speed: float = 1.0,
    rotate_bytes: int = 0,
    rotation: str = "rename",
    max_off_seconds: float = 2.0,
    on_operation: Callable[[list[int], float], None] | None = None,
    stop: threading.Event | None = None,
) -> dict:
    """Append records in (scaled) real time, 100 Hz sensing, root elements left open.

    ``speed`` > 1 runs faster than real time; the time a robot is powered off between boots is
    shortened to ``max_off_seconds`` of wall time. With ``rotate_bytes``, each file is rotated
    when it reaches that size, by ``rotation``: logrotate's directives, e.g. ``"compress
    delaycompress dateext"`` (:class:`~pmwatch.sim.rotation.Rotation`). ``on_operation`` is
    called with the times (ms) of the operation records just written and flushed, and the wall
    clock (``time.time()``) after the flush; ``stop`` ends writing early. Returns the truth
    document (written first).
    """
    o = history.options
    outdir.mkdir(parents=True, exist_ok=True)
    truth = truth_document(history, history.orphan_ends)
    write_truth(truth, outdir / "truth.json")
    rotate, tz = Rotation.parse(rotation), zone(o.timezone)
    op = _LiveFile(outdir / "OperationData.xml", xmlwrite.operation_header(o.device), rotate_bytes, rotate, tz)
    sense = _LiveFile(outdir / "SensingData.xml", xmlwrite.sensing_header(o.device, o.tick_unit_ms), rotate_bytes, rotate, tz)
    wall0 = time.monotonic()
    sim0: float | None = None
    skipped = 0.0
    previous_end: float | None = None
    try:
        for out in render(history):
            if stop is not None and stop.is_set():
                break
            if sim0 is None:
                sim0 = float(out.boot.on_ms)
            if previous_end is not None:
                off = out.boot.on_ms - previous_end
                skipped += max(0.0, off - max_off_seconds * 1000 * speed)
            # Operation records keep their file order; each is written once its time has come.
            op_due = np.maximum.accumulate(np.array(out.op_times, dtype=np.float64)) if out.op_times else np.array([])
            sense_due = out.ticks.astype(np.float64) * o.tick_unit_ms
            sense_due = np.maximum.accumulate(sense_due) if len(sense_due) else sense_due
            i = j = 0
            step = robot.MODELS[o.robot].sample_ms
            t = float(out.boot.on_ms)
            end = max(op_due[-1] if len(op_due) else t, sense_due[-1] if len(sense_due) else t)
            while (i < len(op_due) or j < len(sense_due)) and not (stop and stop.is_set()):
                t = min(t + step, end + step)
                i2 = int(np.searchsorted(op_due, t, side="right"))
                j2 = int(np.searchsorted(sense_due, t, side="right"))
                if i2 > i:
                    op.write("".join(out.op_texts[i:i2]))
                    op.flush(t)
                    if on_operation is not None:
                        on_operation(out.op_times[i:i2], time.time())
                if j2 > j:
                    sense.write(out.sensing_text(o.device, o.shape, j, j2))
                    sense.flush(t)
                i, j = i2, j2
                wait = wall0 + (t - sim0 - skipped) / 1000.0 / speed - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
            previous_end = float(out.boot.off_ms)
    finally:
        op.close()
        sense.close()
    return truth
