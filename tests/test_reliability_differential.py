"""A differential, property-based fuzz of every reader path (hypothesis).

Small simulated log directories — both message styles, both sensing shapes, plain, gzipped and
rotated — are damaged in the ways real files are (empty frames; missing, unknown, duplicated
attributes; odd numbers and joint ids; ticks backwards, repeated, hours apart, near 2^63; lines
cut, doubled, swapped, dropped; garbage, NUL bytes, invalid UTF-8, a BOM, CRLF, comments,
processing instructions, CDATA; a truncation anywhere) and read through every path:

- ``compiled``: a ``--once`` ingest with the C scanner;
- ``numpy``: the same with the numpy and Arrow passes that stand in for it;
- ``expat``: the same with bulk reading off, every record through expat;
- ``process``: the sensing logs read by the second reading process;
- ``live``: the files growing in random chunks, read after each one as the follower reads
  (scan, pump, judge), with a restart from the store somewhere on the way.

Every path must end with the same store (index, features, events, raw samples, fault records) and
the same problem counts, without an exception; every problem names its file and offset; and damage
confined to the sensing log loses no motion execution (counted independently, by
``tests/reference.py``). CI runs a small sample; ``-m slow`` runs many more."""

from __future__ import annotations

import gzip
import random
import re
import shutil
from pathlib import Path

import pytest
from faultkit import differences, store_content
from helpers import make_ingest, run_once
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from reference import motion_sections, operation_records

from pmwatch.parse import bulk as bulk_module
from pmwatch.parse import sensing_reader
from pmwatch.report import summary
from pmwatch.sim import SimOptions, simulate
from pmwatch.tail.head import read_head

#: The tables of what pmwatch read (detection is compared elsewhere: its timing differs live).
READ_TABLES = (
    "boots",
    "programs",
    "program_runs",
    "motions",
    "pm_idx",
    "pmis",
    "features",
    "events",
    "raw",
    "faults",
    "fault_records",
    "fault_samples",
)
BASES = {  # each a few MB at most: every example reads one five times
    "A frame plain": dict(style="A", shape="frame", runs_per_boot=(2, 2), iterations=(2, 3)),
    "B value plain": dict(style="B", shape="value", runs_per_boot=(1, 1), iterations=(2, 2), programs=1),
    "A frame rotated and gzipped": dict(
        style="A", shape="frame", runs_per_boot=(2, 2), iterations=(2, 3), gzip_archives=True, rotate_bytes=60_000
    ),
}
SMALL = dict(boots_per_day=(1, 1), fault_rate=0.1, power_loss_rate=0.0)
MAX_BASE_BYTES = 3 << 20
PROBLEM = re.compile(r"^[^:]+:\d+: ")  # file:offset: what


@pytest.fixture(scope="module")
def bases(tmp_path_factory) -> dict[str, Path]:
    out = {}
    for name, options in BASES.items():
        rotate = options.pop("rotate_bytes", 0)
        folder = tmp_path_factory.mktemp("base")
        simulate(folder, SimOptions(seed=len(out) + 11, **SMALL, **options), rotate_bytes=rotate)
        (folder / "truth.json").unlink()
        for sensing in folder.glob("SensingData*.xml"):  # keep 3 MB: the value shape writes a record per value
            data = sensing.read_bytes()
            if len(data) > MAX_BASE_BYTES:
                cut = data.rindex(b"\n  <", 0, MAX_BASE_BYTES) + 1  # before a record's start
                sensing.write_bytes(data[:cut] + b"</SensingData>\n")
        options["rotate_bytes"] = rotate
        out[name] = folder
    return out


# --- damage --------------------------------------------------------------------------------------


