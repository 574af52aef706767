//! Injected faults: zero levels change nothing, seeds reproduce runs, each fault does what
//! docs/faults.md says, and bad settings are refused by name.

mod support;

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion};

use nullspace_kinematics::{AkashaModel, KinematicModel};
use nullspace_sim::{
    Actuator, FaultInjector, Faults, Plant, PlantKind, SimError, Simulation, SimulationLog,
};
use nullspace_solvers::{ClarabelQp, PseudoInverse};
use support::{EXPERIMENT1_Q0, experiment1};

fn pinv(plant: PlantKind, duration: f64) -> Simulation {
    experiment1(Box::new(PseudoInverse::default()), plant, duration)
}

fn run_with(mut simulation: Simulation, faults: Option<Faults>) -> SimulationLog {
    if let Some(faults) = faults {
        simulation.inject_faults(faults).unwrap();
    }
    simulation.run(|_, _| {}).unwrap()
}

/// Every logged series but the wall-clock `solve_us`, compared bit for bit.
fn assert_same_motion(a: &SimulationLog, b: &SimulationLog) {
    assert_eq!(a.rows(), b.rows());
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.q), bits(&b.q), "q");
    assert_eq!(bits(&a.v), bits(&b.v), "v");
    assert_eq!(bits(a.h.as_flattened()), bits(b.h.as_flattened()), "h");
    assert_eq!(
        bits(a.error.as_flattened()),
        bits(b.error.as_flattened()),
        "e"
    );
    assert_eq!(
        bits(&a.manipulability),
        bits(&b.manipulability),
        "manipulability"
    );
    assert_eq!(bits(&a.slack), bits(&b.slack), "slack");
    assert_eq!(a.closed_form, b.closed_form);
}

fn zero_level_faults(seed: u64) -> Faults {
    Faults {
        seed,
        q_noise: vec![0.0; 6],
        h_noise: [0.0; 3],
        delay: 0,
        drop_rate: 0.0,
        drop_pattern: Some("....".into()),
        period_jitter: 0.0,
        slip: Some([0.0, 0.0]),
    }
}

#[test]
fn zero_level_faults_equal_no_faults_bit_for_bit() {
    for plant in [PlantKind::Exact, PlantKind::Design] {
        let clean = run_with(pinv(plant, 6.0), None);
        let zero = run_with(pinv(plant, 6.0), Some(zero_level_faults(42)));
        assert_same_motion(&clean, &zero);
        assert_eq!(
            zero.extra,
            Default::default(),
            "no extra columns for zero levels"
        );
    }
    let clean = run_with(
        experiment1(Box::new(ClarabelQp::default()), PlantKind::Exact, 4.0),
        None,
    );
    let zero = run_with(
        experiment1(Box::new(ClarabelQp::default()), PlantKind::Exact, 4.0),
        Some(zero_level_faults(3)),
    );
    assert_same_motion(&clean, &zero);
}

fn every_fault(seed: u64) -> Faults {
    Faults {
        seed,
        q_noise: vec![0.002, 0.002, 0.001, 0.002, 0.002, 0.002],
        h_noise: [0.003; 3],
        delay: 1,
        drop_rate: 0.2,
        drop_pattern: None,
        period_jitter: 0.01,
        slip: Some([0.1, 0.05]),
    }
}

#[test]
fn the_same_seed_reproduces_a_run_and_another_seed_does_not() {
    let a = run_with(pinv(PlantKind::Exact, 5.0), Some(every_fault(7)));
    let b = run_with(pinv(PlantKind::Exact, 5.0), Some(every_fault(7)));
    let c = run_with(pinv(PlantKind::Exact, 5.0), Some(every_fault(8)));
    assert_same_motion(&a, &b);
    assert_eq!(a.measured_q, b.measured_q);
    assert_eq!(a.dropped, b.dropped);
    assert_eq!(a.plant_time, b.plant_time);
    assert_ne!(a.q, c.q);
    assert_ne!(a.dropped, c.dropped);
}

