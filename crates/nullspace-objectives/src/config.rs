//! Objectives as data: what a scenario's `[[objectives]]` entry says, and how it becomes an
//! objective. Each objective's config type lives in the objective's own file; the registry in
//! `objectives/mod.rs` lists them, one line each.

use serde::Deserialize;

use nullspace_kinematics::KinematicModel;

#[cfg(feature = "collision")]
use crate::CollisionModel;
#[cfg(doc)]
use crate::Objective;
use crate::{Limit, ObjectiveError};

/// A number, or an expression string such as `"-29*pi/36"` or `"1e-5"`.
#[derive(Debug, Clone, PartialEq)]
pub enum Scalar {
    /// A plain number.
    Number(f64),
    /// An expression (constants `pi`, `tau`), evaluated by [`BuildContext::scalar`].
    Expression(String),
}

impl<'de> Deserialize<'de> for Scalar {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        Ok(match crate::de::number_or_text(deserializer)? {
            crate::de::NumberOr::Number(x) => Scalar::Number(x),
            crate::de::NumberOr::Other(text) => Scalar::Expression(text),
        })
    }
}

/// Evaluates a constant expression, or says what is wrong with it.
pub type ConstantEvaluator<'a> = &'a dyn Fn(&str) -> Result<f64, String>;

/// What building an objective from its config may use: the robot, the collision model (when
/// the scenario has obstacles; feature `collision`) and the scenario's evaluator of constant
/// expressions.
#[derive(Clone, Copy)]
pub struct BuildContext<'a> {
    /// The robot model.
    pub robot: &'a dyn KinematicModel,
    /// Bodies and obstacles, when there are obstacles or the robot has self-collision on.
    #[cfg(feature = "collision")]
    pub collision: Option<&'a CollisionModel>,
    /// Evaluates constant expressions (`"2*pi/3"`); the scenario supplies exmex's.
    pub constant: ConstantEvaluator<'a>,
}

impl BuildContext<'_> {
    /// The value of `value`, finite, or a [`ObjectiveError::Config`] naming `field`.
    pub fn scalar(&self, value: &Scalar, field: &str) -> Result<f64, ObjectiveError> {
        let x = match value {
            Scalar::Number(x) => *x,
            Scalar::Expression(text) => {
                (self.constant)(text).map_err(|message| ObjectiveError::Config {
                    field: field.into(),
                    message,
                })?
            }
        };
        finite(x, field)
    }

    /// The collision model, or an error saying that `objective` needs obstacles.
    #[cfg(feature = "collision")]
    pub fn collision(&self) -> Result<&CollisionModel, ObjectiveError> {
        self.collision.ok_or_else(|| ObjectiveError::Config {
            field: "kind".into(),
            message: "needs [[obstacles]] in the scenario".into(),
        })
    }
}

impl BuildContext<'_> {
    /// The collision model with its self-collision pairs, or an error saying that the robot's
    /// manifest must turn self-collision on.
    #[cfg(feature = "collision")]
    pub fn self_collision(&self) -> Result<&CollisionModel, ObjectiveError> {
        self.collision
            .filter(|c| !c.self_pairs().pairs().is_empty())
            .ok_or_else(|| ObjectiveError::Config {
                field: "kind".into(),
                message: "needs self-collision pairs: turn self-collision on in the robot's \
                          manifest ([collision] srdf, self_exclude or self_collision = true)"
                    .into(),
            })
    }
}

/// `x` if finite, else a [`ObjectiveError::Config`] naming `field`.
pub fn finite(x: f64, field: &str) -> Result<f64, ObjectiveError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ObjectiveError::Config {
            field: field.into(),
            message: format!(
                "is {}; it must be a finite number",
                nullspace_fmt::Number(x)
            ),
        })
    }
}

/// `e` as a [`ObjectiveError::Config`] on `field` (a parameter error keeps only its value and
/// what is expected; the field says the rest).
pub(crate) fn as_field(e: ObjectiveError, field: &str) -> ObjectiveError {
    let message = match e {
        ObjectiveError::InvalidParameter {
            value, expected, ..
        } => format!("is {}; {expected}", nullspace_fmt::Number(value)),
        ObjectiveError::Config { message, .. } => message,
        other => other.to_string(),
    };
    ObjectiveError::Config {
        field: field.into(),
        message,
    }
}

