#!/usr/bin/env python3
"""Per-step cost of pink and of nullspace on the same arm and target, from Python.

A benchmark, not a test: it prints Markdown tables and asserts nothing about time. The arm,
start and target are those of tests/python/test_pink.py: the Panda of
robots/omni-panda/omni_panda.urdf fixed at its root link, from its "ready" posture to the tool
pose of another posture, a 6-row pose task, period 0.01 s, matched gains (ours W = 0.9, pink's
gain 0.1). Each pass runs the closed loop from the start for `--steps-per-pass` steps (both
reach 1e-6 m and rad in about 130), and passes repeat until `--steps` steps are timed, so the
figures mix steps far from the target, where pink's QP and ours have velocity limits active,
with converged ones, as a real reach does.

Every call is timed alone with `time.perf_counter_ns` (the integration and the bookkeeping
outside the timed span unless the case says so); the tables give the median and the 99th
percentile (nearest rank). The Rust-side figures are the same step timed inside Rust (FK,
Jacobian, law, limits, solve), two ways: `Controller.bench_step` at each state of the same
closed loop, and the `solve_us` column of `Scenario.run()` on an equivalent scenario (the same
passes from the same start). `Python - Rust` is then what the binding adds (argument
conversion, borrow checks, the command array, the report), measured in one process.

    nice -n 19 python3 benches/python/pink_step.py [--steps 5000] [--steps-per-pass 400]

Needs: nullspace (built from crates/nullspace-py), pin, pin-pink and a permissive QP backend
for qpsolvers (`pip install daqp`, MIT, or `proxsuite`, BSD-2).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from importlib import metadata
from pathlib import Path

import numpy as np
import pinocchio as pin
import pink
import qpsolvers

import nullspace

REPO = Path(__file__).resolve().parents[2]
PANDA_URDF = REPO / "robots/omni-panda/omni_panda.urdf"
PANDA_BASE, PANDA_TIP = "base_link", "panda_flange"
AKASHA_URDF = REPO / "robots/akasha/akasha.urdf"
PERIOD = 0.01
W = 0.9
Q_START = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
Q_GOAL = np.array([0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.5])
# The trivial robot of the overhead table: AKASHA's 3-joint arm on a fixed base, a position
# task to a reachable point 0.13 m from the start.
AKASHA_START = np.array([0.3, 1.0, -1.2])
AKASHA_TARGET = np.array([0.45, 0.1, 0.55])


def stats(samples_us) -> tuple[int, float, float]:
    """Count, median and 99th percentile (nearest rank), in microseconds."""
    a = np.sort(np.asarray(samples_us, dtype=np.float64))
    p99 = a[min(len(a) - 1, int(np.ceil(0.99 * len(a))) - 1)]
    return len(a), float(np.median(a)), float(p99)


def pose_error(pose, target) -> tuple[float, float]:
    """Position error (m) and the angle between the two orientations (rad)."""
    return (float(np.linalg.norm(pose[:3, 3] - target[:3, 3])),
            float(np.linalg.norm(pin.log3(target[:3, :3].T @ pose[:3, :3]))))


def passes(total: int, per_pass: int):
    """The number of steps of each pass, until `total` steps."""
    while total > 0:
        yield min(per_pass, total)
        total -= per_pass


# Each case below is a function `run(n)` that runs one closed-loop pass of `n` steps from the
# start and returns ({timed part: [us per call]}, final (position, orientation) error). `main`
# runs the passes of all cases in turn (round robin), so that a change of the machine's load
# during the run affects every case alike.


def pink_case(model, target, solver):
    task = pink.tasks.FrameTask(PANDA_TIP, position_cost=1.0, orientation_cost=1.0, gain=1.0 - W)
    task.set_target(pin.SE3(target))

    def run(n):
        times = {"solve_ik": [], "integrate_inplace": [], "step": []}
        configuration = pink.Configuration(model, model.createData(), Q_START.copy())
        for _ in range(n):
            t0 = time.perf_counter_ns()
            velocity = pink.solve_ik(configuration, [task], PERIOD, solver=solver)
            t1 = time.perf_counter_ns()
            configuration.integrate_inplace(velocity, PERIOD)  # integrates, then updates FK
            t2 = time.perf_counter_ns()
            times["solve_ik"].append((t1 - t0) / 1e3)
            times["integrate_inplace"].append((t2 - t1) / 1e3)
            times["step"].append((t2 - t0) / 1e3)
        pose = configuration.get_transform_frame_to_world(PANDA_TIP).homogeneous
        return times, pose_error(pose, target)

    return run


def ours_case(robot, tasks, start, goal, solver, call, error_of):
    """`call(controller, q, out, goal) -> v` timed alone; `Robot.integrate` timed beside it."""
    controller = nullspace.Controller(robot, tasks, period=PERIOD, solver=solver)
    out = np.zeros(controller.nv)

    def run(n):
        times = {"call": [], "integrate": []}
        q = start.copy()
        for _ in range(n):
            t0 = time.perf_counter_ns()
            v = call(controller, q, out, goal)
            t1 = time.perf_counter_ns()
            q = robot.integrate(q, v, PERIOD)
            t2 = time.perf_counter_ns()
            times["call"].append((t1 - t0) / 1e3)
            times["integrate"].append((t2 - t1) / 1e3)
        return times, error_of(q)

    return run


def bench_step_case(robot, tasks, start, goal, solver, error_of):
    """`Controller.bench_step` at each state of the same closed loop: the step timed inside
    Rust, without the call from Python. A second, identical controller drives the loop, so
    the timed one sees each state once, as the Python cases' controller does."""
    timed = nullspace.Controller(robot, tasks, period=PERIOD, solver=solver)
    driver = nullspace.Controller(robot, tasks, period=PERIOD, solver=solver)
    out = np.zeros(driver.nv)

    def run(n):
        times = {"call": []}
        q = start.copy()
        for _ in range(n):
            times["call"].append(timed.bench_step(q, [goal], 1)[0] / 1e3)
            q = robot.integrate(q, driver.step_command(q, [goal], out=out), PERIOD)
        return times, error_of(q)

    return run


