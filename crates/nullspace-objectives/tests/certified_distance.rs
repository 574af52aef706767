//! Every distance the collision model reports is a lower bound of the true one (never more room
//! than there is), and a tight one: over random poses of every pair of shape kinds we build
//! (mesh hulls, boxes, spheres and cylinders on the robot; spheres, boxes, cylinders and mesh
//! hulls as obstacles), against the exact distance from a second-order cone program (Clarabel
//! at 1e-11).

use std::path::Path;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use nullspace_kinematics::{
    BaseKind, Configuration, KinematicModel, MeshOptions, MeshPoints, Robot, UrdfDocument,
};
use nullspace_objectives::{CollisionData, CollisionModel, Obstacle, ObstacleShape};

/// A convex shape in world coordinates, as the cone program sees it.
#[derive(Clone)]
enum Convex {
    Sphere {
        centre: Vector3<f64>,
        radius: f64,
    },
    /// A box, a cylinder: `pose` maps the local frame to the world.
    Box {
        pose: Isometry3<f64>,
        half: Vector3<f64>,
    },
    Cylinder {
        pose: Isometry3<f64>,
        radius: f64,
        half_height: f64,
    },
    Hull {
        points: Vec<Vector3<f64>>,
    },
}

/// The rows of `A z + s = b` that keep the point `z[at..at + 3]` in `shape`, with extra
/// variables from `extra` on: (rows, b, cones).
struct Program {
    rows: Vec<Vec<f64>>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
    variables: usize,
}

impl Program {
    fn row(&mut self, entries: &[(usize, f64)], b: f64) {
        let mut row = vec![0.0; self.variables];
        for &(i, v) in entries {
            row[i] += v;
        }
        self.rows.push(row);
        self.b.push(b);
    }

    /// `local = R^T (x - t)`: entries of local coordinate `k` in terms of `x` (and its constant).
    fn local(pose: &Isometry3<f64>, at: usize, k: usize) -> (Vec<(usize, f64)>, f64) {
        let r = pose.rotation.to_rotation_matrix();
        let axis = r.matrix().column(k);
        let entries = (0..3).map(|i| (at + i, axis[i])).collect();
        (entries, axis.dot(&pose.translation.vector))
    }

    fn contain(&mut self, shape: &Convex, at: usize, extra: usize) {
        match shape {
            Convex::Sphere { centre, radius } => {
                // (r, c - x) in the second-order cone: s = b - A x.
                self.row(&[], *radius);
                for i in 0..3 {
                    self.row(&[(at + i, 1.0)], centre[i]);
                }
                self.cones.push(SupportedConeT::SecondOrderConeT(4));
            }
            Convex::Box { pose, half } => {
                for k in 0..3 {
                    let (entries, offset) = Self::local(pose, at, k);
                    // local_k <= h and -local_k <= h, as s = b - A x >= 0.
                    self.row(&entries, half[k] + offset);
                    let negated: Vec<_> = entries.iter().map(|&(i, v)| (i, -v)).collect();
                    self.row(&negated, half[k] - offset);
                }
                self.cones.push(SupportedConeT::NonnegativeConeT(6));
            }
            Convex::Cylinder {
                pose,
                radius,
                half_height,
            } => {
                let (entries, offset) = Self::local(pose, at, 2);
                self.row(&entries, half_height + offset);
                let negated: Vec<_> = entries.iter().map(|&(i, v)| (i, -v)).collect();
                self.row(&negated, half_height - offset);
                self.cones.push(SupportedConeT::NonnegativeConeT(2));
                self.row(&[], *radius);
                for k in 0..2 {
                    let (entries, offset) = Self::local(pose, at, k);
                    // s = -local_k = offset - entries . x.
                    self.row(&entries, offset);
                }
                self.cones.push(SupportedConeT::SecondOrderConeT(3));
            }
            Convex::Hull { points } => {
                // x = sum_j l_j p_j, l >= 0, sum l = 1: the extra variables are the l_j.
                for i in 0..3 {
                    let mut entries = vec![(at + i, 1.0)];
                    entries.extend(points.iter().enumerate().map(|(j, p)| (extra + j, -p[i])));
                    self.row(&entries, 0.0);
                }
                let ones: Vec<_> = (0..points.len()).map(|j| (extra + j, 1.0)).collect();
                self.row(&ones, 1.0);
                self.cones.push(SupportedConeT::ZeroConeT(4));
                for j in 0..points.len() {
                    self.row(&[(extra + j, -1.0)], 0.0);
                }
                self.cones
                    .push(SupportedConeT::NonnegativeConeT(points.len()));
            }
        }
    }
}

