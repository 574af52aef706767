//! Obstacle avoidance by the platform, in the paper's form `v0 = [u_obs, w_obs, 0, ...]`.

use nalgebra::DVector;
use nullspace_kinematics::{BaseKind, KinematicModel};

use super::Distances;
use crate::{CollisionModel, Objective, ObjectiveError, StepContext};

/// The platform backs off from and turns away from nearby obstacles.
///
/// For every platform body (the footprint) within the influence distance `d_i` of an
/// obstacle, with `d` the distance, `beta` the bearing of the obstacle's closest point seen
/// from the base reference point (0 ahead, positive to the left) and
/// `rho = ((d_i - d) / (d_i - d_s))^2`:
///
/// ```text
/// u_obs = -k_u * rho * cos(beta)                        (back off from what is ahead)
/// w_obs = -k_w * rho * side * (1 + cos(beta)) / 2       (turn away from the obstacle's side)
/// ```
///
/// summed over obstacles. `side` is +1 when the obstacle lies to the left of the tool point
/// (seen along the platform's heading) and -1 when it lies to the right; an obstacle keeps its
/// side until it lies more than `side_hysteresis` ([`DEFAULT_SIDE_HYSTERESIS`]) on the other
/// side, so that the turn does not flip while the obstacle is near the tool's line: the platform keeps the
/// tool between itself and the obstacle (it passes on the far side of the tool's path), so the
/// arm reaches away from the obstacle, and a unicycle, which cannot side-step, turns early. The turn is strongest for obstacles
/// ahead and fades for obstacles behind; everything fades to zero, with zero slope, at `d_i`.
/// An omnidirectional base also gets the sideways part `vy_obs = -k_u * rho * side`.
pub struct PlatformAvoidance {
    distances: Distances,
    linear_gain: f64,
    angular_gain: f64,
    side_hysteresis: f64,
    side_switch_time: f64,
    /// The side each obstacle is passed on (+1 left of the tool, -1 right, 0 not yet seen).
    sides: Vec<f64>,
    /// The side each obstacle's push uses, moving to `sides` over `side_switch_time` (`None`
    /// before it is first seen).
    pushes: Vec<Option<f64>>,
    /// Whether an obstacle's push moved this step (an obstacle has one proximity per body).
    moved: Vec<bool>,
}

impl PlatformAvoidance {
    /// Platform avoidance of `robot` among the obstacles of `collision`, with gains `k_u` (m/s)
    /// and `k_w` (rad/s).
    pub fn new(
        robot: &dyn KinematicModel,
        collision: &CollisionModel,
        distances: Distances,
        linear_gain: f64,
        angular_gain: f64,
    ) -> Result<Self, ObjectiveError> {
        distances.validate("platform-avoidance")?;
        for (field, value) in [("linear_gain", linear_gain), ("angular_gain", angular_gain)] {
            if !value.is_finite() {
                return Err(ObjectiveError::NonFinite {
                    objective: "objective `platform-avoidance`".into(),
                    field: field.into(),
                    value,
                });
            }
        }
        let unsupported = |message: &str| ObjectiveError::Unsupported {
            objective: "platform-avoidance".into(),
            message: message.into(),
        };
        if robot.base_kind() == BaseKind::Fixed {
            return Err(unsupported("the robot has a fixed base"));
        }
        if !collision.bodies().iter().any(|b| b.on_platform) {
            return Err(unsupported(
                "the robot has no platform collision body: add [collision] footprint to its robot.toml",
            ));
        }
        Ok(PlatformAvoidance {
            distances,
            linear_gain,
            angular_gain,
            side_hysteresis: DEFAULT_SIDE_HYSTERESIS,
            side_switch_time: DEFAULT_SIDE_SWITCH_TIME,
            sides: vec![0.0; collision.obstacles().len()],
            pushes: vec![None; collision.obstacles().len()],
            moved: vec![false; collision.obstacles().len()],
        })
    }

    /// With the side of an obstacle kept until it lies more than `hysteresis` metres on the
    /// other side of the tool's line (0: re-decided every step, as earlier versions did, which
    /// made the turn flip on consecutive steps while an obstacle lay near the tool's line).
    pub fn with_side_hysteresis(mut self, hysteresis: f64) -> Result<Self, ObjectiveError> {
        if !(hysteresis.is_finite() && hysteresis >= 0.0) {
            return Err(ObjectiveError::NonFinite {
                objective: "objective `platform-avoidance`".into(),
                field: "side_hysteresis".into(),
                value: hysteresis,
            });
        }
        self.side_hysteresis = hysteresis;
        Ok(self)
    }

    /// With an obstacle's push moving from one side to the other over `seconds` when the side
    /// it is passed on changes (0: at once, as earlier versions did, a step of `2 k_w rho` in
    /// the turn within one period).
    pub fn with_side_switch_time(mut self, seconds: f64) -> Result<Self, ObjectiveError> {
        if !(seconds.is_finite() && seconds >= 0.0) {
            return Err(ObjectiveError::NonFinite {
                objective: "objective `platform-avoidance`".into(),
                field: "side_switch_time".into(),
                value: seconds,
            });
        }
        self.side_switch_time = seconds;
        Ok(self)
    }