/// A config that builds one kind of [`Objective`].
pub trait ObjectiveConfig {
    /// The objective's weight `H_i` in `v0 = sum_i H_i objective_i`.
    fn weight(&self) -> f64;

    /// Builds the objective.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn crate::Objective>, ObjectiveError>;
}

/// A config that builds one kind of [`Limit`]: the value of a scenario's `[limits.<kind>]`.
pub trait LimitConfig {
    /// Builds the limit. The controller replaces an installed limit of the same
    /// [`Limit::name`] (the default velocity and position limits) or adds it.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Limit>, ObjectiveError>;
}

/// Defines [`LimitSpecs`](crate::limits::LimitSpecs): one optional field per registered limit
/// kind, keyed by the kind in a scenario's `[limits]` table.
macro_rules! limit_registry {
    ($($(#[$cfg:meta])* $kind:literal => $field:ident: $config:ty,)*) => {
        /// A scenario's `[limits]` table: `[limits.<kind>]` configures (and adds, or replaces)
        /// the limit of that kind; absent kinds keep the controller's defaults.
        #[derive(Debug, Clone, Default, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct LimitSpecs {
            $(
                $(#[$cfg])*
                #[doc = concat!("`[limits.", $kind, "]`")]
                #[serde(rename = $kind)]
                pub $field: Option<$config>,
            )*
        }

        impl LimitSpecs {
            /// Every registered kind, in the order limits are built.
            pub const KINDS: &'static [&'static str] = &[$($(#[$cfg])* $kind),*];

            /// The configured limits, by kind, in registry order.
            pub fn entries(&self) -> Vec<(&'static str, &dyn $crate::LimitConfig)> {
                let mut entries: Vec<(&'static str, &dyn $crate::LimitConfig)> = Vec::new();
                $(
                    $(#[$cfg])*
                    if let Some(config) = &self.$field {
                        entries.push(($kind, config));
                    }
                )*
                entries
            }
        }
    };
}

pub(crate) use limit_registry;

/// Defines [`TaskSpec`](crate::tasks::TaskSpec): one variant per registered task kind.
macro_rules! task_registry {
    ($($kind:literal => $variant:ident($config:ty),)*) => {
        /// The kind-specific fields of one `[[tasks]]` entry; its `kind` picks the task.
        #[derive(Debug, Clone, serde::Deserialize)]
        #[serde(tag = "kind")]
        pub enum TaskSpec {
            $(
                #[doc = concat!("`kind = \"", $kind, "\"`")]
                #[serde(rename = $kind)]
                $variant($config),
            )*
        }

        impl TaskSpec {
            /// Every registered kind, for messages and docs.
            pub const KINDS: &'static [&'static str] = &[$($kind),*];

            /// The config of this entry.
            pub fn config(&self) -> &dyn $crate::tasks::TaskConfig {
                match self {
                    $(TaskSpec::$variant(config) => config,)*
                }
            }

            /// The kind of this entry, as a scenario names it.
            pub fn config_kind(&self) -> &'static str {
                match self {
                    $(TaskSpec::$variant(_) => $kind,)*
                }
            }
        }
    };
}

pub(crate) use task_registry;

/// Defines [`ObjectiveSpec`](crate::ObjectiveSpec): one variant per registered objective kind.
macro_rules! objective_registry {
    ($($(#[$cfg:meta])* $kind:literal => $variant:ident($config:ty),)*) => {
        /// One `[[objectives]]` entry of a scenario; its `kind` picks the objective.
        #[derive(Debug, Clone, serde::Deserialize)]
        #[serde(tag = "kind")]
        pub enum ObjectiveSpec {
            $(
                $(#[$cfg])*
                #[doc = concat!("`kind = \"", $kind, "\"`")]
                #[serde(rename = $kind)]
                $variant($config),
            )*
        }

        impl ObjectiveSpec {
            /// Every registered kind, for messages and docs.
            pub const KINDS: &'static [&'static str] = &[$($(#[$cfg])* $kind),*];

            /// The config of this entry.
            pub fn config(&self) -> &dyn $crate::ObjectiveConfig {
                match self {
                    $($(#[$cfg])* ObjectiveSpec::$variant(config) => config,)*
                }
            }
        }
    };
}

pub(crate) use objective_registry;

/// Serde default: `true`.
pub(crate) fn yes() -> bool {
    true
}

/// Serde default: 1.
pub(crate) fn one() -> f64 {
    1.0
}
