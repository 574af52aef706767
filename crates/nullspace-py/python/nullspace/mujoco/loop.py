"""The closed loop: a scenario's controller against MuJoCo (:func:`run_closed_loop`), the same
scenario on nullspace's own plant (:func:`exact_plant_run`), and their tracking errors.

Every control period ``T0`` the loop reads the measured ``q`` from MuJoCo, calls
``controller.step(q, scenario.targets(t))``, writes the command to the actuators and lets
MuJoCo integrate ``T0 / timestep`` physics steps. The errors it logs are the controller's own
(``StepReport.tasks[i].error``), so they are the ``e.*`` columns ``trajectory.csv`` would have.
"""

from __future__ import annotations

import warnings

import dataclasses
from typing import TYPE_CHECKING, Any, Optional

import numpy as np
import numpy.typing as npt

from ._engine import import_mujoco
from .model import model_for_scenario
from .plant import FloatArray, IndexArray, MujocoPlant

if TYPE_CHECKING:
    from .._core import Scenario

#: Task kinds (`Controller.task_kinds`) whose six rows are a position and an orientation.
POSE_KINDS = ("pose", "relative_pose")


@dataclasses.dataclass
class ClosedLoopResult:
    """One closed-loop run on MuJoCo, one row per control step ``k = 0 .. steps`` (as
    ``trajectory.csv``: row ``k`` is the state measured at ``t = k T0`` and the command computed
    from it, held until ``k + 1``; the last row's command is never applied)."""

    t: FloatArray
    """Time, s."""
    q: FloatArray
    """Measured coordinates, (steps + 1, nq)."""
    command: FloatArray
    """The controller's command, (steps + 1, nv)."""
    measured_velocity: FloatArray
    """The inputs as measured at the sample (base frame for the platform), (steps + 1, nv)."""
    tool: FloatArray
    """Tool position, nullspace's kinematics of the measured q (`robot.pose(q)`), m."""
    desired: FloatArray
    """The first task's target position h_d(k) as the controller got it, m (in the world for
    a world-frame task; NaN for a task without one)."""
    error: FloatArray
    """The position rows of the task logged first (the first task of the report), h_d - h as
    the controller measured it: what `trajectory.csv` logs as `e.x e.y e.z`, m."""
    orientation_error: Optional[FloatArray]
    """|log(R_d R^T)| of that task when it is a pose or relative pose with all six rows (its
    `e.rx e.ry e.rz`), rad; None otherwise."""
    task_errors: dict[str, FloatArray]
    """Every task's error rows h_d - h by task name, (steps + 1, rows) (`e.<task>.*`)."""
    contacts: IndexArray
    """Most simultaneous contacts during each control period (after the sample of row k)."""
    prediction_gap: FloatArray
    """|q_mujoco(k+1) - exact(q(k), v(k), T0)|, the distance from MuJoCo's motion over one
    period to the `exact` plant's from the same state and command (NaN on the last row)."""
    period: float
    timestep: float

    @property
    def error_norm(self) -> FloatArray:
        """|h_d - h| per row, m."""
        norms: FloatArray = np.linalg.norm(self.error, axis=1)
        return norms

    def statistics(self, settle_time: float) -> dict[str, float]:
        """:func:`error_statistics` of the position error (pass the summary's ``settle_time``
        of the same scenario, e.g. ``exact_plant_run(scenario)["settle_time"]``)."""
        return error_statistics(self.t, self.error_norm, settle_time)

    def orientation_statistics(self, settle_time: float) -> Optional[dict[str, float]]:
        """:func:`error_statistics` of the orientation error, rad; None for a position task."""
        if self.orientation_error is None:
            return None
        return error_statistics(self.t, self.orientation_error, settle_time)


