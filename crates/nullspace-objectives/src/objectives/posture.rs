//! The paper's posture objective `v0 = H (q_d - q)` on chosen coordinates.

use nalgebra::DVector;
use nullspace_kinematics::KinematicModel;

use crate::{Objective, ObjectiveError, StepContext};

/// One coordinate's goal and gain.
#[derive(Debug, Clone, PartialEq)]
pub struct PostureTarget {
    /// Coordinate name (`q2`, or a base coordinate `x`, `y`, `psi`).
    pub coordinate: String,
    /// Desired value `q_d`.
    pub target: f64,
    /// Gain `H_i` (1/s).
    pub gain: f64,
}

/// Pulls chosen coordinates towards desired values: the paper's `H (q_d - q)`.
///
/// Arm coordinates map one to one onto their joint-rate inputs. Base coordinates are zero unless
/// named; a base pose error is mapped into the base inputs by `S(q)^T`, the natural request a
/// unicycle can follow (forward speed along the heading, turn rate for `psi`).
///
/// ```
/// use nullspace_kinematics::{AkashaModel, Configuration, KinematicModel};
/// use nullspace_objectives::{Objective, Posture, StepContext};
/// use nalgebra::DVector;
/// let model = AkashaModel::default();
/// let mut posture = Posture::new(&model, &[("q2", 1.22, 1.0)]).unwrap();
/// let q = [0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
/// let mut data = model.new_data();
/// let previous = DVector::zeros(5);
/// let ctx = StepContext::new(Configuration::compute(&model, &q, &mut data).unwrap(), 0.1, 3, &previous);
/// let mut v0 = DVector::zeros(5);
/// posture.preferred_velocity(&ctx, &mut v0).unwrap();
/// assert!((v0[3] - 0.22).abs() < 1e-12); // inputs u, w, q1, q2, q3
/// ```
#[derive(Debug, Clone)]
pub struct Posture {
    targets: Vec<(usize, f64, f64)>,
    error: Vec<f64>,
    angle_coordinate: Option<usize>,
}

impl Posture {
    /// A posture objective for `(coordinate, target, gain)` triples on `model`.
    pub fn new(
        model: &dyn KinematicModel,
        targets: &[(&str, f64, f64)],
    ) -> Result<Self, ObjectiveError> {
        let names = model.coordinate_names();
        let mut resolved = Vec::with_capacity(targets.len());
        for &(coordinate, target, gain) in targets {
            let index = names.iter().position(|n| n == coordinate).ok_or_else(|| {
                ObjectiveError::UnknownCoordinate {
                    objective: "objective `posture`".into(),
                    robot: model.name().into(),
                    coordinate: coordinate.into(),
                    known: names.join(", "),
                }
            })?;
            for (field, value) in [("target", target), ("gain", gain)] {
                if !value.is_finite() {
                    return Err(ObjectiveError::NonFinite {
                        objective: "posture".into(),
                        field: format!("{field} of `{coordinate}`"),
                        value,
                    });
                }
            }
            resolved.push((index, target, gain));
        }
        let base = model.base_kind();
        Ok(Posture {
            targets: resolved,
            error: vec![0.0; model.nq()],
            // psi, the heading, is an angle: its error is wrapped to (-pi, pi].
            angle_coordinate: (base.coordinate_count() == 3).then_some(2),
        })
    }

    /// Same as [`Posture::new`] from owned targets.
    pub fn from_targets(
        model: &dyn KinematicModel,
        targets: &[PostureTarget],
    ) -> Result<Self, ObjectiveError> {
        let borrowed: Vec<(&str, f64, f64)> = targets
            .iter()
            .map(|t| (t.coordinate.as_str(), t.target, t.gain))
            .collect();
        Posture::new(model, &borrowed)
    }
}

impl Objective for Posture {
    fn name(&self) -> &str {
        "posture"
    }

    fn preferred_velocity(
        &mut self,
        ctx: &StepContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        self.error.iter_mut().for_each(|e| *e = 0.0);
        for &(index, target, gain) in &self.targets {
            let mut difference = target - ctx.q()[index];
            if Some(index) == self.angle_coordinate {
                difference = wrap_angle(difference);
            }
            self.error[index] = gain * difference;
        }
        ctx.model()
            .coordinates_to_inputs(ctx.q(), &self.error, out.as_mut_slice())?;
        Ok(())
    }
}

/// `angle` wrapped to (-pi, pi].
fn wrap_angle(angle: f64) -> f64 {
    let wrapped = angle.rem_euclid(std::f64::consts::TAU);
    if wrapped > std::f64::consts::PI {
        wrapped - std::f64::consts::TAU
    } else {
        wrapped
    }
}

/// `kind = "posture"`: `v0 = H (q_d - q)` on the named coordinates.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostureConfig {
    /// Weight of the objective in the sum.
    #[serde(default = "crate::config::one")]
    pub weight: f64,
    /// Desired values by coordinate name (numbers or constant expressions).
    pub targets: std::collections::BTreeMap<String, crate::Scalar>,
    /// Gains `H_i` by coordinate name (default 1).
    #[serde(default)]
    pub gains: std::collections::BTreeMap<String, f64>,
}

impl crate::ObjectiveConfig for PostureConfig {
    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(&self, ctx: &crate::BuildContext<'_>) -> Result<Box<dyn Objective>, ObjectiveError> {
        let mut resolved = Vec::with_capacity(self.targets.len());
        for (coordinate, target) in &self.targets {
            let target = ctx.scalar(target, &format!("targets.{coordinate}"))?;
            let gain = self.gains.get(coordinate).copied().unwrap_or(1.0);
            crate::finite(gain, &format!("gains.{coordinate}"))?;
            resolved.push((coordinate.as_str(), target, gain));
        }
        if let Some(name) = self.gains.keys().find(|k| !self.targets.contains_key(*k)) {
            return Err(ObjectiveError::Config {
                field: format!("gains.{name}"),
                message: "has a gain but no target".into(),
            });
        }
        Ok(Box::new(Posture::new(ctx.robot, &resolved)?))
    }
}
