"""Errors that reach the user as one clear line instead of a traceback."""

from __future__ import annotations


class PmwatchError(Exception):
    """A problem the user can fix (bad argument, unreadable directory, broken store).

    The command line prints ``pmwatch: <message>`` and exits with status 3.
    """


class StoreDamaged(PmwatchError):
    """A store file failed its check when it was read, and has been moved to the quarantine.

    Run again, pmwatch recovers without it: it falls back to an older checkpoint or rebuilds the
    device's store from the logs. The command line runs the command again (once per such file)."""
