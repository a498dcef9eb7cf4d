"""Soak: the simulator writes live for a long time, rotating its files every hour of robot time,
while ``pmwatch LOGDIR --jsonl`` follows; the follower's resident memory, open file descriptors
and store size are sampled. RSS and descriptors must stay flat; the store grows with the raw
samples kept (``retention.raw_days``) and the index.

At the end the writer and the follower are stopped, a ``--once`` run finishes the store, and a
clean ``--once`` over the same files on an empty store must give the same index counts.

    python benchmarks/soak.py [--minutes 60] [--speed 60] [--rotate-every-s 3600] [--sample-s 10]
                              [--raw-days 30] [--workdir DIR] [--keep] [--json FILE]

Not a test (it runs for as long as asked); docs/reliability.md has the figures of the last run.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

PMWATCH = [sys.executable, "-m", "pmwatch"]


def _env() -> dict[str, str]:
    return {**os.environ, "XDG_CONFIG_HOME": "/nonexistent"}


def frame_bytes(work: Path) -> float:
    """Average bytes of one sensing frame, from a small batch simulation."""
    probe = work / "probe"
    subprocess.run(
        [*PMWATCH, "simulate", str(probe), "--boots", "1-1", "--runs", "1-1", "--iterations", "1-1"],
        check=True,
        capture_output=True,
        env=_env(),
    )
    data = b"".join(p.read_bytes() for p in probe.glob("Sensing*.xml"))
    shutil.rmtree(probe)
    return len(data) / max(1, data.count(b"<Frame "))


def status_kb(pid: int, key: str) -> int:
    with open(f"/proc/{pid}/status") as fh:
        for line in fh:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    return 0


def tree_bytes(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file()) if path.exists() else 0


def sample(pid: int, started: float, logs: Path, store: Path, lines: list[int]) -> dict:
    return {
        "t_s": round(time.monotonic() - started, 1),
        "rss_mb": round(status_kb(pid, "VmRSS") / 1024, 1),
        "fds": len(os.listdir(f"/proc/{pid}/fd")),
        "store_mb": round(tree_bytes(store) / 1e6, 2),
        "logs_mb": round(tree_bytes(logs) / 1e6, 2),
        "log_files": sum(1 for _ in logs.glob("*Data.xml*")),
        "jsonl_lines": lines[0],
    }


def count_lines(stream, lines: list[int]) -> None:
    for _ in stream:
        lines[0] += 1


def slope_per_hour(samples: list[dict], key: str) -> float:
    """Least-squares growth of ``key`` per wall hour over the second half of the run (after warm-up)."""
    half = samples[len(samples) // 2 :]
    if len(half) < 2:
        return 0.0
    ts = [s["t_s"] for s in half]
    vs = [s[key] for s in half]
    mt, mv = sum(ts) / len(ts), sum(vs) / len(vs)
    var = sum((t - mt) ** 2 for t in ts)
    return 0.0 if var == 0 else sum((t - mt) * (v - mv) for t, v in zip(ts, vs)) / var * 3600


def once_counts(logs: Path, store: Path) -> dict:
    out = subprocess.run(
        [*PMWATCH, str(logs), "--once", "--json", "--all", "--store", str(store)], capture_output=True, text=True, env=_env()
    )
    if out.returncode == 3:
        raise SystemExit(f"pmwatch --once failed: {out.stderr.strip()}")
    doc = json.loads(out.stdout)
    return {d["device"]: d["counts"] for d in doc["devices"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--minutes", type=float, default=60.0, help="wall minutes to run (default 60)")
    parser.add_argument("--speed", type=float, default=60.0, help="robot time per wall time (default 60: an hour a minute)")
    parser.add_argument(
        "--rotate-every-s", type=float, default=3600.0, help="rotate after this much robot time of sensing (default 3600)"
    )
    parser.add_argument("--sample-s", type=float, default=10.0, help="seconds between samples (default 10)")
    parser.add_argument("--raw-days", type=int, default=30, help="retention.raw_days of the follower (default 30)")
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--workdir", type=Path, help="where logs and store go (default: a new temporary directory)")
    parser.add_argument("--keep", action="store_true", help="keep logs and store")
    parser.add_argument("--json", type=Path, help="also write the samples and the summary to this file")
    args = parser.parse_args()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="pmwatch-soak-"))
    work.mkdir(parents=True, exist_ok=True)
    logs, store = work / "logs", work / "store"
    config = work / "pmwatch.toml"
    config.write_text(f"[retention]\nraw_days = {args.raw_days}\n")
    rotate = int(frame_bytes(work) * 100 * args.rotate_every_s)
    days = int(args.minutes * args.speed / 60) + 2  # a simulated day holds an hour or two of operation: never run out
    writer = subprocess.Popen(
        [
            *PMWATCH,
            "simulate",
            str(logs),
            "--live",
            "--speed",
            str(args.speed),
            "--days",
            str(days),
            "--rotate-size",
            str(rotate),
            "--seed",
            str(args.seed),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        env=_env(),
    )
    while not (logs / "SensingData.xml").exists():
        time.sleep(0.05)
    follower = subprocess.Popen(
        [*PMWATCH, str(logs), "--jsonl", "--store", str(store), "--config", str(config)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=_env(),
    )
    lines = [0]
    threading.Thread(target=count_lines, args=(follower.stdout, lines), daemon=True).start()
    started = time.monotonic()
    samples: list[dict] = []
    print(f"{'t s':>7} {'RSS MB':>7} {'fds':>4} {'store MB':>9} {'logs MB':>8} {'files':>5} {'jsonl':>7}")
    try:
        while time.monotonic() - started < args.minutes * 60:
            time.sleep(args.sample_s)
            if follower.poll() is not None:
                raise SystemExit(f"the follower stopped: {follower.stderr.read()}")
            s = sample(follower.pid, started, logs, store, lines)
            samples.append(s)
            print(
                f"{s['t_s']:7.0f} {s['rss_mb']:7.1f} {s['fds']:4d} {s['store_mb']:9.2f} {s['logs_mb']:8.1f} {s['log_files']:5d} {s['jsonl_lines']:7d}",
                flush=True,
            )
    finally:
        writer.send_signal(signal.SIGINT)
        writer.wait(timeout=60)
        follower.send_signal(signal.SIGTERM)
        follower.wait(timeout=120)
    followed = once_counts(logs, store)
    clean = once_counts(logs, work / "clean-store")
    rss = [s["rss_mb"] for s in samples]
    summary = {
        "minutes": args.minutes,
        "speed": args.speed,
        "robot_hours": round(args.minutes * args.speed / 60, 1),
        "rotate_bytes": rotate,
        "rotations": samples[-1]["log_files"] - 2 if samples else 0,
        "raw_days": args.raw_days,
        "rss_mb": {
            "first": rss[0] if rss else None,
            "max": max(rss, default=None),
            "last": rss[-1] if rss else None,
            "slope_mb_per_hour": round(slope_per_hour(samples, "rss_mb"), 2),
        },
        "fds": {"min": min((s["fds"] for s in samples), default=None), "max": max((s["fds"] for s in samples), default=None)},
        "store_mb_per_hour": round(slope_per_hour(samples, "store_mb"), 1),
        "logs_mb": samples[-1]["logs_mb"] if samples else 0,
        "store_mb": samples[-1]["store_mb"] if samples else 0,
        "counts_followed": followed,
        "counts_clean": clean,
        "same_index": followed == clean,
    }
    print(json.dumps(summary, indent=1))
    if args.json:
        args.json.write_text(json.dumps({"summary": summary, "samples": samples}, indent=1))
    if not args.keep and args.workdir is None:
        shutil.rmtree(work, ignore_errors=True)
    if not summary["same_index"]:
        raise SystemExit("the followed store differs from a clean run")


if __name__ == "__main__":
    main()
