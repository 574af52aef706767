#!/usr/bin/env python3
"""nullspace's controller closed on MuJoCo, against nullspace's own `exact` plant.

Two tasks, each run twice with the same controller (`scenario.controller()`):

* AKASHA, experiment 1 of the paper (`robots/akasha/experiment1.toml`): a unicycle platform
  and a 3-joint arm, the tool on a sinusoidal path, a posture in the null space;
* a fixed-base Panda-parameter arm on a pose task (`examples/python/panda_pose.toml`).

once on `scenario.run()` (the plant moves exactly as commanded) and once on MuJoCo (masses,
velocity servos with force limits, gravity, joint limits and contacts; see
`nullspace.mujoco`). It prints the tracking errors of both and draws them over time.

    python3 examples/python/mujoco_loop.py              # writes docs/figures/mujoco_tracking.png
    python3 examples/python/mujoco_loop.py --out /tmp/loop.png --timestep 0.002

Headless: no viewer, matplotlib's Agg backend.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")  # headless: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import nullspace  # noqa: E402
from nullspace.mujoco import error_statistics, exact_plant_run, model_for_scenario, run_closed_loop  # noqa: E402

REPOSITORY = Path(__file__).resolve().parents[2]
EXPERIMENT1 = REPOSITORY / "robots/akasha/experiment1.toml"
PANDA_POSE = REPOSITORY / "examples/python/panda_pose.toml"
# (title, subtitle, scenario, --set overrides)
TASKS = [
    (
        "AKASHA, experiment 1, pseudo-inverse",
        "the paper's law: reports limits, does not hold them",
        EXPERIMENT1,
        [],
    ),
    (
        "AKASHA, experiment 1, QP",
        "the same task, limits held (solver = qp)",
        EXPERIMENT1,
        ["solver=qp"],
    ),
    ("Panda, fixed base, pose task", "7 joints, 6 rows, posture in the null space", PANDA_POSE, []),
]
MM = 1000.0  # m -> mm


def compare(path: Path, sets: list[str], **model_options: Any) -> dict[str, Any]:
    """Runs one scenario on MuJoCo and on nullspace's own plant; errors and statistics."""
    scenario = nullspace.Scenario.load(path, sets)
    exact = exact_plant_run(scenario)
    plant = model_for_scenario(scenario, **model_options)
    started = time.perf_counter()
    loop = run_closed_loop(scenario, plant)
    wall = time.perf_counter() - started
    settle = exact["settle_time"]
    result = {
        "scenario": scenario,
        "plant": plant,
        "loop": loop,
        "exact": exact,
        "settle_time": settle,
        "wall_time": wall,
        "mujoco": loop.statistics(settle),
        "reference": error_statistics(exact["t"], exact["error_norm"], settle),
    }
    if loop.orientation_error is not None:
        result["mujoco_orientation"] = loop.orientation_statistics(settle)
        result["reference_orientation"] = error_statistics(
            exact["t"], exact["orientation_error"], settle
        )
    return result


