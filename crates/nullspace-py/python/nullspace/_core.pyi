"""Type stubs of the native module `nullspace._core` (PyO3), re-exported by `nullspace`.

Arrays are float64 numpy arrays. Coordinates `q` are the base pose (none for a fixed base,
`x, y, psi` for a unicycle or an omnidirectional base) then the arm joints; inputs `v` are
the base inputs (`u, w` for a unicycle, `vx, vy, w` for an omnidirectional base) then the
joint rates. Jacobians are 6 x nv with rows `vx vy vz wx wy wz` on world axes, with respect
to the inputs `v`.
"""

from os import PathLike
from pathlib import Path
from typing import Any, Literal, Mapping, Sequence, TypedDict, Union, final

import numpy as np
import numpy.typing as npt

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
    "TaskReport",
    "__version__",
    "sweep_header",
    "sweep_points",
    "sweep_row",
]

_ArrayLike = npt.ArrayLike
_FloatArray = npt.NDArray[np.float64]
_StrPath = Union[str, PathLike[str]]

class PairDistance(TypedDict):
    """One kept self-collision pair at a configuration (`Robot.distances`)."""

    links: list[str]
    bodies: list[int]
    distance: float
    points: list[list[float]]
    normal: list[float]

class NullspaceError(Exception):
    """Base class of every error raised by nullspace; the message is the Rust error's."""

class RobotError(NullspaceError):
    """A robot (manifest, URDF, mesh) could not be loaded, a link or frame is unknown, or its
    kinematics were asked at invalid coordinates (a non-finite value)."""

class ScenarioError(NullspaceError):
    """A scenario could not be read, validated or run; the message names the file and field."""

class ConfigError(NullspaceError):
    """A controller's tasks, objectives, limits or solver settings are invalid; the message
    names the field (`tasks[0].gains`, `limits.position.gain`, ...)."""

class ControlError(NullspaceError):
    """A control step failed: a non-finite value in `q` or in what a task, objective or limit
    computed (the message names it). Wrong lengths and shapes are `ValueError`s."""

@final
class Joint:
    """One moving joint of the arm chain, as loaded from the URDF (fixed joints folded in), with
    the manifest's limit overrides."""

    name: str
    kind: Literal["revolute", "prismatic"]
    parent: int | None
    """Index in `Robot.joints` of the joint before it (None: it hangs from the base link)."""
    child_link: str
    """The first link it moves."""
    origin: _FloatArray
    """4 x 4 pose of the joint frame in its parent joint's frame (the base link's for a root)."""
    axis: _FloatArray
    """Unit axis in the joint frame."""
    lower: float
    upper: float
    max_velocity: float

@final
class Robot:
    """An immutable robot model: a mobile base and an arm chain from URDF.

    >>> robot = Robot.load("robots/akasha/robot.toml")
    >>> robot.nq, robot.nv
    (6, 5)
    """

    @staticmethod
    def load(
        path: _StrPath, base_link: str | None = None, tip_link: str | None = None
    ) -> Robot:
        """Loads a `robot.toml` manifest, or a bare `.urdf` (fixed base; `tip_link` needed)."""
    @property
    def name(self) -> str: ...
    @property
    def base_kind(self) -> Literal["fixed", "unicycle", "omnidirectional"]: ...
    @property
    def nq(self) -> int: ...
    @property
    def nv(self) -> int: ...
    @property
    def coordinate_names(self) -> list[str]: ...
    @property
    def input_names(self) -> list[str]: ...
    @property
    def link_names(self) -> list[str]:
        """Every link that can be a frame of `pose`, `jacobian` or a task."""
    @property
    def base_link(self) -> str: ...
    @property
    def tip_link(self) -> str: ...
    @property
    def joints(self) -> list[Joint]: ...
    @property
    def position_limits(self) -> tuple[_FloatArray, _FloatArray]:
        """Lower and upper limit of each coordinate (`-inf`/`inf` when unlimited)."""
    @property
    def velocity_limits(self) -> _FloatArray:
        """Largest absolute velocity of each input (`inf` when unlimited)."""
    @property
    def acceleration_limits(self) -> _FloatArray:
        """Largest acceleration of each input (`inf` when unlimited)."""
    @property
    def jerk_limits(self) -> _FloatArray:
        """Largest jerk of each input (`inf` when unlimited)."""
    @property
    def source_path(self) -> Path | None:
        """The file it was loaded from: its `robot.toml` manifest or its bare URDF."""
    @property
    def urdf_path(self) -> Path | None:
        """Its URDF."""
    @property
    def srdf_path(self) -> Path | None:
        """The SRDF its manifest names in `[collision] srdf`, if any."""
    @property
    def mesh_paths(self) -> list[Path]:
        """The folders its manifest's `mesh_paths` add to mesh lookup."""
    @property
    def warnings(self) -> list[str]:
        """What the loader left out (a mesh it could not read, ...), one message each."""
    def pose(self, q: _ArrayLike, frame: str | None = None) -> _FloatArray:
        """The 4 x 4 world pose of `frame` (a link name; the tool when None)."""
    def jacobian(self, q: _ArrayLike, frame: str | None = None) -> _FloatArray:
        """The 6 x nv Jacobian of `frame`'s origin (the tool when None)."""
    def manipulability(self, q: _ArrayLike) -> float:
        """Yoshikawa's manipulability of the tool's position rows, sqrt(det(J J^T))."""
    def inspect(self, q: _ArrayLike) -> dict[str, Any]:
        """The object `nullspace inspect ROBOT --q ... --json` prints."""
    def distances(self, q: _ArrayLike) -> list[PairDistance]:
        """The distance of every kept self-collision pair at `q`, in pair order (a robot with
        self-collision off raises ValueError)."""
    def integrate(
        self,
        q: _ArrayLike,
        v: _ArrayLike,
        dt: float,
        method: Literal["exact", "euler"] = "exact",
    ) -> _FloatArray:
        """The coordinates after inputs `v` held for `dt` (the `exact` or `euler` plant)."""

