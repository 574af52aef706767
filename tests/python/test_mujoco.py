"""nullspace's controller closed on MuJoCo (nullspace.mujoco): the shipped robots import with
the same kinematics, the loop tracks on physics about as well as on the exact plant, the
measured q is MuJoCo's, and contacts are real.

Skipped, with the reason shown, where the `mujoco` package cannot be imported.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

mujoco = pytest.importorskip(
    "mujoco",
    reason="MuJoCo is not installed (pip install mujoco): the closed loop on MuJoCo is not tested",
)

import nullspace  # noqa: E402
from nullspace.mujoco import (  # noqa: E402
    build_model,
    error_statistics,
    exact_plant_run,
    kinematics_gap,
    model_for_scenario,
    run_closed_loop,
)

REPOSITORY = Path(__file__).resolve().parents[2]
EXPERIMENT1 = REPOSITORY / "robots/akasha/experiment1.toml"
PANDA_POSE = REPOSITORY / "examples/python/panda_pose.toml"


def closed_loop_and_exact(path: Path, sets: list[str]) -> dict:
    scenario = nullspace.Scenario.load(path, sets)
    exact = exact_plant_run(scenario)
    loop = run_closed_loop(scenario)
    settle = exact["settle_time"]
    return {
        "scenario": scenario,
        "loop": loop,
        "exact": exact,
        "settle": settle,
        "mujoco": loop.statistics(settle),
        "reference": error_statistics(exact["t"], exact["error_norm"], settle),
    }


# 12 s: past the 6.6 s settle time of W = 0.9, and through the stretch (9-15 s) where the path
# asks q2 for more than its 2.8 rad upper limit.
EXPERIMENT1_SETS = ["duration=12"]


@pytest.fixture(scope="module")
def experiment1_qp() -> dict:
    """Experiment 1 with the QP, which holds the joint limits: comparable on both plants."""
    return closed_loop_and_exact(EXPERIMENT1, EXPERIMENT1_SETS + ["solver=qp"])


@pytest.fixture(scope="module")
def experiment1_pinv() -> dict:
    """Experiment 1 as the paper runs it: the pseudo-inverse only reports the limits it breaks."""
    return closed_loop_and_exact(EXPERIMENT1, EXPERIMENT1_SETS)


@pytest.fixture(scope="module")
def panda_pose() -> dict:
    return closed_loop_and_exact(PANDA_POSE, ["duration=10"])


@pytest.mark.parametrize(
    "manifest",
    sorted(str(p.relative_to(REPOSITORY)) for p in REPOSITORY.glob("robots/*/robot.toml")),
)
def test_shipped_robots_import_with_our_kinematics(manifest: str) -> None:
    robot = nullspace.Robot.load(REPOSITORY / manifest)
    plant = build_model(robot)
    lower, upper = robot.position_limits
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = rng.uniform(np.maximum(lower, -2.0), np.minimum(upper, 2.0))
        assert kinematics_gap(plant, q) < 1e-9


def test_panda_fixed_base_imports_with_our_kinematics() -> None:
    scenario = nullspace.Scenario.load(PANDA_POSE)
    plant = model_for_scenario(scenario)
    assert plant.base_kind == "fixed" and len(plant.arm_actuators) == 7
    assert kinematics_gap(plant, scenario.q0) < 1e-9


def test_control_period_is_many_physics_steps(experiment1_qp: dict, panda_pose: dict) -> None:
    for result, period, physics_steps in ((experiment1_qp, 0.1, 100), (panda_pose, 0.05, 50)):
        loop = result["loop"]
        assert loop.period == pytest.approx(period)
        assert round(loop.period / loop.timestep) == physics_steps


# Bounds: measured (MuJoCo 4.1, 1 ms step, 10 ms servos) with about a factor 2 of margin.
# Experiment 1 with the QP, 12 s: 6.9 mm after settling on MuJoCo, 4.2 mm on the exact plant (1.6x).
# Panda pose: 0.40 mm and 1.2 mrad on MuJoCo, 0.23 mm and 0.27 mrad on the exact plant.


def test_experiment1_tracks_on_mujoco(experiment1_qp: dict) -> None:
    mujoco_error, exact_error = experiment1_qp["mujoco"], experiment1_qp["reference"]
    assert mujoco_error["max_after_settling"] < 15e-3
    assert mujoco_error["max_after_settling"] < 3 * exact_error["max_after_settling"]
    assert mujoco_error["final"] < 5e-3


def test_panda_pose_tracks_on_mujoco(panda_pose: dict) -> None:
    mujoco_error, exact_error = panda_pose["mujoco"], panda_pose["reference"]
    assert mujoco_error["max_after_settling"] < 1e-3
    assert mujoco_error["max_after_settling"] < 3 * exact_error["max_after_settling"]
    orientation = panda_pose["loop"].orientation_statistics(panda_pose["settle"])
    assert orientation is not None and orientation["max_after_settling"] < 3e-3


def test_stiffer_servos_approach_the_exact_plant(experiment1_qp: dict) -> None:
    """The gap to the exact plant is the servos' lag: with 2 ms servos instead of 10 ms, the
    error after settling comes within 15 % of the exact plant's (measured: 4.46 vs 4.23 mm;
    5 ms: 5.15 mm, 10 ms: 6.93 mm, 20 ms: 11.8 mm)."""
    scenario = experiment1_qp["scenario"]
    stiff = run_closed_loop(scenario, velocity_time_constant=0.002).statistics(
        experiment1_qp["settle"]
    )
    exact = experiment1_qp["reference"]["max_after_settling"]
    assert abs(stiff["max_after_settling"] - exact) < 0.15 * exact
    assert stiff["max_after_settling"] < experiment1_qp["mujoco"]["max_after_settling"]


def test_measured_q_comes_from_mujoco(experiment1_qp: dict) -> None:
    loop = experiment1_qp["loop"]
    gap = loop.prediction_gap[:-1]
    # The servos lag and the arm's motion pushes the platform: over no period does MuJoCo move
    # exactly as the exact plant would from the same q and command (measured: at least 3.0e-4,
    # median 4.7e-4), but it stays close.
    assert np.all(gap > 1e-5)
    assert np.median(gap) < 5e-3
    trajectory = experiment1_qp["exact"]["trajectory"]
    exact_q = np.stack(
        [trajectory[f"q.{name}"] for name in experiment1_qp["scenario"].robot.coordinate_names],
        axis=1,
    )
    assert 1e-3 < np.abs(loop.q - exact_q).max() < 0.1  # measured 0.032 (psi, q1)


def test_joint_stops_hold_what_the_pseudo_inverse_breaks(experiment1_pinv: dict) -> None:
    """The paper's law drives q2 past its 2.8 rad limit on the exact plant (which only reports
    it); MuJoCo's joint stop holds it there, and the tool falls behind by centimetres."""
    loop, trajectory = experiment1_pinv["loop"], experiment1_pinv["exact"]["trajectory"]
    upper = experiment1_pinv["scenario"].robot.position_limits[1][4]
    assert upper == pytest.approx(2.8)
    assert trajectory["q.q2"].max() > upper + 0.1  # measured 2.967
    assert loop.q[:, 4].max() < upper + 5e-3  # measured 2.801: the stop is a stiff soft constraint
    assert (
        experiment1_pinv["mujoco"]["max_after_settling"]
        > 10 * experiment1_pinv["reference"]["max_after_settling"]
    )


