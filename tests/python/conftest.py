"""Shared fixtures of the Python tests: the repository root and the `nullspace` command line."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `nullspace` binary to compare against: $NULLSPACE_CLI, else the workspace's build
    (debug, as `cargo test --workspace` leaves it, or release), else built here."""
    given = os.environ.get("NULLSPACE_CLI")
    if given:
        return Path(given)
    for profile in ("debug", "release"):
        candidate = ROOT / "target" / profile / "nullspace"
        if candidate.is_file():
            return candidate
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no `nullspace` binary and no cargo to build it (set NULLSPACE_CLI)")
    subprocess.run([cargo, "build", "--quiet", "-p", "nullspace-cli"], cwd=ROOT, check=True)
    return ROOT / "target" / "debug" / "nullspace"
