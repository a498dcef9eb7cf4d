"""The subcommands: ``simulate``, ``plugins``, ``trace``, ``evaluate``, ``config``, ``export``, ``schema``, ``store``, ``import``."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pmwatch import output
from pmwatch.errors import PmwatchError

if TYPE_CHECKING:
    from pmwatch.config import Config

from pmwatch.cli.common import (
    detector_options,
    ingested,
    open_store,
    outside,
    positive,
    resolve_logdir,
    store_options,
    store_path,
)


def _range(text: str) -> tuple[int, int]:
    """``3-10`` or ``5`` as an inclusive (min, max) pair."""
    try:
        lo, _, hi = text.partition("-")
        a, b = int(lo), int(hi or lo)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected N or MIN-MAX, got {text!r}") from None
    if a < 1 or b < a:
        raise argparse.ArgumentTypeError(f"expected 1 <= MIN <= MAX, got {text!r}")
    return a, b


def _fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number between 0 and 1, got {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a number between 0 and 1, got {text!r}")
    return value


def _faults(text: str) -> tuple[str, ...]:
    """A comma-separated list of fault families (``pmwatch.sim.scenario.ALL_FAULTS``), or ``all``."""
    from pmwatch.sim.scenario import ALL_FAULTS

    if text.strip() == "all":
        return ALL_FAULTS
    names = tuple(dict.fromkeys(n.strip().replace("-", "_") for n in text.split(",") if n.strip()))
    unknown = [n for n in names if n not in ALL_FAULTS]
    if unknown or not names:
        named = ", ".join(unknown) if unknown else repr(text)
        raise argparse.ArgumentTypeError(f"unknown fault family {named}; expected some of {', '.join(ALL_FAULTS)}, or all")
    return names


def _rotation(text: str) -> str:
    """logrotate's directives, checked (:class:`pmwatch.sim.rotation.Rotation`)."""
    from pmwatch.sim.rotation import Rotation

    try:
        Rotation.parse(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def _simulate_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        help="write a simulated cobot log directory (with a truth file)",
        description="Simulate a six-axis cobot running gluing programs and write its operation and "
        "sensing logs, plus truth.json naming every faulty execution and the index counts to expect.",
    )
    p.add_argument("outdir", type=Path, help="directory to write (must be empty or absent)")
    p.add_argument("--seed", type=int, default=1, help="random seed; the same seed gives the same bytes (default 1)")
    p.add_argument("--days", type=int, default=1, help="days of operation (default 1)")
    p.add_argument("--programs", type=int, default=5, help="number of different programs (default 5)")
    p.add_argument("--fault-rate", type=_fraction, default=0.03, help="fraction of executions with a fault (default 0.03)")
    p.add_argument(
        "--robot",
        choices=("niryo", "medium", "compact"),
        default="niryo",
        help="robot model: niryo (desktop arm, 100 Hz, the default), medium (a 5 kg-class cobot, 125 Hz: "
        "needs --tick-unit 1ms), compact (a light arm, 50 Hz); see docs/formats.md",
    )
    p.add_argument("--style", choices=("A", "B"), default="A", help="operation message style (default A)")
    p.add_argument("--shape", choices=("frame", "value"), default="frame", help="sensing record shape (default frame)")
    p.add_argument("--device", default="1", help="device name written into the logs (default 1)")
    p.add_argument("--tick-unit", choices=("10ms", "1ms"), default="10ms", help="sensing tick unit (default 10ms)")
    p.add_argument("--start", default="2020-05-19", help="first day, YYYY-MM-DD (default 2020-05-19)")
    p.add_argument("--timezone", default="UTC", help="device local time zone for DateTime (default UTC)")
    p.add_argument("--boots", type=_range, default=(3, 10), metavar="MIN-MAX", help="boots per day (default 3-10)")
    p.add_argument("--runs", type=_range, default=(2, 4), metavar="MIN-MAX", help="program runs per boot (default 2-4)")
    p.add_argument("--iterations", type=_range, default=(3, 8), metavar="MIN-MAX", help="loop iterations per run (default 3-8)")
    p.add_argument(
        "--power-loss-rate", type=_fraction, default=0.1, help="fraction of boots that end in a power loss (default 0.1)"
    )
    p.add_argument(
        "--overload-run-rate",
        type=_fraction,
        default=0.0,
        help="fraction of program runs in which a heavier tool is fitted from some iteration on (default 0)",
    )
    p.add_argument(
        "--faults",
        type=_faults,
        default=None,
        metavar="LIST",
        help="fault families in the mix, comma-separated, or all (default: the first seven). Execution faults, "
        "drawn at --fault-rate: overload, interrupted, vibration, position_error, rushed, stretched, stop_and_go, "
        "start_offset, collision_spike, sensor_dropout; run faults, in --run-fault-rate of the program runs from "
        "some iteration on: payload_loss, tool_change, drift",
    )
    p.add_argument(
        "--run-fault-rate",
        type=_fraction,
        default=0.1,
        help="fraction of program runs with a run fault, when --faults names one (default 0.1)",
    )
    p.add_argument(
        "--wear-per-day",
        type=_fraction,
        default=0.0,
        metavar="FRACTION",
        help="growth of one joint's friction per day, e.g. 0.05 (default 0: no wear)",
    )
    p.add_argument(
        "--wear-joint", type=int, choices=range(1, 7), default=2, metavar="1-6", help="the joint that wears (default 2)"
    )
    p.add_argument(
        "--revision-rate", type=_fraction, default=0.1, help="chance an operator edits a program before a boot (default 0.1)"
    )
    p.add_argument("--no-quirks", action="store_true", help="write textbook logs, without the quirks real controllers show")
    p.add_argument(
        "--gzip-archives", action="store_true", help="gzip every day but the last (or every rotated file with --rotate-size)"
    )
    p.add_argument(
        "--rotate-size",
        type=int,
        default=0,
        metavar="BYTES",
        help="rotate files when they reach BYTES, like logrotate (0: one file per day)",
    )
    live = p.add_argument_group("live mode")
    live.add_argument("--live", action="store_true", help="append in real time (100 Hz), root elements left open")
    live.add_argument("--speed", type=positive, default=1.0, help="time factor in live mode, e.g. 10 for ten times real time")
    live.add_argument(
        "--rotation",
        type=_rotation,
        default="rename",
        metavar="DIRECTIVES",
        help="how live files are rotated with --rotate-size, as logrotate's directives: rename (the default), copytruncate, compress, delaycompress, dateext, 'dateformat FMT', 'extension EXT', e.g. 'compress delaycompress dateext'",
    )
    p.set_defaults(run=_run_simulate)


