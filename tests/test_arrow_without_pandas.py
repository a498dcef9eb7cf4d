"""pmwatch's own calls into pyarrow do not import pandas (0.3 s and about 50 MB a process);
a plugin's do, and so does its own ``import pandas``."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytest.importorskip("pandas")  # without pandas there is nothing to keep out

SCRIPT = """
import sys
from pmwatch import arrow_without_pandas
arrow_without_pandas.install()
from pmwatch.tables import SCHEMAS, rows_to_table
from pmwatch.store.segments import read_table, seal_table
from pathlib import Path
table = rows_to_table("problems", "1", [{"kind": "k", "file": "f", "offset": 1, "message": "m"}])
seal_table(Path(sys.argv[1]), table, "zstd")
read_table(Path(sys.argv[1]))
print("after pmwatch", "pandas" in sys.modules)
import pyarrow as pa
pa.table({"a": [1, 2]}).to_pandas()  # a plugin's call: pandas is there for it
print("after a plugin", "pandas" in sys.modules)
"""


def test_pandas_is_imported_for_a_plugin_but_not_for_pmwatch(tmp_path):
    result = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path / "t.arrow")], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split("\n")[:2] == ["after pmwatch False", "after a plugin True"]


def test_the_console_script_does_not_import_pandas(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    script = (
        "import sys, atexit; atexit.register(lambda: print('pandas' in sys.modules)); "
        "from pmwatch.cli import main; main(sys.argv[1:])"
    )
    sample = __import__("pathlib").Path(__file__).parents[1] / "sample_logs"
    result = subprocess.run(
        [sys.executable, "-c", script, str(sample), "--once", "--store", str(tmp_path / "store")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.stdout.strip().splitlines()[-1] == "False", result.stdout + result.stderr
