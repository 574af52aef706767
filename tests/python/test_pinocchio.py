"""Forward kinematics and Jacobians of every shipped robot against Pinocchio.

Pinocchio (the `pin` package on PyPI, BSD-2-Clause) is an independent implementation of rigid
body kinematics with its own URDF parser. For each `robots/*/robot.toml` we build a Pinocchio
model from the same URDF, map our coordinates `q` and inputs `v` onto Pinocchio's, and require
the world pose and the 6 x nv Jacobian of the tool and of every link to agree to 1e-9 at many
random configurations. A disagreement means one of the two reads the URDF or composes the
kinematics differently, so the tolerance is not to be loosened to make a failure go away.

How our conventions map onto Pinocchio's (docs/robot-manifest.md, docs/math.md):

- a mobile base is a planar root joint on the URDF root link: Pinocchio's `q` is
  `[x, y, cos psi, sin psi]` and its velocity `[vx, vy, w]` in the joint's (the base link's)
  frame. Our unicycle inputs `(u, w)` are that velocity with `vy = 0`; our omnidirectional
  inputs `(vx, vy, w)` are in the base frame too, so they are that velocity as they are;
- our Jacobian rows are `vx vy vz wx wy wz` of the frame origin on world axes, which is
  Pinocchio's `LOCAL_WORLD_ALIGNED` frame Jacobian;
- arm joints are matched by name (our `robot.joints`); every other moving joint of the URDF is
  locked by `buildReducedModel`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip(
    "pinocchio",
    reason="Pinocchio is not installed (pip install pin): the FK cross-check is not run",
)
try:
    import tomllib  # Python 3.11+
except ModuleNotFoundError:  # the package supports 3.9: tomli is the same parser
    tomllib = pytest.importorskip("tomli")
import nullspace  # noqa: E402  (after the skips: without Pinocchio nothing here can run)

REPO = Path(__file__).resolve().parents[2]
MANIFESTS = sorted(REPO.glob("robots/*/robot.toml"))
# The robots this file was written against: a robot added later is tested automatically (the
# glob), one removed or renamed makes `test_every_shipped_robot_is_covered` fail, not pass
# silently on fewer robots.
EXPECTED_ROBOTS = {"akasha", "dual-panda", "mobile-ur5", "omni-panda", "tiago-like"}

TOLERANCE = 1e-9
CONFIGURATIONS = 200  # random configurations per robot
# Base x and y drawn in [-3, 3] m: away from the world origin, so that a turn column `w` taken
# about the wrong point (the origin instead of the base) shows.
BASE_RANGE = 3.0


@dataclass
class PinocchioTwin:
    """A Pinocchio model of one of our robots and the maps between the two."""

    model: object  # pin.Model
    data: object  # pin.Data
    base_kind: str
    # Pinocchio index of each of our arm joints in its q and in its v, in our order.
    joint_idx_q: list[int]
    joint_idx_v: list[int]
    # v_pinocchio = input_map @ v_ours (constant: the base velocity is in the base frame).
    input_map: np.ndarray

    def configuration(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio's q for our coordinates `q`."""
        q_pin = pin.neutral(self.model)
        arm = q
        if self.base_kind != "fixed":
            x, y, psi = q[:3]
            q_pin[:4] = [x, y, math.cos(psi), math.sin(psi)]
            arm = q[3:]
        for value, iq in zip(arm, self.joint_idx_q):
            q_pin[iq] = value
        return q_pin

    def frame_id(self, link: str) -> int:
        # A URDF link is a BODY frame in Pinocchio (its joints have JOINT / FIXED_JOINT frames).
        assert self.model.existFrame(link, pin.BODY), f"Pinocchio has no body frame `{link}`"
        return self.model.getFrameId(link, pin.BODY)

    def pose_and_jacobian(self, q: np.ndarray, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World pose (4 x 4) and our-input-space Jacobian (6 x nv ours) of `link`'s origin."""
        q_pin = self.configuration(q)
        fid = self.frame_id(link)
        pin.forwardKinematics(self.model, self.data, q_pin)
        pin.updateFramePlacements(self.model, self.data)
        pose = self.data.oMf[fid].homogeneous.copy()
        pin.computeJointJacobians(self.model, self.data, q_pin)
        jac = pin.getFrameJacobian(self.model, self.data, fid, pin.LOCAL_WORLD_ALIGNED)
        return pose, jac @ self.input_map


def manifest_of(path: Path) -> dict:
    with path.open("rb") as f:
        return tomllib.load(f)


def build_twin(robot: "nullspace.Robot", urdf: Path) -> PinocchioTwin:
    """A Pinocchio model of `robot` from `urdf`, reduced to `robot`'s joints."""
    mobile = robot.base_kind != "fixed"
    if mobile:
        full = pin.buildModelFromUrdf(str(urdf), pin.JointModelPlanar())
    else:
        full = pin.buildModelFromUrdf(str(urdf))
    ours = [j.name for j in robot.joints]
    kept = set(ours) | ({"root_joint"} if mobile else set())
    lock = [full.getJointId(name) for name in full.names[1:] if name not in kept]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    for name in ours:
        assert model.existJointName(name), f"{urdf.name}: Pinocchio has no joint `{name}`"
    joint_ids = [model.getJointId(name) for name in ours]
    for jid in joint_ids:
        # One coordinate per joint; a continuous joint (Pinocchio's cos/sin pair) would need
        # its own mapping, and none of the shipped robots has one on its chain.
        assert model.joints[jid].nq == 1 and model.joints[jid].nv == 1, model.names[jid]
    joint_idx_q = [model.joints[jid].idx_q for jid in joint_ids]
    joint_idx_v = [model.joints[jid].idx_v for jid in joint_ids]

    input_map = np.zeros((model.nv, robot.nv))
    n_base = len(robot.input_names) - len(ours)
    if robot.base_kind == "unicycle":
        input_map[0, 0] = 1.0  # u: the planar joint's local vx
        input_map[2, 1] = 1.0  # w: its yaw rate; no sideways vy
    elif robot.base_kind == "omnidirectional":
        input_map[0:3, 0:3] = np.eye(3)  # vx, vy in the base frame, w
    for k, iv in enumerate(joint_idx_v):
        input_map[iv, n_base + k] = 1.0
    if mobile:
        # The planar joint sits on the URDF root link; our base reference is the manifest's
        # base link. They coincide only if the base link is that root, which holds for every
        # shipped robot; a robot where it does not would need another mapping.
        assert model.names[1] == "root_joint"
        assert model.existFrame(robot.base_link, pin.BODY), robot.base_link
        base = model.frames[model.getFrameId(robot.base_link, pin.BODY)]
        assert base.parentJoint == 1 and np.allclose(base.placement.homogeneous, np.eye(4)), (
            f"{urdf.name}: base link `{robot.base_link}` is not the URDF root: map it first"
        )
    return PinocchioTwin(
        model, model.createData(), robot.base_kind, joint_idx_q, joint_idx_v, input_map
    )


def random_configurations(robot: "nullspace.Robot", count: int, seed: int) -> list[np.ndarray]:
    """`count` configurations within our position limits; unlimited joints in [-pi, pi]."""
    rng = np.random.default_rng(seed)
    lower, upper = robot.position_limits
    lower = np.where(np.isfinite(lower), lower, -math.pi)
    upper = np.where(np.isfinite(upper), upper, math.pi)
    if robot.base_kind != "fixed":
        lower[:2], upper[:2] = -BASE_RANGE, BASE_RANGE
    return [rng.uniform(lower, upper) for _ in range(count)]


def compare_kinematics(robot, twin, frames, configurations):
    """Largest |ours - Pinocchio| over the poses and Jacobians; raises at the first failure."""
    worst_pose = worst_jac = 0.0
    for q in configurations:
        for frame in frames:
            pose_ref, jac_ref = twin.pose_and_jacobian(q, frame)
            pose = robot.pose(q, frame)
            jac = robot.jacobian(q, frame)
            assert pose.shape == (4, 4) and jac.shape == (6, robot.nv)
            d_pose = float(np.max(np.abs(pose - pose_ref)))
            d_jac = float(np.max(np.abs(jac - jac_ref)))
            assert d_pose <= TOLERANCE and d_jac <= TOLERANCE, (
                f"{robot.name}: frame `{frame}` at q = {q.tolist()}: "
                f"pose differs by {d_pose:.3e}, Jacobian by {d_jac:.3e}\n"
                f"ours pose\n{pose}\nPinocchio pose\n{pose_ref}\n"
                f"ours J\n{jac}\nPinocchio J (our inputs)\n{jac_ref}"
            )
            worst_pose, worst_jac = max(worst_pose, d_pose), max(worst_jac, d_jac)
    return worst_pose, worst_jac


def test_every_shipped_robot_is_covered():
    names = {path.parent.name for path in MANIFESTS}
    assert EXPECTED_ROBOTS <= names, f"missing manifests: {EXPECTED_ROBOTS - names}"


@pytest.fixture(params=MANIFESTS, ids=lambda p: p.parent.name, scope="module")
def robot_and_twin(request):
    manifest_path = request.param
    manifest = manifest_of(manifest_path)
    robot = nullspace.Robot.load(manifest_path)
    twin = build_twin(robot, manifest_path.parent / manifest["urdf"])
    return manifest_path, manifest, robot, twin


def test_fk_and_jacobian_match_pinocchio(robot_and_twin, record_property):
    path, manifest, robot, twin = robot_and_twin
    # The tool, then every link our model knows (base link, fixed-joint links, both arms).
    frames = [robot.tip_link] + [name for name in robot.link_names if name != robot.tip_link]
    assert len(frames) >= 3
    seed = sum(path.parent.name.encode())  # a fixed seed per robot
    configurations = random_configurations(robot, CONFIGURATIONS, seed)
    worst_pose, worst_jac = compare_kinematics(robot, twin, frames, configurations)
    record_property("max_pose_deviation", worst_pose)
    record_property("max_jacobian_deviation", worst_jac)
    print(f"{robot.name}: {len(frames)} frames x {len(configurations)} q: "
          f"max |dT| = {worst_pose:.2e}, max |dJ| = {worst_jac:.2e}")


def test_tool_is_the_default_frame(robot_and_twin):
    _, _, robot, _ = robot_and_twin
    q = random_configurations(robot, 1, 7)[0]
    np.testing.assert_array_equal(robot.pose(q), robot.pose(q, robot.tip_link))
    np.testing.assert_array_equal(robot.jacobian(q), robot.jacobian(q, robot.tip_link))


def test_manipulability_matches_pinocchio(robot_and_twin):
    _, _, robot, twin = robot_and_twin
    for q in random_configurations(robot, 50, 11):
        _, jac = twin.pose_and_jacobian(q, robot.tip_link)
        jp = jac[:3]  # position rows, every input (base and arm)
        expected = math.sqrt(max(np.linalg.det(jp @ jp.T), 0.0))
        assert expected > 1e-6, "a random configuration should not be singular"
        assert robot.manipulability(q) == pytest.approx(expected, rel=1e-9, abs=1e-12)


def test_exact_integration_matches_pinocchio(robot_and_twin):
    """Our `exact` plant holds the inputs for dt: for the base that is the SE(2) exponential
    of the body twist, which is what Pinocchio's `integrate` does on a planar joint."""
    _, _, robot, twin = robot_and_twin
    rng = np.random.default_rng(5)
    worst = 0.0
    for q in random_configurations(robot, 50, 13):
        v = rng.uniform(-1.0, 1.0, robot.nv)
        dt = rng.uniform(0.01, 0.5)  # up to a quarter turn of the base in one step
        q_next = robot.integrate(q, v, dt)
        ref = pin.integrate(twin.model, twin.configuration(q), twin.input_map @ v * dt)
        ours = twin.configuration(q_next)  # psi as (cos, sin): no 2 pi ambiguity
        worst = max(worst, float(np.max(np.abs(ours - ref))))
        assert np.max(np.abs(ours - ref)) <= TOLERANCE, (q.tolist(), v.tolist(), dt, ours - ref)
    print(f"{robot.name}: integrate max deviation {worst:.2e}")


def test_limits_are_the_urdf_limits_with_manifest_overrides(robot_and_twin):
    """Our position and velocity limits are Pinocchio's URDF limits, except where the
    manifest's `[joint_limits]` says otherwise (mobile-ur5 overrides `elbow_joint`)."""
    _, manifest, robot, twin = robot_and_twin
    overrides = manifest.get("joint_limits", {})
    lower, upper = robot.position_limits
    velocity = robot.velocity_limits
    n_base_q = robot.nq - len(robot.joints)
    n_base_v = robot.nv - len(robot.joints)
    assert np.all(np.isinf(lower[:n_base_q])) and np.all(np.isinf(upper[:n_base_q]))
    for k, joint in enumerate(robot.joints):
        iq, iv = twin.joint_idx_q[k], twin.joint_idx_v[k]
        want_lower = overrides.get(joint.name, {}).get("lower", twin.model.lowerPositionLimit[iq])
        want_upper = overrides.get(joint.name, {}).get("upper", twin.model.upperPositionLimit[iq])
        # A URDF velocity of 0 (or none) stays 0 in Pinocchio; we read it as unlimited
        # (docs/robot-manifest.md, "Limits").
        urdf_velocity = twin.model.velocityLimit[iv] or math.inf
        want_velocity = overrides.get(joint.name, {}).get("velocity", urdf_velocity)
        assert lower[n_base_q + k] == pytest.approx(want_lower, abs=1e-12), joint.name
        assert upper[n_base_q + k] == pytest.approx(want_upper, abs=1e-12), joint.name
        assert velocity[n_base_v + k] == pytest.approx(want_velocity, abs=1e-12), joint.name


def test_mobile_ur5_elbow_override_is_applied():
    # Guards the test above against a manifest that silently lost its override.
    robot = nullspace.Robot.load(REPO / "robots/mobile-ur5/robot.toml")
    i = robot.coordinate_names.index("elbow_joint")
    assert robot.position_limits[0][i] == 0.3 and robot.position_limits[1][i] == 2.9


@pytest.mark.parametrize(
    "urdf, base_link, tip_link",
    [
        # The Panda from its root link: the world is the URDF root.
        ("robots/omni-panda/omni_panda.urdf", "base_link", "panda_flange"),
        # The right arm of the dual Panda from its own, tilted, mount: the world is the
        # `right_link0` frame, and the left arm is not part of the robot (locked in Pinocchio).
        ("robots/dual-panda/dual_panda.urdf", "right_link0", "right_tcp"),
    ],
    ids=["omni-panda-root", "dual-panda-right-arm"],
)
def test_bare_urdf_fixed_base_matches_pinocchio(urdf, base_link, tip_link):
    robot = nullspace.Robot.load(REPO / urdf, base_link=base_link, tip_link=tip_link)
    assert robot.base_kind == "fixed" and robot.nq == robot.nv == 7
    assert robot.base_link == base_link and robot.tip_link == tip_link
    twin = build_twin(robot, REPO / urdf)
    assert twin.model.nq == 7  # the other arm locked away

    # Our world is the base link's frame; Pinocchio's is the URDF root. The base link hangs
    # from the root by fixed joints only, so the offset between the two worlds is constant.
    base_fid = twin.frame_id(base_link)
    assert twin.model.frames[base_fid].parentJoint == 0
    world_from_base = twin.model.frames[base_fid].placement.homogeneous
    base_from_world = np.linalg.inv(world_from_base)
    rot = base_from_world[:3, :3]
    to_base_axes = np.kron(np.eye(2), rot)  # both the linear and the angular rows

    frames = [tip_link] + [n for n in robot.link_names if n != tip_link]
    worst = 0.0
    for q in random_configurations(robot, CONFIGURATIONS, 3):
        for frame in frames:
            pose_ref, jac_ref = twin.pose_and_jacobian(q, frame)
            pose_ref = base_from_world @ pose_ref
            jac_ref = to_base_axes @ jac_ref
            d = max(np.max(np.abs(robot.pose(q, frame) - pose_ref)),
                    np.max(np.abs(robot.jacobian(q, frame) - jac_ref)))
            assert d <= TOLERANCE, (
                f"{urdf} {base_link}->{tip_link}: `{frame}` at {q.tolist()}: {d:.3e}"
            )
            worst = max(worst, d)
    print(f"{urdf} ({base_link} -> {tip_link}): max deviation {worst:.2e}")
