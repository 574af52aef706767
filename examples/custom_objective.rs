//! A downstream application adds its own secondary objective and its own solver wrapper by
//! implementing the public traits, without touching the library.
//!
//! `cargo run --release --example custom_objective`

use std::sync::Arc;

use nalgebra::DVector;
use nullspace::objectives::{BuildContext, ObjectiveConfig, ObjectiveError};
use nullspace::prelude::*;
use nullspace::solvers::SolverError;

/// Keep the platform facing the tool: turn the base towards the bearing of the tool point.
struct FaceTheTool {
    gain: f64,
}

impl Objective for FaceTheTool {
    fn name(&self) -> &str {
        "face-the-tool"
    }

    fn preferred_velocity(
        &mut self,
        ctx: &StepContext<'_>,
        out: &mut DVector<f64>,
    ) -> Result<(), ObjectiveError> {
        let tool = ctx.data().tool().translation.vector;
        let base = ctx.data().base().translation.vector;
        let bearing = (tool.y - base.y).atan2(tool.x - base.x) - ctx.q()[2];
        let bearing = bearing.sin().atan2(bearing.cos()); // wrap to (-pi, pi]
        out[1] = self.gain * bearing; // the unicycle's turn input w
        Ok(())
    }
}

/// Its config, as a scenario's `[[objectives]]` entry would read once the kind is registered
/// (CONTRIBUTING.md: one file, one registry line): it deserializes itself and builds the
/// objective.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct FaceTheToolConfig {
    weight: f64,
    gain: f64,
}

impl ObjectiveConfig for FaceTheToolConfig {
    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Objective>, ObjectiveError> {
        if ctx.robot.base_kind() != BaseKind::Unicycle {
            return Err(ObjectiveError::Config {
                field: "kind".into(),
                message: "face-the-tool turns a unicycle base".into(),
            });
        }
        let gain = nullspace::objectives::finite(self.gain, "gain")?;
        Ok(Box::new(FaceTheTool { gain }))
    }
}

/// Wraps any solver and clips its answer into the step bounds, counting how often it had to.
struct Clipped<S> {
    inner: S,
    clipped_steps: usize,
}

impl<S: RedundancySolver> RedundancySolver for Clipped<S> {
    fn name(&self) -> &'static str {
        "clipped"
    }

    fn solve(
        &mut self,
        problem: &VelocityProblem,
        v: &mut DVector<f64>,
    ) -> Result<SolveReport, SolverError> {
        let mut report = self.inner.solve(problem, v)?;
        if report.bound_violations > 0 {
            self.clipped_steps += 1;
            for i in 0..v.len() {
                v[i] = v[i].clamp(problem.lower[i], problem.upper[i]);
            }
            report.bound_violations = 0;
            report.worst_bound_violation = 0.0;
        }
        Ok(report)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot = Arc::new(Robot::from_manifest("robots/akasha/robot.toml")?);
    let task = Task::new(TaskKind::Position, &[0.9])?;
    let solver = Clipped {
        inner: PseudoInverse::default(),
        clipped_steps: 0,
    };
    let mut controller = TrackingController::new(robot.clone(), task, 0.1, Box::new(solver))?;
    // From data, as a scenario entry would give it.
    let config: FaceTheToolConfig = toml::from_str("weight = 0.5\ngain = 1.0")?;
    let build = BuildContext {
        robot: robot.as_ref(),
        collision: None,
        constant: &|text: &str| text.parse::<f64>().map_err(|e| e.to_string()),
    };
    controller.add_objective(config.weight(), config.build(&build)?)?;
    controller.add_objective(
        1.0,
        Box::new(Posture::new(
            robot.as_ref(),
            &[("q2", 1.0, 1.0), ("q3", -1.2, 1.0)],
        )?),
    )?;

    let path = ExpressionTrajectory::position(["0.6 + 0.1*t", "0.4*sin(0.2*t)", "0.45"])?;
    let q0 = [0.0, 0.0, 0.0, 0.0, 1.0, -1.2];
    let log = Simulation::new(
        controller,
        Box::new(path),
        PlantKind::Exact,
        Actuator::default(),
        &q0,
        20.0,
    )?
    .run(|_, _| {})?;
    let metrics = Metrics::from_log(&log, robot.limits(), 0.9);
    let last = log.rows() - 1;
    println!(
        "final tracking error {:.5} m",
        metrics.tracking_error.r#final
    );
    println!(
        "final heading {:+.3} rad, tool bearing from the base {:+.3} rad",
        log.q_row(last)[2],
        {
            let q = log.q_row(last);
            (log.h[last][1] - q[1]).atan2(log.h[last][0] - q[0])
        }
    );
    println!(
        "velocity limit violations after clipping: {}",
        metrics.limits.velocity_violations
    );
    Ok(())
}
