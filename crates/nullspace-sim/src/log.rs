//! Per-step logs of a simulation and their CSV form (docs/design.md section 6).

use std::io::{self, Write};

use nalgebra::{DVector, Isometry3, Vector6};
use nullspace_kinematics::{DifferentialDrive, KinematicModel};

use crate::Faults;
use nullspace_control::TaskKind;
use nullspace_solvers::SolveReport;

/// The optional columns of a log, present when an actuator model or faults make them differ
/// from the standard ones.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ExtraColumns {
    /// `applied.<input>`: the velocity that moved the robot (actuator model, drops, slip).
    pub applied: bool,
    /// `dropped`: 1 when the step's command never reached the drives.
    pub dropped: bool,
    /// `qm.<name>`, `hm.x hm.y hm.z`: what the controller measured (noise, delay).
    pub measured: bool,
    /// `t_plant`: the plant's own clock, which drifts from `k T0` under period jitter.
    pub plant_time: bool,
}

/// One task of a stack, as its log columns name it.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskColumns {
    /// Its name (columns `e.<name>.<axis>`).
    pub name: String,
    /// Its kind (`position`, `relative_pose`, ...).
    pub kind: String,
    /// Its priority level (1 highest).
    pub priority: usize,
    /// Its axes, one per row (`x y z`, `rx ry rz`, `psi`, coordinate names).
    pub axes: Vec<String>,
}

/// Everything recorded at each step of a run, in flat preallocated columns.
#[derive(Debug, Clone)]
pub struct SimulationLog {
    /// Coordinate names (columns `q.<name>`).
    pub coordinate_names: Vec<String>,
    /// Input names (columns `v.<name>`).
    pub input_names: Vec<String>,
    /// Task kind (pose tasks add orientation error columns).
    pub task: TaskKind,
    /// Control period.
    pub period: f64,
    /// Time of each row.
    pub time: Vec<f64>,
    /// Coordinates, row-major (`rows x nq`).
    pub q: Vec<f64>,
    /// Commands, row-major (`rows x nv`).
    pub v: Vec<f64>,
    /// Tool position `h(k)` of the motion (without measurement faults, also what the
    /// controller saw).
    pub h: Vec<[f64; 3]>,
    /// Desired position `h_d(k)`.
    pub hd: Vec<[f64; 3]>,
    /// Task error of the motion: position, then orientation (rotation vector of `R_d R^T`).
    pub error: Vec<[f64; 6]>,
    /// Manipulability of the task rows.
    pub manipulability: Vec<f64>,
    /// Smallest signed distance between robot bodies and obstacles (empty without obstacles).
    pub clearance: Vec<f64>,
    /// Smallest signed distance between two of the robot's own bodies (empty without
    /// self-collision pairs), and the pair at it (an index of `self_pairs`; `None` when no
    /// pair is within the monitor's reach).
    pub self_clearance: Vec<(f64, Option<u32>)>,
    /// The self-collision pairs, by the links of their two bodies.
    pub self_pairs: Vec<[String; 2]>,
    /// Wall time of the control step (kinematics, law, objectives, solver) in microseconds.
    pub solve_us: Vec<f64>,
    /// Whether the closed form answered.
    pub closed_form: Vec<bool>,
    /// The wheels of a differential-drive base: `wheel.left` and `wheel.right` (rad/s) come
    /// from `u` and `w` (the first two inputs).
    pub wheels: Option<DifferentialDrive>,
    /// The robot's acceleration limit per input (`+inf` for none), when it declares any.
    pub acceleration_limits: Option<Vec<f64>>,
    /// The robot's jerk limit per input (`+inf` for none), when it declares any.
    pub jerk_limits: Option<Vec<f64>>,
    /// Damping applied by the solver (0 away from singularities).
    pub damping: Vec<f64>,
    /// Inputs outside their step bounds in the solver's answer (the closed form reports them).
    pub solver_bound_violations: Vec<u32>,
    /// Rows of `G v <= h` (collision dampers) broken by the solver's answer.
    pub solver_row_violations: Vec<u32>,
    /// Norm of the task slack: how far the QP relaxed `J v = b` because the bounds forbid it.
    pub slack: Vec<f64>,
    /// Whether the solver failed and the command is the safe fallback.
    pub fallback: Vec<bool>,
    /// How many priority levels the solver left without a certified optimum
    /// ([`LevelStatus::Unsolved`](nullspace_solvers::LevelStatus::Unsolved)).
    pub unsolved_levels: Vec<u8>,
    /// Which optional columns below are kept (the others stay empty).
    pub extra: ExtraColumns,
    /// The faults injected, if any.
    pub faults: Option<Faults>,
    /// Velocity that moved the robot from row `k` to `k + 1`, row-major (`rows x nv`); the last
    /// row repeats the last period's.
    pub applied: Vec<f64>,
    /// Whether row `k`'s command was dropped (never on the last row, which is not sent).
    pub dropped: Vec<bool>,
    /// Coordinates the controller measured, row-major (`rows x nq`).
    pub measured_q: Vec<f64>,
    /// Tool position the controller measured.
    pub measured_h: Vec<[f64; 3]>,
    /// The plant's clock at row `k` (the sum of its integration steps), seconds.
    pub plant_time: Vec<f64>,
    /// The tasks of a stack (empty for the one tool task of the paper's controller, whose
    /// error is `error`).
    pub tasks: Vec<TaskColumns>,
    /// Every task's error, row-major (`rows x` the tasks' rows, tasks in the order given).
    pub task_errors: Vec<f64>,
    /// Whether each task was met, row-major (`rows x tasks`).
    pub task_met: Vec<bool>,
}

