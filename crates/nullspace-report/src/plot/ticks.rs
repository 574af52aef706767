//! The one tick formatter of every figure: round tick values (1, 2 or 5 times a power of ten)
//! and labels that share their number of decimals, never read `-0`, and switch to scientific
//! notation (`-1e-5 0 1e-5`) when every value is tiny or huge.

/// Tick values of an axis and their labels, in increasing order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Ticks {
    /// Tick positions in data units.
    pub values: Vec<f64>,
    /// One label per value.
    pub labels: Vec<String>,
}

impl Ticks {
    /// The label of the tick nearest to `value` (empty without ticks).
    pub fn label(&self, value: f64) -> String {
        self.values
            .iter()
            .zip(&self.labels)
            .min_by(|a, b| (a.0 - value).abs().total_cmp(&(b.0 - value).abs()))
            .map(|(_, label)| label.clone())
            .unwrap_or_default()
    }
}

/// Largest magnitude below which labels are written in scientific notation (`5e-4`).
const TINY: f64 = 1e-3;
/// Smallest magnitude from which labels are written in scientific notation (`2e6`).
const HUGE: f64 = 1e6;

/// About `target` round ticks from `lo` to `hi` (both included when they fall on a tick),
/// labelled by [`format_ticks`]. An empty or non-finite range gives no ticks; a range too
/// narrow for its magnitude (`0.5 .. 0.5 + 1e-17`) gives one tick.
pub fn ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    if !(lo.is_finite() && hi.is_finite()) {
        return Ticks::default();
    }
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let span = hi - lo;
    let magnitude = lo.abs().max(hi.abs());
    let single = || {
        let values = vec![0.5 * (lo + hi)];
        let step = if magnitude > 0.0 { magnitude } else { 1.0 };
        let labels = format_ticks(&values, step);
        Ticks { values, labels }
    };
    if span <= magnitude * 1e-12 || span < f64::MIN_POSITIVE {
        return single();
    }
    let step = nice_step(span, target.max(1) as f64);
    // Values within a billionth of a step of an end still count as on the axis.
    let (first, last) = ((lo / step - 1e-9).ceil(), (hi / step + 1e-9).floor());
    if last < first {
        return single();
    }
    let values: Vec<f64> = (0..=((last - first) as usize).min(200))
        .map(|i| {
            let v = (first + i as f64) * step;
            if v.abs() < step * 1e-6 { 0.0 } else { v }
        })
        .collect();
    let labels = format_ticks(&values, step);
    Ticks { values, labels }
}

/// The smallest of 1, 2, 5 times a power of ten that cuts `span` into at most a quarter
/// more than `target` intervals.
fn nice_step(span: f64, target: f64) -> f64 {
    let magnitude = 10f64.powf((span / target).log10().floor());
    [1.0, 2.0, 5.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|step| span / step <= 1.25 * target)
        .unwrap_or(10.0 * magnitude)
}

/// Labels of tick `values` spaced `step` apart: fixed notation with the decimals the step
/// needs (`0.0 0.5 1.0`, `0 2 4`), or scientific notation without trailing zeros when every
/// value is below 1e-3 or any reaches 1e6 (`-1e-5 -5e-6 0 5e-6 1e-5`). Zero is always `0`
/// (fixed: `0.0`, `0.00` as the step says), never `-0`.
pub fn format_ticks(values: &[f64], step: f64) -> Vec<String> {
    let step_exponent = exponent(step);
    let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scientific = (largest > 0.0 && largest < TINY) || largest >= HUGE;
    values
        .iter()
        .map(|&v| {
            let label = if scientific {
                scientific_label(v, step_exponent)
            } else {
                let decimals = (-step_exponent).clamp(0, 12) as usize;
                format!("{v:.decimals$}")
            };
            without_negative_zero(label)
        })
        .collect()
}

/// `floor(log10(|x|))`, robust to `log10` rounding just below a power of ten.
fn exponent(x: f64) -> i32 {
    let x = x.abs();
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let mut e = x.log10().floor() as i32;
    if 10f64.powi(e + 1) <= x * (1.0 + 1e-12) {
        e += 1;
    }
    if 10f64.powi(e) > x * (1.0 + 1e-12) {
        e -= 1;
    }
    e
}

/// `v` as `m e x` with as many mantissa decimals as a step of `10^step_exponent` needs,
/// trailing zeros dropped: `1e-5`, `-2.5e-6`, `0`.
fn scientific_label(v: f64, step_exponent: i32) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let mut e = exponent(v);
    let decimals = (e - step_exponent).clamp(0, 12) as usize;
    let mut text = format!("{:.decimals$}", v / 10f64.powi(e));
    // Rounding may carry the mantissa to 10 (9.96 -> "10.0").
    if text.trim_start_matches('-').starts_with("10") {
        e += 1;
        let decimals = decimals.saturating_sub(1);
        text = format!("{:.decimals$}", v / 10f64.powi(e));
    }
    if text.contains('.') {
        text = text.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    format!("{text}e{e}")
}

