//! Round trips solve(Exp(λ, t)) for t < t_cut, over the hard regions.

use crate::common::*;
use hitch_engel::{Covector, cut_time, exp_map, solve};

/// Tolerance of the round trips: relative length error.
const ROUND_TRIP_LENGTH: f64 = 1e-9;

/// Draw a case of the given region (`common::round_trip_case` without its
/// label).
pub fn case(rng: &mut Rng, region: usize) -> (Covector, f64) {
    let (l, t, _) = round_trip_case(rng, region);
    (l, t)
}

/// Within ε < 0.3 of the abnormal lines (0, ±T, 0, ±T³/6) at the scale of
/// the homogeneous norm (computed here independently of the crate).
pub fn near_abnormal_line(q: [f64; 4]) -> bool {
    let [x, y, z, v] = q;
    let n = (x.powi(4) + y.powi(4) + z * z + v.abs().powf(4.0 / 3.0)).powf(0.25);
    let (x, y, z, v) = (x / n, y / n, z / (n * n), v / (n * n * n));
    let eps = x.abs().max(z.abs() / y.abs().max(1e-300));
    eps < 0.3 && y.abs() > 0.5 && (v - y.powi(3) / 6.0).abs() < 0.2
}

/// Success of one round trip (the only definition used): `solve`
/// returns Ok, |ℓ − t|/t ≤ 1e-9, and (checked on every 6th case, all
/// classes and regions) the returned controls, integrated by RK4 +
/// Richardson here, reach q within 1e-9 in the scaled distance. A returned
/// length shorter than t would contradict the optimality of Exp on
/// [0, t_cut] (t < t_cut by construction) and counts as a failure — there
/// is no tolerance for "a shorter geodesic was found".
#[test]
fn round_trips() {
    let mut rng = Rng(2024);
    let per_region = 440;
    let mut worst_len: f64 = 0.0;
    let mut worst_ctrl: f64 = 0.0;
    let mut worst_ctrl_near: f64 = 0.0;
    let mut n = 0;
    let mut n_ctrl = 0;
    let mut fails: Vec<String> = Vec::new();
    let mut n_all = 0usize;
    let (mut near_ok, mut near_total) = (0usize, 0usize);
    for region in 0..5 {
        for _ in 0..per_region {
            let (l, t) = case(&mut rng, region);
            let tc = cut_time(l);
            assert!(t < tc * (1.0 + 1e-12), "{l:?} {t} {tc}");
            let q = exp_map(l, t).unwrap();
            let near = near_abnormal_line(q);
            n_all += 1;
            near_total += usize::from(near);
            let g = match solve(q) {
                Ok(g) if (g.length() - t).abs() / t < ROUND_TRIP_LENGTH => g,
                Ok(g) => {
                    fails.push(format!(
                        "region {region} {l:?} t {t} t/tc={}: length {} {:?}",
                        t / tc,
                        g.length(),
                        g.certificate()
                    ));
                    continue;
                }
                Err(e) => {
                    fails.push(format!(
                        "region {region} {l:?} t {t} (t/tc={}): {e}",
                        t / tc
                    ));
                    continue;
                }
            };
            near_ok += usize::from(near);
            let rel = (g.length() - t).abs() / t;
            worst_len = worst_len.max(rel);
            // Controls integrated independently (every 6th case).
            if n % 6 == 0 {
                let lam = g.covector();
                let rate = 1.0 + lam.c.abs() * t + lam.alpha.abs().sqrt() * t;
                let m = ((150.0 * rate) as usize).clamp(400, 60_000);
                let end = integrate_controls_richardson(&|s| g.controls_at(s), g.length(), m);
                let e = scaled_dist(end, q, t);
                assert!(e < 1e-9, "controls miss by {e:e}: {l:?} {t}");
                worst_ctrl = worst_ctrl.max(e);
                if near {
                    worst_ctrl_near = worst_ctrl_near.max(e);
                }
                n_ctrl += 1;
            }
            n += 1;
        }
    }
    for f in &fails {
        println!("FAIL {f}");
    }
    println!("near the abnormal lines (ε < 0.3): {near_ok}/{near_total}; all: {n}/{n_all}");
    println!(
        "worst relative length error {worst_len:.2e}; controls checked on {n_ctrl} cases, worst end error {worst_ctrl:.2e} (near the lines {worst_ctrl_near:.2e})"
    );
    assert!(
        fails.is_empty(),
        "{} of {n_all} round trips failed",
        fails.len()
    );
}
