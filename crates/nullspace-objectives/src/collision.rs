//! Robot bodies and obstacles, and the distance queries between them (parry3d-f64).
//!
//! The robot's collision shapes come from its model (URDF `<collision>` primitives, the
//! manifest's footprint and capsules); obstacles come from the scenario. This is the one
//! place that converts between nalgebra and parry's glam types.

use std::sync::{Arc, Mutex};

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use nullspace_kinematics::{KinematicsData, Primitive, Robot};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use crate::ObjectiveError;

/// The shape of an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObstacleShape {
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A box with full side lengths `size`.
    Box {
        /// Side lengths (m).
        size: Vector3<f64>,
    },
    /// A cylinder along its local z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Height (m).
        height: f64,
    },
}

/// A static obstacle: a shape at a world pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Name used in logs.
    pub name: String,
    /// Its shape.
    pub shape: ObstacleShape,
    /// World pose of the shape's centre.
    pub pose: Isometry3<f64>,
}

impl Obstacle {
    /// A vertical cylinder standing on the floor at `(x, y)`.
    pub fn vertical_cylinder(
        name: impl Into<String>,
        x: f64,
        y: f64,
        radius: f64,
        height: f64,
    ) -> Self {
        Obstacle {
            name: name.into(),
            shape: ObstacleShape::Cylinder { radius, height },
            pose: Isometry3::translation(x, y, height / 2.0),
        }
    }

    fn validate(&self) -> Result<(), ObjectiveError> {
        let invalid = |field: &str, value: f64| ObjectiveError::InvalidObstacle {
            obstacle: self.name.clone(),
            field: field.to_string(),
            value,
        };
        let pose = self
            .pose
            .translation
            .vector
            .iter()
            .chain(self.pose.rotation.coords.iter());
        if let Some(&value) = pose.clone().find(|x| !x.is_finite()) {
            return Err(invalid("pose", value));
        }
        let sizes: &[(&str, f64)] = match &self.shape {
            ObstacleShape::Sphere { radius } => &[("radius", *radius)],
            ObstacleShape::Box { size } => &[("size", size.x), ("size", size.y), ("size", size.z)],
            ObstacleShape::Cylinder { radius, height } => {
                &[("radius", *radius), ("height", *height)]
            }
        };
        match sizes.iter().find(|(_, v)| !(*v > 0.0 && v.is_finite())) {
            Some(&(field, value)) => Err(invalid(field, value)),
            None => Ok(()),
        }
    }
}

/// The closest approach between one robot body and one obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proximity {
    /// Index of the robot body ([`CollisionScene::bodies`]).
    pub body: usize,
    /// Index of the obstacle.
    pub obstacle: usize,
    /// Signed distance (negative when they overlap), m.
    pub distance: f64,
    /// Closest point on the robot body, world.
    pub robot_point: Vector3<f64>,
    /// Closest point on the obstacle, world.
    pub obstacle_point: Vector3<f64>,
    /// Unit normal from the robot body towards the obstacle, world.
    pub normal: Vector3<f64>,
}

/// One robot collision body: a parry shape on a chain link.
#[derive(Clone)]
pub struct Body {
    /// Link index ([`nullspace_kinematics::Chain::links`]).
    pub link: usize,
    /// The moving joint the link follows (`None`: the base link).
    pub joint: Option<usize>,
    /// Whether the body belongs to the platform (it moves with the base link only).
    pub on_platform: bool,
    local: Isometry3<f64>,
    shape: SharedShape,
}

/// The robot's collision bodies and the scenario's obstacles.
pub struct CollisionScene {
    robot: Arc<Robot>,
    bodies: Vec<Body>,
    obstacles: Vec<Obstacle>,
    obstacle_shapes: Vec<SharedShape>,
    cache: Mutex<ProximityCache>,
}

/// The last distance query: every objective, constraint and the clearance monitor of a step
/// asks at the same `q`, so the scene answers all of them from one query.
#[derive(Default)]
struct ProximityCache {
    q: Vec<f64>,
    /// The largest distance any caller has asked about; queries look this far.
    reach: f64,
    valid: bool,
    pairs: Vec<Proximity>,
}

/// Parry's cylinders and capsules run along y; URDF's along z.
fn z_to_y() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2)
}

fn to_pose(isometry: &Isometry3<f64>) -> Pose {
    Pose::from(*isometry)
}

