"""pmwatch: find programmable motion-faults in collaborative robots from their XML logs."""

from __future__ import annotations

import pluggy

__version__ = "0.1.0"

#: Marks a plugin's implementation of a hook (:mod:`pmwatch.hookspecs`).
hookimpl = pluggy.HookimplMarker("pmwatch")

__all__ = ["__version__", "hookimpl"]
