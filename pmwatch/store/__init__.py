"""The store: pmwatch's state in Arrow IPC files, one directory per LOGDIR (see docs/store.md)."""

from __future__ import annotations

import contextlib
from pathlib import Path

from pmwatch import __version__
from pmwatch.errors import PmwatchError
from pmwatch.paths import default_store_path
from pmwatch.store.device import DeviceStore
from pmwatch.store.integrity import is_signed, parse_signed_json, quarantine, read_signed_json, seal_signed_json
from pmwatch.store.segments import Damaged
from pmwatch.tables import SCHEMA_VERSION, SCHEMAS

__all__ = ["SCHEMAS", "DeviceStore", "Store", "default_store_path"]

MARKER = "pmwatch-store.json"


class Store:
    """A store directory: a marker file naming its LOGDIR and schema, and one store per device."""

    def __init__(self, path: Path, logdir: Path | None = None, create: bool = True, read_only: bool = False) -> None:
        """Open the store at ``path`` (creating it if ``create``). A marker that fails its check
        is moved to the quarantine and written again for ``logdir`` (noted in ``notes``).
        ``read_only``: another pmwatch writes the store (it holds the lock): change nothing."""
        self.path = path
        self.read_only = read_only
        self.notes: list[str] = []  # what opening the store recovered
        marker = path / MARKER
        if marker.is_file():
            try:
                data = marker.read_bytes()
                info = parse_signed_json(data)
            except OSError as exc:
                raise PmwatchError(f"{path} is not a readable pmwatch store ({MARKER}: {exc.strerror or exc})") from None
            except Damaged as exc:
                if read_only:
                    raise PmwatchError(f"{marker} is damaged ({exc}); the pmwatch that writes this store repairs it") from None
                data, info = b"", self._rewrite_marker(logdir, str(exc))
            try:
                version = int(info["schema"])
            except (KeyError, TypeError, ValueError):
                raise PmwatchError(f"{path} is not a readable pmwatch store ({MARKER} names no schema)") from None
            if version > SCHEMA_VERSION:
                raise PmwatchError(
                    f"store {path} was written by a newer pmwatch (store schema {version}, this one reads "
                    f"{SCHEMA_VERSION}); use that version or another --store"
                )
            if data and not is_signed(data) and not read_only:  # an earlier pmwatch's: from now on with its checksum
                with contextlib.suppress(OSError):
                    seal_signed_json(marker, info, indent=1)
            self.info = info
        elif not create:
            raise PmwatchError(f"{path} is not a pmwatch store")
        else:
            # A creation cut short (a crash before the marker was renamed into place) leaves
            # only the marker's temporary file: that directory is still ours to create.
            partial = path / f".{MARKER}.tmp"
            if path.exists() and any(p != partial for p in path.iterdir()):
                raise PmwatchError(f"{path} exists and is not a pmwatch store; refusing to write into it")
            self.info = _marker(logdir)
            try:
                path.mkdir(parents=True, exist_ok=True)
                seal_signed_json(marker, self.info, indent=1)
            except OSError as exc:
                raise PmwatchError(f"cannot create the store {path}: {exc.strerror or exc}") from None
        if logdir is not None and self.info.get("logdir") and Path(self.info["logdir"]) != logdir.resolve():
            raise PmwatchError(f"store {path} belongs to {self.info['logdir']}, not {logdir.resolve()}; use another --store")

    def _rewrite_marker(self, logdir: Path | None, why: str) -> dict:
        """Set a damaged marker aside and write it again, for ``logdir``; its new content."""
        marker = self.path / MARKER
        if logdir is None:
            raise PmwatchError(f"{marker} is damaged ({why}); `pmwatch store repair LOGDIR --store {self.path}` writes it again")
        info = _marker(logdir)
        try:
            away = quarantine(self.path, marker)
            seal_signed_json(marker, info, indent=1)
        except OSError as exc:
            raise PmwatchError(f"{marker} is damaged ({why}) and cannot be written again: {exc.strerror or exc}") from None
        self.notes.append(
            f"{MARKER} is damaged ({why}): moved to {away.relative_to(self.path)} and written again for {info['logdir']}"
        )
        return info

    def device(self, name: str) -> DeviceStore:
        return DeviceStore(self.path, name, read_only=self.read_only)

    def devices(self) -> list[str]:
        """Names of the devices this store holds (from their newest intact checkpoints)."""
        names: list[str] = []
        folder = self.path / "devices"
        if not folder.is_dir():
            return names
        for sub in sorted(folder.iterdir()):
            checkpoints = sorted((sub / "checkpoints").glob("*.json")) if (sub / "checkpoints").is_dir() else []
            for cp in reversed(checkpoints):
                try:
                    names.append(read_signed_json(cp)["device"])
                    break
                except (OSError, Damaged, KeyError):
                    continue
        return names


def _marker(logdir: Path | None) -> dict:
    """What a new store's marker says."""
    return {
        "format": "pmwatch-store",
        "schema": SCHEMA_VERSION,
        "logdir": str(logdir.resolve()) if logdir else "",
        "created_by": f"pmwatch {__version__}",
    }
