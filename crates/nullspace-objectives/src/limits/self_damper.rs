//! The velocity damper between the robot's own bodies: rows that keep every self-collision
//! pair apart.

use nalgebra::{DMatrix, DVector, Matrix6xX};

use crate::config::as_field;
use crate::{
    BuildContext, CollisionModel, Distances, Limit, LimitConfig, ObjectiveError, SelfProximity,
    StepContext, WitnessScratch,
};

/// The self-collision guard a controller installs by default when its robot has
/// self-collision pairs (as it installs wheel-speed limits): rows from 0.1 m, approach at most
/// 0.5 m/s there, never closer than 0.01 m ([`SelfCollisionDamper::guard`]).
pub const DEFAULT_SELF_COLLISION_DISTANCES: Distances = Distances {
    influence: 0.1,
    safety: 0.01,
};

/// The default guard's approach-speed gain `xi` (m/s).
pub const DEFAULT_SELF_COLLISION_GAIN: f64 = 0.5;

/// `[limits.self-collision-damper]`: the damper's distances and gain (defaults: the guard's,
/// 0.1 m, 0.01 m, 0.5 m/s), replacing the default guard; `enabled = false` alone turns the
/// guard off (an explicit opt-out). The robot's manifest must turn self-collision on.
///
/// ```
/// let config: nullspace_objectives::SelfCollisionDamperConfig =
///     toml::from_str("influence_distance = 0.15").unwrap();
/// assert_eq!((config.influence_distance, config.safety_distance), (0.15, 0.01));
/// let off: nullspace_objectives::SelfCollisionDamperConfig =
///     toml::from_str("enabled = false").unwrap();
/// assert!(!off.enabled);
/// ```
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelfCollisionDamperConfig {
    /// `false`: no self-collision rows (the robot's self-collision pairs are still measured).
    #[serde(default = "crate::config::yes")]
    pub enabled: bool,
    /// Distance (m) below which a pair gets an active row.
    #[serde(default = "default_influence")]
    pub influence_distance: f64,
    /// Distance (m) that may not be crossed.
    #[serde(default = "default_safety")]
    pub safety_distance: f64,
    /// Largest approach speed `xi` (m/s).
    #[serde(default = "default_gain")]
    pub gain: f64,
}

fn default_influence() -> f64 {
    DEFAULT_SELF_COLLISION_DISTANCES.influence
}

fn default_safety() -> f64 {
    DEFAULT_SELF_COLLISION_DISTANCES.safety
}

fn default_gain() -> f64 {
    DEFAULT_SELF_COLLISION_GAIN
}

impl Default for SelfCollisionDamperConfig {
    fn default() -> Self {
        SelfCollisionDamperConfig {
            enabled: true,
            influence_distance: default_influence(),
            safety_distance: default_safety(),
            gain: default_gain(),
        }
    }
}

impl LimitConfig for SelfCollisionDamperConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Limit>, ObjectiveError> {
        let model = ctx.self_collision().map_err(|e| as_field(e, ""))?;
        if !self.enabled {
            let defaults = SelfCollisionDamperConfig::default();
            if (self.influence_distance, self.safety_distance, self.gain)
                != (
                    defaults.influence_distance,
                    defaults.safety_distance,
                    defaults.gain,
                )
            {
                return Err(ObjectiveError::Config {
                    field: "enabled".into(),
                    message: "is false beside distances or a gain; give them, or turn the \
                              guard off, not both"
                        .into(),
                });
            }
            return Ok(Box::new(SelfCollisionDamper::disabled(model)));
        }
        let distances = Distances {
            influence: self.influence_distance,
            safety: self.safety_distance,
        };
        let damper = SelfCollisionDamper::new(model, distances, self.gain).map_err(|e| {
            let field = if matches!(&e, ObjectiveError::InvalidParameter { field, .. } if field == "gain") {
                "gain"
            } else {
                "influence_distance"
            };
            as_field(e, field)
        })?;
        Ok(Box::new(damper))
    }
}

/// One row per self-collision pair within the influence distance `d_i`:
///
/// ```text
/// n^T (J_a - J_b) v <= xi (d - d_s) / (d_i - d_s)
/// ```
///
/// with `n` the unit normal from body `a` towards body `b` and `J_a`, `J_b` the Jacobians of
/// their closest points: the distance `d` between two moving bodies may shrink at most at
/// `xi` m/s, ever more slowly as it nears the safety distance `d_s`, where it may not shrink
/// at all. Pairs farther than `d_i` get an inactive row (one row per pair, always).
pub struct SelfCollisionDamper {
    pairs: usize,
    distances: Distances,
    gain: f64,
    jacobians: [Matrix6xX<f64>; 2],
    scratch: SelfManifoldScratch,
}

/// Rows shared by the pairs nearest their safety distance, beyond one row per pair at its
/// closest points: up to three more points of each near pair's contact manifold. Where two flat
/// faces meet, the closest points' row alone lets the faces' far ends close faster than the
/// bound as they turn (PR2's palms passed 7 mm below the safety distance); the approach rate is
/// affine in the point, so rows at the manifold's corners hold the whole overlap to the bound.
/// A fixed pool keeps the problem's shape (and its size near one row per pair).
pub const SELF_DAMPER_MANIFOLD_ROWS: usize = 24;

