"""The README's Python example: AKASHA follows a moving point, its arm pulled towards a posture."""

import numpy as np

import nullspace

robot = nullspace.Robot.load("robots/akasha/robot.toml")
controller = nullspace.Controller(
    robot,
    [{"name": "tool", "kind": "position", "frame": "tool", "gains": [0.9, 0.9, 0.9]}],
    period=0.1,
    objectives=[{"kind": "posture", "targets": {"q1": 0.0, "q2": 1.22, "q3": -1.05}}],
)
q = np.array([0.0, 0.0, 0.0, -29 * np.pi / 36, 2 * np.pi / 3, 4 * np.pi / 9])
for k in range(300):
    t = 0.1 * k
    path = [[0.5 + 0.2 * s, 0.3 * np.sin(0.4 * s), 0.5 + 0.1 * np.sin(0.4 * s)] for s in (t, t + 0.1)]
    v, report = controller.step(q, [np.array(path)])
    q = robot.integrate(q, v, controller.period)
print(f"tool error after 30 s: {1000 * report.tasks[0].error_norm:.3f} mm, q = {np.round(q, 3)}")
