"""Complete records out of a growing XML document, fed in chunks of bytes.

A log file is one XML document whose root element stays open while the controller writes; its
children are the records. :class:`RecordStream` feeds bytes to an incremental expat parser and
hands out only records whose end tag has arrived, each with the byte offsets it spans. Its
``committed`` offset always sits on a record boundary, so reading can resume there: a new stream
given the document's header (XML declaration and root start tag) and that offset continues
exactly where the old one stopped.

Safety: documents with a DTD (``<!DOCTYPE``) are refused, which rules out entity expansion
(billion laughs, quadratic blow-up) and external entities (XXE); expat never fetches anything.
A damaged record (not well-formed, invalid UTF-8, too large, too deeply nested) is skipped: the
stream resumes at the next record start tag, reports what it skipped, and keeps its memory
bounded by ``max_record_bytes``.

Speed: given a :class:`~pmwatch.parse.bulk.BulkReader` (``bulk``), the stream reads runs of records
whose layout it has learned without expat, a window at a time, and hands them out as
:class:`~pmwatch.parse.bulk.Block` items among the records. Bulk reading starts only where expat
stands between two records with nothing fed beyond (after a record it has just finished, expat is
stopped there), and anything the bulk reader does not recognise is read by expat: the records,
skipped regions and committed offsets are exactly those of expat alone.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING
from xml.parsers import expat

from pmwatch.tail.head import root_start, tag_end

if TYPE_CHECKING:
    from pmwatch.parse.bulk import Block, BulkReader

_DEFAULT_MAX_RECORD = 1 << 20
_MAX_DEPTH = 16
MAX_TEXT = 64 * 1024
#: An element with more attributes, or a record with more elements, is damage (a frame has a few
#: joints of a few parameters): its cost stays that of a normal record of its size.
MAX_ATTRIBUTES = 256
MAX_ELEMENTS = 1024
_FEED_STEP = 1 << 20
_BULK_WINDOW = 1 << 19


class HostileDocument(Exception):
    """The document declares a DTD or entities: pmwatch refuses to read it at all."""


class _Pause(Exception):
    """Stop expat after the record it has just finished: bulk reading may go on from there."""


class _Damage(Exception):
    """A record cannot be read; ``reason`` says why."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


@dataclass(slots=True)
class Record:
    """One complete record: tag, attributes, children as (tag, attributes, text), byte span."""

    tag: str
    attrs: dict[str, str]
    children: list[tuple[str, dict[str, str], str]]
    start: int
    end: int


@dataclass(slots=True)
class Skipped:
    """Bytes ``start``–``end`` of the file could not be read as records, and why."""

    start: int
    end: int
    reason: str


def _attrs(pairs: list[str]) -> dict[str, str]:
    return dict(zip(pairs[::2], pairs[1::2]))


def _parses(header: bytes) -> bool:
    """Does ``header`` (a declaration and a root start tag) parse as the start of a document?"""
    try:
        expat.ParserCreate().Parse(header, False)
    except expat.ExpatError:
        return False
    return True


_HANDLERS = ("StartDoctypeDeclHandler", "EntityDeclHandler", "StartElementHandler", "EndElementHandler", "CharacterDataHandler")


