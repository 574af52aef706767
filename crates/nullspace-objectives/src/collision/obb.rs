//! A broad phase tighter than bounding spheres for long links: oriented boxes, each body's
//! box in its own frame, and the separating-axis test of Gottschalk, Lin and Manocha
//! ("OBBTree", SIGGRAPH 1996) with a margin. Two boxes apart by more than the margin along any
//! of the 15 axes are that far apart, so their bodies are too: the pair needs no narrow phase.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

/// A box in a body's frame: centre and half sides.
#[derive(Debug, Clone, Copy)]
pub(super) struct LocalBox {
    pub centre: Point3<f64>,
    pub half: Vector3<f64>,
}

/// Whether the boxes `a` at `pose_a` and `b` at `pose_b` are separated by more than `margin`
/// along one of the 15 axes (then the shapes inside them are more than `margin` apart).
pub(super) fn apart(
    a: &LocalBox,
    pose_a: &Isometry3<f64>,
    b: &LocalBox,
    pose_b: &Isometry3<f64>,
    margin: f64,
) -> bool {
    let ra = pose_a.rotation.to_rotation_matrix().into_inner();
    let rb = pose_b.rotation.to_rotation_matrix().into_inner();
    // b's axes and the centres' offset in a's frame.
    let r: Matrix3<f64> = ra.transpose() * rb;
    let t = ra.transpose() * ((pose_b * b.centre) - (pose_a * a.centre));
    // Near-parallel edges make cross-product axes degenerate: pad |R| a little.
    let abs = r.map(|x| x.abs() + 1e-12);
    let (ha, hb) = (a.half, b.half);
    for i in 0..3 {
        let rb_i = hb[0] * abs[(i, 0)] + hb[1] * abs[(i, 1)] + hb[2] * abs[(i, 2)];
        if t[i].abs() - (ha[i] + rb_i) > margin {
            return true;
        }
    }
    for j in 0..3 {
        let ra_j = ha[0] * abs[(0, j)] + ha[1] * abs[(1, j)] + ha[2] * abs[(2, j)];
        let tj = t[0] * r[(0, j)] + t[1] * r[(1, j)] + t[2] * r[(2, j)];
        if tj.abs() - (ra_j + hb[j]) > margin {
            return true;
        }
    }
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            // Axis a_i x b_j; its length is sin of the angle between them, at most 1.
            let length = (1.0 - r[(i, j)] * r[(i, j)]).max(0.0).sqrt();
            if length < 1e-6 {
                continue;
            }
            let ra = ha[i1] * abs[(i2, j)] + ha[i2] * abs[(i1, j)];
            let rb = hb[j1] * abs[(i, j2)] + hb[j2] * abs[(i, j1)];
            let tl = (t[i2] * r[(i1, j)] - t[i1] * r[(i2, j)]).abs();
            if tl - (ra + rb) > margin * length {
                return true;
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn boxes_it_calls_apart_are_apart() {
        let mut seed = 7u64;
        let mut uniform = |lo: f64, hi: f64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        };
        let (mut apart_count, mut total) = (0, 0);
        for _ in 0..2000 {
            let a = LocalBox {
                centre: Point3::new(uniform(-0.1, 0.1), 0.0, 0.0),
                half: Vector3::new(uniform(0.01, 0.3), uniform(0.01, 0.3), uniform(0.01, 0.3)),
            };
            let b = LocalBox {
                centre: Point3::origin(),
                half: Vector3::new(uniform(0.01, 0.3), uniform(0.01, 0.3), uniform(0.01, 0.3)),
            };
            let pose = |u: &mut dyn FnMut(f64, f64) -> f64| {
                Isometry3::from_parts(
                    Translation3::new(u(-0.8, 0.8), u(-0.8, 0.8), u(-0.8, 0.8)),
                    UnitQuaternion::from_scaled_axis(Vector3::new(
                        u(-3.0, 3.0),
                        u(-3.0, 3.0),
                        u(-3.0, 3.0),
                    )),
                )
            };
            let (pa, pb) = (pose(&mut uniform), pose(&mut uniform));
            let margin = uniform(0.0, 0.2);
            total += 1;
            if apart(&a, &pa, &b, &pb, margin) {
                apart_count += 1;
                // parry's distance between the two cuboids must exceed the margin.
                use parry3d_f64::query;
                use parry3d_f64::shape::Cuboid;
                let to = |p: &Isometry3<f64>, c: &Point3<f64>| {
                    parry3d_f64::math::Pose::from(*p * Isometry3::translation(c.x, c.y, c.z))
                };
                let ca = Cuboid::new(parry3d_f64::math::Vector::new(a.half.x, a.half.y, a.half.z));
                let cb = Cuboid::new(parry3d_f64::math::Vector::new(b.half.x, b.half.y, b.half.z));
                let d = query::distance(&to(&pa, &a.centre), &ca, &to(&pb, &b.centre), &cb)
                    .unwrap()
                    .distance;
                assert!(
                    d > margin - 1e-9,
                    "called apart at {d} with margin {margin}"
                );
            }
        }
        assert!(apart_count > total / 10, "{apart_count} of {total}");
    }
}