def _run_simulate(args: argparse.Namespace) -> int:
    from pmwatch.sim import SimOptions, simulate
    from pmwatch.timebase import tick_unit_ms, zone

    zone(args.timezone)  # validates the name
    if args.outdir.exists() and any(args.outdir.iterdir()):
        raise PmwatchError(f"{args.outdir} is not empty; choose a new directory")
    options = SimOptions(
        seed=args.seed,
        days=args.days,
        programs=args.programs,
        fault_rate=args.fault_rate,
        style=args.style,
        shape=args.shape,
        device=args.device,
        start=args.start,
        timezone=args.timezone,
        tick_unit_ms=tick_unit_ms(args.tick_unit),
        boots_per_day=args.boots,
        runs_per_boot=args.runs,
        iterations=args.iterations,
        power_loss_rate=args.power_loss_rate,
        overload_run_rate=args.overload_run_rate,
        wear_per_day=args.wear_per_day,
        wear_joint=args.wear_joint,
        revision_rate=args.revision_rate,
        quirks=not args.no_quirks,
        gzip_archives=args.gzip_archives,
        run_fault_rate=args.run_fault_rate,
        robot=args.robot,
        **({"faults": args.faults} if args.faults else {}),
    )
    if args.days < 1 or args.programs < 1:
        raise PmwatchError("--days and --programs must be at least 1")
    from pmwatch.sim.robot import MODELS

    period = MODELS[args.robot].sample_ms
    if period % options.tick_unit_ms:
        raise PmwatchError(
            f"--robot {args.robot} samples every {period:g} ms, not a whole number of {args.tick_unit} ticks; add --tick-unit 1ms"
        )
    try:
        truth = simulate(
            args.outdir, options, live=args.live, speed=args.speed, rotate_bytes=args.rotate_size, rotation=args.rotation
        )
    except KeyboardInterrupt:
        return 130
    counts = truth["devices"][0]["counts"]
    output.write(
        f"wrote {args.outdir}: {counts['boot_idx']} boots, {counts['program_idx']} program runs, "
        f"{counts['pmi_idx']} motion executions, {len(truth['devices'][0]['faults'])} faulty"
    )
    return 0


