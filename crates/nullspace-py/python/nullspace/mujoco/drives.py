"""The drives of the MuJoCo model: velocity servos for nullspace's command, gravity
compensation, position servos holding the joints outside the chain.

* **Mobile base.** The platform moves on three joints of the URDF's root body (slide along
  world x, slide along world y, hinge about the vertical through the base link's origin:
  :mod:`.plant`). A *unicycle* is driven by two velocity servos on a site at the base link's
  origin with the site's own axes as transmission: forward speed along the heading (command
  ``u``) and lateral speed (command always 0: the wheels' side grip, as a servo
  ``LATERAL_GRIP_STIFFNESS`` times stiffer than the drives rather than a constraint, so it
  yields a little under side load), plus a velocity servo on the yaw hinge (command ``w``). An
  *omnidirectional* base has the same three with commands ``vx, vy, w`` (base frame, as
  nullspace's inputs). Nothing is rewritten between physics steps: the servo directions turn
  with the platform inside MuJoCo.
* **Arm.** One velocity servo per arm joint, force ``kv (v_cmd - qdot)`` within the URDF effort
  (MuJoCo's import sets ``actuatorfrcrange``).
* **Gains.** Each servo's gain is its inertia at ``q0`` (the joint's; the whole robot's mass for
  the platform's translation, its yaw inertia for ``w``) divided by ``velocity_time_constant``,
  so each drive alone follows a step of command with that time constant (10 ms by default).
* **Rated speeds.** Commands are clipped to ``robot.velocity_limits``, as a real drive stops at
  its rated speed. The platform's drives have no force limit (the manifest gives none).
* **Gravity.** Like the drives of real velocity-controlled arms (Franka, UR), the arm's
  compensate gravity: MuJoCo's ``gravcomp`` routed through the actuators (``actgravcomp``), so
  it counts against the effort limit. A pure velocity loop would otherwise sag under the arm's
  weight by ``torque / kv`` (without it the error after settling is 229 mm on AKASHA's
  experiment 1 and 70 mm on the Panda pose task).
* **Held joints.** URDF joints that are not in nullspace's chain are held at their ``q0`` value
  (0 if not a coordinate) by position servos, critically damped at the same time constant.

The actuators are added to the spec with unit gains (:func:`add_drives`) and tuned once a
compiled model gives the inertias (:func:`tune_drives`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any, Optional, Sequence

import numpy as np

from ._engine import import_mujoco
from .plant import BASE_DRIVE_SITE, BASE_YAW_JOINT, FloatArray

if TYPE_CHECKING:
    from .._core import Robot

#: How much stiffer than the drives the unicycle's lateral grip servo is (a wheel's side grip
#: is not a drive: it holds the platform's side speed near zero much more firmly).
LATERAL_GRIP_STIFFNESS = 10.0


@dataclasses.dataclass
class Drives:
    """The actuator specs of one model, before compilation (`mujoco.MjsActuator`s)."""

    base: list[Any]
    """Unicycle: forward, lateral grip, yaw. Omnidirectional: vx, vy, yaw. Fixed: none."""
    arm: list[Any]
    """One per joint of `robot.joints`, in that order."""
    hold: list[Any]
    """One position servo per URDF joint outside the chain, ..."""
    held: list[str]
    """... on these joints."""


def make_velocity_servo(actuator: Any, kv: float) -> None:
    """Force ``kv (ctrl - velocity)``: what MJCF's ``<velocity kv=...>`` writes (set by hand
    rather than with ``set_to_velocity``, which MuJoCo 3.3.0 lacks)."""
    mujoco = import_mujoco()
    actuator.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    actuator.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    actuator.gainprm = [kv] + [0.0] * (len(actuator.gainprm) - 1)
    actuator.biasprm = [0.0, 0.0, -kv] + [0.0] * (len(actuator.biasprm) - 3)


def make_position_servo(actuator: Any, kp: float, kv: float) -> None:
    """Force ``kp (ctrl - position) - kv velocity``: MJCF's ``<position kp=... kv=...>``."""
    mujoco = import_mujoco()
    actuator.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    actuator.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    actuator.gainprm = [kp] + [0.0] * (len(actuator.gainprm) - 1)
    actuator.biasprm = [0.0, -kp, -kv] + [0.0] * (len(actuator.biasprm) - 3)


def compensate_gravity(spec: Any, root_body: str, urdf_joints: Sequence[str]) -> None:
    """Lets the URDF joints' actuators carry every moving link's weight but the platform's,
    which the planar base joints (or a fixed base's weld) carry."""
    for body in spec.bodies:
        if body.name not in ("world", root_body):
            body.gravcomp = 1.0
    for joint in spec.joints:
        if joint.name in urdf_joints:
            joint.actgravcomp = True