fn extra_variables(shape: &Convex) -> usize {
    match shape {
        Convex::Hull { points } => points.len(),
        _ => 0,
    }
}

/// The exact distance between two convex shapes (0 when they overlap): minimise `t` with
/// `|x_a - x_b| <= t`, `x_a` in `a`, `x_b` in `b`.
fn exact_distance(a: &Convex, b: &Convex) -> f64 {
    let (ea, eb) = (extra_variables(a), extra_variables(b));
    let n = 7 + ea + eb;
    let mut program = Program {
        rows: Vec::new(),
        b: Vec::new(),
        cones: Vec::new(),
        variables: n,
    };
    program.contain(a, 0, 7);
    program.contain(b, 3, 7 + ea);
    // (t, x_a - x_b) in the second-order cone.
    program.row(&[(6, -1.0)], 0.0);
    for i in 0..3 {
        program.row(&[(i, -1.0), (3 + i, 1.0)], 0.0);
    }
    program.cones.push(SupportedConeT::SecondOrderConeT(4));
    let p = CscMatrix::zeros((n, n));
    let mut q = vec![0.0; n];
    q[6] = 1.0;
    let a_matrix = CscMatrix::from(program.rows.iter());
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .max_iter(200)
        .build()
        .unwrap();
    let mut solver =
        DefaultSolver::new(&p, &q, &a_matrix, &program.b, &program.cones, settings).unwrap();
    solver.solve();
    assert!(
        matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ),
        "{:?}",
        solver.solution.status
    );
    let x = &solver.solution.x;
    (Vector3::new(x[0], x[1], x[2]) - Vector3::new(x[3], x[4], x[5])).norm()
}

struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn rotation(&mut self) -> UnitQuaternion<f64> {
        let axis = Vector3::new(
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
            self.uniform(-1.0, 1.0),
        );
        UnitQuaternion::from_scaled_axis(axis * 2.0)
    }

    fn points(&mut self, count: usize, half: f64) -> Vec<Vector3<f64>> {
        (0..count)
            .map(|_| {
                Vector3::new(
                    self.uniform(-half, half),
                    self.uniform(-half, half),
                    self.uniform(-half, half),
                )
            })
            .collect()
    }
}