@dataclass
class RecordStream:
    """Incremental reader of one XML log file (see the module docstring).

    ``record_tags`` are the tag names records may have (matched without case); they are where
    reading resumes after damage. ``label`` names the file in messages. ``bulk`` reads records
    of learned layouts in bulk (module docstring).
    """

    label: str
    record_tags: tuple[str, ...]
    header: bytes | None = None
    offset: int = 0
    max_record_bytes: int = _DEFAULT_MAX_RECORD
    #: Resume inside damage that was already reported (the offset is not on a record start).
    damaged: bool = False
    bulk: BulkReader | None = None
    committed: int = field(init=False)
    finished: bool = field(init=False, default=False)
    root_tag: str | None = field(init=False, default=None)
    root_attrs: dict[str, str] = field(init=False, default_factory=dict)

    def __post_init__(self) -> None:
        self.committed = self.offset
        self._buf = bytearray()  # file bytes from self._buf_start on, not yet consumed
        self._buf_start = self.offset
        self._skipped: list[Skipped] = []
        self._records: list[Record | Block] = []
        pattern = b"|".join(re.escape(t.encode()) for t in self.record_tags)
        self._resync = re.compile(b"<(?:" + pattern + rb")[\s/>]", re.IGNORECASE)
        self._lower_tags = {t.lower() for t in self.record_tags}
        self._broken = False
        self._report_damage = True
        self._skip_from: int | None = None
        self._new_parser(self.offset)
        if self.damaged:
            self._broken, self._report_damage = True, False
            self._damage_start, self._damage_reason = self.offset - 1, "damaged data"

    # --- parser set-up ------------------------------------------------------------------
    def _new_parser(self, at: int) -> None:
        """A parser for the bytes from file offset ``at`` on (a record boundary once the header
        is known; the start of the file before)."""
        p = expat.ParserCreate()
        p.buffer_text = True
        p.ordered_attributes = True
        p.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
        for handler, method in zip(_HANDLERS, (self._refuse_dtd, self._refuse_entity, self._start, self._end, self._chars)):
            setattr(p, handler, method)
        self._parser = p
        self._level = 0
        self._rec: Record | None = None
        self._child: list | None = None
        self._text_len = 0
        self._fed = at  # file offset up to which the parser has been given bytes
        #: The parser stands between two records with nothing fed beyond: bulk reading may start.
        self._idle = self.header is not None
        if self._idle:
            assert self.header is not None
            self._delta = at - len(self.header)
            p.Parse(self.header, False)
        else:
            self._delta = at

    def close(self) -> None:
        """Let go of the parser: its handlers are this stream's methods, a cycle that would keep
        the parser and its buffers until the next full garbage collection. Nothing may be fed
        after this."""
        for handler in _HANDLERS:
            setattr(self._parser, handler, None)

    def _refuse_dtd(self, *args: object) -> None:
        raise HostileDocument("document declares a DTD (<!DOCTYPE>); refused to avoid entity expansion")

    def _refuse_entity(self, *args: object) -> None:
        raise HostileDocument("document declares entities; refused")

    # --- handlers --------------------------------------------------------------------------
    def _start(self, name: str, attrs: list[str]) -> None:
        level = self._level
        self._level = level + 1
        index = self._parser.CurrentByteIndex + self._delta
        if len(attrs) > 2 * MAX_ATTRIBUTES and level >= 1:
            raise _Damage(f"an element with more than {MAX_ATTRIBUTES} attributes")
        if level == 1:
            self._rec = Record(name, _attrs(attrs), [], index, -1)
            self._text_len = 0
        elif level == 2:
            if name.lower() in self._lower_tags and self._rec is not None and name.lower() == self._rec.tag.lower():
                raise _Damage(f"a <{name}> record starts inside another record")
            if self._rec is not None and len(self._rec.children) >= MAX_ELEMENTS:
                raise _Damage(f"a record with more than {MAX_ELEMENTS} elements")
            self._child = [name, _attrs(attrs), []]
        elif level == 0:
            self.root_tag, self.root_attrs = name, _attrs(attrs)
            if self.header is None:
                end = tag_end(self._buf, index - self._buf_start)
                if end > 0:
                    self.header = bytes(self._buf[:end])
        elif level >= _MAX_DEPTH:
            raise _Damage(f"elements nested deeper than {_MAX_DEPTH} levels")

    def _end(self, name: str) -> None:
        self._level -= 1
        level = self._level
        if level == 2:
            child = self._child
            if child is not None and self._rec is not None:
                self._rec.children.append((child[0], child[1], "".join(child[2])))
            self._child = None
        elif level == 1:
            rec = self._rec
            if rec is None:
                return
            local = self._parser.CurrentByteIndex + self._delta - self._buf_start
            end = -1
            if not rec.children:  # maybe <Record .../>, after which expat points past "/>"
                closes = tag_end(self._buf, rec.start - self._buf_start)
                if closes == local and self._buf[closes - 2 : closes] == b"/>":
                    end = local
            if end < 0:  # expat points at "</Record>"
                end = self._buf.index(b">", local) + 1
            rec.end = end + self._buf_start
            if rec.end - rec.start > self.max_record_bytes:
                raise _Damage(f"record larger than {self.max_record_bytes} bytes")
            previous = self.committed
            self._records.append(rec)
            self.committed = rec.end
            self._rec = None
            if self.bulk is not None:
                self._after_record(rec, previous)
        elif level == 0:
            self.finished = True
            index = self._parser.CurrentByteIndex + self._delta
            self.committed = self._buf.index(b">", index - self._buf_start) + 1 + self._buf_start

    def _chars(self, text: str) -> None:
        if self._child is not None and self._level == 3:
            self._text_len += len(text)
            if self._text_len > MAX_TEXT:
                raise _Damage(f"text longer than {MAX_TEXT} characters")
            self._child[2].append(text)

    def _after_record(self, rec: Record, previous: int) -> None:
        """Show the bulk reader the record expat has just read (with the white space before it);
        stop expat there if the bulk reader wants to try the bytes after it."""
        assert self.bulk is not None
        lo = max(previous, self._buf_start) - self._buf_start
        start, end = rec.start - self._buf_start, rec.end - self._buf_start
        sep = bytes(self._buf[lo:start])
        if self.bulk.after(rec, sep[len(sep.rstrip(b" \t\r\n")) :], bytes(self._buf[start:end])):
            raise _Pause

    # --- feeding -------------------------------------------------------------------------------
    def feed(self, data: bytes) -> tuple[list[Record | Block], list[Skipped]]:
        """Feed the next bytes of the file; return the records (and bulk-read blocks of records)
        completed, in file order, and the bytes skipped.

        Raises :class:`HostileDocument` if the document declares a DTD or entities.
        """
        self._buf += data
        self._advance()
        if self.finished and not self._buf[self.committed - self._buf_start :].strip():
            self.committed = self._buf_start + len(self._buf)  # white space after the document
        self._trim()
        records, skipped = self._records, self._skipped
        self._records, self._skipped = [], []
        return records, skipped

    def _advance(self) -> None:
        """Read the buffered bytes: in bulk where possible, with expat elsewhere, skipping damage."""
        end = self._buf_start + len(self._buf)
        while True:
            if self._broken and not self._resume_after_damage():
                return
            if self._idle and self.bulk is not None:
                self._read_bulk()
            if self._fed >= end:
                return
            if not self._parse(end) and not self._broken:
                return

    def _read_bulk(self) -> None:
        """Read records in bulk from the committed offset, as far as the bulk reader can."""
        assert self.bulk is not None
        found = False
        while True:
            pos = self.committed - self._buf_start
            block = self.bulk.read(self._window(pos, _BULK_WINDOW), self.committed)
            if block is None:
                break
            found = True
            self._records.append(block)
            self.committed = block.end
        self.bulk.tried(found)
        if found:
            self._new_parser(self.committed)

    def _parse(self, end: int) -> bool:
        """Feed the bytes up to file offset ``end`` to the parser in steps; on damage mark the
        stream broken and stop. Returns True if expat was paused after a record (more to read)."""
        while self._fed < end:
            lo = self._fed - self._buf_start
            step = self._window(lo, _FEED_STEP)
            self._idle = False
            try:
                self._parser.Parse(step, False)
            except _Pause:
                self._new_parser(self.committed)
                return True
            except (expat.ExpatError, _Damage) as exc:
                self._damaged(exc)
                return False
            self._fed += len(step)
            # Bounded memory: a record, or a start tag still open between records (expat holds
            # an unfinished tag whole), may not grow past max_record_bytes.
            rec = self._rec
            if self._fed - (rec.start if rec is not None else self.committed) > self.max_record_bytes:
                tag = self._buf.find(b"<", self.committed - self._buf_start) if rec is None else -1
                self._damaged(
                    _Damage(f"record larger than {self.max_record_bytes} bytes"), None if tag < 0 else self._buf_start + tag
                )
                return False
        return False

    def _damaged(self, exc: Exception, start: int | None = None) -> None:
        """Mark the stream broken by ``exc``; the damage starts at ``start`` (default: the record
        being read, else the committed offset)."""
        if isinstance(exc, expat.ExpatError):
            reason = expat.ErrorString(exc.code) if exc.code else str(exc)
            if self.finished and exc.code == expat.errors.codes[expat.errors.XML_ERROR_JUNK_AFTER_DOC_ELEMENT]:
                reason = "data after the end of the document"
                self.finished = False
        else:
            reason = getattr(exc, "reason", str(exc))
        if start is None:
            start = self._rec.start if self._rec is not None else self.committed
        self._damage_start = start
        self._damage_reason = reason
        self._broken = True

    def _resume_after_damage(self) -> bool:
        """Skip to the next record start after the damage and parse on from there.

        Returns False when no record start has arrived yet (the stream stays broken and tries
        again on the next feed).
        """
        end = self._buf_start + len(self._buf)
        if self.header is None:
            self.header = self._mended_header()
            if self.header is None:
                # Damage before the root element was complete, and no root start tag to mend
                self._skip_to(end, resynced=False)
                return False
        search_from = max(self._damage_start + 1, self.committed) - self._buf_start
        match = self._resync.search(self._buf, max(search_from, 0))
        if match is None:
            if end - self.committed > self.max_record_bytes:
                # Too much garbage held: drop it, keeping a tail in which a tag may be starting.
                self._skip_to(end - 64, resynced=False)
            return False
        self._skip_to(self._buf_start + match.start())
        self._broken = False
        self._new_parser(self._buf_start)
        return True

    def _mended_header(self) -> bytes | None:
        """For damage inside the root start tag (a byte that is not UTF-8, a bad attribute), a
        header to parse the records after it with: the tag with each undecodable byte replaced
        by ``?``, or else the bare ``<Root>``. None when the buffer does not hold the whole tag
        from the start of the file."""
        if self._buf_start != 0:
            return None
        start = root_start(self._buf)
        end = tag_end(self._buf, start) if start >= 0 else -1
        if end < 0 or self._damage_start >= end:
            return None
        head = bytearray(self._buf[:end])
        while True:
            try:
                head.decode("utf-8")
                break
            except UnicodeDecodeError as exc:
                head[exc.start : exc.end] = b"?" * (exc.end - exc.start)
        name = re.match(rb"<([A-Za-z_][\w.-]*)", head[start:])
        for candidate in (bytes(head), b"<" + name.group(1) + b">" if name else None):
            if candidate is not None and _parses(candidate):
                return candidate
        return None

    def _skip_to(self, offset: int, resynced: bool = True) -> None:
        """Move past damaged bytes up to ``offset``; report the whole gap once reading resumes."""
        if offset > self.committed:
            if self._skip_from is None:
                self._skip_from = max(self.committed, self._damage_start)
            self.committed = offset
        if resynced and self._skip_from is not None:
            if self._report_damage and offset > self._skip_from:
                self._skipped.append(Skipped(self._skip_from, offset, self._damage_reason))
            self._skip_from = None
            self._report_damage = True
        cut = offset - self._buf_start
        if cut > 0:
            del self._buf[:cut]
            self._buf_start = offset

    def _window(self, at: int, size: int) -> bytes:
        """Up to ``size`` buffered bytes from index ``at``, copied once (``bytes(buf[a:b])`` copies
        twice: reading a 100 MB frame log took 0.746 s with it, 0.738 s so, medians of 5)."""
        with memoryview(self._buf) as view:
            return bytes(view[at : at + size])

    def _trim(self) -> None:
        """Forget bytes before the committed offset (the parser has consumed them)."""
        if self._broken:
            return
        cut = self.committed - self._buf_start
        if self._rec is not None:
            cut = min(cut, self._rec.start - self._buf_start)
        if cut > 0:
            del self._buf[:cut]
            self._buf_start += cut

    @property
    def broken(self) -> bool:
        """True while the stream is skipping damaged data, waiting for the next record start."""
        return self._broken

    @property
    def received(self) -> int:
        """The file offset just past the bytes fed so far."""
        return self._buf_start + len(self._buf)

    @property
    def pending_bytes(self) -> int:
        """Bytes received but not yet part of a complete record (a half-written record)."""
        return self.received - self.committed
