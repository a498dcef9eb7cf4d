"""Message rules: which section action a #BOOT/#PROGRAM/#MOTION message is, as configured data.

A *style* is a table of rules, one per action, each an identifier and a regular expression with
named groups (``name``, ``version``, ``command``, ``run``, ``start_pos``, ``target_pos``). The two
styles controllers are known to write (A and B) come with pmwatch's defaults; a third is a
configuration change, never a code change.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

ACTIONS = (
    "boot_on",
    "boot_off",
    "program_on",
    "program_info",
    "program_off",
    "motion_start",
    "motion_info",
    "motion_end",
)
GROUPS = ("name", "version", "command", "run", "start_pos", "target_pos")
_BLANKS = re.compile(r"\s+")
#: Longer messages are never section messages (real ones are a line or a few).
MAX_MESSAGE = 4096


@dataclass(frozen=True, slots=True)
class Action:
    """A classified section message: the action and the fields its rule captured."""

    kind: str
    name: str | None = None
    version: str | None = None
    command: str | None = None
    run: str | None = None
    start_pos: str | None = None
    target_pos: str | None = None


@dataclass(frozen=True)
class Rule:
    action: str
    identifier: str
    pattern: re.Pattern[str]


class MessageRules:
    """All configured styles, compiled; classifies messages and recognises a device's style."""

    def __init__(self, styles: dict[str, dict[str, Any]]) -> None:
        self.styles: dict[str, list[Rule]] = {}
        for style, table in styles.items():
            rules = []
            for action, rule in table.items():
                if action not in ACTIONS:
                    raise ValueError(f"styles.{style}.{action}: unknown action (expected one of {', '.join(ACTIONS)})")
                identifier = rule.get("identifier", "").upper()
                rules.append(Rule(action, identifier, re.compile(rule["pattern"], re.IGNORECASE | re.DOTALL)))
            self.styles[style] = rules

    def classify(self, style: str, identifier: str, message: str) -> Action | None:
        """The action ``message`` (logged under ``identifier``) is in ``style``, or None.

        Runs of white space (line breaks included) are matched as one space and the ends are
        stripped: patterns see the same text however the controller wrapped it, and a pattern
        with several ``\\s*`` in a row cannot backtrack through a long run of blanks (a log
        line of a few thousand spaces took minutes). A message longer than ``MAX_MESSAGE``
        characters is no section message (None): that bounds what any pattern can cost."""
        message = _BLANKS.sub(" ", message).strip()
        if len(message) > MAX_MESSAGE:
            return None
        for rule in self.styles[style]:
            if rule.identifier != identifier:
                continue
            m = rule.pattern.search(message)
            if m is None:
                continue
            groups = {g: (v.strip() if isinstance(v, str) else None) for g, v in m.groupdict().items() if g in GROUPS}
            command = groups.get("command")
            if command:
                command = groups["command"] = re.sub(r"\s+", "", command)
                if not groups.get("name"):
                    groups["name"] = command.split("(", 1)[0]
            return Action(rule.action, **groups)
        return None

    def detect(self, identifier: str, message: str) -> str | None:
        """The first style (in configuration order) with a rule that recognises this message."""
        for style in self.styles:
            if self.classify(style, identifier, message) is not None:
                return style
        return None
