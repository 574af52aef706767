//! Forward kinematics plus the 6 x nv Jacobian: AKASHA closed form, AKASHA from URDF, and a
//! 7-joint arm from URDF on an omnidirectional base.

use criterion::{Criterion, criterion_group, criterion_main};
use nullspace_kinematics::{AkashaModel, BaseKind, KinematicModel, Robot, UrdfDocument};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn bench_model(c: &mut Criterion, name: &str, model: &dyn KinematicModel) {
    let mut data = model.new_data();
    let q: Vec<f64> = (0..model.nq()).map(|i| 0.1 * i as f64 - 0.2).collect();
    c.bench_function(name, |b| {
        b.iter(|| model.compute(std::hint::black_box(&q), &mut data).unwrap())
    });
}

fn bench(c: &mut Criterion) {
    bench_model(c, "fk_jacobian/akasha_analytic", &AkashaModel::default());
    let akasha = Robot::from_manifest(format!("{ROOT}/robots/akasha/robot.toml")).unwrap();
    bench_model(c, "fk_jacobian/akasha_urdf", &akasha);
    let doc = UrdfDocument::read(format!("{ROOT}/tests/data/urdf/kuka_iiwa.urdf")).unwrap();
    let iiwa =
        Robot::from_urdf(&doc, "lbr_iiwa_link_0", "lbr_iiwa_link_7", BaseKind::Fixed).unwrap();
    bench_model(c, "fk_jacobian/iiwa7_urdf_fixed", &iiwa);
    let omni = Robot::from_urdf(
        &doc,
        "lbr_iiwa_link_0",
        "lbr_iiwa_link_7",
        BaseKind::Omnidirectional,
    )
    .unwrap();
    bench_model(c, "fk_jacobian/iiwa7_urdf_omni", &omni);
}

criterion_group!(benches, bench);
criterion_main!(benches);
