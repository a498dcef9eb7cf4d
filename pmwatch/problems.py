"""Problems found in the input: counted by kind, and reported with file and position."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

#: What each problem kind means, for messages and documentation.
KINDS = {
    "skipped_record": "a record that is not well-formed XML (or too large) was skipped",
    "refused_file": "a file was refused (DTD or entity declarations, unsupported encoding)",
    "unreadable_file": "a file could not be read (permissions, vanished) or is no XML log (UTF-16, binary, not XML)",
    "bad_time": "a record without a readable time, or one outside 1970-2200, was skipped; or one stamped far ahead was taken at the next record's time",
    "bad_level": "a record with an unknown Level was skipped",
    "bad_identifier": "a record without a usable Identifier was skipped",
    "bad_number": "a sensing value that is not a number was left out (a gap)",
    "unrecognized_message": "a #BOOT/#PROGRAM/#MOTION message matched no rule of the style and was skipped",
    "device_mismatch": "a sensing value for another device than its file's was skipped",
    "orphan_end": "an END for a motion (or OFF for a program or boot) that was not open",
    "unmatched_info": "an INFO record that belongs to no open section",
    "truncated_boot": "a boot that ended without Boot:OFF (power loss) was closed at its last operation record",
    "truncated_program": "a program run that ended without OFF was closed at its last operation record",
    "truncated_motion": "a motion interrupted (power loss, no END) was closed at its last sample and not judged",
    "implicit_boot": "records arrived before any Boot:ON; a boot was opened for them",
    "motion_outside_program": "a motion started while no program was running and was not indexed",
    "non_monotonic_time": "a section boundary went back in time and was moved to the previous boundary",
    "late_sample": "a sensing value arrived later than the reorder window allows and was dropped",
    "duplicate_file": "a copy of a file already read was ignored",
    "too_many_channels": "a sensing value of a channel past the device's 1,024 was dropped",
    "sensing_after_operation": "a device's first sensing log came after executions were indexed without samples",
    "detector_error": "a detector raised (or returned no verdicts): it gave no verdict for that group, or was left out of the run; the others went on",
}


@dataclass(slots=True)
class Problem:
    """One problem: its kind, the file and byte offset where it was found, and what was wrong."""

    kind: str
    file: str
    offset: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.offset}: {self.message}"


@dataclass
class ProblemLog:
    """Counts of every problem kind, plus the first few messages of each (bounded memory)."""

    keep_per_kind: int = 20
    counts: Counter = field(default_factory=Counter)
    messages: list[Problem] = field(default_factory=list)
    _new: list[Problem] = field(default_factory=list)
    _kept: Counter = field(default_factory=Counter)

    def add(self, problem: Problem, count: int = 1) -> None:
        self.counts[problem.kind] += count
        if self._kept[problem.kind] < self.keep_per_kind:
            self._kept[problem.kind] += 1
            self.messages.append(problem)
            self._new.append(problem)

    @property
    def has_new(self) -> bool:
        """Were problems added since the last :meth:`take_new`?"""
        return bool(self._new)

    def take_new(self) -> list[Problem]:
        """Messages added since the last call (for the store and for live display)."""
        new, self._new = self._new, []
        return new


def skipped_record(file: str, start: int, end: int, reason: str) -> Problem:
    """The problem of bytes ``start``–``end`` of ``file`` skipped as damaged, and why."""
    return Problem("skipped_record", file, start, f"{reason}; skipped {end - start} bytes to the next record")