def rust_case(robot_path: Path, body: str, per_pass: int, solver: str, tmp: Path):
    """The `solve_us` column of `Scenario.run()`: the same step, timed inside Rust."""
    path = tmp / f"bench-{robot_path.stem}-{solver}.toml"
    path.write_text(
        # json.dumps quotes the path as a TOML basic string (backslashes and quotes escaped).
        f'name = "pink-bench"\nrobot = {json.dumps(str(robot_path))}\nperiod = {PERIOD}\n'
        f'duration = {per_pass * PERIOD}\nplant = "exact"\nsolver = "{solver}"\n{body}'
    )
    scenario = nullspace.Scenario.load(path)

    def run(n):
        result = scenario.run()
        # Row k holds the step at t = k T0; the last row's command is computed, never applied.
        summary = result.summary
        final = (summary["tracking_error"]["final"],
                 (summary.get("orientation_error") or {}).get("final", 0.0))
        return {"call": result.trajectory["solve_us"][:n].tolist()}, final

    return run


def toml_floats(values) -> list[float]:
    # Plain floats: a numpy scalar's repr (`np.float64(...)`) is not TOML.
    return [float(x) for x in values]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=5000, help="timed steps per case")
    parser.add_argument("--steps-per-pass", type=int, default=400)
    args = parser.parse_args()
    total, per_pass = args.steps, args.steps_per_pass

    available = qpsolvers.available_solvers
    qp_backend = "daqp" if "daqp" in available else "proxqp" if "proxqp" in available else None
    if qp_backend is None:
        raise SystemExit("no permissive QP backend for pink: pip install daqp (or proxsuite)")

    model = pin.buildModelFromUrdf(str(PANDA_URDF))
    data = model.createData()
    pin.framesForwardKinematics(model, data, Q_GOAL)
    target = data.oMf[model.getFrameId(PANDA_TIP)].homogeneous.copy()

    panda = nullspace.Robot.load(PANDA_URDF, base_link=PANDA_BASE, tip_link=PANDA_TIP)
    pose_task = [{"name": "tool", "kind": "pose", "frame": PANDA_TIP, "gains": [W] * 6}]
    akasha = nullspace.Robot.load(AKASHA_URDF, base_link="base_link", tip_link="tool")
    position_task = [{"name": "tool", "kind": "position", "frame": "tool", "gains": [W] * 3}]

    calls = {
        "step": lambda c, q, out, goal: c.step(q, [goal])[0],
        "step_command": lambda c, q, out, goal: c.step_command(q, [goal], out=out),
        # One array, not a list: the form a single-task controller also takes.
        "step_command, bare target": lambda c, q, out, goal: c.step_command(q, goal, out=out),
    }
    roll, pitch, yaw = toml_floats(pin.rpy.matrixToRpy(target[:3, :3]))
    x, y, z = toml_floats(target[:3, 3])
    pose_body = (
        f'tip_link = "{PANDA_TIP}"\nbase_link = "{PANDA_BASE}"\n'
        f'[task]\nkind = "pose"\ngains = [{W}]\n'
        f"[task.trajectory]\nx = {x!r}\ny = {y!r}\nz = {z!r}\n"
        f"roll = {roll!r}\npitch = {pitch!r}\nyaw = {yaw!r}\n"
        f"[initial]\nq = {toml_floats(Q_START)}\n"
    )
    ax, ay, az = toml_floats(AKASHA_TARGET)
    position_body = (
        'tip_link = "tool"\nbase_link = "base_link"\n'
        f'[task]\nkind = "position"\ngains = [{W}]\n'
        f"[task.trajectory]\nx = {ax!r}\ny = {ay!r}\nz = {az!r}\n"
        f"[initial]\nq = {toml_floats(AKASHA_START)}\n"
    )

    def panda_error(q):
        return pose_error(panda.pose(q), target)

    def akasha_error(q):
        return float(np.linalg.norm(akasha.pose(q)[:3, 3] - AKASHA_TARGET)), 0.0

    tmp = tempfile.TemporaryDirectory()
    cases = {"pink": pink_case(model, target, qp_backend)}
    groups = [("Panda pose", panda, pose_task, Q_START, target, PANDA_URDF, pose_body, panda_error,
               ("pseudo-inverse", "qp")),
              ("AKASHA arm position", akasha, position_task, AKASHA_START, AKASHA_TARGET,
               AKASHA_URDF, position_body, akasha_error, ("pseudo-inverse",))]
    for label, robot, tasks, start, goal, urdf, body, error_of, solvers in groups:
        for solver in solvers:
            for name, call in calls.items():
                cases[(label, solver, name)] = ours_case(
                    robot, tasks, start, goal, solver, call, error_of)
            if hasattr(nullspace.Controller, "bench_step"):  # in the bindings since 2026-12-16
                cases[(label, solver, "bench_step")] = bench_step_case(
                    robot, tasks, start, goal, solver, error_of)
            cases[(label, solver, "rust")] = rust_case(urdf, body, per_pass, solver, Path(tmp.name))

    samples = {}  # (case, timed part) -> [us]
    finals = {}  # case -> the final error of its first pass
    for n in passes(total, per_pass):
        for case, run in cases.items():
            times, final = run(n)
            for part, values in times.items():
                samples.setdefault((case, part), []).extend(values)
            finals.setdefault(case, final)
    tmp.cleanup()

    rows = [(f"pink `solve_ik` ({qp_backend})", samples[("pink", "solve_ik")]),
            ("pink `Configuration.integrate_inplace` (integrate + FK)",
             samples[("pink", "integrate_inplace")]),
            ("pink step: `solve_ik` + `integrate_inplace`", samples[("pink", "step")])]
    overhead = []
    for label, robot, *_, solvers in groups:
        for solver in solvers:
            rust = samples[((label, solver, "rust"), "call")]
            inside = samples.get(((label, solver, "bench_step"), "call"))
            for name in calls:
                ours = samples[((label, solver, name), "call")]
                rows.append((f"nullspace `{name}` ({label}, {solver})", ours))
                overhead.append((f"{label}, `{name}` ({solver})", stats(ours)[1],
                                 stats(inside)[1] if inside else float("nan"), stats(rust)[1]))
            if inside:
                rows.append((f"Rust step, `Controller.bench_step` ({label}, {solver})", inside))
            rows.append((f"Rust step inside `Scenario.run` ({label}, {solver})", rust))
    rows.append(("nullspace `Robot.integrate` (Panda)",
                 samples[(("Panda pose", "pseudo-inverse", "step_command"), "integrate")]))

    # Floors and a like-for-like kinematics call: one call into Rust that does nothing, and
    # the tool Jacobian from each library (both allocate their result).
    controller = nullspace.Controller(panda, pose_task, period=PERIOD)
    fid = model.getFrameId(PANDA_TIP)
    micro = {
        "a property read (`Controller.nv`): a call's floor": lambda: controller.nv,
        "`Robot.jacobian(q)` (Panda tool)": lambda: panda.jacobian(Q_START),
        "Pinocchio `computeFrameJacobian` (Panda tool, LOCAL_WORLD_ALIGNED)":
            lambda: pin.computeFrameJacobian(model, data, Q_START, fid, pin.LOCAL_WORLD_ALIGNED),
    }
    for name, call in micro.items():
        micro_samples = []
        for _ in range(total):
            t0 = time.perf_counter_ns()
            call()
            micro_samples.append((time.perf_counter_ns() - t0) / 1e3)
        rows.append((name, micro_samples))

    print(f"## pink and nullspace: one control step, Panda pose task ({total} steps per case, "
          f"passes of {per_pass})\n")
    print(f"python {platform.python_version()}, nullspace {nullspace.__version__}, "
          f"pin {metadata.version('pin')}, pin-pink {metadata.version('pin-pink')}, "
          f"qpsolvers {metadata.version('qpsolvers')}, "
          f"{qp_backend} {metadata.version(qp_backend)}; "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at the end\n")
    print("| case | calls | median us | p99 us |")
    print("|---|---:|---:|---:|")
    for case, values in rows:
        count, median, p99 = stats(values)
        print(f"| {case} | {count} | {median:.2f} | {p99:.2f} |")

    print("\n## What the binding adds (medians, us)\n")
    print("| call | from Python | Rust step (`bench_step`) | difference "
          "| Rust step (`Scenario.run`) | difference |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, python_median, inside_median, rust_median in overhead:
        print(f"| {name} | {python_median:.2f} | {inside_median:.2f} "
              f"| {python_median - inside_median:.2f} "
              f"| {rust_median:.2f} | {python_median - rust_median:.2f} |")

    print(f"\n## Final errors after the first pass of {min(per_pass, total)} steps (m, rad)\n")
    for case, (dp, dr) in finals.items():
        name = case if isinstance(case, str) else " ".join(case).replace(" rust", " (Scenario.run)")
        name = name.replace(" bench_step", " (bench_step loop)")
        print(f"- {name}: position {dp:.1e}, orientation {dr:.1e}")


if __name__ == "__main__":
    main()
