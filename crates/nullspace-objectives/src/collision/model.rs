//! The immutable half: the robot's collision bodies and the obstacles, shared by every
//! controller and thread (`Send + Sync`, no interior mutability).

use nalgebra::{Isometry3, Matrix6xX, Point3, Vector3};
use nullspace_kinematics::{KinematicModel, KinematicsData, Primitive};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use super::certified::certified_distance;
use super::hull::{HullInfo, mesh_hull};
use super::obb::{LocalBox, apart};
use super::self_pairs::{SelfPairs, SelfProximity};
use super::witness::{Approach, WitnessScratch};
use super::{Obstacle, ObstacleShape, Proximity, to_pose, to_vector, z_to_y};
use crate::ObjectiveError;

/// One robot collision body: a parry shape on a link of the model.
#[derive(Clone)]
pub struct Body {
    /// Link index (as [`KinematicModel::link_pose`] numbers links).
    pub link: usize,
    /// Whether the body belongs to the platform (it moves with the base only).
    pub on_platform: bool,
    local: Isometry3<f64>,
    shape: SharedShape,
    hull: Option<HullInfo>,
    /// Bounding sphere in the body frame (centre, radius), for the broad phase.
    sphere: (Point3<f64>, f64),
    /// Bounding box in the body frame, for the broad phase's second test.
    local_box: LocalBox,
}

impl Body {
    fn new(
        link: usize,
        on_platform: bool,
        local: Isometry3<f64>,
        shape: SharedShape,
        hull: Option<HullInfo>,
    ) -> Self {
        let sphere = shape.compute_local_bounding_sphere();
        let c = sphere.center;
        let local_box = local_box(&shape);
        Body {
            link,
            on_platform,
            local,
            shape,
            hull,
            sphere: (Point3::new(c.x, c.y, c.z), sphere.radius),
            local_box,
        }
    }

    /// For a mesh, its collision hull: vertices before and after simplification, dilation.
    pub fn hull(&self) -> Option<&HullInfo> {
        self.hull.as_ref()
    }

    /// Side lengths (m) of the box around the body in its own frame: for a mesh, the frame of
    /// its `<collision>` origin.
    pub fn extents(&self) -> Vector3<f64> {
        let aabb = self.shape.compute_local_aabb();
        let e = aabb.maxs - aabb.mins;
        Vector3::new(e.x, e.y, e.z)
    }

    /// Radius (m) of the body's bounding sphere.
    pub fn bounding_radius(&self) -> f64 {
        self.sphere.1
    }
}

/// The robot's collision bodies and the scenario's obstacles: what collides, not where it is
/// this step (that is [`CollisionData`](super::CollisionData)).
///
/// Built from any [`KinematicModel`] that exposes link poses and collision shapes; a model
/// without them gives a model with no bodies.
pub struct CollisionModel {
    nv: usize,
    bodies: Vec<Body>,
    obstacles: Vec<Obstacle>,
    obstacle_shapes: Vec<SharedShape>,
    /// For a mesh obstacle, its collision hull.
    obstacle_hulls: Vec<Option<HullInfo>>,
    /// World bounding spheres of the obstacles (centre, radius).
    obstacle_spheres: Vec<(Vector3<f64>, f64)>,
    /// Bounding boxes of the obstacles in their frames.
    obstacle_boxes: Vec<LocalBox>,
    self_pairs: SelfPairs,
    broad_phase: bool,
}

