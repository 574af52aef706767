//! Where a repulsion pushes: a witness point that moves continuously where the closest point
//! jumps.
//!
//! The distance between two separated convex shapes and its normal are continuous in their
//! poses (the closest point of a Minkowski difference to the origin is unique), but the
//! closest points are not: as two flat faces turn parallel, the closest point on each jumps
//! from one end of the face to the other. A repulsion applied through the closest point's
//! Jacobian jumps with it (the lever arm changes by the face's length in one step). The spread
//! witness averages the points of the pair's contact manifold (parry's clipped support
//! features, each with its own distance `d_i`) weighted by `(1 - (d_i - d) / spread)^2`
//! (0 beyond `spread`): over parallel faces every point counts alike and the witness sits at
//! the middle of their overlap; as the faces turn, the far points' weights fall continuously to
//! 0 and the witness slides to the near end. The weights' compact support keeps a switch of
//! support feature (a cylinder's side for its cap, one hull face for the next) from moving
//! the witness by more than the points within `spread` of the closest distance.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::query::ContactManifold;
use parry3d_f64::shape::{PolygonalFeature, Shape};

use super::{to_pose, to_vector};

/// Room for the clipped features of two polygons (four vertices each, as parry keeps them)
/// and their edge crossings, reserved once so that the step does not allocate.
const MANIFOLD_CAPACITY: usize = 32;

/// Scratch space of the spread witness (a contact manifold and two support features), kept
/// by each repulsion so that a step allocates nothing.
pub struct WitnessScratch {
    manifold: ContactManifold<(), ()>,
    feature1: PolygonalFeature,
    feature2: PolygonalFeature,
    /// The manifold's points, world, with their separations.
    points: Vec<(Vector3<f64>, Vector3<f64>, f64)>,
}

impl Default for WitnessScratch {
    fn default() -> Self {
        let mut manifold = ContactManifold::new();
        manifold.points.reserve(MANIFOLD_CAPACITY);
        WitnessScratch {
            manifold,
            feature1: PolygonalFeature::default(),
            feature2: PolygonalFeature::default(),
            points: Vec::with_capacity(MANIFOLD_CAPACITY),
        }
    }
}

/// The closest approach of two shapes as the spread witness sees it.
pub(super) struct Approach<'a> {
    pub pose1: &'a Isometry3<f64>,
    pub shape1: &'a dyn Shape,
    pub pose2: &'a Isometry3<f64>,
    pub shape2: &'a dyn Shape,
    /// Unit normal from shape 1 towards shape 2, world.
    pub normal: Vector3<f64>,
    pub distance: f64,
    /// The closest points, world: the witness where the manifold does not reach them.
    pub point1: Vector3<f64>,
    pub point2: Vector3<f64>,
}

impl WitnessScratch {
    /// The points of `approach`'s contact manifold, world, on shape 1 and shape 2, each with
    /// its separation along the normal; none when a shape has no polygonal features (a ball).
    pub(super) fn manifold_points(
        &mut self,
        approach: &Approach<'_>,
    ) -> &[(Vector3<f64>, Vector3<f64>, f64)] {
        self.points.clear();
        let (Some((pfm1, border1)), Some((pfm2, border2))) = (
            approach.shape1.as_polygonal_feature_map(),
            approach.shape2.as_polygonal_feature_map(),
        ) else {
            return &self.points;
        };
        let local_n1 = approach.pose1.rotation.inverse() * approach.normal;
        let local_n2 = approach.pose2.rotation.inverse() * -approach.normal;
        let pos12 = to_pose(&(approach.pose1.inverse() * approach.pose2));
        let (local_n1, local_n2) = (to_glam(&local_n1), to_glam(&local_n2));
        pfm1.local_support_feature(local_n1, &mut self.feature1);
        pfm2.local_support_feature(local_n2, &mut self.feature2);
        self.manifold.points.clear();
        PolygonalFeature::contacts(
            &pos12,
            &pos12.inverse(),
            local_n1,
            local_n2,
            &self.feature1,
            &self.feature2,
            &mut self.manifold,
            false,
        );
        for contact in &self.manifold.points {
            let p1 = to_vector(contact.local_p1 + local_n1 * border1);
            let p2 = to_vector(contact.local_p2 + local_n2 * border2);
            let world1 = (approach.pose1 * Point3::from(p1)).coords;
            let world2 = (approach.pose2 * Point3::from(p2)).coords;
            let distance = contact.dist - border1 - border2;
            if distance.is_finite() && world1.iter().chain(world2.iter()).all(|x| x.is_finite()) {
                self.points.push((world1, world2, distance));
            }
        }
        &self.points
    }

    /// The spread witnesses (world) on shape 1 and shape 2 of `approach`: its manifold's points
    /// ([`manifold_points`](Self::manifold_points)) weighted by [`witness_weight`]. The closest
    /// points themselves when `spread` is 0, when a shape has no polygonal features (a ball:
    /// its closest point never jumps) or when the manifold is empty; the closest points keep
    /// the weight `1 - max_i w_i`, so that they count only where the manifold misses the
    /// contact.
    pub(super) fn spread(
        &mut self,
        approach: &Approach<'_>,
        spread: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let closest = (approach.point1, approach.point2);
        if spread <= 0.0 {
            return closest;
        }
        let (mut sum1, mut sum2, mut total, mut heaviest) =
            (Vector3::zeros(), Vector3::zeros(), 0.0, 0.0_f64);
        for &(p1, p2, distance) in self.manifold_points(approach) {
            let weight = witness_weight(distance - approach.distance, spread);
            if weight <= 0.0 {
                continue;
            }
            sum1 += weight * p1;
            sum2 += weight * p2;
            total += weight;
            heaviest = heaviest.max(weight);
        }
        let closest_weight = (1.0 - heaviest).max(0.0);
        sum1 += closest_weight * approach.point1;
        sum2 += closest_weight * approach.point2;
        total += closest_weight;
        let witness = (sum1 / total, sum2 / total);
        if witness
            .0
            .iter()
            .chain(witness.1.iter())
            .all(|x| x.is_finite())
        {
            witness
        } else {
            closest
        }
    }
}

/// `(1 - e / spread)^2` for a point `e` farther than the closest distance, 0 beyond `spread`:
/// compact, so that a point that counts for nothing when a support feature switches (a face
/// turned away by more than `spread` over its width) cannot make the witness jump.
fn witness_weight(excess: f64, spread: f64) -> f64 {
    let x = (1.0 - excess.max(0.0) / spread).max(0.0);
    if x.is_finite() { x * x } else { 0.0 }
}

fn to_glam(v: &Vector3<f64>) -> parry3d_f64::math::Vector {
    parry3d_f64::math::Vector::new(v.x, v.y, v.z)
}
