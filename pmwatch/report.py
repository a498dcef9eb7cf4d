"""The summary document of a run (``--once --json``) and its readable form."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import pyarrow as pa

from pmwatch import __version__
from pmwatch.arrow_json import TableRows
from pmwatch.channels import channel_label
from pmwatch.detect.isolation import problem_counts
from pmwatch.pipeline import Ingest
from pmwatch.results import Results
from pmwatch.tables import SCHEMAS

MESSAGES_PER_DEVICE = 50
_VARIANCE = SCHEMAS["pm_variance"].set(0, pa.field("device", pa.string()))  # the rows of every device


def summary(ingest: Ingest, scores: bool = False, all_anomalies: bool = False) -> dict[str, Any]:
    """What the store holds for every device: index counts, files, problems, and (with
    detectors) the current anomalies, the PM_idx variances and optionally every score."""
    devices = []
    anomalies: list[dict[str, Any]] = []
    variances: list[pa.Table] = []
    texts: list[pa.Array] = []
    drift: list[dict[str, Any]] = []
    all_scores: list[dict[str, Any]] = []
    results = Results(ingest)
    for name in sorted(ingest.pipelines):
        p = ingest.pipelines[name]
        found = results.device(name)
        if found is not None:
            anomalies.extend(found.anomalies(found.reported(all_anomalies)))
            variances.append(found.variance_table())
            texts.extend(found.variance_texts(variances[-1]).chunks)
            drift.extend(found.drift())
            if scores:
                all_scores.extend(found.scores())
        devices.append(
            {
                "device": name,
                "style": p.style,
                "counts": p.indexer.counts(),
                "files": (files := p.files(ingest.follower)),
                "problems": problem_counts(p.problems.counts, errors := found.failures() if found else None),
                # a detector's failure first: the text shows the first few
                "messages": (errors.messages if errors else []) + [str(m) for m in p.problems.messages[:MESSAGES_PER_DEVICE]],
                "detector_errors": dict(errors.counts) if errors else {},
                "read_bytes": p.read_bytes,
                "recovery": p.notes,
                "coverage": coverage(files),
            }
        )
    doc: dict[str, Any] = {
        "logdir": str(ingest.logdir),
        "store": str(ingest.store.path),
        "recovery": ingest.store.notes,
        "devices": devices,
        "problems": problem_counts(ingest.problems.counts, failed := ingest.detectors.isolation if ingest.detectors else None),
        "messages": (failed.messages if failed else []) + [str(m) for m in ingest.problems.messages[:MESSAGES_PER_DEVICE]],
        "detector_errors": dict(failed.counts) if failed else {},
        "waiting": list(ingest.waiting),
        "refused_files": refused_files(ingest),
    }
    if ingest.detectors is not None:
        doc["detectors"] = [{"name": d.name, "parameters": d.params()} for d in [*ingest.detectors.pm, *ingest.detectors.stream]]
        doc["anomalies"] = anomalies
        doc["pm_variance"] = TableRows(
            pa.concat_tables(variances).cast(_VARIANCE) if variances else _VARIANCE.empty_table(),
            pa.chunked_array(texts, pa.string()),
        )
        doc["drift"] = drift
        if scores:
            doc["scores"] = all_scores
    return doc


#: Problems that refuse a whole file (the rest of the directory is read).
REFUSING = ("refused_file", "unreadable_file")


def refused_files(ingest: Ingest) -> list[str]:
    """Every file named like a log that this run could not read at all, as ``path: reason``."""
    logs = [ingest.problems, *(p.problems for p in ingest.pipelines.values())]
    return [f"{m.file}: {m.message}" for log in logs for m in log.messages if m.kind in REFUSING]


def coverage(files: list[dict[str, Any]]) -> list[str]:
    """What a device's logs let pmwatch judge, said when it is less than everything."""
    kinds = {f["kind"] for f in files if not f.get("refused")}
    if kinds == {"operation"}:
        return ["no sensing log: every execution is indexed, but only its duration can be judged"]
    if kinds == {"sensing"}:
        return [
            "no operation log: the sensing samples are read, but executions come from the operation log's boot, "
            "program and motion records, so none is indexed and nothing is judged"
        ]
    return []


def to_json(doc: dict[str, Any]) -> str:
    """The document as JSON for people and tools alike: a line per key, and a line per element
    of each list (the elements are written by json's C encoder: a backlog of 100 k rows takes
    a fraction of a second, where ``indent`` would take seconds; :class:`TableRows` column by
    column, faster still)."""
    return b"".join(json_parts(doc)).decode()


