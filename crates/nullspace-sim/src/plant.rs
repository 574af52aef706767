//! Plants: how the robot's state advances under a command held for one period.

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use nullspace_kinematics::{KinematicModel, KinematicsData};

use crate::SimError;

/// The plant models of docs/design.md section 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantKind {
    /// The paper's design model: the output advances by eq. 3, `h(k+1) = h(k) + T0 J(q(k)) v(k)`
    /// (orientation by `exp(T0 J_w v)`), and that output is what the controller measures;
    /// coordinates advance by Euler. Under it `e(k+1) = W e(k)` holds to rounding.
    Design,
    /// Coordinates advance by one Euler step `q + T0 S(q) v`; the output is FK of `q`.
    Euler,
    /// Continuous motion under a zero-order hold: exact unicycle/omni arcs for the base,
    /// straight lines for the joints; the output is FK of `q`. The honest simulation.
    Exact,
}

impl PlantKind {
    /// Every plant name, for messages.
    pub const NAMES: &'static str = "design, euler, exact";

    /// Parses `design`, `euler` or `exact`.
    pub fn from_name(name: &str) -> Result<Self, SimError> {
        match name {
            "design" => Ok(PlantKind::Design),
            "euler" => Ok(PlantKind::Euler),
            "exact" => Ok(PlantKind::Exact),
            _ => Err(SimError::UnknownName {
                what: "plant",
                name: name.into(),
                known: Self::NAMES,
            }),
        }
    }

    /// The plant's name.
    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Design => "design",
            PlantKind::Euler => "euler",
            PlantKind::Exact => "exact",
        }
    }
}

/// Optional actuator model between the command and the plant: saturation at the velocity
/// limits, then a first-order lag with time constant `tau` (seconds).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Actuator {
    /// Clip each input to its velocity limit before it reaches the plant.
    pub saturate: bool,
    /// First-order lag time constant; `None` or 0 for ideal velocity tracking.
    pub time_constant: Option<f64>,
}

/// A simulated robot: its coordinates and, for the design plant, its modelled output.
///
/// A command goes through the actuator model (the drives' velocity), then the traction (the
/// fraction of each drive's velocity that becomes motion; below 1 when wheels slip), and the
/// result, [`applied`](Self::applied), is what the plant integrates.
#[derive(Debug, Clone)]
pub struct Plant {
    kind: PlantKind,
    actuator: Actuator,
    q: DVector<f64>,
    next: DVector<f64>,
    drive: DVector<f64>,
    traction: DVector<f64>,
    applied: DVector<f64>,
    output: Isometry3<f64>,
}

impl Plant {
    /// A plant of `kind` starting at `q0`.
    pub fn new(
        kind: PlantKind,
        model: &dyn KinematicModel,
        q0: &[f64],
        actuator: Actuator,
    ) -> Result<Self, SimError> {
        if let Some(tau) = actuator
            .time_constant
            .filter(|tau| !(*tau >= 0.0 && tau.is_finite()))
        {
            return Err(SimError::InvalidParameter {
                field: "actuator time constant",
                value: tau,
                expected: "it must be a finite, non-negative number of seconds",
            });
        }
        let mut data = model.new_data();
        model.compute(q0, &mut data)?;
        Ok(Plant {
            kind,
            actuator,
            q: DVector::from_column_slice(q0),
            next: DVector::zeros(q0.len()),
            drive: DVector::zeros(model.nv()),
            traction: DVector::from_element(model.nv(), 1.0),
            applied: DVector::zeros(model.nv()),
            output: *data.tool(),
        })
    }

    /// The plant kind.
    pub fn kind(&self) -> PlantKind {
        self.kind
    }

    /// Current coordinates `q(k)`.
    pub fn state(&self) -> &[f64] {
        self.q.as_slice()
    }

    /// The output the controller must use as `h(k)`: the design model's own output for the
    /// design plant, `None` (forward kinematics of `q`) otherwise.
    pub fn measured_output(&self) -> Option<&Isometry3<f64>> {
        (self.kind == PlantKind::Design).then_some(&self.output)
    }

    /// The velocity that moved the robot during the last period: the actuator model's output
    /// times the traction (zero before the first period).
    pub fn applied(&self) -> &DVector<f64> {
        &self.applied
    }

    /// Sets the fraction of each input's drive velocity that reaches the motion (default 1;
    /// wheel slip of a fraction `s` of `u` is a traction `1 - s` on `u`).
    pub fn set_traction(&mut self, traction: &[f64]) -> Result<(), SimError> {
        if traction.len() != self.traction.len() {
            return Err(SimError::WrongLength {
                what: "traction",
                expected: self.traction.len(),
                found: traction.len(),
            });
        }
        if let Some(&t) = traction.iter().find(|t| !(0.0..=1.0).contains(*t)) {
            return Err(SimError::InvalidParameter {
                field: "traction",
                value: t,
                expected: "each fraction must lie in [0, 1]",
            });
        }
        self.traction.copy_from_slice(traction);
        Ok(())
    }

