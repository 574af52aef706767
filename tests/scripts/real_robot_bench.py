#!/usr/bin/env python3
"""Reproduces docs/performance.md's "Self-collision on real robots" table: TIAGo Pro and PR2 from
the example-robot-data package (PyPI), both tools on straight lines toward each other at 100 Hz,
the torso on a posture level, the QP with the default self-collision guard.

    pip install example-robot-data
    cargo build --release -p nullspace-cli
    python3 tests/scripts/real_robot_bench.py [target/release/nullspace] [--seconds 3]

It writes the manifests and scenarios into a temporary folder (TIAGo Pro's SRDF with `nullspace
srdf`, 10,000 samples; PR2's its own), then prints `nullspace bench` for each, with the self
clearance of the run (whether the guard's 0.01 m held); for TIAGo Pro also with the guard off
and with every pair checked (no SRDF). The TIAGo-like row is `nullspace bench
robots/tiago-like/self_collision.toml`.
"""

import argparse
import importlib.metadata
import pathlib
import subprocess
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]


def share() -> pathlib.Path:
    files = importlib.metadata.files("example-robot-data") or []
    for f in files:
        text = str(f)
        if text.endswith("robots/pr2_description/srdf/pr2.srdf"):
            return pathlib.Path(f.locate()).parents[4]
    raise SystemExit("example-robot-data is not installed: pip install example-robot-data")


def reach(robot: str, tips: tuple[str, str], start: tuple[float, float, float], rate: float, q0: int) -> str:
    x, y, z = start
    lines = [f'name = "{robot}-reach"', 'robot = "robot.toml"', "duration = 10.0", "period = 0.01",
             'plant = "exact"', 'solver = "qp"']
    for name, tip, sign in (("first", tips[0], 1.0), ("second", tips[1], -1.0)):
        lines += ["", "[[tasks]]", f'name = "{name}"', 'kind = "position"', f'frame = "{tip}"',
                  "priority = 1", "gains = [0.9]",
                  f'trajectory = {{ x = "{x} - 0.05*t", y = "{sign * y} - {sign * rate}*t", z = "{z} + 0.02*t" }}']
    lines += ["", "[[tasks]]", 'name = "posture"', 'kind = "posture"', "priority = 2", "gains = [0.5]",
              "targets = { torso_lift_joint = 0.0 }", "", "[initial]", f"q = [{', '.join(['0'] * q0)}]", ""]
    return "\n".join(lines)


def manifest(name: str, urdf: pathlib.Path, tips: tuple[str, str], mesh: pathlib.Path, srdf: str) -> str:
    return (f'name = "{name}"\nurdf = "{urdf}"\ntip_link = "{tips[0]}"\ntips = ["{tips[0]}", "{tips[1]}"]\n'
            f'mesh_paths = ["{mesh}"]\n\n[base]\nkind = "omnidirectional"\nlink = "base_footprint"\n'
            f'max_linear_velocity = 0.5\nmax_angular_velocity = 1.0\n\n[collision]\n{srdf}\n')


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary", nargs="?", default=str(ROOT / "target/release/nullspace"))
    parser.add_argument("--seconds", default="3")
    options = parser.parse_args()
    binary, seconds = options.binary, options.seconds
    top = share()
    robots = top / "example-robot-data/robots"
    with tempfile.TemporaryDirectory() as tmp:
        cases = {
            "tiago-pro": (robots / "tiago_pro_description/robots/tiago_pro.urdf",
                          ("arm_left_tool_link", "arm_right_tool_link"), None,
                          (0.853, 0.446, 0.378), 0.035),
            "pr2": (robots / "pr2_description/urdf/pr2.urdf",
                    ("r_gripper_tool_frame", "l_gripper_tool_frame"),
                    robots / "pr2_description/srdf/pr2.srdf", (0.951, -0.188, 0.79), -0.025),
        }
        for name, (urdf, tips, srdf, start, rate) in cases.items():
            folder = pathlib.Path(tmp) / name
            folder.mkdir()
            if srdf is None:
                (folder / "robot.toml").write_text(manifest(name, urdf, tips, top, "self_collision = true"))
                subprocess.run([binary, "srdf", str(folder / "robot.toml"), "--out",
                                str(folder / "generated.srdf"), "--samples", "10000"],
                               check=True, capture_output=True)
                srdf_line = 'srdf = "generated.srdf"'
            else:
                srdf_line = f'srdf = "{srdf}"'
            (folder / "robot.toml").write_text(manifest(name, urdf, tips, top, srdf_line))
            (folder / "reach.toml").write_text(reach(name, tips, start, rate, 18))
            check = subprocess.run([binary, "check", str(folder / "robot.toml")],
                                   capture_output=True, text=True, check=True).stdout
            pairs = next(l for l in check.splitlines() if l.startswith("self-collision pairs"))
            run = subprocess.run([binary, "run", str(folder / "reach.toml"), "--no-plots", "--out",
                                  str(folder / "out")], capture_output=True, text=True, check=True).stdout
            clearance = next(l for l in run.splitlines() if "self clearance" in l)
            bench = subprocess.run([binary, "bench", str(folder / "reach.toml"), "--seconds", seconds],
                                   capture_output=True, text=True, check=True).stdout
            print(f"## {name}: {pairs}\n{clearance}\n{bench}")
            if srdf is None:
                # The table's other TIAGo Pro rows: the guard off, and every pair (no SRDF).
                off = subprocess.run([binary, "bench", str(folder / "reach.toml"), "--seconds", seconds,
                                      "--set", "limits.self-collision-damper={enabled=false}"],
                                     capture_output=True, text=True, check=True).stdout
                print(f"## {name}, guard off\n{off}")
                (folder / "robot.toml").write_text(manifest(name, urdf, tips, top, "self_collision = true"))
                every = subprocess.run([binary, "bench", str(folder / "reach.toml"), "--seconds", seconds],
                                       capture_output=True, text=True, check=True).stdout
                print(f"## {name}, every pair\n{every}")


if __name__ == "__main__":
    main()
