"""Bulk reading of records whose layout is already known: whole windows of bytes, no per-value Python.

A sensing log repeats a handful of record layouts millions of times: the same tags, the same
attributes, the same white space, only the numbers change. :class:`BulkReader` learns such a
*template* from a record that expat has already parsed (its bytes with every number removed, the
*skeleton*, and what each number means) and then reads the following records with a few
byte-level passes over a window (``bytes.translate``, numpy) and one Arrow string-to-number cast:

1. delete every numeric character (``-.0-9``): the rest of each record must be the skeleton of a
   known template, byte for byte, separator white space included (a run of records of one
   template is compared with that skeleton repeated, in one comparison);
2. find the runs of numeric characters: each must start exactly where the template has a number
   (its place in the skeleton plus the lengths of the numbers before it) and hold 1 to
   ``MAX_TOKEN`` characters, and no other run may come before the record's end;
3. convert the numbers with Arrow (correctly rounded, as Python's ``float``); integer slots must
   be written as plain integers, fixed slots must repeat the template's bytes.

Where pmwatch was built with its C scanner (``pmwatch/parse/_scan.c``), one pass of it does the
byte work of steps 1 to 3 (the skeleton, the runs and their values, as ``float`` reads them); the
numpy and Arrow passes are the same without a compiler, and the tests hold the two to the same
results.

A record that fails any check ends the bulk run; it and whatever follows is read by expat, so an
irregular record (a gap, an entity, a comment, damage) is read exactly as before. The layout of a
record (which number is the tick, a joint, a value) comes from the decoder, which is the only judge
of what a parsed record means; records the decoder would complain about never become templates.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from pmwatch.parse.xmlstream import MAX_TEXT, Record

try:
    from pmwatch.parse import _scan
except ImportError:  # built without a C compiler: the numpy and Arrow passes
    _scan = None  # type: ignore[assignment]  # the stub declares the module; None where it was not built

NUMERIC = b"-.0123456789"
_NOT_NUMERIC = bytes(c for c in range(256) if c not in NUMERIC)
_NUMERIC_FLAGS = bytes(1 if c in NUMERIC else 0 for c in range(256))
_RUNS = re.compile(rb"[-.0-9]+")
_WHITE = b" \t\r\n"
#: Longest number read in bulk (longer ones go to expat).
MAX_TOKEN = 40
#: 10, 100, ... 10**15: integers read in bulk are below the last (exact in a float64).
_POWERS = 10.0 ** np.arange(1, 16)
MAX_TEMPLATES = 64
_MAX_GAP = 256  # at most this many records between two attempts (to learn, to read in bulk)
_MAX_SKELETON = 8192
_LONG_RUN = 16  # records of one template in a row worth comparing as one


class Kind(IntEnum):
    """What a number slot may hold."""

    ANY = 0  # any number (the decoder ignores it)
    INT = 1  # an integer: a tick
    FLOAT = 2  # a value
    FIXED = 3  # exactly the template's bytes (a device id)
    JOINT = 4  # an integer from -128 to 127: a joint id


@dataclass(frozen=True, slots=True)
class Layout:
    """The decoder's reading of one parsed record: its numbers in document order and their meaning.

    ``tokens`` are the texts the decoder read (each must be one whole piece of numeric characters
    in the record's bytes); ``kinds`` say what each may hold; ``tick`` is the index of the tick;
    ``samples`` are, per sample, (value token, joint token or -1, fixed joint, parameter)."""

    tokens: tuple[str, ...]
    kinds: tuple[Kind, ...]
    tick: int
    samples: tuple[tuple[int, int, int, str], ...]


@dataclass(slots=True)
class Template:
    """A known record layout: its skeleton (separator included, end tag excluded) and numbers."""

    key: bytes
    layout: Layout
    size: int  # bytes of the skeleton, end tag included
    sep: int  # bytes of the separator
    place: np.ndarray  # per number: its place in the skeleton
    kinds: np.ndarray  # per number: Kind
    fixed: tuple[tuple[int, bytes], ...]  # (number, bytes) of the FIXED slots


@dataclass(slots=True)
class Block:
    """Consecutive records read in bulk: per record its template and the index of its first number."""

    templates: list[Template]
    tid: np.ndarray
    first: np.ndarray
    numbers: np.ndarray  # every number of every record, in document order
    start: int  # file offset of the first record
    last_start: int  # file offset of the last record
    end: int  # file offset just past the last record

    def __len__(self) -> int:
        return len(self.tid)


class BulkReader:
    """Templates of one file and the bulk reading of records that match them (module docstring)."""

    def __init__(self, layout_of: Callable[[Record], Layout | None], max_record: int, max_tick: int) -> None:
        """``max_tick``: the largest tick read in bulk (a larger one is a time the decoder
        refuses: its record goes to expat and the decoder, which say so)."""
        self.layout_of = layout_of
        self.max_record = max_record
        self.max_tick = max_tick
        self.templates: list[Template] = []
        self._index: dict[bytes, int] = {}
        self._repeat: tuple[int, bytes] = (-1, b"")  # the template of the last run of records: skeleton and end tag, repeated
        self.marker = b""  # the end tag of every template's record
        # per template, as arrays: skeleton size, separator size, numbers, and where its numbers
        # start in the concatenations _place and _kinds
        self._size = self._sep = self._numbers = self._first = np.zeros(0, np.int64)
        self._place, self._kinds = np.zeros(0, np.int64), np.zeros(0, np.int8)
        # attempts back off while they fail: learning every _learn_gap-th record, reading in bulk
        # after every _read_gap-th record that expat reads
        self._learn_gap = self._read_gap = 1
        self._since_learn = self._since_read = 0
        self._learned = False

    # --- when to try -----------------------------------------------------------------------------
    def after(self, rec: Record, sep: bytes, raw: bytes) -> bool:
        """Called for each record expat reads (``raw``, after the white space ``sep``): learn its
        layout now and then; True if reading in bulk should be tried right after it."""
        self._since_learn += 1
        learned = False
        if self._since_learn >= self._learn_gap:
            self._since_learn = 0
            learned = self.learn(rec, sep, raw)
            self._learn_gap = 1 if learned else min(2 * self._learn_gap, _MAX_GAP)
        self._since_read += 1
        if learned or (self.templates and self._since_read >= self._read_gap):
            self._since_read, self._learned = 0, learned
            return True
        return False

    def tried(self, found: bool) -> None:
        """Reading in bulk was tried; ``found``: it read something."""
        if found:
            self._read_gap = 1
        elif not self._learned:  # a template just learned may simply not be the next one's
            self._read_gap = min(2 * self._read_gap, _MAX_GAP)
        self._learned = False

    # --- learning ------------------------------------------------------------------------------
    def learn(self, rec: Record, sep: bytes, raw: bytes) -> bool:
        """Make a template of a record expat has parsed (``raw``: its bytes, ``sep``: the white
        space before it). Returns True if a new template was made."""
        marker = b"</" + rec.tag.encode() + b">"
        if len(self.templates) >= MAX_TEMPLATES or not raw.endswith(marker) or (self.marker and marker != self.marker):
            return False
        if sep.strip(_WHITE) or len(raw) > _MAX_SKELETON:
            return False
        key = sep + raw.translate(None, NUMERIC)[: -len(marker)]
        if key in self._index or marker in key:  # (a record holding the end tag is never read in bulk)
            return False
        layout = self.layout_of(rec)
        if layout is None:
            return False
        runs = list(_RUNS.finditer(sep + raw))
        if [m.group().decode() for m in runs] != list(layout.tokens) or any(len(m.group()) > MAX_TOKEN for m in runs):
            return False  # a number the decoder does not see, or sees differently (not a whole value)
        if len(key) + len(runs) * MAX_TOKEN > MAX_TEXT:
            return False
        place, deleted = [], 0
        for m in runs:
            place.append(m.start() - deleted)
            deleted += len(m.group())
        self.marker = marker
        self._index[key] = len(self.templates)
        self.templates.append(
            Template(
                key,
                layout,
                len(key) + len(marker),
                len(sep),
                np.array(place, np.int64),
                np.array(layout.kinds, np.int8),
                tuple((i, runs[i].group()) for i, k in enumerate(layout.kinds) if k == Kind.FIXED),
            )
        )
        ts = self.templates
        self._size = np.array([t.size for t in ts], np.int64)
        self._sep = np.array([t.sep for t in ts], np.int64)
        self._numbers = np.array([len(t.kinds) for t in ts], np.int64)
        self._first = np.cumsum(self._numbers) - self._numbers
        self._place = np.concatenate([t.place for t in ts])
        self._kinds = np.concatenate([t.kinds for t in ts])
        return True

    # --- reading ---------------------------------------------------------------------------------
    def known(self, data: bytes) -> bool:
        """Does ``data`` (at a record boundary) start with a complete record of a known template?"""
        end = data.find(self.marker) if self.templates else -1
        return end >= 0 and data[:end].translate(None, NUMERIC) in self._index

    def read(self, data: bytes, base: int) -> Block | None:
        """Read the records at the start of ``data`` (a record boundary at file offset ``base``)
        that match templates; None if the first one does not."""
        if not self.known(data):
            return None
        runs = runs_of(data)
        # 1. the skeletons (the bytes after the last end tag are an incomplete record: not read)
        tid = self._templates_of(runs.skeleton)
        n = len(tid)
        # 2. the runs of numeric characters, where the numbers must be
        size, count = self._size[tid], self._numbers[tid]
        skel_end, t_end = np.cumsum(size), np.cumsum(count)
        t_start, total = t_end - count, int(t_end[-1])
        missing = max(0, total + 1 - len(runs.start))  # runs that are not there: never where a number must be
        run_start = np.concatenate([runs.start, np.full(missing, len(data) + 1)])
        lens = np.concatenate([runs.length, np.zeros(missing, np.int64)])[:total]
        cum = np.zeros(total + 1, np.int64)
        np.cumsum(lens, out=cum[1:])
        place = self._per_number(self._place, tid, count, t_end) + np.repeat(skel_end - size, count)
        n = _first_bad((run_start[:total] == place + cum[:-1]) & (lens >= 1) & (lens <= MAX_TOKEN), t_end, n)
        end = skel_end + cum[t_end]  # raw offsets, as far as the records are what they seem
        start = skel_end - size + cum[t_start] + self._sep[tid]
        n = _first_bad((run_start[t_end] >= end) & (end - start <= self.max_record), None, n)
        if n == 0:
            return None
        # 3. the numbers themselves
        stop = int(t_end[n - 1])
        if runs.value is not None and runs.bad is not None:  # the C scanner's: both or neither
            numbers, bad, text, at = runs.value[:stop], runs.bad[:stop].copy(), data, run_start
        else:
            offsets = cum[: stop + 1].astype(np.int32)
            text = data.translate(None, _NOT_NUMERIC)[: offsets[-1]]  # the records' numbers come first
            numbers, bad = _numbers(text, offsets)
            at = offsets
        kinds = self._per_number(self._kinds, tid[:n], count[:n], t_end[:n])
        ints = np.flatnonzero((kinds == Kind.INT) | (kinds == Kind.JOINT))
        value = numbers[ints]
        size = np.abs(value)
        digits = np.searchsorted(_POWERS, size, side="right") + 1 + np.signbit(value)
        joint, tick = kinds[ints] == Kind.JOINT, kinds[ints] == Kind.INT
        bad[ints] |= (
            (size != np.floor(size))
            | (size >= _POWERS[-1])
            | (lens[ints] != digits)
            | (joint & ((value < -128) | (value > 127)))
            | (tick & ((value < 0) | (value > self.max_tick)))
        )
        for t in present(tid[:n]):
            self._check_fixed(t, t_start[:n][tid[:n] == t], text, at, lens, bad)
        n = _first_bad(~bad, t_end, n)
        if n == 0:
            return None
        return Block(
            self.templates, tid[:n], t_start[:n], numbers, base + int(start[0]), base + int(start[n - 1]), base + int(end[n - 1])
        )

    def _templates_of(self, skeleton: bytes) -> np.ndarray:
        """The template of each complete record of ``skeleton`` (the window's bytes without their
        numbers) up to the first that has none. A file mostly repeats one layout: runs of
        records of one template are found by comparing with that template repeated, and only
        where layouts alternate is each record looked up."""
        marker, pos, parts, short = self.marker, 0, [], 0
        while True:
            end = skeleton.find(marker, pos)
            t = self._index.get(skeleton[pos:end]) if end >= 0 else None
            if t is None:
                break
            whole = self.templates[t].key + marker
            count = 1 + self._repeats(t, whole, skeleton, pos + len(whole))
            parts.append(np.full(count, t, np.int64))
            pos += count * len(whole)
            short += count < _LONG_RUN
            if short > 2 and 2 * short > len(parts) + 1:  # mostly alternating layouts: look up each of the rest
                tids = list(map(self._index.get, skeleton[pos:].split(marker)[:-1]))
                parts.append(np.array(tids[: tids.index(None) if None in tids else len(tids)], np.int64))
                break
        return np.concatenate(parts) if parts else np.zeros(0, np.int64)

    def _repeats(self, t: int, whole: bytes, skeleton: bytes, pos: int) -> int:
        """How many records of template ``t`` (``whole``: its skeleton and end tag) follow each
        other in ``skeleton`` from ``pos``."""
        size = len(whole)
        most = (len(skeleton) - pos) // size
        if most == 0 or not skeleton.startswith(whole, pos):
            return 0
        if self._repeat[0] != t or len(self._repeat[1]) < most * size:
            self._repeat = t, whole * most
        repeat = memoryview(self._repeat[1])
        if skeleton.startswith(repeat[: most * size], pos):
            return most
        lo, hi = 1, most  # lo records match, hi do not
        while hi - lo > 1:
            mid = (lo + hi) // 2
            lo, hi = (mid, hi) if skeleton.startswith(repeat[: mid * size], pos) else (lo, mid)
        return lo

    def _per_number(self, flat: np.ndarray, tid: np.ndarray, count: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """``flat`` (one entry per number of each template, concatenated) for every number of
        records of templates ``tid`` (``count`` numbers each, ending at ``ends``)."""
        if tid.min() == tid.max():
            lo = int(self._first[tid[0]])
            return np.tile(flat[lo : lo + int(count[0])], len(tid))
        return flat[np.arange(int(ends[-1])) + np.repeat(self._first[tid] - (ends - count), count)]

    def _check_fixed(self, t: int, first: np.ndarray, text: bytes, at: np.ndarray, lens: np.ndarray, bad: np.ndarray) -> None:
        """Mark the FIXED numbers of template ``t``'s records (``first``: their first number) that
        differ from the template's (number ``i`` is ``text[at[i]:][:lens[i]]``)."""
        fixed = self.templates[t].fixed
        if not fixed:
            return
        buf = np.frombuffer(text + b"\0" * MAX_TOKEN, np.uint8)
        for slot, want in fixed:
            tok = first + slot
            start = at[tok]
            same = lens[tok] == len(want)
            for k, byte in enumerate(want):
                same &= buf[start + k] == byte
            bad[tok[~same]] = True


@dataclass(frozen=True, slots=True)
class Runs:
    """A window's bytes without their numeric characters (``skeleton``), and its runs of them:
    offsets and lengths, and, from the C scanner, their values and which ``float`` refuses."""

    skeleton: bytes
    start: np.ndarray
    length: np.ndarray
    value: np.ndarray | None = None
    bad: np.ndarray | None = None


def runs_of(data: bytes) -> Runs:
    """The :class:`Runs` of ``data`` (not empty): one pass of the C scanner, or where it was not
    built, two ``bytes.translate`` passes and numpy (the values are then converted by
    :func:`_numbers`, for the records that need them)."""
    if _scan is not None:
        skeleton, start, length, value, bad = _scan.scan(data)
        return Runs(
            skeleton,
            np.frombuffer(start, np.int64),
            np.frombuffer(length, np.int64),
            np.frombuffer(value, np.float64),
            np.frombuffer(bad, np.bool_),
        )
    flags = np.frombuffer(data.translate(_NUMERIC_FLAGS), np.bool_)
    edges = np.flatnonzero(flags[1:] ^ flags[:-1]) + 1  # starts and ends of runs, alternately
    if flags[0]:
        edges = np.concatenate([[0], edges])
    if len(edges) % 2:
        edges = np.append(edges, len(data))
    return Runs(data.translate(None, NUMERIC), edges[0::2], edges[1::2] - edges[0::2])


def _first_bad(ok: np.ndarray, ends: np.ndarray | None, n: int) -> int:
    """How many records come before the first failed check (``ends``: the end of each record's
    elements in ``ok``, or None when ``ok`` has one entry per record)."""
    bad = np.flatnonzero(~ok)
    if not len(bad):
        return n
    first = int(bad[0]) if ends is None else int(np.searchsorted(ends, bad[0], side="right"))
    return min(n, first)


def _numbers(chars: bytes, offsets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The tokens ``chars[offsets[i]:offsets[i+1]]`` as float64, and which are not numbers."""
    import pyarrow as pa  # here: with the C scanner, the reading process never loads Arrow (0.06 s)
    import pyarrow.compute as pc

    n = len(offsets) - 1
    strings = pa.StringArray.from_buffers(n, pa.py_buffer(offsets), pa.py_buffer(chars))
    bad = np.zeros(n, bool)
    try:
        values = pc.cast(strings, pa.float64())
    except pa.ArrowInvalid:
        pass
    else:  # a view of the Arrow buffer: to_numpy() would import pandas (0.3 s and 50 MB)
        return np.frombuffer(values.buffers()[1], np.float64, n, values.offset * 8), bad
    values = np.zeros(n)
    for i in range(n):  # rare: a malformed number ("1-2", "."); find which
        try:
            values[i] = float(chars[offsets[i] : offsets[i + 1]])
        except ValueError:
            bad[i] = True
    return values, bad


def present(tid: np.ndarray) -> list[int]:
    """The template indices that occur in ``tid``, in increasing order."""
    return np.flatnonzero(np.bincount(tid, minlength=1)).tolist()


def record_count(items: list) -> int:
    """Records among records and blocks."""
    return sum(len(i) if isinstance(i, Block) else 1 for i in items)
