//! `[faults]`: what the offline simulation injects between plant and controller
//! (docs/faults.md). The serde types and their conversion into [`Faults`].

use std::collections::BTreeMap;
use std::path::Path;

use nullspace_kinematics::KinematicModel;
use nullspace_objectives::de::{Form, NumberOr, number_or};
use nullspace_sim::Faults;
use nullspace_sim::SimError;
use serde::Deserialize;

use crate::ScenarioError;

/// `[faults]`; every key defaults to no fault.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultsSpec {
    /// Seed of every random draw: a whole number from 0 to 2^63 - 1 (TOML's integers).
    #[serde(default, deserialize_with = "seed")]
    pub seed: u64,
    /// Noise standard deviation on `q`: one value for every coordinate, or by coordinate name.
    pub q_noise: Option<PerName>,
    /// Noise standard deviation on `h` (m): one value for every axis, or `[x, y, z]`.
    pub h_noise: Option<PerAxis>,
    /// Measurement delay in control periods.
    #[serde(default)]
    pub delay: usize,
    /// Probability that a cycle's command is lost.
    #[serde(default)]
    pub drop_rate: f64,
    /// Repeating pattern of dropped (`x`) and delivered (`.`) cycles.
    pub drop_pattern: Option<String>,
    /// Standard deviation of the plant's integration step (s).
    #[serde(default)]
    pub period_jitter: f64,
    /// Wheel slip: one fraction for `u` and `w`, or `{ u = .., w = .. }`.
    pub slip: Option<Slip>,
}

/// A seed as TOML can write it: a whole number from 0 to `i64::MAX`.
fn seed<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<u64, D::Error> {
    struct Seed;
    impl serde::de::Visitor<'_> for Seed {
        type Value = u64;

        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("a whole number from 0 to 9223372036854775807 (TOML's largest integer)")
        }

        fn visit_i64<E: serde::de::Error>(self, x: i64) -> Result<u64, E> {
            u64::try_from(x).map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(x), &self))
        }

        fn visit_u64<E: serde::de::Error>(self, x: u64) -> Result<u64, E> {
            Ok(x)
        }
    }
    deserializer.deserialize_any(Seed)
}

/// One value for all, or values by name.
#[derive(Debug, Clone)]
pub enum PerName {
    /// The same value everywhere.
    All(f64),
    /// By coordinate name; names not given get 0.
    Named(BTreeMap<String, f64>),
}

impl<'de> Deserialize<'de> for PerName {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let form = number_or(
            deserializer,
            Form::Table,
            "a number, or a table of numbers by coordinate name",
        )?;
        Ok(match form {
            NumberOr::Number(x) => PerName::All(x),
            NumberOr::Other(named) => PerName::Named(named),
        })
    }
}

/// One value for all three axes, or one per axis.
#[derive(Debug, Clone)]
pub enum PerAxis {
    /// The same value on x, y and z.
    All(f64),
    /// `[x, y, z]`.
    Axes([f64; 3]),
}

impl<'de> Deserialize<'de> for PerAxis {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let form = number_or(
            deserializer,
            Form::Array,
            "a number, or an array [x, y, z] of numbers",
        )?;
        Ok(match form {
            NumberOr::Number(x) => PerAxis::All(x),
            NumberOr::Other(axes) => PerAxis::Axes(axes),
        })
    }
}

/// Fractions of the unicycle inputs lost.
#[derive(Debug, Clone)]
pub enum Slip {
    /// The same fraction of `u` and `w`.
    Both(f64),
    /// Per input; an input not given does not slip.
    Inputs {
        /// Fraction of `u` lost.
        u: f64,
        /// Fraction of `w` lost.
        w: f64,
    },
}

/// The table form of [`Slip`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SlipInputs {
    #[serde(default)]
    u: f64,
    #[serde(default)]
    w: f64,
}

impl<'de> Deserialize<'de> for Slip {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let form = number_or(
            deserializer,
            Form::Table,
            "a number, or a table { u = .., w = .. }",
        )?;
        Ok(match form {
            NumberOr::Number(x) => Slip::Both(x),
            NumberOr::Other(SlipInputs { u, w }) => Slip::Inputs { u, w },
        })
    }
}

/// The faults `spec` describes for `model`; every error names its `faults.*` field.
pub(super) fn faults(
    path: &Path,
    spec: &FaultsSpec,
    model: &dyn KinematicModel,
    period: f64,
) -> Result<Faults, ScenarioError> {
    let q_noise = match &spec.q_noise {
        None => Vec::new(),
        Some(PerName::All(sigma)) => vec![*sigma; model.nq()],
        Some(PerName::Named(named)) => {
            let mut sigmas = vec![0.0; model.nq()];
            for (name, &sigma) in named {
                let index = model
                    .coordinate_names()
                    .iter()
                    .position(|n| n == name)
                    .ok_or_else(|| {
                        ScenarioError::field(
                            path,
                            format!("faults.q_noise.{name}"),
                            format!(
                                "robot `{}` has no coordinate `{name}` (coordinates: {})",
                                model.name(),
                                model.coordinate_names().join(", ")
                            ),
                        )
                    })?;
                sigmas[index] = sigma;
            }
            sigmas
        }
    };
    let faults = Faults {
        seed: spec.seed,
        q_noise,
        h_noise: match spec.h_noise {
            None => [0.0; 3],
            Some(PerAxis::All(sigma)) => [sigma; 3],
            Some(PerAxis::Axes(axes)) => axes,
        },
        delay: spec.delay,
        drop_rate: spec.drop_rate,
        drop_pattern: spec.drop_pattern.clone(),
        period_jitter: spec.period_jitter,
        slip: spec.slip.as_ref().map(|slip| match *slip {
            Slip::Both(s) => [s, s],
            Slip::Inputs { u, w } => [u, w],
        }),
    };
    faults
        .validate(model, period)
        .map_err(|e| field_error(path, e))?;
    Ok(faults)
}

/// A fault error under its own field, in the scenario's error style.
pub(super) fn field_error(path: &Path, error: SimError) -> ScenarioError {
    match error {
        SimError::InvalidFault { field, message } => {
            ScenarioError::field(path, format!("faults.{field}"), message)
        }
        other => ScenarioError::field(path, "faults", other),
    }
}