def test_arm_links_collide_with_the_platform() -> None:
    """Folding AKASHA's arm down behind the turret drives the forearm into the platform: the
    contact stops it, where the exact plant would pass through."""
    robot = nullspace.Robot.load(REPOSITORY / "robots/akasha/robot.toml")
    plant = build_model(robot)
    data = mujoco.MjData(plant.model)
    start = np.array([0.0, 0.0, 0.0, 3.0, 0.3, 0.0])  # arm turned backwards, over the platform
    plant.set_state(data, start)
    assert data.ncon == 0
    command = np.array([0.0, 0.0, 0.0, -0.3, -1.0])  # shoulder and elbow down, for 2 s
    plant.command(data, command)
    most_contacts = 0
    for _ in range(2000):
        mujoco.mj_step(plant.model, data)
        most_contacts = max(most_contacts, data.ncon)
    moved = plant.measured_q(data) - start
    assert most_contacts > 0
    exact = np.asarray(robot.integrate(start, command, 2.0, "exact")) - start
    assert abs(moved[5]) < 0.5 * abs(exact[5])  # the elbow stopped well short of -2 rad


def test_package_meshes_are_found_as_nullspace_finds_them(tmp_path: Path) -> None:
    """`package://` names: the URDF's folder first, then the manifest's mesh_paths, then
    ROS_PACKAGE_PATH (nullspace-kinematics' MeshOptions::resolve), as FOLDER/PKG/FILE or as
    FILE in a folder named PKG."""
    from nullspace.mujoco.assets import resolve_mesh

    urdf_folder, mesh_folder, ros_folder = (tmp_path / name for name in ("urdf", "mesh", "ros"))
    for folder in (urdf_folder / "pkg", mesh_folder / "pkg", ros_folder / "pkg"):
        (folder / "meshes").mkdir(parents=True)
    name = "package://pkg/meshes/arm.stl"
    (ros_folder / "pkg" / "meshes" / "arm.stl").write_bytes(b"")  # in a folder named `pkg`
    assert resolve_mesh(name, urdf_folder, [mesh_folder, ros_folder / "pkg"]) == (
        ros_folder / "pkg" / "meshes" / "arm.stl"
    )
    (mesh_folder / "pkg" / "meshes" / "arm.stl").write_bytes(b"")
    assert resolve_mesh(name, urdf_folder, [mesh_folder, ros_folder / "pkg"]) == (
        mesh_folder / "pkg" / "meshes" / "arm.stl"
    )
    (urdf_folder / "pkg" / "meshes" / "arm.stl").write_bytes(b"")
    assert resolve_mesh(name, urdf_folder, [mesh_folder]) == (
        urdf_folder / "pkg" / "meshes" / "arm.stl"
    )
    assert resolve_mesh("package://other/arm.stl", urdf_folder, [mesh_folder]) is None
    assert resolve_mesh("meshes/arm.stl", mesh_folder / "pkg", []) == (
        mesh_folder / "pkg" / "meshes" / "arm.stl"
    )


