"""The cost of a control step called from Python against the same step timed inside Rust.

For each case one controller is stepped at the same q and targets: `Controller.bench_step`
times the Rust step alone (`TrackingController::step_tasks`, `Instant` around each call), and
Python times `step_command(..., out=...)` and `step(...)` with `time.perf_counter_ns` around
each call (minus the cost of timing an empty call). Medians over 20,000 calls per round, three
rounds; the overhead is the Python median minus the Rust median of the same round.

    python3 benches/python/step_overhead.py
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np

import nullspace

ROOT = Path(__file__).resolve().parents[2]
CALLS = 20_000


def median_ns(call, calls: int = CALLS) -> float:
    samples = []
    for _ in range(calls):
        start = time.perf_counter_ns()
        call()
        samples.append(time.perf_counter_ns() - start)
    return statistics.median(samples)


def cases():
    experiment1 = nullspace.Scenario.load(ROOT / "robots/akasha/experiment1.toml")
    q = np.array(experiment1.q0)
    yield ("AKASHA experiment 1, closed form, position target (3,)", experiment1.controller(), q,
           [np.array([0.7, 0.1, 0.4])])
    yield ("AKASHA experiment 1, closed form, target pair (2, 4, 4)", experiment1.controller(), q,
           experiment1.targets(1.0))
    panda = nullspace.Robot.load(ROOT / "robots/omni-panda/omni_panda.urdf",
                                 base_link="panda_link0", tip_link="panda_flange")
    ready = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    target = panda.pose(ready)
    target[:3, 3] += [0.05, -0.05, 0.05]
    for solver in ("pseudo-inverse", "qp"):
        controller = nullspace.Controller(
            panda, [{"name": "hand", "kind": "pose", "frame": "panda_flange", "gains": [0.9]}],
            period=0.01, solver=solver)
        yield (f"Panda 7 joints, pose task, {solver}, 4 x 4 target", controller, ready, [target])


def main() -> None:
    clock = median_ns(lambda: None)
    print("| case | Rust step (ns) | `step_command` from Python (ns) | overhead | `step` with report (ns) | overhead |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, controller, q, targets in cases():
        out = np.zeros(controller.nv)
        rows = []
        for _ in range(3):
            rust = statistics.median(controller.bench_step(q, targets, CALLS))
            command = median_ns(lambda: controller.step_command(q, targets, out=out)) - clock
            report = median_ns(lambda: controller.step(q, targets)) - clock
            rows.append((rust, command, report))
        rust, command, report = (statistics.median(r[i] for r in rows) for i in range(3))
        print(f"| {name} | {rust:.0f} | {command:.0f} | +{command - rust:.0f} | {report:.0f} | "
              f"+{report - rust:.0f} |")


if __name__ == "__main__":
    main()