#[test]
fn a_dropped_cycle_holds_the_last_command_that_arrived() {
    // Every cycle dropped: the drives never get a command and the robot stays where it is.
    let faults = Faults {
        drop_pattern: Some("x".into()),
        ..Faults::default()
    };
    let log = run_with(pinv(PlantKind::Exact, 2.0), Some(faults));
    assert!(log.applied.iter().all(|&v| v == 0.0));
    for k in 0..log.rows() {
        assert_eq!(log.q_row(k), &EXPERIMENT1_Q0);
    }
    assert!(
        log.v_row(0).iter().any(|&v| v != 0.0),
        "the controller still commands"
    );

    // Every other cycle: odd rows apply the even row's command before them (to rounding: an
    // ideal actuator computes `drive + (v - drive)`).
    let faults = Faults {
        drop_pattern: Some(".x".into()),
        ..Faults::default()
    };
    let log = run_with(pinv(PlantKind::Exact, 2.0), Some(faults));
    for k in 0..log.rows() - 1 {
        let source = k - k % 2;
        for (a, v) in log.applied_row(k).iter().zip(log.v_row(source)) {
            assert!(
                (a - v).abs() <= 1e-15 * v.abs().max(1.0),
                "row {k}: {a} vs {v}"
            );
        }
        assert_eq!(log.dropped[k], k % 2 == 1);
    }
}

#[test]
fn a_drop_rate_drops_about_that_share() {
    let faults = Faults {
        drop_rate: 0.3,
        seed: 11,
        ..Faults::default()
    };
    let log = run_with(pinv(PlantKind::Exact, 200.0), Some(faults));
    let share = log.dropped.iter().filter(|&&d| d).count() as f64 / (log.rows() - 1) as f64;
    assert!((share - 0.3).abs() < 0.03, "dropped share {share}");
}

#[test]
fn delay_shows_the_controller_the_state_of_d_steps_ago() {
    let faults = Faults {
        delay: 3,
        ..Faults::default()
    };
    let log = run_with(pinv(PlantKind::Exact, 4.0), Some(faults));
    for k in 0..log.rows() {
        assert_eq!(
            log.measured_q_row(k),
            log.q_row(k.saturating_sub(3)),
            "row {k}"
        );
    }
    // The design plant's own output is delayed too.
    let faults = Faults {
        delay: 2,
        ..Faults::default()
    };
    let log = run_with(pinv(PlantKind::Design, 3.0), Some(faults));
    for k in 0..log.rows() {
        assert_eq!(log.measured_h[k], log.h[k.saturating_sub(2)], "row {k}");
    }
}

#[test]
fn noise_has_the_documented_standard_deviation() {
    let model = AkashaModel::default();
    let sigma_q = [0.01, 0.02, 0.005, 0.0, 0.03, 0.001];
    let sigma_h = [0.002, 0.004, 0.008];
    let faults = Faults {
        seed: 5,
        q_noise: sigma_q.to_vec(),
        h_noise: sigma_h,
        ..Faults::default()
    };
    let draws = 20_000;
    let mut injector = FaultInjector::new(faults, &model, 0.1, draws).unwrap();
    let q = [0.3, -0.2, 0.1, 0.4, 1.0, -0.5];
    let h = Isometry3::from_parts(Translation3::new(0.5, 0.1, 0.6), UnitQuaternion::identity());
    let (mut sum, mut squares) = ([0.0; 9], [0.0; 9]);
    for _ in 0..draws {
        let measured_h = *injector.measure(&model, &q, Some(&h)).unwrap().unwrap();
        let errors = injector
            .measured_q()
            .iter()
            .zip(&q)
            .map(|(m, t)| m - t)
            .chain((0..3).map(|i| measured_h.translation.vector[i] - h.translation.vector[i]));
        for (i, e) in errors.enumerate() {
            sum[i] += e;
            squares[i] += e * e;
        }
    }
    let n = draws as f64;
    for (i, sigma) in sigma_q.iter().chain(&sigma_h).enumerate() {
        let mean = sum[i] / n;
        let std = (squares[i] / n - mean * mean).max(0.0).sqrt();
        // 20 000 draws: the sample std is within about 1 % (3 sigma 1.5 %) of the true one.
        assert!(
            (std - sigma).abs() <= 0.03 * sigma + 1e-15,
            "axis {i}: std {std} vs {sigma}"
        );
        assert!(
            mean.abs() <= 4.0 * sigma / n.sqrt() + 1e-15,
            "axis {i}: mean {mean}"
        );
    }
}

