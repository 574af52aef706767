//! Numbers and parser messages as people read them: in error messages, printed summaries and
//! figure notes.
//!
//! Rust's `{}` writes an `f64` in full positional notation, so `1e-320` becomes a 0, a point
//! and 319 more digits, and `1e200` a 201-digit integer. `trajectory.csv` writes its numbers
//! with [`Number`] too. [`Number`] writes the same shortest
//! round-trip digits, but in scientific notation outside `[1e-7, 1e16)`; [`Significant`] rounds
//! to a number of significant digits the same way, and [`Fixed`] to a number of decimals with
//! the same escape for huge values.
//!
//! ```
//! use nullspace_fmt::{Fixed, Number, Significant};
//! assert_eq!(Number(0.25).to_string(), "0.25");
//! assert_eq!(Number(-3.0).to_string(), "-3");
//! assert_eq!(Number(1e-320).to_string(), "1e-320");
//! assert_eq!(Number(1.2403419962448159e200).to_string(), "1.2403419962448159e200");
//! assert_eq!(Number(f64::INFINITY).to_string(), "inf");
//! assert_eq!(Significant(1234.5678, 4).to_string(), "1235");
//! assert_eq!(Significant(0.0012345, 3).to_string(), "0.00123");
//! assert_eq!(Significant(1.24e200, 3).to_string(), "1.24e200");
//! assert_eq!(Fixed(0.004221, 4).to_string(), "0.0042");
//! assert_eq!(Fixed(1.24e200, 4).to_string(), "1.24e200");
//! ```

#![warn(missing_docs)]

use std::fmt;

mod messages;

pub use messages::{EXCERPT, MAX_LINE, cap_lines, closest, parse_error_at, plain_message};

/// Magnitudes written positionally: `[1e-7, 1e16)`, and zero.
fn positional(x: f64) -> bool {
    x == 0.0 || (1e-7..1e16).contains(&x.abs())
}

/// An `f64` in its shortest round-trip digits: positional for magnitudes in `[1e-7, 1e16)`,
/// scientific (`1e-320`, `1.5e200`) otherwise; `inf`, `-inf`, `NaN` as Rust writes them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if !x.is_finite() || positional(x) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// An `f64` rounded to `.1` significant digits (at least 1), trailing zeros after the point
/// dropped: positional for magnitudes in `[1e-7, 1e16)`, scientific otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Significant(pub f64, pub usize);

impl fmt::Display for Significant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (x, digits) = (self.0, self.1.max(1));
        if !x.is_finite() {
            return write!(f, "{x}");
        }
        let scientific = format!("{x:.*e}", digits - 1);
        // The exponent after rounding (9.99 rounds to 1.00e1).
        let exponent: i32 = scientific
            .rsplit_once('e')
            .and_then(|(_, e)| e.parse().ok())
            .unwrap_or(0);
        let rounded: f64 = scientific.parse().unwrap_or(x);
        if !positional(rounded) {
            let (mantissa, exponent) = scientific.split_once('e').unwrap_or((&scientific, "0"));
            return write!(f, "{}e{exponent}", trim_zeros(mantissa));
        }
        let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
        let text = format!("{rounded:.decimals$}");
        let text = trim_zeros(&text);
        if text == "-0" {
            f.write_str("0")
        } else {
            f.write_str(text)
        }
    }
}

/// An `f64` with `.1` decimals as `{:.N}` writes it, for magnitudes below 1e9; larger ones
/// (where `{:.N}` writes hundreds of digits) with 5 significant digits, as [`Significant`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fixed(pub f64, pub usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (x, decimals) = (self.0, self.1);
        if x.is_finite() && x.abs() >= 1e9 {
            write!(f, "{}", Significant(x, 5))
        } else {
            write!(f, "{x:.decimals$}")
        }
    }
}

/// `1.2300` as `1.23`, `5.000` as `5`; integers unchanged.
fn trim_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn ordinary_numbers_read_as_rust_writes_them() {
        for x in [0.0, 1.0, -1.0, 0.1, 2.8, 1e-5, 1e-7, 123456.789, 1e15, -0.5] {
            assert_eq!(Number(x).to_string(), x.to_string());
        }
        assert_eq!(Number(1e16).to_string(), "1e16");
        assert_eq!(Number(-2.5e-8).to_string(), "-2.5e-8");
        assert_eq!(Number(f64::NAN).to_string(), "NaN");
    }

    #[test]
    fn significant_digits() {
        assert_eq!(Significant(0.004221, 4).to_string(), "0.004221");
        assert_eq!(Significant(0.2011, 4).to_string(), "0.2011");
        assert_eq!(Significant(9.9996, 4).to_string(), "10");
        assert_eq!(Significant(2.0, 4).to_string(), "2");
        assert_eq!(Significant(-0.0000001, 2).to_string(), "-0.0000001");
        assert_eq!(Significant(-1e-9, 2).to_string(), "-1e-9");
        assert_eq!(Significant(-0.0, 3).to_string(), "0");
        assert_eq!(Significant(5.0e20, 3).to_string(), "5e20");
    }

    #[test]
    fn fixed_decimals_up_to_a_billion() {
        assert_eq!(Fixed(2.0, 3).to_string(), "2.000");
        assert_eq!(Fixed(999_999_999.0, 1).to_string(), "999999999.0");
        assert_eq!(Fixed(1e9, 1).to_string(), "1000000000");
        assert_eq!(Fixed(-3e12, 4).to_string(), "-3000000000000");
        assert_eq!(Fixed(-3.14159e20, 4).to_string(), "-3.1416e20");
        assert_eq!(Fixed(f64::INFINITY, 4).to_string(), "inf");
    }

    proptest! {
        #[test]
        fn every_number_round_trips_and_stays_short(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            let text = Number(x).to_string();
            // Positional down to 1e-7: at most 26 characters (`-0.00000012345678901234566`).
            prop_assert!(text.len() <= 26, "{text}");
            if x.is_finite() {
                prop_assert_eq!(text.parse::<f64>().unwrap(), x);
            }
            let text = Significant(x, 4).to_string();
            prop_assert!(text.len() <= 26, "{text}");
            if x.is_finite() {
                let back: f64 = text.parse().unwrap();
                prop_assert!((back - x).abs() <= 1e-3 * x.abs(), "{x} -> {text}");
            }
        }
    }
}
