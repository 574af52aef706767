//! The per-controller half: the proximities of one step, filled once by the controller and read
//! by every objective and limit of that step.

use nalgebra::{Isometry3, Matrix6xX};
use nullspace_kinematics::Configuration;

use super::{CollisionModel, Proximity, SelfProximity, WitnessScratch};

/// The proximities of the robot's bodies to the obstacles and to each other (its
/// self-collision pairs) at one configuration, looked up to a reach fixed when the data is
/// made (the largest distance any of its readers needs).
///
/// Allocates only when made; [`update`](Self::update) reuses the buffers.
#[derive(Debug, Clone)]
pub struct CollisionData {
    reach: f64,
    proximities: Vec<Proximity>,
    self_proximities: Vec<SelfProximity>,
    poses: Vec<Option<Isometry3<f64>>>,
    /// Per self-collision pair, the normal its last query found (in the first body's frame):
    /// the next query's GJK starts there, a few iterations from the answer when the robot has
    /// moved one period.
    warm: Vec<Option<parry3d_f64::math::Vector>>,
}

/// The smallest distance between two bodies of the robot at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfClearance {
    /// Signed distance (m); the data's reach when no pair is closer.
    pub distance: f64,
    /// The closest pair ([`SelfPairs::pairs`](super::SelfPairs::pairs)), `None` when no pair
    /// is within the reach.
    pub pair: Option<usize>,
}

impl CollisionData {
    /// Data for `model`, looking `reach` metres out.
    pub fn new(model: &CollisionModel, reach: f64) -> Self {
        CollisionData {
            reach,
            proximities: Vec::with_capacity(model.pairs()),
            self_proximities: Vec::with_capacity(model.self_pairs().pairs().len()),
            poses: vec![None; model.bodies().len()],
            warm: vec![None; model.self_pairs().pairs().len()],
        }
    }

    /// How far the queries look (m).
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// Queries every body-obstacle and self-collision pair at `config` (closer than the reach).
    pub fn update(&mut self, model: &CollisionModel, config: &Configuration<'_>) {
        // Sized for its model when made; another model's bodies get room here (once).
        self.poses.resize(model.bodies().len(), None);
        self.warm.resize(model.self_pairs().pairs().len(), None);
        model.query(
            config.model(),
            config.data(),
            config.q(),
            self.reach,
            &mut self.poses,
            &mut self.warm,
            &mut self.proximities,
            &mut self.self_proximities,
        );
    }

    /// The body-obstacle pairs closer than the reach, from the last update.
    pub fn proximities(&self) -> &[Proximity] {
        &self.proximities
    }

    /// The self-collision pairs closer than the reach, from the last update.
    pub fn self_proximities(&self) -> &[SelfProximity] {
        &self.self_proximities
    }

    /// Smallest signed distance over every body-obstacle pair of the last update (the reach
    /// when none is closer); `None` when the model has no such pairs.
    pub fn clearance(&self, model: &CollisionModel) -> Option<f64> {
        (model.pairs() > 0).then(|| {
            self.proximities
                .iter()
                .map(|p| p.distance)
                .fold(self.reach, f64::min)
        })
    }

    /// Smallest signed distance over every self-collision pair of the last update, and which
    /// pair; `None` when the model has no self-collision pairs.
    pub fn self_clearance(&self, model: &CollisionModel) -> Option<SelfClearance> {
        if model.self_pairs().pairs().is_empty() {
            return None;
        }
        let start = SelfClearance {
            distance: self.reach,
            pair: None,
        };
        Some(self.self_proximities.iter().fold(start, |best, p| {
            if p.distance < best.distance {
                SelfClearance {
                    distance: p.distance,
                    pair: Some(p.pair),
                }
            } else {
                best
            }
        }))
    }

    /// The view objectives and limits read.
    pub fn view<'a>(&'a self, model: &'a CollisionModel) -> CollisionView<'a> {
        CollisionView {
            model,
            proximities: &self.proximities,
            self_proximities: &self.self_proximities,
        }
    }
}

/// What an objective or a limit reads of collisions in one step: the model and this step's
/// proximities ([`CollisionData::view`]).
#[derive(Clone, Copy)]
pub struct CollisionView<'a> {
    /// The bodies and obstacles.
    pub model: &'a CollisionModel,
    /// The body-obstacle pairs within the data's reach at this step's configuration.
    pub proximities: &'a [Proximity],
    /// The self-collision pairs within the data's reach at this step's configuration.
    pub self_proximities: &'a [SelfProximity],
}

impl<'a> CollisionView<'a> {
    /// The body-obstacle pairs closer than `within` (which must not exceed the data's reach).
    pub fn within(&self, within: f64) -> impl Iterator<Item = &'a Proximity> + 'a {
        self.proximities.iter().filter(move |p| p.distance < within)
    }

    /// The self-collision pairs closer than `within` (which must not exceed the data's reach).
    pub fn self_within(&self, within: f64) -> impl Iterator<Item = &'a SelfProximity> + 'a {
        self.self_proximities
            .iter()
            .filter(move |p| p.distance < within)
    }

    /// [`CollisionModel::approach_rates`] at the configuration of `config`.
    pub fn approach_rates(
        &self,
        config: &Configuration<'_>,
        proximity: &Proximity,
        jacobian: &mut Matrix6xX<f64>,
        out: impl FnMut(usize, f64),
    ) {
        self.model.approach_rates(
            config.model(),
            config.data(),
            config.q(),
            proximity,
            jacobian,
            out,
        );
    }

    /// [`CollisionModel::spread_witness`] at the configuration of `config`.
    pub fn spread_witness(
        &self,
        config: &Configuration<'_>,
        proximity: &Proximity,
        spread: f64,
        scratch: &mut WitnessScratch,
    ) -> Proximity {
        self.model.spread_witness(
            config.model(),
            config.data(),
            config.q(),
            proximity,
            spread,
            scratch,
        )
    }

    /// [`CollisionModel::self_spread_witness`] at the configuration of `config`.
    pub fn self_spread_witness(
        &self,
        config: &Configuration<'_>,
        proximity: &SelfProximity,
        spread: f64,
        scratch: &mut WitnessScratch,
    ) -> SelfProximity {
        self.model.self_spread_witness(
            config.model(),
            config.data(),
            config.q(),
            proximity,
            spread,
            scratch,
        )
    }

    /// [`CollisionModel::self_manifold`] at the configuration of `config`.
    pub fn self_manifold(
        &self,
        config: &Configuration<'_>,
        proximity: &SelfProximity,
        scratch: &mut WitnessScratch,
        out: &mut Vec<SelfProximity>,
    ) {
        self.model.self_manifold(
            config.model(),
            config.data(),
            config.q(),
            proximity,
            scratch,
            out,
        );
    }

    /// [`CollisionModel::self_approach_rates`] at the configuration of `config`.
    pub fn self_approach_rates(
        &self,
        config: &Configuration<'_>,
        proximity: &SelfProximity,
        jacobians: &mut [Matrix6xX<f64>; 2],
        out: impl FnMut(usize, f64),
    ) {
        let [ja, jb] = jacobians;
        self.model.self_approach_rates(
            config.model(),
            config.data(),
            config.q(),
            proximity,
            ja,
            jb,
            out,
        );
    }
}