def _plugins_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "plugins",
        help="list the loaded plugins and their detectors",
        description="List the loaded plugins, their detectors, versions and parameters.",
    )
    p.add_argument("--json", action="store_true", help="as JSON")
    p.add_argument("--config", type=Path, help="configuration file")
    p.set_defaults(run=_run_plugins)


def _run_plugins(args: argparse.Namespace) -> int:
    from pmwatch.config import load_config
    from pmwatch.detect.configure import build_detectors, describe
    from pmwatch.plugins import plugin_infos, plugin_manager

    config = load_config(args.config)
    active = {d.name: d.params() for d in [*build_detectors(config).pm, *build_detectors(config).stream]}
    infos = plugin_infos(plugin_manager(config.get("plugins.disable")))
    doc: list[dict[str, Any]] = [
        {
            "name": i.name,
            "source": i.source,
            "version": i.version,
            "detectors": [{**describe(c), "parameters": active.get(c.name, describe(c)["parameters"])} for c in i.detectors],
        }
        for i in infos
    ]
    if args.json:
        output.write(json.dumps({"plugins": doc}, indent=1, default=str))
        return 0
    lines = []
    for plugin in doc:
        lines.append(f"{plugin['name']} ({plugin['source']} {plugin['version']})")
        for d in plugin["detectors"]:
            params = ", ".join(f"{k}={v}" for k, v in d["parameters"].items() if k != "floors")
            requires = f" requires {', '.join(d['requires'])}" if d["requires"] else ""
            lines.append(f"  {d['name']} [{d['kind']}] v{d['version']}: {d['description']}{requires}")
            if params:
                lines.append(f"    {params}")
    output.write("\n".join(lines))
    return 0


def _trace_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "trace",
        help="the whole chain behind one motion execution",
        description="Ingest LOGDIR, judge, and print everything known about one PMI: its place in the PM index, program and motion command, every channel's E_PMI against the representative's, each detector's verdict, and the WARN/ERROR events near it.",
    )
    p.add_argument("logdir", type=Path)
    p.add_argument("pmi_idx", type=int)
    p.add_argument("--device", help="the device (needed when LOGDIR holds several)")
    p.add_argument("--json", action="store_true", help="as JSON")
    store_options(p)
    detector_options(p)
    p.set_defaults(run=_run_trace)


def _run_trace(args: argparse.Namespace) -> int:
    from pmwatch.detect.records import trace

    config, ingest = ingested(args, settle=False)
    ingest.close()
    devices = [args.device] if args.device else sorted(ingest.pipelines)
    found = []
    for name in devices:
        p = ingest.pipelines.get(name)
        if p is None:
            raise PmwatchError(f"no device {name!r} in {ingest.logdir}")
        t = trace(p.engine, args.pmi_idx, int(config.get("faults.before_ms")), int(config.get("faults.after_ms")))
        if t is not None:
            found.append(t)
    if not found:
        raise PmwatchError(f"no judged motion execution with PMI_idx {args.pmi_idx}")
    if len(found) > 1:
        raise PmwatchError(
            f"PMI_idx {args.pmi_idx} exists on devices {', '.join(t['device'] for t in found)}; choose one with --device"
        )
    from pmwatch.report import trace_text

    output.write(json.dumps(found[0], indent=1) if args.json else trace_text(found[0]))
    return 0


def _evaluate_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "evaluate",
        help="compare verdicts with a truth file",
        description="Ingest LOGDIR, judge, and compare every detector's verdicts with a truth file (the simulator's or an importer's): PMI precision, recall and F1, program-run accuracy, false-positive intervals, recall per fault type.",
    )
    p.add_argument("logdir", type=Path)
    p.add_argument("--truth", type=Path, help="truth file (default: LOGDIR/truth.json, or truth.json in each device folder)")
    p.add_argument(
        "--table", action="store_true", help="also print the anomaly rate per joint x parameter x program (the paper's Table 2)"
    )
    p.add_argument("--json", action="store_true", help="as JSON")
    store_options(p)
    detector_options(p)
    p.set_defaults(run=_run_evaluate)


