"""A command's output on stdout, delivered or failed: never a traceback, never a silent success.

Every command prints through :func:`write` or :func:`write_parts`. They flush, and turn a write
error (a full disk, a closed stdout) or a broken pipe (the reader gone) into :class:`StdoutError`,
which the command line reports in one line with exit status 3 (docs/operations.md). Python
ignores SIGPIPE, so a broken pipe is an error here like any other. ``--once`` remembers its
anomalies as reported only after its report was flushed, so an undelivered report is delivered
by the next run.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterable, Iterator


class StdoutError(Exception):
    """stdout did not take the output; the message says why."""


@contextlib.contextmanager
def _guard() -> Iterator[None]:
    """Turn a failure of stdout inside the block into :class:`StdoutError`."""
    try:
        yield
    except BrokenPipeError:
        raise StdoutError("the reader closed the pipe") from None
    except UnicodeEncodeError as exc:
        raise StdoutError(
            f"its encoding, {exc.encoding}, has no {exc.object[exc.start : exc.end]!r} (PYTHONIOENCODING=utf-8 gives it one)"
        ) from None
    except ValueError:  # the stream object was closed
        raise StdoutError("stdout is closed") from None
    except OSError as exc:
        raise StdoutError(exc.strerror or str(exc)) from None


def _stdout():
    if sys.stdout is None:  # the process was started with file descriptor 1 closed
        raise StdoutError("stdout is closed")
    return sys.stdout


def write(text: str, end: str = "\n") -> None:
    """Print ``text`` and ``end`` on stdout, flushed."""
    out = _stdout()
    with _guard():
        out.write(text + end)
        out.flush()


def write_parts(parts: Iterable[bytes | memoryview]) -> None:
    """Print UTF-8 ``parts`` and a newline on stdout, flushed: to its binary buffer as they come
    (a large report is neither joined nor decoded), or as text when stdout has no buffer."""
    out = _stdout()
    buffer = getattr(out, "buffer", None)
    if buffer is None:  # a text stream only (pmwatch called from Python with stdout redirected)
        write(b"".join(parts).decode())
        return
    with _guard():
        out.flush()  # what was printed before goes first
    for part in parts:  # made outside the guard: an error in making them is not stdout's
        with _guard():
            buffer.write(part)
    with _guard():
        buffer.write(b"\n")
        buffer.flush()


def flush() -> None:
    """Flush stdout (nothing to do if it is closed)."""
    if sys.stdout is not None:
        with _guard():
            sys.stdout.flush()


def discard() -> None:
    """Point stdout's file descriptor at /dev/null after it failed: what is still buffered for it
    goes nowhere at exit instead of failing again ("Exception ignored … BrokenPipeError")."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # closed, or not a file (tests capture it)
        return
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, fd)
    os.close(null)


def hold_closed_stdout() -> None:
    """When the process started with file descriptor 1 closed, put /dev/null there, so that no
    file pmwatch opens later gets that number and with it a child process's output. stdout stays
    closed for :func:`write`."""
    if sys.stdout is not None:
        return
    try:
        os.fstat(1)
        return  # open, though Python found it closed at start
    except OSError:
        pass
    null = os.open(os.devnull, os.O_WRONLY)
    if null != 1:
        os.dup2(null, 1)
        os.close(null)
