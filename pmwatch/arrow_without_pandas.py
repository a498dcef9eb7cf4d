"""Keep pyarrow from importing pandas on pmwatch's behalf.

Where pandas is installed, pyarrow imports it on its first array, to recognise pandas objects:
0.3 s and about 50 MB in every pmwatch process (pmwatch's reading process included), although
pmwatch never hands pyarrow a pandas object. :func:`install` refuses ``import pandas`` when the
code that asked for it is pmwatch's own (pyarrow's C code leaves the caller's frame on top), so
pyarrow behaves as where pandas is not installed, as it is supported to. A plugin that imports
pandas, or calls pyarrow with pandas objects, gets pandas as usual.
"""

from __future__ import annotations

import sys
from importlib.abc import MetaPathFinder
from importlib.machinery import ModuleSpec
from types import FrameType


class _PandasForOthers(MetaPathFinder):
    def find_spec(self, name: str, path: object = None, target: object = None) -> ModuleSpec | None:
        if name.partition(".")[0] == "pandas" and _asked_by_pmwatch(sys._getframe(1)):
            raise ModuleNotFoundError("pmwatch does not use pandas", name=name)
        return None


def _asked_by_pmwatch(frame: FrameType | None) -> bool:
    """Is the first frame outside the import machinery pmwatch's own?"""
    while frame is not None and frame.f_code.co_filename.startswith("<frozen importlib"):
        frame = frame.f_back
    return frame is not None and str(frame.f_globals.get("__name__", "")).partition(".")[0] == "pmwatch"


def install() -> None:
    """Refuse pandas to pmwatch's own calls from now on, in this process (its entry points only:
    a program that imports pmwatch as a library keeps pyarrow as it is)."""
    if "pandas" not in sys.modules and not any(isinstance(f, _PandasForOthers) for f in sys.meta_path):
        sys.meta_path.insert(0, _PandasForOthers())
