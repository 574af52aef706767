//! Desired tool trajectories `h_d(t)`: per-axis expressions of `t`, or timed waypoints.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::{SimError, TimeExpression};

/// A desired tool pose as a function of time.
///
/// Position tasks use only the translation; pose tasks also the rotation.
pub trait Trajectory: Send + Sync {
    /// Desired pose at time `t` (seconds).
    fn sample(&self, t: f64) -> Result<Isometry3<f64>, SimError>;

    /// Whether the trajectory prescribes an orientation (needed by pose tasks).
    fn has_orientation(&self) -> bool;
}

const AXES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// Per-axis expressions: `x(t), y(t), z(t)` and optionally `roll(t), pitch(t), yaw(t)`
/// (URDF's fixed-axis convention, `R = Rz(yaw) Ry(pitch) Rx(roll)`).
///
/// ```
/// use nullspace_sim::{ExpressionTrajectory, Trajectory};
/// let line = ExpressionTrajectory::position(["0.5 + 0.2*t", "0.3*sin(0.4*t)", "0.5"]).unwrap();
/// let pose = line.sample(1.0).unwrap();
/// assert!((pose.translation.x - 0.7).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct ExpressionTrajectory {
    position: [TimeExpression; 3],
    orientation: Option<[TimeExpression; 3]>,
}

impl ExpressionTrajectory {
    /// A position trajectory from three expressions.
    pub fn position(axes: [&str; 3]) -> Result<Self, SimError> {
        Ok(ExpressionTrajectory {
            position: parse_axes(axes, &AXES[..3])?,
            orientation: None,
        })
    }

    /// A pose trajectory from position and roll-pitch-yaw expressions.
    pub fn pose(position: [&str; 3], rpy: [&str; 3]) -> Result<Self, SimError> {
        Ok(ExpressionTrajectory {
            position: parse_axes(position, &AXES[..3])?,
            orientation: Some(parse_axes(rpy, &AXES[3..])?),
        })
    }
}

fn parse_axes(axes: [&str; 3], names: &[&str]) -> Result<[TimeExpression; 3], SimError> {
    let parse = |i: usize| TimeExpression::parse(axes[i], &format!("trajectory {}", names[i]));
    Ok([parse(0)?, parse(1)?, parse(2)?])
}

fn eval_axes(
    axes: &[TimeExpression; 3],
    names: &[&'static str],
    t: f64,
) -> Result<[f64; 3], SimError> {
    let mut out = [0.0; 3];
    for ((value, axis), name) in out.iter_mut().zip(axes).zip(names) {
        *value = axis.eval(t)?;
        if !value.is_finite() {
            return Err(SimError::NonFiniteTarget {
                axis: name,
                t,
                value: *value,
            });
        }
    }
    Ok(out)
}

impl Trajectory for ExpressionTrajectory {
    fn sample(&self, t: f64) -> Result<Isometry3<f64>, SimError> {
        let [x, y, z] = eval_axes(&self.position, &AXES[..3], t)?;
        let rotation = match &self.orientation {
            Some(axes) => {
                let [roll, pitch, yaw] = eval_axes(axes, &AXES[3..], t)?;
                UnitQuaternion::from_euler_angles(roll, pitch, yaw)
            }
            None => UnitQuaternion::identity(),
        };
        Ok(Isometry3::from_parts(Translation3::new(x, y, z), rotation))
    }

    fn has_orientation(&self) -> bool {
        self.orientation.is_some()
    }
}

/// One timed waypoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    /// Time in seconds.
    pub time: f64,
    /// Position in world coordinates.
    pub position: Vector3<f64>,
    /// Orientation as roll, pitch, yaw, if prescribed.
    pub rpy: Option<[f64; 3]>,
}

/// Timed waypoints, interpolated linearly in position and by slerp in orientation; the first
/// and last waypoints hold before and after.
#[derive(Debug, Clone)]
pub struct WaypointTrajectory {
    times: Vec<f64>,
    poses: Vec<Isometry3<f64>>,
    oriented: bool,
}

impl WaypointTrajectory {
    /// Waypoints sorted by strictly increasing time; either all or none carry an orientation.
    pub fn new(waypoints: &[Waypoint]) -> Result<Self, SimError> {
        if waypoints.is_empty() {
            return Err(SimError::Waypoints(
                "at least one waypoint is needed".into(),
            ));
        }
        let oriented = waypoints[0].rpy.is_some();
        let mut times = Vec::with_capacity(waypoints.len());
        let mut poses = Vec::with_capacity(waypoints.len());
        for (i, w) in waypoints.iter().enumerate() {
            let finite = w.time.is_finite()
                && w.position.iter().all(|x| x.is_finite())
                && w.rpy.iter().flatten().all(|x| x.is_finite());
            if !finite {
                return Err(SimError::Waypoints(format!(
                    "waypoint {i} has a non-finite value"
                )));
            }
            if w.rpy.is_some() != oriented {
                return Err(SimError::Waypoints(format!(
                    "waypoint {i}: either every waypoint has an orientation (rpy) or none has"
                )));
            }
            if let Some(&last) = times.last().filter(|&&last| w.time <= last) {
                return Err(SimError::Waypoints(format!(
                    "waypoint {i}: time {} does not come after {last}",
                    w.time
                )));
            }
            let [roll, pitch, yaw] = w.rpy.unwrap_or([0.0; 3]);
            times.push(w.time);
            poses.push(Isometry3::from_parts(
                Translation3::from(w.position),
                UnitQuaternion::from_euler_angles(roll, pitch, yaw),
            ));
        }
        Ok(WaypointTrajectory {
            times,
            poses,
            oriented,
        })
    }
}

impl Trajectory for WaypointTrajectory {
    fn sample(&self, t: f64) -> Result<Isometry3<f64>, SimError> {
        let last = self.times.len() - 1;
        if t <= self.times[0] {
            return Ok(self.poses[0]);
        }
        if t >= self.times[last] {
            return Ok(self.poses[last]);
        }
        let i = self.times.partition_point(|&ti| ti <= t) - 1;
        let s = (t - self.times[i]) / (self.times[i + 1] - self.times[i]);
        Ok(self.poses[i].lerp_slerp(&self.poses[i + 1], s))
    }

    fn has_orientation(&self) -> bool {
        self.oriented
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn waypoints_interpolate_and_hold() {
        let w = |time: f64, x: f64| Waypoint {
            time,
            position: Vector3::new(x, 0.0, 1.0),
            rpy: None,
        };
        let trajectory = WaypointTrajectory::new(&[w(0.0, 0.0), w(2.0, 1.0), w(3.0, 3.0)]).unwrap();
        assert!((trajectory.sample(1.0).unwrap().translation.x - 0.5).abs() < 1e-15);
        assert!((trajectory.sample(2.5).unwrap().translation.x - 2.0).abs() < 1e-15);
        assert_eq!(trajectory.sample(-1.0).unwrap().translation.x, 0.0);
        assert_eq!(trajectory.sample(9.0).unwrap().translation.x, 3.0);
        assert!(WaypointTrajectory::new(&[w(1.0, 0.0), w(1.0, 1.0)]).is_err());
    }

    #[test]
    fn expression_orientation_uses_urdf_rpy() {
        let trajectory = ExpressionTrajectory::pose(["0", "0", "0"], ["0", "0", "pi/2"]).unwrap();
        let pose = trajectory.sample(0.0).unwrap();
        let x_axis = pose.rotation * Vector3::x();
        assert!((x_axis - Vector3::y()).norm() < 1e-12);
    }
}
