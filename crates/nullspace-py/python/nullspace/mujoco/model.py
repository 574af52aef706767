"""Building the MuJoCo model of a nullspace robot from its URDF (:func:`build_model`).

Every choice here is one a reader can change:

* **URDF import.** MuJoCo's own URDF importer reads the file the robot was loaded from
  (``robot.urdf_path``; meshes as :mod:`.assets` finds them), so the MuJoCo joints carry the
  URDF names (those of ``robot.joints``), ranges (MuJoCo joint limits: stiff stops) and effort
  limits (``actuatorfrcrange``). Static bodies are kept (``fusestatic = False``) so every URDF
  link, the tool among them, is a MuJoCo body of the same name.
* **Mass.** A link with an ``<inertial>`` keeps it. A link with collision shapes but no
  inertial gets the inertia of its shapes at 1000 kg/m^3 (MuJoCo's ``inertiafromgeom``). A
  moving link with neither (half of the Panda's, all of the UR5's) gets a *mass-only* capsule
  (``contype = conaffinity = 0``, group 3) of radius ``link_radius`` from its origin to each
  child link's origin, at 1000 kg/m^3 (0.3 m long, 0.04 m radius: 1.8 kg). These capsules
  never collide: contact uses only the URDF's collision shapes.
* **Placement.** The URDF root is placed so that the robot's base link is where nullspace's
  kinematics put it (the world origin for a fixed base, ``(x, y, 0)`` turned by ``psi`` for a
  mobile one); :func:`~.plant.kinematics_gap` checks the two agree.
* **Floor and contact.** A plane at the height of the URDF root link (the floor the platform
  stands on), gravity ``-9.81 m/s^2`` on z. MuJoCo's default contact rules apply to every
  URDF collision shape: links collide with the floor, with the platform and with each other,
  except a link and its parent (MuJoCo's rule), the SRDF's ``<disable_collisions>`` pairs
  (``robot.srdf_path``: nullspace's own self-collision skips them too), and pairs that already
  overlap at ``q0`` (a modelling shortcut at a joint, which would otherwise lock it; each is
  named in ``warnings``). The floor and the *mobile* platform do not collide either: the
  planar base joints carry the platform's weight, as its wheels would, and a sliding
  platform-floor contact would add a friction that rolling wheels do not feel. A scenario's
  ``[[obstacles]]`` are not in the model.
* **Drives** as :mod:`.drives` describes.
* **Integration.** ``implicitfast`` (the integrator MuJoCo recommends for velocity servos),
  ``timestep`` 1 ms by default.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ElementTree
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

from ._engine import import_mujoco
from .assets import mesh_search_paths, prepared_urdf
from .drives import (
    actuator_id,
    add_drives,
    compensate_gravity,
    hold_values,
    mass_matrix,
    tune_drives,
)
from .plant import (
    BASE_DRIVE_SITE,
    BASE_X_JOINT,
    BASE_Y_JOINT,
    BASE_YAW_JOINT,
    FloatArray,
    MujocoPlant,
    coordinate_addresses,
)

if TYPE_CHECKING:
    from .._core import Robot, Scenario

StrPath = Union[str, "os.PathLike[str]"]

FLOOR_GEOM = "nullspace_floor"
GRAVITY = 9.81  # m/s^2
MASS_DENSITY = 1000.0  # kg/m^3, MuJoCo's default geom density; used for the mass-only capsules


def build_model(
    robot: "Robot",
    urdf_path: Optional[StrPath] = None,
    q0: Optional[npt.ArrayLike] = None,
    *,
    timestep: float = 0.001,
    velocity_time_constant: float = 0.01,
    link_radius: float = 0.04,
    gravity_compensation: bool = True,
    saturate_velocity: bool = True,
    srdf_path: Optional[StrPath] = None,
    exclude_initial_contacts: bool = True,
    compiler: Optional[Mapping[str, Any]] = None,
) -> MujocoPlant:
    """Builds the MuJoCo model of ``robot`` from the URDF it was loaded from.

    Args:
        robot: the loaded `nullspace.Robot` (its base kind, base link, chain, tip, files).
        urdf_path: the URDF to import; ``robot.urdf_path`` when None.
        q0: the coordinates at which the servo gains are computed (zeros when None).
        timestep: MuJoCo's physics step, s.
        velocity_time_constant: time constant of every velocity servo, s; the gains are
            ``inertia / velocity_time_constant`` (mass of the whole robot for the platform's
            translation, its yaw inertia for ``w``, each joint's inertia at ``q0``).
        link_radius: radius of the mass-only capsules of massless links, m.
        gravity_compensation: whether the arm drives compensate gravity.
        saturate_velocity: whether the drives clip their commands to the robot's velocity
            limits (``robot.velocity_limits``), as real drives stop at their rated speed.
        srdf_path: an SRDF whose ``<disable_collisions>`` link pairs MuJoCo should not
            collide, as nullspace's self-collision skips them; ``robot.srdf_path`` when None.
        exclude_initial_contacts: whether link pairs that already overlap at ``q0`` are left out
            of contact (each with a warning): overlapping shapes at the start are a modelling
            shortcut (two links meeting at a joint), and would lock the joints from the
            first step.
        compiler: MuJoCo compiler options set on the spec before it is compiled, by name
            (``{"balanceinertia": True, "inertiafromgeom": "auto"}``: a URDF whose inertias
            MuJoCo refuses, as PR2's ``sensor_mount_link``, compiles with them);
            ``inertiafromgeom`` takes ``True``, ``False`` or ``"auto"``. An unknown name is a
            ``ValueError`` listing the known ones.

    Returns:
        the compiled model and its coordinate maps.
    """
    mujoco = import_mujoco()
    urdf_path = _required_path(urdf_path, robot.urdf_path, f"robot `{robot.name}` has no URDF")
    srdf_path = Path(srdf_path) if srdf_path is not None else robot.srdf_path
    urdf_text, meshes, warnings = prepared_urdf(urdf_path, mesh_search_paths(robot))
    spec = mujoco.MjSpec.from_string(urdf_text, assets=meshes)
    spec.compiler.fusestatic = False  # keep every URDF link (the tool, the base) as a body
    # Visual shapes are already gone (prepared_urdf); MuJoCo's discardvisual would also drop the
    # non-colliding mass capsules, before (MuJoCo 3.3) or after (4.1) taking their inertia.
    spec.compiler.discardvisual = False
    # A massless frame link (a tool point, a mounting flange) welded to a moving link is
    # refused by some MuJoCo releases: a milligram changes nothing and satisfies them all.
    spec.compiler.boundmass = 1e-6
    spec.compiler.boundinertia = 1e-12
    _set_compiler_options(spec, compiler or {}, mujoco)
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = [0.0, 0.0, -GRAVITY]

    roots = list(spec.worldbody.bodies)
    if len(roots) != 1:
        raise ValueError(f"{urdf_path}: expected one root link, MuJoCo found {len(roots)}")
    root = roots[0]
    urdf_joints = [joint.name for joint in spec.joints]
    missing = sorted({joint.name for joint in robot.joints} - set(urdf_joints))
    if missing:
        raise ValueError(
            f"{urdf_path}: MuJoCo's import has no joint {missing} (it has {urdf_joints})"
        )

    for body in spec.bodies:
        massless = not body.explicitinertial and len(list(body.geoms)) == 0
        if body.name != "world" and massless and len(list(body.joints)) > 0:
            _add_mass_capsules(body, link_radius)

    root_pose, root_to_base = _place_root(spec, root, robot, urdf_path)
    _add_floor(spec, height=float(root_pose[2, 3]))
    if robot.base_kind != "fixed":
        _add_base_joints(spec, root, root_pose, root_to_base)
    if gravity_compensation:
        compensate_gravity(spec, root.name, urdf_joints)
    drives = add_drives(spec, robot, urdf_joints)
    if srdf_path is not None:
        body_names = {body.name for body in spec.bodies}
        for first, second in srdf_disabled_pairs(srdf_path):
            if first in body_names and second in body_names and first != second:
                spec.add_exclude(bodyname1=first, bodyname2=second)

    # Inertias at q0 give each servo the same time constant.
    model = spec.compile()
    data = mujoco.MjData(model)
    q_start = np.zeros(robot.nq) if q0 is None else np.asarray(q0, dtype=float)
    qpos_address, _ = coordinate_addresses(model, robot)
    data.qpos[qpos_address] = q_start
    mujoco.mj_forward(model, data)
    inertia = mass_matrix(model, data)
    if exclude_initial_contacts:
        warnings += _exclude_initial_contacts(spec, model, data)
    tune_drives(drives, model, inertia, robot, root.name, velocity_time_constant, saturate_velocity)

    model = spec.compile()
    qpos_address, dof_address = coordinate_addresses(model, robot)
    tool_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, robot.tip_link)
    if tool_body < 0:
        raise ValueError(f"{urdf_path}: MuJoCo has no body `{robot.tip_link}` (the tip link)")
    return MujocoPlant(
        model=model,
        robot=robot,
        urdf_path=urdf_path,
        qpos_address=qpos_address,
        dof_address=dof_address,
        base_kind=robot.base_kind,
        base_actuators=tuple(actuator_id(model, a) for a in drives.base),
        arm_actuators=tuple(actuator_id(model, a) for a in drives.arm),
        hold_actuators=hold_values(model, drives, robot, q_start),
        tool_body=int(tool_body),
        warnings=tuple(warnings),
    )


def model_for_scenario(scenario: "Scenario", **options: Any) -> MujocoPlant:
    """:func:`build_model` for a scenario's robot (its URDF and SRDF), the servo gains
    computed at the scenario's ``q0``; ``options`` as :func:`build_model` takes them."""
    return build_model(scenario.robot, q0=scenario.q0, **options)


def srdf_disabled_pairs(srdf_path: StrPath) -> list[tuple[str, str]]:
    """The link pairs of an SRDF's `<disable_collisions>` elements."""
    root = ElementTree.parse(srdf_path).getroot()
    return [
        (element.get("link1", ""), element.get("link2", ""))
        for element in root.iter("disable_collisions")
    ]


def _required_path(given: Optional[StrPath], default: Optional[Path], missing: str) -> Path:
    if given is not None:
        return Path(given)
    if default is None:
        raise ValueError(missing)
    return default


def _pose_of(position: FloatArray, rotation: FloatArray) -> FloatArray:
    pose = np.eye(4)
    pose[:3, :3] = rotation
    pose[:3, 3] = position
    return pose


def _quaternion_of(rotation: FloatArray) -> FloatArray:
    mujoco = import_mujoco()
    quaternion = np.zeros(4)
    mujoco.mju_mat2Quat(quaternion, np.ascontiguousarray(rotation, dtype=float).reshape(9))
    return quaternion


def _add_mass_capsules(body: Any, link_radius: float) -> None:
    """Gives a massless moving link a non-colliding capsule to each child link, so that its
    mass follows its length (see the module docstring)."""
    mujoco = import_mujoco()
    ends: list[Optional[FloatArray]] = [
        end
        for end in (np.asarray(child.pos, dtype=float) for child in body.bodies)
        if np.linalg.norm(end) > 1e-6
    ]
    for end in ends or [None]:
        geom = body.add_geom()
        geom.contype, geom.conaffinity, geom.group = 0, 0, 3
        geom.density = MASS_DENSITY
        geom.size = [link_radius, 0.0, 0.0]
        if end is None:  # a link that ends the chain or whose children sit at its origin
            geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
        else:
            geom.type = mujoco.mjtGeom.mjGEOM_CAPSULE
            geom.fromto = [0.0, 0.0, 0.0, *end]


def _place_root(
    spec: Any, root: Any, robot: "Robot", urdf_path: Path
) -> tuple[FloatArray, FloatArray]:
    """Moves the URDF root so that the base link is where nullspace's kinematics put it at
    ``q = 0``; returns the root's new world pose and the base link's pose in the root's frame."""
    mujoco = import_mujoco()
    probe = spec.compile()
    probe_data = mujoco.MjData(probe)
    mujoco.mj_kinematics(probe, probe_data)
    base_id = mujoco.mj_name2id(probe, mujoco.mjtObj.mjOBJ_BODY, robot.base_link)
    root_id = mujoco.mj_name2id(probe, mujoco.mjtObj.mjOBJ_BODY, root.name)
    if base_id < 0:
        raise ValueError(f"{urdf_path}: MuJoCo has no body `{robot.base_link}` (the base link)")
    root_pose = _pose_of(probe_data.xpos[root_id], probe_data.xmat[root_id].reshape(3, 3))
    base_pose = _pose_of(probe_data.xpos[base_id], probe_data.xmat[base_id].reshape(3, 3))
    root_to_base: FloatArray = np.linalg.inv(root_pose) @ base_pose
    wanted_base = np.asarray(robot.pose(np.zeros(robot.nq), robot.base_link), dtype=float)
    new_root = wanted_base @ np.linalg.inv(root_to_base)
    root.pos = new_root[:3, 3]
    root.quat = _quaternion_of(new_root[:3, :3])
    return new_root, root_to_base


def _add_floor(spec: Any, height: float) -> None:
    mujoco = import_mujoco()
    floor = spec.worldbody.add_geom()
    floor.name = FLOOR_GEOM
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [0.0, 0.0, 1.0]  # 0 half-sizes: an infinite plane
    floor.pos = [0.0, 0.0, height]


def _add_base_joints(spec: Any, root: Any, root_pose: FloatArray, root_to_base: FloatArray) -> None:
    """The planar joints of a mobile base on the root body (world x and y axes and the
    vertical through the base link, written in the root's frame), the drive site at the
    base link, and no contact between the platform and the floor."""
    mujoco = import_mujoco()
    to_root = root_pose[:3, :3].T
    anchor = root_to_base[:3, 3]
    for name, kind, axis in (
        (BASE_X_JOINT, mujoco.mjtJoint.mjJNT_SLIDE, to_root @ [1.0, 0.0, 0.0]),
        (BASE_Y_JOINT, mujoco.mjtJoint.mjJNT_SLIDE, to_root @ [0.0, 1.0, 0.0]),
        (BASE_YAW_JOINT, mujoco.mjtJoint.mjJNT_HINGE, to_root @ [0.0, 0.0, 1.0]),
    ):
        joint = root.add_joint()
        joint.name, joint.type, joint.axis, joint.pos = name, kind, axis, anchor
    site = root.add_site()
    site.name = BASE_DRIVE_SITE
    site.pos = anchor
    site.quat = _quaternion_of(root_to_base[:3, :3])
    spec.add_exclude(bodyname1="world", bodyname2=root.name)


def _exclude_initial_contacts(spec: Any, model: Any, data: Any) -> list[str]:
    """Leaves out of contact the link pairs that overlap at ``data``'s state (after
    ``mj_forward``); a link on the floor is kept (a real contact). One message each."""
    warnings = []
    overlapping = sorted(
        {
            tuple(
                sorted(
                    (
                        model.body(model.geom_bodyid[contact.geom1]).name,
                        model.body(model.geom_bodyid[contact.geom2]).name,
                    )
                )
            )
            for contact in data.contact[: data.ncon]
        }
    )
    for first, second in overlapping:
        if "world" in (first, second):
            link = second if first == "world" else first
            warnings.append(f"link `{link}` touches the floor at q0")
        elif first != second:
            spec.add_exclude(bodyname1=first, bodyname2=second)
            warnings.append(
                f"links `{first}` and `{second}` overlap at q0: their contact is left out"
            )
    return warnings


def _set_compiler_options(spec: Any, options: Mapping[str, Any], mujoco: Any) -> None:
    """Sets MuJoCo compiler options on ``spec`` by name (see :func:`build_model`)."""
    known = sorted(name for name in dir(spec.compiler) if not name.startswith("_"))
    for name, value in options.items():
        if name not in known:
            raise ValueError(f"unknown MuJoCo compiler option `{name}` (known: {', '.join(known)})")
        if name == "inertiafromgeom":
            choices = {
                True: mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE,
                False: mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE,
                "true": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE,
                "false": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE,
                "auto": mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_AUTO,
            }
            key = value.lower() if isinstance(value, str) else value
            if key not in choices:
                raise ValueError(
                    f"MuJoCo compiler option `inertiafromgeom` is {value!r}; "
                    "give True, False or \"auto\""
                )
            value = choices[key]
        try:
            setattr(spec.compiler, name, value)
        except (TypeError, ValueError) as error:
            raise ValueError(f"MuJoCo compiler option `{name}` = {value!r}: {error}") from error
