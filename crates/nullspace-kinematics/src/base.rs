//! Mobile bases: how the platform's pose coordinates move under its velocity inputs.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

/// The kinds of platform an arm can sit on.
///
/// A mobile base contributes the planar pose `(x, y, psi)` of its reference frame to the
/// coordinates `q` and its velocity inputs to `v`. The map between them is `q_dot = S(q) v`:
///
/// | kind | coordinates | inputs | `S` |
/// |---|---|---|---|
/// | `Fixed` | none | none | empty |
/// | `Unicycle` | `x, y, psi` | `u, w` | `[[cos psi, 0], [sin psi, 0], [0, 1]]` |
/// | `Omnidirectional` | `x, y, psi` | `vx, vy, w` (base frame) | `[R(psi), 0; 0, 1]` |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BaseKind {
    /// The arm's root link is fixed in the world.
    Fixed,
    /// Differential-drive or unicycle platform: forward speed `u` and turn rate `w`; it cannot slide sideways.
    Unicycle,
    /// Holonomic platform (mecanum or omni wheels): `vx, vy` in the base frame and turn rate `w`.
    #[serde(alias = "omni")]
    Omnidirectional,
}

impl BaseKind {
    /// Number of pose coordinates the base adds to `q`.
    pub fn coordinate_count(self) -> usize {
        match self {
            BaseKind::Fixed => 0,
            _ => 3,
        }
    }

    /// Number of velocity inputs the base adds to `v`.
    pub fn input_count(self) -> usize {
        match self {
            BaseKind::Fixed => 0,
            BaseKind::Unicycle => 2,
            BaseKind::Omnidirectional => 3,
        }
    }

