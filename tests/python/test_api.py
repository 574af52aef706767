"""The Python API end to end: the same robots, steps and runs as the command line's
`inspect --json` and `run`, errors as typed exceptions, numpy in and out."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import nullspace

ROOT = Path(__file__).resolve().parents[2]
MANIFESTS = sorted(ROOT.glob("robots/*/robot.toml"))
# Wall-clock figures differ from run to run; everything else must be identical.
TIMING_KEYS = {"solve_time_us"}
TIMING_COLUMNS = {"solve_us"}


def random_configuration(robot: nullspace.Robot, rng: np.random.Generator) -> np.ndarray:
    lower, upper = robot.position_limits
    lower = np.where(np.isfinite(lower), lower, -2.0)
    upper = np.where(np.isfinite(upper), upper, 2.0)
    return rng.uniform(lower, upper)


@pytest.mark.parametrize("manifest", MANIFESTS, ids=lambda p: p.parent.name)
def test_inspect_equals_the_command_line(manifest: Path, cli: Path) -> None:
    robot = nullspace.Robot.load(manifest)
    rng = np.random.default_rng(13)
    for _ in range(3):
        q = random_configuration(robot, rng)
        printed = subprocess.run(
            [str(cli), "inspect", str(manifest), "--q", ",".join(repr(float(x)) for x in q), "--json"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        expected = json.loads(printed)
        assert robot.inspect(q) == expected
        # The arrays are the same numbers as the JSON.
        pose = robot.pose(q)
        assert pose.shape == (4, 4)
        np.testing.assert_array_equal(pose[:3, 3], expected["position"])
        np.testing.assert_array_equal(pose[:3, :3], expected["rotation"])
        np.testing.assert_array_equal(robot.jacobian(q), expected["jacobian"])
        assert robot.manipulability(q) == expected["manipulability"]


@pytest.mark.parametrize("manifest", MANIFESTS, ids=lambda p: p.parent.name)
def test_frame_jacobians_match_finite_differences(manifest: Path) -> None:
    robot = nullspace.Robot.load(manifest)
    rng = np.random.default_rng(7)
    q = random_configuration(robot, rng)
    dt = 1e-6
    for frame in [None, *robot.link_names[1:]]:
        jacobian = robot.jacobian(q, frame)
        pose = robot.pose(q, frame)
        for i in range(robot.nv):
            v = np.zeros(robot.nv)
            v[i] = 1.0
            moved = robot.pose(robot.integrate(q, v, dt), frame)
            np.testing.assert_allclose(
                (moved[:3, 3] - pose[:3, 3]) / dt, jacobian[:3, i], atol=1e-5,
                err_msg=f"{robot.name} {frame} input {robot.input_names[i]}")
            rotation = moved[:3, :3] @ pose[:3, :3].T
            omega = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0],
                              rotation[1, 0] - rotation[0, 1]]) / (2 * dt)
            np.testing.assert_allclose(omega, jacobian[3:, i], atol=1e-5)


SCENARIOS = [
    ("robots/akasha/experiment1.toml", []),
    ("robots/akasha/experiment1.toml", ["solver=\"qp\"", "duration=10"]),
    ("robots/akasha/experiment2.toml", ["duration=10"]),
    ("robots/omni-panda/pose.toml", ["duration=5"]),
    ("robots/dual-panda/reach.toml", ["duration=5"]),
]


@pytest.mark.parametrize("scenario,sets", SCENARIOS, ids=lambda v: str(v))
def test_run_equals_the_command_line(scenario: str, sets: list[str], cli: Path,
                                     tmp_path: Path) -> None:
    path = ROOT / scenario
    out = tmp_path / "out"
    command = [str(cli), "run", str(path), "--out", str(out), "--no-plots"]
    for assignment in sets:
        command += ["--set", assignment]
    subprocess.run(command, check=True, capture_output=True)
    result = nullspace.Scenario.load(path, sets).run()

    expected = json.loads((out / "summary.json").read_text())
    summary = result.summary
    for key in TIMING_KEYS:
        assert key in summary and key in expected
        summary.pop(key), expected.pop(key)
    assert summary == expected
    # The smoothness of the commands (docs/motion.md) is part of the summary.
    smoothness = summary["smoothness"]
    assert isinstance(smoothness["worst"]["reversals"], int)
    assert set(smoothness["inputs"]) == {
        name[2:] for name in result.trajectory if name.startswith("v.")}

    lines = (out / "trajectory.csv").read_text().splitlines()
    header = lines[0].split(",")
    trajectory = result.trajectory
    assert list(trajectory) == header
    assert result.trajectory_csv.splitlines()[0] == lines[0]
    for j, name in enumerate(header):
        if name in TIMING_COLUMNS:
            continue
        column = [float(line.split(",")[j]) for line in lines[1:]]
        np.testing.assert_array_equal(trajectory[name], column, err_msg=name)


def test_a_controller_from_python_equals_the_scenario_controller() -> None:
    """The controller built from dicts steps exactly as experiment 1's does."""
    scenario = nullspace.Scenario.load(ROOT / "robots/akasha/experiment1.toml", ["duration=3"])
    robot = scenario.robot
    mine = nullspace.Controller(
        robot,
        [{"name": "tool", "kind": "position", "frame": "tool", "gains": [0.9, 0.9, 0.9]}],
        period=0.1,
        objectives=[{"kind": "posture", "weight": 1.0,
                     "targets": {"q1": 0.0, "q2": 1.22, "q3": -1.05}}],
    )
    theirs = scenario.controller()
    q_mine = scenario.q0
    q_theirs = scenario.q0
    for k in range(30):
        targets = scenario.targets(k * scenario.period)
        v_mine, report = mine.step(q_mine, targets)
        v_theirs = theirs.step_command(q_theirs, targets)
        np.testing.assert_allclose(v_mine, v_theirs, rtol=0, atol=1e-12)
        q_mine = robot.integrate(q_mine, v_mine, 0.1)
        q_theirs = robot.integrate(q_theirs, v_theirs, 0.1)
    # The loop above is the exact plant: the error of its last step is the scenario run's at
    # the same sample.
    run = scenario.run().trajectory
    last = np.array([run["e.x"][29], run["e.y"][29], run["e.z"][29]])
    np.testing.assert_allclose(report.error, last, rtol=0, atol=1e-12)


