"""Run pmwatch as ``python -m pmwatch``."""

from pmwatch.cli import entry

entry()
