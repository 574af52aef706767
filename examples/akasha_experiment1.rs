//! The paper's experiment 1 written against the library: the control loop a real robot would
//! run, with the exact plant standing in for the robot.
//!
//! `cargo run --release --example akasha_experiment1`

use std::f64::consts::PI;
use std::sync::Arc;

use nullspace::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot = Arc::new(Robot::from_manifest("robots/akasha/robot.toml")?);
    let period = 0.1;

    // Task: the tool position, W = 0.9 I; secondary objective: the paper's posture.
    let task = Task::new(TaskKind::Position, &[0.9])?;
    let mut controller = TrackingController::new(
        robot.clone(),
        task,
        period,
        Box::new(PseudoInverse::default()),
    )?;
    let posture = Posture::new(
        robot.as_ref(),
        &[("q1", 0.0, 1.0), ("q2", 1.22, 1.0), ("q3", -1.05, 1.0)],
    )?;
    controller.add_objective(1.0, Box::new(posture))?;

    let path =
        ExpressionTrajectory::position(["0.5 + 0.2*t", "0.3*sin(0.4*t)", "0.5 + 0.1*sin(0.4*t)"])?;
    let mut q = vec![
        0.0,
        0.0,
        0.0,
        -29.0 * PI / 36.0,
        2.0 * PI / 3.0,
        4.0 * PI / 9.0,
    ];
    let mut next = vec![0.0; q.len()];

    for k in 0..=300 {
        let t = k as f64 * period;
        // One control step: q(k), h_d(k), h_d(k+1) -> v(k). It allocates nothing.
        let output = controller.step(&q, None, &path.sample(t)?, &path.sample(t + period)?)?;
        let v = output.command;
        if k % 50 == 0 {
            let error = output.error.iter().map(|e| e * e).sum::<f64>().sqrt();
            println!(
                "t = {t:4.1} s   |e| = {error:.5} m   u = {:+.3} m/s   w = {:+.3} rad/s",
                v[0], v[1]
            );
        }
        // On a robot: send v to the drives. Here: move exactly as a unicycle would for T0.
        robot.integrate(&q, v.as_slice(), period, &mut next)?;
        std::mem::swap(&mut q, &mut next);
    }
    Ok(())
}
