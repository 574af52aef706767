//! Self-collision: the pairs of the robot's own bodies that are checked, chosen once when the
//! model is built, and their proximities.

use nalgebra::Vector3;
use nullspace_kinematics::{KinematicModel, PairExclusion};

use super::model::Body;

/// Two robot bodies checked against each other (indices of
/// [`CollisionModel::bodies`](super::CollisionModel::bodies), `a < b`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SelfPair {
    /// The first body.
    pub a: usize,
    /// The second body.
    pub b: usize,
}

/// The self-collision pairs of a model: every pair of bodies on different links less those
/// the robot's [`SelfCollision`](nullspace_kinematics::SelfCollision) rules exclude, with
/// how many each rule excluded. Empty when the robot has self-collision off.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SelfPairs {
    pairs: Vec<SelfPair>,
    /// Excluded pairs by reason: same rigid group, adjacent, SRDF, manifest.
    excluded: [usize; 4],
}

impl SelfPairs {
    pub(super) fn new(robot: &dyn KinematicModel, bodies: &[Body]) -> Self {
        let mut pairs = SelfPairs::default();
        let Some(rules) = robot.self_collision() else {
            return pairs;
        };
        for a in 0..bodies.len() {
            for b in a + 1..bodies.len() {
                match rules.exclusion(bodies[a].link, bodies[b].link) {
                    None => pairs.pairs.push(SelfPair { a, b }),
                    Some(reason) => pairs.excluded[slot(reason)] += 1,
                }
            }
        }
        pairs
    }

    /// The pairs kept.
    pub fn pairs(&self) -> &[SelfPair] {
        &self.pairs
    }

    /// How many body pairs `reason` excluded (each pair counts once, for the first reason
    /// that applies: same group, adjacent, SRDF, manifest).
    pub fn excluded(&self, reason: PairExclusion) -> usize {
        self.excluded[slot(reason)]
    }
}

fn slot(reason: PairExclusion) -> usize {
    match reason {
        PairExclusion::SameGroup => 0,
        PairExclusion::Adjacent => 1,
        PairExclusion::Srdf => 2,
        PairExclusion::Manifest => 3,
    }
}

/// The closest approach between the two bodies of a self-collision pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfProximity {
    /// Index of the pair ([`SelfPairs::pairs`]).
    pub pair: usize,
    /// Signed distance (negative when they overlap), m.
    pub distance: f64,
    /// Closest point on body `a`, world.
    pub point_a: Vector3<f64>,
    /// Closest point on body `b`, world.
    pub point_b: Vector3<f64>,
    /// Unit normal from body `a` towards body `b`, world.
    pub normal: Vector3<f64>,
}
