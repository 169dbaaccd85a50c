//! Independent brute force for the elastica boundary value problem
//! (shared by the tests and `hitch-probe se2 elastica_brute`, which writes
//! `tests/data/elastica_brute.csv`).
//!
//! Multi-start Levenberg–Marquardt over the extremal's elliptic coordinates
//! z = (w, φ₀, ln σ), w = ln(m/m_c), evaluated in closed form through the
//! public [`Elastica::from_elliptic`] (itself checked against the ODE in
//! `elastica::closed_forms_match_ode_in_every_class`). It uses **no Maxwell
//! bound, no conjugate-point test, no seed table**: every converged extremal
//! reaches the target, so the least energy found is an upper bound of the
//! optimum, and the solver must never be above it. Starts:
//! * half "generic": the class C1, C2₊ or C2₋ at random, w ∈ (−8, 14),
//!   φ₀ over a whole period, phase run up to three periods (C1: 12K, C2: 6K),
//!   far beyond any Maxwell bound;
//! * half (three quarters if |q| > 0.9) "near the separatrix", for targets
//!   close to the reachable circle |q| → 1, where the extremal is a bend, a
//!   straight run near the saddle of the pendulum and a bend, loops of size
//!   1/σ: start and end phases jK + u, (j + n)K + u′ (u, u′ ∈ (−3, 3),
//!   n = 1…4 quarter periods), Δφ = D/(1 − |q|) for a length deficit
//!   D ∈ (0.05, 8) of the bends, and m_c ≈ 16e^{−2K} from the K so fixed.
//!
//! Runs with σ > 700 are discarded (absurd loops of size 1e-3).

use super::common::{Rng, lm3, wrap};
use hitch_se2::Pose;
use hitch_se2::elastica::{Class, Elastica};
use std::f64::consts::PI;

/// (class, sign) of a brute-force domain.
const DOMS: [(Class, f64); 3] = [
    (Class::Inflectional, 1.0),
    (Class::NonInflectional, 1.0),
    (Class::NonInflectional, -1.0),
];

fn mc_of(w: f64) -> f64 {
    1.0 / (1.0 + w.exp())
}

fn curve(d: usize, z: [f64; 3]) -> Option<Elastica> {
    let (class, s2) = DOMS[d];
    Elastica::from_elliptic(class, s2, mc_of(z[0]), z[1], z[2].exp(), 1.0).ok()
}

/// The least energy of the extremals of length 1 reaching q found from
/// `starts` random starts, with the number of converged runs.
pub(crate) fn brute_force(q: Pose, rng: &mut Rng, starts: usize) -> Option<(f64, usize)> {
    let rho = q.x.hypot(q.y);
    let w_hi = (2.0 * 10.0 / (1.0 - rho) + 10.0).min(600.0);
    let mut best: Option<f64> = None;
    let mut hits = 0;
    for i in 0..starts {
        let d = (rng.next_u64() % 3) as usize;
        let c2 = d > 0;
        let generic = if rho > 0.9 {
            i % 4 == 0
        } else {
            i % 2 == 0 || rho < 0.5
        };
        let (w, phi0, dphi) = if generic {
            let w = rng.uniform(-8.0, 14.0);
            let kk = hitch_elliptic::ellip_k_mc(mc_of(w));
            let span = if c2 { 6.0 } else { 12.0 };
            (w, rng.uniform(0.0, 4.0 * kk), rng.uniform(0.01, span * kk))
        } else {
            // Bends of total length deficit D/σ ∈ (0.05, 8)/σ at the loop
            // centres jK + u, joined by a straight run near the saddle.
            let j0 = (rng.next_u64() % 4) as f64;
            let n = (1 + rng.next_u64() % 4) as f64;
            let (u0, u1) = (rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
            let dphi = rng.uniform(0.05, 8.0) / (1.0 - rho);
            let kk = ((dphi + u0 - u1) / n).max(2.0);
            let w = (2.0 * kk - 16f64.ln()).min(w_hi);
            let kk = hitch_elliptic::ellip_k_mc(mc_of(w));
            let phi0 = j0 * kk + u0;
            let phi1 = (j0 + n) * kk + u1;
            (w, phi0, (phi1 - phi0).max(0.01))
        };
        // σ = Δφ (C1), kΔφ (C2) for the unit length.
        let k = (1.0 - mc_of(w)).sqrt();
        let sigma = if c2 { k * dphi } else { dphi };
        let f = |z: [f64; 3]| {
            curve(d, z).map_or([1e3; 3], |e| {
                let p = e.point_at(1.0);
                [p.x - q.x, p.y - q.y, wrap(p.theta - q.theta)]
            })
        };
        let (z, res) = lm3(&f, [w, phi0, sigma.ln()], 40);
        if res < 1e-10
            && let Some(e) = curve(d, z)
        {
            let en = e.energy();
            if en.is_finite() && z[2] < 700f64.ln() {
                hits += 1;
                best = Some(best.map_or(en, |b: f64| b.min(en)));
            }
        }
    }
    best.map(|b| (b, hits))
}

/// Seeded targets over the whole reachable disc: `n` targets with |q|
/// uniform in the area of the disc of radius `r_hi`, or (`annulus`) uniform
/// in |q| ∈ (r_lo, r_hi).
pub(crate) fn targets(rng: &mut Rng, n: usize, r_lo: f64, r_hi: f64) -> Vec<Pose> {
    (0..n)
        .map(|_| {
            let rho = r_lo + (r_hi - r_lo) * rng.uniform(0.0, 1.0f64).sqrt();
            let a = rng.uniform(-PI, PI);
            Pose::new(rho * a.cos(), rho * a.sin(), rng.uniform(-PI, PI))
        })
        .collect()
}
