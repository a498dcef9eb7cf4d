"""The head of a log file: root start tag, device, first record, and the file's fingerprint.

A file is recognised across renames and copies by the hash of its bytes up to the end of its
first record (the *fingerprint*), together with its inode. This module reads heads as bytes; it
does not parse XML (that happens downstream, with all of its safety checks).
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass

from pmwatch.tail.discover import OPERATION

MAX_HEAD = 1 << 20
#: the predefined entities, ``&amp;`` last (xml.sax.saxutils.unescape, whose import costs 30 ms)
_ENTITIES = (("&lt;", "<"), ("&gt;", ">"), ("&quot;", '"'), ("&apos;", "'"), ("&amp;", "&"))
_RECORD_END = {
    OPERATION: re.compile(rb"</\s*dataframe\s*>", re.IGNORECASE),
    "sensing": re.compile(rb"</\s*(?:frame|dataframe)\s*>|<frame\b[^>]*/>", re.IGNORECASE),
}
_DEVICE = re.compile(rb"""\bdevice\s*=\s*(?:"([^"]*)"|'([^']*)')""", re.IGNORECASE)
_TICK_UNIT = re.compile(rb"""\btickUnit\s*=\s*(?:"([^"]*)"|'([^']*)')""", re.IGNORECASE)
_STAMP = {
    OPERATION: re.compile(rb"<\s*datetime\s*>\s*([^<]*?)\s*<", re.IGNORECASE),
    "sensing": re.compile(rb"""\btick\s*=\s*["'](\d+)["']|<\s*tickcount\s*>\s*(\d+)""", re.IGNORECASE),
}


@dataclass(frozen=True, slots=True)
class Head:
    """What the first bytes of a log file say about it."""

    header: bytes  # XML declaration and root start tag
    device: str | None  # the root element's device attribute
    tick_unit: str | None  # the root element's tickUnit attribute
    fingerprint: str  # sha256 of the bytes up to the end of the first record
    first_end: int
    first_stamp: str  # the first record's DateTime or tick, for ordering files in time


def tag_end(data: bytes | bytearray, i: int) -> int:
    """Index just past the ``>`` that ends the tag starting at ``data[i]`` (quotes respected); -1
    while it is not complete."""
    quote = 0
    for j in range(i, len(data)):
        c = data[j]
        if quote:
            if c == quote:
                quote = 0
        elif c in (0x22, 0x27):
            quote = c
        elif c == 0x3E:
            return j + 1
    return -1


def root_start(data: bytes | bytearray) -> int:
    """Index of the root element's ``<``, skipping declaration, comments and whitespace."""
    i = 0
    n = len(data)
    if data.startswith(b"\xef\xbb\xbf"):
        i = 3
    while i < n:
        j = data.find(b"<", i)
        if j < 0 or j + 1 >= n:
            return -1
        nxt = data[j + 1 : j + 2]
        if nxt == b"?":
            end = data.find(b"?>", j)
            if end < 0:
                return -1
            i = end + 2
        elif data.startswith(b"<!--", j):
            end = data.find(b"-->", j)
            if end < 0:
                return -1
            i = end + 3
        elif nxt == b"!":
            return j  # a DOCTYPE: the parser refuses the file, with its reason
        else:
            return j
    return -1


_WIDE_BOMS = ((b"\x00\x00\xfe\xff", "UTF-32"), (b"\xff\xfe\x00\x00", "UTF-32"), (b"\xfe\xff", "UTF-16"), (b"\xff\xfe", "UTF-16"))


def not_a_log(data: bytes) -> str | None:
    """Why a file starting with ``data`` can never be an XML log pmwatch reads (UTF-16 or UTF-32
    text, binary data, something that is not XML), or None when it may still become one (empty,
    or its first record not complete yet)."""
    for bom, name in _WIDE_BOMS:
        if data.startswith(bom):
            return f"{name} text (byte-order mark {bom.hex(' ')}); pmwatch reads UTF-8 logs"
    nul = data.find(b"\x00", 0, 4096)
    if nul >= 0:
        return f"binary data (a NUL byte at offset {nul}), not an XML log"
    first = data[3:] if data.startswith(b"\xef\xbb\xbf") else data
    text = first.lstrip(b" \t\r\n")
    if text and not text.startswith(b"<"):
        return f"not XML: it starts with {text[:16].decode('utf-8', 'replace')!r}"
    return None


def read_head(data: bytes, kind: str) -> Head | None:
    """The head of a file starting with ``data``, or None until its first record is complete."""
    start = root_start(data)
    if start < 0:
        return None
    if data[start + 1 : start + 2] == b"!":
        # A DOCTYPE: the file is handed to the parser, which refuses it and says why.
        end = min(len(data), start + 256)
        return Head(b"", None, None, hashlib.sha256(data[:end]).hexdigest(), end, "")
    end = tag_end(data, start)
    if end < 0:
        return None
    header = data[:end]
    match = _RECORD_END[kind].search(data, end)
    if match is None:
        return None
    first_end = match.end()
    device = _DEVICE.search(header)
    unit = _TICK_UNIT.search(header)
    stamp = _STAMP[kind].search(data, end, first_end)
    stamp_text = ""
    if stamp is not None:
        stamp_text = next(g for g in stamp.groups() if g is not None).decode("latin-1")
    return Head(
        header,
        _unescape((device.group(1) or device.group(2) or b"").decode("utf-8", "replace")) if device else None,
        (unit.group(1) or unit.group(2) or b"").decode("latin-1") if unit else None,
        hashlib.sha256(data[:first_end]).hexdigest(),
        first_end,
        stamp_text,
    )


def _unescape(text: str) -> str:
    """An attribute's text with the predefined entities replaced."""
    for entity, char in _ENTITIES:
        text = text.replace(entity, char)
    return text
