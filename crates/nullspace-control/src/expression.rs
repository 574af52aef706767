//! Expressions of time (`"0.5 + 0.2*t"`, `"-29*pi/36"`), parsed once by exmex and evaluated
//! without allocation.

use exmex::prelude::*;

use crate::ControlError;

/// A scalar expression of `t` (seconds); `pi` and `tau` are known constants, as are exmex's
/// own `PI`, `TAU`, `E` and its functions (`sin`, `cos`, `exp`, `sqrt`, `atan2`, ...).
#[derive(Debug, Clone)]
pub struct TimeExpression {
    source: String,
    field: String,
    // Boxed: a FlatEx keeps its nodes inline (tens of KiB), and every move of an unboxed one
    // through trajectories and scenarios took enough stack in debug builds to overflow a
    // 2 MiB thread while loading one scenario.
    expression: Box<FlatEx<f64>>,
    roles: [Role; 3],
    arity: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    Time,
    Constant(f64),
}

impl TimeExpression {
    /// Parses `source`; `field` names it in errors (`task.trajectory.x`).
    pub fn parse(source: &str, field: &str) -> Result<Self, ControlError> {
        let error = |message: String| ControlError::Expression {
            axis: field.to_string(),
            message,
        };
        let expression = exmex::parse::<f64>(source)
            .map_err(|e| error(format!("cannot parse `{source}`: {e}")))?;
        let mut roles = [Role::Time; 3];
        let names = expression.var_names();
        if names.len() > roles.len() {
            return Err(error(format!(
                "`{source}` has too many variables ({})",
                names.join(", ")
            )));
        }
        for (role, name) in roles.iter_mut().zip(names) {
            *role = match name.as_str() {
                "t" => Role::Time,
                "pi" => Role::Constant(std::f64::consts::PI),
                "tau" => Role::Constant(std::f64::consts::TAU),
                other => {
                    return Err(error(format!(
                        "unknown variable `{other}` in `{source}` (only `t`, `pi` and `tau` are known)"
                    )));
                }
            };
        }
        Ok(TimeExpression {
            source: source.to_string(),
            field: field.to_string(),
            arity: names.len(),
            expression: Box::new(expression),
            roles,
        })
    }

    /// The text it was parsed from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Whether the expression depends on `t`.
    pub fn depends_on_time(&self) -> bool {
        self.roles[..self.arity].contains(&Role::Time)
    }

    /// Value at time `t`.
    pub fn eval(&self, t: f64) -> Result<f64, ControlError> {
        let mut values = [0.0; 3];
        for (value, role) in values.iter_mut().zip(&self.roles[..self.arity]) {
            *value = match role {
                Role::Time => t,
                Role::Constant(c) => *c,
            };
        }
        self.expression
            .eval(&values[..self.arity])
            .map_err(|e| ControlError::Expression {
                axis: self.field.clone(),
                message: format!("cannot evaluate `{}` at t = {t}: {e}", self.source),
            })
    }
}

/// Evaluates a constant expression such as `"-29*pi/36"`; `field` names it in errors.
pub fn evaluate_constant(source: &str, field: &str) -> Result<f64, ControlError> {
    let expression = TimeExpression::parse(source, field)?;
    if expression.depends_on_time() {
        return Err(ControlError::Expression {
            axis: field.to_string(),
            message: format!("`{source}` must be a constant (it uses `t`)"),
        });
    }
    let value = expression.eval(0.0)?;
    if !value.is_finite() {
        return Err(ControlError::Expression {
            axis: field.to_string(),
            message: format!("`{source}` evaluates to {value}"),
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_expressions() {
        let x = TimeExpression::parse("0.5 + 0.2*t", "x").unwrap();
        assert!((x.eval(2.0).unwrap() - 0.9).abs() < 1e-15);
        let y = TimeExpression::parse("0.3*sin(0.4*t)", "y").unwrap();
        assert!((y.eval(1.0).unwrap() - 0.3 * 0.4f64.sin()).abs() < 1e-15);
        let angle = evaluate_constant("-29*pi/36", "q1").unwrap();
        assert!((angle + 29.0 * std::f64::consts::PI / 36.0).abs() < 1e-15);
        assert!(
            (evaluate_constant("2*PI/3", "q").unwrap() - 2.0 * std::f64::consts::PI / 3.0).abs()
                < 1e-15
        );
    }

    #[test]
    fn bad_expressions_name_the_field() {
        let err = TimeExpression::parse("0.5 + s", "task.trajectory.x")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("task.trajectory.x") && err.contains("unknown variable `s`"),
            "{err}"
        );
        let err = TimeExpression::parse("0.5 + (", "x")
            .unwrap_err()
            .to_string();
        assert!(err.contains("cannot parse"), "{err}");
        let err = evaluate_constant("t", "initial.q1")
            .unwrap_err()
            .to_string();
        assert!(err.contains("must be a constant"), "{err}");
    }
}
