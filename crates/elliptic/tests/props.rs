//! Property tests: identities, periodicity, inverses, derivatives against
//! central finite differences.

use hitch_elliptic::*;
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;

/// |sn² + cn² − 1| with a single rounding, so that it measures sn and cn.
fn pyth(s: f64, c: f64) -> f64 {
    s.mul_add(s, c.mul_add(c, -1.0)).abs()
}

proptest! {
    // A fixed seed and no failure file: every run checks the same 2,000
    // cases and writes nothing (new cases are explored by changing the
    // seed; past failures are the explicit cases of `recorded_regressions`).
    #![proptest_config(ProptestConfig {
        cases: 2000,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_212),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn pythagoras_and_bounds(u in -50.0f64..50.0, m in 0.0f64..1.0) {
        check_pythagoras_and_bounds(u, m)?;
    }

    #[test]
    fn near_one_invariants(u in -60.0f64..60.0, e in 2.0f64..16.0) {
        check_near_one_invariants(u, e)?;
    }

    #[test]
    fn addition_formula(u in -5.0f64..5.0, v in -5.0f64..5.0, m in 0.0f64..0.99) {
        check_addition_formula(u, v, m)?;
    }

    #[test]
    fn periodicity(u in -5.0f64..5.0, m in 0.0f64..0.999) {
        let k = ellip_k(m);
        let (s0, c0, d0) = jacobi_sn_cn_dn(u, m);
        let (s1, c1, d1) = jacobi_sn_cn_dn(u + 2.0 * k, m);
        let tol = 32.0 * EPS * (1.0 + u.abs() + k);
        prop_assert!((s1 + s0).abs() < tol && (c1 + c0).abs() < tol && (d1 - d0).abs() < tol);
        let e = ellip_e(m);
        prop_assert!((jacobi_epsilon(u + 2.0 * k, m) - jacobi_epsilon(u, m) - 2.0 * e).abs() < tol * 4.0);
        prop_assert!((jacobi_am(u + 2.0 * k, m) - jacobi_am(u, m) - std::f64::consts::PI).abs() < tol * 4.0);
    }

    #[test]
    fn inverses(phi in -6.0f64..6.0, m in 0.0f64..0.9999) {
        // sn(F(φ|m)|m) = sin φ, am(F(φ)) = φ, E⁻¹(E(φ)) = φ.
        let u = ellip_f(phi, m);
        let (s, c, _) = jacobi_sn_cn_dn(u, m);
        prop_assert!((s - phi.sin()).abs() < 16.0 * EPS * (1.0 + u.abs()));
        prop_assert!((c - phi.cos()).abs() < 16.0 * EPS * (1.0 + u.abs()));
        prop_assert!((jacobi_am(u, m) - phi).abs() < 16.0 * EPS * (1.0 + phi.abs()));
        let e = ellip_e_inc(phi, m);
        prop_assert!((ellip_e_inc_inv(e, m) - phi).abs() < 16.0 * EPS * (1.0 + phi.abs()) / (1.0 - m).sqrt());
        // epsilon = E(am u).
        prop_assert!((jacobi_epsilon(u, m) - e).abs() < 32.0 * EPS * (1.0 + e.abs()));
    }

    #[test]
    fn zeta_relations(u in -6.0f64..6.0, m in 0.001f64..0.999) {
        let z = jacobi_zeta(u, m);
        let direct = jacobi_epsilon(u, m) - ellip_e(m) / ellip_k(m) * u;
        prop_assert!((z - direct).abs() < 64.0 * EPS * (1.0 + u.abs()));
        let phi = jacobi_am(u, m);
        prop_assert!((ellip_zeta(phi, m) - z).abs() < 64.0 * EPS * (1.0 + u.abs()));
        // ∫sn² = (u − E(u))/m.
        let i = jacobi_sn2_integral(u, m);
        prop_assert!((i - (u - jacobi_epsilon(u, m)) / m).abs() < 64.0 * EPS * (1.0 + u.abs()) / m);
    }

    #[test]
    fn derivatives_mc_near_one(u in -4.0f64..4.0, e in 2.0f64..6.0) {
        // m_c = 10^-e: the m_c entry point agrees with central differences in
        // m_c (step 1e-3 m_c: the truncation error is ~1e-7 relative, and sn
        // still changes by far more than its rounding).
        let mc = 10f64.powf(-e);
        let d = jacobi_derivatives_mc(u, mc);
        let h = mc * 1e-3;
        let p = jacobi_sn_cn_dn_mc(u, mc - h);
        let q = jacobi_sn_cn_dn_mc(u, mc + h);
        let fd = (p.0 - q.0) / (2.0 * h);
        prop_assert!((d.dsn_dm - fd).abs() < 1e-5 * (1.0 + fd.abs()), "{} vs {}", d.dsn_dm, fd);
        let fdd = (p.2 - q.2) / (2.0 * h);
        prop_assert!((d.ddn_dm - fdd).abs() < 1e-5 * (1.0 + fdd.abs()), "{} vs {}", d.ddn_dm, fdd);
        let m = jacobi_derivatives(u, 1.0 - mc);
        prop_assert!((m.sn - d.sn).abs() < 1e-12);
    }

    #[test]
    fn dam_dm_limit_m_zero(u in -6.0f64..6.0) {
        // am(u|m) = u − (m/4)(u − sin u cos u) + O(m²): ∂am/∂m(m = 0) = −(u − sin u cos u)/4.
        let d = jacobi_derivatives(u, 0.0);
        prop_assert!((d.dam_dm + (u - u.sin() * u.cos()) / 4.0).abs() < 1e-14 * (1.0 + u.abs()));
    }

    #[test]
    fn derivatives_against_finite_differences(u in -4.0f64..4.0, m in 0.01f64..0.95) {
        check_derivatives_against_finite_differences(u, m)?;
    }

    #[test]
    fn no_panic_anywhere(u in proptest::num::f64::ANY, m in proptest::num::f64::ANY) {
        let _ = jacobi_sn_cn_dn(u, m);
        let _ = jacobi_am(u, m);
        let _ = jacobi_epsilon(u, m);
        let _ = jacobi_zeta(u, m);
        let _ = ellip_f(u, m);
        let _ = ellip_e_inc(u, m);
        let _ = ellip_e_inc_inv(u, m);
        let _ = ellip_zeta(u, m);
        let _ = ellip_k(m);
        let _ = ellip_e(m);
        let _ = jacobi_derivatives(u, m);
        let _ = Parameter::from_m(m);
        let _ = Parameter::from_k(m);
    }
}