impl CollisionModel {
    /// The collision model of `robot`'s collision shapes and `obstacles`.
    ///
    /// A mesh shape becomes the convex hull of its points (simplified when the mesh asks,
    /// see [`HullInfo`]); a mesh without points is an [`ObjectiveError::InvalidMesh`] (on a
    /// link) or an [`ObjectiveError::InvalidObstacleMesh`] (an obstacle's).
    pub fn new(
        robot: &dyn KinematicModel,
        obstacles: Vec<Obstacle>,
    ) -> Result<Self, ObjectiveError> {
        let bodies = robot
            .collision_shapes()
            .iter()
            .map(|shape| {
                let mut hull = None;
                let (local, parry) = match &shape.primitive {
                    Primitive::Mesh(mesh) => {
                        let (parry, info) =
                            mesh_hull(mesh).ok_or_else(|| ObjectiveError::InvalidMesh {
                                link: robot
                                    .link_names()
                                    .get(shape.link)
                                    .cloned()
                                    .unwrap_or_else(|| format!("link {}", shape.link)),
                                path: mesh.path().to_path_buf(),
                            })?;
                        hull = Some(info);
                        (shape.origin, parry)
                    }
                    Primitive::Box { size } => (
                        shape.origin,
                        SharedShape::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
                    ),
                    Primitive::Sphere { radius } => (shape.origin, SharedShape::ball(*radius)),
                    Primitive::Cylinder { radius, length } => (
                        shape.origin * z_to_y(),
                        SharedShape::cylinder(length / 2.0, *radius),
                    ),
                    Primitive::Capsule { radius, length } => {
                        (shape.origin, SharedShape::capsule_z(length / 2.0, *radius))
                    }
                };
                within_reach(&parry, &local, || {
                    let name = robot.link_names().get(shape.link).cloned();
                    format!("link `{}`", name.unwrap_or_else(|| shape.link.to_string()))
                })?;
                Ok(Body::new(
                    shape.link,
                    robot.link_on_platform(shape.link),
                    local,
                    parry,
                    hull,
                ))
            })
            .collect::<Result<Vec<_>, ObjectiveError>>()?;
        for obstacle in &obstacles {
            obstacle.validate()?;
        }
        let mut obstacle_shapes = Vec::with_capacity(obstacles.len());
        let mut obstacle_hulls = Vec::with_capacity(obstacles.len());
        for o in &obstacles {
            let (shape, hull) = match &o.shape {
                ObstacleShape::Sphere { radius } => (SharedShape::ball(*radius), None),
                ObstacleShape::Box { size } => (
                    SharedShape::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
                    None,
                ),
                ObstacleShape::Cylinder { radius, height } => {
                    (SharedShape::cylinder(height / 2.0, *radius), None)
                }
                ObstacleShape::Mesh(mesh) => {
                    let (shape, info) =
                        mesh_hull(mesh).ok_or_else(|| ObjectiveError::InvalidObstacleMesh {
                            obstacle: o.name.clone(),
                            path: mesh.path().to_path_buf(),
                        })?;
                    (shape, Some(info))
                }
            };
            within_reach(&shape, &o.pose, || format!("obstacle `{}`", o.name))?;
            obstacle_shapes.push(shape);
            obstacle_hulls.push(hull);
        }
        let obstacles: Vec<Obstacle> = obstacles
            .into_iter()
            .map(|mut o| {
                if matches!(o.shape, ObstacleShape::Cylinder { .. }) {
                    o.pose *= z_to_y();
                }
                o
            })
            .collect();
        let obstacle_spheres = obstacles
            .iter()
            .zip(&obstacle_shapes)
            .map(|(o, shape): (&Obstacle, &SharedShape)| {
                let sphere = shape.compute_local_bounding_sphere();
                let c = Point3::new(sphere.center.x, sphere.center.y, sphere.center.z);
                ((o.pose * c).coords, sphere.radius)
            })
            .collect();
        let obstacle_boxes = obstacle_shapes.iter().map(local_box).collect();
        Ok(CollisionModel {
            nv: robot.nv(),
            self_pairs: SelfPairs::new(robot, &bodies),
            bodies,
            obstacles,
            obstacle_shapes,
            obstacle_hulls,
            obstacle_spheres,
            obstacle_boxes,
            broad_phase: true,
        })
    }

    /// Turns the broad phase off or on (on by default): before the exact query of a
    /// body-obstacle pair, pairs whose bounding spheres are farther apart than the query's
    /// reach are skipped. It changes no result (such a pair is never within reach), only the
    /// time an update takes: off, every pair is queried exactly (for measurements).
    pub fn set_broad_phase(&mut self, on: bool) {
        self.broad_phase = on;
    }