    /// Names of the base coordinates, in order.
    pub fn coordinate_names(self) -> &'static [&'static str] {
        match self {
            BaseKind::Fixed => &[],
            _ => &["x", "y", "psi"],
        }
    }

    /// Names of the base inputs, in order.
    pub fn input_names(self) -> &'static [&'static str] {
        match self {
            BaseKind::Fixed => &[],
            BaseKind::Unicycle => &["u", "w"],
            BaseKind::Omnidirectional => &["vx", "vy", "w"],
        }
    }

    /// Body-frame planar twist `(vx, vy, w)` produced by the base inputs.
    fn body_twist(self, inputs: &[f64]) -> [f64; 3] {
        match self {
            BaseKind::Fixed => [0.0; 3],
            BaseKind::Unicycle => [inputs[0], 0.0, inputs[1]],
            BaseKind::Omnidirectional => [inputs[0], inputs[1], inputs[2]],
        }
    }

    /// World pose of the base reference frame for base coordinates `pose = [x, y, psi]`.
    pub fn placement(self, pose: &[f64]) -> Isometry3<f64> {
        match self {
            BaseKind::Fixed => Isometry3::identity(),
            _ => Isometry3::from_parts(
                Translation3::new(pose[0], pose[1], 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), pose[2]),
            ),
        }
    }

    /// Advances the base pose exactly under inputs held constant for `dt` (the SE(2) exponential).
    ///
    /// A constant body twist moves the base along a circular arc (a straight line when `w = 0`),
    /// so this is the zero-order-hold motion of a real platform, not an Euler approximation.
    pub fn integrate_exact(self, pose: &[f64], inputs: &[f64], dt: f64, out: &mut [f64]) {
        if self == BaseKind::Fixed {
            return;
        }
        let [vx, vy, w] = self.body_twist(inputs);
        let theta = w * dt;
        // sin(theta)/theta and (1 - cos(theta))/theta, with their series near zero.
        let (sinc, cosc) = if theta.abs() < 1e-6 {
            let t2 = theta * theta;
            (1.0 - t2 / 6.0, theta / 2.0 - theta * t2 / 24.0)
        } else {
            (theta.sin() / theta, (1.0 - theta.cos()) / theta)
        };
        let dx_body = dt * (sinc * vx - cosc * vy);
        let dy_body = dt * (cosc * vx + sinc * vy);
        let (s, c) = pose[2].sin_cos();
        out[0] = pose[0] + c * dx_body - s * dy_body;
        out[1] = pose[1] + s * dx_body + c * dy_body;
        out[2] = pose[2] + theta;
    }

    /// Advances the base pose by one explicit Euler step `pose + dt S(pose) v`.
    pub fn integrate_euler(self, pose: &[f64], inputs: &[f64], dt: f64, out: &mut [f64]) {
        if self == BaseKind::Fixed {
            return;
        }
        let [vx, vy, w] = self.body_twist(inputs);
        let (s, c) = pose[2].sin_cos();
        out[0] = pose[0] + dt * (c * vx - s * vy);
        out[1] = pose[1] + dt * (s * vx + c * vy);
        out[2] = pose[2] + dt * w;
    }

    /// Writes `S(pose)^T delta` for a base coordinate difference `delta = [dx, dy, dpsi]`.
    ///
    /// This maps a pose error into the input space, the natural way for an objective to ask a
    /// nonholonomic platform to move towards a pose.
    pub fn transpose_map(self, pose: &[f64], delta: &[f64], out: &mut [f64]) {
        if self == BaseKind::Fixed {
            return;
        }
        let (s, c) = pose[2].sin_cos();
        let forward = c * delta[0] + s * delta[1];
        match self {
            BaseKind::Unicycle => {
                out[0] = forward;
                out[1] = delta[2];
            }
            BaseKind::Omnidirectional => {
                out[0] = forward;
                out[1] = -s * delta[0] + c * delta[1];
                out[2] = delta[2];
            }
            BaseKind::Fixed => {}
        }
    }

    /// Writes the base columns of the 6 x nv Jacobian of a point `point` (world) rigidly carried by the base.
    ///
    /// Linear rows first, then angular, world axes. The turn input `w` turns the whole robot
    /// about the vertical through the base reference point, so its linear part is
    /// `e_z x (point - base)`.
    pub fn jacobian_columns(
        self,
        pose: &[f64],
        point: &Vector3<f64>,
        mut column: impl FnMut(usize, [f64; 6]),
    ) {
        if self == BaseKind::Fixed {
            return;
        }
        let (s, c) = pose[2].sin_cos();
        let rx = point.x - pose[0];
        let ry = point.y - pose[1];
        let turn = [-ry, rx, 0.0, 0.0, 0.0, 1.0];
        column(0, [c, s, 0.0, 0.0, 0.0, 0.0]);
        match self {
            BaseKind::Unicycle => column(1, turn),
            BaseKind::Omnidirectional => {
                column(1, [-s, c, 0.0, 0.0, 0.0, 0.0]);
                column(2, turn);
            }
            BaseKind::Fixed => {}
        }
    }
}

impl std::fmt::Display for BaseKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            BaseKind::Fixed => "fixed",
            BaseKind::Unicycle => "unicycle",
            BaseKind::Omnidirectional => "omnidirectional",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_unicycle_arc_returns_to_start_after_full_turn() {
        let mut out = [0.0; 3];
        let w = 0.5;
        let dt = 2.0 * std::f64::consts::PI / w;
        BaseKind::Unicycle.integrate_exact(&[1.0, 2.0, 0.3], &[0.4, w], dt, &mut out);
        assert!((out[0] - 1.0).abs() < 1e-12 && (out[1] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn exact_matches_many_euler_steps() {
        for kind in [BaseKind::Unicycle, BaseKind::Omnidirectional] {
            let inputs = [0.3, -0.2, 0.7];
            let mut exact = [0.0; 3];
            kind.integrate_exact(&[0.1, -0.4, 1.0], &inputs, 0.5, &mut exact);
            let mut pose = [0.1, -0.4, 1.0];
            let n = 100_000;
            for _ in 0..n {
                let before = pose;
                kind.integrate_euler(&before, &inputs, 0.5 / n as f64, &mut pose);
            }
            for i in 0..3 {
                assert!(
                    (pose[i] - exact[i]).abs() < 1e-5,
                    "{kind}: {pose:?} vs {exact:?}"
                );
            }
        }
    }
}