/// The facts of one step besides `q(k)` and `v(k)`, as [`SimulationLog::push`] records them.
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a> {
    /// Time of the step.
    pub t: f64,
    /// Tool pose `h(k)` as the controller saw it.
    pub actual: &'a Isometry3<f64>,
    /// Desired pose `h_d(k)`.
    pub desired: &'a Isometry3<f64>,
    /// The solver's report.
    pub report: &'a SolveReport,
    /// The task error `e(k)`, position then orientation (zero rows beyond the task's).
    pub error: &'a Vector6<f64>,
    /// Whether the command was the controller's fallback.
    pub fallback: bool,
    /// Manipulability of the task rows at `q(k)`.
    pub manipulability: f64,
    /// Clearance to obstacles at `q(k)`, when obstacles are monitored.
    pub clearance: Option<f64>,
    /// Smallest distance between the robot's own bodies at `q(k)` and the pair at it, when
    /// self-collision is monitored.
    pub self_clearance: Option<(f64, Option<u32>)>,
    /// Wall time of the whole control step in microseconds (kinematics, law, objectives,
    /// limits, solver: the `solve_us` column).
    pub step_us: f64,
}

impl SimulationLog {
    /// An empty log with room for `rows` rows.
    pub fn new(model: &dyn KinematicModel, task: TaskKind, period: f64, rows: usize) -> Self {
        SimulationLog {
            coordinate_names: model.coordinate_names().to_vec(),
            input_names: model.input_names().to_vec(),
            task,
            period,
            time: Vec::with_capacity(rows),
            q: Vec::with_capacity(rows * model.nq()),
            v: Vec::with_capacity(rows * model.nv()),
            h: Vec::with_capacity(rows),
            hd: Vec::with_capacity(rows),
            error: Vec::with_capacity(rows),
            manipulability: Vec::with_capacity(rows),
            clearance: Vec::new(),
            self_clearance: Vec::new(),
            self_pairs: Vec::new(),
            solve_us: Vec::with_capacity(rows),
            closed_form: Vec::with_capacity(rows),
            wheels: model.differential_drive().copied(),
            acceleration_limits: model.acceleration_limits().map(<[f64]>::to_vec),
            jerk_limits: model.jerk_limits().map(<[f64]>::to_vec),
            damping: Vec::with_capacity(rows),
            solver_bound_violations: Vec::with_capacity(rows),
            solver_row_violations: Vec::with_capacity(rows),
            slack: Vec::with_capacity(rows),
            fallback: Vec::with_capacity(rows),
            unsolved_levels: Vec::with_capacity(rows),
            extra: ExtraColumns::default(),
            faults: None,
            applied: Vec::new(),
            dropped: Vec::new(),
            measured_q: Vec::new(),
            measured_h: Vec::new(),
            plant_time: Vec::new(),
            tasks: Vec::new(),
            task_errors: Vec::new(),
            task_met: Vec::new(),
        }
    }

