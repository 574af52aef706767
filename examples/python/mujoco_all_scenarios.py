"""Every shipped scenario with both solvers, on MuJoCo and on our exact plant: the largest
tracking error after settling of each (docs/python.md, "Closing the loop on MuJoCo").

    python3 examples/python/mujoco_all_scenarios.py
"""

import glob
import nullspace
from nullspace.mujoco import exact_plant_run, run_closed_loop

for path in sorted(glob.glob("robots/*/*.toml")):
    if path.endswith("robot.toml"):
        continue
    for solver in ("pseudo-inverse", "qp"):
        scenario = nullspace.Scenario.load(path, [f'solver="{solver}"'])
        try:
            exact = exact_plant_run(scenario)
            mujoco = run_closed_loop(scenario).statistics(exact["settle_time"])
        except ValueError as e:
            print(f"{path:40} {solver:15} skipped: {e}")
            continue
        print(f"{path:40} {solver:15} MuJoCo {1e3 * mujoco['max_after_settling']:8.2f} mm   "
              f"exact {1e3 * exact['summary']['tracking_error']['max_after_settling']:8.2f} mm")
