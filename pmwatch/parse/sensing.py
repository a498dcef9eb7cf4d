"""Sensing-log records (frame shape and value shape) as arrays of samples.

Records come from expat one by one, or from the bulk reader (:mod:`pmwatch.parse.bulk`) as blocks
of records of a learned layout; :func:`layout` says, for one parsed record, what its numbers mean,
so that both paths decode every record to exactly the same samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pmwatch.channels import MAX_CHANNELS, POSE_JOINT, Channels
from pmwatch.parse.bulk import Block, Kind, Layout, present
from pmwatch.parse.xmlstream import Record
from pmwatch.problems import Problem
from pmwatch.timebase import sane_ms

RECORD_TAGS = ("Frame", "DataFrame")
_POSE_JOINT_IDS = {"0", "pose", "tcp", "tool"}
_NUMERIC = frozenset("-.0123456789")
_MAX_TICK = 10**15 - 1  # larger ticks are read one by one


def _joint(text: str) -> int:
    """A joint id (the store keeps it as int8); ValueError if it is none."""
    joint = int(text)
    if not -128 <= joint <= 127:
        raise ValueError(text)
    return joint


@dataclass(slots=True)
class Samples:
    """Sensing samples in file order: time (ms since the epoch), channel id, value."""

    t: np.ndarray
    ch: np.ndarray
    val: np.ndarray

    @classmethod
    def empty(cls) -> Samples:
        return cls(np.empty(0, np.int64), np.empty(0, np.int32), np.empty(0, np.float64))

    @classmethod
    def concat(cls, parts: list[Samples]) -> Samples:
        parts = [p for p in parts if len(p.t)]
        if not parts:
            return cls.empty()
        if len(parts) == 1:
            return parts[0]
        return cls(
            np.concatenate([p.t for p in parts]), np.concatenate([p.ch for p in parts]), np.concatenate([p.val for p in parts])
        )

    def __len__(self) -> int:
        return len(self.t)

    def take(self, index: np.ndarray | slice) -> Samples:
        return Samples(self.t[index], self.ch[index], self.val[index])

    def in_time_order(self) -> Samples:
        """These samples sorted by time, those of equal times in their order here (itself if
        they are in order already)."""
        if (self.t[1:] < self.t[:-1]).any():
            return self.take(np.argsort(self.t, kind="stable"))
        return self


class SensingDecoder:
    """Decodes one sensing file's records into samples of its device's channels."""

    def __init__(self, file: str, device: str, tick_ms: int, channels: Channels) -> None:
        self.file, self.device, self.tick_ms, self.channels = file, device, tick_ms, channels
        #: per template (its skeleton): its samples' value tokens, joint tokens, fixed joints and
        #: the distinct joint tokens; per template and joint ids: the samples' channel ids
        self._tokens: dict[bytes, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = {}
        self._channel_rows: dict[tuple[bytes, bytes], list[int]] = {}

    def decode(self, items: list[Record | Block]) -> tuple[Samples, list[Problem]]:
        """The samples of records and blocks of records, in file order, and the problems found."""
        parts: list[Samples] = []
        ts: list[int] = []
        chs: list[int] = []
        vals: list[float] = []
        problems: list[Problem] = []
        for item in items:
            if isinstance(item, Block):
                if ts:
                    parts.append(Samples(np.array(ts, np.int64), np.array(chs, np.int32), np.array(vals, np.float64)))
                    ts, chs, vals = [], [], []
                block = self._block(item)
                dropped = block.ch < 0
                if dropped.any():  # channels past MAX_CHANNELS, first named in this block
                    problems.append(_too_many(self.file, item.start, f"{int(dropped.sum())} values"))
                    block = block.take(~dropped)
                parts.append(block)
            elif item.tag.lower() == "frame":
                self._frame(item, ts, chs, vals, problems)
            else:
                self._value(item, ts, chs, vals, problems)
        if ts:
            parts.append(Samples(np.array(ts, np.int64), np.array(chs, np.int32), np.array(vals, np.float64)))
        return Samples.concat(parts), problems

    def _block(self, block: Block) -> Samples:
        """The samples of a block of records, as :meth:`_frame` and :meth:`_value` would give them
        record by record (channels numbered in the order the records name them)."""
        templates, nums = block.templates, block.numbers
        count = np.array([len(t.layout.samples) for t in templates], np.int64)[block.tid]
        total = int(count.sum())
        out_first = np.cumsum(count) - count
        found = present(block.tid)
        # one template in the whole block: every record is of it (a template without samples, e.g.
        # an empty frame, is one too: the records of the others must then be picked out)
        alone = len(found) == 1
        used = [t for t in found if templates[t].layout.samples]
        parts = {}  # template: (where its samples go, or None for all; times; values; distinct joints row of each record)
        new = []  # (first record, template, distinct joints row, joints of the samples)
        for t in used:
            lay = templates[t].layout
            rows = np.arange(len(block)) if alone else np.flatnonzero(block.tid == t)
            first = block.first[rows]
            value_tok, joint_tok, fixed_joint, tokens = self._tokens_of(templates[t].key, lay)
            where = None if alone else out_first[rows][:, None] + np.arange(len(lay.samples))
            ms = nums[first + lay.tick].astype(np.int64) * self.tick_ms
            seen, inverse = _distinct_rows(nums[first[:, None] + tokens].astype(np.int64))
            parts[t] = (where, ms, nums[first[:, None] + value_tok], inverse, np.zeros((len(seen), len(lay.samples)), np.int32))
            for d, i in enumerate(seen.tolist()):
                joints = np.where(joint_tok >= 0, nums[first[i] + np.maximum(joint_tok, 0)], fixed_joint).astype(np.int64)
                new.append((int(rows[i]), t, d, joints))
        for _, t, d, joints in sorted(new, key=lambda g: g[0]):  # new channels numbered in record order
            key = (templates[t].key, joints.tobytes())
            known = self._channel_rows.get(key)
            if known is None:
                known = self._channel_rows[key] = [
                    self.channels.id(int(j), s[3]) for j, s in zip(joints.tolist(), templates[t].layout.samples)
                ]
            parts[t][4][d] = known
        if alone and used:
            _, ms, values, inverse, channels = parts[used[0]]
            return Samples(np.repeat(ms, values.shape[1]), channels[inverse].reshape(-1), values.reshape(-1))
        t_out, ch_out, val_out = np.empty(total, np.int64), np.empty(total, np.int32), np.empty(total, np.float64)
        for where, ms, values, inverse, channels in parts.values():
            t_out[where], val_out[where], ch_out[where] = ms[:, None], values, channels[inverse]
        return Samples(t_out, ch_out, val_out)

    def _tokens_of(self, key: bytes, lay: Layout) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The token arrays of the template ``key`` (with layout ``lay``), made once."""
        found = self._tokens.get(key)
        if found is None:
            value_tok, joint_tok, fixed_joint = (np.array(c, np.int64) for c in list(zip(*lay.samples))[:3])
            found = self._tokens[key] = (
                value_tok,
                joint_tok,
                fixed_joint,
                np.unique(joint_tok[joint_tok >= 0]),
            )  # the joint ids the samples refer to
        return found

    def _ms(self, tick: str, name: str, rec: Record, problems: list) -> int | None:
        """Milliseconds since the epoch of a tick; None, with the problem, if it is no integer or
        not a time pmwatch accepts (:func:`~pmwatch.timebase.sane_ms`)."""
        try:
            t = int(tick) * self.tick_ms
        except ValueError:
            problems.append(Problem("bad_time", self.file, rec.start, f"expected an integer {name}, got {tick[:40]!r}"))
            return None
        if not sane_ms(t):
            problems.append(
                Problem("bad_time", self.file, rec.start, f"tick {tick[:40]} is outside the times pmwatch accepts (1970 to 2200)")
            )
            return None
        return t

    def _frame(self, rec: Record, ts: list, chs: list, vals: list, problems: list) -> None:
        t = self._ms(rec.attrs.get("tick", "").strip(), "tick", rec, problems)
        if t is None:
            return
        channel = self.channels.id
        for tag, attrs, _ in rec.children:
            low = tag.lower()
            if low == "joint":
                try:
                    joint = _joint(attrs.get("id", ""))
                except ValueError:
                    problems.append(Problem("bad_number", self.file, rec.start, f"expected a joint id, got {attrs.get('id')!r}"))
                    continue
                prefix = ""
            else:
                joint = POSE_JOINT
                prefix = "" if low == "pose" else low + "."
            for key, text in attrs.items():
                if key == "id":
                    continue
                try:
                    value = float(text)
                except ValueError:
                    problems.append(
                        Problem("bad_number", self.file, rec.start, f"{tag} {key}: expected a number, got {text[:20]!r}")
                    )
                    continue
                ch = channel(joint, prefix + key)
                if ch < 0:
                    problems.append(_too_many(self.file, rec.start, f"{tag} {key}"))
                    continue
                ts.append(t)
                chs.append(ch)
                vals.append(value)

    def _value(self, rec: Record, ts: list, chs: list, vals: list, problems: list) -> None:
        fields = {tag.lower(): text.strip() for tag, _, text in rec.children}
        device = fields.get("deviceid")
        if device is not None and device != self.device:
            problems.append(
                Problem(
                    "device_mismatch", self.file, rec.start, f"value for device {device!r} in a file of device {self.device!r}"
                )
            )
            return
        t = self._ms(fields.get("tickcount", ""), "tickCount", rec, problems)
        if t is None:
            return
        joint_text = fields.get("jointid", "0")
        try:
            joint = POSE_JOINT if joint_text.lower() in _POSE_JOINT_IDS else _joint(joint_text)
            value = float(fields.get("sensingvalue", ""))
        except ValueError:
            problems.append(
                Problem(
                    "bad_number",
                    self.file,
                    rec.start,
                    f"expected a jointId and a sensingValue, got {joint_text[:20]!r}, {fields.get('sensingvalue', '')[:20]!r}",
                )
            )
            return
        sensor = fields.get("sensorid", "")
        if not sensor:
            problems.append(Problem("bad_number", self.file, rec.start, "value without a sensorId"))
            return
        ch = self.channels.id(joint, sensor)
        if ch < 0:
            problems.append(_too_many(self.file, rec.start, sensor))
            return
        ts.append(t)
        chs.append(ch)
        vals.append(value)


