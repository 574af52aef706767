//! The distance of every kept self-collision pair at one configuration, with names: what
//! `nullspace inspect --pairs` and Python's `Robot.distances` print.

use nalgebra::Vector3;
use nullspace_kinematics::{Configuration, KinematicModel};

use super::{CollisionData, CollisionModel};
use crate::ObjectiveError;

/// One kept self-collision pair at a configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct PairDistance {
    /// The links of its two bodies, as the URDF names them.
    pub links: [String; 2],
    /// Its two bodies ([`CollisionModel::bodies`]).
    pub bodies: [usize; 2],
    /// Signed distance (m, negative when they overlap): a certified lower bound.
    pub distance: f64,
    /// The closest points on the two bodies, world.
    pub points: [Vector3<f64>; 2],
    /// Unit normal from the first body towards the second, world.
    pub normal: Vector3<f64>,
}

impl CollisionModel {
    /// The distance of every kept self-collision pair of `robot` at `q`, in pair order
    /// ([`SelfPairs::pairs`](super::SelfPairs::pairs)), however far apart (no reach). Empty
    /// when the robot has self-collision off. A wrong `q` is an error naming it.
    ///
    /// ```
    /// # use nullspace_kinematics::{KinematicModel, Robot};
    /// # use nullspace_objectives::CollisionModel;
    /// let robot = Robot::from_manifest(concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/tiago-like/robot.toml")).unwrap();
    /// let collision = CollisionModel::new(&robot, Vec::new()).unwrap();
    /// let q = vec![0.0; robot.nq()];
    /// let pairs = collision.pair_distances(&robot, &q).unwrap();
    /// assert_eq!(pairs.len(), collision.self_pairs().pairs().len());
    /// assert!(pairs.iter().all(|p| p.distance.is_finite() && p.links[0] != p.links[1]));
    /// ```
    pub fn pair_distances(
        &self,
        robot: &dyn KinematicModel,
        q: &[f64],
    ) -> Result<Vec<PairDistance>, ObjectiveError> {
        let mut kinematics = robot.new_data();
        let config = Configuration::compute(robot, q, &mut kinematics).map_err(|e| {
            ObjectiveError::Config {
                field: "q".into(),
                message: e.to_string(),
            }
        })?;
        let mut data = CollisionData::new(self, f64::INFINITY);
        data.update(self, &config);
        let name = |body: usize| {
            let link = self.bodies()[body].link;
            robot
                .link_names()
                .get(link)
                .cloned()
                .unwrap_or_else(|| format!("link {link}"))
        };
        Ok(data
            .self_proximities()
            .iter()
            .filter_map(|p| {
                let pair = self.self_pairs().pairs().get(p.pair)?;
                Some(PairDistance {
                    links: [name(pair.a), name(pair.b)],
                    bodies: [pair.a, pair.b],
                    distance: p.distance,
                    points: [p.point_a, p.point_b],
                    normal: p.normal,
                })
            })
            .collect())
    }
}