def _line_damage(rng: random.Random, lines: list[bytes], i: int) -> None:
    line = lines[i]
    kind = rng.choice(["empty frame", "attribute", "joint", "tick", "cut", "double", "swap", "drop", "bytes"])
    if kind == "empty frame" and b"<Frame" in line:
        j = i + 1
        while j < len(lines) and b"</Frame>" not in lines[j]:
            j += 1
        lines[i : j + 1] = [line.rstrip(b"\r\n>") + rng.choice([b"></Frame>\n", b"/>\n"])]
    elif kind == "attribute" and b'="' in line:
        attrs = list(re.finditer(rb' (\w+)="([^"]*)"', line))
        m = rng.choice(attrs)
        change = rng.choice(["drop", "unknown", "duplicate", "value"])
        new = {
            "drop": b"",
            "unknown": b' wobble="1.5"' + m.group(0),
            "duplicate": m.group(0) * 2,
            "value": b' %s="%s"'
            % (m.group(1), rng.choice([b"nan", b"inf", b"-inf", b"1e308", b"-5", b"", b"abc", b"9" * 30, b"0x10"])),
        }[change]
        lines[i] = line[: m.start()] + new + line[m.end() :]
    elif kind == "joint" and (b'id="' in line or b"<jointId>" in line):
        odd = rng.choice([b"0", b"-1", b"200", b"1.5", b"x", b"99999999999"])
        lines[i] = re.sub(rb'id="[^"]*"', b'id="' + odd + b'"', re.sub(rb"<jointId>[^<]*<", b"<jointId>" + odd + b"<", line))
    elif kind == "tick" and (b'tick="' in line or b"<tickCount>" in line):
        m = re.search(rb'(?:tick="|<tickCount>)(\d+)', line)
        t = int(m.group(1))
        new = rng.choice([t - rng.randint(1, 500), t, t + 360_000, 9_223_372_036_854_775_807, -1, 10**15])
        lines[i] = line[: m.start(1)] + str(new).encode() + line[m.end(1) :]
    elif kind == "cut":
        lines[i] = line[: rng.randint(0, len(line))]
    elif kind == "double":
        lines.insert(i, line)
    elif kind == "swap" and i + 1 < len(lines):
        lines[i], lines[i + 1] = lines[i + 1], line
    elif kind == "drop":
        del lines[i]
    else:
        noise = rng.choice(
            [
                b"garbage 42 <",
                b"\x00\x00",
                b"\xff\xfe",
                b"\xef\xbb\xbf",
                b"<!-- 1.5 -->",
                b"<?pi 7?>",
                b"<![CDATA[<Frame>]]>",
                b"&undefined;",
                b"</Frame>",
            ]
        )
        at = rng.randint(0, len(line))
        lines[i] = (
            (line[:at] + noise + line[at:]).replace(b"\n", b"\r\n") if rng.random() < 0.3 else line[:at] + noise + line[at:]
        )