def _too_many(file: str, offset: int, what: str) -> Problem:
    return Problem("too_many_channels", file, offset, f"{what}: the device has {MAX_CHANNELS} channels already; dropped")


def layout(rec: Record, device: str) -> Layout | None:
    """What the numbers of a parsed record mean, for reading records like it in bulk; None if the
    record is not one :class:`SensingDecoder` reads without a problem, or has numbers it ignores
    in places the bulk reader cannot tell apart."""
    tokens: list[str] = []
    kinds: list[Kind] = []

    def number(text: str, kind: Kind) -> int:
        tokens.append(text)
        kinds.append(kind)
        return len(tokens) - 1

    def other(text: str) -> bool:  # a text the decoder ignores: a number slot if it has digits
        if not _has_number(text):
            return True
        if not _all_number(text):
            return False
        number(text, Kind.ANY)
        return True

    if rec.tag.lower() == "frame":
        tick = -1
        for key, text in rec.attrs.items():
            if key == "tick":
                if not (_all_number(text) and _is_int(text, -_MAX_TICK, _MAX_TICK)):
                    return None
                tick = number(text, Kind.INT)
            elif not other(text):
                return None
        if tick < 0:
            return None
        samples: list[tuple[int, int, int, str]] = []
        for tag, attrs, text in rec.children:
            low = tag.lower()
            joint_tok, joint = -1, POSE_JOINT
            prefix = "" if low in ("joint", "pose") else low + "."
            values: list[tuple[int, str]] = []  # (value token, attribute) of this child
            for key, value in attrs.items():
                if key == "id" and low == "joint":
                    if not (_all_number(value) and _is_int(value, -128, 127)):
                        return None
                    joint_tok = number(value, Kind.JOINT)
                elif key == "id":
                    if not other(value):
                        return None
                elif not (_all_number(value) and _is_float(value)):
                    return None
                else:
                    values.append((number(value, Kind.FLOAT), key))
            if low == "joint" and joint_tok < 0:
                return None
            if not other(text):
                return None
            samples += [(token, joint_tok, joint, prefix + attr) for token, attr in values]
        return Layout(tuple(tokens), tuple(kinds), tick, tuple(samples))
    for text in rec.attrs.values():
        if not other(text):
            return None
    last = {tag.lower(): i for i, (tag, _, _) in enumerate(rec.children)}
    fields: dict[str, int] = {}
    for i, (tag, attrs, text) in enumerate(rec.children):
        if any(not other(v) for v in attrs.values()):
            return None
        field = tag.lower()
        if last[field] != i or field not in ("tickcount", "deviceid", "jointid", "sensingvalue"):
            if field == "sensorid" and last[field] == i and (_has_number(text) or not text.strip()):
                return None
            if not other(text):
                return None
            continue
        if not _has_number(text):
            if field == "deviceid" and text.strip() == device:
                continue
            if field == "jointid" and text.strip().lower() in _POSE_JOINT_IDS:
                continue
            return None
        if not _all_number(text):
            return None
        if field == "tickcount" and _is_int(text, -_MAX_TICK, _MAX_TICK):
            fields[field] = number(text, Kind.INT)
        elif field == "deviceid" and text == device:
            fields[field] = number(text, Kind.FIXED)
        elif field == "jointid" and _is_int(text, -128, 127):
            fields[field] = number(text, Kind.JOINT)
        elif field == "sensingvalue" and _is_float(text):
            fields[field] = number(text, Kind.FLOAT)
        else:
            return None
    if "tickcount" not in fields or "sensingvalue" not in fields or "sensorid" not in last:
        return None
    sensor = rec.children[last["sensorid"]][2].strip()
    return Layout(
        tuple(tokens),
        tuple(kinds),
        fields["tickcount"],
        ((fields["sensingvalue"], fields.get("jointid", -1), POSE_JOINT, sensor),),
    )


def _distinct_rows(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For the distinct rows of ``rows``: where each first occurs, and which one each row is."""
    if rows.shape[1] == 0 or (rows == rows[0]).all():
        return np.zeros(1, np.int64), np.zeros(len(rows), np.int64)
    if rows.shape[1] == 1:
        _, seen, inverse = np.unique(rows[:, 0], return_index=True, return_inverse=True)
        return seen, inverse
    _, seen, inverse = np.unique(rows, axis=0, return_index=True, return_inverse=True)
    return seen, inverse.reshape(-1)


def _has_number(text: str) -> bool:
    return any(c in _NUMERIC for c in text)


def _all_number(text: str) -> bool:
    return bool(text) and all(c in _NUMERIC for c in text)


def _is_int(text: str, lo: int, hi: int) -> bool:
    """An integer from ``lo`` to ``hi``."""
    try:
        value = int(text)
    except ValueError:
        return False
    return "." not in text and lo <= value <= hi


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