#[test]
fn nan_in_nan_out() {
    assert!(jacobi_sn_cn_dn(f64::NAN, 0.5).0.is_nan());
    assert!(jacobi_sn_cn_dn(0.5, f64::NAN).2.is_nan());
    assert!(jacobi_sn_cn_dn(f64::INFINITY, 0.5).1.is_nan());
    assert!(ellip_k(f64::NAN).is_nan());
    assert!(ellip_k(1.5).is_nan());
    assert!(ellip_k(1.0).is_infinite());
    assert_eq!(ellip_e(1.0).to_bits(), 1.0f64.to_bits());
    assert!(ellip_f(f64::NAN, 0.2).is_nan());
    assert!(jacobi_am(1.0, 2.0).is_nan());
    assert!(Parameter::from_m(1.5).is_err());
    assert!(Parameter::from_k(-0.1).is_err());
    assert!(Parameter::from_mc(f64::NAN).is_err());
}

#[test]
fn m_equal_one_closed_forms() {
    for &u in &[-3.0, -0.5, 0.0, 0.25, 2.0, 30.0] {
        let (s, c, d) = jacobi_sn_cn_dn(u, 1.0);
        assert!((s - f64::tanh(u)).abs() <= EPS);
        assert!((c - 1.0 / f64::cosh(u)).abs() <= EPS && (d - c).abs() <= 0.0);
        assert!((jacobi_am(u, 1.0) - f64::sinh(u).atan()).abs() <= 4.0 * EPS);
        let p = Parameter::from_mc(0.0).unwrap();
        assert_eq!(p.sn_cn_dn(u), (s, c, d));
    }
}

