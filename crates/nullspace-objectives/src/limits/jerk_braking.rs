//! Braking before a position limit when the acceleration cannot jump: the third-order
//! counterpart of [`braking_speed`](super::braking_speed).
//!
//! With a jerk limit the deceleration is not there at once: it builds up by at most `j T0` per
//! period and must be taken back to 0 as the joint comes to rest, so the room a joint needs to
//! stop depends on its acceleration as well as on its speed. [`jerk_braking_speed`] bounds the
//! command so that a braking sequence that keeps the jerk, acceleration and position limits
//! always exists from the state it leads to.
//!
//! The braking sequence is a fixed policy (so that the bound is time-consistent: the policy's
//! next command satisfies the bound at the next step, because the policy's travel from there is
//! the rest of the same travel): each period the acceleration moves toward the most negative
//! value within `a -+ j T0` and `-+ amax` from which ramping it back to 0 at `j T0` per period
//! leaves the speed at or above 0, and the sequence ends where the speed is at or below 0 and
//! stays so while the acceleration returns to 0. That is the discrete time-optimal stop of a
//! jerk-limited axis (jerk `-j`, then acceleration `-amax` held, then jerk `+j` landing at rest),
//! the profile of Kröger's on-line trajectory generation (Reflexxes, Ruckig) in discrete time.

/// How many periods a braking sequence may take before it counts as never stopping (a limit
/// too far to matter is skipped before this is reached).
const MAX_BRAKING_STEPS: usize = 100_000;

/// The change of speed while an acceleration `a` returns to 0 at `jt = j T0` per period, after
/// the current period: `T0 sum_{i>=1} a_i` with `a_i = a - sign(a) i jt` until it changes sign
/// (continuous in `a`).
fn ramp_gain(a: f64, jt: f64, period: f64) -> f64 {
    let steps = ((a.abs() / jt).ceil() - 1.0).max(0.0);
    period * a.signum() * (steps * a.abs() - jt * steps * (steps + 1.0) / 2.0)
}

/// The acceleration `x` with `v + T0 x + ramp_gain(x) = 0`: the one from which the speed comes
/// to rest exactly as the acceleration returns to 0 (the function increases with `x`).
fn landing_acceleration(v: f64, jt: f64, period: f64) -> f64 {
    if v == 0.0 {
        return 0.0;
    }
    // With `y` periods from now to rest, `|v| / (T0 jt)` lies in `[y (y - 1) / 2, y (y + 1) / 2)`.
    let c = v.abs() / (period * jt);
    let mut y = (((8.0 * c + 1.0).sqrt() - 1.0) / 2.0).floor().max(0.0) + 1.0;
    while y > 1.0 && (y - 1.0) * y / 2.0 > c {
        y -= 1.0;
    }
    while y * (y + 1.0) / 2.0 <= c {
        y += 1.0;
    }
    -v.signum() * (v.abs() / (period * y) + jt * (y - 1.0) / 2.0)
}

/// The travel toward the limit of the braking policy from speed `v` and acceleration `a` (the
/// state a command leaves), `T0 (v(1) + v(2) + ...)` as the Euler plant integrates it, or
/// infinity once it exceeds `cap`.
fn braking_travel(mut v: f64, mut a: f64, amax: f64, jt: f64, period: f64, cap: f64) -> f64 {
    let tolerance = 1e-12 * (v.abs() + jt * period);
    let mut travel = 0.0;
    for _ in 0..MAX_BRAKING_STEPS {
        if v <= tolerance && v + ramp_gain(a, jt, period) <= tolerance {
            return travel;
        }
        let (lo, hi) = ((a - jt).max(-amax), (a + jt).min(amax));
        a = landing_acceleration(v, jt, period).clamp(lo, hi.max(lo));
        v += period * a;
        travel += period * v;
        if travel > cap {
            return f64::INFINITY;
        }
    }
    f64::INFINITY
}

/// The largest command `v` toward a limit `room` away (`q_max - q`, or `q - q_min` with speeds
/// negated) after the command `previous`, such that the joint can still stop before the limit
/// keeping its acceleration within `amax` and its jerk within `jmax`: `T0 v` plus the braking
/// travel from speed `v` and acceleration `(v - previous) / T0` is at most `room`. Searched
/// within `[floor, ceiling]` (the box so far): `ceiling` when it keeps the limit (or the limit
/// is out of reach), `floor` when nothing there does.
///
/// ```
/// use nullspace_objectives::{braking_speed, jerk_braking_speed};
/// // 5 cm from the limit at rest, 10 rad/s^2 and 100 rad/s^3, 10 ms: slower than the
/// // acceleration-only bound, which assumes the deceleration is there at once.
/// let v = jerk_braking_speed(0.05, 0.0, 10.0, 100.0, 0.01, -1.0, 1.0);
/// assert!(v > 0.0 && v < braking_speed(0.05, 10.0, 0.01));
/// ```
pub fn jerk_braking_speed(
    room: f64,
    previous: f64,
    amax: f64,
    jmax: f64,
    period: f64,
    floor: f64,
    ceiling: f64,
) -> f64 {
    if !(jmax.is_finite() && room.is_finite()) || floor >= ceiling {
        return ceiling;
    }
    let jt = jmax * period;
    let fits = |v: f64| {
        let rest = room - period * v;
        rest >= 0.0 && braking_travel(v, (v - previous) / period, amax, jt, period, rest) <= rest
    };
    if out_of_reach(room, previous, amax, jmax, period, ceiling) || fits(ceiling) {
        return ceiling;
    }
    if !fits(floor) {
        return floor;
    }
    let (mut lo, mut hi) = (floor, ceiling);
    while hi - lo > 1e-12 * (1.0 + hi.abs().max(lo.abs())) {
        let mid = 0.5 * (lo + hi);
        if fits(mid) { lo = mid } else { hi = mid }
    }
    lo
}

