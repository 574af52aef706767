//! Distances that never see more room than there is.
//!
//! parry's queries are iterative (GJK, EPA) and stop within a tolerance: a hull-to-cylinder
//! distance can come out micrometres above the true one, and a collision constraint fed with it
//! lets the bodies that much closer than it was told. Whatever the query did, any unit direction
//! `n` gives a lower bound of the signed distance of two convex shapes, their separation along
//! it: `sep(n) = min_{b in B} n.b - max_{a in A} n.a` (the signed distance is the largest
//! separation over all directions, the separating-axis dual of the distance problem, for
//! separated and overlapping shapes alike). With the query's own normal the bound is as tight
//! as the query (the gap to the query's distance is its error bound), and it needs only the two
//! support points, which parry computes exactly for every convex shape we build (hulls, boxes,
//! spheres, cylinders, capsules, rounded hulls).

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::Shape;

/// Rounding slack per metre of the shapes' reach from the origin: the support points and dot
/// products carry a few units in the last place.
const ROUNDING: f64 = 16.0 * f64::EPSILON;

/// A certified lower bound of the signed distance between `shape1` at `pose1` and `shape2` at
/// `pose2`, from the unit `normal` (world, from shape 1 towards shape 2) and the `distance` a
/// query reported: the separation along the normal, less its rounding, and never above
/// `distance`. `reach` is how far the shapes extend from the origin (for the rounding). A shape
/// without a support map (none we build) keeps `distance` less the rounding.
pub(super) fn certified_distance(
    pose1: &Pose,
    shape1: &dyn Shape,
    pose2: &Pose,
    shape2: &dyn Shape,
    normal: Vector,
    distance: f64,
    reach: f64,
) -> f64 {
    let slack = ROUNDING * (1.0 + reach);
    let (Some(a), Some(b)) = (shape1.as_support_map(), shape2.as_support_map()) else {
        return distance - slack;
    };
    let Some(n) = normal.try_normalize() else {
        return distance - slack;
    };
    let farthest_a = pose1.transform_point(a.local_support_point(pose1.rotation.inverse() * n));
    let nearest_b = pose2.transform_point(b.local_support_point(pose2.rotation.inverse() * -n));
    let separation = n.dot(nearest_b) - n.dot(farthest_a);
    if separation.is_finite() {
        separation.min(distance) - slack
    } else {
        distance - slack
    }
}