def test_step_writes_into_out_and_takes_lists() -> None:
    robot = nullspace.Robot.load(ROOT / "robots/akasha/robot.toml")
    controller = nullspace.Controller(
        robot, [{"name": "tool", "kind": "position", "frame": "tool", "gains": [0.9]}],
        period=0.1)
    q = [0.0, 0.0, 0.0, 0.0, 1.0, -1.0]
    out = np.zeros(robot.nv)
    command = controller.step_command(q, [[0.7, 0.1, 0.4]], out=out)
    assert command is out and np.all(np.isfinite(out)) and np.any(out != 0)
    again, report = controller.step(np.array(q), np.array([0.7, 0.1, 0.4]))
    np.testing.assert_array_equal(again, out)
    assert report.solver == "pseudo-inverse" and report.closed_form and report.fallback is None
    assert [t.name for t in report.tasks] == ["tool"]
    # A strided view is read as its values.
    wide = np.zeros(2 * len(q))
    wide[::2] = q
    np.testing.assert_array_equal(controller.step_command(wide[::2], [[0.7, 0.1, 0.4]]), out)


def test_errors_are_typed_and_name_what_is_at_fault(tmp_path: Path) -> None:
    robot = nullspace.Robot.load(ROOT / "robots/akasha/robot.toml")
    with pytest.raises(nullspace.RobotError, match="no such file|No such file|nope.toml"):
        nullspace.Robot.load(tmp_path / "nope.toml")
    with pytest.raises(nullspace.RobotError, match="no link `hand`"):
        robot.pose(np.zeros(6), "hand")
    with pytest.raises(ValueError, match="q has 3 values but robot `akasha` has 6"):
        robot.pose([0.0, 0.0, 0.0])
    with pytest.raises(nullspace.ConfigError, match=r"tasks\[0\]\.frame.*no link `hand`"):
        nullspace.Controller(robot, [{"name": "t", "kind": "position", "frame": "hand",
                                      "gains": [0.9]}], period=0.1)
    with pytest.raises(nullspace.ConfigError, match=r"gains"):
        nullspace.Controller(robot, [{"name": "t", "kind": "position", "frame": "tool",
                                      "gains": [1.5]}], period=0.1)
    with pytest.raises(nullspace.ConfigError, match=r"objectives\[0\]"):
        nullspace.Controller(robot, [{"name": "t", "kind": "position", "frame": "tool",
                                      "gains": [0.9]}], period=0.1,
                             objectives=[{"kind": "posture", "targets": {"q9": 1.0}}])
    with pytest.raises(nullspace.ConfigError, match=r"qp\.max_iter"):
        nullspace.Controller(robot, [{"name": "t", "kind": "position", "frame": "tool",
                                      "gains": [0.9]}], period=0.1, solver="qp",
                             qp={"max_iter": 0})
    controller = nullspace.Controller(
        robot, [{"name": "t", "kind": "position", "frame": "tool", "gains": [0.9]}], period=0.1)
    with pytest.raises(ValueError, match="2 given for 1 tasks"):
        controller.step(np.zeros(6), [[0.7, 0.1, 0.4], [0.7, 0.1, 0.4]])
    with pytest.raises(ValueError, match="shape"):
        controller.step(np.zeros(6), [np.zeros(5)])
    with pytest.raises(ValueError, match="task `t` follows a target"):
        controller.step(np.zeros(6), [None])
    with pytest.raises(ValueError, match="target of task `t`: expected numbers"):
        controller.step(np.zeros(6), [["a", "b", "c"]])
    with pytest.raises(nullspace.ConfigError, match="period"):
        nullspace.Controller(robot, [{"name": "t", "kind": "position", "gains": [0.9]}],
                             period=float("nan"))
    with pytest.raises(nullspace.ConfigError, match="finite"):
        nullspace.Controller(robot, [{"name": "t", "kind": "position", "gains": [float("nan")]}],
                             period=0.1)
    with pytest.raises(ValueError, match="q has 3 values"):
        controller.bench_step(np.zeros(3), [[0.7, 0.1, 0.4]], 1)
    with pytest.raises(nullspace.ControlError, match="finite|NaN"):
        controller.step(np.array([0, 0, 0, 0, np.nan, 0.0]), [[0.7, 0.1, 0.4]])
    with pytest.raises(nullspace.ScenarioError, match=r"duration"):
        nullspace.Scenario.load(ROOT / "robots/akasha/experiment1.toml", ["duration=-1"])
    assert issubclass(nullspace.ConfigError, nullspace.NullspaceError)


