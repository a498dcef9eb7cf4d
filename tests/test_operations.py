"""The cron contract through the real command: new-only reports over a growing log, exit statuses,
the JSON envelope and its schema, --nagios, --prom, configuration, a robot cell, progress."""

from __future__ import annotations

import json
import os
import pty
import re
import select
import shutil
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
from prometheus_client.parser import text_string_to_metric_families

from pmwatch import package_files
from pmwatch.sim import SimOptions, simulate
from pmwatch.store.reported import anomaly_key

SAMPLE = Path(__file__).resolve().parents[1] / "sample_logs"
SCHEMA = json.loads(package_files.read_text("report.schema.json"))
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA, format_checker=jsonschema.FormatChecker())


def _pmwatch(*args: object, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pmwatch", *map(str, args)], capture_output=True, text=True, env=env, timeout=300
    )


def _once(logs: Path, store: Path, *extra: object) -> tuple[int, dict]:
    run = _pmwatch(logs, "--once", "--json", "--store", store, *extra)
    assert "Traceback" not in run.stderr, run.stderr
    doc = json.loads(run.stdout)
    VALIDATOR.validate(doc)
    assert doc["exit_status"] == run.returncode
    return run.returncode, doc


def _keys(doc: dict) -> set:
    return {anomaly_key(a) for a in doc["anomalies"]}


def _expected_status(doc: dict) -> int:
    severities = {a["severity"] for a in doc["anomalies"]}
    return 2 if "critical" in severities else 1 if severities else 0


