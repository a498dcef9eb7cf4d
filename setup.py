"""The compiled part of pmwatch: the bulk reader's byte scanner (``pmwatch/parse/_scan.c``).

Optional: without a C compiler the install goes on, and pmwatch reads with numpy and Arrow
instead (the same results, more slowly; see docs/performance.md)."""

from setuptools import Extension, setup

setup(ext_modules=[Extension("pmwatch.parse._scan", ["pmwatch/parse/_scan.c"], optional=True)])
