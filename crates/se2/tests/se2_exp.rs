//! Closed-form SE(2) geodesics against ODE integration, in every class.

use crate::common::{Rng, se2_ode};
use hitch_se2::max_distance;
use hitch_se2::se2::{Class, Covector, cut_time, exp_map};

/// Max relative deviation of the closed form from the ODE over the given
/// times, relative to max(1, |q|).
fn deviation(cv: Covector, times: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for &t in times {
        let g = exp_map(cv, t).unwrap();
        let p = g.point_at(t);
        let (u1, u2) = g.controls_at(t);
        let o = se2_ode(cv.h(), t, 2.5e-4);
        let scale = 1.0f64.max(p.x.abs()).max(p.y.abs()).max(p.theta.abs());
        for (a, b) in [
            (p.x, o[0]),
            (p.y, o[1]),
            (p.theta, o[2]),
            (u1, o[3]),
            (u2, o[4]),
        ] {
            worst = worst.max((a - b).abs() / scale);
        }
    }
    worst
}

fn random_cv(rng: &mut Rng, class: Class) -> Covector {
    let g = rng.uniform(0.0, 4.0 * std::f64::consts::PI);
    let cg = (0.5 * g).cos().abs();
    let s = rng.sign();
    let c = match class {
        Class::Oscillation => 2.0 * cg * rng.uniform(0.0, 0.999),
        Class::Rotation => 2.0 * (cg + rng.uniform(0.001, 2.0)),
        Class::Separatrix => 2.0 * cg,
        _ => unreachable!(),
    };
    Covector::from_pendulum(g, s * c).unwrap()
}

#[test]
fn closed_forms_match_ode_in_every_class() {
    let mut rng = Rng(11);
    for class in [Class::Oscillation, Class::Rotation, Class::Separatrix] {
        let mut worst = 0.0f64;
        for _ in 0..12 {
            let cv = random_cv(&mut rng, class);
            assert_eq!(cv.class(), class, "{cv:?}");
            let tc = cut_time(cv).min(6.0);
            worst = worst.max(deviation(cv, &[0.3, 1.7, tc, 1.5 * tc]));
        }
        eprintln!("{class:?}: max relative deviation from the ODE {worst:.2e}");
        assert!(worst < 1e-12, "{class:?}: {worst:e}");
    }
    // C4, C5 exactly.
    for h in [
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
    ] {
        let cv = Covector::new(h[0], h[1], h[2]).unwrap();
        assert!(matches!(cv.class(), Class::RotationInPlace | Class::Line));
        let d = deviation(cv, &[0.5, 3.0]);
        assert!(d < 1e-12, "{h:?}: {d:e}");
    }
}

#[test]
fn stable_near_rotation_in_place_and_separatrix() {
    // k → 0 (near C4) and k → 1 (near C3) in C1 and C2.
    for eps in [1e-3, 1e-6, 1e-9, 1e-12] {
        for &(h1, h2, h3) in &[
            (eps, -1.0, 0.5 * eps),         // C1, k ≈ 1.1 eps
            (0.6, -0.8, 0.8 * (1.0 - eps)), // C1 near the separatrix
            (0.6, -0.8, 0.8 * (1.0 + eps)), // C2 near the separatrix
        ] {
            let cv = Covector::new(h1, h2, h3).unwrap();
            let d = deviation(cv, &[0.7, 2.5]);
            assert!(d < 1e-12, "{h1} {h2} {h3}: {d:e}");
        }
    }
}

#[test]
fn cut_times_of_the_table() {
    // t_cut(C2) = 2k p1(k) (docs/math/se2-elastica.md#14-cut-time), 5 digits.
    for (k, want) in [
        (0.4, 2.41368),
        (0.6, 3.46963),
        (0.8, 4.53843),
        (0.95, 5.95593),
        (0.99, 7.41211),
    ] {
        // A C2 covector with modulus k: r = 1/k, h1 = 0, |h3| = r.
        let cv = Covector::new(0.0, -1.0, 1.0 / k).unwrap();
        assert_eq!(cv.class(), Class::Rotation);
        let tc = cut_time(cv);
        assert!((tc - want).abs() < 2e-5, "k = {k}: {tc}");
    }
    // C1: 2K; C4: π; C3/C5: ∞.
    let cv = Covector::new(0.0, -1.0, 0.5).unwrap();
    let k = 0.5f64;
    let kk = hitch_elliptic::ellip_k(k * k);
    assert!((cut_time(cv) - 2.0 * kk).abs() < 1e-14);
    assert_eq!(
        cut_time(Covector::new(0.0, 1.0, 0.0).unwrap()),
        std::f64::consts::PI
    );
    assert!(cut_time(Covector::new(1.0, 0.0, 0.0).unwrap()).is_infinite());
    assert!(cut_time(Covector::from_pendulum(1.0, 2.0 * 0.5f64.cos()).unwrap()).is_infinite());
}

