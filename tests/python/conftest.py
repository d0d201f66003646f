# Shared set-up of the Python package's tests (run by ctest: tests/CMakeLists.txt sets
# MJM_EXE, MJM_SOURCE_DIR and PYTHONPATH to the build's package).
import importlib.util
import os
import subprocess

import pytest

SOURCE = os.environ.get("MJM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
MJM_EXE = os.environ.get("MJM_EXE", os.path.join(SOURCE, "build", "bin", "mjm"))


def case_path(*parts):
    return os.path.join(SOURCE, "cases", *parts)


def mjm_command(*args, check=True):
    """Runs the mjm executable; returns (exit code, stdout, stderr)."""
    p = subprocess.run([MJM_EXE, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"mjm {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def read_csv_text(path):
    with open(path) as f:
        return f.read()


@pytest.fixture
def tmp(tmp_path):
    return str(tmp_path)


def script_module(name):
    """scripts/NAME.py loaded as a module (its main guarded), for tests of a script's functions."""
    spec = importlib.util.spec_from_file_location(name, os.path.join(SOURCE, "scripts", name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
