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

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from pmwatch.errors import PmwatchError
from pmwatch.store import MARKER
from pmwatch.store.integrity import QUARANTINE, quarantine, quarantined, read_checked_table, read_signed_json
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
            report.damaged[file.relative_to(root).as_posix()] = (
                f"missing (damaged: in {away.relative_to(root)})" if away else "missing"
            )
            continue
        if size != entry["size"]:
            report.damaged[file.relative_to(root).as_posix()] = f"{size} bytes, not the {entry['size']} written"
        elif crc32_file(file) != entry["crc32"]:
            report.damaged[file.relative_to(root).as_posix()] = "does not match its CRC-32"
    unusable = [cp for cp, files in by_checkpoint.items() if any(f in report.damaged for f in files)]
    if unusable:
        report.unusable[device.relative_to(root).as_posix()] = unusable
    on_disk = {f.relative_to(device).as_posix() for f in device.rglob("*.arrow")}
    report.unlisted += len(on_disk - set(listed))


def describe(root: Path, report: Report) -> list[str]:
    """The lines ``pmwatch store check`` prints."""
    lines = [f"{root}: {report.checked} files checked, " + (f"{len(report.damaged)} damaged" if report.damaged else "all intact")]
    lines += [f"damaged: {rel}: {why}" for rel, why in sorted(report.damaged.items())]
    if report.unlisted:
        lines.append(
            f"{report.unlisted} segment files no checkpoint lists (left by an interrupted run; the next run removes them)"
        )
    held = sum(1 for p in (root / QUARANTINE).rglob("*") if p.is_file()) if (root / QUARANTINE).is_dir() else 0
    if held:
        lines.append(
            f"{QUARANTINE}/ holds {held} file{'s' if held > 1 else ''} set aside earlier (pmwatch never reads them again)"
        )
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
