"""Hostile and malformed XML: refused or skipped, cheaply, with file and offset, and the rest of
the directory still indexed.

Time and memory are measured in a child process (its peak resident set, ``VmHWM``, which also
sees expat's C allocations), after a warm-up run that loaded everything: the bounds are the
issue's (1 s, 10 MB extra for hostile documents) and the documented caps for damage."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from faultkit import child_env, store_content
from helpers import device_doc, run_once

HOSTILE = {
    "billion-laughs": b'<?xml version="1.0"?>\n<!DOCTYPE lolz [<!ENTITY lol "lol">'
    + b"".join(b'<!ENTITY lol%d "%s">' % (i, b"&lol%d;" % (i - 1) * 10 if i > 1 else b"&lol;" * 10) for i in range(1, 10))
    + b']>\n<OperationData device="1"><DataFrame><Message>&lol9;</Message></DataFrame></OperationData>\n',
    "quadratic-blowup": b'<?xml version="1.0"?>\n<!DOCTYPE q [<!ENTITY a "'
    + b"a" * 100_000
    + b'">]>\n<OperationData device="1"><DataFrame><Message>'
    + b"&a;" * 20_000
    + b"</Message></DataFrame></OperationData>\n",
    "xxe-local-file": b'<?xml version="1.0"?>\n<!DOCTYPE x [<!ENTITY s SYSTEM "file://{secret}">]>\n'
    b'<OperationData device="1"><DataFrame><DateTime>2020-05-19 06:00:00.000</DateTime><Level>INFO</Level>'
    b"<Identifier>#EVENT</Identifier><Message>&s;</Message></DataFrame></OperationData>\n",
    "xxe-parameter-entity": b'<?xml version="1.0"?>\n<!DOCTYPE x [<!ENTITY % p SYSTEM "http://127.0.0.1:{port}/p.dtd"> %p;]>\n'
    b'<OperationData device="1"><DataFrame/></OperationData>\n',
    "external-dtd": b'<?xml version="1.0"?>\n<!DOCTYPE SensingData SYSTEM "http://127.0.0.1:{port}/sensing.dtd">\n'
    b'<SensingData device="1" tickUnit="10ms"><Frame tick="1"><Joint id="1" angle="0.1"/></Frame></SensingData>\n',
}
_CHILD = textwrap.dedent("""
    import contextlib, io, json, sys, time
    from pmwatch.cli import main

    def status(key):
        for line in open("/proc/self/status"):
            if line.startswith(key + ":"):
                return int(line.split()[1])

    def run(logdir, store):
        out = io.StringIO()
        open("/proc/self/clear_refs", "w").write("5")  # the peak starts again from here
        before = status("VmRSS")
        started = time.perf_counter()
        with contextlib.redirect_stdout(out):
            code = main([logdir, "--once", "--json", "--all", "--store", store])
        return {"seconds": time.perf_counter() - started, "peak_kb": status("VmHWM") - before,
                "status": code, "doc": json.loads(out.getvalue())}

    runs = json.loads(sys.argv[1])
    run(runs[0][0], runs[0][1] + ".warm")  # loads every module and sizes every buffer
    print(json.dumps([run(logdir, store) for logdir, store in runs]))
