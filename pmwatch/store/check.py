"""``pmwatch store check`` and ``pmwatch store repair``: every file of a store against its checksum.

``check`` reads every file the store holds that has a checksum (the marker, ``reported.arrow``,
each device's checkpoints and every segment and held-samples file they list) and names those
that are damaged or missing; exit status 0 when none is, 1 when one is. ``repair`` moves the
damaged files to ``STORE/quarantine/``, and the checkpoints that list one of them but the newest,
then brings the store up to date with the logs as ``--once`` does: a device whose store cannot be
used as it is falls back to an older checkpoint or is rebuilt from the logs that remain (what only
the store held of logs that are gone is lost, and said so), and checks again.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from pmwatch.errors import PmwatchError
from pmwatch.store import MARKER
from pmwatch.store.integrity import QUARANTINE, quarantine, quarantined, read_checked_table, read_signed_json
from pmwatch.store.lock import StoreLock
from pmwatch.store.reported import FILE as REPORTED
from pmwatch.store.segments import Damaged, crc32_file

EXIT_DAMAGED = 1


@dataclass
class Report:
    """What a check found: files checked, and per damaged or missing file (relative to the store) why."""

    checked: int = 0
    damaged: dict[str, str] = field(default_factory=dict)
    #: per device directory, its checkpoints that list a damaged or missing file (newest first)
    unusable: dict[str, list[str]] = field(default_factory=dict)
    unlisted: int = 0  # segment files no checkpoint lists (left by an interrupted run; the next start removes them)


def check(root: Path) -> Report:
    """Check every file of the store at ``root`` that carries or has a checksum."""
    if not (root / MARKER).is_file():
        raise PmwatchError(f"{root} is not a pmwatch store (no {MARKER})")
    report = Report()
    _check(report, root, MARKER, read_signed_json)
    if (root / REPORTED).is_file():
        _check(report, root, REPORTED, read_checked_table)
    for device in sorted((root / "devices").iterdir()) if (root / "devices").is_dir() else []:
        _check_device(report, root, device)
    return report


def _check(report: Report, root: Path, rel: str, read: Callable[[Path], object]) -> None:
    """Check the file ``rel``, which carries its checksum, by reading it with ``read``."""
    report.checked += 1
    try:
        read(root / rel)
    except (OSError, Damaged) as exc:
        report.damaged[rel] = getattr(exc, "strerror", None) or str(exc)


def _check_device(report: Report, root: Path, device: Path) -> None:
    """A device's checkpoints and every file they list (each file once)."""
    listed: dict[str, dict] = {}
    by_checkpoint: dict[str, list[str]] = {}
    for path in sorted((device / "checkpoints").glob("*.json"), reverse=True):
        rel = path.relative_to(root).as_posix()
        report.checked += 1
        try:
            doc = read_signed_json(path)
            files = {f"{table}/{e['name']}": e for table, entries in doc["segments"].items() for e in entries}
            files.update({f"state/{e['name']}": e for e in (doc.get("held") or {}).values()})
        except (OSError, Damaged) as exc:
            report.damaged[rel] = getattr(exc, "strerror", None) or str(exc)
            continue
        except (KeyError, TypeError, AttributeError):
            report.damaged[rel] = "incomplete"
            continue
        by_checkpoint[rel] = [f"{device.relative_to(root).as_posix()}/{name}" for name in files]
        listed.update(files)
    for name, entry in listed.items():
        file = device / name
        report.checked += 1
        try:
            size = file.stat().st_size
        except OSError:
            away = quarantined(root, file.relative_to(root).as_posix())
            report.damaged[file.relative_to(root).as_posix()] = f"missing (damaged: in {away.relative_to(root)})" if away else "missing"
            continue
        if size != entry["size"]:
            report.damaged[file.relative_to(root).as_posix()] = f"{size} bytes, not the {entry['size']} written"
        elif crc32_file(file) != entry["crc32"]:
            report.damaged[file.relative_to(root).as_posix()] = "does not match its CRC-32"
    unusable = [cp for cp, files in by_checkpoint.items() if any(f in report.damaged for f in files)]
    if unusable:
        report.unusable[device.relative_to(root).as_posix()] = unusable
    files = {f.relative_to(device).as_posix() for f in device.rglob("*.arrow")}
    report.unlisted += len(files - set(listed))


