//! Expressions of time (`"0.5 + 0.2*t"`, `"-29*pi/36"`, `"5e-1 + 2.5E-2*t"`), parsed once by
//! exmex and evaluated without allocation.

use exmex::prelude::*;
use exmex::{FloatOpsFactory, MakeOperators, MatchLiteral};

use crate::SimError;

/// The longest expression accepted, in bytes. exmex's parse time grows faster than linearly
/// with length (a 100k-term sum took 39 s); a trajectory is a line of text, and at this length
/// a parse still takes well under a millisecond.
pub const MAX_EXPRESSION_LEN: usize = 4096;

/// Number literals as people and programs write them: `2`, `0.5`, `.5`, `5.`, and any of those
/// with a decimal exponent, `1e-05`, `-7.68e-05` (the minus is exmex's operator), `2.5E+1`,
/// `1e300` (what Python and our own `--json` print). An exponent needs a mantissa before it, so
/// a lone `e` is never a number. exmex itself reads a lone `e` as Euler's number, so that `e-5`
/// would silently be `2.718 - 5`; [`check_names`] refuses it instead.
#[derive(Clone, Debug, Default)]
struct ScientificLiteral;

impl MatchLiteral for ScientificLiteral {
    fn is_literal(text: &str) -> Option<&str> {
        let bytes = text.as_bytes();
        let digits = |from: usize| {
            bytes[from..]
                .iter()
                .take_while(|b| b.is_ascii_digit())
                .count()
        };
        let integer = digits(0);
        let mut end = integer;
        let mut fraction = 0;
        if bytes.get(end) == Some(&b'.') {
            fraction = digits(end + 1);
            end += 1 + fraction;
        }
        if integer + fraction == 0 {
            return None;
        }
        if matches!(bytes.get(end), Some(b'e' | b'E')) {
            let sign = usize::from(matches!(bytes.get(end + 1), Some(b'+' | b'-')));
            let exponent = digits(end + 1 + sign);
            if exponent > 0 {
                end += 1 + sign + exponent;
            }
        }
        Some(&text[..end])
    }
}

type Expression = FlatEx<f64, FloatOpsFactory<f64>, ScientificLiteral>;

/// A scalar expression of `t` (seconds); `pi` and `tau` are known constants, as are exmex's
/// own `PI`, `TAU`, `E` (Euler's number) and its functions (`sin`, `cos`, `exp`, `sqrt`,
/// `atan2`, ...). Numbers may carry a decimal exponent (`1e-5`, `2.5E+1`); a lone lowercase
/// `e` is refused, Euler's number is `E`.
#[derive(Debug, Clone)]
pub struct TimeExpression {
    source: String,
    field: String,
    // Boxed: a FlatEx keeps its nodes inline (tens of KiB), and every move of an unboxed one
    // through trajectories and scenarios took enough stack in debug builds to overflow a
    // 2 MiB thread while loading one scenario.
    expression: Box<Expression>,
    roles: [Role; 3],
    arity: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    Time,
    Constant(f64),
}

