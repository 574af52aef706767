"""The type stubs describe the native module as it is (mypy's stubtest: every class, method,
property and signature), and a program written against them type-checks under `--strict`."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ALLOWLIST = ROOT / "crates/nullspace-py/stubtest-allowlist.txt"


def mypy_available() -> None:
    pytest.importorskip("mypy", reason="mypy is not installed: pip install mypy")


def test_the_stubs_match_the_native_module() -> None:
    mypy_available()
    run = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "nullspace._core", "--allowlist", str(ALLOWLIST)],
        capture_output=True, text=True, cwd=ROOT / "tests")
    assert run.returncode == 0, run.stdout + run.stderr


@pytest.mark.parametrize("program", ["examples/python/quickstart.py",
                                     "crates/nullspace-py/python/nullspace/sweep.py"])
def test_programs_type_check_against_the_stubs(program: str) -> None:
    mypy_available()
    run = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(ROOT / program)],
        capture_output=True, text=True, cwd=ROOT / "tests")
    assert run.returncode == 0, run.stdout + run.stderr


def test_every_public_item_has_a_docstring() -> None:
    import nullspace

    missing = []
    for name in nullspace.__all__:
        item = getattr(nullspace, name)
        if isinstance(item, str):
            continue
        if not (item.__doc__ or "").strip():
            missing.append(name)
        for attribute, value in vars(item).items() if isinstance(item, type) else []:
            if attribute.startswith("_") or not callable(value) and not hasattr(value, "__get__"):
                continue
            if not (getattr(value, "__doc__", None) or "").strip():
                missing.append(f"{name}.{attribute}")
    assert not missing, f"no docstring: {missing}"
