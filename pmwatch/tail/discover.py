"""Finding log files in a log directory, and what kind and device each one is."""

from __future__ import annotations

import fnmatch
import os
from dataclasses import dataclass
from pathlib import Path

OPERATION = "operation"
SENSING = "sensing"
PATTERNS = {OPERATION: "*operation*.xml*", SENSING: "*sensing*.xml*"}


def kind_of(name: str) -> str | None:
    """``operation`` or ``sensing`` for a log file name, None for anything else."""
    low = name.lower()
    if low.startswith(".") or low.endswith((".tmp", ".swp", ".part", "~")):
        return None
    for kind, pattern in PATTERNS.items():
        if fnmatch.fnmatchcase(low, pattern):
            return kind
    return None


@dataclass(frozen=True, slots=True)
class Candidate:
    """A log file found in LOGDIR: path, relative name, kind, the device its folder names."""

    path: Path
    rel: str
    kind: str
    folder_device: str | None
    compressed: bool


def scan(logdir: Path) -> tuple[list[Candidate], list[tuple[str, str]]]:
    """Every log file under ``logdir`` (recursively), and the (path, reason) of folders that
    could not be read."""
    found: list[Candidate] = []
    errors: list[tuple[str, str]] = []

    def onerror(exc: OSError) -> None:
        errors.append((str(exc.filename), exc.strerror or str(exc)))

    for folder, dirs, files in os.walk(logdir, onerror=onerror):
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        rel_folder = os.path.relpath(folder, logdir)
        device = None if rel_folder == "." else Path(rel_folder).parts[0]
        here = Path(folder)
        for name in sorted(files):
            kind = kind_of(name)
            if kind is None:
                continue
            path = here / name
            rel = name if device is None else f"{rel_folder}/{name}"
            found.append(Candidate(path, rel, kind, device, name.lower().endswith(".gz")))
    return found, errors
