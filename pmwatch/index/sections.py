"""The sections the indexer keeps open (a boot, a program run, a motion execution), a motion
execution that has ended and waits for its samples, and the rows produced for the store's tables
(:class:`Outbox`), each made from the section it describes."""

from __future__ import annotations

from dataclasses import dataclass, field

from pmwatch.index.join import Features
from pmwatch.parse.sensing import Samples


@dataclass
class OpenBoot:
    boot_idx: int
    start_ms: int
    implicit: bool
    file: str
    offset: int


@dataclass
class OpenRun:
    program_idx: int
    boot_idx: int
    name: str
    version: str | None
    run_tag: str | None
    start_ms: int
    file: str
    offset: int
    on_name: str = ""  # the name in the ON message (an INFO may give the program's own name)
    program_id: int | None = None
    pm_of_motion: dict[int, int] = field(default_factory=dict)  # motion_id → pm_idx
    executions: dict[int, int] = field(default_factory=dict)  # pm_idx → executions so far


@dataclass
class OpenMotion:
    pmi_idx: int
    program_idx: int
    boot_idx: int
    name: str
    command: str | None
    start_ms: int
    file: str
    offset: int
    last_op_ms: int
    start_pos: str | None = None
    target_pos: str | None = None
    n_warn: int = 0
    n_error: int = 0
    motion_id: int | None = None
    pm_idx: int | None = None
    pm_id: int | None = None
    program_id: int | None = None
    iteration: int = 0


@dataclass
class ClosedMotion:
    """A PMI whose section has ended, waiting for its samples (or final)."""

    motion: OpenMotion
    end_ms: int  # samples with t < end_ms belong to it
    truncated: bool


@dataclass
class Outbox:
    """Rows for the store's tables, produced since the last commit."""

    boots: list[dict] = field(default_factory=list)
    programs: list[dict] = field(default_factory=list)
    program_runs: list[dict] = field(default_factory=list)
    motions: list[dict] = field(default_factory=list)
    pm_idx: list[dict] = field(default_factory=list)
    pmis: list[dict] = field(default_factory=list)
    features: list[tuple[int, Features]] = field(default_factory=list)
    events: list[dict] = field(default_factory=list)
    raw: list[Samples] = field(default_factory=list)

    def empty(self) -> bool:
        return not any(getattr(self, f) for f in self.__dataclass_fields__)


def boot_row(b: OpenBoot, end_ms: int, truncated: bool) -> dict:
    """The ``boots`` row of a boot that has ended at ``end_ms``."""
    return {
        "boot_idx": b.boot_idx,
        "start_ms": b.start_ms,
        "end_ms": end_ms,
        "truncated": truncated,
        "implicit": b.implicit,
        "file": b.file,
        "offset": b.offset,
    }


def program_row(run: OpenRun, pid: int) -> dict:
    """The ``programs`` row of a program first seen in ``run``, as ``program_id`` ``pid``."""
    return {
        "program_id": pid,
        "name": run.name,
        "version": run.version or "",
        "first_program_idx": run.program_idx,
        "first_seen_ms": run.start_ms,
    }


def program_run_row(run: OpenRun, pid: int, end_ms: int, truncated: bool) -> dict:
    """The ``program_runs`` row of a program run that has ended at ``end_ms``."""
    return {
        "program_idx": run.program_idx,
        "program_id": pid,
        "boot_idx": run.boot_idx,
        "start_ms": run.start_ms,
        "end_ms": end_ms,
        "truncated": truncated,
        "run_tag": run.run_tag or "",
        "pm_idx_count": len(run.pm_of_motion),
        "file": run.file,
        "offset": run.offset,
    }


def motion_row(m: OpenMotion, mid: int, pid: int) -> dict:
    """The ``motions`` row of a motion first seen in ``m``, as ``motion_id`` ``mid``."""
    return {
        "motion_id": mid,
        "pm_id": mid,
        "program_id": pid,
        "name": m.name,
        "command": m.command or "",
        "first_seen_ms": m.start_ms,
    }


def pm_idx_row(run: OpenRun, m: OpenMotion, pm_idx: int, mid: int, pid: int) -> dict:
    """The ``pm_idx`` row of the PM_idx ``pm_idx`` of ``run``, first executed by ``m``."""
    return {
        "pm_idx": pm_idx,
        "program_idx": run.program_idx,
        "motion_id": mid,
        "pm_id": mid,
        "program_id": pid,
        "boot_idx": run.boot_idx,
        "first_pmi_idx": m.pmi_idx,
    }


def pmi_row(closed: ClosedMotion, end_ms: int, n_samples: int) -> dict:
    """The ``pmis`` row of a motion execution that has ended at ``end_ms``, with ``n_samples``."""
    m = closed.motion
    return {
        "pmi_idx": m.pmi_idx,
        "motion_idx": m.pmi_idx,
        "pm_idx": m.pm_idx,
        "pm_id": m.pm_id,
        "motion_id": m.motion_id,
        "program_id": m.program_id,
        "program_idx": m.program_idx,
        "boot_idx": m.boot_idx,
        "iteration": m.iteration,
        "start_ms": m.start_ms,
        "end_ms": end_ms,
        "duration_ms": end_ms - m.start_ms,
        "truncated": closed.truncated,
        "n_warn": m.n_warn,
        "n_error": m.n_error,
        "n_samples": n_samples,
        "file": m.file,
        "offset": m.offset,
        "start_pos": m.start_pos or "",
        "target_pos": m.target_pos or "",
    }