    /// Number of inputs of the robot it was built for.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// The robot's collision bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// For mesh obstacle `index` ([`CollisionModel::obstacles`]), its collision hull; `None`
    /// for the other shapes (and out of range).
    pub fn obstacle_hull(&self, index: usize) -> Option<&HullInfo> {
        self.obstacle_hulls.get(index).and_then(Option::as_ref)
    }

    /// Number of body-obstacle pairs.
    pub fn pairs(&self) -> usize {
        self.bodies.len() * self.obstacles.len()
    }

    /// The self-collision pairs (none unless the robot has self-collision on), chosen once
    /// here: bodies on different links that its rules do not exclude.
    pub fn self_pairs(&self) -> &SelfPairs {
        &self.self_pairs
    }

    /// Whether the model has anything to query: body-obstacle or self-collision pairs.
    pub fn has_pairs(&self) -> bool {
        self.pairs() > 0 || !self.self_pairs.pairs().is_empty()
    }

    /// World pose of body `body` at `q` (with `data` computed at `q`); `None` when `model`
    /// exposes no link poses.
    pub fn body_pose(
        &self,
        model: &dyn KinematicModel,
        data: &KinematicsData,
        q: &[f64],
        body: usize,
    ) -> Option<Isometry3<f64>> {
        let b = &self.bodies[body];
        model.link_pose(data, q, b.link).map(|pose| pose * b.local)
    }