/// `-0`, `-0.00`, `-0e-5` and the like lose their sign.
fn without_negative_zero(label: String) -> String {
    match label.strip_prefix('-') {
        Some(rest)
            if rest
                .chars()
                .take_while(|c| *c != 'e')
                .all(|c| c == '0' || c == '.') =>
        {
            rest.to_string()
        }
        _ => label,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(lo: f64, hi: f64, target: usize) -> Vec<String> {
        ticks(lo, hi, target).labels
    }

    #[test]
    fn no_label_reads_negative_zero() {
        for (lo, hi) in [
            (-1.0, 1.0),
            (-0.3, 0.7),
            (-1e-5, 1e-5),
            (-3.7e-9, 2.1e-9),
            (-0.05, 0.05),
            (-250.0, 250.0),
            (-1e7, 1e7),
            (-0.1 - 1e-17, 0.3),
        ] {
            for target in [2, 3, 5, 8] {
                for label in labels(lo, hi, target) {
                    assert!(
                        !label.starts_with("-0")
                            || label.contains(|c: char| ('1'..='9').contains(&c)),
                        "{lo}..{hi}: label {label}"
                    );
                }
            }
        }
        assert_eq!(without_negative_zero("-0.00".into()), "0.00");
        assert_eq!(without_negative_zero("-0e-5".into()), "0e-5");
        assert_eq!(without_negative_zero("-0.05".into()), "-0.05");
    }

    #[test]
    fn tiny_ranges_are_scientific() {
        assert_eq!(labels(-1e-5, 1e-5, 2), ["-1e-5", "0", "1e-5"]);
        assert_eq!(
            labels(-1e-5, 1e-5, 4),
            ["-1e-5", "-5e-6", "0", "5e-6", "1e-5"]
        );
        assert_eq!(labels(0.0, 3e-7, 3), ["0", "1e-7", "2e-7", "3e-7"]);
        assert_eq!(labels(1e-6, 2e-6, 2), ["1e-6", "1.5e-6", "2e-6"]);
    }

    #[test]
    fn normal_ranges_are_fixed_with_the_step_decimals() {
        assert_eq!(labels(0.0, 10.0, 5), ["0", "2", "4", "6", "8", "10"]);
        assert_eq!(labels(-1.0, 1.0, 4), ["-1.0", "-0.5", "0.0", "0.5", "1.0"]);
        assert_eq!(labels(-0.33, 0.72, 5), ["-0.2", "0.0", "0.2", "0.4", "0.6"]);
        assert_eq!(labels(0.0, 0.3, 3), ["0.0", "0.1", "0.2", "0.3"]);
        assert_eq!(
            labels(0.002, 0.0045, 5),
            ["0.0020", "0.0025", "0.0030", "0.0035", "0.0040", "0.0045"]
        );
        assert_eq!(labels(0.0, 3e6, 3), ["0", "1e6", "2e6", "3e6"]);
        // A tiny span about a large value keeps fixed notation, with enough decimals.
        let near = labels(0.5 - 2e-6, 0.5 + 2e-6, 4);
        assert!(near.contains(&"0.500000".to_string()), "{near:?}");
    }

    #[test]
    fn labels_are_distinct_and_read_back_as_their_values() {
        for (lo, hi) in [
            (-3.1, 2.9),
            (0.0, 30.0),
            (-1e-5, 1e-5),
            (1.0, 1.0 + 1e-6),
            (-0.07, 0.07),
            (12.0, 13.0),
        ] {
            let t = ticks(lo, hi, 5);
            assert!(t.values.len() >= 2, "{lo}..{hi}: {t:?}");
            for pair in t.labels.windows(2) {
                assert_ne!(pair[0], pair[1], "{lo}..{hi}: {t:?}");
            }
            let step = t.values[1] - t.values[0];
            for (v, label) in t.values.iter().zip(&t.labels) {
                let read: f64 = label.parse().unwrap();
                assert!((read - v).abs() < step * 1e-3, "{label} for {v}");
            }
        }
    }

    #[test]
    fn degenerate_ranges_do_not_panic() {
        assert!(ticks(f64::NAN, 1.0, 5).values.is_empty());
        assert!(ticks(0.0, f64::INFINITY, 5).values.is_empty());
        assert_eq!(ticks(2.0, 2.0, 5).labels, ["2"]);
        assert_eq!(ticks(0.0, 0.0, 5).labels, ["0"]);
        let reversed = ticks(1.0, -1.0, 0);
        assert!(!reversed.values.is_empty());
        assert!(reversed.values.iter().all(|v| (-1.0..=1.0).contains(v)));
        assert_eq!(Ticks::default().label(1.0), "");
    }
}