    /// About how many bytes the log of `rows` rows of a robot with `nq` coordinates and `nv`
    /// inputs, with stack tasks of `task_rows` rows in all, takes with its `trajectory.csv`
    /// text, counting every optional column: 24 bytes per value (8 logged, about 16 written).
    pub fn memory_estimate(nq: usize, nv: usize, task_rows: usize, rows: usize) -> u64 {
        let columns = 2 * (nq + nv) + task_rows + 32;
        (columns as u64)
            .saturating_mul(24)
            .saturating_mul(rows as u64)
    }

    /// Keeps the optional columns of `extra` (room for the rows reserved by [`new`](Self::new))
    /// and records the faults injected.
    pub fn with_extra(mut self, extra: ExtraColumns, faults: Option<Faults>) -> Self {
        let rows = self.time.capacity();
        let (nq, nv) = (self.coordinate_names.len(), self.input_names.len());
        if extra.applied {
            self.applied.reserve(rows * nv);
        }
        if extra.dropped {
            self.dropped.reserve(rows);
        }
        if extra.measured {
            self.measured_q.reserve(rows * nq);
            self.measured_h.reserve(rows);
        }
        if extra.plant_time {
            self.plant_time.reserve(rows);
        }
        self.extra = extra;
        self.faults = faults;
        self
    }

    /// Appends the measurement side of the current row (kept columns only): what the
    /// controller measured and the plant's clock.
    pub fn push_measured(&mut self, q: &[f64], h: &Isometry3<f64>, plant_time: f64) {
        if self.extra.measured {
            self.measured_q.extend_from_slice(q);
            self.measured_h.push(h.translation.vector.into());
        }
        if self.extra.plant_time {
            self.plant_time.push(plant_time);
        }
    }

    /// Appends the command side of the current row (kept columns only): the velocity that
    /// moved the robot and whether the command was dropped.
    pub fn push_applied(&mut self, applied: &[f64], dropped: bool) {
        if self.extra.applied {
            self.applied.extend_from_slice(applied);
        }
        if self.extra.dropped {
            self.dropped.push(dropped);
        }
    }

    /// Appends one row: coordinates `q(k)`, command `v(k)` and the step's other facts.
    pub fn push(&mut self, q: &[f64], v: &DVector<f64>, record: &StepRecord<'_>) {
        let report = record.report;
        self.time.push(record.t);
        self.q.extend_from_slice(q);
        self.v.extend_from_slice(v.as_slice());
        self.h.push(record.actual.translation.vector.into());
        self.hd.push(record.desired.translation.vector.into());
        self.error.push((*record.error).into());
        self.manipulability.push(record.manipulability);
        if let Some(clearance) = record.clearance {
            self.clearance.push(clearance);
        }
        if let Some(clearance) = record.self_clearance {
            self.self_clearance.push(clearance);
        }
        self.solve_us.push(record.step_us);
        self.closed_form.push(report.closed_form);
        self.damping.push(report.damping);
        self.solver_bound_violations
            .push(report.bound_violations as u32);
        self.solver_row_violations
            .push(report.row_violations as u32);
        self.slack.push(report.slack_norm);
        self.fallback.push(record.fallback);
        let unsolved = report
            .levels
            .iter()
            .filter(|l| l.status == nullspace_solvers::LevelStatus::Unsolved)
            .count();
        self.unsolved_levels.push(unsolved as u8);
    }

    /// Logs the tasks of a stack: columns `e.<task>.<axis>` and their met flags.
    pub fn with_tasks(mut self, tasks: Vec<TaskColumns>) -> Self {
        let rows = self.time.capacity();
        let width: usize = tasks.iter().map(|t| t.axes.len()).sum();
        self.task_errors.reserve(rows * width);
        self.task_met.reserve(rows * tasks.len());
        self.tasks = tasks;
        self
    }

    /// Appends one row of the stack's task errors (tasks in the order given) and met flags.
    pub fn push_tasks(
        &mut self,
        errors: impl IntoIterator<Item = f64>,
        met: impl IntoIterator<Item = bool>,
    ) {
        self.task_errors.extend(errors);
        self.task_met.extend(met);
    }

