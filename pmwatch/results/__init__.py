"""The results layer: what detection found, as the outputs ask for it.

Every output (the ``--once`` document and its forms, ``trace``, ``evaluate``, exports, the
UI's snapshot) reads detection through :class:`Results` (every device of an ingest) and
:class:`DeviceResults` (one device), never the engine's or the pipeline's insides: anomalies with
their records and whether each verdict is final, variances, scores, intervals, drift, the trace
of one execution and the rows the live views show.
"""

from pmwatch.results.anomalies import Anomaly
from pmwatch.results.device import DeviceResults, Results

__all__ = ["Anomaly", "DeviceResults", "Results"]