""")


def _measure(dirs: list[Path], tmp_path: Path) -> list[dict]:
    """Run ``--once --json --all`` on each of ``dirs`` in one child, after a warm-up run on the
    first; return per dir its document, exit status, seconds, and peak memory (kB) over the
    resident set it started with."""
    runs = [(str(d), str(tmp_path / f"store-{d.name}")) for d in dirs]
    result = subprocess.run(
        [sys.executable, "-c", _CHILD, json.dumps(runs)], capture_output=True, text=True, env=child_env(), timeout=600
    )
    assert result.returncode == 0 and "Traceback" not in result.stderr, result.stderr
    return json.loads(result.stdout)


@pytest.fixture(scope="module")
def good(simulated) -> Path:
    return simulated(seed=51, boots_per_day=(1, 1), runs_per_boot=(1, 1), iterations=(2, 2), fault_rate=0.2)[0]


def test_hostile_documents_are_refused_fast_cheaply_and_without_any_access(good, tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET-3f9a1c")
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(5)
    listener.setblocking(False)
    port = listener.getsockname()[1]
    alone, mixed = [], []
    for name, doc in HOSTILE.items():
        kind = "SensingData" if b"<SensingData" in doc else "OperationData"
        doc = doc.replace(b"{secret}", str(secret).encode()).replace(b"{port}", str(port).encode())
        (tmp_path / f"{name}-alone").mkdir()
        (tmp_path / f"{name}-alone" / f"{kind}-hostile.xml").write_bytes(doc)
        shutil.copytree(good, tmp_path / name)
        (tmp_path / name / f"{kind}-hostile.xml").write_bytes(doc)
        alone.append(tmp_path / f"{name}-alone")
        mixed.append(tmp_path / name)
    base, *results = _measure([good, *alone, *mixed], tmp_path)
    with pytest.raises(BlockingIOError):
        listener.accept()  # nobody connected: no DTD or entity was fetched
    listener.close()
    for name, cost, r in zip(HOSTILE, results, results[len(alone) :]):
        assert cost["seconds"] < 1.0 and cost["peak_kb"] < 10 * 1024, (name, cost["seconds"], cost["peak_kb"])
        device = device_doc(r["doc"])
        assert device["counts"] == device_doc(base["doc"])["counts"], name  # the rest of the directory is indexed
        refused = [m for m in device["messages"] if "hostile.xml:0: refused" in m]
        assert refused and "DTD" in refused[0], (name, device["messages"])
        assert "TOPSECRET" not in json.dumps(r["doc"]) + json.dumps(cost["doc"]), name
    for store in tmp_path.glob("store-*"):
        assert not any(b"TOPSECRET" in f.read_bytes() for f in store.rglob("*") if f.is_file())
    print(
        "\nhostile, alone:", {n: f"{c['seconds'] * 1000:.0f} ms, {c['peak_kb'] / 1024:.1f} MB" for n, c in zip(HOSTILE, results)}
    )


def _record_starts(data: bytes, tag: bytes) -> list[int]:
    out, at = [], 0
    while (at := data.find(b"\n  <" + tag, at + 1)) >= 0:
        out.append(at + 1)
    return out


def _inject(data: bytes, tag: bytes, damage: list[bytes]) -> tuple[bytes, list[int]]:
    """``data`` with each of ``damage`` inserted before a record start, spread over the file;
    returns the new bytes and the offset of each insertion in them."""
    starts = _record_starts(data, tag)
    places = [starts[len(starts) * (i + 1) // (len(damage) + 1)] for i in range(len(damage))]
    out, offsets, last = bytearray(), [], 0
    for place, bad in zip(places, damage):
        out += data[last:place]
        offsets.append(len(out))
        out += bad + b"\n  "
        last = place
    out += data[last:]
    return bytes(out), offsets


HUGE = 100 << 20
DAMAGE_CAP_MB = 64  # docs/reliability.md: damage costs at most this much memory over a clean run
OP_DAMAGE = {
    "invalid UTF-8": b"<DataFrame><DateTime>2020-05-19 06:00:00.000</DateTime><Message>\xff\xfe\xc3</Message></DataFrame>",
    "unclosed tags": b"<DataFrame><DateTime>2020-05-19 06:00:00.000</DateTime><Level>INFO<Message>x",
    "deep nesting": b"<DataFrame>" + b"<a>" * 200 + b"</a>" * 200 + b"</DataFrame>",
    "binary garbage": bytes(range(1, 60)).replace(b"<", b"") * 300,
    "a 100 MB text node": b"<DataFrame><Message>" + b"x" * HUGE + b"</Message></DataFrame>",
}
SENSE_DAMAGE = {
    "invalid UTF-8": b'<Frame tick="1"><Joint id="1" angle="\xff\xff"/></Frame>',
    "a 100 MB attribute": b'<Frame tick="1"><Joint id="1" angle="' + b"9" * HUGE + b'"/></Frame>',
    "binary garbage": b"\x00\x01\x02\xfe\xff" * 2000,
    "a 100 MB start tag": b'<Frame tick="1" note="' + b"n" * HUGE + b'"><Joint id="1" angle="0"/></Frame>',
    # under max_record_bytes (1 MB): bounded by the element's attributes and the record's elements
    "80,000 attributes": b'<Frame tick="1"><Joint id="1" ' + b" ".join(b'a%x="1"' % k for k in range(80_000)) + b"/></Frame>",
    "20,000 elements": b'<Frame tick="1">' + b'<Joint id="1" angle="0"/>' * 20_000 + b"</Frame>",
}


def test_damage_is_skipped_with_file_and_offset_memory_capped_and_reading_goes_on(good, tmp_path):
    damaged = tmp_path / "damaged"
    damaged.mkdir()
    expected = []
    for path in good.glob("*.xml"):
        data = path.read_bytes()
        tag, damage = (b"DataFrame", OP_DAMAGE) if "Operation" in path.name else (b"Frame", SENSE_DAMAGE)
        bad, offsets = _inject(data, tag, list(damage.values()))
        (damaged / path.name).write_bytes(bad)
        expected += [(path.name, at, what) for at, what in zip(offsets, damage)]
    base, r = _measure([good, damaged], tmp_path)
    device = device_doc(r["doc"])
    assert r["status"] != 3
    assert device["problems"].pop("skipped_record") == len(expected), device["messages"]
    assert device["problems"] == device_doc(base["doc"])["problems"]
    found = {(m.split(":")[0], int(m.split(":")[1])) for m in device["messages"]}
    for name, at, what in expected:
        # A damaged record is reported at its start; garbage between records from the end of the
        # record before it (the white space in between is part of the gap).
        assert (name, at) in found or (what == "binary garbage" and (name, at - 1) in found), (what, at, device["messages"])
    assert device["counts"] == device_doc(base["doc"])["counts"]
    extra_kb = r["peak_kb"] - base["peak_kb"]
    assert extra_kb < DAMAGE_CAP_MB * 1024, f"peak memory {extra_kb / 1024:.0f} MB over a clean run"
    print(
        f"\ndamage: {len(expected)} damaged regions ({3 * HUGE >> 20} MB of oversized data) skipped in "
        f"{r['seconds']:.2f} s (clean {base['seconds']:.2f} s), peak {extra_kb / 1024:.1f} MB over a clean run"
    )
    clean = tmp_path / "clean"
    run_once(good, clean)
    got = store_content(tmp_path / f"store-{damaged.name}", without=("offset",))
    want = store_content(clean, without=("offset",))
    detection = ("anomalies", "pm_variance", "intervals")
    assert {k: v for k, v in got.items() if k not in detection} == {k: v for k, v in want.items() if k not in detection}


def test_a_log_that_names_ever_new_channels_is_capped_and_counted(tmp_path):
    """Records each within the bounds, each naming parameters never seen: the device's channels
    stop at MAX_CHANNELS; the values past it are dropped and counted, the rest is read."""
    from pmwatch.channels import MAX_CHANNELS

    logs = tmp_path / "logs"
    logs.mkdir()
    frames = b"".join(
        b'  <Frame tick="%d"><Joint id="1" ' % (158986922868 + i)
        + b" ".join(b'p%d_%d="1.5"' % (i, k) for k in range(100))
        + b"/></Frame>\n"
        for i in range(30)
    )
    (logs / "SensingData.xml").write_bytes(
        b'<?xml version="1.0"?>\n<SensingData device="1" tickUnit="10ms">\n' + frames + b"</SensingData>\n"
    )
    d = device_doc(run_once(logs, tmp_path / "store"))
    assert d["problems"]["too_many_channels"] == 30 * 100 - MAX_CHANNELS
    assert d["files"][0]["complete"]
