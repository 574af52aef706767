"""Closing the loop on MuJoCo: a shipped robot as a physics plant for nullspace's controller.

nullspace's own plants (`exact`, `euler`, `design`) move the robot by exactly the commanded
velocities. This package puts the same controller in front of a physics engine instead: the
robot's URDF imported by MuJoCo, with masses, velocity servos with finite gains, speed and
force limits, gravity, joint stops and contacts. Every control period the controller reads the
measured ``q`` from MuJoCo, and its command goes to MuJoCo's actuators, which MuJoCo then
integrates for ``period / timestep`` physics steps.

>>> import nullspace
>>> from nullspace.mujoco import run_closed_loop
>>> scenario = nullspace.Scenario.load("robots/akasha/experiment1.toml", ["solver=qp"])
>>> loop = run_closed_loop(scenario)            # headless: no viewer, no rendering
>>> bool(loop.error_norm[-1] < 0.005)           # m
True

The modules, each with its choices in its docstring:

* :mod:`.model`: :func:`build_model` and :func:`model_for_scenario`, the MuJoCo model from
  the robot's URDF (import, masses, placement, floor, contact exclusions);
* :mod:`.assets`: the URDF text and collision meshes handed to MuJoCo's importer (mesh lookup,
  ASCII STL and COLLADA conversion);
* :mod:`.drives`: the velocity servos of the base and the arm, their gains, rated speeds and
  gravity compensation;
* :mod:`.plant`: :class:`MujocoPlant`, the compiled model with the maps between nullspace's
  coordinates and MuJoCo's, and :func:`kinematics_gap`;
* :mod:`.loop`: :func:`run_closed_loop`, :func:`exact_plant_run`, :func:`error_statistics`
  and :class:`ClosedLoopResult`.

The `mujoco` package (``pip install 'nullspace[mujoco]'``, 3.3 or later) is imported by the
functions that need it, not here: this package imports without it.
"""

from .drives import LATERAL_GRIP_STIFFNESS
from .loop import ClosedLoopResult, error_statistics, exact_plant_run, run_closed_loop
from .model import FLOOR_GEOM, GRAVITY, MASS_DENSITY, build_model, model_for_scenario
from .plant import (
    BASE_DRIVE_SITE,
    BASE_X_JOINT,
    BASE_Y_JOINT,
    BASE_YAW_JOINT,
    MujocoPlant,
    kinematics_gap,
)

__all__ = [
    "BASE_DRIVE_SITE",
    "BASE_X_JOINT",
    "BASE_YAW_JOINT",
    "BASE_Y_JOINT",
    "ClosedLoopResult",
    "FLOOR_GEOM",
    "GRAVITY",
    "LATERAL_GRIP_STIFFNESS",
    "MASS_DENSITY",
    "MujocoPlant",
    "build_model",
    "error_statistics",
    "exact_plant_run",
    "kinematics_gap",
    "model_for_scenario",
    "run_closed_loop",
]
