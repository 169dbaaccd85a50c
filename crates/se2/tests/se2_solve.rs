//! The SE(2) inverse problem.

use hitch_se2::se2::solve;
use hitch_se2::{Pose, max_distance};

#[test]
fn known_values_and_maxwell_points() {
    let s = solve(Pose::new(0.0, 1.0, 0.0), 1.0).unwrap();
    eprintln!("(0,1,0): {} {:?}", s.distance(), s.minimizers().len());
    assert!((s.distance() - 3.340383019).abs() < 1e-8);
    assert_eq!(s.minimizers().len(), 2);
    let s = solve(Pose::new(0.5, 0.5, std::f64::consts::PI), 1.0).unwrap();
    eprintln!("(.5,.5,pi): {} {:?}", s.distance(), s.minimizers().len());
    assert!((s.distance() - 3.295078338).abs() < 1e-8);
    assert_eq!(s.minimizers().len(), 2);
}

use crate::common::{Rng, lm3, se2_ode, wrap};
use std::f64::consts::PI;

/// Shooting residual through the ODE (no closed form, no cut time).
fn shoot(target: Pose, z: [f64; 3], step: f64, tmax: f64) -> [f64; 3] {
    let (s, c) = (0.5 * z[0]).sin_cos();
    let t = z[2].clamp(0.0, tmax);
    let o = se2_ode([s, -c, 0.5 * z[1]], t, step);
    [o[0] - target.x, o[1] - target.y, wrap(o[2] - target.theta)]
}

/// The valid upper bound of `docs/math/se2-elastica.md#18-the-inverse-problem`:
/// turn + straight + turn.
fn upper_bound(q: Pose) -> f64 {
    let rho = q.x.hypot(q.y);
    let a = q.y.atan2(q.x);
    [a, a + PI]
        .iter()
        .map(|&p| wrap(p).abs() + wrap(q.theta - p).abs())
        .fold(f64::INFINITY, f64::min)
        + rho
}

/// Brute force: multi-start LM shooting over (γ₀, c₀, t) with the ODE;
/// the converged candidates are polished with a fine ODE, shortest first.
fn brute_force(q: Pose, rng: &mut Rng, starts: usize) -> Option<f64> {
    let ub = upper_bound(q);
    // Pendulum velocities up to 4 for targets of size ≥ 1; short geodesics
    // (near the origin) turn their controls faster, c ~ 1/t.
    let cmax = 4.0f64.max(4.0 / ub);
    let mut found: Vec<[f64; 3]> = Vec::new();
    for _ in 0..starts {
        let z0 = [
            rng.uniform(0.0, 4.0 * PI),
            rng.uniform(-cmax, cmax),
            rng.uniform(0.05, 1.0) * ub,
        ];
        let f = |z: [f64; 3]| shoot(q, z, 0.02, 1.5 * ub);
        let (z, res) = lm3(&f, z0, 40);
        if res < 1e-6 && z[2] <= ub * (1.0 + 1e-9) {
            found.push(z);
        }
    }
    found.sort_by(|a, b| a[2].total_cmp(&b[2]));
    for z in found.into_iter().take(4) {
        let f = |z: [f64; 3]| shoot(q, z, 1e-3, 1.5 * ub);
        let (z, res) = lm3(&f, z, 30);
        if res < 1e-10 {
            return Some(z[2]);
        }
    }
    None
}

#[test]
fn random_targets_agree_with_brute_force_and_end_on_target() {
    let mut rng = Rng(2026);
    let mut worst_len = 0.0f64;
    let mut worst_end = 0.0f64;
    let mut agree = 0;
    let n = 50;
    for i in 0..n {
        let q = Pose::new(
            rng.uniform(-2.5, 2.5),
            rng.uniform(-2.5, 2.5),
            rng.uniform(-PI, PI),
        );
        let sol = solve(q, 1.0).unwrap();
        let d = sol.distance();
        for g in sol.minimizers() {
            let o = se2_ode(g.covector().h(), g.length(), 2.5e-4);
            let e = (o[0] - q.x)
                .abs()
                .max((o[1] - q.y).abs())
                .max(wrap(o[2] - q.theta).abs());
            worst_end = worst_end.max(e);
            assert!(e < 1e-9, "{q:?}: ODE end off by {e:e}");
        }
        let b = brute_force(q, &mut rng, 120)
            .unwrap_or_else(|| panic!("{i}: brute force found no path to {q:?}"));
        let dev = d - b;
        eprintln!(
            "{i:2} {q:?}: solver {d:.10} brute {b:.10} dev {dev:.2e} class {:?} n {}",
            sol.best().class(),
            sol.minimizers().len()
        );
        assert!(dev < 1e-7, "{q:?}: the brute force is shorter: {d} vs {b}");
        if dev.abs() < 1e-7 {
            agree += 1;
        }
        worst_len = worst_len.max(dev.abs());
    }
    eprintln!(
        "brute force: {agree}/{n} agree, max |Δd| {worst_len:.2e}, max ODE end error {worst_end:.2e}"
    );
    assert_eq!(agree, n);
}