def add_drives(spec: Any, robot: "Robot", urdf_joints: Sequence[str]) -> Drives:
    """Adds the base, arm and hold actuators to ``spec``, with unit gains."""
    mujoco = import_mujoco()

    def velocity_on_joint(name: str) -> Any:
        actuator = spec.add_actuator()
        actuator.name, actuator.target = f"{name}_velocity", name
        actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        make_velocity_servo(actuator, 1.0)
        return actuator

    def velocity_on_site(name: str, gear: Sequence[float]) -> Any:
        actuator = spec.add_actuator()
        actuator.name, actuator.target = name, BASE_DRIVE_SITE
        actuator.trntype = mujoco.mjtTrn.mjTRN_SITE
        actuator.gear = list(gear)
        make_velocity_servo(actuator, 1.0)
        return actuator

    base: list[Any] = []
    if robot.base_kind == "unicycle":
        base = [
            velocity_on_site("base_forward_velocity", [1, 0, 0, 0, 0, 0]),
            velocity_on_site("base_lateral_grip", [0, 1, 0, 0, 0, 0]),
            velocity_on_joint(BASE_YAW_JOINT),
        ]
    elif robot.base_kind == "omnidirectional":
        base = [
            velocity_on_site("base_vx_velocity", [1, 0, 0, 0, 0, 0]),
            velocity_on_site("base_vy_velocity", [0, 1, 0, 0, 0, 0]),
            velocity_on_joint(BASE_YAW_JOINT),
        ]
    arm = [velocity_on_joint(joint.name) for joint in robot.joints]
    chain = {joint.name for joint in robot.joints}
    held = [name for name in urdf_joints if name not in chain]
    hold = []
    for name in held:
        actuator = spec.add_actuator()
        actuator.name, actuator.target = f"{name}_hold", name
        actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        make_position_servo(actuator, 1.0, 1.0)
        hold.append(actuator)
    return Drives(base=base, arm=arm, hold=hold, held=held)


def mass_matrix(model: Any, data: Any) -> FloatArray:
    """The dense joint-space inertia matrix at ``data``'s state (after ``mj_forward``)."""
    mujoco = import_mujoco()
    inertia = np.zeros((model.nv, model.nv))
    try:  # MuJoCo 4.1 takes the data; 3.3 takes the sparse matrix `qM`
        mujoco.mj_fullM(model, data, inertia)
    except TypeError:
        mujoco.mj_fullM(model, inertia, data.qM)
    return inertia


def tune_drives(
    drives: Drives,
    model: Any,
    inertia: FloatArray,
    robot: "Robot",
    root_body: str,
    velocity_time_constant: float,
    saturate_velocity: bool,
) -> None:
    """Sets every servo's gains from the inertias of a compiled ``model`` (``inertia`` is its
    mass matrix at ``q0``) and clips the velocity commands to the robot's rated speeds."""
    mujoco = import_mujoco()

    def joint_inertia(name: str) -> float:
        dof = model.jnt_dofadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)]
        return float(inertia[dof, dof])

    tau = velocity_time_constant
    if drives.base:
        root_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, root_body)
        moving_mass = float(model.body_subtreemass[root_id])
        make_velocity_servo(drives.base[0], moving_mass / tau)
        make_velocity_servo(drives.base[1], LATERAL_GRIP_STIFFNESS * moving_mass / tau)
        make_velocity_servo(drives.base[2], joint_inertia(BASE_YAW_JOINT) / tau)
    for actuator, joint in zip(drives.arm, robot.joints):
        make_velocity_servo(actuator, joint_inertia(joint.name) / tau)

    if saturate_velocity:
        limits = np.asarray(robot.velocity_limits, dtype=float)
        base_limits: list[Optional[float]] = []
        if robot.base_kind == "unicycle":
            base_limits = [limits[0], None, limits[1]]  # the lateral grip's command is always 0
        elif robot.base_kind == "omnidirectional":
            base_limits = list(limits[:3])
        arm_limits = list(limits[len(limits) - len(drives.arm) :])
        for actuator, limit in zip(drives.base + drives.arm, base_limits + arm_limits):
            if limit is not None and math.isfinite(limit):
                actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
                actuator.ctrlrange = [-limit, limit]
    for actuator, name in zip(drives.hold, drives.held):
        held_inertia = joint_inertia(name)
        make_position_servo(actuator, held_inertia / tau**2, 2 * held_inertia / tau)


def hold_values(
    model: Any, drives: Drives, robot: "Robot", q0: FloatArray
) -> tuple[tuple[int, float], ...]:
    """Each hold servo's actuator id in the final ``model`` and the value it holds: the joint's
    ``q0`` if it is one of nullspace's coordinates, else 0."""
    coordinate_of = {name: i for i, name in enumerate(robot.coordinate_names)}
    values = []
    for actuator, name in zip(drives.hold, drives.held):
        index = coordinate_of.get(name)
        values.append(
            (actuator_id(model, actuator), float(q0[index]) if index is not None else 0.0)
        )
    return tuple(values)


def actuator_id(model: Any, actuator: Any) -> int:
    """The id in a compiled ``model`` of an actuator spec."""
    mujoco = import_mujoco()
    return int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, actuator.name))