@final
class TaskReport:
    """How one task fared in a step."""

    name: str
    priority: int
    error: _FloatArray
    """`h_d(k) - h(k)`, one entry per row of the task."""
    error_norm: float
    residual: float
    """How far the command is from the task's rows, `|J v - b|` (0 when met)."""
    satisfied: bool
    level_status: Literal["optimal", "unsolved"]
    """Whether the task's priority level is at its optimum (`unsolved`: no certified optimum,
    the levels above it stand)."""

@final
class StepReport:
    """What the solver said about one step."""

    solver: str
    status: Literal["solved", "damped", "almost-solved"]
    """How the solve ended (`almost-solved`: a level without a certified optimum)."""
    closed_form: bool
    iterations: int
    damping: float
    """`lambda^2` the closed form added near a singularity (0 away from one)."""
    fallback: str | None
    """Why the command is the safe fallback (`QP failed: ...`, ...), or None."""
    bound_violations: int
    worst_bound_violation: float
    row_violations: int
    worst_row_violation: float
    @property
    def tasks(self) -> list[TaskReport]:
        """One report per task, in the order the tasks were given."""
    @property
    def error(self) -> _FloatArray:
        """Every task's error rows, in priority order."""

class TaskDict(TypedDict, total=False):
    """One task, as one `[[tasks]]` entry of a scenario (docs/tasks.md) without
    `trajectory`: its targets come with each `step`."""

    name: str
    kind: Literal[
        "position",
        "orientation",
        "pose",
        "relative_pose",
        "base_position",
        "base_heading",
        "posture",
    ]
    priority: int
    weight: float | list[float]
    frame: str
    relative_to: str
    gains: list[float]
    axes: list[str]
    targets: Mapping[str, float]
    frame_of_reference: Literal["world", "base"]

_Target = Union[_ArrayLike, None]
"""A task's target: for a frame task a 4 x 4 pose, a 3-vector position or a (2, 4, 4) /
(2, 3) pair `(h_d(k), h_d(k+1))` (one value means a target that does not move); None only for
a task whose targets are in its config (posture): any other task refuses it."""