#[test]
fn slip_shortens_the_platform_travel_by_its_fraction() {
    let model = AkashaModel::default();
    let q0 = [0.0, 0.0, 0.0, 0.0, 0.5, -0.5];
    let v = DVector::from_column_slice(&[0.4, 0.0, 0.0, 0.0, 0.0]);
    let travel = |slip: Option<[f64; 2]>| {
        let faults = Faults {
            slip,
            ..Faults::default()
        };
        let injector = FaultInjector::new(faults, &model, 0.1, 20).unwrap();
        let mut plant = Plant::new(PlantKind::Exact, &model, &q0, Actuator::default()).unwrap();
        plant.set_traction(injector.traction()).unwrap();
        let mut data = model.new_data();
        for _ in 0..20 {
            model.compute(plant.state(), &mut data).unwrap();
            plant.advance(&model, &data, &v, 0.1).unwrap();
        }
        plant.state()[0].hypot(plant.state()[1])
    };
    let free = travel(None);
    let slipping = travel(Some([0.25, 0.0]));
    assert!((free - 0.8).abs() < 1e-12);
    assert!(
        (slipping - 0.75 * free).abs() < 1e-12,
        "{slipping} vs {free}"
    );

    // In the loop the applied u and w are the command times (1 - slip).
    let faults = Faults {
        slip: Some([0.2, 0.1]),
        ..Faults::default()
    };
    let log = run_with(pinv(PlantKind::Exact, 3.0), Some(faults));
    for k in 0..log.rows() - 1 {
        let (v, applied) = (log.v_row(k), log.applied_row(k));
        let traction = [0.8, 0.9, 1.0, 1.0, 1.0];
        for i in 0..5 {
            let expected = traction[i] * v[i];
            assert!(
                (applied[i] - expected).abs() <= 1e-15 * v[i].abs().max(1.0),
                "row {k}"
            );
        }
    }
}

#[test]
fn jitter_moves_the_plant_clock_but_not_the_controller_clock() {
    let faults = Faults {
        period_jitter: 0.02,
        seed: 9,
        ..Faults::default()
    };
    let log = run_with(pinv(PlantKind::Exact, 30.0), Some(faults));
    let steps: Vec<f64> = log.plant_time.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(steps.iter().all(|&dt| (0.0..=0.2 + 1e-12).contains(&dt)));
    assert!(steps.iter().any(|&dt| (dt - 0.1).abs() > 0.01));
    let mean = steps.iter().sum::<f64>() / steps.len() as f64;
    assert!((mean - 0.1).abs() < 0.004, "mean dt {mean}");
    assert_eq!(log.time[10], 1.0);
}

#[test]
fn bad_settings_are_refused_naming_the_field() {
    let model = AkashaModel::default();
    let check = |faults: Faults, field: &str, text: &str| match faults.validate(&model, 0.1) {
        Err(SimError::InvalidFault { field: f, message }) => {
            assert_eq!(f, field);
            assert!(message.contains(text), "{message}");
        }
        other => panic!("{field}: {other:?}"),
    };
    let d = Faults::default;
    check(
        Faults {
            drop_rate: 1.5,
            ..d()
        },
        "drop_rate",
        "is 1.5; it must lie in [0, 1)",
    );
    check(
        Faults {
            drop_rate: 1.0,
            ..d()
        },
        "drop_rate",
        "[0, 1)",
    );
    check(
        Faults {
            drop_rate: f64::NAN,
            ..d()
        },
        "drop_rate",
        "NaN",
    );
    check(
        Faults {
            q_noise: vec![0.1; 5],
            ..d()
        },
        "q_noise",
        "one per coordinate",
    );
    check(
        Faults {
            q_noise: vec![0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
            ..d()
        },
        "q_noise.psi",
        "is -1",
    );
    check(
        Faults {
            h_noise: [0.0, f64::INFINITY, 0.0],
            ..d()
        },
        "h_noise.y",
        "inf",
    );
    check(
        Faults {
            drop_pattern: Some("x.o".into()),
            ..d()
        },
        "drop_pattern",
        "`x`",
    );
    check(
        Faults {
            drop_pattern: Some(String::new()),
            ..d()
        },
        "drop_pattern",
        "non-empty",
    );
    check(
        Faults {
            drop_pattern: Some("x".into()),
            drop_rate: 0.1,
            ..d()
        },
        "drop_pattern",
        "one or the other",
    );
    check(
        Faults {
            period_jitter: 0.1,
            ..d()
        },
        "period_jitter",
        "below the period",
    );
    check(
        Faults {
            slip: Some([0.1, 1.2]),
            ..d()
        },
        "slip.w",
        "[0, 1]",
    );
    let fixed = nullspace_kinematics::load_robot(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/omni-panda/robot.toml"),
        None,
        None,
    )
    .unwrap();
    let err = Faults {
        slip: Some([0.1, 0.0]),
        ..d()
    }
    .validate(&fixed, 0.1)
    .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("faults.slip wheel slip is modelled on unicycle bases only"),
        "{err}"
    );
}