def _cut(source: Path, dest: Path) -> list[tuple[Path, bytes]]:
    """Copy a simulated one-day log to ``dest`` cut in the middle of a program run, as a controller
    would have left it (records complete, root elements open); return the rest of each file."""
    dest.mkdir()
    op_src, sense_src = next(source.glob("Operation*.xml")), next(source.glob("Sensing*.xml"))
    op = op_src.read_bytes()
    starts = [m.start() for m in re.finditer(rb"  <DataFrame>", op)]
    cut_op = next(s for s in starts[len(starts) // 2 :] if b"#MOTION" in op[s : s + 200] and b"START" in op[s : s + 300])
    stamp = re.search(rb"<DateTime>([^<]+)</DateTime>", op[cut_op:])[1].decode()
    from pmwatch.timebase import parse_datetime_ms, zone

    tick = parse_datetime_ms(stamp, zone("UTC")) // 10
    sense = sense_src.read_bytes()
    cut_sense = next(m.start() for m in re.finditer(rb'  <Frame tick="(\d+)">', sense) if int(m[1]) >= tick)
    rest = []
    for src, cut in ((op_src, cut_op), (sense_src, cut_sense)):
        data = src.read_bytes()
        (dest / src.name).write_bytes(data[:cut])
        rest.append((dest / src.name, data[cut:]))
    return rest


@pytest.fixture(scope="module")
def growing(tmp_path_factory):
    """A log read once when half written and once when complete, by a default and a --from-end store."""
    work = tmp_path_factory.mktemp("growing")
    full = work / "full"
    simulate(
        full,
        SimOptions(seed=21, fault_rate=0.08, boots_per_day=(2, 2), runs_per_boot=(2, 2), iterations=(4, 5), power_loss_rate=0.0),
    )
    logs = work / "logs"
    rest = _cut(full, logs)
    first = _once(logs, work / "s")
    quiet = _once(logs, work / "s-end", "--from-end")
    for path, data in rest:
        with open(path, "ab") as fh:
            fh.write(data)
    second = _once(logs, work / "s")
    second_end = _once(logs, work / "s-end")
    third = _once(logs, work / "s")
    everything = _once(logs, work / "s", "--all")
    return dict(work=work, logs=logs, first=first, quiet=quiet, second=second, second_end=second_end, third=third, all=everything)


def test_the_second_run_reports_exactly_the_new_anomalies(growing):
    (status1, first), (status2, second), (_, everything) = growing["first"], growing["second"], growing["all"]
    assert first["selection"] == {"mode": "new", "since": None, "first_run": True, "from_end": False, "final_only": False}
    assert first["anomalies"] and second["anomalies"], "the cut should leave findings on both sides"
    assert first["totals"]["reported"] == first["totals"]["current"]  # a first run reports the backlog once
    assert not second["selection"]["first_run"]
    assert _keys(second) == _keys(everything) - _keys(first)
    assert not _keys(second) & _keys(first)
    assert status1 == _expected_status(first) and status2 == _expected_status(second)
    assert status1 in (1, 2) and status2 in (1, 2)
    status3, third = growing["third"]
    assert (status3, third["anomalies"], third["status"]) == (0, [], "OK")
    assert third["totals"]["current"] == everything["totals"]["current"] > 0


def test_from_end_starts_quietly_then_reports_what_is_new(growing):
    status, quiet = growing["quiet"]
    assert (status, quiet["anomalies"]) == (0, []) and quiet["selection"]["from_end"]
    assert quiet["totals"]["current"] == growing["first"][1]["totals"]["current"]
    status_end, second_end = growing["second_end"]
    assert _keys(second_end) == _keys(growing["second"][1]) and status_end == growing["second"][0]


def test_all_and_since_are_views_that_leave_the_memory_alone(growing):
    logs, store = growing["logs"], growing["work"] / "s"
    _, everything = growing["all"]
    assert everything["selection"]["mode"] == "all" and everything["totals"]["reported"] == everything["totals"]["current"]
    starts = sorted(a["start"] for a in everything["anomalies"])
    middle = starts[len(starts) // 2]
    status, window = _once(logs, store, "--since", middle)
    assert window["selection"] == {"mode": "since", "since": middle, "first_run": False, "from_end": False, "final_only": False}
    assert {a["start"] for a in window["anomalies"]} == {s for s in starts if s >= middle}
    assert status == _expected_status(window)
    assert _once(logs, store, "--since", "1d")[1]["anomalies"] == []  # simulated in 2020: nothing in the last day
    assert _once(logs, store)[0] == 0  # the views did not make anything new again


def test_exit_status_follows_the_critical_level(growing, tmp_path):
    logs, store = growing["logs"], growing["work"] / "s"
    warn_only = tmp_path / "warn.toml"
    warn_only.write_text("[alerts]\ncritical_on_error = false\ncritical_relative_residual = 0\n")
    status, doc = _once(logs, store, "--all", "--config", warn_only)
    assert status == 1 and {a["severity"] for a in doc["anomalies"]} == {"warning"}
    strict = tmp_path / "strict.toml"
    strict.write_text("[alerts]\ncritical_on_error = false\ncritical_relative_residual = 0.000001\n")
    status, doc = _once(logs, store, "--all", "--config", strict)
    assert status == 2 and any(a["severity"] == "critical" for a in doc["anomalies"])
    errors_only = tmp_path / "errors.toml"
    errors_only.write_text("[alerts]\ncritical_relative_residual = 0\n")
    _, doc = _once(logs, store, "--all", "--config", errors_only)
    for a in doc["anomalies"]:
        assert (a["severity"] == "critical") == any(e["level"] == "ERROR" for e in a["events"])


def test_could_not_run_is_status_3_in_every_output_form(growing, tmp_path):
    logs = growing["logs"]
    for extra in ([], ["--json"], ["--nagios"]):
        run = _pmwatch(tmp_path / "nope", "--once", "--store", tmp_path / "s", *extra)
        assert run.returncode == 3 and "no such log directory" in run.stderr and "Traceback" not in run.stderr
        if extra == ["--json"]:
            doc = json.loads(run.stdout)
            VALIDATOR.validate(doc)
            assert doc["status"] == "UNKNOWN" and "no such log directory" in doc["error"]
        if extra == ["--nagios"]:
            assert run.stdout.startswith("PMWATCH UNKNOWN - ") and run.stdout.count("\n") == 1
    for bad in (["--since", "yesterday-ish"], ["--nagios", "--json"], ["--threshold", "x"], ["--prom", logs / "m.prom"]):
        run = _pmwatch(logs, "--once", "--store", tmp_path / "s2", *bad)
        assert run.returncode == 3 and run.stderr.startswith(("pmwatch: ", "usage:")) and "Traceback" not in run.stderr, (
            run.stderr
        )
    assert not (logs / "m.prom").exists()
    broken = tmp_path / "broken"
    shutil.copytree(growing["work"] / "s", broken)
    (broken / "reported.arrow").write_bytes(b"not arrow")
    run = _pmwatch(logs, "--once", "--nagios", "--store", broken)
    assert run.returncode == 3 and "reported.arrow" in run.stdout and "Traceback" not in run.stderr


def test_nagios_line_and_prometheus_file(growing, tmp_path):
    logs, store = growing["logs"], growing["work"] / "s"
    prom = tmp_path / "textfile" / "pmwatch.prom"
    prom.parent.mkdir()  # the collector's directory is there: pmwatch does not make one up
    run = _pmwatch(logs, "--once", "--all", "--nagios", "--prom", prom, "--store", store)
    line = run.stdout
    assert line.count("\n") == 1
    status = {1: "WARNING", 2: "CRITICAL"}[run.returncode]
    assert line.startswith(f"PMWATCH {status} - ")
    text, perf = line.strip().split(" | ")
    values = dict(re.match(r"^'?([^'=]+)'?=([^;]+);", p).groups() for p in perf.split(" "))
    _, everything = growing["all"]
    assert (
        values["anomalies"] == str(everything["totals"]["reported"])
        and values["pmis"] == f"{everything['devices'][0]['counts']['pmi_idx']}c"
    )
    assert values["critical"] == str(sum(a["severity"] == "critical" for a in everything["anomalies"]))
    assert not list(prom.parent.glob(".*tmp"))  # sealed: no temporary left behind
    families = {f.name: f for f in text_string_to_metric_families(prom.read_text())}
    anomalies = families["pmwatch_anomalies"].samples
    assert sum(s.value for s in anomalies) == everything["totals"]["current"]
    assert {s.labels["device"] for s in anomalies} == {"1"} and {s.labels["detector"] for s in anomalies} == {"verdict"}
    assert all(set(s.labels) == {"device", "detector", "joint", "parameter", "state"} for s in anomalies)
    assert families["pmwatch_pmis_indexed"].type == "counter"
    assert families["pmwatch_pmis_indexed"].samples[0].value == everything["devices"][0]["counts"]["pmi_idx"]
    assert families["pmwatch_exit_status"].samples[0].value == run.returncode
    assert families["pmwatch_lag_seconds"].samples[0].value > 0
    reported = {s.labels["severity"]: s.value for s in families["pmwatch_reported_anomalies"].samples}
    assert reported["warning"] + reported["critical"] == everything["totals"]["reported"]


def test_config_show_names_the_origin_of_every_value(tmp_path):
    config = tmp_path / "c.toml"
    config.write_text(
        'logdir = "/srv/cell"\n[faults]\nbefore_ms = 2000\n[detectors.pm_method]\nthreshold = 0.3\n[devices."r3"]\ntimezone = "Asia/Seoul"\n'
    )
    env = {k: v for k, v in os.environ.items() if k != "PMWATCH_LOGDIR"}
    shown = _pmwatch("config", "--show", "--config", config, env=env)
    assert shown.returncode == 0, shown.stderr
    lines = {line.split(" = ")[0]: line for line in shown.stdout.splitlines() if " = " in line}
    assert lines["faults.before_ms"].endswith(f"# {config}") and "2000" in lines["faults.before_ms"]
    assert lines["faults.after_ms"].endswith("# default")
    assert lines["detectors.pm_method.threshold"].endswith(f"# {config}")
    assert lines["detectors.median_residual.threshold"].endswith("# plugin pmwatch.detectors.median_residual")
    assert lines["devices.r3.timezone"].endswith(f"# {config}")
    doc = json.loads(_pmwatch("config", "--json", "--config", config, env={**env, "PMWATCH_LOGDIR": "/elsewhere"}).stdout)
    assert doc["settings"]["logdir"] == {"value": "/elsewhere", "source": "environment PMWATCH_LOGDIR"}
    # the user's config directory is the default place, then /etc/pmwatch.toml
    home = tmp_path / "xdg"
    (home / "pmwatch").mkdir(parents=True)
    shutil.copy(config, home / "pmwatch" / "config.toml")
    found = json.loads(_pmwatch("config", "--json", env={**env, "XDG_CONFIG_HOME": str(home)}).stdout)
    assert found["file"] == str(home / "pmwatch" / "config.toml") and found["settings"]["faults.before_ms"]["value"] == 2000
    for text, words in (
        ("[faults]\nafter_ms = -1\n", ("faults.after_ms", "0 to 3600000")),
        ("[detectors.variance_filter]\nvariance_top = 2.0\n", ("detectors.variance_filter.variance_top", "at most 1")),
        ("[alerts]\ncritical_relative_residual = 'big'\n", ("alerts.critical_relative_residual", "at least 0")),
        ("[ingest]\nreorder_window = 5\n", ("unknown setting", "ingest.reorder_window")),
    ):
        config.write_text(text)
        bad = _pmwatch("config", "--show", "--config", config)
        assert bad.returncode == 3 and all(w in bad.stderr for w in words) and "Traceback" not in bad.stderr, bad.stderr


BAD_CONFIGS = {  # text -> what the one line must say
    "[detectors.pm_method]\nthreshold = nan\n": ("detectors.pm_method.threshold must be a finite number", "nan"),
    "[detectors.pm_method]\nthreshold = inf\n": ("detectors.pm_method.threshold must be a finite number", "inf"),
    "[floors]\ncurrent = -inf\n": ("floors.current must be a finite number",),
    "[detectors.pm_metod]\nthreshold = 0.2\n": ("[detectors.pm_metod]: no detector of that name", "did you mean 'pm_method'?"),
    "[ingset]\nchunk_bytes = 4096\n": ("unknown setting 'ingset'", "did you mean 'ingest'?"),
    "ingest = 3\n": ("ingest is a table of settings", "got 3"),
    "[detectors.shape_residual]\nrough_factor = 'abc'\n": ("detectors.shape_residual.rough_factor must be a number", "'abc'"),
    "[detectors.shape_residual]\nrough_ignore = 3\n": ("detectors.shape_residual.rough_ignore must be a list", "got 3"),
    "[detectors.shape_residual]\nrough_igore = []\n": ("unknown parameter 'rough_igore'", "did you mean 'rough_ignore'?"),
}


@pytest.mark.parametrize("text", BAD_CONFIGS)
def test_a_configuration_that_makes_no_sense_is_one_line_and_exit_3(text, tmp_path):
    config = tmp_path / "c.toml"
    config.write_text(text)
    for args in (("config", "--show", "--config", config), (SAMPLE, "--once", "--config", config, "--store", tmp_path / "s")):
        bad = _pmwatch(*args)
        assert bad.returncode == 3 and len(bad.stderr.splitlines()) == 1, bad.stderr
        assert all(w in bad.stderr for w in BAD_CONFIGS[text]), bad.stderr


def test_a_configuration_file_that_is_no_text_file_is_refused_in_bounded_time_and_memory(tmp_path):
    binary = tmp_path / "binary.toml"
    binary.write_bytes(bytes(range(256)) * 4)
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    for path, words in (
        (binary, "not UTF-8 text"),
        (fifo, "not a regular file"),
        (Path("/dev/zero"), "larger than 1024 KiB"),
        (tmp_path, "not a regular file"),
    ):
        bad = _pmwatch("config", "--show", "--config", path)  # a FIFO would block a plain open; /dev/zero never ends
        assert bad.returncode == 3 and words in bad.stderr and len(bad.stderr.splitlines()) == 1, bad.stderr


def test_since_further_back_than_1970_is_refused_in_one_line(tmp_path):
    bad = _pmwatch(SAMPLE, "--once", "--since", "800000d", "--store", tmp_path / "s")
    assert bad.returncode == 3 and "reaches back before 1970" in bad.stderr and "Traceback" not in bad.stderr, bad.stderr


@pytest.fixture(scope="module")
def cell(tmp_path_factory):
    """A robot cell: three robots in sub-directories, each with its own message style and format."""
    logs = tmp_path_factory.mktemp("cell")
    common = dict(boots_per_day=(2, 2), runs_per_boot=(1, 2), iterations=(3, 4), fault_rate=0.06)
    truths = {
        "r1": simulate(logs / "r1", SimOptions(seed=31, device="r1", style="A", **common)),
        "r2": simulate(logs / "r2", SimOptions(seed=32, device="r2", style="B", shape="value", **common)),
        "r3": simulate(logs / "r3", SimOptions(seed=33, device="r3", style="B", tick_unit_ms=1, timezone="Asia/Seoul", **common)),
    }
    config = logs.parent / f"{logs.name}.toml"
    config.write_text('[devices."r3"]\ntimezone = "Asia/Seoul"\n')
    return logs, config, {name: t["devices"][0] for name, t in truths.items()}


def test_a_robot_cell_counts_every_device_as_the_simulator_did(cell, tmp_path):
    logs, config, truths = cell
    status, doc = _once(logs, tmp_path / "s", "--config", config)
    assert [d["device"] for d in doc["devices"]] == ["r1", "r2", "r3"]
    for d in doc["devices"]:
        truth = truths[d["device"]]
        assert {k: d["counts"][k] for k in truth["counts"]} == truth["counts"], d["device"]
        assert d["style"] == {"r1": "A", "r2": "B", "r3": "B"}[d["device"]]
        assert d["anomalies"]["reported"] == sum(a["device"] == d["device"] for a in doc["anomalies"])
        assert not d["problems"].get("unrecognized_message")
    assert {a["device"] for a in doc["anomalies"]} == {"r1", "r2", "r3"}
    assert status == _expected_status(doc)
    again = _pmwatch(logs, "--once", "--nagios", "--config", config, "--store", tmp_path / "s")
    assert again.returncode == 0 and again.stdout.startswith("PMWATCH OK - no new anomalies on 3 devices")
    for name in truths:
        assert f"anomalies_{name}=0;0;;0" in again.stdout and f"pmis_{name}={truths[name]['counts']['pmi_idx']}c" in again.stdout
    one = next(a for a in doc["anomalies"] if a["device"] == "r2")
    traced = _pmwatch("trace", logs, one["pmi_idx"], "--device", "r2", "--json", "--config", config, "--store", tmp_path / "s")
    assert json.loads(traced.stdout)["device"] == "r2"


def _run_in_terminal(argv: list[str]) -> tuple[int, str, str]:
    """Run with stderr on a pseudo-terminal; return (status, stdout, what the terminal showed)."""
    master, slave = pty.openpty()
    env = dict(os.environ, TERM="xterm-256color", COLUMNS="120")
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=slave, env=env)
    os.close(slave)
    shown = b""
    while True:
        ready, _, _ = select.select([master], [], [], 0.2)
        if ready:
            try:
                chunk = os.read(master, 65536)
            except OSError:
                break
            if not chunk:
                break
            shown += chunk
        elif proc.poll() is not None:
            break
    out = proc.stdout.read().decode()
    os.close(master)
    return proc.wait(), out, shown.decode(errors="replace")


def test_progress_bar_only_on_a_terminal(simulated, tmp_path):
    logs, _ = simulated(seed=4)
    config = tmp_path / "c.toml"
    config.write_text("[progress]\nafter_s = 0\n")
    status, out, shown = _run_in_terminal(
        [sys.executable, "-m", "pmwatch", str(logs), "--once", "--store", str(tmp_path / "a"), "--config", str(config)]
    )
    assert status in (0, 1, 2) and "motion executions" in out
    assert "reading logs" in shown and re.search(
        r"[\d.]+/[\d.]+ [kMG]?B", shown
    )  # bytes read of the total, then speed and time left
    piped = _pmwatch(logs, "--once", "--store", tmp_path / "b", "--config", config)
    assert piped.returncode in (0, 1, 2) and piped.stderr == ""


def test_a_threshold_per_parameter(growing, tmp_path):
    logs, store = growing["logs"], growing["work"] / "s"

    def pm_method(config: Path | None) -> set:
        extra = ["--config", config] if config else []
        _, doc = _once(logs, store, "--all", "--all-detectors", "--detector", "pm_method", *extra)
        return {(a["pmi_idx"], a["joint"], a["parameter"]) for a in doc["anomalies"] if a["detector"] == "pm_method"}

    loose_current = tmp_path / "c.toml"
    loose_current.write_text("[detectors.pm_method.thresholds]\ncurrent = 1000.0\n")
    default, loose = pm_method(None), pm_method(loose_current)
    assert any(p == "current" for _, _, p in default)
    assert loose == {a for a in default if a[2] != "current"}
    loose_current.write_text("[detectors.pm_method.thresholds]\ncurrent = -1\n")
    bad = _pmwatch(logs, "--once", "--store", store, "--config", loose_current)
    assert bad.returncode == 3 and "detectors.pm_method.thresholds.current must be a number greater than 0, got -1" in bad.stderr


def test_one_writer_per_store(growing, tmp_path):
    """Two live followers of one store would interleave their commits: the second is refused."""
    from pmwatch.store.lock import StoreLock

    logs, store = growing["logs"], growing["work"] / "s"
    config = tmp_path / "c.toml"
    config.write_text("[ingest]\nlock_wait_s = 0\n")
    assert _pmwatch(logs, "--once", "--nagios", "--store", store, "--config", config).returncode in (0, 1, 2)
    held = StoreLock(store)
    held.acquire(0, "live")
    try:
        run = _pmwatch(logs, "--jsonl", "--store", store, "--config", config)
        assert run.returncode == 3 and f"in use by another pmwatch (pid {os.getpid()})" in run.stderr
    finally:
        held.release()


def test_the_command_exits_with_its_status_its_whole_output_and_every_other_exit_handler(tmp_path):
    # the command ends without the interpreter's teardown (cli.entry): a plugin's exit handler,
    # registered while it runs, still runs, and a large report still reaches the pipe whole
    flag = tmp_path / "handler-ran"
    script = (
        "import atexit, sys\n"
        "from pmwatch import cli\n"
        "def main(argv=None):\n"
        "    atexit.register(lambda: open(sys.argv[1], 'w').write('ran'))\n"
        "    sys.stdout.write('x' * 3_000_000)\n"
        "    return 2\n"
        "cli.main = main\n"
        "cli.entry()\n"
    )
    done = subprocess.run([sys.executable, "-c", script, str(flag)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and done.stdout == "x" * 3_000_000 and done.stderr == ""
    assert flag.read_text() == "ran"


@pytest.mark.parametrize("name", ["export", "trace", "config"])
def test_a_log_directory_named_like_a_subcommand_is_read_as_one(name, tmp_path):
    """``pmwatch export --once`` in a directory holding a log folder named ``export``: the words do
    not make the subcommand, so they are the log directory; ``./export`` is the same run, and the
    subcommand, given its own words, is still the subcommand."""
    shutil.copytree(SAMPLE, tmp_path / name)
    runs = [
        subprocess.run(
            [sys.executable, "-m", "pmwatch", logs, "--once", "--json", "--store", str(tmp_path / f"store{i}")],
            capture_output=True,
            text=True,
            cwd=tmp_path,
        )
        for i, logs in enumerate([name, f"./{name}"])
    ]
    for run in runs:
        assert run.returncode in (1, 2), run.stderr
        assert json.loads(run.stdout)["devices"][0]["counts"]["pmi_idx"] > 0
    assert [a["pmi_idx"] for a in json.loads(runs[0].stdout)["anomalies"]] == [
        a["pmi_idx"] for a in json.loads(runs[1].stdout)["anomalies"]
    ]
    if name == "config":
        shown = subprocess.run(
            [sys.executable, "-m", "pmwatch", "config", "--show"], capture_output=True, text=True, cwd=tmp_path
        )
        assert shown.returncode == 0 and "detectors.pm_method.threshold" in shown.stdout, shown.stderr