    /// Every body-obstacle pair closer than `within`, from parry, into `out`, and every
    /// self-collision pair closer than `within` into `self_out` (both cleared first); `poses`
    /// holds each body's world pose (one entry per body, scratch space), `warm` each self pair's
    /// last normal (the next GJK's start).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn query(
        &self,
        model: &dyn KinematicModel,
        data: &KinematicsData,
        q: &[f64],
        within: f64,
        poses: &mut [Option<Isometry3<f64>>],
        warm: &mut [Option<parry3d_f64::math::Vector>],
        out: &mut Vec<Proximity>,
        self_out: &mut Vec<SelfProximity>,
    ) {
        out.clear();
        self_out.clear();
        for (b, pose) in poses.iter_mut().enumerate() {
            *pose = self.body_pose(model, data, q, b);
        }
        for (b, body) in self.bodies.iter().enumerate() {
            let Some(world) = poses[b] else {
                continue;
            };
            let centre = (world * body.sphere.0).coords;
            let pose = to_pose(&world);
            for (o, (obstacle, shape)) in
                self.obstacles.iter().zip(&self.obstacle_shapes).enumerate()
            {
                let (obstacle_centre, obstacle_radius) = self.obstacle_spheres[o];
                if self.broad_phase
                    && ((centre - obstacle_centre).norm() - body.sphere.1 - obstacle_radius
                        > within
                        || apart(
                            &body.local_box,
                            &world,
                            &self.obstacle_boxes[o],
                            &obstacle.pose,
                            within,
                        ))
                {
                    continue;
                }
                let obstacle_pose = to_pose(&obstacle.pose);
                let Ok(Some(contact)) = query::contact(
                    &pose,
                    body.shape.as_ref(),
                    &obstacle_pose,
                    shape.as_ref(),
                    within,
                ) else {
                    continue;
                };
                let reach =
                    centre.norm() + body.sphere.1 + obstacle_centre.norm() + obstacle_radius;
                let distance = certified_distance(
                    &pose,
                    body.shape.as_ref(),
                    &obstacle_pose,
                    shape.as_ref(),
                    contact.normal1,
                    contact.dist,
                    reach,
                );
                if distance < within {
                    out.push(Proximity {
                        body: b,
                        obstacle: o,
                        distance,
                        robot_point: to_vector(contact.point1),
                        obstacle_point: to_vector(contact.point2),
                        normal: to_vector(contact.normal1),
                    });
                }
            }
        }
        for (pair, p) in self.self_pairs.pairs().iter().enumerate() {
            let (Some(pose_a), Some(pose_b)) = (poses[p.a], poses[p.b]) else {
                continue;
            };
            let (a, b) = (&self.bodies[p.a], &self.bodies[p.b]);
            if self.broad_phase
                && (((pose_a * a.sphere.0) - (pose_b * b.sphere.0)).norm()
                    - a.sphere.1
                    - b.sphere.1
                    > within
                    || apart(&a.local_box, &pose_a, &b.local_box, &pose_b, within))
            {
                continue;
            }
            let (parry_a, parry_b) = (to_pose(&pose_a), to_pose(&pose_b));
            let Some(contact) = warm_contact(
                &parry_a,
                a.shape.as_ref(),
                &parry_b,
                b.shape.as_ref(),
                within,
                warm.get_mut(pair),
            ) else {
                continue;
            };
            let reach = (pose_a * a.sphere.0).coords.norm()
                + a.sphere.1
                + (pose_b * b.sphere.0).coords.norm()
                + b.sphere.1;
            let distance = certified_distance(
                &parry_a,
                a.shape.as_ref(),
                &parry_b,
                b.shape.as_ref(),
                contact.normal1,
                contact.dist,
                reach,
            );
            if distance < within {
                self_out.push(SelfProximity {
                    pair,
                    distance,
                    point_a: to_vector(contact.point1),
                    point_b: to_vector(contact.point2),
                    normal: to_vector(contact.normal1),
                });
            }
        }
    }

    /// The signed distance (a certified lower bound) between bodies `a` and `b` at world poses
    /// `pose_a` and `pose_b`, or `None` when their bounding spheres are farther apart than
    /// `within` (then the bodies are too).
    pub fn body_distance(
        &self,
        a: usize,
        pose_a: &Isometry3<f64>,
        b: usize,
        pose_b: &Isometry3<f64>,
        within: f64,
    ) -> Option<f64> {
        let (ba, bb) = (self.bodies.get(a)?, self.bodies.get(b)?);
        let (ca, cb) = (pose_a * ba.sphere.0, pose_b * bb.sphere.0);
        if (ca - cb).norm() - ba.sphere.1 - bb.sphere.1 > within
            || apart(&ba.local_box, pose_a, &bb.local_box, pose_b, within)
        {
            return None;
        }
        let (pa, pb) = (to_pose(pose_a), to_pose(pose_b));
        let contact =
            query::contact(&pa, ba.shape.as_ref(), &pb, bb.shape.as_ref(), within).ok()??;
        let reach = ca.coords.norm() + ba.sphere.1 + cb.coords.norm() + bb.sphere.1;
        Some(certified_distance(
            &pa,
            ba.shape.as_ref(),
            &pb,
            bb.shape.as_ref(),
            contact.normal1,
            contact.dist,
            reach,
        ))
    }

    /// `proximity` with its closest points replaced by the spread witnesses
    /// ([`WitnessScratch`]): where a repulsion pushes so that its push does not jump as faces
    /// turn parallel. `spread` (m) 0 keeps the closest points.
    pub fn spread_witness(
        &self,
        model: &dyn KinematicModel,
        data: &KinematicsData,
        q: &[f64],
        proximity: &Proximity,
        spread: f64,
        scratch: &mut WitnessScratch,
    ) -> Proximity {
        let (Some(pose), Some(shape)) = (
            self.body_pose(model, data, q, proximity.body),
            self.obstacle_shapes.get(proximity.obstacle),
        ) else {
            return *proximity;
        };
        let (robot_point, obstacle_point) = scratch.spread(
            &Approach {
                pose1: &pose,
                shape1: self.bodies[proximity.body].shape.as_ref(),
                pose2: &self.obstacles[proximity.obstacle].pose,
                shape2: shape.as_ref(),
                normal: proximity.normal,
                distance: proximity.distance,
                point1: proximity.robot_point,
                point2: proximity.obstacle_point,
            },
            spread,
        );
        Proximity {
            robot_point,
            obstacle_point,
            ..*proximity
        }
    }

    /// `f` of a self-collision proximity's approach (both bodies' poses and shapes at `q`),
    /// or `None` when the pair or a pose is unknown.
    fn with_self_approach<R>(
        &self,
        model: &dyn KinematicModel,
        data: &KinematicsData,
        q: &[f64],
        proximity: &SelfProximity,
        f: impl FnOnce(&Approach<'_>) -> R,
    ) -> Option<R> {
        let pair = self.self_pairs.pairs().get(proximity.pair)?;
        let pose_a = self.body_pose(model, data, q, pair.a)?;
        let pose_b = self.body_pose(model, data, q, pair.b)?;
        Some(f(&Approach {
            pose1: &pose_a,
            shape1: self.bodies[pair.a].shape.as_ref(),
            pose2: &pose_b,
            shape2: self.bodies[pair.b].shape.as_ref(),
            normal: proximity.normal,
            distance: proximity.distance,
            point1: proximity.point_a,
            point2: proximity.point_b,
        }))
    }

    /// The points of a self-collision pair's contact manifold as proximities of the pair (its
    /// normal, each point's own separation along it) into `out` (cleared first): the places a
    /// damper must hold besides the closest points, where two flat faces meet.
    pub fn self_manifold(
        &self,
        model: &dyn KinematicModel,
        data: &KinematicsData,
        q: &[f64],
        proximity: &SelfProximity,
        scratch: &mut WitnessScratch,
        out: &mut Vec<SelfProximity>,
    ) {
        out.clear();
        self.with_self_approach(model, data, q, proximity, |approach| {
            let points = scratch.manifold_points(approach);
            out.extend(
                points
                    .iter()
                    .map(|&(point_a, point_b, distance)| SelfProximity {
                        point_a,
                        point_b,
                        distance,
                        ..*proximity
                    }),
            );
        });
    }

    /// [`spread_witness`](Self::spread_witness) for a self-collision proximity.
    pub fn self_spread_witness(
        &self,
        model: &dyn KinematicModel,
        data: &KinematicsData,
        q: &[f64],
        proximity: &SelfProximity,
        spread: f64,
        scratch: &mut WitnessScratch,
    ) -> SelfProximity {
        self.with_self_approach(model, data, q, proximity, |approach| {
            let (point_a, point_b) = scratch.spread(approach, spread);
            SelfProximity {
                point_a,
                point_b,
                ..*proximity
            }
        })
        .unwrap_or(*proximity)
    }

    /// The approach rate of a self-collision proximity: writes `n^T (J_a - J_b)` (one entry
    /// per input) into `out`, with `J_a`, `J_b` the Jacobians of the two closest points (both
    /// bodies move), so that the distance changes at `-out . v`. `ja` and `jb` are scratch
    /// space (6 x nv each).
    #[allow(clippy::too_many_arguments)]
    pub fn self_approach_rates(
        &self,
        model: &dyn KinematicModel,
        data: &KinematicsData,
        q: &[f64],
        proximity: &SelfProximity,
        ja: &mut Matrix6xX<f64>,
        jb: &mut Matrix6xX<f64>,
        mut out: impl FnMut(usize, f64),
    ) {
        let Some(pair) = self.self_pairs.pairs().get(proximity.pair) else {
            return;
        };
        let (a, b) = (&self.bodies[pair.a], &self.bodies[pair.b]);
        if !model.link_point_jacobian(data, q, a.link, &proximity.point_a, ja)
            || !model.link_point_jacobian(data, q, b.link, &proximity.point_b, jb)
        {
            return;
        }
        for i in 0..ja.ncols() {
            let relative = ja.fixed_view::<3, 1>(0, i) - jb.fixed_view::<3, 1>(0, i);
            out(i, relative.dot(&proximity.normal));
        }
    }

    /// The approach rate of a proximity: writes `n^T J_c` (one entry per input) into `out`, so
    /// that `out . v` is how fast the body's closest point moves towards the obstacle and the
    /// distance changes at `-out . v`. `jacobian` is scratch space (6 x nv).
    pub fn approach_rates(
        &self,
        model: &dyn KinematicModel,
        data: &KinematicsData,
        q: &[f64],
        proximity: &Proximity,
        jacobian: &mut Matrix6xX<f64>,
        mut out: impl FnMut(usize, f64),
    ) {
        let body = &self.bodies[proximity.body];
        if !model.link_point_jacobian(data, q, body.link, &proximity.robot_point, jacobian) {
            return;
        }
        for i in 0..jacobian.ncols() {
            out(i, jacobian.fixed_view::<3, 1>(0, i).dot(&proximity.normal));
        }
    }
}

