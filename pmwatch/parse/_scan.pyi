"""The bulk reader's compiled byte scanner (``_scan.c``; optional: see :mod:`pmwatch.parse.bulk`)."""

from _typeshed import ReadableBuffer

def scan(data: ReadableBuffer, /) -> tuple[bytes, bytes, bytes, bytes, bytes]:
    """The bytes of ``data`` without its numeric characters, and per run of them its offset and
    length (int64), its value (float64) and whether ``float`` refuses it (one byte): the arrays as
    bytes, for ``numpy.frombuffer``."""
