"""The store: pmwatch's state in Arrow IPC files, one directory per LOGDIR (see docs/store.md)."""

from __future__ import annotations

import json
from pathlib import Path

from pmwatch import __version__
from pmwatch.errors import PmwatchError
from pmwatch.state import default_store_path
from pmwatch.store.device import DeviceStore
from pmwatch.store.schema import SCHEMA_VERSION, SCHEMAS
from pmwatch.store.segments import seal_bytes

__all__ = ["SCHEMAS", "DeviceStore", "Store", "default_store_path"]

MARKER = "pmwatch-store.json"


class Store:
    """A store directory: a marker file naming its LOGDIR and schema, and one store per device."""

    def __init__(self, path: Path, logdir: Path | None = None, create: bool = True) -> None:
        self.path = path
        marker = path / MARKER
        if marker.is_file():
            try:
                info = json.loads(marker.read_text(encoding="utf-8"))
                version = int(info["schema"])
            except (OSError, ValueError, KeyError, TypeError):
                raise PmwatchError(f"{path} is not a readable pmwatch store (broken {MARKER})") from None
            if version > SCHEMA_VERSION:
                raise PmwatchError(
                    f"store {path} was written by a newer pmwatch (store schema {version}, this one reads "
                    f"{SCHEMA_VERSION}); use that version or another --store"
                )
            self.info = info
        elif not create:
            raise PmwatchError(f"{path} is not a pmwatch store")
        else:
            # A creation cut short (a crash before the marker was renamed into place) leaves
            # only the marker's temporary file: that directory is still ours to create.
            partial = path / f".{MARKER}.tmp"
            if path.exists() and any(p != partial for p in path.iterdir()):
                raise PmwatchError(f"{path} exists and is not a pmwatch store; refusing to write into it")
            self.info = {"format": "pmwatch-store", "schema": SCHEMA_VERSION, "logdir": str(logdir.resolve()) if logdir else "", "created_by": f"pmwatch {__version__}"}
            try:
                path.mkdir(parents=True, exist_ok=True)
                seal_bytes(marker, json.dumps(self.info, indent=1).encode())
            except OSError as exc:
                raise PmwatchError(f"cannot create the store {path}: {exc.strerror or exc}") from None
        if logdir is not None and self.info.get("logdir") and Path(self.info["logdir"]) != logdir.resolve():
            raise PmwatchError(f"store {path} belongs to {self.info['logdir']}, not {logdir.resolve()}; use another --store")

    def device(self, name: str) -> DeviceStore:
        return DeviceStore(self.path, name)

    def devices(self) -> list[str]:
        """Names of the devices this store holds (from their newest checkpoints)."""
        names = []
        folder = self.path / "devices"
        if not folder.is_dir():
            return names
        for sub in sorted(folder.iterdir()):
            checkpoints = sorted((sub / "checkpoints").glob("*.json")) if (sub / "checkpoints").is_dir() else []
            for cp in reversed(checkpoints):
                try:
                    names.append(json.loads(cp.read_text(encoding="utf-8"))["device"])
                    break
                except (OSError, ValueError, KeyError):
                    continue
        return names