/// Near the origin the exponential map degenerates (t → 0) and the solver
/// uses the Heisenberg seed: 12 targets with |x|, |y| ≤ 0.05 (θ small for
/// half of them, the nilpotent regime) against the brute force.
#[test]
fn targets_near_the_origin_agree_with_brute_force() {
    let mut rng = Rng(77);
    for i in 0..12 {
        let r = if i % 2 == 0 { 0.05 } else { 0.01 };
        let th = if i < 6 { 0.6 } else { PI };
        let q = Pose::new(rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-th, th));
        let sol = solve(q, 1.0).unwrap();
        for g in sol.minimizers() {
            let o = se2_ode(g.covector().h(), g.length(), 2.5e-4);
            let e = (o[0] - q.x)
                .abs()
                .max((o[1] - q.y).abs())
                .max(wrap(o[2] - q.theta).abs());
            assert!(e < 1e-9, "{q:?}: ODE end off by {e:e}");
        }
        let b = brute_force(q, &mut rng, 150)
            .unwrap_or_else(|| panic!("{i}: brute force found no path to {q:?}"));
        let d = sol.distance();
        eprintln!("near origin {i:2} {q:?}: solver {d:.12} brute {b:.12}");
        assert!(
            (d - b).abs() < 1e-7 * (1.0 + b),
            "{q:?}: {d} vs brute force {b}"
        );
    }
}

#[test]
fn weight_alpha_is_a_dilation_of_the_plane() {
    for &(x, y, th, a) in &[
        (1.0, 0.5, 0.3, 2.0),
        (-0.4, 1.2, -2.0, 0.5),
        (0.0, 1.0, 0.0, 3.0),
    ] {
        let q = Pose::new(x, y, th);
        let s = solve(q, a).unwrap();
        let u = solve(Pose::new(x / a, y / a, th), 1.0).unwrap();
        assert!((s.distance() - a * u.distance()).abs() < 1e-12 * s.distance());
        for g in s.minimizers() {
            assert!(max_distance(g.end(), q) < 1e-9);
            // u₁² + α²u₂² = 1 along the path.
            for f in [0.1, 0.5, 0.9] {
                let (u1, u2) = g.controls_at(f * g.length());
                assert!((u1 * u1 + a * a * u2 * u2 - 1.0).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn special_targets_and_cut_locus() {
    // Rotation in place: d = |θ|, two minimisers at θ = π.
    let s = solve(Pose::new(0.0, 0.0, 1.0), 1.0).unwrap();
    assert!((s.distance() - 1.0).abs() < 1e-15 && s.minimizers().len() == 1);
    let s = solve(Pose::new(0.0, 0.0, PI), 1.0).unwrap();
    assert_eq!(s.minimizers().len(), 2);
    // Straight line.
    let s = solve(Pose::new(-2.0, 0.0, 0.0), 1.0).unwrap();
    assert!((s.distance() - 2.0).abs() < 1e-15);
    // θ = π targets are on the cut locus (C1 at t = 2K): two minimisers.
    let mut rng = Rng(99);
    for _ in 0..5 {
        let q = Pose::new(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), PI);
        let s = solve(q, 1.0).unwrap();
        assert_eq!(s.minimizers().len(), 2, "{q:?}");
        for g in s.minimizers() {
            assert!(max_distance(g.end(), q) < 1e-9);
            assert!((g.length() - s.distance()).abs() < 1e-9);
        }
    }
    // Identity.
    assert_eq!(
        solve(Pose::new(0.0, 0.0, 0.0), 1.0).unwrap().distance(),
        0.0
    );
}

#[test]
fn solve_bad_input_is_an_error() {
    assert!(solve(Pose::new(f64::NAN, 0.0, 0.0), 1.0).is_err());
    assert!(solve(Pose::new(0.0, f64::INFINITY, 0.0), 1.0).is_err());
    assert!(solve(Pose::new(1.0, 0.0, 0.0), 0.0).is_err());
    assert!(solve(Pose::new(1.0, 0.0, 0.0), -1.0).is_err());
    assert!(solve(Pose::new(1.0, 0.0, 0.0), f64::NAN).is_err());
    assert!(solve(Pose::new(1e300, 1e300, 0.0), 1e-300).is_err());
}
