#!/usr/bin/env python3
"""Fail if a package in the workspace's dependency graph is not under a permissive licence.

The policy is docs/design.md section 9: the library is embedded in other people's products, so
every dependency (normal, build and dev, for every target platform) must be usable under a
permissive licence. A package's SPDX `license` expression passes when it can be satisfied by
the ALLOWED licences below: `A OR B` needs one side, `A AND B` needs both, `A WITH exception`
passes when `A` does (an exception only adds permissions) or the pair is listed as a whole.
Crates' legacy `/` separator means OR. Workspace members must be exactly `MIT OR Apache-2.0`.

A package with no `license` field must ship a `license_file` and be listed in NO_SPDX with the
reason it is acceptable; otherwise it fails too.

Usage:
    python3 .ci/licences.py                    # runs cargo metadata --format-version 1 --locked
    python3 .ci/licences.py --metadata FILE    # reads that JSON instead (- for stdin)
    python3 .ci/licences.py --self-test        # checks the expression logic and the graph walk

Exit status: 0 when every package passes, 1 when one does not (each is named with its version
and licence), 2 on a usage or cargo error. Python 3 standard library only.
"""

import argparse
import json
import subprocess
import sys
from collections import Counter

# Permissive licences (SPDX identifiers), matched case-insensitively.
ALLOWED = {
    "MIT",
    "MIT-0",
    "Apache-2.0",
    "BSD-2-Clause",
    "BSD-3-Clause",
    "Zlib",
    "ISC",
    "Unicode-3.0",
    "Unicode-DFS-2016",
    "BSL-1.0",
    "CC0-1.0",
    "0BSD",
    "Unlicense",
    # Font licences that allow redistribution, embedded or bundled.
    "OFL-1.1",
    "Bitstream-Vera",
}
# `licence WITH exception` pairs allowed as a whole (any exception on an allowed licence passes).
ALLOWED_WITH = {
    ("Apache-2.0", "LLVM-exception"),
}
# The workspace's own packages.
WORKSPACE_LICENCE = "MIT OR Apache-2.0"
# Packages without an SPDX `license` (they must carry a `license_file`), with the reason they
# are acceptable. Keyed by package name; keep the reason specific (which licence, checked when).
NO_SPDX = {}

_ALLOWED = {name.lower() for name in ALLOWED}
_ALLOWED_WITH = {(a.lower(), e.lower()) for a, e in ALLOWED_WITH}


class ExpressionError(ValueError):
    pass


def _tokens(expression):
    out = []
    for word in expression.replace("(", " ( ").replace(")", " ) ").replace("/", " OR ").split():
        upper = word.upper()
        out.append(upper if upper in ("AND", "OR", "WITH") else word)
    return out


def parse(expression):
    """Parse an SPDX expression into nested tuples: ("or", a, b), ("and", a, b),
    ("with", licence, exception) or ("id", licence). WITH binds tighter than AND, AND than OR."""
    tokens = _tokens(expression)
    position = 0

    def peek():
        return tokens[position] if position < len(tokens) else None

    def take():
        nonlocal position
        token = peek()
        if token is None:
            raise ExpressionError("unexpected end")
        position += 1
        return token

    def identifier():
        token = take()
        if token in ("AND", "OR", "WITH", "(", ")"):
            raise ExpressionError(f"expected a licence, found {token!r}")
        return token

    def primary():
        if peek() == "(":
            take()
            inner = disjunction()
            if take() != ")":
                raise ExpressionError("missing )")
            return inner
        node = ("id", identifier())
        if peek() == "WITH":
            take()
            node = ("with", node[1], identifier())
        return node

    def conjunction():
        node = primary()
        while peek() == "AND":
            take()
            node = ("and", node, primary())
        return node

    def disjunction():
        node = conjunction()
        while peek() == "OR":
            take()
            node = ("or", node, conjunction())
        return node

    if not tokens:
        raise ExpressionError("empty expression")
    tree = disjunction()
    if peek() is not None:
        raise ExpressionError(f"unexpected {peek()!r}")
    return tree


def _licence_allowed(identifier):
    name = identifier.lower()
    # `X+` means X or any later version: fine when X is.
    return name in _ALLOWED or (name.endswith("+") and name[:-1] in _ALLOWED)


def satisfiable(tree):
    kind = tree[0]
    if kind == "id":
        return _licence_allowed(tree[1])
    if kind == "with":
        return _licence_allowed(tree[1]) or (tree[1].lower(), tree[2].lower()) in _ALLOWED_WITH
    if kind == "or":
        return satisfiable(tree[1]) or satisfiable(tree[2])
    return satisfiable(tree[1]) and satisfiable(tree[2])