/// Whether the limit is farther than any stop from speeds up to `ceiling` could take: the speed
/// can grow by `amax^2 / (2 jmax)` while the acceleration falls, and a stop takes at most two
/// acceleration ramps, the braking at `amax` and a few periods of rounding.
fn out_of_reach(room: f64, previous: f64, amax: f64, jmax: f64, period: f64, ceiling: f64) -> bool {
    let a = amax.min(jmax * 1e3);
    let peak = ceiling.abs().max(previous.abs()) + a * period + a * a / (2.0 * jmax);
    let time = 2.0 * a / jmax + peak / a + 4.0 * period;
    peak * time < room
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The policy's commands from the state after `v`, with their jerks and accelerations.
    fn braking_commands(v: f64, previous: f64, amax: f64, jmax: f64, period: f64) -> Vec<f64> {
        let (mut speed, mut a, jt) = (v, (v - previous) / period, jmax * period);
        let mut out = vec![previous, v];
        while !(speed <= 1e-12 && speed + ramp_gain(a, jt, period) <= 1e-12) && out.len() < 10_000 {
            let (lo, hi) = ((a - jt).max(-amax), (a + jt).min(amax));
            a = landing_acceleration(speed, jt, period).clamp(lo, hi.max(lo));
            speed += period * a;
            out.push(speed);
        }
        // Then the acceleration back to 0.
        while a.abs() > 1e-12 && out.len() < 10_000 {
            a -= a.signum() * a.abs().min(jt);
            speed += period * a;
            out.push(speed);
        }
        out
    }

    #[test]
    fn the_landing_acceleration_lands_at_rest() {
        for &(v, jt, t) in &[
            (0.3, 0.5, 0.01),
            (-0.3, 0.5, 0.01),
            (1e-6, 2.0, 0.05),
            (4.0, 0.01, 0.1),
        ] {
            let x = landing_acceleration(v, jt, t);
            assert!(
                (v + t * x + ramp_gain(x, jt, t)).abs() < 1e-9 * (1.0 + v.abs()),
                "{v} {jt} {t}: {x}"
            );
        }
    }

    #[test]
    fn the_braking_sequence_keeps_its_limits_and_the_room() {
        let mut seed = 0x5eed_u64;
        let mut uniform = |lo: f64, hi: f64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        };
        for _ in 0..500 {
            let (amax, jmax, period) = (
                uniform(1.0, 20.0),
                uniform(20.0, 400.0),
                uniform(0.005, 0.05),
            );
            let room = uniform(0.0, 0.5);
            let previous = uniform(-1.0, 1.0);
            let (floor, ceiling) = (previous - amax * period, previous + amax * period);
            let v = jerk_braking_speed(room, previous, amax, jmax, period, floor, ceiling);
            assert!(v >= floor && v <= ceiling);
            let commands = braking_commands(v, previous, amax, jmax, period);
            let travel: f64 = commands[1..].iter().map(|c| period * c).sum();
            // Only a bound that gave way (the floor, nothing there keeps the room) may overshoot.
            if v > floor {
                assert!(
                    travel <= room + 1e-9,
                    "{room} {previous} {amax} {jmax} {period}: {travel}"
                );
            }
            for w in commands.windows(3) {
                let jerk = (w[2] - 2.0 * w[1] + w[0]) / (period * period);
                let a = (w[2] - w[1]) / period;
                assert!(
                    a.abs() <= amax * (1.0 + 1e-9) + 1e-9,
                    "acceleration {a} > {amax}"
                );
                assert!(
                    jerk.abs() <= jmax * (1.0 + 1e-6) + 1e-6,
                    "jerk {jerk} > {jmax}"
                );
            }
        }
    }

    #[test]
    fn the_bound_is_monotone_in_the_command() {
        for &(room, previous) in &[(0.05, 0.3), (0.2, -0.5), (0.01, 0.0)] {
            let (amax, jmax, period) = (10.0, 100.0, 0.01);
            let fits = |v: f64| {
                let rest = room - period * v;
                rest >= 0.0
                    && braking_travel(
                        v,
                        (v - previous) / period,
                        amax,
                        jmax * period,
                        period,
                        rest,
                    ) <= rest
            };
            let v = jerk_braking_speed(
                room,
                previous,
                amax,
                jmax,
                period,
                previous - 0.1,
                previous + 0.1,
            );
            for k in 0..200 {
                let w = previous - 0.1 + 0.2 * k as f64 / 200.0;
                assert_eq!(
                    fits(w),
                    w <= v + 1e-10,
                    "{room} {previous}: {w} against {v}"
                );
            }
        }
    }
}