fn to_vector(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

impl CollisionScene {
    /// The scene of `robot`'s collision shapes and `obstacles`.
    pub fn new(robot: Arc<Robot>, obstacles: Vec<Obstacle>) -> Result<Self, ObjectiveError> {
        let links = &robot.chain().links;
        let bodies = robot
            .collision_shapes()
            .iter()
            .map(|shape| {
                let (local, parry) = match shape.primitive {
                    Primitive::Box { size } => (
                        shape.origin,
                        SharedShape::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
                    ),
                    Primitive::Sphere { radius } => (shape.origin, SharedShape::ball(radius)),
                    Primitive::Cylinder { radius, length } => (
                        shape.origin * z_to_y(),
                        SharedShape::cylinder(length / 2.0, radius),
                    ),
                    Primitive::Capsule { radius, length } => {
                        (shape.origin, SharedShape::capsule_z(length / 2.0, radius))
                    }
                };
                let joint = links[shape.link].joint;
                Body {
                    link: shape.link,
                    joint,
                    on_platform: joint.is_none(),
                    local,
                    shape: parry,
                }
            })
            .collect();
        for obstacle in &obstacles {
            obstacle.validate()?;
        }
        let obstacle_shapes = obstacles
            .iter()
            .map(|o| match o.shape {
                ObstacleShape::Sphere { radius } => SharedShape::ball(radius),
                ObstacleShape::Box { size } => {
                    SharedShape::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0)
                }
                ObstacleShape::Cylinder { radius, height } => {
                    SharedShape::cylinder(height / 2.0, radius)
                }
            })
            .collect();
        let obstacles = obstacles
            .into_iter()
            .map(|mut o| {
                if matches!(o.shape, ObstacleShape::Cylinder { .. }) {
                    o.pose *= z_to_y();
                }
                o
            })
            .collect();
        Ok(CollisionScene {
            robot,
            bodies,
            obstacles,
            obstacle_shapes,
            cache: Mutex::new(ProximityCache::default()),
        })
    }

    /// The robot.
    pub fn robot(&self) -> &Arc<Robot> {
        &self.robot
    }

    /// The robot's collision bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Number of body-obstacle pairs.
    pub fn pairs(&self) -> usize {
        self.bodies.len() * self.obstacles.len()
    }

    /// World pose of body `body` at `q` (with `data` computed at `q`).
    pub fn body_pose(&self, data: &KinematicsData, q: &[f64], body: usize) -> Isometry3<f64> {
        let b = &self.bodies[body];
        self.robot.link_pose(data, q, b.link) * b.local
    }

    /// Writes every body-obstacle pair closer than `within` into `out` (cleared first).
    ///
    /// The parry queries of one configuration are made once and shared by every caller
    /// (objectives, constraints, the clearance monitor); `q` must be the configuration `data`
    /// was computed at.
    pub fn proximities(
        &self,
        data: &KinematicsData,
        q: &[f64],
        within: f64,
        out: &mut Vec<Proximity>,
    ) {
        out.clear();
        let mut cache = self
            .cache
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let fresh = cache.valid && cache.reach >= within && cache.q.as_slice() == q;
        if !fresh {
            cache.reach = cache.reach.max(within);
            let reach = cache.reach;
            let ProximityCache {
                q: cached_q,
                pairs,
                valid,
                ..
            } = &mut *cache;
            cached_q.clear();
            cached_q.extend_from_slice(q);
            self.query(data, q, reach, pairs);
            *valid = true;
        }
        out.extend(cache.pairs.iter().filter(|p| p.distance < within));
    }

    /// Every body-obstacle pair closer than `within`, from parry.
    fn query(&self, data: &KinematicsData, q: &[f64], within: f64, out: &mut Vec<Proximity>) {
        out.clear();
        for (b, body) in self.bodies.iter().enumerate() {
            let pose = to_pose(&self.body_pose(data, q, b));
            for (o, (obstacle, shape)) in
                self.obstacles.iter().zip(&self.obstacle_shapes).enumerate()
            {
                let Ok(Some(contact)) = query::contact(
                    &pose,
                    body.shape.as_ref(),
                    &to_pose(&obstacle.pose),
                    shape.as_ref(),
                    within,
                ) else {
                    continue;
                };
                if contact.dist < within {
                    out.push(Proximity {
                        body: b,
                        obstacle: o,
                        distance: contact.dist,
                        robot_point: to_vector(contact.point1),
                        obstacle_point: to_vector(contact.point2),
                        normal: to_vector(contact.normal1),
                    });
                }
            }
        }
    }

    /// The approach rate of a proximity: writes `n^T J_c` (one entry per input) into `out`, so
    /// that `out . v` is how fast the body's closest point moves towards the obstacle and the
    /// distance changes at `-out . v`. `jacobian` is scratch space (6 x nv).
    pub fn approach_rates(
        &self,
        data: &KinematicsData,
        q: &[f64],
        proximity: &Proximity,
        jacobian: &mut nalgebra::Matrix6xX<f64>,
        mut out: impl FnMut(usize, f64),
    ) {
        let body = &self.bodies[proximity.body];
        self.robot
            .point_jacobian(data, q, body.joint, &proximity.robot_point, jacobian);
        for i in 0..jacobian.ncols() {
            out(i, jacobian.fixed_view::<3, 1>(0, i).dot(&proximity.normal));
        }
    }

    /// Smallest signed distance between any robot body and any obstacle (`None` when the
    /// scene has no pairs), looking at most `horizon` metres away.
    pub fn clearance(
        &self,
        data: &KinematicsData,
        q: &[f64],
        horizon: f64,
        scratch: &mut Vec<Proximity>,
    ) -> Option<f64> {
        if self.pairs() == 0 {
            return None;
        }
        self.proximities(data, q, horizon, scratch);
        Some(scratch.iter().map(|p| p.distance).fold(horizon, f64::min))
    }
}
