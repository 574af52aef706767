"""nullspace: redundancy resolution of mobile manipulators, a Rust core driven from numpy.

The package mirrors the Rust library (docs/python.md):

* :class:`Robot` loads a robot (a ``robot.toml`` manifest, or a URDF with its base and tip
  links) and gives its pose, Jacobian and manipulability as numpy arrays;
* :class:`Controller` is the tracking controller: tasks with priorities, secondary objectives,
  limits and a solver (the closed form or the QP), built from the same data as a scenario
  file's sections and stepped with ``step(q, targets)``;
* :class:`Scenario` reads a scenario file and runs it as ``nullspace run`` does
  (:class:`RunResult`: its ``summary.json`` and ``trajectory.csv``), or gives its controller
  and targets to drive another plant (:mod:`nullspace.mujoco`);
* :func:`sweep` runs a grid of overrides, locally or on a Dask cluster.

>>> import numpy as np, nullspace
>>> robot = nullspace.Robot.load("robots/akasha/robot.toml")
>>> controller = nullspace.Controller(
...     robot, [{"name": "tool", "kind": "position", "frame": "tool", "gains": [0.9]}],
...     period=0.1)
>>> command, report = controller.step(robot_q := np.zeros(6), [np.array([0.7, 0.1, 0.4])])
"""

from ._core import (
    ConfigError,
    ControlError,
    Controller,
    Joint,
    NullspaceError,
    Robot,
    RobotError,
    RunResult,
    Scenario,
    ScenarioError,
    StepReport,
    TaskReport,
    __version__,
)
from .sweep import SweepTable, sweep

__all__ = [
    "ConfigError",
    "ControlError",
    "Controller",
    "Joint",
    "NullspaceError",
    "Robot",
    "RobotError",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "StepReport",
    "SweepTable",
    "TaskReport",
    "__version__",
    "sweep",
]
