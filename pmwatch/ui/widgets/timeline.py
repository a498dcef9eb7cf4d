"""A histogram of anomalies over time, in the manner of lnav's."""

from __future__ import annotations

from rich.text import Text
from textual.widgets import Static

from pmwatch.snapshot import DeviceView
from pmwatch.timebase import iso_utc

BARS = " ▁▂▃▄▅▆▇█"


class Timeline(Static):
    """Anomalous executions per time slice, from the first to the last one seen."""

    def show(self, view: DeviceView | None) -> None:
        width = max(10, self.size.width - 2)
        anomalies = view.anomalies if view else ()
        times = [a.t_ms for a in anomalies if a.pmi_idx is not None]
        if not times:
            self.update(Text("no anomalies yet", style="dim"))
            return
        lo, hi = min(times), max(times) + 1
        counts = [0] * width
        seen: set[tuple[int, int]] = set()
        for a in anomalies:
            if a.pmi_idx is None or (a.pmi_idx, a.t_ms) in seen:
                continue
            seen.add((a.pmi_idx, a.t_ms))
            counts[min(width - 1, (a.t_ms - lo) * width // (hi - lo))] += 1
        top = max(counts)
        bars = "".join(BARS[0 if c == 0 else max(1, round(8 * c / top))] for c in counts)
        label = f"{iso_utc(lo)[:16].replace('T', ' ')} … {iso_utc(hi)[:16].replace('T', ' ')}  (max {top} per slice)"
        self.update(Text(bars, style="red") + Text("\n" + label, style="dim default"))
