"""Checksums of the store's own files, and the quarantine that damaged files are moved to.

Segments and held samples are checked against the size and CRC-32 their checkpoint lists. The
files that no checkpoint lists carry their CRC-32 themselves, over every byte of the file but the
eight hex digits that hold it: a checkpoint and the store's marker (JSON) as their last member,
``"checksum": "crc32:…"``; ``reported.arrow`` in its Arrow footer's metadata (``pmwatch.crc32``).
A file written by an earlier pmwatch, without one, is read unchecked.

A file that fails its check is never deleted: it is moved to ``STORE/quarantine/`` under its
path in the store (docs/reliability.md).
"""

from __future__ import annotations

import json
import os
import re
import zlib
from pathlib import Path
from typing import Any

import pyarrow as pa

from pmwatch.store.segments import Damaged, fsync_dir, seal_bytes

QUARANTINE = "quarantine"
_TAG = b"crc32:"
_PLACEHOLDER = _TAG + b"00000000"
_JSON_TRAILER = re.compile(rb'"crc32:([0-9a-f]{8})"\s*\}\s*\Z')  # (its key is checked with the rest)
FOOTER_KEY = "pmwatch.crc32"


def _crc_without_digits(data: bytes, at: int) -> int:
    """The CRC-32 of ``data`` without the eight digits at ``at``."""
    return zlib.crc32(data[at + 8 :], zlib.crc32(data[:at]))


def signed_json(doc: dict[str, Any], indent: int | None = None) -> bytes:
    """``doc`` as JSON, its checksum its last member (``doc`` must have at least one member)."""
    body = {k: v for k, v in doc.items() if k != "checksum"}
    text = json.dumps(body, indent=indent, separators=None if indent is not None else (",", ":")).encode()
    member = b'"checksum": "' + _PLACEHOLDER + b'"' if indent is not None else b'"checksum":"' + _PLACEHOLDER + b'"'
    head = text[:-1].rstrip()
    data = head + (b",\n" + b" " * indent if indent is not None else b",") + member + text[len(head) : -1] + b"}"
    at = data.rfind(_PLACEHOLDER) + len(_TAG)
    return data[:at] + f"{_crc_without_digits(data, at):08x}".encode() + data[at + 8 :]


def parse_signed_json(data: bytes) -> dict[str, Any]:
    """The document :func:`signed_json` wrote; :class:`Damaged` if its bytes changed since."""
    match = _JSON_TRAILER.search(data)
    if match is not None and _crc_without_digits(data, match.start(1)) != int(match[1], 16):
        raise Damaged("its checksum does not match its content")
    try:
        doc = json.loads(data)
    except ValueError as exc:
        raise Damaged(f"not JSON ({exc})") from None
    if not isinstance(doc, dict):
        raise Damaged("not a JSON object")
    if match is None and "checksum" in doc:
        raise Damaged("its checksum is unreadable")
    doc.pop("checksum", None)
    return doc


def is_signed(data: bytes) -> bool:
    """Do these JSON bytes end in a checksum (else an earlier pmwatch wrote them)?"""
    return _JSON_TRAILER.search(data) is not None


def read_signed_json(path: Path) -> dict[str, Any]:
    """:func:`parse_signed_json` of a file (OSError if it cannot be read)."""
    return parse_signed_json(path.read_bytes())


def checked_table_bytes(table: pa.Table, options: pa.ipc.IpcWriteOptions) -> pa.Buffer:
    """``table`` as an Arrow IPC file whose footer holds its CRC-32 (:data:`FOOTER_KEY`)."""
    sink = pa.BufferOutputStream()
    with pa.ipc.new_file(sink, table.schema, options=options, metadata={FOOTER_KEY: _PLACEHOLDER.decode()}) as writer:
        writer.write_table(table)
    data = sink.getvalue().to_pybytes()
    at = data.rfind(_PLACEHOLDER) + len(_TAG)
    return pa.py_buffer(data[:at] + f"{_crc_without_digits(data, at):08x}".encode() + data[at + 8 :])


def read_checked_table(path: Path) -> pa.Table:
    """The table of a file :func:`checked_table_bytes` wrote, checked before it is parsed;
    :class:`Damaged` if its bytes changed (OSError if it cannot be read). A file without a
    checksum in its footer (an earlier pmwatch's) is read unchecked."""
    data = path.read_bytes()
    at = data.rfind(_TAG) + len(_TAG)
    digits = data[at : at + 8]
    verified = (
        at >= len(_TAG) and re.fullmatch(rb"[0-9a-f]{8}", digits) is not None and _crc_without_digits(data, at) == int(digits, 16)
    )
    footer = len(data) - 10 - int.from_bytes(data[-10:-6], "little", signed=True)  # where the footer starts
    try:
        reader = pa.ipc.open_file(pa.py_buffer(data))
        claimed = (at >= len(_TAG) and at - len(_TAG) >= footer) or any(
            k == FOOTER_KEY.encode() or v.startswith(_TAG) for k, v in (reader.metadata or {}).items()
        )
        if not verified and claimed:
            raise Damaged("its checksum does not match its content")
        return reader.read_all()
    except (pa.ArrowException, OSError, MemoryError) as exc:  # (Arrow's IPC errors include OSError; the bytes are in memory)
        raise Damaged(f"unreadable ({exc})") from None


def quarantine(root: Path, file: Path) -> Path:
    """Move ``file`` (inside the store at ``root``) to ``root/quarantine/`` under its path in the
    store (``.2``, ``.3``, … appended if that name is taken); return where it went."""
    rel = file.relative_to(root)
    target = root / QUARANTINE / rel
    n = 1
    while target.exists():
        n += 1
        target = root / QUARANTINE / rel.with_name(f"{rel.name}.{n}")
    target.parent.mkdir(parents=True, exist_ok=True)
    os.replace(file, target)
    fsync_dir(file.parent)
    fsync_dir(target.parent)
    return target


def quarantined(root: Path, rel: str) -> Path | None:
    """Where the quarantine holds the store file ``rel`` (its latest copy), if it does."""
    target = root / QUARANTINE / rel
    if not target.exists():
        return None
    n = 2
    while target.with_name(f"{target.name}.{n}").exists():
        n += 1
    return target if n == 2 else target.with_name(f"{target.name}.{n - 1}")


def seal_signed_json(path: Path, doc: dict[str, Any], indent: int | None = None) -> dict:
    """Write ``doc`` as :func:`signed_json` at ``path``, sealed; return its manifest entry."""
    return seal_bytes(path, signed_json(doc, indent))
