//! Loading expressions must fit on an ordinary thread stack in a debug build: the fuzz test of
//! the loaders aborted with a stack overflow while building one scenario's trajectory on a
//! 2 MiB test thread, because every expression carried exmex's inline node storage by value.

use nullspace_sim::{ExpressionTrajectory, TimeExpression, Trajectory};

#[test]
fn expressions_are_small_values() {
    let inline = std::mem::size_of::<exmex::FlatEx<f64>>();
    let size = std::mem::size_of::<TimeExpression>();
    assert!(
        size <= 256,
        "TimeExpression is {size} bytes (an exmex FlatEx is {inline}); keep the FlatEx boxed"
    );
}

#[test]
fn a_pose_trajectory_builds_on_a_small_stack() {
    let built = std::thread::Builder::new()
        .stack_size(512 << 10)
        .spawn(|| {
            let pose = ExpressionTrajectory::pose(
                ["0.5 + 0.2*t", "0.3*sin(0.4*t)", "0.5"],
                ["0", "0.1*t", "-pi/2"],
            )
            .unwrap();
            pose.sample(1.0).unwrap().translation.x
        })
        .unwrap()
        .join()
        .unwrap();
    assert!((built - 0.7).abs() < 1e-12);
}
