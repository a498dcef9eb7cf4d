"""The files pmwatch reads from its own installation, and the one way to read them.

Every non-Python file that pmwatch opens at run time is listed in :data:`FILES` and read through
:func:`read_text`, which finds it with :mod:`importlib.resources` (so it works from a wheel, an
sdist, a zip or a checkout alike). The packaging tests check that every file listed here is inside
the built wheel and sdist, and that no other module reads package files its own way."""

from __future__ import annotations

from importlib import resources

from pmwatch.errors import PmwatchError

FILES: dict[str, str] = {
    "defaults.toml": "every configuration setting with its default",
    "report.schema.json": "the JSON Schema of the --once --json document",
    "ui/pmwatch.tcss": "the live UI's stylesheet",
}


def read_text(name: str) -> str:
    """The text of the package file ``name`` (a key of :data:`FILES`).

    A file missing from the installation is a :class:`PmwatchError` that says so and how to mend
    it, not a traceback."""
    if name not in FILES:
        raise ValueError(f"{name!r} is not one of pmwatch's package files ({', '.join(FILES)})")
    resource = resources.files("pmwatch").joinpath(*name.split("/"))
    try:
        return resource.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise PmwatchError(
            f"this pmwatch installation is incomplete: pmwatch/{name} ({FILES[name]}) cannot be read "
            f"({exc.strerror if isinstance(exc, OSError) and exc.strerror else exc}); reinstall pmwatch"
        ) from None
