//! What a robot was loaded without ([`Robot::warnings`]), printed to standard error once per
//! process, however many times a command loads the robot (compare, sweep, bench).

use std::collections::BTreeSet;
use std::sync::Mutex;

use nullspace_kinematics::Robot;

static PRINTED: Mutex<BTreeSet<String>> = Mutex::new(BTreeSet::new());

/// Prints each of `robot`'s load warnings not printed yet, as `warning: ...` on standard error.
pub fn print(robot: &Robot) {
    let mut printed = PRINTED
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    for warning in robot.warnings() {
        let text = warning.to_string();
        if printed.insert(text.clone()) {
            eprintln!("warning: {}", nullspace_fmt::cap_lines(&text));
        }
    }
}
