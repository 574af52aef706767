//! AKASHA, the paper's robot, as a closed-form model.
//!
//! The paper gives no dimensions; these are the project's assumed values (docs/design.md section 5):
//! a unicycle platform whose reference point is the middle of the wheel axle, an arm base
//! `a = 0.20 m` ahead of it at height `h = 0.20 m`, `q1` yaw, `q2` shoulder pitch from the
//! horizontal (up positive) `l1 = 0.10 m` above the arm base, `q3` elbow, `l2 = l3 = 0.20 m`.
//!
//! ```text
//! r = l2 cos q2 + l3 cos(q2 + q3)
//! h = [x + a cos psi + r cos(psi + q1),
//!      y + a sin psi + r sin(psi + q1),
//!      h + l1 + l2 sin q2 + l3 sin(q2 + q3)]
//! ```

use nalgebra::{DVector, Isometry3, Quaternion, Translation3, UnitQuaternion};

use crate::model::{KinematicModel, KinematicsData, Limits, check_state};
use crate::{BaseKind, KinematicsError};

/// AKASHA's dimensions in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AkashaDimensions {
    /// Arm base ahead of the wheel axle.
    pub a: f64,
    /// Arm base height above the floor.
    pub h: f64,
    /// Shoulder height above the arm base.
    pub l1: f64,
    /// Upper arm length.
    pub l2: f64,
    /// Forearm length (to the tool point).
    pub l3: f64,
}

impl Default for AkashaDimensions {
    fn default() -> Self {
        AkashaDimensions {
            a: 0.20,
            h: 0.20,
            l1: 0.10,
            l2: 0.20,
            l3: 0.20,
        }
    }
}

/// The analytic AKASHA model: same coordinates, inputs and limits as `robots/akasha`.
#[derive(Debug, Clone)]
pub struct AkashaModel {
    dims: AkashaDimensions,
    coordinates: Vec<String>,
    inputs: Vec<String>,
    limits: Limits,
}

impl Default for AkashaModel {
    fn default() -> Self {
        AkashaModel::new(AkashaDimensions::default())
    }
}

impl AkashaModel {
    /// AKASHA with the given dimensions and the assumed limits of docs/design.md section 5.
    pub fn new(dims: AkashaDimensions) -> Self {
        let names = |list: &[&str]| list.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let inf = f64::INFINITY;
        let pi = std::f64::consts::PI;
        AkashaModel {
            dims,
            coordinates: names(&["x", "y", "psi", "q1", "q2", "q3"]),
            inputs: names(&["u", "w", "q1", "q2", "q3"]),
            limits: Limits {
                position_lower: DVector::from_row_slice(&[-inf, -inf, -inf, -pi, -0.35, -2.6]),
                position_upper: DVector::from_row_slice(&[inf, inf, inf, pi, 2.8, 2.6]),
                velocity: DVector::from_row_slice(&[0.6, 1.5, 1.5, 1.5, 1.5]),
            },
        }
    }

    /// The dimensions in use.
    pub fn dimensions(&self) -> AkashaDimensions {
        self.dims
    }
}

impl KinematicModel for AkashaModel {
    fn name(&self) -> &str {
        "akasha"
    }

    fn base_kind(&self) -> BaseKind {
        BaseKind::Unicycle
    }

    fn coordinate_names(&self) -> &[String] {
        &self.coordinates
    }

    fn input_names(&self) -> &[String] {
        &self.inputs
    }

    fn limits(&self) -> &Limits {
        &self.limits
    }

    fn new_data(&self) -> KinematicsData {
        KinematicsData::new(3, 5)
    }

    fn compute(&self, q: &[f64], data: &mut KinematicsData) -> Result<(), KinematicsError> {
        check_state(self, q, data)?;
        let AkashaDimensions { a, h, l1, l2, l3 } = self.dims;
        let (x, y, psi, q1, q2, q3) = (q[0], q[1], q[2], q[3], q[4], q[5]);
        // Half-angle sines and cosines give both the quaternions and, by the double-angle
        // formulas, the full-angle values: four sin_cos calls instead of eight.
        let half = |angle: f64| (0.5 * angle).sin_cos();
        let full = |(s, c): (f64, f64)| (2.0 * s * c, c * c - s * s);
        let phi = psi + q1;
        let (h_psi, h_phi, h_2, h_23) = (half(psi), half(phi), half(q2), half(q2 + q3));
        let ((sp, cp), (sf, cf)) = (full(h_psi), full(h_phi));
        let ((s2, c2), (s23, c23)) = (full(h_2), full(h_23));
        let r = l2 * c2 + l3 * c23;
        let z = h + l1 + l2 * s2 + l3 * s23;
        let px = x + a * cp + r * cf;
        let py = y + a * sp + r * sf;

        // Rz(angle) and a pitch by angle about -y, from half angles (w, i, j, k order).
        let yaw =
            |(s, c): (f64, f64)| UnitQuaternion::new_unchecked(Quaternion::new(c, 0.0, 0.0, s));
        let yaw_pitch = |(sy, cy): (f64, f64), (sp, cp): (f64, f64)| {
            UnitQuaternion::new_unchecked(Quaternion::new(cy * cp, sy * sp, -cy * sp, sy * cp))
        };
        let base_rotation = yaw(h_psi);
        data.base = Isometry3::from_parts(Translation3::new(x, y, 0.0), base_rotation);
        data.tool = Isometry3::from_parts(Translation3::new(px, py, z), yaw_pitch(h_phi, h_23));
        let arm_base = Translation3::new(x + a * cp, y + a * sp, h);
        data.joint_frames[0] = Isometry3::from_parts(arm_base, base_rotation);
        let shoulder = Translation3::new(arm_base.x, arm_base.y, h + l1);
        data.joint_frames[1] = Isometry3::from_parts(shoulder, yaw(h_phi));
        let elbow = Translation3::new(
            arm_base.x + l2 * c2 * cf,
            arm_base.y + l2 * c2 * sf,
            h + l1 + l2 * s2,
        );
        data.joint_frames[2] = Isometry3::from_parts(elbow, yaw_pitch(h_phi, h_2));

        // Pitch axes of q2 and q3 in world axes: Rz(phi) (0, -1, 0).
        let (ax, ay) = (sf, -cf);
        let dr2 = -l2 * s2 - l3 * s23;
        let dr3 = -l3 * s23;
        let columns: [[f64; 6]; 5] = [
            [cp, sp, 0.0, 0.0, 0.0, 0.0],
            [-(a * sp + r * sf), a * cp + r * cf, 0.0, 0.0, 0.0, 1.0],
            [-r * sf, r * cf, 0.0, 0.0, 0.0, 1.0],
            [dr2 * cf, dr2 * sf, r, ax, ay, 0.0],
            [dr3 * cf, dr3 * sf, l3 * c23, ax, ay, 0.0],
        ];
        for (i, column) in columns.iter().enumerate() {
            data.jacobian.column_mut(i).copy_from_slice(column);
        }
        Ok(())
    }
}
