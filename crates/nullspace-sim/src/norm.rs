//! Norms of metrics that do not overflow: `sqrt(sum x^2)` is infinite once a term passes
//! 1e154, although the norm itself is representable up to 1.8e308. Each value is scaled by
//! the largest magnitude first, as LAPACK's `dnrm2` does.

/// The Euclidean norm of `values`: finite whenever the norm is representable.
///
/// ```
/// use nullspace_sim::euclidean_norm;
/// assert_eq!(euclidean_norm([3.0, 4.0]), 5.0);
/// assert_eq!(euclidean_norm([1e200, 0.0, 0.0]), 1e200);
/// assert!(euclidean_norm([f64::NAN, 1.0]).is_nan());
/// ```
pub fn euclidean_norm(values: impl IntoIterator<Item = f64> + Clone) -> f64 {
    scaled(values, |sum, _| sum.sqrt())
}

/// The root mean square of `values` (0 for none), finite whenever it is representable.
///
/// ```
/// use nullspace_sim::root_mean_square;
/// assert_eq!(root_mean_square([1e300, 1e300]), 1e300);
/// assert_eq!(root_mean_square(std::iter::empty()), 0.0);
/// ```
pub fn root_mean_square(values: impl IntoIterator<Item = f64> + Clone) -> f64 {
    scaled(values, |sum, n| (sum / n.max(1) as f64).sqrt())
}

/// `largest * finish(sum (x / largest)^2, count)`, or NaN and infinities passed through.
fn scaled(
    values: impl IntoIterator<Item = f64> + Clone,
    finish: impl Fn(f64, usize) -> f64,
) -> f64 {
    let mut largest = 0.0f64;
    let mut count = 0;
    for x in values.clone() {
        if x.is_nan() {
            return f64::NAN;
        }
        largest = largest.max(x.abs());
        count += 1;
    }
    if largest == 0.0 || largest.is_infinite() {
        return largest;
    }
    let sum: f64 = values.into_iter().map(|x| (x / largest).powi(2)).sum();
    largest * finish(sum, count)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn equals_the_plain_norm_where_that_does_not_overflow(
            values in proptest::collection::vec(-1e100..1e100f64, 0..8)
        ) {
            let plain = values.iter().map(|x| x * x).sum::<f64>().sqrt();
            let norm = euclidean_norm(values.iter().copied());
            prop_assert!((norm - plain).abs() <= 1e-14 * plain.max(f64::MIN_POSITIVE));
            let rms = (values.iter().map(|x| x * x).sum::<f64>() / values.len().max(1) as f64).sqrt();
            prop_assert!((root_mean_square(values.iter().copied()) - rms).abs() <= 1e-14 * rms.max(f64::MIN_POSITIVE));
        }

        #[test]
        fn is_finite_for_any_finite_values_whose_norm_fits(
            values in proptest::collection::vec(-1e300..1e300f64, 1..8)
        ) {
            prop_assert!(euclidean_norm(values.iter().copied()).is_finite());
            prop_assert!(root_mean_square(values.iter().copied()).is_finite());
        }
    }
}