def damage(data: bytes, seed: int, count: int, truncate: bool) -> bytes:
    """``data`` (one log file's text) with ``count`` damages after its header, and perhaps cut short."""
    rng = random.Random(seed)
    lines = data.splitlines(keepends=True)
    for _ in range(count):
        if len(lines) > 3:
            _line_damage(rng, lines, rng.randint(2, len(lines) - 1))
    out = b"".join(lines)
    return out[: rng.randint(len(out) // 2, len(out))] if truncate else out


def damaged_copy(base: Path, out: Path, which: str, seed: int, count: int, truncate: bool) -> list[str]:
    """A copy of ``base`` with the ``which`` ("operation", "sensing", "both") logs damaged; the
    names of the damaged files."""
    shutil.copytree(base, out)
    rng, hit = random.Random(seed), []
    for path in sorted(out.iterdir()):
        kind = "operation" if "Operation" in path.name else "sensing"
        if which not in (kind, "both") or rng.random() < 0.4:
            continue
        packed = path.suffix == ".gz"
        data = gzip.decompress(path.read_bytes()) if packed else path.read_bytes()
        data = damage(data, rng.randrange(1 << 30), count, truncate and not packed and path.name.endswith(".xml"))
        path.write_bytes(gzip.compress(data, mtime=0) if packed else data)
        hit.append(path.name)
    return hit


# --- the paths -------------------------------------------------------------------------------------


def _read_live(logs: Path, store: Path, seed: int) -> dict:
    """The files of ``logs`` growing in random chunks in a folder of their own, read after each
    step as the follower reads; one restart from the store on the way. Rotated and compressed
    files appear whole, as logrotate leaves them."""
    rng = random.Random(seed)
    live = store.parent / f"{store.name}-logs"
    live.mkdir()
    growing = {p.name: p.read_bytes() for p in logs.iterdir() if p.name.endswith(".xml")}
    for p in logs.iterdir():
        if p.name not in growing:
            shutil.copy(p, live / p.name)
    # each file starts with its header and first record, as a controller writes them (a damaged
    # head that is no head at all is written whole)
    heads = {name: read_head(data, "operation" if "Operation" in name else "sensing") for name, data in growing.items()}
    written = {name: heads[name].first_end if heads[name] else len(data) for name, data in growing.items()}
    for name, data in growing.items():
        (live / name).write_bytes(data[: written[name]])
    ingest = make_ingest(live, store)
    restart_at = rng.randint(1, 6)
    try:
        for step in range(1, 1000):
            left = [n for n in growing if written[n] < len(growing[n])]
            if not left:
                break
            name = rng.choice(left)
            size = rng.choice([1, 7, 100, 4096, 50_000, 300_000])
            with open(live / name, "ab") as fh:
                fh.write(growing[name][written[name] : written[name] + size])
            written[name] += size
            ingest.scan()
            ingest.pump()
            ingest.judge()
            if step == restart_at:
                ingest.commit()
                ingest.close()
                ingest = make_ingest(live, store)
        ingest.run_once()
        return summary(ingest)
    finally:
        ingest.close()


def read_every_way(logs: Path, tmp: Path, seed: int, monkeypatch: pytest.MonkeyPatch) -> dict[str, tuple[dict, dict]]:
    """Per path, (its summary, its store's read tables)."""
    out = {}

    def keep(name: str, doc: dict) -> None:
        content = store_content(tmp / name)
        out[name] = (doc, {t: content[t] for t in READ_TABLES})

    if bulk_module._scan is not None:
        keep("compiled", run_once(logs, tmp / "compiled"))
    with monkeypatch.context() as m:
        m.setattr(bulk_module, "_scan", None)
        keep("numpy", run_once(logs, tmp / "numpy"))
    with monkeypatch.context() as m:
        m.setattr(sensing_reader, "BulkReader", lambda *args, **kwargs: None)
        keep("expat", run_once(logs, tmp / "expat"))
    keep("process", run_once(logs, tmp / "process", ingest__reader_process_bytes=1))
    keep("live", _read_live(logs, tmp / "live", seed))
    return out


def check(logs: Path, tmp: Path, seed: int, hit: list[str], which: str, clean_pmis: int, monkeypatch: pytest.MonkeyPatch) -> None:
    results = read_every_way(logs, tmp, seed, monkeypatch)
    first, (doc, tables) = next(iter(results.items()))
    problems = {d["device"]: d["problems"] for d in doc["devices"]}
    for name, (other_doc, other_tables) in results.items():
        assert other_tables == tables, (name, "vs", first, differences(other_tables, tables), hit)
        assert {d["device"]: d["problems"] for d in other_doc["devices"]} == problems, (name, "vs", first, hit)
    for d in doc["devices"]:
        assert all(PROBLEM.match(m) for m in d["messages"]), d["messages"]
    if which == "sensing":  # the operation log is whole: every execution it holds is indexed
        pmis = sum(d["counts"]["pmi_idx"] for d in doc["devices"])
        assert pmis == clean_pmis, (pmis, clean_pmis, hit)


def _clean_pmis(base: Path) -> int:
    ops = operation_records(sorted(base.glob("OperationData*.xml*")))
    style = "B" if any(o.message.startswith("START:") for o in ops) else "A"
    return len(motion_sections(ops, style)[0])


CASES = st.tuples(
    st.sampled_from(sorted(BASES)),
    st.sampled_from(["operation", "sensing", "both"]),
    st.integers(0, 2**30),
    st.integers(1, 6),
    st.booleans(),
)
FUZZ = dict(deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


def _run_case(case, bases, tmp_path_factory, monkeypatch) -> None:
    base_name, which, seed, count, truncate = case
    tmp = tmp_path_factory.mktemp("case")
    hit = damaged_copy(bases[base_name], tmp / "logs", which, seed, count, truncate)
    check(tmp / "logs", tmp, seed, hit, which, _clean_pmis(bases[base_name]), monkeypatch)
    shutil.rmtree(tmp)


@settings(max_examples=12, **FUZZ)
@given(case=CASES)
# found by the slow run: a tick 2.6 s back, kept when its chunk held the values before it, dropped
# as late when it came in a chunk of its own (now late in either case, by file order)
@example(case=("B value plain", "sensing", 424, 1, False))
# found by the slow run: a program run cut short was closed at the sensing log's watermark of the
# moment (how far it had been read), not at a time of the operation log
@example(case=("A frame rotated and gzipped", "operation", 5, 5, False))
def test_every_reader_path_reads_damaged_logs_alike(case, bases, tmp_path_factory, monkeypatch):
    _run_case(case, bases, tmp_path_factory, monkeypatch)


@pytest.mark.slow
@settings(max_examples=300, **FUZZ)
@given(case=CASES)
def test_every_reader_path_reads_damaged_logs_alike_many(case, bases, tmp_path_factory, monkeypatch):
    _run_case(case, bases, tmp_path_factory, monkeypatch)


@pytest.mark.parametrize("base_name", sorted(BASES))
def test_every_reader_path_reads_the_undamaged_logs_alike(base_name, bases, tmp_path, monkeypatch):
    check(bases[base_name], tmp_path, 7, [], "sensing", _clean_pmis(bases[base_name]), monkeypatch)