    /// Task `i`'s error at row `k`.
    pub fn task_error(&self, k: usize, i: usize) -> &[f64] {
        let width: usize = self.tasks.iter().map(|t| t.axes.len()).sum();
        let start: usize = self.tasks[..i].iter().map(|t| t.axes.len()).sum();
        let row = &self.task_errors[k * width..(k + 1) * width];
        &row[start..start + self.tasks[i].axes.len()]
    }

    /// Whether task `i` was met at row `k`.
    pub fn task_met(&self, k: usize, i: usize) -> bool {
        self.task_met[k * self.tasks.len() + i]
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.time.len()
    }

    /// Coordinates at row `k`.
    pub fn q_row(&self, k: usize) -> &[f64] {
        let n = self.coordinate_names.len();
        &self.q[k * n..(k + 1) * n]
    }

    /// Command at row `k`.
    pub fn v_row(&self, k: usize) -> &[f64] {
        let n = self.input_names.len();
        &self.v[k * n..(k + 1) * n]
    }

    /// Velocity that moved the robot at row `k` (the command when that column is not kept).
    pub fn applied_row(&self, k: usize) -> &[f64] {
        if !self.extra.applied {
            return self.v_row(k);
        }
        let n = self.input_names.len();
        &self.applied[k * n..(k + 1) * n]
    }

    /// Coordinates the controller measured at row `k` (the true ones when that column is not
    /// kept).
    pub fn measured_q_row(&self, k: usize) -> &[f64] {
        if !self.extra.measured {
            return self.q_row(k);
        }
        let n = self.coordinate_names.len();
        &self.measured_q[k * n..(k + 1) * n]
    }

    /// Norm of the position error at row `k`.
    pub fn position_error(&self, k: usize) -> f64 {
        crate::euclidean_norm(self.error[k][..3].iter().copied())
    }

    /// Wheel speeds `(left, right)` (rad/s) of the command at row `k`.
    pub fn wheel_speeds(&self, drive: &DifferentialDrive, k: usize) -> (f64, f64) {
        let v = self.v_row(k);
        drive.wheel_speeds(v[0], v[1])
    }

    /// Norm of the orientation error (radians) at row `k`.
    pub fn orientation_error(&self, k: usize) -> f64 {
        crate::euclidean_norm(self.error[k][3..].iter().copied())
    }

