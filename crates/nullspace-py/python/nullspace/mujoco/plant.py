"""A compiled MuJoCo model of a nullspace robot, and the maps between their coordinates.

nullspace's ``q`` is the base pose (``x, y, psi``; none for a fixed base) then the arm joints;
its command ``v`` is the base inputs in the base frame (unicycle ``u, w``, omnidirectional
``vx, vy, w``) then the joint rates. In MuJoCo the base pose is three joints of the URDF's root
body (slide x, slide y, yaw hinge: the names below), the arm joints keep their URDF names, and
the command goes to velocity servos (:mod:`.drives`). :class:`MujocoPlant` translates both
ways, so that the loop (:mod:`.loop`) only speaks nullspace's coordinates.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ._engine import import_mujoco

if TYPE_CHECKING:
    from .._core import Robot

#: Names of the MuJoCo elements this package adds (prefixed so they cannot meet URDF names).
BASE_X_JOINT = "nullspace_base_x"
BASE_Y_JOINT = "nullspace_base_y"
BASE_YAW_JOINT = "nullspace_base_yaw"
BASE_DRIVE_SITE = "nullspace_base_drive"

FloatArray = npt.NDArray[np.float64]
IndexArray = npt.NDArray[np.int_]


@dataclasses.dataclass(frozen=True)
class MujocoPlant:
    """A compiled MuJoCo model of a nullspace robot and the maps between their coordinates.

    ``qpos_address[i]`` is where coordinate ``i`` of nullspace's ``q`` (``robot.coordinate_names``
    order: base pose then arm joints) lives in MuJoCo's ``qpos``; ``arm_actuators[j]`` is the
    actuator of input ``base_inputs + j``."""

    model: Any
    """The `mujoco.MjModel`."""
    robot: "Robot"
    """The `nullspace.Robot` it was built from."""
    urdf_path: Path
    qpos_address: IndexArray
    dof_address: IndexArray
    """Like `qpos_address`, into `qvel`."""
    base_kind: str
    base_actuators: tuple[int, ...]
    """Unicycle: forward, lateral, yaw. Omnidirectional: vx, vy, yaw. Fixed: none."""
    arm_actuators: tuple[int, ...]
    hold_actuators: tuple[tuple[int, float], ...]
    """Position servos on URDF joints outside the chain, with the value each holds."""
    tool_body: int
    """MuJoCo body id of the robot's tip link."""
    warnings: tuple[str, ...] = ()
    """What the model leaves out (collision meshes it could not read, link pairs overlapping
    at q0), one message each."""

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def set_state(self, data: Any, q: npt.ArrayLike) -> None:
        """Puts MuJoCo at nullspace coordinates ``q``, at rest, and recomputes everything."""
        mujoco = import_mujoco()
        mujoco.mj_resetData(self.model, data)
        data.qpos[self.qpos_address] = np.asarray(q, dtype=float)
        for actuator, value in self.hold_actuators:
            data.ctrl[actuator] = value
        mujoco.mj_forward(self.model, data)

    def measured_q(self, data: Any) -> FloatArray:
        """nullspace's ``q`` from MuJoCo's ``qpos`` (``psi`` is the yaw hinge's angle, not
        wrapped, as nullspace's plants keep it)."""
        return np.array(data.qpos[self.qpos_address], dtype=float)

    def measured_velocity(self, data: Any) -> FloatArray:
        """The measured inputs: base velocities in the base frame (unicycle ``u, w``;
        omnidirectional ``vx, vy, w``) then the joint rates."""
        qdot = np.array(data.qvel[self.dof_address], dtype=float)
        if self.base_kind == "fixed":
            return qdot
        psi = data.qpos[self.qpos_address[2]]
        c, s = math.cos(psi), math.sin(psi)
        forward, lateral = c * qdot[0] + s * qdot[1], -s * qdot[0] + c * qdot[1]
        base = [forward, qdot[2]] if self.base_kind == "unicycle" else [forward, lateral, qdot[2]]
        return np.concatenate([base, qdot[3:]])

    def command(self, data: Any, v: npt.ArrayLike) -> None:
        """Sends nullspace's command ``v`` (``robot.input_names`` order) to the actuators."""
        v = np.asarray(v, dtype=float)
        if self.base_kind == "unicycle":
            forward, lateral, yaw = self.base_actuators
            # The lateral servo is the wheels' side grip: its command is always 0.
            data.ctrl[forward], data.ctrl[lateral], data.ctrl[yaw] = v[0], 0.0, v[1]
            arm = v[2:]
        elif self.base_kind == "omnidirectional":
            vx, vy, yaw = self.base_actuators
            data.ctrl[vx], data.ctrl[vy], data.ctrl[yaw] = v[0], v[1], v[2]
            arm = v[3:]
        else:
            arm = v
        data.ctrl[list(self.arm_actuators)] = arm

    def tool_position(self, data: Any) -> FloatArray:
        """The tip link's origin as MuJoCo computes it (for checking the kinematics)."""
        return np.array(data.xpos[self.tool_body], dtype=float)

    def contact_count(self, data: Any) -> int:
        """Active contacts between robot shapes, or with the floor, right now."""
        return int(data.ncon)


def coordinate_joint_names(robot: "Robot") -> list[str]:
    """The MuJoCo joint of each of nullspace's coordinates, in ``robot.coordinate_names`` order."""
    names = [BASE_X_JOINT, BASE_Y_JOINT, BASE_YAW_JOINT] if robot.base_kind != "fixed" else []
    return names + [joint.name for joint in robot.joints]


def coordinate_addresses(model: Any, robot: "Robot") -> tuple[IndexArray, IndexArray]:
    """Where each of nullspace's coordinates is in MuJoCo's qpos and qvel."""
    mujoco = import_mujoco()
    names = coordinate_joint_names(robot)
    if len(names) != robot.nq:
        raise ValueError(
            f"robot `{robot.name}` has {robot.nq} coordinates, the model maps {len(names)}"
        )
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name) for name in names]
    missing = [name for name, i in zip(names, ids) if i < 0]
    if missing:
        # mj_name2id's -1 would silently index the last joint.
        raise ValueError(f"the MuJoCo model has no joint {', '.join(missing)} of robot `{robot.name}`")
    return (
        np.array([model.jnt_qposadr[i] for i in ids], dtype=int),
        np.array([model.jnt_dofadr[i] for i in ids], dtype=int),
    )


def kinematics_gap(plant: MujocoPlant, q: npt.ArrayLike) -> float:
    """How far MuJoCo's link frames are from nullspace's ``robot.pose(q, link)`` at ``q``: the
    worst over every link of ``robot.link_names`` of the origin's distance (m) and of the
    rotation matrices' difference (Frobenius norm, about the angle in rad). Rounding only
    when the import and the placement are right."""
    mujoco = import_mujoco()
    data = mujoco.MjData(plant.model)
    plant.set_state(data, q)
    worst = 0.0
    for link in plant.robot.link_names:
        body = mujoco.mj_name2id(plant.model, mujoco.mjtObj.mjOBJ_BODY, link)
        if body < 0:
            raise ValueError(f"MuJoCo has no body for link `{link}`")
        ours = np.asarray(plant.robot.pose(q, link), dtype=float)
        position = np.linalg.norm(data.xpos[body] - ours[:3, 3])
        rotation = np.linalg.norm(data.xmat[body].reshape(3, 3) - ours[:3, :3])
        worst = max(worst, float(position), float(rotation))
    return worst