def test_a_stack_with_priorities_and_the_qp() -> None:
    """Two levels on the mobile Panda with the QP: the pose first, the base heading second."""
    robot = nullspace.Robot.load(ROOT / "robots/omni-panda/robot.toml")
    tip = robot.tip_link
    controller = nullspace.Controller(
        robot,
        [
            {"name": "hand", "kind": "pose", "frame": tip, "gains": [0.8], "priority": 1},
            {"name": "heading", "kind": "base_heading", "gains": [0.9], "priority": 2},
        ],
        period=0.05,
        solver="qp",
        limits={"position": {"gain": 0.5}},
    )
    # The Panda's ready posture, away from its singular stretched-out zero.
    q = np.concatenate([[0.0, 0.0, 0.0], [0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8]])
    start = robot.pose(q)
    goal = start.copy()
    goal[:3, 3] += [0.2, -0.1, 0.05]
    heading = np.eye(4)
    heading[:2, :2] = [[np.cos(0.3), -np.sin(0.3)], [np.sin(0.3), np.cos(0.3)]]
    for _ in range(200):
        v, report = controller.step(q, [goal, heading])
        q = robot.integrate(q, v, controller.period)
    assert report.solver == "active-set" and report.fallback is None
    assert np.linalg.norm(robot.pose(q)[:3, 3] - goal[:3, 3]) < 1e-4
    assert abs(q[2] - 0.3) < 1e-3
    assert [t.priority for t in report.tasks] == [1, 2]


def test_a_heading_toward_a_link_takes_none_as_the_scenario_gives_it() -> None:
    """Experiment 3's heading faces the tool: `Scenario.targets(t)` gives None for it, and
    `Controller.step` takes that None (it follows no target of the step)."""
    scenario = nullspace.Scenario.load(
        ROOT / "robots/akasha/experiment3.toml", ["duration=1", 'solver="qp"']
    )
    controller = scenario.controller()
    targets = scenario.targets(0.0)
    assert targets[1] is None
    _, report = controller.step(scenario.q0, targets)
    assert report.status in ("solved", "damped")
    assert [t.level_status for t in report.tasks] == ["optimal", "optimal", "optimal"][: len(report.tasks)]


def test_a_measured_tool_pose_replaces_forward_kinematics() -> None:
    robot = nullspace.Robot.load(ROOT / "robots/akasha/robot.toml")
    # Without `frame` the task is on the tool, the frame a measured pose stands for.
    controller = nullspace.Controller(
        robot, [{"name": "tool", "kind": "position", "gains": [0.9]}], period=0.1)
    q = np.array([0.0, 0.0, 0.0, 0.0, 1.0, -1.0])
    target = [np.array([0.7, 0.1, 0.4])]
    from_kinematics, report = controller.step(q, target)
    same, _ = controller.step(q, target, measured_tool=robot.pose(q))
    np.testing.assert_allclose(same, from_kinematics, rtol=0, atol=1e-12)
    measured = robot.pose(q)
    measured[:3, 3] += [0.01, 0.0, 0.0]
    shifted, shifted_report = controller.step(q, target, measured_tool=measured)
    # The law sees the tool 1 cm further along x: the error shrinks by that much.
    np.testing.assert_allclose(shifted_report.error, report.error - [0.01, 0.0, 0.0], atol=1e-12)
    assert not np.allclose(shifted, from_kinematics)
    with pytest.raises(ValueError, match="measured_tool: expected a 4 x 4 pose"):
        controller.step(q, target, measured_tool=np.zeros(3))
    # Nested lists are a pose too.
    again, _ = controller.step(q, target, measured_tool=measured.tolist())
    np.testing.assert_array_equal(again, shifted)
    # A task naming the tip link is a task on that link: a measured tool pose would be ignored.
    on_link = nullspace.Controller(
        robot, [{"name": "tool", "kind": "position", "frame": "tool", "gains": [0.9]}],
        period=0.1)
    with pytest.raises(ValueError, match="no task is on the tool"):
        on_link.step(q, target, measured_tool=measured)


