//! Figures and `report.html` for `run` and `compare`.

use std::path::{Path, PathBuf};

use nullspace_kinematics::{KinematicModel, Primitive};
use nullspace_report::{ArmLayout, ReportInput, RunView};

use crate::CliError;
use crate::commands::compare::table_cells;
use crate::commands::run::RunResult;

/// The figure files (`NAME.svg`, `NAME.png`) and `report.html` of one or more runs of a
/// scenario, under folder `prefix`; several runs are overlaid on the same axes.
pub fn files(
    title: &str,
    runs: &[(&str, &RunResult)],
    prefix: &Path,
) -> Result<Vec<(PathBuf, Vec<u8>)>, CliError> {
    let (_, first) = runs[0];
    let robot = first.robot.as_ref();
    let footprint_radius = robot.footprint().and_then(|shape| match shape.primitive {
        Primitive::Cylinder { radius, .. } => Some(radius),
        _ => None,
    });
    let summaries: Vec<(String, &crate::commands::run::Summary)> = runs
        .iter()
        .map(|(label, r)| (label.to_string(), &r.summary))
        .collect();
    let input = ReportInput {
        title: title.to_string(),
        model: robot as &dyn KinematicModel,
        arm: ArmLayout::of(robot),
        footprint_radius,
        obstacles: &first.obstacles,
        runs: runs
            .iter()
            .map(|(label, r)| RunView { label, log: &r.log })
            .collect(),
        table: table_cells(&summaries),
        scenario: first.scenario_text.clone(),
        self_safety_distance: first.self_safety_distance,
        safety_distance: first.safety_distance,
    };
    let figures = nullspace_report::render(&input)?;
    let mut files = Vec::with_capacity(2 * figures.len() + 1);
    files.push((
        prefix.join("report.html"),
        nullspace_report::html(&input, &figures).into_bytes(),
    ));
    for figure in figures {
        files.push((
            prefix.join(format!("{}.svg", figure.name)),
            figure.svg.into_bytes(),
        ));
        files.push((prefix.join(format!("{}.png", figure.name)), figure.png));
    }
    Ok(files)
}