def json_parts(doc: dict[str, Any]) -> Iterator[bytes | memoryview]:
    """:func:`to_json`'s text, UTF-8, in parts (a paper-scale report is 25 MB: written as it is
    made, without a decoded and an encoded copy of it)."""
    yield b"{\n"
    for n, (key, value) in enumerate(doc.items()):
        head = (",\n" if n else "") + f" {json.dumps(key)}: "
        if isinstance(value, TableRows):
            yield f"{head}[\n  ".encode() if len(value) else f"{head}[]".encode()
            if len(value):
                yield from value.json_parts(",\n  ")
                yield b"\n ]"
        elif isinstance(value, list):
            yield (f"{head}[\n  " + ",\n  ".join(json.dumps(v) for v in value) + "\n ]" if value else f"{head}[]").encode()
        else:
            yield f"{head}{json.dumps(value)}".encode()
    yield b"\n}"


def text(doc: dict[str, Any]) -> str:
    """A readable rendering of :func:`summary`."""
    lines = [f"pmwatch {__version__}: {doc['logdir']} (store {doc['store']})"]
    lines.extend(f"note: {n}" for n in doc.get("recovery", ()))
    for d in doc["devices"]:
        c = d["counts"]
        lines.append(f"device {d['device']} (message style {d['style'] or '?'})")
        lines.append(
            f"  {c['boot_idx']} boots, {c['program_id']} programs, {c['program_idx']} program runs, "
            f"{c['motion_id']} motions, {c['pmi_idx']} motion executions, {c['pm_idx']} PM_idx"
        )
        for f in d["files"]:
            state = "refused" if f["refused"] else "complete" if f["complete"] else "growing"
            lines.append(f"  {f['kind']:9} {f['path']}  {f['committed_bytes']} bytes read, {state}")
        if d["problems"]:
            lines.append("  problems: " + ", ".join(f"{k} {v}" for k, v in d["problems"].items()))
            lines.extend(f"    {m}" for m in d["messages"][:10])
        lines.extend(f"  note: {n}" for n in [*d.get("coverage", ()), *d["recovery"]])
    if "anomalies" in doc:
        by_detector: dict[str, set] = {}
        for a in doc["anomalies"]:
            by_detector.setdefault(a["detector"], set()).add((a["device"], a.get("pmi_idx"), a.get("start")))
        lines.append(
            f"{_selection_label(doc.get('selection'))}: "
            + (", ".join(f"{name} {len(v)}" for name, v in sorted(by_detector.items())) or "none")
        )
        lines.extend(_execution_lines(doc["anomalies"]))
        if doc.get("cleared"):
            lines.append(f"cleared: {len(doc['cleared'])} reported earlier, no longer anomalous")
            lines.extend(_execution_lines(doc["cleared"]))
    if doc.get("drift"):
        lines.append(f"drift over program runs: {len(doc['drift'])} motion channels")
        for r in doc["drift"][:10]:
            lines.append(
                f"  {r['program']} {r['version']} {r['motion']} {r['command']} {channel_label(r['joint'], r['parameter'])}: "
                f"{100 * r['change']:+.1f} % over {r['runs']} runs ({r['from']} to {r['to']})"
            )
    if doc["problems"]:
        lines.append("problems outside any device: " + ", ".join(f"{k} {v}" for k, v in doc["problems"].items()))
        lines.extend(f"  {m}" for m in doc["messages"][:10])
    lines.extend(f"waiting: {rel} (no complete first record yet; read once it has one)" for rel in doc.get("waiting", ()))
    if doc.get("refused_files"):
        lines.append(f"input refused: {len(doc['refused_files'])} file(s) named like logs cannot be read at all")
        lines.extend(f"  {r}" for r in doc["refused_files"][:10])
    if "exit_status" in doc:
        lines.append(f"status: {doc['status']} (exit {doc['exit_status']})")
    return "\n".join(lines)


def _execution_lines(anomalies: list[dict[str, Any]], most: int = 15) -> list[str]:
    lines = []
    for a in [a for a in anomalies if a.get("pmi_idx") is not None][:most]:
        marks = [m for m in ("critical" if a.get("severity") == "critical" else "", a.get("state", "")) if m]
        lines.append(
            f"  PMI {a['pmi_idx']} ({a['program']} {a['version']}, run {a['program_idx']}, boot {a['boot_idx']}) "
            f"{a['motion']} {a['command']}  {a['start']}" + "".join(f" [{m}]" for m in marks)
        )
        lines.append(f"    {finding(a)}")
    return lines


