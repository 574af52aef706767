"""nullspace and pink (the `pin-pink` package, Apache-2.0) on the same arm and target.

The Panda of `robots/omni-panda/omni_panda.urdf`, fixed at its URDF root link (a bare URDF
load), is driven from the same start to the same reachable pose target by both controllers,
each integrated at the same period. pink solves a QP (here with DAQP, MIT) with its default
configuration and velocity limits; nullspace runs its pose task with the closed form and with
its QP. Both must converge, onto the target and onto each other's final pose. The per-step
cost of the two is measured by `benches/python/pink_step.py`, not here: nothing below times.

The gains are matched: our pose task with `W = 0.9` shrinks the error to 0.9 of itself per
period (docs/tasks.md); pink's `FrameTask` with `gain = 0.1` asks `J dq = -0.1 e` per step,
the same contraction under the linear model.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio", reason="Pinocchio is not installed (pip install pin)")
pink = pytest.importorskip("pink", reason="pink is not installed (pip install pin-pink)")
qpsolvers = pytest.importorskip("qpsolvers")
import nullspace  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
URDF = REPO / "robots/omni-panda/omni_panda.urdf"
BASE_LINK = "base_link"  # the URDF root: Pinocchio's world and ours are the same frame
TIP_LINK = "panda_flange"

PERIOD = 0.01  # s, both controllers
STEPS = 400  # 4 s; the error shrinks by about 0.9 per step once the speeds are in limits
W = 0.9  # our gain: e(k+1) = W e(k)
PINK_GAIN = 1.0 - W

# The Panda's "ready" posture, and a goal posture whose tool pose is the target (so the target
# is reachable within the limits); 0.23 m and 0.72 rad apart.
Q_START = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
Q_GOAL = np.array([0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.5])

# Converged: both reach 1e-6 m and rad after about 130 of the 400 steps and end near 1e-15
# (measured: pink 1.8e-16 m, 7.8e-16 rad; ours 5.2e-16 m, 7.2e-16 rad). 1e-6 leaves room for
# other BLAS and QP builds and still fails a loop that stalls or settles beside the target.
POSITION_TOLERANCE = 1e-6  # m
ORIENTATION_TOLERANCE = 1e-6  # rad


def pose_error(pose: np.ndarray, target: np.ndarray) -> tuple[float, float]:
    """Position error (m) and rotation angle between the two orientations (rad)."""
    dp = float(np.linalg.norm(pose[:3, 3] - target[:3, 3]))
    dr = float(np.linalg.norm(pin.log3(target[:3, :3].T @ pose[:3, :3])))
    return dp, dr


@pytest.fixture(scope="module")
def model():
    return pin.buildModelFromUrdf(str(URDF))


@pytest.fixture(scope="module")
def target(model) -> np.ndarray:
    # The target from Pinocchio's FK of the goal posture: independent of our kinematics.
    data = model.createData()
    pin.framesForwardKinematics(model, data, Q_GOAL)
    return data.oMf[model.getFrameId(TIP_LINK)].homogeneous.copy()


@pytest.fixture(scope="module")
def robot():
    robot = nullspace.Robot.load(URDF, base_link=BASE_LINK, tip_link=TIP_LINK)
    assert robot.base_kind == "fixed" and robot.nq == 7
    return robot


def run_pink(model, target: np.ndarray):
    """pink from Q_START towards `target`; the final configuration and the error history."""
    if "daqp" in qpsolvers.available_solvers:
        solver = "daqp"
    elif "proxqp" in qpsolvers.available_solvers:
        solver = "proxqp"
    else:
        pytest.skip("no permissive QP backend for pink (pip install daqp)")
    configuration = pink.Configuration(model, model.createData(), Q_START.copy())
    task = pink.tasks.FrameTask(TIP_LINK, position_cost=1.0, orientation_cost=1.0, gain=PINK_GAIN)
    task.set_target(pin.SE3(target))
    errors = []
    for _ in range(STEPS):
        velocity = pink.solve_ik(configuration, [task], PERIOD, solver=solver)
        configuration.integrate_inplace(velocity, PERIOD)
        pose = configuration.get_transform_frame_to_world(TIP_LINK).homogeneous
        errors.append(pose_error(pose, target))
    return configuration.q.copy(), np.array(errors)


def run_nullspace(robot, target: np.ndarray, solver: str):
    """Our pose task from Q_START towards `target`; final q, error history, reports' counts."""
    controller = nullspace.Controller(
        robot,
        [{"name": "tool", "kind": "pose", "frame": TIP_LINK, "gains": [W] * 6}],
        period=PERIOD,
        solver=solver,
    )
    q = Q_START.copy()
    errors = []
    bound_violations = 0
    for _ in range(STEPS):
        v, report = controller.step(q, [target])
        bound_violations += report.bound_violations
        q = robot.integrate(q, v, PERIOD)
        errors.append(pose_error(robot.pose(q), target))
    return q, np.array(errors), bound_violations


def test_target_is_reachable_and_start_is_away(robot, target):
    # Our FK of the goal posture is the target (test_pinocchio.py checks FK more widely), and
    # the start is far enough away that converging means something.
    dp, dr = pose_error(robot.pose(Q_GOAL), target)
    assert dp < 1e-9 and dr < 1e-9
    dp, dr = pose_error(robot.pose(Q_START), target)
    assert dp > 0.1 and dr > 0.5


@pytest.fixture(scope="module")
def pink_run(model, target):
    return run_pink(model, target)


def test_pink_converges(model, pink_run):
    q, errors = pink_run
    dp, dr = errors[-1]
    assert dp < POSITION_TOLERANCE and dr < ORIENTATION_TOLERANCE, (dp, dr)
    # pink's QP kept the configuration limits.
    assert np.all(q >= model.lowerPositionLimit - 1e-9)
    assert np.all(q <= model.upperPositionLimit + 1e-9)


@pytest.mark.parametrize("solver", ["pseudo-inverse", "qp"])
def test_nullspace_converges_to_the_same_pose_as_pink(model, robot, target, pink_run, solver):
    q_pink, errors_pink = pink_run
    q_ours, errors_ours, bound_violations = run_nullspace(robot, target, solver)
    dp, dr = errors_ours[-1]
    assert dp < POSITION_TOLERANCE and dr < ORIENTATION_TOLERANCE, (solver, dp, dr)

    # With the gains matched, both contract by 0.9 per step near the target: they reach 1e-4
    # m and rad within a few steps of each other (measured: step 86 for all three).
    def steps_to(errors, tolerance=1e-4):
        return int(np.argmax(np.all(errors < tolerance, axis=1))) + 1

    ours, theirs = steps_to(errors_ours), steps_to(errors_pink)
    assert abs(ours - theirs) <= 5, (solver, ours, theirs)

    # Both end at the same pose (the arm is redundant, so the postures may differ).
    data = model.createData()
    pin.framesForwardKinematics(model, data, q_pink)
    pose_pink = data.oMf[model.getFrameId(TIP_LINK)].homogeneous
    dp, dr = pose_error(robot.pose(q_ours), pose_pink)
    assert dp < 2 * POSITION_TOLERANCE and dr < 2 * ORIENTATION_TOLERANCE

    lower, upper = robot.position_limits
    assert np.all(q_ours >= lower) and np.all(q_ours <= upper)
    if solver == "qp":
        # The QP holds the velocity and position limits, as pink's QP does.
        assert bound_violations == 0