fn binary_stl(points: &[Vector3<f64>]) -> Vec<u8> {
    // Triangles through the points (the hull is built from the points, not the faces).
    let mut out = vec![b' '; 80];
    let triangles: Vec<[Vector3<f64>; 3]> = points
        .chunks(3)
        .filter(|c| c.len() == 3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    out.extend((triangles.len() as u32).to_le_bytes());
    for t in &triangles {
        out.extend([0f32; 3].iter().flat_map(|x| x.to_le_bytes()));
        for v in t {
            out.extend(v.iter().flat_map(|x| (*x as f32).to_le_bytes()));
        }
        out.extend([0u8; 2]);
    }
    out
}

/// A one-link robot whose link carries `geometry` at `(0, 0, 0.5)`, and the same body as the
/// cone program sees it.
fn robot_with(dir: &Path, kind: &str, rng: &mut Lcg) -> (Robot, Convex) {
    let origin = Isometry3::translation(0.0, 0.0, 0.5);
    let (geometry, convex) = match kind {
        "box" => (
            r#"<box size="0.2 0.1 0.3"/>"#.to_string(),
            Convex::Box {
                pose: origin,
                half: Vector3::new(0.1, 0.05, 0.15),
            },
        ),
        "sphere" => (
            r#"<sphere radius="0.08"/>"#.to_string(),
            Convex::Sphere {
                centre: origin.translation.vector,
                radius: 0.08,
            },
        ),
        "cylinder" => (
            r#"<cylinder radius="0.05" length="0.3"/>"#.to_string(),
            Convex::Cylinder {
                pose: origin,
                radius: 0.05,
                half_height: 0.15,
            },
        ),
        _ => {
            // Points as f32 in the file: the cone program takes them as read back.
            let points: Vec<Vector3<f64>> = rng
                .points(30, 0.12)
                .into_iter()
                .map(|p| p.map(|x| f64::from(x as f32)))
                .collect();
            std::fs::write(dir.join("body.stl"), binary_stl(&points)).unwrap();
            let world = points
                .iter()
                .map(|p| p + origin.translation.vector)
                .collect();
            (
                r#"<mesh filename="body.stl"/>"#.to_string(),
                Convex::Hull { points: world },
            )
        }
    };
    let urdf = dir.join("robot.urdf");
    std::fs::write(
        &urdf,
        format!(
            r#"<robot name="r"><link name="base"/><link name="arm">
            <collision><origin xyz="0 0 0.5"/><geometry>{geometry}</geometry></collision></link>
            <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
            <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"#
        ),
    )
    .unwrap();
    let doc = UrdfDocument::read(&urdf).unwrap();
    let options = MeshOptions {
        strict: true,
        ..MeshOptions::default()
    };
    let robot =
        Robot::from_urdf_tips_with(&doc, "base", &["arm"], BaseKind::Fixed, &options).unwrap();
    (robot, convex)
}

/// A random obstacle of `kind` around the body, and the same shape as the cone program sees it.
fn obstacle(kind: &str, rng: &mut Lcg) -> (Obstacle, Convex) {
    let centre = Vector3::new(
        rng.uniform(-0.35, 0.35),
        rng.uniform(-0.35, 0.35),
        0.5 + rng.uniform(-0.35, 0.35),
    );
    let pose = Isometry3::from_parts(Translation3::from(centre), rng.rotation());
    let (shape, convex) = match kind {
        "sphere" => {
            let radius = rng.uniform(0.02, 0.15);
            (
                ObstacleShape::Sphere { radius },
                Convex::Sphere { centre, radius },
            )
        }
        "box" => {
            let half = Vector3::new(
                rng.uniform(0.02, 0.2),
                rng.uniform(0.02, 0.2),
                rng.uniform(0.02, 0.2),
            );
            (
                ObstacleShape::Box { size: 2.0 * half },
                Convex::Box { pose, half },
            )
        }
        "cylinder" => {
            let (radius, half_height) = (rng.uniform(0.02, 0.15), rng.uniform(0.02, 0.2));
            (
                ObstacleShape::Cylinder {
                    radius,
                    height: 2.0 * half_height,
                },
                Convex::Cylinder {
                    pose,
                    radius,
                    half_height,
                },
            )
        }
        _ => {
            let points = rng.points(24, 0.15);
            let mesh = MeshPoints::new(
                points.iter().map(|p| Point3::from(*p)).collect(),
                "obstacle.stl",
            );
            let world = points
                .iter()
                .map(|p| pose * Point3::from(*p))
                .map(|p| p.coords)
                .collect();
            (ObstacleShape::Mesh(mesh), Convex::Hull { points: world })
        }
    };
    (
        Obstacle {
            name: kind.into(),
            shape,
            pose,
        },
        convex,
    )
}

#[test]
fn every_distance_is_a_tight_lower_bound() {
    let mut rng = Lcg(0xd15_7a9ce);
    let (mut separated, mut overlapping, mut worst_gap) = (0, 0, 0.0_f64);
    for body in ["box", "sphere", "cylinder", "mesh"] {
        let dir = tempfile::tempdir().unwrap();
        let (robot, body_shape) = robot_with(dir.path(), body, &mut rng);
        for kind in ["sphere", "box", "cylinder", "mesh"] {
            for _ in 0..25 {
                let (obstacle, obstacle_shape) = obstacle(kind, &mut rng);
                let collision = CollisionModel::new(&robot, vec![obstacle]).unwrap();
                let mut data = CollisionData::new(&collision, 10.0);
                let mut kinematics = robot.new_data();
                let q = [0.0];
                let config = Configuration::compute(&robot, &q, &mut kinematics).unwrap();
                data.update(&collision, &config);
                let reported = data.proximities()[0].distance;
                let exact = exact_distance(&body_shape, &obstacle_shape);
                if exact > 1e-6 {
                    separated += 1;
                    assert!(
                        reported <= exact + 1e-9,
                        "{body} / {kind}: reported {reported} above the exact {exact}"
                    );
                    worst_gap = worst_gap.max(exact - reported);
                } else {
                    overlapping += 1;
                    assert!(
                        reported <= 1e-9,
                        "{body} / {kind}: {reported} m apart, but they overlap"
                    );
                }
            }
        }
    }
    println!(
        "{separated} separated pairs, {overlapping} overlapping; largest gap below the exact distance {worst_gap:.2e} m"
    );
    assert!(separated >= 200, "{separated}");
    // Tight: a few micrometres of room given away at most (parry's iterative queries on
    // cylinders stop within about that; polyhedral pairs are tighter).
    assert!(worst_gap < 1e-5, "{worst_gap}");
}