def _selection_label(selection: dict[str, Any] | None) -> str:
    if selection is None or selection["mode"] == "all":
        return "anomalies"
    if selection["mode"] == "since":
        return f"anomalies since {selection['since']}"
    if selection["from_end"]:
        return "new anomalies (first run, started at the end: the backlog is not reported)"
    return "new anomalies (first run: the whole backlog)" if selection["first_run"] else "new anomalies"


def finding(a: dict[str, Any]) -> str:
    """What an anomaly record says, in one line: the detector(s) and the figures behind it."""
    parts = []
    for r in a.get("reasons") or [a]:
        if r.get("follows_pmi") is not None:
            parts.append(f"follows PMI {r['follows_pmi']} (starts where its fault left the arm)")
            continue
        text = r["detector"]
        if r.get("joint") is not None:
            text += f" {channel_label(r['joint'], r['parameter'])}"
        if r.get("e_rep") is not None and r.get("relative_residual") is not None:
            text += f": E_PMI {r['e_pmi']:.4g} vs E_rep {r['e_rep']:.4g} ({100 * r['relative_residual']:.1f} %)"
        elif r.get("reference_ms") is not None:
            text += f": {r['duration_ms']:.0f} ms vs {r['reference_ms']:.0f} ms"
        elif r.get("drift") is not None:
            text += f": {r['drift']:+.1f} σ from its history"
        elif r.get("rough_ratio") is not None and r.get("score") is not None:
            text += f": shape {r.get('profile_residual') or 0:.2f}, roughness x{r['rough_ratio']:.1f}"
        elif r.get("spread_ratio") is not None:
            text += f": spread x{r['spread_ratio']:.2f} of the usual ({r['score']:.1f} σ over the channels)"
        parts.append(text)
    if a.get("follows_pmi") is not None:
        parts.append(f"follows PMI {a['follows_pmi']} (starts where its fault left the arm)")
    return "; ".join(parts)


def live_lines(ingest: Ingest, printed: dict[str, int], all_detectors: bool = True) -> list[dict[str, Any]]:
    """New verdicts and intervals since the last call, as JSON lines (``--jsonl``).

    A verdict line is printed when a PMI is first judged by a detector and whenever that
    verdict changes (the PM_idx grew, the variance cut moved); the last line per (device,
    detector, PMI) is the current verdict. Anomalous verdicts carry their traceback. Without
    ``all_detectors`` only the combined verdict's lines (when it runs) are printed."""
    lines: list[dict[str, Any]] = []
    results = Results(ingest)
    for name in sorted(ingest.pipelines):
        found = results.device(name)
        if found is None:
            continue
        changes, settled = found.take_changes()
        records: dict[tuple[str, int | None], list[dict[str, Any]]] | None = None
        wanted = found.reported(all_detectors)
        for c in changes:
            if c.detector not in wanted:
                continue
            line: dict[str, Any] = {
                "type": "verdict",
                "device": name,
                "detector": c.detector,
                "pmi_idx": c.pmi_idx,
                "pm_idx": c.pm_idx,
                "anomalous": c.anomalous,
                "score": c.score,
            }
            if c.anomalous:
                if records is None:
                    records = {}
                    for a in [*settled, *found.group_anomalies({c.pm_idx for c in changes if c.anomalous})]:
                        records.setdefault((a["detector"], a.get("pmi_idx")), []).append(a)
                line["anomalies"] = records.get((c.detector, c.pmi_idx), [])
                if line["anomalies"]:
                    line["state"] = line["anomalies"][0]["state"]
            lines.append(line)
        new, printed[name] = found.intervals_since(printed.get(name, 0))
        lines.extend({"type": "interval", "device": name, **i} for i in new)
    return lines


def interruption(t: dict[str, Any]) -> str:
    """What a truncated execution (a power loss, a missing END) is: an interruption, not a motion."""
    return f"interrupted (power loss / no END), boot {t['boot_idx']}, last sample at {t['end']}; not judged as a motion"


def reason_lines(t: dict[str, Any]) -> list[str]:
    """One line per reason behind a traceback's combined verdict, with the figures ``--once`` prints."""
    return [finding({"reasons": [r]}) for r in t.get("reasons") or ()]