#[test]
fn maxwell_pairs_at_the_cut_time() {
    // C1: λ and λ' = (h1, −h2, h3) meet at t = 2K (θ = ±π).
    let mut rng = Rng(5);
    for _ in 0..10 {
        let cv = random_cv(&mut rng, Class::Oscillation);
        let [h1, h2, h3] = cv.h();
        let tw = Covector::new(h1, -h2, h3).unwrap();
        let tc = cut_time(cv);
        assert!((cut_time(tw) - tc).abs() < 1e-13);
        let (a, b) = (
            exp_map(cv, tc).unwrap().end(),
            exp_map(tw, tc).unwrap().end(),
        );
        assert!(max_distance(a, b) < 1e-12, "{a:?} {b:?}");
        assert!((a.theta.abs() - std::f64::consts::PI).abs() < 1e-12);
        // The ODE agrees on both.
        let (oa, ob) = (se2_ode(cv.h(), tc, 2.5e-4), se2_ode(tw.h(), tc, 2.5e-4));
        assert!((oa[0] - ob[0]).abs() < 1e-11 && (oa[1] - ob[1]).abs() < 1e-11);
    }
}

#[test]
fn cusps_are_sign_changes_of_u1() {
    let mut rng = Rng(8);
    for class in [Class::Oscillation, Class::Rotation, Class::Separatrix] {
        for _ in 0..10 {
            let cv = random_cv(&mut rng, class);
            let t = cut_time(cv).min(8.0);
            let g = exp_map(cv, t).unwrap();
            let cusps = g.cusps();
            // Count sign changes on a fine grid.
            let n = 4000;
            let mut changes = 0;
            let mut prev = g.controls_at(1e-9).0;
            for i in 1..=n {
                let u = g.controls_at(t * i as f64 / n as f64 - 1e-9).0;
                if u * prev < 0.0 {
                    changes += 1;
                }
                prev = u;
            }
            assert_eq!(changes, cusps.len(), "{class:?} {cv:?} {cusps:?}");
            for s in cusps {
                assert!(g.controls_at(s).0.abs() < 1e-9);
            }
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    assert!(Covector::new(f64::NAN, 1.0, 0.0).is_err());
    assert!(Covector::new(0.0, 0.0, 1.0).is_err());
    assert!(Covector::from_pendulum(f64::INFINITY, 0.0).is_err());
    let cv = Covector::new(0.3, -0.7, 0.2).unwrap();
    assert!(exp_map(cv, -1.0).is_err());
    assert!(exp_map(cv, f64::NAN).is_err());
}

/// J(t) = det ∂(x, y, θ)/∂(γ₀, c₀, t) of the exponential map (central
/// differences of the closed form in the pendulum coordinates), scaled by
/// the column norms so that its sign is well defined.
fn jacobian_det(g0: f64, c0: f64, t: f64) -> f64 {
    let end = |g: f64, c: f64, s: f64| {
        let p = exp_map(Covector::from_pendulum(g, c).unwrap(), s)
            .unwrap()
            .point_at(s);
        [p.x, p.y, p.theta]
    };
    let h = 1e-6;
    let col = |a: [f64; 3], b: [f64; 3]| {
        [
            (a[0] - b[0]) / (2.0 * h),
            (a[1] - b[1]) / (2.0 * h),
            (a[2] - b[2]) / (2.0 * h),
        ]
    };
    let j = [
        col(end(g0 + h, c0, t), end(g0 - h, c0, t)),
        col(end(g0, c0 + h, t), end(g0, c0 - h, t)),
        col(end(g0, c0, t + h), end(g0, c0, t - h)),
    ];
    let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
        - j[1][0] * (j[0][1] * j[2][2] - j[0][2] * j[2][1])
        + j[2][0] * (j[0][1] * j[1][2] - j[0][2] * j[1][1]);
    let n: f64 = j
        .iter()
        .map(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt())
        .product();
    det / n
}

/// `docs/math/se2-elastica.md#16-conjugate-points` (variational equations): in C2 the first conjugate time, the
/// first sign change of J(t), lies in (t_cut, 4kK]; in C1 there is none up
/// to 9K. Every geodesic is optimal up to its cut time, so t_conj ≥ t_cut.
#[test]
fn conjugate_time_is_not_before_the_cut_time() {
    let mut rng = Rng(19);
    for class in [Class::Rotation, Class::Oscillation] {
        for _ in 0..6 {
            let cv = random_cv(&mut rng, class);
            let (g0, c0) = (cv.gamma(), cv.c());
            let tc = cut_time(cv);
            let g = exp_map(cv, 1.0).unwrap();
            let k = g.modulus().unwrap();
            let kk = hitch_elliptic::ellip_k(k * k);
            let t_end = if class == Class::Rotation {
                4.0 * k * kk * 1.02
            } else {
                9.0 * kk
            };
            let n = 400;
            let t0 = 0.05 * tc.min(t_end);
            let s0 = jacobian_det(g0, c0, t0).signum();
            let mut t_conj = None;
            for i in 1..=n {
                let t = t0 + (t_end - t0) * i as f64 / n as f64;
                let d = jacobian_det(g0, c0, t);
                if d.signum() != s0 && d.abs() > 1e-9 {
                    t_conj = Some(t);
                    break;
                }
            }
            eprintln!(
                "{class:?} k {k:.4}: t_cut {tc:.6} t_conj {t_conj:?} (4kK = {:.6})",
                4.0 * k * kk
            );
            match class {
                Class::Rotation => {
                    let t = t_conj.expect("C2 has a conjugate point before 4kK");
                    assert!(t >= tc * (1.0 - 1e-9), "conjugate {t} before the cut {tc}");
                }
                _ => assert_eq!(t_conj, None, "C1 has no conjugate point up to 9K"),
            }
        }
    }
}

/// At the C2 cut time the end point lies on the Maxwell stratum
/// R₂ = x cos(θ/2) + y sin(θ/2) = 0
/// (`docs/math/se2-elastica.md#15-maxwell-points-and-the-cut-locus`), and the solver finds two
/// minimisers of length t_cut ending there (the Maxwell pair), both
/// confirmed by the ODE.
#[test]
fn c2_cut_points_are_maxwell_points_with_r2_zero() {
    let mut rng = Rng(23);
    let mut done = 0;
    while done < 6 {
        let cv = random_cv(&mut rng, Class::Rotation);
        let tc = cut_time(cv);
        if tc.is_nan() || tc >= 10.0 {
            continue;
        }
        let q = exp_map(cv, tc).unwrap().end();
        let r2 = q.x * (0.5 * q.theta).cos() + q.y * (0.5 * q.theta).sin();
        assert!(
            r2.abs() < 1e-10 * (1.0 + q.x.abs() + q.y.abs()),
            "R2 = {r2:e} at {q:?}"
        );
        let sol = hitch_se2::se2::solve(q, 1.0).unwrap();
        eprintln!(
            "C2 cut {tc:.9}: R2 {r2:.1e}, solver d {:.9}, {} minimisers",
            sol.distance(),
            sol.minimizers().len()
        );
        assert!(
            (sol.distance() - tc).abs() < 1e-8 * (1.0 + tc),
            "d {} vs t_cut {tc}",
            sol.distance()
        );
        assert!(sol.minimizers().len() >= 2, "{q:?}: one minimiser only");
        for g in sol.minimizers() {
            let o = se2_ode(g.covector().h(), g.length(), 2.5e-4);
            let e = (o[0] - q.x)
                .abs()
                .max((o[1] - q.y).abs())
                .max(hitch_se2::wrap_pi(o[2] - q.theta).abs());
            assert!(e < 1e-9, "ODE end off by {e:e}");
        }
        let (a, b) = (
            sol.minimizers()[0].covector().h(),
            sol.minimizers()[1].covector().h(),
        );
        assert!(
            a.iter().zip(b).any(|(u, v)| (u - v).abs() > 1e-6),
            "the pair is one geodesic"
        );
        done += 1;
    }
}
