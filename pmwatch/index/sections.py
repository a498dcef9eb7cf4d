"""The sections the indexer keeps open (a boot, a program run, a motion execution), a motion
execution that has ended and waits for its samples, and the rows produced for the store's tables."""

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