    /// The side obstacle `obstacle`'s push uses this step: `side` where it was first seen or
    /// switches at once, else the last one moved toward `side` by `2 T0 / side_switch_time`.
    fn push_side(&mut self, obstacle: usize, side: f64, period: f64) -> f64 {
        let (Some(push), Some(moved)) =
            (self.pushes.get_mut(obstacle), self.moved.get_mut(obstacle))
        else {
            return side;
        };
        let next = match *push {
            None => side,
            Some(last) if *moved => last,
            Some(_) if self.side_switch_time <= 0.0 => side,
            Some(last) => {
                let step = 2.0 * period / self.side_switch_time;
                last + (side - last).clamp(-step, step)
            }
        };
        *moved = true;
        *push = Some(next);
        next
    }

    /// The side obstacle `obstacle` is passed on, its closest point `lateral` metres left of
    /// the tool's line: the side it was passed on so far, until it lies beyond the band on
    /// the other side (the first time, its side, left on the line itself).
    fn side_of(&mut self, obstacle: usize, lateral: f64) -> f64 {
        let seen = if lateral >= 0.0 { 1.0 } else { -1.0 };
        let Some(side) = self.sides.get_mut(obstacle) else {
            return seen;
        };
        if *side == 0.0 || (seen != *side && lateral.abs() > self.side_hysteresis) {
            *side = seen;
        }
        *side
    }
}

/// The band (m) about the tool's line within which an obstacle keeps the side it is passed on
/// (docs/motion.md): wider than what one period moves an obstacle sideways at the shipped
/// speeds and periods, so that the turn cannot flip back and forth across the line.
pub const DEFAULT_SIDE_HYSTERESIS: f64 = 0.05;

/// The time (s) an obstacle's push takes to move from one side to the other when the side it
/// is passed on changes (docs/motion.md): ten periods of 50 ms, so that the turn ramps instead
/// of stepping by `2 k_w rho`.
pub const DEFAULT_SIDE_SWITCH_TIME: f64 = 0.5;

impl Objective for PlatformAvoidance {
    fn name(&self) -> &str {
        "platform-avoidance"
    }

    fn collision_reach(&self) -> Option<f64> {
        Some(self.distances.influence)
    }

    fn preferred_velocity(
        &mut self,
        ctx: &StepContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        let collision = ctx.require_collision("platform-avoidance")?;
        let base = ctx.data().base();
        let tool = ctx.data().tool().translation.vector;
        let heading = ctx.q()[2];
        let left = nalgebra::Vector3::new(-heading.sin(), heading.cos(), 0.0);
        let (mut forward, mut sideways, mut turn) = (0.0, 0.0, 0.0);
        self.moved.fill(false);
        for p in collision
            .within(self.distances.influence)
            .filter(|p| collision.model.bodies()[p.body].on_platform)
        {
            let rel = p.obstacle_point - base.translation.vector;
            let bearing = rel.y.atan2(rel.x) - heading;
            let cos_b = bearing.cos();
            let rho = self.distances.strength(p.distance);
            let lateral = (p.obstacle_point - tool).dot(&left);
            let side = self.side_of(p.obstacle, lateral);
            let side = self.push_side(p.obstacle, side, ctx.period);
            forward -= self.linear_gain * rho * cos_b;
            sideways -= self.linear_gain * rho * side;
            turn -= self.angular_gain * rho * side * 0.5 * (1.0 + cos_b);
        }
        match ctx.model().base_kind() {
            BaseKind::Unicycle => {
                out[0] = forward;
                out[1] = turn;
            }
            BaseKind::Omnidirectional => {
                out[0] = forward;
                out[1] = sideways;
                out[2] = turn;
            }
            BaseKind::Fixed => {}
        }
        Ok(())
    }
}

/// `kind = "platform-avoidance"`: the paper's platform obstacle avoidance `[u_obs, w_obs]`.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformAvoidanceConfig {
    /// Weight of the objective in the sum.
    #[serde(default = "crate::config::one")]
    pub weight: f64,
    /// `k_u` (m/s).
    #[serde(default = "crate::config::one")]
    pub linear_gain: f64,
    /// `k_w` (rad/s).
    #[serde(default = "crate::config::one")]
    pub angular_gain: f64,
    /// Distance (m) below which obstacles are felt.
    pub influence_distance: f64,
    /// Distance (m) to keep.
    #[serde(default)]
    pub safety_distance: f64,
    /// Band (m) about the tool's line within which an obstacle keeps its side
    /// ([`DEFAULT_SIDE_HYSTERESIS`]; 0: re-decided every step, as in earlier versions).
    #[serde(default = "default_side_hysteresis")]
    pub side_hysteresis: f64,
    /// Time (s) an obstacle's push takes to change sides ([`DEFAULT_SIDE_SWITCH_TIME`]; 0: at
    /// once, as in earlier versions).
    #[serde(default = "default_side_switch_time")]
    pub side_switch_time: f64,
}

fn default_side_switch_time() -> f64 {
    DEFAULT_SIDE_SWITCH_TIME
}

fn default_side_hysteresis() -> f64 {
    DEFAULT_SIDE_HYSTERESIS
}

impl crate::ObjectiveConfig for PlatformAvoidanceConfig {
    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(&self, ctx: &crate::BuildContext<'_>) -> Result<Box<dyn Objective>, ObjectiveError> {
        let distances = Distances {
            influence: self.influence_distance,
            safety: self.safety_distance,
        };
        Ok(Box::new(
            PlatformAvoidance::new(
                ctx.robot,
                ctx.collision()?,
                distances,
                self.linear_gain,
                self.angular_gain,
            )?
            .with_side_hysteresis(self.side_hysteresis)?
            .with_side_switch_time(self.side_switch_time)?,
        ))
    }
}
