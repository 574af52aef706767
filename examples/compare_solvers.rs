//! Both solvers on one robot and task, from code: the closed form breaks AKASHA's limits on
//! experiment 1, the QP keeps them and tracks as well.
//!
//! `cargo run --release --example compare_solvers`

use std::f64::consts::PI;
use std::sync::Arc;

use nullspace::prelude::*;

fn run(
    robot: &Arc<Robot>,
    solver: Box<dyn RedundancySolver>,
) -> Result<Metrics, Box<dyn std::error::Error>> {
    let task = Task::new(TaskKind::Position, &[0.9])?;
    let mut controller = TrackingController::new(robot.clone(), task, 0.1, solver)?;
    let posture = Posture::new(
        robot.as_ref(),
        &[("q1", 0.0, 1.0), ("q2", 1.22, 1.0), ("q3", -1.05, 1.0)],
    )?;
    controller.add_objective(1.0, Box::new(posture))?;
    let path =
        ExpressionTrajectory::position(["0.5 + 0.2*t", "0.3*sin(0.4*t)", "0.5 + 0.1*sin(0.4*t)"])?;
    let q0 = [
        0.0,
        0.0,
        0.0,
        -29.0 * PI / 36.0,
        2.0 * PI / 3.0,
        4.0 * PI / 9.0,
    ];
    let log = Simulation::new(
        controller,
        Box::new(path),
        PlantKind::Exact,
        Actuator::default(),
        &q0,
        30.0,
    )?
    .run(|_, _| {})?;
    Ok(Metrics::from_log(&log, robot.limits(), 0.9))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot = Arc::new(Robot::from_manifest("robots/akasha/robot.toml")?);
    println!(
        "{:<16} {:>12} {:>10} {:>10} {:>12}",
        "solver", "rms error", "pos viol", "vel viol", "closed form"
    );
    for (name, solver) in [
        (
            "pseudo-inverse",
            Box::new(PseudoInverse::default()) as Box<dyn RedundancySolver>,
        ),
        ("qp", Box::new(ClarabelQp::default())),
    ] {
        let m = run(&robot, solver)?;
        println!(
            "{:<16} {:>10.4} m {:>10} {:>10} {:>11.0}%",
            name,
            m.tracking_error.rms,
            m.limits.position_violations,
            m.limits.velocity_violations,
            100.0 * m.closed_form_share
        );
    }
    Ok(())
}