fn check_pythagoras_and_bounds(u: f64, m: f64) -> Result<(), TestCaseError> {
    let (s, c, d) = jacobi_sn_cn_dn(u, m);
    prop_assert!(
        pyth(s, c) <= prec::PYTHAGORAS_EPS * EPS,
        "sn²+cn²−1 = {:e}",
        pyth(s, c)
    );
    // dn² + m sn² = 1 is not a target of its own; measured within 3 ε.
    prop_assert!((m * s).mul_add(s, d.mul_add(d, -1.0)).abs() <= 3.0 * EPS);
    prop_assert!(s.abs() <= 1.0 && c.abs() <= 1.0);
    prop_assert!(d >= (1.0 - m).sqrt() * (1.0 - 4.0 * EPS) && d > 0.0);
    Ok(())
}

fn check_near_one_invariants(u: f64, e: f64) -> Result<(), TestCaseError> {
    let mc = 10f64.powf(-e);
    let (s, c, d) = jacobi_sn_cn_dn_mc(u, mc);
    prop_assert!(pyth(s, c) <= prec::PYTHAGORAS_EPS * EPS);
    prop_assert!(s.abs() <= 1.0 && c.abs() <= 1.0 && d >= mc.sqrt() * (1.0 - 4.0 * EPS));
    Ok(())
}

fn check_addition_formula(u: f64, v: f64, m: f64) -> Result<(), TestCaseError> {
    // sn(u+v) = (sn u cn v dn v + sn v cn u dn u) / (1 − m sn²u sn²v)   (DLMF 22.8.1)
    let (su, cu, du) = jacobi_sn_cn_dn(u, m);
    let (sv, cv, dv) = jacobi_sn_cn_dn(v, m);
    let (s, c, _) = jacobi_sn_cn_dn(u + v, m);
    let den = 1.0 - m * su * su * sv * sv;
    // The right-hand sides lose accuracy like 1/den (den → 0 when both
    // sn² are near 1 and m near 1), so the tolerance carries that factor.
    let tol = 64.0 * EPS * (1.0 + (u + v).abs()) / den;
    prop_assert!((s - (su * cv * dv + sv * cu * du) / den).abs() < tol);
    prop_assert!((c - (cu * cv - su * sv * du * dv) / den).abs() < tol);
    Ok(())
}

fn check_derivatives_against_finite_differences(u: f64, m: f64) -> Result<(), TestCaseError> {
    let d = jacobi_derivatives(u, m);
    let h = 1e-5;
    let p = jacobi_sn_cn_dn(u, m + h);
    let q = jacobi_sn_cn_dn(u, m - h);
    let fd = |a: f64, b: f64| (a - b) / (2.0 * h);
    let tol = 1e-7 * (1.0 + u * u);
    prop_assert!(
        (d.dsn_dm - fd(p.0, q.0)).abs() < tol,
        "dsn/dm {} vs {}",
        d.dsn_dm,
        fd(p.0, q.0)
    );
    prop_assert!((d.dcn_dm - fd(p.1, q.1)).abs() < tol);
    prop_assert!((d.ddn_dm - fd(p.2, q.2)).abs() < tol);
    prop_assert!((d.dam_dm - fd(jacobi_am(u, m + h), jacobi_am(u, m - h))).abs() < tol);
    let pu = jacobi_sn_cn_dn(u + h, m);
    let qu = jacobi_sn_cn_dn(u - h, m);
    prop_assert!((d.dsn_du - fd(pu.0, qu.0)).abs() < 1e-9);
    prop_assert!((d.dcn_du - fd(pu.1, qu.1)).abs() < 1e-9);
    prop_assert!((d.ddn_du - fd(pu.2, qu.2)).abs() < 1e-9);
    prop_assert!((ellip_k_dm(m) - fd(ellip_k(m + h), ellip_k(m - h))).abs() < 1e-8 / (1.0 - m));
    prop_assert!((ellip_e_dm(m) - fd(ellip_e(m + h), ellip_e(m - h))).abs() < 1e-8 / (1.0 - m));
    Ok(())
}

/// The cases proptest once shrank failures to (formerly replayed from
/// `proptest-regressions/props.txt`; the runs no longer read or write that
/// file), checked on every run.
#[test]
fn recorded_regressions() {
    check_pythagoras_and_bounds(-29.866709224161088, 0.02817617925996022).unwrap();
    check_near_one_invariants(2.002567514184845, 11.343592589541718).unwrap();
    check_addition_formula(-3.277569462473826, 3.2249264643936293, 0.9776206202281943).unwrap();
    check_derivatives_against_finite_differences(0.0, 0.01).unwrap();
}
