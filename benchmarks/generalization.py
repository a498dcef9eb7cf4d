"""The generalization protocol (issue 30): detection on fault families × robot models × seeds.

Every log set holds one fault family only (``pmwatch simulate --faults FAMILY``), from one robot
model (``--robot``) and one seed; message styles alternate A and B over the sets. Each set is
ingested once and judged at every point of a detector parameter grid (``--grid``, shipped
defaults first). The script prints, per detector and per family at the shipped defaults: recall
on the family's faults, precision, PMI recall (every faulty execution, consequences included),
program-run accuracy and the false-alarm rate per normal execution; the same per robot model;
then the leave-one-family-out figures: for each family, the grid point with the best mean F1 of
``--select`` over the *other* families, and its figures on the held-out family.

    python benchmarks/generalization.py --quick        # 13 sets, about two minutes
    python benchmarks/generalization.py                # 78 sets, 20-30 minutes
"""

from __future__ import annotations

import argparse
import itertools
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from common import machine

from pmwatch.config import load_config
from pmwatch.detect.configure import build_detectors
from pmwatch.evaluate import device_report
from pmwatch.pipeline import Ingest
from pmwatch.sim.robot import MODELS
from pmwatch.sim.scenario import ALL_FAULTS, RUN_FAULTS
from pmwatch.store import Store

DEFAULT_GRID = ("history_residual.threshold=6,4,8", "spread_residual.threshold=3,2.5,4")
COUNTS = ("tp", "fp", "fn", "family_caught", "family_faults", "normal", "runs", "runs_right")


def style_of(robot: str, seed: int) -> str:
    """The message style of a set: A and B in turn over seeds and robot models."""
    return "AB"[(seed + list(MODELS).index(robot)) % 2]


def simulate_args(family: str, robot: str, seed: int, quick: bool) -> list[str]:
    """``pmwatch simulate`` options of one log set (without the output directory)."""
    size = ["--days", "1", "--boots", "2-3"] if quick else ["--days", "2", "--boots", "2-3"]
    rates = ["--fault-rate", "0", "--run-fault-rate", "0.35"] if family in RUN_FAULTS else ["--fault-rate", "0.05"]
    style = style_of(robot, seed)
    tick = ["--tick-unit", "1ms"] if MODELS[robot].sample_ms % 10 else []
    return ["--seed", str(seed), "--faults", family, "--robot", robot, "--style", style, *size, *rates, *tick]


def make_set(workdir: Path, args: list[str]) -> Path:
    """Simulate one log set (a set an earlier run finished with the same arguments is reused)."""
    out = workdir / "_".join(a.lstrip("-") for a in args)
    done = out.with_name(out.name + ".simulated")
    if not (out.is_dir() and done.is_file()):
        subprocess.run([sys.executable, "-m", "pmwatch", "simulate", str(out), *args], check=True, stdout=subprocess.DEVNULL)
        done.write_text(" ".join(args))
    return out


def grid_points(specs: list[str]) -> list[dict[str, float]]:
    """The product of ``detector.param=v1,v2,...`` specs; the first value of each comes first."""
    axes = []
    for spec in specs:
        key, _, values = spec.partition("=")
        axes.append([(f"detectors.{key.strip()}", float(v)) for v in values.split(",")])
    return [dict(point) for point in itertools.product(*axes)]


def _counts(report: dict[str, Any], truth: dict[str, Any], family: str) -> dict[str, dict[str, int]]:
    out = {}
    for name, d in report["detectors"].items():
        by = d["recall_by_fault"].get(family, {"caught": 0, "faults": 0})
        out[name] = {
            "tp": d["tp"],
            "fp": d["fp"],
            "fn": d["fn"],
            "family_caught": by["caught"],
            "family_faults": by["faults"],
            "normal": report["pmis"] - report["faulty_pmis"],
            "runs": report["program_runs"],
            "runs_right": round(d["run_accuracy"] * report["program_runs"]),
        }
    return out


def judge(logdir: Path, family: str, points: list[dict[str, float]]) -> list[dict[str, dict[str, int]]]:
    """Counts per detector at every grid point: one ingest, then the detectors replaced."""
    truth = json.loads((logdir / "truth.json").read_text())["devices"][0]
    results = []
    with tempfile.TemporaryDirectory(prefix="pmwatch-gen-") as store_dir:
        config = load_config(None, points[0])
        ingest = Ingest(logdir, Store(Path(store_dir), logdir), config, build_detectors(config), settle_after_runs=0)
        try:
            ingest.run_once()
            engine = ingest.pipelines[truth["device"]].engine
            for i, point in enumerate(points):
                if i:
                    engine.replace_detectors(list(build_detectors(load_config(None, point)).pm))
                    engine.run()
                results.append(_counts(device_report(engine, truth), truth, family))
        finally:
            ingest.close()
    return results