def expression_ok(expression):
    """True when the expression is satisfiable by the allowed licences; raises on bad syntax."""
    return satisfiable(parse(expression))


def reachable(metadata):
    """Package ids reachable from the workspace members through normal, build and dev edges."""
    nodes = {node["id"]: node for node in metadata["resolve"]["nodes"]}
    seen = set()
    todo = list(metadata["workspace_members"])
    while todo:
        package = todo.pop()
        if package in seen:
            continue
        seen.add(package)
        for dep in nodes.get(package, {}).get("deps", []):
            # dep_kinds lists each way the edge is used (kind null = normal, "build", "dev").
            todo.append(dep["pkg"])
    return seen


def check(metadata):
    """Return (problems, packages checked, licence tally) for a `cargo metadata` document."""
    members = set(metadata["workspace_members"])
    wanted = reachable(metadata)
    problems = []
    tally = Counter()
    checked = 0
    for package in sorted(metadata["packages"], key=lambda p: (p["name"], p["version"])):
        if package["id"] not in wanted:
            continue
        checked += 1
        name, version, licence = package["name"], package["version"], package.get("license")
        label = f"{name} {version}"
        if package["id"] in members:
            if licence != WORKSPACE_LICENCE:
                problems.append(f"{label}: {licence!r} (workspace members are {WORKSPACE_LICENCE!r})")
            tally["workspace: " + str(licence)] += 1
            continue
        if licence is None:
            if not package.get("license_file"):
                problems.append(f"{label}: no licence at all (neither license nor license_file)")
            elif name not in NO_SPDX:
                problems.append(
                    f"{label}: no SPDX licence, only license_file {package['license_file']!r}"
                    " (read it; if permissive, list the package in NO_SPDX with the reason)"
                )
            else:
                tally[f"license_file ({NO_SPDX[name]})"] += 1
            continue
        try:
            ok = expression_ok(licence)
        except ExpressionError as error:
            problems.append(f"{label}: {licence!r} is not a valid SPDX expression ({error})")
            continue
        if not ok:
            problems.append(f"{label}: {licence!r} (no way to use it under the permissive list)")
        tally[licence] += 1
    return problems, checked, tally


def cargo_metadata():
    try:
        result = subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--locked"],
            check=True,
            stdout=subprocess.PIPE,
        )
    except (OSError, subprocess.CalledProcessError) as error:
        print(f"licences: cargo metadata failed: {error}", file=sys.stderr)
        sys.exit(2)
    return json.loads(result.stdout)


EXPRESSION_CASES = [
    ("MIT", True),
    ("MIT OR GPL-3.0", True),
    ("GPL-3.0 OR MIT", True),
    ("MIT AND GPL-3.0", False),
    ("AGPL-3.0", False),
    ("AGPL-3.0-only", False),
    ("LGPL-2.1-or-later", False),
    ("MIT OR Apache-2.0 OR LGPL-2.1-or-later", True),
    ("(MIT OR Apache-2.0) AND Unicode-3.0", True),
    ("(MIT OR GPL-3.0) AND (Apache-2.0 OR AGPL-3.0)", True),
    ("(MIT OR Apache-2.0) AND GPL-2.0", False),
    ("MIT AND Apache-2.0 OR GPL-3.0", True),  # AND binds tighter: (MIT AND Apache-2.0) OR GPL
    ("GPL-3.0 OR MIT AND MPL-2.0", False),  # GPL-3.0 OR (MIT AND MPL-2.0)
    ("MIT/Apache-2.0", True),
    ("Apache-2.0 / MIT", True),
    ("MIT/GPL-3.0", True),  # the legacy slash is OR
    ("GPL-3.0/AGPL-3.0", False),
    ("Apache-2.0 WITH LLVM-exception", True),
    ("Apache-2.0 WITH LLVM-exception OR Apache-2.0 OR MIT", True),
    ("GPL-2.0 WITH Classpath-exception-2.0", False),
    ("GPL-2.0 WITH LLVM-exception", False),
    ("mit or apache-2.0", True),
    ("Apache-2.0+", True),
    ("GPL-2.0+", False),
    ("OFL-1.1", True),
    ("Bitstream-Vera AND OFL-1.1", True),
    ("Unicode-DFS-2016 AND MIT", True),
    ("MPL-2.0", False),
    ("SSPL-1.0", False),
    ("BSD-4-Clause", False),
]
BAD_SYNTAX = ["", "MIT OR", "(MIT", "MIT)", "OR MIT", "MIT Apache-2.0", "WITH LLVM-exception"]