def run_closed_loop(
    scenario: "Scenario",
    plant: Optional[MujocoPlant] = None,
    *,
    duration: Optional[float] = None,
    **model_options: Any,
) -> ClosedLoopResult:
    """Runs ``scenario.controller()`` against MuJoCo, headless.

    Every control period ``T0 = scenario.period``: read ``q`` from MuJoCo, call
    ``controller.step(q, scenario.targets(t))``, write the command to the actuators, advance
    MuJoCo by ``round(T0 / timestep)`` physics steps. MuJoCo starts at rest at ``scenario.q0``.
    The command is applied at the sample, with no computation delay, as the exact plant does.

    Args:
        scenario: a loaded scenario (its robot, q0, period, duration, tasks and controller).
        plant: a model from :func:`~.model.build_model`; built with ``model_options`` when None.
        duration: overrides the scenario's duration, s.
        model_options: passed to :func:`~.model.model_for_scenario` (``timestep``,
            ``velocity_time_constant``, ``link_radius``, ``gravity_compensation``,
            ``saturate_velocity``, ``srdf_path``, ``exclude_initial_contacts``, ``compiler``).

    Warns once per joint whose gravity compensation needs more than its effort limit.
    """
    mujoco = import_mujoco()
    if plant is None:
        plant = model_for_scenario(scenario, **model_options)
    elif model_options:
        raise TypeError("give either a plant or model options, not both")
    robot = scenario.robot
    period = float(scenario.period)
    physics_steps = round(period / plant.timestep)
    if physics_steps < 1 or abs(physics_steps * plant.timestep - period) > 1e-9 * period:
        raise ValueError(
            f"the control period {period} s is not a whole number of "
            f"{plant.timestep} s physics steps"
        )
    steps = round(float(scenario.duration if duration is None else duration) / period)

    controller = scenario.controller()
    data = mujoco.MjData(plant.model)
    # Joints whose gravity compensation went past their effort limit, warned about once each.
    strained: set[int] = set()
    plant.set_state(data, scenario.q0)

    rows = steps + 1
    t: FloatArray = np.arange(rows, dtype=float) * period
    q_log, v_log = np.zeros((rows, robot.nq)), np.zeros((rows, robot.nv))
    qdot_log = np.zeros((rows, robot.nv))
    tool, desired = np.zeros((rows, 3)), np.full((rows, 3), np.nan)
    task_errors: dict[str, FloatArray] = {}
    contacts = np.zeros(rows, dtype=int)
    prediction_gap = np.full(rows, np.nan)
    predicted: Optional[FloatArray] = None

    for k in range(rows):
        q = plant.measured_q(data)
        if predicted is not None:
            prediction_gap[k - 1] = float(np.linalg.norm(q - predicted))
        targets = scenario.targets(float(t[k]))
        command, report = controller.step(q, targets)
        command = np.asarray(command, dtype=float)

        q_log[k], v_log[k], qdot_log[k] = q, command, plant.measured_velocity(data)
        tool[k] = np.asarray(robot.pose(q), dtype=float)[:3, 3]
        target = _frame_target(targets[0]) if targets else None
        if target is not None:
            desired[k] = target[:3, 3] if target.shape == (4, 4) else target
        # The report's errors are h_d - h at the measured q, row for row the e.* columns of
        # `trajectory.csv` (tasks in priority order).
        for task in report.tasks:
            if task.name not in task_errors:
                task_errors[task.name] = np.full((rows, len(task.error)), np.nan)
            task_errors[task.name][k] = task.error
        if k == steps:
            break

        plant.command(data, command)
        predicted = np.asarray(robot.integrate(q, command, period, "exact"), dtype=float)
        most = 0
        for _ in range(physics_steps):
            mujoco.mj_step(plant.model, data)
            most = max(most, int(data.ncon))
        contacts[k] = most
        _warn_effort_limits(plant.model, data, strained)

    logged_name, logged = next(iter(task_errors.items()))
    kind = dict(zip(controller.task_names, controller.task_kinds)).get(logged_name)
    # A pose task's rows are x y z rx ry rz, unless `axes` kept only some of them (then which
    # rows are which is not known here, and no orientation error is given).
    has_orientation = kind in POSE_KINDS and logged.shape[1] == 6
    # Position rows first only for these kinds with all their rows; any other first task has
    # no position error to report.
    has_position = kind in ("position", *POSE_KINDS) and logged.shape[1] in (3, 6)
    if not has_position:
        raise ValueError(
            f"the first task `{logged_name}` ({kind}) has no position rows to follow; "
            "run_closed_loop reports the tracking error of a position, pose or relative_pose task"
        )
    return ClosedLoopResult(
        t=t,
        q=q_log,
        command=v_log,
        measured_velocity=qdot_log,
        tool=tool,
        desired=desired,
        error=logged[:, :3],
        orientation_error=np.linalg.norm(logged[:, 3:6], axis=1) if has_orientation else None,
        task_errors=task_errors,
        contacts=contacts,
        prediction_gap=prediction_gap,
        period=period,
        timestep=plant.timestep,
    )


