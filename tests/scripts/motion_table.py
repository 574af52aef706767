#!/usr/bin/env python3
"""Prints docs/motion.md's before/after table: every shipped scenario with both solvers.

"before" is the behaviour the motion issue started from, rerun with the options that keep it:
the QP's slack-penalised levels (`qp.formulation = "penalised"`), each platform avoidance's
side re-decided every step and switched at once (`side_hysteresis = 0`, `side_switch_time =
0`), each repulsion pushing at the closest points (`witness_spread = 0`), and no
acceleration or jerk limits but
the TIAGo-like base's (`[limits.acceleration]` with only its base, `[limits.jerk] enabled =
false`). "after" is every default. The closed form has no levels and no limits, so its rows
differ only through the avoidance and its reports.

    cargo build --release -p nullspace-cli
    python3 tests/scripts/motion_table.py [target/release/nullspace]

Columns: reversals, oscillations, the worst input's largest acceleration, that over its limit
(where the robot declares one), the worst RMS jerk, the tracking error after settling (m), the
position-limit violations (samples) and the smallest clearance (m), from each run's
summary.json.
"""

import json
import pathlib
import subprocess
import sys
import tempfile
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOLVERS = [("pseudo-inverse", "closed form"), ("qp", "QP")]
# The acceleration limits a robot had before the issue (the TIAGo-like base's).
BEFORE_ACCELERATION = {"tiago-like": "{u = 1.0, w = 2.0}"}


def before_sets(scenario: pathlib.Path) -> list[str]:
    spec = tomllib.loads(scenario.read_text())
    sets = ['qp.formulation="penalised"', "limits.jerk={enabled=false}"]
    robot = scenario.parent.name
    sets.append(f"limits.acceleration={BEFORE_ACCELERATION.get(robot, '{enabled=false}')}")
    # The self-collision guard a robot with self-collision pairs gets by default came later.
    if robot == "tiago-like" and "self-collision-damper" not in spec.get("limits", {}):
        sets.append("limits.self-collision-damper={enabled=false}")
    for i, objective in enumerate(spec.get("objectives", [])):
        if objective.get("kind") == "platform-avoidance":
            sets.append(f"objectives.{i}.side_hysteresis=0")
            sets.append(f"objectives.{i}.side_switch_time=0")
        if objective.get("kind") in ("body-repulsion", "self-repulsion"):
            sets.append(f"objectives.{i}.witness_spread=0")
    return sets


def run(binary: str, scenario: pathlib.Path, solver: str, sets: list[str]) -> dict:
    with tempfile.TemporaryDirectory() as out:
        command = [binary, "run", str(scenario), "--solver", solver, "--no-plots", "--out", out]
        for s in sets:
            command += ["--set", s]
        subprocess.run(command, check=True, capture_output=True)
        return json.loads((pathlib.Path(out) / "summary.json").read_text())


def row(name: str, label: str, summary: dict) -> str:
    worst = summary["smoothness"]["worst"]
    acceleration = worst["max_acceleration"]
    share = worst.get("max_acceleration_share")
    clearance = summary.get("clearance")
    minimum = clearance.get("min") if isinstance(clearance, dict) else None
    clearance = "—" if minimum is None else f"{minimum:.4f}"
    settled = summary["tracking_error"]["max_after_settling"]
    return (
        f"| {name} | {label} | {worst['reversals']} | {worst['oscillations']} | "
        f"{acceleration['value']:.3g} ({acceleration['input']}) | "
        f"{'—' if share is None else f'{share:.2f}'} | {worst['rms_jerk']['value']:.3g} | "
        f"{settled:.4g} | {summary['limits']['position_violations']} | {clearance} |"
    )


def main() -> None:
    binary = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target/release/nullspace")
    print(
        "| scenario | solver | reversals | oscillations | acceleration max | over its limit "
        "| jerk rms max | error after settling | position violations | clearance min |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    scenarios = sorted(
        p for p in (ROOT / "robots").glob("*/*.toml") if p.name != "robot.toml"
    )
    for scenario in scenarios:
        name = f"{scenario.parent.name}/{scenario.stem}"
        for solver, label in SOLVERS:
            before = run(binary, scenario, solver, before_sets(scenario))
            after = run(binary, scenario, solver, [])
            print(row(name, f"{label}, before", before), flush=True)
            print(row(name, f"{label}, after", after), flush=True)


if __name__ == "__main__":
    main()