/// Refuses a shape at `pose` that reaches beyond
/// [`MAX_GEOMETRY_EXTENT`](nullspace_kinematics::MAX_GEOMETRY_EXTENT) from the origin.
fn within_reach(
    shape: &SharedShape,
    pose: &nalgebra::Isometry3<f64>,
    what: impl FnOnce() -> String,
) -> Result<(), ObjectiveError> {
    let sphere = shape.compute_local_bounding_sphere();
    let centre = Vector3::new(sphere.center.x, sphere.center.y, sphere.center.z);
    let extent = (pose.translation.vector + pose.rotation * centre).norm() + sphere.radius;
    if extent.is_finite() && extent <= nullspace_kinematics::MAX_GEOMETRY_EXTENT {
        Ok(())
    } else {
        Err(ObjectiveError::GeometryOutOfRange {
            what: what(),
            extent,
        })
    }
}

/// The box around `shape` in its own frame.
fn local_box(shape: &SharedShape) -> LocalBox {
    let aabb = shape.compute_local_aabb();
    let (lo, hi) = (aabb.mins, aabb.maxs);
    LocalBox {
        centre: Point3::new(
            (lo.x + hi.x) / 2.0,
            (lo.y + hi.y) / 2.0,
            (lo.z + hi.z) / 2.0,
        ),
        half: Vector3::new(
            (hi.x - lo.x) / 2.0,
            (hi.y - lo.y) / 2.0,
            (hi.z - lo.z) / 2.0,
        ),
    }
}