def _truth_entries(args: argparse.Namespace, logdir: Path) -> dict[str, dict]:
    paths = [args.truth] if args.truth else sorted(logdir.glob("truth.json")) + sorted(logdir.glob("*/truth.json"))
    if not paths:
        raise PmwatchError(f"no truth file: give --truth, or put truth.json in {logdir}")
    entries = {}
    for path in paths:
        try:
            doc = json.loads(Path(path).read_text(encoding="utf-8"))
            for d in doc["devices"]:
                entries[d["device"]] = d
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise PmwatchError(f"{path}: not a readable truth file ({exc})") from None
    return entries


def _run_evaluate(args: argparse.Namespace) -> int:
    from pmwatch.evaluate import anomaly_table, device_report

    config, ingest = ingested(args, settle=False)
    ingest.close()
    truths = _truth_entries(args, ingest.logdir)
    reports: list[dict[str, Any]] = []
    tables: list[dict[str, Any]] = []
    for name, p in sorted(ingest.pipelines.items()):
        if name not in truths:
            continue
        reports.append(device_report(p.engine, truths[name]))
        if args.table:
            tables.extend({"device": name, **row} for row in anomaly_table(p.engine))
    if not reports:
        raise PmwatchError(f"the truth file names none of the devices found ({', '.join(sorted(ingest.pipelines))})")
    if args.json:
        output.write(json.dumps({"evaluation": reports, **({"table": tables} if args.table else {})}, indent=1))
        return 0
    from pmwatch.report import evaluation_text

    output.write(evaluation_text(reports, tables if args.table else None))
    return 0


def _config_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "config",
        help="show the effective configuration and where each value came from",
        description="Read the configuration (--config, else the user's config directory, else /etc/pmwatch.toml) "
        "over the defaults, check it, and print every setting with where its value came from.",
    )
    p.add_argument("--show", action="store_true", help="print the effective configuration (the default action)")
    p.add_argument("--json", action="store_true", help="as JSON: {key: {value, source}}")
    p.add_argument("--config", type=Path, help="configuration file")
    p.set_defaults(run=_run_config)


def _run_config(args: argparse.Namespace) -> int:
    from pmwatch.config import effective, load_config, show
    from pmwatch.detect.configure import build_detectors

    config = load_config(args.config)
    build_detectors(config)  # adds the plugins' defaults and checks every detector's parameters
    if args.json:
        doc = {
            "file": str(config.path) if config.path else None,
            "settings": {key: {"value": value, "source": source} for key, value, source in effective(config)},
        }
        output.write(json.dumps(doc, indent=1))
    else:
        output.write(show(config))
    return 0


def _export_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export",
        help="write the store's tables as Parquet or CSV, partitioned by device and date",
        description="Bring the store up to date with LOGDIR, then write its tables (executions with features, "
        "anomalies, PM_idx variances, events, fault records, ...) under OUT as OUT/<table>/device=<d>/date=<day>/, "
        "which DuckDB, polars, pandas and Spark read as they are (docs/querying.md).",
    )
    p.add_argument(
        "logdir", nargs="?", type=Path, help="log directory (default: $PMWATCH_LOGDIR, the config's logdir, /var/log/cobot)"
    )
    p.add_argument(
        "out",
        type=Path,
        help="directory to write: absent, empty, or an earlier export (whose files are replaced; nothing else in OUT is touched)",
    )
    p.add_argument("--format", choices=("parquet", "csv"), default="parquet", help="file format (default parquet)")
    store_options(p)
    detector_options(p)
    p.set_defaults(run=_run_export)


def _run_export(args: argparse.Namespace) -> int:
    from pmwatch.export import export

    config, ingest = ingested(args, progress=True)
    try:
        outside(args.out, ingest.logdir, "the export")
        outside(args.out, ingest.store.path, "the export")
        rows = export(ingest, args.out, args.format)
    finally:
        ingest.close()
    written = ", ".join(f"{name} {n}" for name, n in rows.items() if n)
    output.write(f"wrote {args.out} ({args.format}, {len(ingest.pipelines)} devices): {written or 'no rows'}")
    return 0