def print_comparison(title: str, result: dict[str, Any]) -> None:
    scenario, loop = result["scenario"], result["loop"]
    steps_per_period = round(loop.period / loop.timestep)
    print(
        f"\n{title} ({scenario.name}, solver {scenario.solver}): T0 = {loop.period:g} s, "
        f"MuJoCo timestep {loop.timestep * 1e3:g} ms "
        f"({steps_per_period} physics steps per control period), {len(loop.t) - 1} periods, "
        f"settled from {result['settle_time']:g} s; MuJoCo loop {result['wall_time']:.1f} s wall"
    )
    print(
        f"  {'position error, mm':<32}{'max after settling':>20}{'rms':>10}{'final':>10}{'max':>10}"
    )
    for name, key in (("MuJoCo", "mujoco"), (f"nullspace `{scenario.plant}` plant", "reference")):
        s = result[key]
        print(
            f"  {name:<32}{s['max_after_settling'] * MM:>20.3f}{s['rms'] * MM:>10.3f}"
            f"{s['final'] * MM:>10.3f}{s['max'] * MM:>10.1f}"
        )
    if "mujoco_orientation" in result:
        print(
            f"  {'orientation error, mrad':<32}{'max after settling':>20}"
            f"{'rms':>10}{'final':>10}{'max':>10}"
        )
        for name, key in (
            ("MuJoCo", "mujoco_orientation"),
            (f"nullspace `{scenario.plant}` plant", "reference_orientation"),
        ):
            s = result[key]
            print(
                f"  {name:<32}{s['max_after_settling'] * 1e3:>20.3f}{s['rms'] * 1e3:>10.3f}"
                f"{s['final'] * 1e3:>10.3f}{s['max'] * 1e3:>10.1f}"
            )
    exact_limits = result["exact"]["summary"]["limits"]
    mujoco_excess, mujoco_joint = worst_limit_excess(scenario.robot, loop.q)
    excess = (
        f"{mujoco_excess:.4f} past a limit at worst ({mujoco_joint})"
        if mujoco_excess > 0
        else "never past one"
    )
    print(
        f"  joint limits: the {scenario.plant} plant went past them on "
        f"{exact_limits['position_violations']} samples "
        f"(worst {exact_limits['max_position_violation']:.3f}); MuJoCo {excess}, "
        "its stops being stiff soft constraints"
    )
    gap = loop.prediction_gap[:-1]
    print(
        f"  MuJoCo's motion over one period vs the exact plant's from the same q and command: "
        f"median {np.median(gap):.2e}, max {gap.max():.2e} (norm over q, m and rad); "
        f"most contacts at once: {loop.contacts.max()}"
    )


def worst_limit_excess(robot: Any, q: np.ndarray) -> tuple[float, str]:
    """How far the coordinates went beyond their position limits at worst, and which one."""
    lower, upper = (np.asarray(limit, dtype=float) for limit in robot.position_limits)
    excess = np.maximum(q - upper, lower - q).max(axis=0)
    worst = int(np.argmax(excess))
    return max(float(excess[worst]), 0.0), robot.coordinate_names[worst]


