//! Closed-form SE(2) geodesics against ODE integration, in every class.

use crate::common::{Rng, se2_ode};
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
fn cut_times_of_the_digest_table() {
    // t_cut(C2) = 2k p1(k), digest §1.3 table (5 digits).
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
        assert!(a.distance(b) < 1e-12, "{a:?} {b:?}");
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
