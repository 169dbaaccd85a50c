//! Special targets and errors: bad input, the origin, the figure-eight
//! points (0, 0, 0, v), dilation invariance, the plane z = v = 0.

use crate::common::*;
use hitch_elliptic::{ellip_e_mc, ellip_k_mc};
use hitch_engel::{EngelError, Multiplicity, k0, solve, solve_all};

#[test]
fn bad_input_is_a_typed_error() {
    for q in [
        [f64::NAN, 0.0, 0.0, 0.0],
        [0.0, f64::INFINITY, 0.0, 1.0],
        [0.0, 0.0, 0.0, f64::NEG_INFINITY],
    ] {
        assert!(
            matches!(solve(q), Err(EngelError::NonFiniteTarget { .. })),
            "{q:?}"
        );
    }
    assert!(matches!(
        hitch_engel::exp_map(hitch_engel::Covector::new(0.0, 1.0, 1.0), -1.0),
        Err(EngelError::InvalidTime { .. })
    ));
    assert!(hitch_engel::exp_map(hitch_engel::Covector::new(f64::NAN, 1.0, 1.0), 1.0).is_err());
}

#[test]
fn origin_has_length_zero() {
    let g = solve([0.0; 4]).unwrap();
    assert_eq!(g.length(), 0.0);
    assert_eq!(g.point_at(0.0), [0.0; 4]);
}

#[test]
fn figure_eight_points() {
    let (_, mc) = k0();
    let (kk, e) = (ellip_k_mc(mc), ellip_e_mc(mc));
    for &v in &[0.7, -0.7, 3.0, -12.5, 0.05, 1e-9, 1e9] {
        let g = solve([0.0, 0.0, 0.0, v]).unwrap();
        let expect = 4.0 * kk * (3.0 * f64::abs(v) / (8.0 * e)).cbrt();
        assert!(
            (g.length() / expect - 1.0).abs() < 1e-13,
            "v={v}: {} vs {expect}",
            g.length()
        );
        assert_eq!(g.certificate().multiplicity, Multiplicity::Continuum);
        assert!(
            g.certificate().residual < 1e-12,
            "v={v}: residual {}",
            g.certificate().residual
        );
        assert!((g.certificate().t_over_tcut - 1.0).abs() < 1e-12);
    }
}

#[test]
fn dilation_invariance_of_the_distance() {
    let q = [0.4, -0.3, 0.25, 0.1];
    let l = solve(q).unwrap().length();
    for s in [1e-6, 1e-3, 10.0, 1e5] {
        let g = solve(hitch_engel::group::dilate(q, s)).unwrap();
        assert!((g.length() / (s * l) - 1.0).abs() < 1e-10, "s={s}");
    }
}

#[test]
fn plane_z_v_zero_and_axes() {
    // Points of the plane z = v = 0 and the x axis (a straight line).
    let g = solve([1.5, 0.0, 0.0, 0.0]).unwrap();
    assert!(
        (g.length() - 1.5).abs() < 1e-12,
        "line along x: {}",
        g.length()
    );
    let mut rng = Rng(17);
    for _ in 0..10 {
        let q = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), 0.0, 0.0];
        let all = solve_all(q).unwrap();
        for g in &all {
            assert!(
                g.certificate().residual < 1e-9,
                "{q:?}: {:?}",
                g.certificate()
            );
            let end = integrate_controls(&|s| g.controls_at(s), g.length(), 20_000);
            assert!(scaled_dist(end, q, g.length()) < 1e-8);
            assert!((g.length() - all[0].length()).abs() < 1e-9 * g.length());
        }
    }
}

/// The seed paper's reparking controls (cont1)–(cont2) with σ from (sigma),
/// reversed in time (û(t) = −u(t_cut − t)), steer 0 → (0, 0, 0, v₁) in the
/// time 4K(k₀)/|σ| that the solver returns (`docs/math/engel.md#figure-eight-points`).
#[test]
fn seed_figure_eight_controls_agree_with_the_solver() {
    let (k0, mc) = k0();
    let (kk, e) = (ellip_k_mc(mc), ellip_e_mc(mc));
    let mut rng = Rng(8);
    for &v1 in &[0.7, -3.0, 12.5] {
        let sigma = (8.0 * e / (3.0 * f64::abs(v1))).cbrt() * f64::signum(v1);
        let tcut = 4.0 * kk / sigma.abs();
        let phi = rng.uniform(0.0, tcut);
        let uhat = |t: f64| -> (f64, f64) {
            let (sn, _, dn) =
                hitch_elliptic::jacobi_sn_cn_dn_mc(sigma.abs() * (phi + tcut - t), mc);
            (
                sigma.signum() * 2.0 * k0 * sn * dn,
                -sigma.signum() * (2.0 * dn * dn - 1.0),
            )
        };
        let u = |t: f64| {
            let (a, b) = uhat(tcut - t);
            (-a, -b)
        };
        let end = integrate_controls(&u, tcut, 40_000);
        assert!(
            scaled_dist(end, [0.0, 0.0, 0.0, v1], tcut) < 1e-9,
            "v1={v1}: {end:?}"
        );
        let g = solve([0.0, 0.0, 0.0, v1]).unwrap();
        assert!((g.length() / tcut - 1.0).abs() < 1e-13);
    }
}

/// No panic on extreme inputs (errors are allowed, panics are not).
#[test]
fn extreme_inputs_do_not_panic() {
    let vals = [
        0.0,
        -0.0,
        1e-300,
        -1e-300,
        5e-324,
        1e-150,
        1.0,
        -2.5,
        1e150,
        1e300,
        -1e300,
        f64::MAX,
        f64::MIN_POSITIVE,
    ];
    let mut rng = Rng(3);
    for _ in 0..60 {
        let pick = |r: &mut Rng| vals[(r.next_u64() % vals.len() as u64) as usize];
        let q = [
            pick(&mut rng),
            pick(&mut rng),
            pick(&mut rng),
            pick(&mut rng),
        ];
        if let Ok(g) = solve(q) {
            assert!(g.length().is_finite() && g.length() >= 0.0, "{q:?}");
            let _ = g.point_at(0.5 * g.length());
            let _ = g.controls_at(0.5 * g.length());
        }
    }
    for l in [
        hitch_engel::Covector::new(1e300, 1e300, -1e300),
        hitch_engel::Covector::new(0.0, 1e-300, 1e300),
        hitch_engel::Covector::new(3.0, -1e200, 1e-200),
    ] {
        let _ = hitch_engel::exp_map(l, 1.0);
        let _ = hitch_engel::exp_map_jacobian(l, 1e10);
        let _ = hitch_engel::cut_time(l);
    }
}