def test_targets_in_the_base_link() -> None:
    """`frame_of_reference = "base"`: the target is where the tool must be relative to the
    base link, whatever the base does; `odometry` has no meaning without a run and is refused."""
    robot = nullspace.Robot.load(ROOT / "robots/akasha/robot.toml")
    controller = nullspace.Controller(
        robot,
        [{"name": "reach", "kind": "position", "frame": "tool", "gains": [0.8],
          "frame_of_reference": "base"}],
        period=0.1,
    )
    q = np.array([1.0, -0.5, 0.8, 0.0, 1.2, -1.0])
    in_base = np.array([0.45, 0.1, 0.5])
    for _ in range(150):
        v, report = controller.step(q, [in_base])
        q = robot.integrate(q, v, 0.1)
    relative = np.linalg.inv(robot.pose(q, robot.base_link)) @ robot.pose(q)
    np.testing.assert_allclose(relative[:3, 3], in_base, atol=1e-6)
    assert report.tasks[0].error_norm < 1e-6
    with pytest.raises(nullspace.ConfigError, match=r"tasks\[0\]\.frame_of_reference"):
        nullspace.Controller(
            robot,
            [{"name": "reach", "kind": "position", "frame": "tool", "gains": [0.8],
              "frame_of_reference": "odometry"}],
            period=0.1,
        )


def test_rate_limits_are_held_from_the_history_given() -> None:
    """The Panda's acceleration and jerk limits (its joint_limits.yaml) reach Python; the QP
    holds the acceleration band around the command history, which `set_command_history` sets;
    `limits={"acceleration": {"enabled": False}}` turns them off."""
    robot = nullspace.Robot.load(ROOT / "robots/omni-panda/robot.toml")
    acceleration = robot.acceleration_limits
    assert np.isinf(acceleration[:3]).all()
    assert list(acceleration[3:]) == [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
    assert robot.jerk_limits[4] == 3750.0
    tasks = [{"name": "hand", "kind": "position", "frame": robot.tip_link, "gains": [0.5]}]
    q = np.concatenate([[0.0, 0.0, 0.0], [0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8]])
    goal = robot.pose(q)
    goal[:3, 3] += [0.5, 0.3, -0.3]
    period = 0.05
    for limits, bounded in [(None, True), ({"acceleration": {"enabled": False}}, False)]:
        controller = nullspace.Controller(robot, tasks, period=period, solver="qp", limits=limits)
        history = np.zeros(robot.nv)
        history[5] = 1.0  # panda_joint3 held at 1 rad/s
        controller.set_command_history(history)
        v = controller.step_command(q, [goal])
        change = np.abs(v - history) / period
        assert (change <= acceleration * (1 + 1e-9)).all() == bounded, change
    with pytest.raises(ValueError, match="command has 3 values"):
        controller.set_command_history([0.0, 0.0, 0.0])


def test_pair_distances_equal_the_command_line(cli: Path) -> None:
    manifest = ROOT / "robots/tiago-like/robot.toml"
    robot = nullspace.Robot.load(manifest)
    rng = np.random.default_rng(5)
    for _ in range(3):
        q = random_configuration(robot, rng)
        printed = subprocess.run(
            [str(cli), "inspect", str(manifest), "--q", ",".join(repr(float(x)) for x in q), "--pairs", "--json"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        pairs = robot.distances(q)
        assert pairs == json.loads(printed)["pairs"]
        assert len(pairs) == 11
        for pair in pairs:
            a, b = (np.array(p) for p in pair["points"])
            # A certified lower bound: never farther than the two closest points are.
            assert pair["distance"] <= np.linalg.norm(a - b) + 1e-9
            assert pair["links"][0] != pair["links"][1]
    with pytest.raises(ValueError, match="self-collision off"):
        nullspace.Robot.load(ROOT / "robots/akasha/robot.toml").distances([0.0] * 6)
