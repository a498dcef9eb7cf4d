"""Helpers shared by tests: hand-written logs, running ingest in-process, reading the store."""

from __future__ import annotations

import contextlib
import io
import threading
import time
from pathlib import Path
from typing import Any

import pyarrow as pa

from pmwatch.config import load_config
from pmwatch.parse.second_process import Started
from pmwatch.pipeline import Ingest
from pmwatch.report import summary
from pmwatch.sim import SimOptions, simulate
from pmwatch.store import Store
from pmwatch.timebase import format_datetime_ms

T0 = 1_589_869_200_000  # 2020-05-19 06:20:00 UTC


def in_process(*argv: str) -> tuple[int, str, str]:
    """``pmwatch ARGV`` through the real command line, in this process: (exit status, stdout, stderr)."""
    from pmwatch import cli

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = cli.main(list(argv))
    return status, out.getvalue(), err.getvalue()


def op_record(t_ms: int, identifier: str, message: str, level: str = "INFO", tag_case: str | None = None) -> str:
    tags = ["DataFrame", "DateTime", "Level", "Identifier", "Message"]
    if tag_case == "lower":
        tags = [t.lower() for t in tags]
    d, dt, lv, idf, msg = tags
    return (
        f"  <{d}>\n    <{dt}>{format_datetime_ms(t_ms)}</{dt}>\n    <{lv}>{level}</{lv}>\n"
        f"    <{idf}>{identifier}</{idf}>\n    <{msg}>{message}</{msg}>\n  </{d}>\n"
    )


def op_log(records: list[str], device: str = "1", closed: bool = True) -> str:
    body = "".join(records)
    return f'<?xml version="1.0" encoding="UTF-8"?>\n<OperationData device="{device}">\n{body}' + (
        "</OperationData>\n" if closed else ""
    )


def frames(ticks: list[int], values: dict[tuple[int, str], list[float]], device: str = "1", closed: bool = True) -> str:
    """Frame-shape sensing log: ``values[(joint, parameter)][i]`` at ``ticks[i]`` (10 ms ticks)."""
    out = [f'<?xml version="1.0"?>\n<SensingData device="{device}" tickUnit="10ms">\n']
    joints = sorted({j for j, _ in values})
    for i, tick in enumerate(ticks):
        out.append(f'  <Frame tick="{tick}">\n')
        for j in joints:
            attrs = " ".join(f'{p}="{values[(jj, p)][i]!r}"' for jj, p in values if jj == j)
            out.append(f'    <Joint id="{j}" {attrs}/>\n' if j else f"    <Pose {attrs}/>\n")
        out.append("  </Frame>\n")
    if closed:
        out.append("</SensingData>\n")
    return "".join(out)


def fig8_records(style: str, t0: int = T0) -> list[str]:
    """The paper's Fig. 8 scenario: A twice (5 iterations of 3 motions), B (2 of 3), C and D (3 of 2)."""
    t = t0
    recs: list[str] = []

    def rec(identifier: str, message: str, dt: int = 10) -> None:
        nonlocal t
        t += dt
        recs.append(op_record(t, identifier, message))

    rec("#BOOT", "Boot:ON" if style == "A" else "ON")
    for prog, iterations, motions in [("A", 5, 3), ("B", 2, 3), ("A", 5, 3), ("C", 3, 2), ("D", 3, 2)]:
        if style == "A":
            rec("#PROGRAM", f"Program{prog}:ON")
            rec("#PROGRAM", f"Program{prog}:INFO, programName=Program{prog}, programVersion=1.3.1")
        else:
            rec("#PROGRAM", f"ON: program_{prog.lower()}(1) ver_1.3.1")
        for _ in range(iterations):
            for m in range(1, motions + 1):
                if style == "A":
                    rec("#MOTION", f"Motion{m}:START")
                    rec(
                        "#MOTION",
                        f"Motion{m}:INFO, motion=movePose({m}0,0,0,-30,50,0), startPos=(0,0,0,0,0,0), targetPos=({m}0,0,0,-30,50,0)",
                        dt=1,
                    )
                    rec("#MOTION", f"Motion{m}:END", dt=400)
                else:
                    rec("#MOTION", f"START: move_pose(0.{m},0,0.1,0,0,0)")
                    rec("#MOTION", f"END: move_pose(0.{m},0,0.1,0,0,0)", dt=400)
        rec("#PROGRAM", f"Program{prog}:OFF" if style == "A" else f"OFF: program_{prog.lower()}(1)")
    rec("#BOOT", "Boot:OFF" if style == "A" else "OFF")
    return recs


def make_ingest(logdir: Path, store: Path, reading_process: Started | None = None, **overrides: Any) -> Ingest:
    config = load_config(Path("/dev/null"), {k.replace("__", "."): v for k, v in overrides.items()})
    return Ingest(logdir, Store(store, logdir), config, reading_process=reading_process)


def run_once(logdir: Path, store: Path, **overrides: Any) -> dict:
    ingest = make_ingest(logdir, store, **overrides)
    try:
        ingest.run_once()
        return summary(ingest)
    finally:
        ingest.close()


def device_doc(doc: dict, device: str = "1") -> dict:
    return next(d for d in doc["devices"] if d["device"] == device)


def table(store: Path, name: str, device: str = "1") -> pa.Table:
    from pmwatch.store.device import DeviceStore
    from pmwatch.tables import SCHEMAS

    ds = DeviceStore(store, device)
    ds.load()
    return ds.read(name, SCHEMAS[name])


def follow_a_live_writer(logs: Path, store: Path, options: SimOptions, **live: Any) -> Ingest:
    """Let the simulator write ``logs`` live (``live``: speed, rotate_bytes, rotation) while an
    ingest follows them; once the writer has stopped and closed its documents and the ingest has
    caught up (or made no progress for 30 s: a generous bound, not a timing assertion), stop
    following and return the ingest (not closed)."""
    writer = threading.Thread(target=simulate, args=(logs, options), kwargs=dict(live=True, **live))
    writer.start()
    while not logs.exists():
        time.sleep(0.01)
    ingest = make_ingest(logs, store, ingest__commit_interval_s=0.2, ingest__poll_interval_s=0.05)
    stop = threading.Event()
    follower = threading.Thread(target=ingest.follow, args=(stop,))
    follower.start()
    writer.join()
    for name, root in (("OperationData.xml", b"</OperationData>\n"), ("SensingData.xml", b"</SensingData>\n")):
        with open(logs / name, "ab") as fh:  # the controller stops: its documents are complete
            fh.write(root)
    deadline, progress = time.monotonic() + 30, -1
    while time.monotonic() < deadline and not (
        ingest.backlog_bytes() == 0 and all(p.sensing_ended() for p in ingest.pipelines.values())
    ):
        if (read := sum(s.read_pos for s in list(ingest.follower.streams.values()))) > progress:
            deadline, progress = time.monotonic() + 30, read  # still reading: a loaded machine is slower
        time.sleep(0.05)
    time.sleep(0.5)  # the last commit
    stop.set()
    follower.join()
    return ingest