/// `query::contact` between two shapes, its GJK started from `warm` (the normal of the pair's
/// last query, in the first shape's frame) and `warm` left holding this query's: support-map
/// shapes only (every shape we build), others through parry's dispatcher.
fn warm_contact(
    pose1: &parry3d_f64::math::Pose,
    shape1: &dyn parry3d_f64::shape::Shape,
    pose2: &parry3d_f64::math::Pose,
    shape2: &dyn parry3d_f64::shape::Shape,
    prediction: f64,
    warm: Option<&mut Option<parry3d_f64::math::Vector>>,
) -> Option<query::Contact> {
    use parry3d_f64::query::details::contact_support_map_support_map_with_params;
    use parry3d_f64::query::gjk::{GJKResult, VoronoiSimplex};
    let (Some(g1), Some(g2), Some(warm)) = (shape1.as_support_map(), shape2.as_support_map(), warm)
    else {
        return query::contact(pose1, shape1, pose2, shape2, prediction).ok()?;
    };
    let pos12 = pose1.inv_mul(pose2);
    let mut simplex = VoronoiSimplex::new();
    match contact_support_map_support_map_with_params(
        &pos12,
        g1,
        g2,
        prediction,
        &mut simplex,
        *warm,
    ) {
        GJKResult::ClosestPoints(point1, point2_1, normal1) => {
            *warm = Some(normal1);
            let dist = (point2_1 - point1).dot(normal1);
            let point2 = pos12.inverse_transform_point(point2_1);
            let normal2 = pos12.rotation.inverse() * -normal1;
            // World frame, as parry's `contact` gives it.
            Some(query::Contact::new(
                pose1.transform_point(point1),
                pose2.transform_point(point2),
                pose1.rotation * normal1,
                pose2.rotation * normal2,
                dist,
            ))
        }
        GJKResult::NoIntersection(direction) => {
            *warm = Some(direction);
            None
        }
        _ => {
            *warm = None;
            None
        }
    }
}
