"""Where pmwatch keeps its state when told nowhere else: one store per LOGDIR, outside it.

Light to import: the command line finds the store before the rest of pmwatch is loaded."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path


def state_home() -> Path:
    """``$XDG_STATE_HOME/pmwatch`` (``~/.local/state/pmwatch`` by default)."""
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(base) / "pmwatch"


def default_store_path(logdir: Path) -> Path:
    """``$XDG_STATE_HOME/pmwatch/stores/<name>-<hash>``: one store per LOGDIR, outside it."""
    resolved = logdir.resolve()
    digest = hashlib.sha256(str(resolved).encode()).hexdigest()[:12]
    return state_home() / "stores" / f"{resolved.name or 'root'}-{digest}"