def akasha_copy(tmp_path: Path, edit) -> Path:
    """AKASHA's robot and experiment 1 in ``tmp_path``, its URDF text passed through ``edit``."""
    source = REPOSITORY / "robots/akasha"
    for name in ("robot.toml", "experiment1.toml"):
        (tmp_path / name).write_text((source / name).read_text())
    (tmp_path / "akasha.urdf").write_text(edit((source / "akasha.urdf").read_text()))
    return tmp_path


def test_compiler_options_reach_mujoco(tmp_path: Path) -> None:
    """A URDF whose inertia MuJoCo refuses (PR2's sensor_mount_link: A + B < C) compiles with
    `compiler={"balanceinertia": True}`; unknown options and values are refused by name."""
    folder = akasha_copy(tmp_path, lambda text: text.replace('izz="0.4"', 'izz="0.7"'))
    robot = nullspace.Robot.load(folder / "robot.toml")
    with pytest.raises(Exception, match="balanceinertia"):
        build_model(robot)
    plant = build_model(robot, compiler={"balanceinertia": True, "inertiafromgeom": "auto"})
    assert plant.model.nbody > 1
    with pytest.raises(ValueError, match="unknown MuJoCo compiler option `balanceinertias`"):
        build_model(robot, compiler={"balanceinertias": True})
    with pytest.raises(ValueError, match="inertiafromgeom"):
        build_model(robot, compiler={"inertiafromgeom": "sometimes"})


def test_an_effort_limit_gravity_needs_is_warned_once(tmp_path: Path) -> None:
    """The shoulder of an arm too weak to carry itself (PR2's did, 0.37 m off without a word):
    one warning naming the joint, not one per step."""
    def weaken(text: str) -> str:
        head, tail = text.split('<joint name="q2"', 1)
        return head + '<joint name="q2"' + tail.replace('effort="10"', 'effort="0.05"', 1)

    folder = akasha_copy(tmp_path, weaken)
    scenario = nullspace.Scenario.load(folder / "experiment1.toml", ["duration=0.5"])
    with pytest.warns(UserWarning, match="joint `q2`: gravity compensation needs") as record:
        run_closed_loop(scenario)
    assert sum("joint `q2`" in str(w.message) for w in record) == 1
