"""Rotating a live log file the way logrotate does, for the directives users run (man logrotate).

``rename`` (logrotate's default, with ``create``): ``x`` → ``x.1`` (older ones shifted up), a new
``x``. ``copytruncate``: ``x`` copied to ``x.1``, then truncated in place. ``compress``: after the
rotation, ``x.1`` is gzipped into ``x.1.gz`` (written in place, as gzip streams it) and deleted;
older archives are shifted up first (``x.1.gz`` → ``x.2.gz`` …). ``delaycompress``: the file
rotated last time is compressed at the next rotation instead, before the shift, so ``x.1`` stays
plain (a writer still holding it open loses nothing). ``dateext``: rotated files are named by date
instead of a number — ``x`` + ``dateformat`` (``-%Y%m%d`` by default; ``%Y %m %d %H %M %S %V %s``
allowed) + the ``extension`` if ``x`` ends with it (``SensingData.xml`` with ``extension .xml``
→ ``SensingData-20261225.xml``, ``.xml.gz`` once compressed; without it
``SensingData.xml-20261225``, ``.gz``); nothing is shifted, and a rotation whose name is taken
is skipped, as logrotate skips it ("destination … already exists, skipping rotation"). The date
is the robot's clock at the rotation.
"""

from __future__ import annotations

import os
import re
import shutil
import zlib
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

DIRECTIVES = ("rename", "copytruncate", "compress", "delaycompress", "dateext", "dateformat", "extension")
_DATE_FIELDS = {
    "Y": r"\d{4}",
    "m": r"\d{2}",
    "d": r"\d{2}",
    "H": r"\d{2}",
    "M": r"\d{2}",
    "S": r"\d{2}",
    "V": r"\d{2}",
    "s": r"\d+",
}
GZIP_CHUNK = 16 << 10  # gzip writes its output in blocks of this order: an archive is seen half written


@dataclass(frozen=True)
class Rotation:
    """A set of logrotate directives (see the module docstring)."""

    copytruncate: bool = False
    compress: bool = False
    delaycompress: bool = False
    dateext: bool = False
    dateformat: str = "-%Y%m%d"
    extension: str = ""

    @classmethod
    def parse(cls, text: str) -> Rotation:
        """Directives as logrotate's configuration writes them, separated by blanks or commas:
        ``rename``, ``copytruncate``, ``compress``, ``delaycompress``, ``dateext``,
        ``dateformat FORMAT``, ``extension EXT``. Raises ``ValueError`` naming what is wrong."""
        words = text.replace(",", " ").split()
        flags: dict[str, Any] = {}
        i = 0
        while i < len(words):
            word = words[i]
            if word not in DIRECTIVES:
                raise ValueError(f"unknown rotation directive {word!r} (known: {', '.join(DIRECTIVES)})")
            if word in ("dateformat", "extension"):
                if i + 1 >= len(words):
                    raise ValueError(f"rotation directive {word} needs a value")
                flags[word] = words[i + 1]
                i += 2
                continue
            if word != "rename":
                flags[word] = True
            i += 1
        rotation = cls(**flags)
        bad = [f for f in re.findall(r"%(.)", rotation.dateformat) if f not in _DATE_FIELDS]
        if bad:
            raise ValueError(f"dateformat {rotation.dateformat!r}: only %{' %'.join(_DATE_FIELDS)} are allowed, not %{bad[0]}")
        if rotation.delaycompress and not rotation.compress:
            raise ValueError("delaycompress needs compress")
        return rotation

    def rotate(self, path: Path, now: datetime) -> Path | None:
        """Rotate the closed file ``path`` (the caller creates it anew unless copy-truncated); return
        the rotated file's name, or None when the rotation was skipped (its dated name is taken)."""
        base, ext = self._base(path)
        if self.dateext:
            final = path.with_name(base + _strftime(self.dateformat, now) + ext)
            if final.exists() or _gz(final).exists():
                return None
        if self.delaycompress:
            for older in self._uncompressed(path):
                compress(older)
        if not self.dateext:
            final = path.with_name(f"{base}.1{ext}")
            _shift(path, base, ext + (".gz" if self.compress else ""))
        if self.copytruncate:
            with open(path, "rb") as src, open(final, "wb") as dst:
                shutil.copyfileobj(src, dst)
            with open(path, "r+b") as f:
                f.truncate(0)
        else:
            os.replace(path, final)
        return final

    def after_create(self, rotated: Path) -> None:
        """What logrotate does once the new file exists (after ``postrotate``): compress."""
        if self.compress and not self.delaycompress:
            compress(rotated)

    def _base(self, path: Path) -> tuple[str, str]:
        if self.extension and path.name.endswith(self.extension) and path.name != self.extension:
            return path.name[: -len(self.extension)], self.extension
        return path.name, ""

    def _uncompressed(self, path: Path) -> list[Path]:
        """Rotated files not compressed yet (with ``delaycompress``: last time's)."""
        base, ext = self._base(path)
        if not self.dateext:
            first = path.with_name(f"{base}.1{ext}")
            return [first] if first.exists() else []
        stamp = "".join(
            _DATE_FIELDS.get(part[1:], re.escape(part[1:])) if part.startswith("%") else re.escape(part)
            for part in re.findall(r"%.|[^%]+", self.dateformat)
        )
        dated = re.compile(re.escape(base) + stamp + re.escape(ext) + r"\Z")
        return sorted(p for p in path.parent.iterdir() if dated.match(p.name) and p != path)


def compress(path: Path) -> Path:
    """``path`` gzipped into ``path.gz`` as logrotate does it: the archive is created under its
    final name and written as gzip streams it out, then given the original's times; then the
    original is deleted."""
    target = _gz(path)
    st = os.stat(path)
    packer = zlib.compressobj(6, zlib.DEFLATED, 31)  # 31: the gzip container
    fd = os.open(target, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
    try:
        with open(path, "rb") as src:
            while chunk := src.read(GZIP_CHUNK):
                os.write(fd, packer.compress(chunk))
        os.write(fd, packer.flush())
    finally:
        os.close(fd)
    os.utime(target, ns=(st.st_atime_ns, st.st_mtime_ns))
    path.unlink()
    return target


def _gz(path: Path) -> Path:
    return path.with_name(path.name + ".gz")


def _shift(path: Path, base: str, suffix: str) -> None:
    """Make room for a new ``.1``: ``base.1SUFFIX`` → ``base.2SUFFIX`` …, oldest first."""
    n = 1
    while path.with_name(f"{base}.{n}{suffix}").exists():
        n += 1
    for k in range(n, 1, -1):
        os.replace(path.with_name(f"{base}.{k - 1}{suffix}"), path.with_name(f"{base}.{k}{suffix}"))


def _strftime(fmt: str, now: datetime) -> str:
    """``fmt`` with logrotate's date fields (``%s``: seconds since the epoch)."""
    return re.sub(r"%(.)", lambda m: str(int(now.timestamp())) if m.group(1) == "s" else now.strftime("%" + m.group(1)), fmt)
