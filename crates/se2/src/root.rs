//! The safeguarded Newton iteration of the cut-time roots p₁ (SE(2)) and
//! p₁ᶻ (elastica): a Newton step from p, bisection of the bracket when the
//! step leaves it. Not a damped iteration (no damping, nothing refused),
//! so it is no `hitch_core::lm::damped` problem.

/// The root in the bracket (lo, hi) of f (value and derivative) from p,
/// at most 100 steps; `rising` if f < 0 left of the root (else f > 0).
pub(crate) fn bracketed_newton(
    f: impl Fn(f64) -> (f64, f64),
    (mut lo, mut hi): (f64, f64),
    mut p: f64,
    rising: bool,
) -> f64 {
    for _ in 0..100 {
        let (fv, dv) = f(p);
        if if rising { fv < 0.0 } else { fv > 0.0 } {
            lo = p;
        } else {
            hi = p;
        }
        let mut pn = p - fv / dv;
        if !(pn > lo && pn < hi) {
            pn = 0.5 * (lo + hi);
        }
        if (pn - p).abs() <= 1e-15 * p || hi - lo <= 4e-16 * hi {
            return pn;
        }
        p = pn;
    }
    p
}