@final
class Controller:
    """The tracking controller: tasks with priorities, objectives in their null space, limits
    and a solver, built once; `step_command(..., out=)` allocates nothing on the Rust side. A
    controller belongs to the thread that made it (a call from another thread raises).

    Every argument but `robot` and `period` takes the same data as the same section of a
    scenario file (docs/scenario-format.md): `tasks` as `[[tasks]]`, `objectives` as
    `[[objectives]]`, `obstacles` as `[[obstacles]]`, `limits` as `[limits]`, `qp` as `[qp]`,
    `pseudo_inverse` as `[pseudo_inverse]`, `input_weights` as `[input_weights]`.
    """

    def __new__(
        cls,
        robot: Robot,
        tasks: Sequence[TaskDict],
        *,
        period: float,
        solver: Literal["pseudo-inverse", "pinv", "qp"] = "pseudo-inverse",
        objectives: Sequence[Mapping[str, Any]] | None = None,
        obstacles: Sequence[Mapping[str, Any]] | None = None,
        limits: Mapping[str, Any] | None = None,
        qp: Mapping[str, Any] | None = None,
        pseudo_inverse: Mapping[str, Any] | None = None,
        input_weights: Mapping[str, float] | None = None,
    ) -> Controller: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def period(self) -> float: ...
    @property
    def solver(self) -> str: ...
    @property
    def task_names(self) -> list[str]: ...
    @property
    def task_kinds(self) -> list[str]:
        """Each task's kind (`position`, `pose`, `posture`, ...), in the order of `task_names`."""
    @property
    def nv(self) -> int: ...
    def step(
        self,
        q: _ArrayLike,
        targets: Sequence[_Target] | _ArrayLike | None = None,
        *,
        measured_tool: _ArrayLike | None = None,
        out: _FloatArray | None = None,
    ) -> tuple[_FloatArray, StepReport]:
        """One control step at coordinates `q`: one target per task, in the order of
        `tasks`; `measured_tool`, a measured 4 x 4 tool pose `h(k)`, replaces forward kinematics
        for tasks on the tool (those without a `frame`). Returns the command `v(k)` (written into `out` when given) and
        the report."""
    def step_command(
        self,
        q: _ArrayLike,
        targets: Sequence[_Target] | _ArrayLike | None = None,
        *,
        measured_tool: _ArrayLike | None = None,
        out: _FloatArray | None = None,
    ) -> _FloatArray:
        """`step` without building the report: the loop's fast path."""
    def set_command_history(self, command: _ArrayLike) -> None:
        """Sets the commands the acceleration and jerk limits read, as if held for two steps."""
    def bench_step(
        self,
        q: _ArrayLike,
        targets: Sequence[_Target] | _ArrayLike | None = None,
        steps: int = 10000,
    ) -> list[float]:
        """Runs `steps` steps inside Rust and times each (ns): the step without the call from
        Python, to measure the call's overhead. The controller moves on as after `steps` calls."""

@final
class RunResult:
    """One simulated run of a scenario: what `nullspace run` writes."""

    @property
    def summary(self) -> dict[str, Any]:
        """The body of `summary.json`."""
    @property
    def summary_json(self) -> str:
        """`summary.json`, byte for byte as `nullspace run` writes it."""
    @property
    def trajectory(self) -> dict[str, _FloatArray]:
        """`trajectory.csv` by column: one array per column, in the file's order."""
    @property
    def trajectory_csv(self) -> str:
        """`trajectory.csv`, byte for byte as `nullspace run` writes it."""

@final
class Scenario:
    """A scenario file read, overridden and validated, its robot loaded."""

    @staticmethod
    def load(path: _StrPath, sets: Sequence[str] = ...) -> Scenario:
        """Reads `path` with `--set`-style overrides (`"task.gains=[0.8,0.8,0.8]"`)."""
    @property
    def name(self) -> str: ...
    @property
    def path(self) -> str: ...
    @property
    def robot(self) -> Robot: ...
    @property
    def q0(self) -> _FloatArray: ...
    @property
    def period(self) -> float: ...
    @property
    def duration(self) -> float: ...
    @property
    def solver(self) -> str: ...
    @property
    def plant(self) -> str: ...
    def controller(self) -> Controller:
        """The controller this scenario describes, for driving another plant."""
    def targets(self, t: float) -> list[_FloatArray | None]:
        """Every task's target at time `t` for `Controller.step`: `(h_d(t), h_d(t + T0))` as a
        (2, 4, 4) array of poses placed as the simulation places them (a position task reads
        their translations), None for a task without a trajectory."""
    def run(self) -> RunResult:
        """Simulates the scenario (what `nullspace run` does, without writing files)."""

def sweep_points(grid: Sequence[str]) -> list[list[str]]:
    """The `--set` assignments of every point of `grid` (`KEY=V1;V2;...` each, as `nullspace
    sweep --grid` takes them), the first key varying slowest."""

def sweep_header(grid: Sequence[str]) -> str:
    """The header line of `sweep.csv` for `grid`."""

def sweep_row(
    scenario: _StrPath, grid: Sequence[str], index: int, sets: Sequence[str] = ...
) -> str:
    """Runs point `index` of `grid` on `scenario` (after `sets`); its line of `sweep.csv`."""

__version__: str