def describe(root: Path, report: Report) -> list[str]:
    """The lines ``pmwatch store check`` prints."""
    lines = [f"{root}: {report.checked} files checked, " + (f"{len(report.damaged)} damaged" if report.damaged else "all intact")]
    lines += [f"damaged: {rel}: {why}" for rel, why in sorted(report.damaged.items())]
    if report.unlisted:
        lines.append(f"{report.unlisted} segment files no checkpoint lists (left by an interrupted run; the next run removes them)")
    held = sum(1 for p in (root / QUARANTINE).rglob("*") if p.is_file()) if (root / QUARANTINE).is_dir() else 0
    if held:
        lines.append(f"{QUARANTINE}/ holds {held} file{'s' if held > 1 else ''} set aside earlier (pmwatch never reads them again)")
    if report.damaged:
        lines.append(f"`pmwatch store repair LOGDIR --store {root}` sets them aside and rebuilds what they held from the logs")
    return lines


def set_aside(root: Path, report: Report) -> list[str]:
    """Move the damaged files, and the checkpoints but the newest that list one, to the quarantine;
    lines saying what went where."""
    lines = []
    moved = dict(report.damaged)
    for device, checkpoints in report.unusable.items():
        newest = max((root / device / "checkpoints").glob("*.json"), default=None)
        for cp in checkpoints:
            if root / cp != newest:
                moved.setdefault(cp, "lists a damaged or missing file")
    for rel, why in sorted(moved.items()):
        if (root / rel).exists():
            away = quarantine(root, root / rel)
            lines.append(f"moved to the quarantine: {rel} ({why}) -> {away.relative_to(root)}")
    return lines


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Add ``store check`` and ``store repair`` to ``sub``."""
    p = sub.add_parser("store", help="check every file of a store against its checksum, or repair it",
                       description="check: verify every file of the store (marker, reported anomalies, checkpoints, segments) "
                       "against its checksum and name those damaged or missing; exit status 0 when all are intact, 1 when not. "
                       "repair: move the damaged files to STORE/quarantine/ and bring the store up to date with the logs, "
                       "rebuilding what they held (docs/operations.md).")
    p.add_argument("action", choices=("check", "repair"))
    p.add_argument("logdir", nargs="?", type=Path, help="log directory (default: $PMWATCH_LOGDIR, the config's logdir, /var/log/cobot)")
    p.add_argument("--store", type=Path, help="store directory (default: the LOGDIR's)")
    p.add_argument("--config", type=Path, help="configuration file")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """``pmwatch store check|repair``."""
    from pmwatch import cli
    from pmwatch.config import load_config

    config = load_config(args.config)
    logdir = cli._resolve_logdir(args, config)
    if args.action == "repair":
        return _repair(args, config, logdir)
    root = cli._store_path(args, config, logdir)
    if not (root / MARKER).is_file():
        raise PmwatchError(f"{root} is not a pmwatch store (no {MARKER})")
    lock = StoreLock(root)
    lock.acquire(float(config.get("ingest.lock_wait_s")))  # a run that writes meanwhile would show files half-collected
    try:
        report = check(root)
    finally:
        lock.release()
    print("\n".join(describe(root, report)))
    return EXIT_DAMAGED if report.damaged else 0


def _repair(args: argparse.Namespace, config, logdir: Path) -> int:
    from pmwatch import cli
    from pmwatch.detect.configure import build_detectors
    from pmwatch.ingest import Ingest

    root = cli._store_path(args, config, logdir)
    if not (root / MARKER).is_file():
        raise PmwatchError(f"{root} is not a pmwatch store (no {MARKER})")
    if not logdir.is_dir():
        raise PmwatchError(f"{logdir}: no such log directory; a repair rebuilds the store from its logs")
    store = cli._open_store(args, config, logdir)  # locked; a damaged marker is set aside and written again
    lines = [*store.notes, *set_aside(root, check(root))]
    ingest = Ingest(logdir, store, config, build_detectors(config), repair=True)
    try:
        ingest.run_once()
    finally:
        ingest.close()
    lines += [f"device {name}: {note}" for name, p in sorted(ingest.pipelines.items()) for note in p.notes]
    report = check(root)
    print("\n".join([*lines, *describe(root, report)]))
    return EXIT_DAMAGED if report.damaged else 0