impl TimeExpression {
    /// Parses `source`; `field` names it in errors (`trajectory x`, `task.trajectory.x`).
    pub fn parse(source: &str, field: &str) -> Result<Self, SimError> {
        let error = |message: String| SimError::Expression {
            field: field.to_string(),
            message,
        };
        if source.len() > MAX_EXPRESSION_LEN {
            return Err(error(format!(
                "the expression is {} bytes long; at most {MAX_EXPRESSION_LEN} are accepted",
                source.len()
            )));
        }
        if source.trim().is_empty() {
            return Err(error("the expression is empty".into()));
        }
        check_names(source).map_err(error)?;
        let expression = Expression::parse(source)
            .map_err(|e| error(format!("cannot parse `{source}`: {}", describe(&e))))?;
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
                        "unknown name `{other}` in `{source}` (known: `t`, `pi`, `tau`, `PI`, `TAU`, `E` and functions such as `sin`, `sqrt`, `exp`)"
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
    pub fn eval(&self, t: f64) -> Result<f64, SimError> {
        let mut values = [0.0; 3];
        for (value, role) in values.iter_mut().zip(&self.roles[..self.arity]) {
            *value = match role {
                Role::Time => t,
                Role::Constant(c) => *c,
            };
        }
        self.expression
            .eval(&values[..self.arity])
            .map_err(|e| SimError::Expression {
                field: self.field.clone(),
                message: format!(
                    "cannot evaluate `{}` at t = {}: {e}",
                    self.source,
                    nullspace_fmt::Number(t)
                ),
            })
    }
}

/// Evaluates a constant expression such as `"-29*pi/36"`; `field` names it in errors.
pub fn evaluate_constant(source: &str, field: &str) -> Result<f64, SimError> {
    let expression = TimeExpression::parse(source, field)?;
    if expression.depends_on_time() {
        return Err(SimError::Expression {
            field: field.to_string(),
            message: format!("`{source}` must be a constant (it uses `t`)"),
        });
    }
    let value = expression.eval(0.0)?;
    if !value.is_finite() {
        return Err(SimError::Expression {
            field: field.to_string(),
            message: format!("`{source}` evaluates to {}", nullspace_fmt::Number(value)),
        });
    }
    Ok(value)
}

/// Names exmex would misread or report obscurely, caught before it parses: a lone `e` (exmex's
/// Euler's number, a trap when `1e-5` was meant) and a name called like a function that is
/// not one (`foo(1)`, which exmex reports as a parenthesis error).
fn check_names(source: &str) -> Result<(), String> {
    let functions = FloatOpsFactory::<f64>::make();
    let is_function = |name: &str| {
        functions
            .iter()
            .any(|op| op.repr() == name && op.constant().is_none())
    };
    let mut rest = source;
    while let Some(c) = rest.chars().next() {
        if c.is_ascii_digit() || c == '.' {
            let literal = ScientificLiteral::is_literal(rest).map_or(1, str::len);
            rest = &rest[literal..];
        } else if c.is_ascii_alphabetic() || c == '_' {
            let length = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            let name = &rest[..length];
            rest = &rest[length..];
            if name == "e" {
                return Err(format!(
                    "unknown name `e` in `{source}`: write a power of ten with its mantissa \
                     (`1e-5`), and Euler's number as `E` or `exp(1)`"
                ));
            }
            if rest.trim_start().starts_with('(') && !is_function(name) {
                return Err(format!(
                    "unknown function `{name}` in `{source}` (functions: sin, cos, tan, asin, \
                     acos, atan, atan2, sinh, cosh, tanh, exp, ln, log2, log10, sqrt, cbrt, abs, \
                     signum, floor, ceil, round, trunc, fract, min, max)"
                ));
            }
        } else {
            rest = &rest[c.len_utf8()..];
        }
    }
    Ok(())
}

/// exmex's own message, made readable where it is cryptic.
fn describe(error: &exmex::ExError) -> String {
    let message = error.to_string();
    if message.contains("we always need one more node than op") {
        return "a number, name or operator is missing or extra (two values with no operator \
                between them, or an operator with nothing on one side)"
            .into();
    }
    message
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
            err.contains("task.trajectory.x") && err.contains("unknown name `s`"),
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

    #[test]
    fn numbers_with_exponents_as_python_prints_them() {
        for (text, value) in [
            ("1e-05", 1e-5),
            ("-7.68e-05", -7.68e-5),
            ("2.5E+1", 25.0),
            ("1e300", 1e300),
            ("1.2246467991473532e-16", 1.2246467991473532e-16),
            (".5", 0.5),
            ("5.", 5.0),
            ("3", 3.0),
            ("2E3*2", 4000.0),
            ("1e-3*E", 1e-3 * std::f64::consts::E),
        ] {
            assert_eq!(evaluate_constant(text, "c").unwrap(), value, "{text}");
        }
        let x = TimeExpression::parse("5e-1 + 2e-1*t", "x").unwrap();
        assert!((x.eval(2.0).unwrap() - 0.9).abs() < 1e-15);
    }

    #[test]
    fn a_lone_e_is_refused_with_a_hint() {
        for text in ["e-5", "2*e", "e"] {
            let err = evaluate_constant(text, "c").unwrap_err().to_string();
            assert!(err.contains("`e`") && err.contains("1e-5"), "{text}: {err}");
        }
        // An exponent without digits is not one: `2e` is 2 next to the name `e`.
        assert!(evaluate_constant("2e", "c").is_err());
        assert!(
            evaluate_constant("1e309", "c")
                .unwrap_err()
                .to_string()
                .contains("inf")
        );
    }

    #[test]
    fn unknown_functions_names_and_junk_name_themselves() {
        let err = evaluate_constant("foo(1)", "c").unwrap_err().to_string();
        assert!(err.contains("unknown function `foo`"), "{err}");
        assert!(evaluate_constant("sqrt (4)", "c").unwrap() == 2.0);
        let err = evaluate_constant("abc", "c").unwrap_err().to_string();
        assert!(err.contains("unknown name `abc`"), "{err}");
        for junk in ["1.2.3", "", "  ", "#", "1 +", "(1"] {
            let err = evaluate_constant(junk, "initial.q (q2)")
                .unwrap_err()
                .to_string();
            assert!(err.starts_with("initial.q (q2): "), "{junk:?}: {err}");
        }
    }

    #[test]
    fn overlong_expressions_are_refused_before_parsing() {
        let long = "1+".repeat(MAX_EXPRESSION_LEN / 2) + "1";
        let err = TimeExpression::parse(&long, "x").unwrap_err().to_string();
        assert!(err.contains("at most 4096"), "{err}");
        let longest = "1+".repeat((MAX_EXPRESSION_LEN - 1) / 2) + "1";
        assert!(longest.len() <= MAX_EXPRESSION_LEN);
        let sum = evaluate_constant(&longest, "x").unwrap();
        assert_eq!(sum, ((MAX_EXPRESSION_LEN - 1) / 2 + 1) as f64);
    }
}