def draw(results: list[tuple[str, str, dict[str, Any]]], out: Path, time_constant: float) -> None:
    """Top: tracking error norm over time, MuJoCo vs the exact plant, one column per task.
    Bottom: what explains the difference (a mobile-base task: the joint that meets its limit;
    a pose task: the orientation error)."""
    figure, axes = plt.subplots(
        2, len(results), figsize=(5.6 * len(results), 7.6), sharex="col", squeeze=False
    )
    for column, (title, subtitle, result) in enumerate(results):
        scenario, loop, exact, settle = (
            result["scenario"],
            result["loop"],
            result["exact"],
            result["settle_time"],
        )
        plant_label = f"nullspace `{scenario.plant}` plant"
        top, bottom = axes[0][column], axes[1][column]

        top.plot(loop.t, loop.error_norm * MM, color="tab:blue", lw=1.6, label="MuJoCo")
        top.plot(
            exact["t"],
            exact["error_norm"] * MM,
            color="tab:orange",
            lw=1.4,
            ls="--",
            label=plant_label,
        )
        top.set_yscale("log")
        top.set_ylim(0.05, 400)
        top.set_ylabel("position error |h_d - h| [mm]")
        steps = round(loop.period / loop.timestep)
        top.set_title(
            f"{title}\n{subtitle}\n"
            f"T0 = {loop.period:g} s = {steps} physics steps of {loop.timestep * 1e3:g} ms",
            fontsize=10,
        )
        mujoco_after = result["mujoco"]["max_after_settling"] * MM
        exact_after = result["reference"]["max_after_settling"] * MM
        top.text(
            0.98,
            0.97,
            f"max after settling:\nMuJoCo {mujoco_after:.2f} mm\nexact plant {exact_after:.2f} mm",
            transform=top.transAxes,
            ha="right",
            va="top",
            fontsize=9,
            bbox={"facecolor": "white", "edgecolor": "0.8", "alpha": 0.9},
        )
        top.legend(loc="lower left", fontsize=9)

        bottom_legend = "best"
        if loop.orientation_error is not None:
            bottom.plot(
                loop.t, loop.orientation_error * 1e3, color="tab:blue", lw=1.6, label="MuJoCo"
            )
            bottom.plot(
                exact["t"],
                exact["orientation_error"] * 1e3,
                color="tab:orange",
                lw=1.4,
                ls="--",
                label=plant_label,
            )
            bottom.set_yscale("log")
            bottom.set_ylim(bottom=5e-3)  # the exact plant starts on the target's orientation
            bottom.set_ylabel("orientation error |log(R_d R^T)| [mrad]")
            bottom_legend = "lower right"
        else:
            # The arm joint that comes closest to (or beyond) a limit in the exact plant's run.
            robot = scenario.robot
            names = robot.coordinate_names
            exact_q = np.stack([exact["trajectory"][f"q.{name}"] for name in names], axis=1)
            _, name = worst_limit_excess(robot, exact_q)
            index = names.index(name)
            lower, upper = (
                np.asarray(limit, dtype=float)[index] for limit in robot.position_limits
            )
            bottom.plot(loop.t, loop.q[:, index], color="tab:blue", lw=1.6, label="MuJoCo")
            bottom.plot(
                exact["t"],
                exact_q[:, index],
                color="tab:orange",
                lw=1.4,
                ls="--",
                label=plant_label,
            )
            for limit in (lower, upper):
                if np.isfinite(limit) and abs(limit - exact_q[:, index]).min() < 0.5:
                    bottom.axhline(
                        limit, color="tab:red", lw=1.0, ls=":", label=f"joint limit {limit:g}"
                    )
            shown = [values for values in (loop.q[:, index], exact_q[:, index])]
            shown += [
                np.array([limit])
                for limit in (lower, upper)
                if np.isfinite(limit) and abs(limit - exact_q[:, index]).min() < 0.5
            ]
            low, high = min(v.min() for v in shown), max(v.max() for v in shown)
            bottom.set_ylim(
                low - 0.05 * (high - low), high + 0.08 * (high - low)
            )  # the limit line clear of the frame
            unit = (
                "m"
                if any(j.name == name and j.kind == "prismatic" for j in robot.joints)
                else "rad"
            )
            bottom.set_ylabel(f"joint {name} [{unit}]")
        bottom.legend(loc=bottom_legend, fontsize=9)
        bottom.set_xlabel("time t [s]")
        for axis in (top, bottom):
            axis.axvline(settle, color="grey", lw=0.8, ls=":")
            axis.grid(True, which="major", alpha=0.35)
            axis.set_xlim(0, loop.t[-1])
        top.annotate(
            " settled",
            (settle, 0.98),
            xycoords=("data", "axes fraction"),
            color="grey",
            fontsize=8.5,
            va="top",
        )
    figure.suptitle(
        "nullspace's controller closed on MuJoCo (velocity servos with a "
        f"{time_constant * 1e3:g} ms time constant, "
        "joint stops, gravity, contacts) and on its own exact plant",
        fontsize=12,
    )
    figure.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=110)
    plt.close(figure)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--out",
        type=Path,
        default=REPOSITORY / "docs/figures/mujoco_tracking.png",
        help="figure to write",
    )
    parser.add_argument(
        "--timestep", type=float, default=0.001, help="MuJoCo physics step, s (default 0.001)"
    )
    parser.add_argument(
        "--velocity-time-constant",
        type=float,
        default=0.01,
        help="time constant of the velocity servos, s (default 0.01)",
    )
    arguments = parser.parse_args()
    options = {
        "timestep": arguments.timestep,
        "velocity_time_constant": arguments.velocity_time_constant,
    }
    results = []
    for title, subtitle, path, sets in TASKS:
        result = compare(path, sets, **options)
        print_comparison(title, result)
        results.append((title, subtitle, result))
    draw(results, arguments.out, arguments.velocity_time_constant)
    print(f"\nwrote {arguments.out}")


if __name__ == "__main__":
    main()