    /// Writes `trajectory.csv`: `t`, `q.*`, `v.*`, `h.*`, `hd.*`, `e.*` (and `e.rx e.ry e.rz`
    /// for pose tasks), `manipulability`, `clearance` (with obstacles), `solve_us`, `slack`,
    /// `closed_form` and `fallback` (0/1), then the kept [`ExtraColumns`] (`applied.*`,
    /// `dropped`, `qm.*`, `hm.*`, `t_plant`) and a stack's `e.<task>.<axis>` at the end, so
    /// that the standard columns keep their places, and last `wheel.left wheel.right` (rad/s)
    /// for a base with wheels, then `self_clearance` with self-collision pairs; values in Rust's shortest round-trip form (with an exponent outside
    /// 1e-7..1e16, so that an extreme value is a short field, not hundreds of digits).
    ///
    /// Fields are quoted as CSV quotes them where a name needs it (a joint named `a,b`).
    pub fn write_csv(&self, out: impl Write) -> io::Result<()> {
        // Flexible: writing to memory then fails on nothing (every row has the header's width
        // by construction, which the tests read back).
        let mut out = csv::WriterBuilder::new()
            .flexible(true)
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(out);
        let mut header = vec!["t".to_string()];
        header.extend(self.coordinate_names.iter().map(|n| format!("q.{n}")));
        header.extend(self.input_names.iter().map(|n| format!("v.{n}")));
        for prefix in ["h", "hd", "e"] {
            header.extend(["x", "y", "z"].iter().map(|a| format!("{prefix}.{a}")));
        }
        let pose = self.task == TaskKind::Pose;
        if pose {
            header.extend(["e.rx", "e.ry", "e.rz"].iter().map(|s| s.to_string()));
        }
        let obstacles = !self.clearance.is_empty();
        header.push("manipulability".into());
        if obstacles {
            header.push("clearance".into());
        }
        for column in ["solve_us", "slack", "closed_form", "fallback"] {
            header.push(column.into());
        }
        let extra = self.extra;
        if extra.applied {
            header.extend(self.input_names.iter().map(|n| format!("applied.{n}")));
        }
        if extra.dropped {
            header.push("dropped".into());
        }
        if extra.measured {
            header.extend(self.coordinate_names.iter().map(|n| format!("qm.{n}")));
            header.extend(["hm.x", "hm.y", "hm.z"].iter().map(|s| s.to_string()));
        }
        if extra.plant_time {
            header.push("t_plant".into());
        }
        for task in &self.tasks {
            header.extend(task.axes.iter().map(|a| format!("e.{}.{a}", task.name)));
        }
        if self.wheels.is_some() {
            header.extend(["wheel.left", "wheel.right"].map(String::from));
        }
        let self_collision = !self.self_clearance.is_empty();
        if self_collision {
            header.push("self_clearance".into());
        }
        let width: usize = self.tasks.iter().map(|t| t.axes.len()).sum();
        out.write_record(&header)?;
        let mut line = String::new();
        let mut ends = Vec::with_capacity(header.len());
        for k in 0..self.rows() {
            line.clear();
            ends.clear();
            let mut put = |x: f64| {
                let _ = write_number(&mut line, x);
                ends.push(line.len());
            };
            put(self.time[k]);
            self.q_row(k).iter().for_each(|&x| put(x));
            self.v_row(k).iter().for_each(|&x| put(x));
            self.h[k]
                .iter()
                .chain(&self.hd[k])
                .chain(&self.error[k][..3])
                .for_each(|&x| put(x));
            if pose {
                self.error[k][3..].iter().for_each(|&x| put(x));
            }
            put(self.manipulability[k]);
            if obstacles {
                put(self.clearance[k]);
            }
            put(self.solve_us[k]);
            put(self.slack[k]);
            put(f64::from(u8::from(self.closed_form[k])));
            put(f64::from(u8::from(self.fallback[k])));
            if extra.applied {
                self.applied_row(k).iter().for_each(|&x| put(x));
            }
            if extra.dropped {
                put(f64::from(u8::from(self.dropped[k])));
            }
            if extra.measured {
                self.measured_q_row(k).iter().for_each(|&x| put(x));
                self.measured_h[k].iter().for_each(|&x| put(x));
            }
            if extra.plant_time {
                put(self.plant_time[k]);
            }
            if width > 0 {
                self.task_errors[k * width..(k + 1) * width]
                    .iter()
                    .for_each(|&x| put(x));
            }
            if let Some(drive) = &self.wheels {
                let (left, right) = self.wheel_speeds(drive, k);
                put(left);
                put(right);
            }
            if self_collision {
                put(self.self_clearance[k].0);
            }
            // Numbers need no quoting: one buffer per row, cut into its fields.
            let mut start = 0;
            for &end in &ends {
                out.write_field(&line[start..end])?;
                start = end;
            }
            out.write_record(None::<&[u8]>)?;
        }
        out.flush()
    }
}

/// Writes `x` as [`nullspace_fmt::Number`] does: shortest round-trip form, with an exponent
/// only for extreme values.
fn write_number(out: &mut String, x: f64) -> std::fmt::Result {
    use std::fmt::Write as _;
    write!(out, "{}", nullspace_fmt::Number(x))
}

#[cfg(test)]
mod tests {
    use super::write_number;

    #[test]
    fn numbers_read_back_exactly_and_stay_short() {
        for x in [
            0.0,
            -0.0,
            1.0,
            0.1,
            2.5e-7,
            1e-300,
            -1e160,
            1.2246467991473532e-16,
            12345.678,
            9.99e15,
            1e16,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            let mut text = String::new();
            write_number(&mut text, x).unwrap();
            assert_eq!(text.parse::<f64>().unwrap(), x, "{text}");
            assert!(text.len() <= 24, "{text}");
        }
        let mut text = String::new();
        write_number(&mut text, 0.5).unwrap();
        assert_eq!(text, "0.5");
    }
}
