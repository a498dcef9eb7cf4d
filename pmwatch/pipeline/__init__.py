"""The pipeline: a log directory followed, device by device, through the stages below it.

:class:`Ingest` finds the devices and their streams (``pmwatch.tail``) and runs one
:class:`DevicePipeline` per device: it reads the streams in time order (``pmwatch.parse``),
indexes them (``pmwatch.index``), hands what the index finished to detection (``pmwatch.detect``)
and commits it to the device's store (``pmwatch.store``). Outputs read what detection found
through ``pmwatch.results``, never the engine's parts.
"""

from pmwatch.pipeline.device import DevicePipeline
from pmwatch.pipeline.ingest import Ingest

__all__ = ["DevicePipeline", "Ingest"]