def _schema_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "schema",
        help="print the JSON Schema of the --once --json document",
        description="Print the JSON Schema (draft 2020-12) that every --once --json document of this "
        "pmwatch validates against, as shipped inside the installation (docs/operations.md).",
    )
    p.set_defaults(run=_run_schema)


def _run_schema(args: argparse.Namespace) -> int:
    from pmwatch import package_files

    output.write(package_files.read_text("report.schema.json"), end="")
    return 0


def _store_parser(sub: argparse._SubParsersAction) -> None:
    """Add ``store check`` and ``store repair`` to ``sub``."""
    p = sub.add_parser(
        "store",
        help="check every file of a store against its checksum, or repair it",
        description="check: verify every file of the store (marker, reported anomalies, checkpoints, segments) "
        "against its checksum and name those damaged or missing; exit status 0 when all are intact, 1 when not. "
        "repair: move the damaged files to STORE/quarantine/ and bring the store up to date with the logs, "
        "rebuilding what they held (docs/operations.md).",
    )
    p.add_argument("action", choices=("check", "repair"))
    p.add_argument(
        "logdir", nargs="?", type=Path, help="log directory (default: $PMWATCH_LOGDIR, the config's logdir, /var/log/cobot)"
    )
    p.add_argument("--store", type=Path, help="store directory (default: the LOGDIR's)")
    p.add_argument("--config", type=Path, help="configuration file")
    p.set_defaults(run=_run_store)


def _run_store(args: argparse.Namespace) -> int:
    """``pmwatch store check|repair``."""
    from pmwatch.config import load_config
    from pmwatch.store import MARKER
    from pmwatch.store.check import EXIT_DAMAGED, check, describe
    from pmwatch.store.lock import StoreLock

    config = load_config(args.config)
    logdir = resolve_logdir(args, config)
    if args.action == "repair":
        return _repair(args, config, logdir)
    root = store_path(args, config, logdir)
    if not (root / MARKER).is_file():
        raise PmwatchError(f"{root} is not a pmwatch store (no {MARKER})")
    lock = StoreLock(root)
    lock.acquire(float(config.get("ingest.lock_wait_s")))  # a run that writes meanwhile would show files half-collected
    try:
        report = check(root)
    finally:
        lock.release()
    output.write("\n".join(describe(root, report)))
    return EXIT_DAMAGED if report.damaged else 0


def _repair(args: argparse.Namespace, config: Config, logdir: Path) -> int:
    """``pmwatch store repair``: damaged files to the quarantine, then the store brought up to date from the logs."""
    from pmwatch.detect.configure import build_detectors
    from pmwatch.pipeline import Ingest
    from pmwatch.store import MARKER
    from pmwatch.store.check import EXIT_DAMAGED, check, describe, set_aside

    root = store_path(args, config, logdir)
    if not (root / MARKER).is_file():
        raise PmwatchError(f"{root} is not a pmwatch store (no {MARKER})")
    if not logdir.is_dir():
        raise PmwatchError(f"{logdir}: no such log directory; a repair rebuilds the store from its logs")
    store = open_store(args, config, logdir)  # locked; a damaged marker is set aside and written again
    lines = [*store.notes, *set_aside(root, check(root))]
    ingest = Ingest(logdir, store, config, build_detectors(config), repair=True)
    try:
        ingest.run_once()
    finally:
        ingest.close()
    lines += [f"device {name}: {note}" for name, p in sorted(ingest.pipelines.items()) for note in p.notes]
    report = check(root)
    output.write("\n".join([*lines, *describe(root, report)]))
    return EXIT_DAMAGED if report.damaged else 0


SUBCOMMANDS: dict[str, Callable[[argparse._SubParsersAction], None]] = {
    "config": _config_parser,
    "export": _export_parser,
    "simulate": _simulate_parser,
    "trace": _trace_parser,
    "plugins": _plugins_parser,
    "evaluate": _evaluate_parser,
    "schema": _schema_parser,
    "import": lambda sub: __import__("pmwatch.importers.cli", fromlist=["add_parser"]).add_parser(sub),
    "store": _store_parser,
}


def sub_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="pmwatch")
    sub = parser.add_subparsers(dest="command", required=True)
    for build in SUBCOMMANDS.values():
        build(sub)
    return parser