    /// Advances one period `dt` under command `v`; `kinematics` must hold FK and the Jacobian at
    /// the current `q` (the controller computed them this step).
    ///
    /// A `v` or `kinematics` of another robot is refused with [`SimError::WrongLength`],
    /// and the state is left as it was.
    pub fn advance(
        &mut self,
        model: &dyn KinematicModel,
        kinematics: &KinematicsData,
        v: &DVector<f64>,
        dt: f64,
    ) -> Result<(), SimError> {
        let nv = self.applied.len();
        if v.len() != nv {
            return Err(SimError::WrongLength {
                what: "command v",
                expected: nv,
                found: v.len(),
            });
        }
        if kinematics.jacobian().ncols() != nv {
            return Err(SimError::WrongLength {
                what: "Jacobian columns of the kinematics",
                expected: nv,
                found: kinematics.jacobian().ncols(),
            });
        }
        self.actuate(model, v, dt);
        let q = self.q.as_slice();
        let applied = self.applied.as_slice();
        match self.kind {
            PlantKind::Design => {
                let twist = kinematics.jacobian() * &self.applied;
                let linear = Vector3::new(twist[0], twist[1], twist[2]) * dt;
                let angular = Vector3::new(twist[3], twist[4], twist[5]) * dt;
                self.output = Isometry3::from_parts(
                    Translation3::from(self.output.translation.vector + linear),
                    UnitQuaternion::from_scaled_axis(angular) * self.output.rotation,
                );
                model.integrate_euler(q, applied, dt, self.next.as_mut_slice())?;
            }
            PlantKind::Euler => model.integrate_euler(q, applied, dt, self.next.as_mut_slice())?,
            PlantKind::Exact => model.integrate(q, applied, dt, self.next.as_mut_slice())?,
        }
        std::mem::swap(&mut self.q, &mut self.next);
        Ok(())
    }

    fn actuate(&mut self, model: &dyn KinematicModel, v: &DVector<f64>, dt: f64) {
        let limits = &model.limits().velocity;
        let alpha = match self.actuator.time_constant {
            Some(tau) if tau > 0.0 => 1.0 - (-dt / tau).exp(),
            _ => 1.0,
        };
        for i in 0..v.len() {
            let mut target = v[i];
            if self.actuator.saturate {
                let limit = limits.get(i).copied().unwrap_or(f64::INFINITY);
                target = target.clamp(-limit, limit);
            }
            self.drive[i] += alpha * (target - self.drive[i]);
            self.applied[i] = self.traction[i] * self.drive[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nullspace_kinematics::AkashaModel;

    #[test]
    fn a_command_of_the_wrong_length_is_a_typed_error_and_moves_nothing() {
        let model = AkashaModel::default();
        let q0 = [0.0, 0.0, 0.0, 0.0, 0.5, -0.5];
        let mut data = model.new_data();
        model.compute(&q0, &mut data).unwrap();
        for kind in [PlantKind::Design, PlantKind::Euler, PlantKind::Exact] {
            let mut plant = Plant::new(kind, &model, &q0, Actuator::default()).unwrap();
            for len in [4, 6] {
                let err = plant
                    .advance(&model, &data, &DVector::from_element(len, 0.1), 0.1)
                    .unwrap_err();
                assert!(
                    matches!(
                        err,
                        SimError::WrongLength { what: "command v", expected: 5, found } if found == len
                    ),
                    "{err}"
                );
                assert_eq!(
                    err.to_string(),
                    format!(
                        "command v has {len} entries; expected 5 (one per input or coordinate of the robot)"
                    )
                );
            }
            assert_eq!(plant.state(), &q0);
        }
    }

    #[test]
    fn traction_scales_the_drives_velocity_after_saturation() {
        let model = AkashaModel::default();
        let q0 = [0.0, 0.0, 0.0, 0.0, 0.5, -0.5];
        let mut data = model.new_data();
        model.compute(&q0, &mut data).unwrap();
        let actuator = Actuator {
            saturate: true,
            time_constant: None,
        };
        let mut plant = Plant::new(PlantKind::Exact, &model, &q0, actuator).unwrap();
        plant.set_traction(&[0.9, 0.5, 1.0, 1.0, 1.0]).unwrap();
        assert!(plant.set_traction(&[1.0; 4]).is_err());
        assert!(plant.set_traction(&[1.5, 1.0, 1.0, 1.0, 1.0]).is_err());
        let v = DVector::from_column_slice(&[1.0, 0.2, 0.0, 0.0, 0.0]);
        plant.advance(&model, &data, &v, 0.1).unwrap();
        // u saturates at 0.6 m/s first, then loses 10 % at the ground.
        assert!((plant.applied()[0] - 0.54).abs() < 1e-15);
        assert!((plant.applied()[1] - 0.1).abs() < 1e-15);
    }
}
