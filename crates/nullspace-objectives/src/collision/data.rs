//! The per-controller half: the proximities of one step, filled once by the controller and read
//! by every objective and limit of that step.

use nalgebra::Matrix6xX;
use nullspace_kinematics::Configuration;

use super::{CollisionModel, Proximity};

/// The proximities of the robot's bodies to the obstacles at one configuration, looked up to a
/// reach fixed when the data is made (the largest distance any of its readers needs).
///
/// Allocates only when made; [`update`](Self::update) reuses the buffer.
#[derive(Debug, Clone)]
pub struct CollisionData {
    reach: f64,
    proximities: Vec<Proximity>,
}

impl CollisionData {
    /// Data for `model`, looking `reach` metres out.
    pub fn new(model: &CollisionModel, reach: f64) -> Self {
        CollisionData {
            reach,
            proximities: Vec::with_capacity(model.pairs()),
        }
    }

    /// How far the queries look (m).
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// Queries every body-obstacle pair at `config` (closer than the reach).
    pub fn update(&mut self, model: &CollisionModel, config: &Configuration<'_>) {
        model.query(
            config.model(),
            config.data(),
            config.q(),
            self.reach,
            &mut self.proximities,
        );
    }

    /// The pairs closer than the reach, from the last update.
    pub fn proximities(&self) -> &[Proximity] {
        &self.proximities
    }

    /// Smallest signed distance over every pair of the last update (the reach when none is
    /// closer); `None` when the model has no pairs.
    pub fn clearance(&self, model: &CollisionModel) -> Option<f64> {
        (model.pairs() > 0).then(|| {
            self.proximities
                .iter()
                .map(|p| p.distance)
                .fold(self.reach, f64::min)
        })
    }
}

/// What an objective or a limit reads of collisions in one step: the model and this step's
/// proximities.
#[derive(Clone, Copy)]
pub struct CollisionView<'a> {
    /// The bodies and obstacles.
    pub model: &'a CollisionModel,
    /// The pairs within the data's reach at this step's configuration.
    pub proximities: &'a [Proximity],
}

impl<'a> CollisionView<'a> {
    /// The pairs closer than `within` (which must not exceed the data's reach).
    pub fn within(&self, within: f64) -> impl Iterator<Item = &'a Proximity> + 'a {
        self.proximities.iter().filter(move |p| p.distance < within)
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
}