def _add(into: dict[str, dict[str, int]], counts: dict[str, dict[str, int]]) -> None:
    for name, c in counts.items():
        row = into.setdefault(name, dict.fromkeys(COUNTS, 0))
        for k in COUNTS:
            row[k] += c[k]


def figures(c: dict[str, int]) -> dict[str, float | None]:
    """Family recall, precision, PMI recall, F1, run accuracy and false-alarm rate from counts."""
    tp, fp, fn = c["tp"], c["fp"], c["fn"]
    precision = tp / (tp + fp) if tp + fp else None
    recall = tp / (tp + fn) if tp + fn else None
    f1 = 2 * precision * recall / (precision + recall) if precision and recall else 0.0
    return {
        "family_recall": c["family_caught"] / c["family_faults"] if c["family_faults"] else None,
        "precision": precision,
        "pmi_recall": recall,
        "f1": f1,
        "run_accuracy": c["runs_right"] / c["runs"] if c["runs"] else None,
        "false_alarm_rate": fp / c["normal"] if c["normal"] else None,
    }


def _f(v: float | None, digits: int = 3) -> str:
    return "–" if v is None else f"{v:.{digits}f}"


def _table(title: str, header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]

    def line(cells: list[str]) -> str:
        return "| " + " | ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths))) + " |"

    out = [f"\n{title}\n", line(header), "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    return "\n".join(out + [line(r) for r in rows])


def report(cells: dict[tuple[str, str, int], list[dict]], points: list[dict[str, float]], select: str) -> dict[str, Any]:
    """Print the tables; return the figures as a document."""
    families = sorted({k[0] for k in cells}, key=ALL_FAULTS.index)
    robots = sorted({k[1] for k in cells}, key=list(MODELS).index)
    detectors = list(next(iter(cells.values()))[0])
    by_family: dict[str, dict] = {f: {} for f in families}
    by_robot: dict[str, dict] = {r: {} for r in robots}
    by_style: dict[str, dict] = {}
    per_point: list[dict[str, dict]] = [{f: {} for f in families} for _ in points]
    for (family, robot, seed), results in cells.items():
        _add(by_family[family], results[0])
        _add(by_robot[robot], results[0])
        _add(by_style.setdefault(style_of(robot, seed), {}), results[0])
        for i, counts in enumerate(results):
            _add(per_point[i][family], counts)
    normal = sum(by_family[f][detectors[0]]["normal"] for f in families)
    print(
        _table(
            "Recall per family at the shipped defaults (faults of the family caught / injected)",
            ["detector", *families],
            [
                [d, *(f"{by_family[f][d]['family_caught']}/{by_family[f][d]['family_faults']}" for f in families)]
                for d in detectors
            ],
        )
    )
    total = {d: {k: sum(by_family[f][d][k] for f in families) for k in COUNTS} for d in detectors}
    print(
        _table(
            f"Over every set at the shipped defaults ({normal} normal executions)",
            ["detector", "precision", "PMI recall", "F1", "run acc.", "false alarms / normal exec."],
            [
                [
                    d,
                    *(_f(figures(total[d])[k]) for k in ("precision", "pmi_recall", "f1", "run_accuracy")),
                    _f(figures(total[d])["false_alarm_rate"], 4),
                ]
                for d in detectors
            ],
        )
    )
    for d in (select, "pm_method"):
        print(
            _table(
                f"`{d}` per family at the shipped defaults",
                ["family", "family recall", "precision", "PMI recall", "run acc.", "false alarms / normal exec."],
                [
                    [
                        f,
                        *(_f(figures(by_family[f][d])[k]) for k in ("family_recall", "precision", "pmi_recall", "run_accuracy")),
                        _f(figures(by_family[f][d])["false_alarm_rate"], 4),
                    ]
                    for f in families
                ],
            )
        )
    print(
        _table(
            "Per robot model at the shipped defaults",
            ["robot", *(f"{d} {m}" for d in (select, "pm_method") for m in ("PMI recall", "run acc.", "FA rate"))],
            [
                [
                    r,
                    *(
                        _f(figures(by_robot[r][d])[k], 4 if k == "false_alarm_rate" else 3)
                        for d in (select, "pm_method")
                        for k in ("pmi_recall", "run_accuracy", "false_alarm_rate")
                    ),
                ]
                for r in robots
            ],
        )
    )
    print(
        _table(
            "Per message style at the shipped defaults",
            ["style", *(f"{d} {m}" for d in (select, "pm_method") for m in ("precision", "PMI recall", "FA rate"))],
            [
                [
                    style,
                    *(
                        _f(figures(by_style[style][d])[k], 4 if k == "false_alarm_rate" else 3)
                        for d in (select, "pm_method")
                        for k in ("precision", "pmi_recall", "false_alarm_rate")
                    ),
                ]
                for style in sorted(by_style)
            ],
        )
    )
    lofo = []
    for held in families:
        train = [f for f in families if f != held]
        scores = [sum(figures(per_point[i][f][select])["f1"] or 0.0 for f in train) / len(train) for i in range(len(points))]
        best = max(range(len(points)), key=lambda i: (scores[i], -i))
        chosen = figures(per_point[best][held][select])
        shipped = figures(per_point[0][held][select])
        paper = figures(per_point[best][held]["pm_method"])
        lofo.append({"held_out": held, "chosen": points[best], "figures": chosen, "shipped": shipped, "pm_method": paper})
    print(
        _table(
            f"Leave one family out: `{select}` with the grid point of best mean F1 on the other families",
            [
                "held out",
                "chosen",
                "family recall",
                "precision",
                "PMI recall",
                "run acc.",
                "FA rate",
                "shipped: family recall",
                "pm_method: family recall",
            ],
            [
                [
                    r["held_out"],
                    " ".join(f"{k.split('.')[1]}.{k.split('.')[2]}={v:g}" for k, v in r["chosen"].items()) or "–",
                    *(_f(r["figures"][k]) for k in ("family_recall", "precision", "pmi_recall", "run_accuracy")),
                    _f(r["figures"]["false_alarm_rate"], 4),
                    _f(r["shipped"]["family_recall"]),
                    _f(r["pm_method"]["family_recall"]),
                ]
                for r in lofo
            ],
        )
    )
    return {
        "points": points,
        "by_family": {f: {d: figures(c) for d, c in by_family[f].items()} for f in families},
        "by_robot": {r: {d: figures(c) for d, c in by_robot[r].items()} for r in robots},
        "by_style": {st: {d: figures(c) for d, c in by_style[st].items()} for st in sorted(by_style)},
        "overall": {d: figures(total[d]) for d in detectors},
        "per_point": [{f: {d: figures(c) for d, c in per_point[i][f].items()} for f in families} for i in range(len(points))],
        "leave_one_family_out": lofo,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="one small set per family, the robot models in turn")
    p.add_argument("--seeds", type=int, default=2, help="seeds per family and robot model at full size (default 2)")
    p.add_argument("--families", default=",".join(ALL_FAULTS), help="comma-separated families (default: all 13)")
    p.add_argument(
        "--grid", action="append", metavar="DETECTOR.PARAM=V1,V2", help=f"parameter grid (default {' '.join(DEFAULT_GRID)})"
    )
    p.add_argument("--select", default="verdict", help="the detector whose F1 chooses the grid point (default verdict)")
    p.add_argument("--workdir", type=Path, help="keep the simulated logs here and reuse them (default: a temporary directory)")
    p.add_argument("--json", type=Path, help="also write the figures to this file")
    args = p.parse_args()
    families = [f.strip() for f in args.families.split(",") if f.strip()]
    unknown = [f for f in families if f not in ALL_FAULTS]
    if unknown:
        p.error(f"unknown families {', '.join(unknown)}; expected some of {', '.join(ALL_FAULTS)}")
    points = grid_points(args.grid or list(DEFAULT_GRID))
    robots = list(MODELS)
    if args.quick:
        plan = [(f, robots[i % len(robots)], 1) for i, f in enumerate(families)]
    else:
        plan = [(f, r, s) for f in families for r in robots for s in range(1, args.seeds + 1)]
    started = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="pmwatch-gen-logs-") as tmp:
        workdir = args.workdir or Path(tmp)
        workdir.mkdir(parents=True, exist_ok=True)
        cells = {}
        for n, (family, robot, seed) in enumerate(plan, 1):
            sim = simulate_args(family, robot, seed, args.quick)
            cells[(family, robot, seed)] = judge(make_set(workdir, sim), family, points)
            print(f"[{n}/{len(plan)}] {' '.join(sim)}  ({time.perf_counter() - started:.0f} s)", file=sys.stderr)
        doc = report(cells, points, args.select)
    elapsed = time.perf_counter() - started
    print(f"\n{len(plan)} log sets, {len(points)} grid points, {elapsed:.0f} s; {machine()}")
    if args.json:
        args.json.write_text(json.dumps({**doc, "sets": [list(k) for k in cells], "elapsed_s": elapsed}, indent=1))


if __name__ == "__main__":
    main()