/// Manifold rows per near pair at most.
const MANIFOLD_ROWS_PER_PAIR: usize = 3;

/// The share of the influence band, from the safety distance, within which a pair gets its
/// manifold rows besides the closest points' row.
const MANIFOLD_BAND: f64 = 0.25;

/// Buffers of the manifold rows, sized once so that a step allocates nothing.
struct SelfManifoldScratch {
    witness: WitnessScratch,
    proximities: Vec<SelfProximity>,
    /// Manifold points of the near pairs, for the pool.
    candidates: Vec<SelfProximity>,
}

impl Default for SelfManifoldScratch {
    fn default() -> Self {
        SelfManifoldScratch {
            witness: WitnessScratch::default(),
            proximities: Vec::with_capacity(32),
            candidates: Vec::with_capacity(256),
        }
    }
}

impl SelfCollisionDamper {
    /// A damper over the self-collision pairs of `model` with approach-speed gain `xi` (m/s).
    pub fn new(
        model: &CollisionModel,
        distances: Distances,
        gain: f64,
    ) -> Result<Self, ObjectiveError> {
        distances.validate("self-collision constraint")?;
        Distances::validate_damper_gain("self-collision constraint", gain)?;
        let nv = model.nv();
        Ok(SelfCollisionDamper {
            pairs: model.self_pairs().pairs().len(),
            jacobians: [Matrix6xX::zeros(nv), Matrix6xX::zeros(nv)],
            distances,
            gain,
            scratch: SelfManifoldScratch::default(),
        })
    }

    /// The default guard over the self-collision pairs of `model`
    /// ([`DEFAULT_SELF_COLLISION_DISTANCES`], [`DEFAULT_SELF_COLLISION_GAIN`]).
    pub fn guard(model: &CollisionModel) -> Self {
        let nv = model.nv();
        SelfCollisionDamper {
            pairs: model.self_pairs().pairs().len(),
            jacobians: [Matrix6xX::zeros(nv), Matrix6xX::zeros(nv)],
            distances: DEFAULT_SELF_COLLISION_DISTANCES,
            gain: DEFAULT_SELF_COLLISION_GAIN,
            scratch: SelfManifoldScratch::default(),
        }
    }

    /// No rows: the guard turned off, in its place (so that it replaces the default one).
    pub fn disabled(model: &CollisionModel) -> Self {
        let mut damper = SelfCollisionDamper::guard(model);
        damper.pairs = 0;
        damper
    }

    /// Whether it writes no rows ([`SelfCollisionDamper::disabled`]).
    pub fn is_disabled(&self) -> bool {
        self.pairs == 0
    }
}

impl Limit for SelfCollisionDamper {
    fn name(&self) -> &str {
        "self-collision"
    }

    fn collision_reach(&self) -> Option<f64> {
        (self.pairs > 0).then_some(self.distances.influence)
    }

    fn rows(&self) -> usize {
        if self.pairs == 0 {
            0
        } else {
            self.pairs + SELF_DAMPER_MANIFOLD_ROWS
        }
    }

    fn write_rows(
        &mut self,
        ctx: &StepContext<'_>,
        g: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        g.fill(0.0);
        h.fill(1.0);
        let collision = ctx.require_collision("self-collision constraint")?;
        let scratch = &mut self.scratch;
        scratch.candidates.clear();
        let near = self.distances.safety
            + MANIFOLD_BAND * (self.distances.influence - self.distances.safety);
        for p in collision.self_within(self.distances.influence) {
            if p.pair >= self.pairs {
                continue;
            }
            let row = p.pair;
            collision.self_approach_rates(ctx.config(), p, &mut self.jacobians, |i, rate| {
                g[(row, i)] = rate
            });
            h[row] = self.distances.damper_bound(p.distance, self.gain);
            // Far from the safety distance the bound leaves room for a face's far end.
            if p.distance > near {
                continue;
            }
            collision.self_manifold(
                ctx.config(),
                p,
                &mut scratch.witness,
                &mut scratch.proximities,
            );
            scratch
                .proximities
                .sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance));
            let distinct = scratch.proximities.iter().filter(|m| {
                (m.point_a - p.point_a).norm() >= 1e-4 || (m.point_b - p.point_b).norm() >= 1e-4
            });
            for m in distinct.take(MANIFOLD_ROWS_PER_PAIR) {
                if scratch.candidates.len() < scratch.candidates.capacity() {
                    scratch.candidates.push(*m);
                }
            }
        }
        // The pool goes to the nearest points over all pairs.
        scratch
            .candidates
            .sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance));
        for (j, m) in scratch
            .candidates
            .iter()
            .take(SELF_DAMPER_MANIFOLD_ROWS)
            .enumerate()
        {
            let row = self.pairs + j;
            collision.self_approach_rates(ctx.config(), m, &mut self.jacobians, |i, rate| {
                g[(row, i)] = rate
            });
            h[row] = self.distances.damper_bound(m.distance, self.gain);
        }
        Ok(())
    }
}
