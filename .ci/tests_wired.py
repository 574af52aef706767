#!/usr/bin/env python3
"""Fail if a test under the root tests/ folder is declared by no package, so it would never run.

Cargo does not discover the root tests/ on its own (the root package has `autotests = false`;
tests/README.md says why): each file is a `[[test]]` of the package it drives. A new file
that nobody declares compiles nowhere and fails nowhere. This check lists the targets cargo
knows (`cargo metadata --no-deps`) and requires every tests/*.rs and tests/*/main.rs to be the
source of a test target, unless it is a module of one (a declared test says `mod NAME;`, as
the tests do with support.rs).

Usage: python3 .ci/tests_wired.py     (from anywhere; Python 3 standard library only)
Exit status: 0 when every test is declared, 1 when one is not, 2 when cargo fails.
"""

import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TESTS = ROOT / "tests"


def declared_tests():
    try:
        result = subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--no-deps", "--locked"],
            check=True,
            stdout=subprocess.PIPE,
            cwd=ROOT,
        )
    except (OSError, subprocess.CalledProcessError) as error:
        print(f"tests_wired: cargo metadata failed: {error}", file=sys.stderr)
        sys.exit(2)
    declared = {}
    for package in json.loads(result.stdout)["packages"]:
        for target in package["targets"]:
            if "test" in target["kind"]:
                declared[Path(target["src_path"]).resolve()] = f"{package['name']}:{target['name']}"
    return declared


def main():
    declared = declared_tests()
    candidates = sorted(TESTS.glob("*.rs")) + sorted(TESTS.glob("*/main.rs"))
    ours = [path.resolve() for path in candidates]
    tests = [path for path in ours if path in declared]
    # A file that a declared test includes with `mod NAME;` is a shared module, not a test.
    mod_line = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;", re.MULTILINE)
    modules = set()
    for path in tests:
        modules.update(mod_line.findall(path.read_text(encoding="utf-8")))
    missing = [
        path for path in ours
        if path not in declared and not (path.name != "main.rs" and path.stem in modules)
    ]
    if missing:
        print(f"tests_wired: {len(missing)} file(s) under tests/ are declared by no [[test]]:")
        for path in missing:
            print(f"  {path.relative_to(ROOT)}")
        print("Declare each in the Cargo.toml of the package it drives (see tests/README.md),")
        print("or, if it is a shared module, include it with `mod NAME;` from a test.")
        return 1
    shared = sorted(p.name for p in ours if p not in declared)
    print(
        f"tests_wired: all {len(tests)} tests under tests/ are declared"
        f" ({', '.join(sorted({declared[p].split(':')[0] for p in tests}))});"
        f" shared modules: {', '.join(shared) or 'none'}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
