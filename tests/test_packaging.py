"""What a user installs: every file pmwatch reads at run time is declared, read one way, and inside
the built sdist and wheel; a missing one is a clear error, not a traceback."""

from __future__ import annotations

import ast
import json
import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

import pmwatch
from pmwatch import package_files
from pmwatch.errors import PmwatchError

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "pmwatch"
C_SOURCES = {"parse/_scan.c", "index/_features.c"}  # compiled by setup.py, not read at run time
# for a user's type checker, not read at run time: the marker and the compiled modules' stubs
TYPE_FILES = {"py.typed"} | {p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.pyi")}
# Modules allowed to name their own file: the reading process puts this pmwatch on its child's path.
OWN_PATH_USERS = {"parse/second_process.py"}


def _package_tree() -> set[str]:
    """Every file of the source package, relative to it, but Python sources and build products."""
    return {
        p.relative_to(PACKAGE).as_posix()
        for p in PACKAGE.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts and p.suffix not in {".py", ".so", ".pyd"}
    }


def test_every_non_python_file_of_the_package_is_declared():
    assert package_files.FILES, "nothing declared"
    assert _package_tree() == set(package_files.FILES) | C_SOURCES | TYPE_FILES, (
        "a file in pmwatch/ is not in package_files.FILES (or a declared one is gone): declare it, and it ships"
    )


def test_every_compiled_module_has_its_stub():
    """A type checker reads what a C module offers from the stub beside its source (it cannot read
    the module), so a user's checker and pmwatch's own see the same functions with or without it."""
    assert {c.removesuffix(".c") + ".pyi" for c in C_SOURCES} <= TYPE_FILES


def test_package_files_are_read_only_through_package_files():
    """No module finds a package file its own way (a path beside ``__file__``, importlib.resources,
    Textual's CSS_PATH): those are the reads a packaging change silently breaks."""
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).as_posix()
        if rel == "package_files.py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.ImportFrom)
                and node.module in {"importlib", "importlib.resources"}
                and (node.module == "importlib.resources" or any(a.name == "resources" for a in node.names))
            ):
                offenders.append(f"{rel}:{node.lineno} imports importlib.resources")
            elif isinstance(node, ast.Import) and any(a.name.startswith("importlib.resources") for a in node.names):
                offenders.append(f"{rel}:{node.lineno} imports importlib.resources")
            elif isinstance(node, ast.Name) and node.id in {"CSS_PATH", "DEFAULT_CSS_PATH"}:
                offenders.append(f"{rel}:{node.lineno} sets {node.id}")
            elif isinstance(node, ast.Name) and node.id == "__file__" and rel not in OWN_PATH_USERS:
                offenders.append(f"{rel}:{node.lineno} uses __file__")
    assert not offenders, offenders


def test_every_declared_file_reads():
    for name in package_files.FILES:
        assert package_files.read_text(name).strip(), name
    json.loads(package_files.read_text("report.schema.json"))


def test_a_missing_package_file_is_one_clear_error(monkeypatch):
    monkeypatch.setitem(package_files.FILES, "ui/gone.tcss", "a stylesheet that is not there")
    with pytest.raises(PmwatchError, match=r"installation is incomplete: pmwatch/ui/gone\.tcss .*reinstall pmwatch"):
        package_files.read_text("ui/gone.tcss")
    with pytest.raises(ValueError, match="not one of pmwatch's package files"):
        package_files.read_text("undeclared.txt")


def _clone_files() -> list[str]:
    """The files a fresh clone of this checkout has (tracked, or new and not ignored): build
    products left in the checkout (``*.egg-info/SOURCES.txt`` above all) would hide a file that
    the package data does not name."""
    run = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=ROOT,
        capture_output=True,
        timeout=60,
        check=True,
    )
    return [name for name in run.stdout.decode().split("\0") if name and (ROOT / name).is_file()]


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> tuple[Path, Path]:
    """The sdist, and the wheel built from that sdist, as ``pip install .`` on a fresh clone and
    PyPI users get them."""
    clone, out = tmp_path_factory.mktemp("clone"), tmp_path_factory.mktemp("dist")
    for name in _clone_files():
        if name.startswith(("pmwatch/", "setup.py", "pyproject.toml", "README.md")):
            (clone / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, clone / name)
    subprocess.run(
        [sys.executable, "-m", "build", "--no-isolation", "--outdir", str(out), str(clone)],
        check=True,
        capture_output=True,
        timeout=600,
    )
    (sdist,), (wheel,) = out.glob("*.tar.gz"), out.glob("*.whl")
    return sdist, wheel


def test_the_wheel_holds_every_run_time_file(built, tmp_path):
    _, wheel = built
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = {f"pmwatch/{f}" for f in [*package_files.FILES, *TYPE_FILES]} - names
    assert not missing, f"not in the wheel: {sorted(missing)}"
    # and each is read through importlib.resources from the wheel's own layout, not this checkout
    zipfile.ZipFile(wheel).extractall(tmp_path)
    probe = (
        "import pmwatch, pmwatch.package_files as f; print(pmwatch.__file__); "
        "print(sum(len(f.read_text(n)) > 0 for n in f.FILES))"
    )
    run = subprocess.run(
        [sys.executable, "-I", "-c", f"import sys; sys.path.insert(0, {str(tmp_path)!r}); {probe}"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=60,
    )
    assert run.returncode == 0, run.stderr
    where, count = run.stdout.split()
    assert Path(where).is_relative_to(tmp_path) and int(count) == len(package_files.FILES)


def test_the_sdist_holds_every_run_time_file_and_the_c_sources(built):
    sdist, _ = built
    with tarfile.open(sdist) as tar:
        names = {n.partition("/")[2] for n in tar.getnames()}
    wanted = {f"pmwatch/{f}" for f in [*package_files.FILES, *C_SOURCES, *TYPE_FILES]} | {
        "setup.py",
        "pyproject.toml",
        "README.md",
    }
    assert not wanted - names, f"not in the sdist: {sorted(wanted - names)}"


def test_the_wheel_is_this_version(built):
    _, wheel = built
    assert wheel.name.startswith(f"pmwatch-{pmwatch.__version__}-")


def test_an_install_without_its_stylesheet_says_so_in_one_line(built, tmp_path):
    """The bug this file exists for: the UI of an install without its stylesheet exits 3 with one
    line that says what is missing, not 0 after a Textual traceback."""
    _, wheel = built
    zipfile.ZipFile(wheel).extractall(tmp_path / "site")
    (tmp_path / "site" / "pmwatch" / "ui" / "pmwatch.tcss").unlink()
    code = (
        f"import sys; sys.path.insert(0, {str(tmp_path / 'site')!r}); from pmwatch.cli import main; "
        f"sys.exit(main([{str(ROOT / 'sample_logs')!r}, '--store', {str(tmp_path / 'store')!r}]))"
    )
    run = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert run.returncode == 3 and run.stderr.count("\n") == 1, run.stderr
    assert run.stderr.startswith(
        "pmwatch: this pmwatch installation is incomplete: pmwatch/ui/pmwatch.tcss (the live UI's stylesheet)"
    )
    assert run.stderr.rstrip().endswith("reinstall pmwatch")