def trace_text(t: dict[str, Any]) -> str:
    """The chain of one PMI as a table, in the spirit of the paper's Fig. 27."""
    rows = [
        ("PMI_idx", f"{t['pmi_idx']}  (execution {t['iteration']} of {t['executions_in_pm_idx']} in its PM_idx)"),
        ("PM_idx", str(t["pm_idx"])),
        ("PM_id / motion_id", f"{t['pm_id']} / {t['motion_id']}"),
        ("motion command", f"{t['motion']}  {t['command']}"),
        ("program", f"{t['program']} version {t['version']}  (program_id {t['program_id']}, program_idx {t['program_idx']})"),
        ("boot_idx", str(t["boot_idx"])),
        ("device", t["device"]),
        ("time", f"{t['start']} .. {t['end']}  ({t['duration_ms']} ms, ticks {t['start_tick']}..{t['end_tick']})"),
        ("section", f"{t['n_warn']} WARN, {t['n_error']} ERROR"),
    ]
    if t["truncated"]:
        rows.append(("interrupted", interruption(t)))
    rows += [
        (
            f"verdict {name}",
            f"{'ANOMALOUS' if v['anomalous'] else 'normal'}  score {v['score']:.3g}" if v["score"] is not None else "not judged",
        )
        for name, v in t["verdicts"].items()
    ]
    rows += [("why", line) for line in reason_lines(t)]
    width = max(len(k) for k, _ in rows)
    lines = [f"{k:<{width}}  {v}" for k, v in rows]
    lines.append("")
    lines.append(f"{'channel':<16} {'E_PMI':>12} {'E_rep':>12} {'rep PMI':>8} {'residual':>12} {'relative':>9}  flags")
    for c in t["channels"]:
        flags = " ".join(name for name, v in c.items() if isinstance(v, dict) and v.get("anomalous"))
        fmt = lambda x, spec: f"{x:{spec}}" if x is not None else "-"  # noqa: E731
        relative = f"{100 * c['relative_residual']:.1f}%" if c.get("relative_residual") is not None else "-"
        lines.append(
            f"{channel_label(c['joint'], c['parameter']):<16} {fmt(c['e_pmi'], '12.5g')} {fmt(c.get('e_rep'), '12.5g')} "
            f"{fmt(c.get('rep_pmi_idx'), '8d')} {fmt(c.get('residual'), '12.4g')} {relative:>9}  {flags}"
        )
    if t["events"]:
        lines.append("")
        lines.append("events:")
        lines.extend(
            f"  {e['time']} {e['level']:<5} {e['identifier']} {e['message']}" + ("  (inside)" if e["inside"] else "")
            for e in t["events"]
        )
    return "\n".join(lines)


def evaluation_text(reports: list[dict[str, Any]]) -> str:
    """The evaluation as tables: per device, one row per detector."""
    lines = []
    for r in reports:
        lines.append(
            f"device {r['device']}: {r['pmis']} executions ({r['faulty_pmis']} faulty), {r['program_runs']} program runs ({r['faulty_runs']} faulty)"
        )
        lines.append(
            f"  {'detector':<17} {'precision':>9} {'recall':>7} {'F1':>6} {'AUROC':>6} {'run acc.':>8} {'FP intervals':>13}"
        )
        for name, d in r["detectors"].items():
            area = f"{d['auroc']:6.3f}" if d.get("auroc") is not None else f"{'-':>6}"
            lines.append(
                f"  {name:<17} {d['precision']:9.3f} {d['recall']:7.3f} {d['f1']:6.3f} {area} {d['run_accuracy']:8.3f} {d['false_positive_intervals']:>6} of {d['intervals']:<5}"
            )
        if r.get("static_window_fp_ratio") is not None:
            lines.append(f"  static window / PM method false-positive intervals: {r['static_window_fp_ratio']:.2f}x")
        kinds = sorted({k for d in r["detectors"].values() for k in d["recall_by_fault"]})
        if kinds:
            lines.append("  recall by fault type:")
            lines.append("    " + f"{'detector':<17} " + " ".join(f"{k[:12]:>12}" for k in kinds))
            for name, d in r["detectors"].items():
                cells = [d["recall_by_fault"].get(k) for k in kinds]
                lines.append(
                    "    " + f"{name:<17} " + " ".join(f"{c['caught']:>8}/{c['faults']:<3}" if c else f"{'-':>12}" for c in cells)
                )
    return "\n".join(lines)
