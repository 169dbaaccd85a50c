//! Closed forms (and the series branch) against RK4 integration of the full
//! Hamiltonian system, in every class; the dilation law; the Jacobian against
//! central finite differences.

use crate::common::*;
use hitch_engel::{Class, Covector, classify, exp_map, exp_map_jacobian};
use std::f64::consts::PI;

/// Tolerance of the comparison with the ODE (relative to the homogeneous
/// scale).
const ODE_REL: f64 = 1e-12;

fn check(l: Covector, t: f64, tol: f64) -> f64 {
    let a = exp_map(l, t).unwrap();
    let b = ode_end_point(l, t);
    let e = scaled_dist(a, b, t.max(1e-300));
    assert!(e < tol, "{l:?} t={t}: {a:?} vs ODE {b:?}: {e:e}");
    e
}

#[test]
fn every_class_against_ode() {
    let mut rng = Rng(11);
    let mut worst: Vec<(String, f64)> = Vec::new();
    let mut run = |name: &str, ls: Vec<(Covector, f64)>| {
        let mut w: f64 = 0.0;
        for (l, t) in ls {
            w = w.max(check(l, t, ODE_REL));
        }
        worst.push((name.to_string(), w));
    };
    // C1 over k, including k → 0 and k → 1 and small σt.
    let mut v = Vec::new();
    for &k in &[1e-6, 1e-3, 0.1, 0.5, 0.8, 0.9089, 0.95, 0.99, 0.999_999] {
        for _ in 0..4 {
            let sg = rng.uniform(0.5, 2.0);
            let l = c1(&mut rng, k, sg);
            for &st in &[1e-4, 0.05, 0.29, 0.31, 1.5, 4.0, 9.0] {
                v.push((l, st / l.alpha.abs().sqrt()));
            }
        }
    }
    run("C1", v);
    let mut v = Vec::new();
    for &k in &[1e-6, 1e-3, 0.05, 0.2, 0.26, 0.5, 0.9, 0.999_999] {
        for _ in 0..4 {
            let sg = rng.uniform(0.5, 2.0);
            let l = c2(&mut rng, k, sg);
            for &st in &[1e-4, 0.05, 0.31, 1.5, 4.0, 9.0] {
                let t = st / l.alpha.abs().sqrt();
                // Keep the ODE affordable: at most ~60 turns.
                if t * l.c.abs() < 400.0 {
                    v.push((l, t));
                }
            }
        }
    }
    run("C2", v);
    // C3: the separatrix exactly (θ = 0, c = ±2σ), both signs.
    let mut v = Vec::new();
    for &s in &[1.0, -1.0] {
        for &sig in &[0.7, 1.3] {
            for &th in &[0.0] {
                let c = s * 2.0 * sig * (0.5_f64 * th).cos();
                let l = Covector::new(th, c, sig * sig);
                assert_eq!(classify(l).0, Class::C3, "{l:?}");
                for &st in &[0.1, 1.0, 4.0] {
                    v.push((l, st / sig));
                }
            }
        }
    }
    run("C3", v);
    let lines = vec![
        (Covector::new(0.0, 0.0, 1.5), 2.0),
        (Covector::new(PI, 0.0, -0.5), 1.0),
        (Covector::new(PI, 0.0, 1.5), 1.2),
        (Covector::new(0.0, 0.0, -1.5), 0.7),
        (Covector::new(0.4, 0.0, 0.0), 2.0),
        (Covector::new(-2.0, 0.0, 0.0), 0.3),
    ];
    for (l, _) in &lines {
        assert!(matches!(classify(*l).0, Class::C4 | Class::C5 | Class::C7));
    }
    run("C4/C5/C7", lines);
    let mut v = Vec::new();
    for &c in &[1e-5, 0.3, 1.0, -2.5, 7.0] {
        for &t in &[0.1, 1.0, 3.0] {
            v.push((Covector::new(rng.uniform(-3.0, 3.0), c, 0.0), t));
        }
    }
    run("C6", v);
    for (n, w) in &worst {
        println!("ODE agreement {n}: worst scaled error {w:.2e}");
    }
}

/// Near the separatrix, within e^{σt} growth of the inputs' rounding.
#[test]
fn near_separatrix() {
    let mut rng = Rng(5);
    for &e in &[1e-4, 1e-8, 1e-12] {
        for _ in 0..4 {
            let k = 1.0 - e;
            let l = if rng.unit() < 0.5 {
                c1(&mut rng, k, 1.0)
            } else {
                c2(&mut rng, k, 1.0)
            };
            for &t in &[0.5, 3.0, 8.0] {
                check(l, t, ODE_REL);
            }
        }
    }
}

#[test]
fn dilation_law() {
    let mut rng = Rng(7);
    for _ in 0..200 {
        let l = Covector::new(
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
        );
        let t = rng.uniform(0.1, 3.0);
        let r = 10f64.powf(rng.uniform(-3.0, 3.0));
        let a = exp_map(Covector::new(l.theta, l.c / r, l.alpha / (r * r)), r * t).unwrap();
        let b = hitch_engel::group::dilate(exp_map(l, t).unwrap(), r);
        assert!(scaled_dist(a, b, r * t) < 1e-12, "{l:?} {t} {r}");
    }
}

#[test]
fn jacobian_against_central_differences() {
    let mut rng = Rng(3);
    let mut worst: f64 = 0.0;
    for i in 0..300 {
        let l = match i % 3 {
            0 => Covector::new(
                rng.uniform(-3.0, 3.0),
                rng.uniform(-3.0, 3.0),
                rng.uniform(-3.0, 3.0),
            ),
            1 => {
                let k = rng.uniform(0.01, 0.999);
                c1(&mut rng, k, 1.0)
            }
            _ => {
                let k = rng.uniform(0.01, 0.999);
                c2(&mut rng, k, 1.0)
            }
        };
        let t = rng.uniform(0.05, 4.0);
        let (_, jac) = exp_map_jacobian(l, t).unwrap();
        let h = 1e-6;
        let var = |j: usize, d: f64| -> [f64; 4] {
            let mut p = [l.theta, l.c, l.alpha, t];
            p[j] += d;
            exp_map(Covector::new(p[0], p[1], p[2]), p[3]).unwrap()
        };
        for (j, col) in jac.iter().enumerate() {
            let a = var(j, h);
            let b = var(j, -h);
            for k in 0..4 {
                let fd = (a[k] - b[k]) / (2.0 * h);
                let scale = 1.0 + col[k].abs() + fd.abs();
                let e = (fd - col[k]).abs() / scale;
                worst = worst.max(e);
                assert!(e < 1e-6, "{l:?} t={t} d{k}/d{j}: {} vs fd {fd}", col[k]);
            }
        }
    }
    println!("Jacobian vs central differences: worst relative difference {worst:.1e}");
}
