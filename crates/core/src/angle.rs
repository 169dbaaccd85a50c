//! Angle wrapping that never turns a rounding error into a full loop.
//!
//! Every crate of hitch wraps angles with these functions, so a heading
//! means the same thing everywhere: [`wrap_pi`] for headings and angle
//! differences (range `(−π, π]`), [`wrap_2pi`] for forward arc lengths on
//! the unit circle (range `[0, 2π)`).

use std::f64::consts::{PI, TAU};

/// An arc length in `[0, 2π)` within this distance of `2π` is taken as `0`:
/// an angle of `−1e-17` must not become a full loop.
pub const WRAP_TOL: f64 = 1e-12;

/// Wrap an angle to `(−π, π]`. Used for decisions and headings: a tiny
/// negative input stays a tiny negative (`wrap_pi(-1e-17) == -1e-17`).
///
/// Non-finite input gives NaN.
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    // One turn off (the common case after adding two wrapped angles): a
    // single exact-enough addition instead of a floating-point remainder.
    if a > PI && a <= 3.0 * PI {
        let r = a - TAU;
        if r > -PI && r <= PI {
            return r;
        }
    } else if a <= -PI && a > -3.0 * PI {
        let r = a + TAU;
        if r > -PI && r <= PI {
            return r;
        }
    }
    let mut r = a.rem_euclid(TAU); // [0, 2π]
    if r > PI {
        r -= TAU;
    }
    // rem_euclid can round up to exactly 2π; map to 0.
    if r <= -PI {
        r += TAU;
    }
    r
}

/// Wrap an angle to `[0, 2π)` for use as a forward arc length: values within
/// [`WRAP_TOL`] of `2π` (which is where `−1e-17` lands) map to `0`.
#[inline]
pub fn wrap_2pi(a: f64) -> f64 {
    // Up to two turns off (sums of wrapped angles): one addition of a
    // multiple of 2π (4π is exact, a power-of-two multiple of 2π) instead of
    // a floating-point remainder.
    let r = if a >= 0.0 {
        if a < TAU {
            a
        } else if a < 2.0 * TAU {
            a - TAU
        } else {
            a.rem_euclid(TAU)
        }
    } else if a >= -TAU {
        a + TAU
    } else if a >= -2.0 * TAU {
        a + 2.0 * TAU
    } else {
        a.rem_euclid(TAU)
    };
    if r >= TAU - WRAP_TOL { 0.0 } else { r }
}

/// Signed difference `a − b` wrapped to `(−π, π]`.
#[inline]
pub fn diff(a: f64, b: f64) -> f64 {
    wrap_pi(a - b)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these tests
mod tests {
    use super::*;

    #[test]
    fn tiny_negatives_stay_tiny() {
        assert_eq!(wrap_pi(-1e-17), -1e-17);
        assert_eq!(wrap_2pi(-1e-17), 0.0);
        assert_eq!(wrap_2pi(-1e-13), 0.0);
        assert_eq!(wrap_2pi(TAU), 0.0);
        assert!((wrap_2pi(-0.5) - (TAU - 0.5)).abs() < 1e-15);
    }

    #[test]
    fn fast_paths_agree_with_remainder() {
        for k in -4000..4000 {
            let a = k as f64 * 0.00731 + 1e-9 * (k % 7) as f64;
            let w = wrap_2pi(a);
            let r = a.rem_euclid(TAU);
            let r = if r >= TAU - WRAP_TOL { 0.0 } else { r };
            assert!(
                (w - r).abs() < 1e-14 || (w - r).abs() > TAU - 1e-11,
                "{a}: {w} vs {r}"
            );
            let p = wrap_pi(a);
            assert!(p > -PI && p <= PI);
            let m = (a - p) / TAU;
            assert!((m - m.round()).abs() < 1e-14, "{a}: {p}");
        }
        assert_eq!(wrap_pi(-PI), PI);
        assert_eq!(wrap_pi(3.0 * PI), PI);
        assert_eq!(wrap_2pi(-1e-300), 0.0);
    }

    #[test]
    fn pi_range() {
        assert_eq!(wrap_pi(PI), PI);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-15);
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-12);
        assert!(wrap_pi(f64::NAN).is_nan());
        for k in -50..50 {
            let a = k as f64 * 0.37;
            let w = wrap_pi(a);
            assert!(w > -PI && w <= PI);
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-12);
        }
    }
}