def self_test():
    failures = []
    for expression, expected in EXPRESSION_CASES:
        try:
            got = expression_ok(expression)
        except ExpressionError as error:
            got = f"error: {error}"
        if got != expected:
            failures.append(f"{expression!r}: expected {expected}, got {got}")
    for expression in BAD_SYNTAX:
        try:
            parse(expression)
            failures.append(f"{expression!r}: parsed, expected a syntax error")
        except ExpressionError:
            pass

    # The graph walk on a synthetic `cargo metadata`: every kind of edge is followed, packages
    # outside the graph are ignored, and each kind of offender is reported by name and version.
    def package(name, licence, license_file=None):
        return {
            "id": f"{name}-id",
            "name": name,
            "version": "1.0.0",
            "license": licence,
            "license_file": license_file,
        }

    def edge(name, kind):
        return {"pkg": f"{name}-id", "dep_kinds": [{"kind": kind, "target": None}]}

    packages = [
        package("ours", WORKSPACE_LICENCE),
        package("theirs", "MIT"),  # a second member with the wrong licence
        package("good", "MIT/Apache-2.0"),
        package("gpl-dev", "GPL-3.0"),
        package("agpl-build", "AGPL-3.0"),
        package("deep", "MIT AND GPL-2.0"),
        package("file-only", None, "LICENSE.txt"),
        package("nothing", None),
        package("garbled", "MIT OR"),
        package("unused", "AGPL-3.0"),
    ]
    nodes = [
        {"id": "ours-id", "deps": [edge("good", None), edge("gpl-dev", "dev"),
                                   edge("agpl-build", "build"), edge("file-only", None),
                                   edge("nothing", None), edge("garbled", None)]},
        {"id": "theirs-id", "deps": []},
        {"id": "good-id", "deps": [edge("deep", None)]},
    ] + [{"id": f"{name}-id", "deps": []}
         for name in ("gpl-dev", "agpl-build", "deep", "file-only", "nothing", "garbled", "unused")]
    metadata = {
        "packages": packages,
        "workspace_members": ["ours-id", "theirs-id"],
        "resolve": {"nodes": nodes},
    }
    problems, checked, _ = check(metadata)
    offenders = sorted(problem.split(" ")[0] for problem in problems)
    expected = ["agpl-build", "deep", "file-only", "garbled", "gpl-dev", "nothing", "theirs"]
    if offenders != expected or checked != 9:
        failures.append(f"graph: offenders {offenders} of {checked}, expected {expected} of 9")
    if not all(" 1.0.0: " in problem for problem in problems):
        failures.append(f"graph: a problem does not name the version: {problems}")
    NO_SPDX["file-only"] = "self-test"
    try:
        problems, _, _ = check(metadata)
        if any(problem.startswith("file-only ") for problem in problems):
            failures.append("graph: a package listed in NO_SPDX is still refused")
    finally:
        del NO_SPDX["file-only"]

    if failures:
        print("licences self-test FAILED:")
        for failure in failures:
            print("  " + failure)
        return 1
    print(
        f"licences self-test: {len(EXPRESSION_CASES)} expressions, {len(BAD_SYNTAX)} syntax errors"
        " and a synthetic dependency graph behave as expected"
    )
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--metadata", help="read `cargo metadata` JSON from this file (- for stdin)")
    parser.add_argument("--self-test", action="store_true", help="check the script's own logic")
    parser.add_argument("--verbose", action="store_true", help="print the licences found")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if args.metadata == "-":
        metadata = json.load(sys.stdin)
    elif args.metadata:
        with open(args.metadata, encoding="utf-8") as file:
            metadata = json.load(file)
    else:
        metadata = cargo_metadata()

    problems, checked, tally = check(metadata)
    if args.verbose:
        for licence, count in tally.most_common():
            print(f"  {count:4} {licence}")
    if problems:
        print(f"licences: {len(problems)} of {checked} packages are not under a permissive licence:")
        for problem in problems:
            print("  " + problem)
        print("Policy: docs/design.md section 9; the allowed list is in .ci/licences.py.")
        return 1
    print(f"licences: all {checked} packages in the dependency graph are under permissive licences")
    return 0


if __name__ == "__main__":
    sys.exit(main())