def _warn_effort_limits(model: Any, data: Any, strained: set[int]) -> None:
    """Warns once per joint whose gravity compensation needs more than its effort limit: its
    actuator saturates and the joint sags under the arm's weight (PR2's shoulder, whose tool
    would otherwise end 0.37 m off without a word)."""
    for joint in range(model.njnt):
        if joint in strained or not model.jnt_actfrclimited[joint]:
            continue
        dof = int(model.jnt_dofadr[joint])
        need = float(data.qfrc_gravcomp[dof])
        low, high = (float(x) for x in model.jnt_actfrcrange[joint])
        if need > high * (1 + 1e-9) or need < low * (1 + 1e-9):
            strained.add(joint)
            name = model.joint(joint).name
            limit = high if need > 0 else low
            warnings.warn(
                f"joint `{name}`: gravity compensation needs {need:.3g} N m (or N), past its "
                f"effort limit {limit:.3g}: its drive saturates and the joint sags under the "
                "robot's weight (tracking suffers); raise the URDF's effort limit or lighten the "
                "load",
                stacklevel=3,
            )


def _frame_target(target: Any) -> Optional[FloatArray]:
    """h_d(k) of a frame task's target as given to `Controller.step`: a 3-vector, a (2, 3) pair,
    a 4 x 4 pose or a (2, 4, 4) pair; None for a target without a position (posture)."""
    if target is None:
        return None
    array = np.asarray(target, dtype=float)
    if array.shape in ((3,), (4, 4)):
        return array
    if array.shape in ((2, 3), (2, 4, 4)):
        first: FloatArray = array[0]
        return first
    return None


def exact_plant_run(scenario: "Scenario") -> dict[str, Any]:
    """The same scenario on nullspace's own plant (``scenario.run()``, with the scenario's
    ``plant``, `exact` for the shipped ones), for comparison with :func:`run_closed_loop`.

    Returns ``t``, ``error_norm`` (|h_d - h| from the trajectory's ``e.x e.y e.z``, m),
    ``orientation_error`` (|log(R_d R^T)| from ``e.rx e.ry e.rz``, rad; pose tasks only),
    ``settle_time`` (the summary's, s), ``summary`` and ``trajectory`` (all columns)."""
    run = scenario.run()
    columns = run.trajectory
    summary = run.summary
    result: dict[str, Any] = {
        "t": np.asarray(columns["t"], dtype=float),
        "error_norm": np.linalg.norm(
            np.stack([columns[f"e.{axis}"] for axis in "xyz"], axis=1), axis=1
        ),
        "settle_time": float(summary["tracking_error"]["settle_time"]),
        "summary": summary,
        "trajectory": columns,
    }
    if "e.rx" in columns:
        result["orientation_error"] = np.linalg.norm(
            np.stack([columns[f"e.{axis}"] for axis in ("rx", "ry", "rz")], axis=1), axis=1
        )
    return result


def error_statistics(
    t: npt.ArrayLike, error_norm: npt.ArrayLike, settle_time: float
) -> dict[str, float]:
    """The summary's tracking-error numbers of one error series: ``max``, ``rms``, ``final`` and
    ``max_after_settling`` (the largest from ``settle_time`` on; NaN for a shorter run)."""
    t, error_norm = np.asarray(t, dtype=float), np.asarray(error_norm, dtype=float)
    settled = error_norm[t >= settle_time - 1e-9]
    return {
        "max": float(error_norm.max()),
        "rms": float(np.sqrt(np.mean(error_norm**2))),
        "final": float(error_norm[-1]),
        "max_after_settling": float(settled.max()) if settled.size else float("nan"),
    }
