//! The argument domain `|u| ≤ 2⁴⁷ K` (the crate's "Domain" section): inside
//! it sn, cn, dn keep their bounds; beyond it every u-function is NaN, never
//! a value with |sn| or |cn| above 1 (issue 19: `m = 0.9218626422552088`,
//! `u = 1e20` gave sn = NaN and cn = −9.4e53).

use hitch_elliptic::{ARGUMENT_MAX_K, Parameter, jacobi_am, jacobi_sn_cn_dn};

#[test]
fn beyond_the_argument_domain_every_u_function_is_nan() {
    for m in [0.1, 0.5, 0.9218626422552088, 0.999] {
        let p = Parameter::from_m(m).unwrap();
        let limit = ARGUMENT_MAX_K * p.complete_k();
        for u in [1.01 * limit, 1e17, 1e20, 1e300, -1e20] {
            let (s, c, d) = p.sn_cn_dn(u);
            assert!(s.is_nan() && c.is_nan() && d.is_nan(), "m = {m}, u = {u}");
            assert!(p.am(u).is_nan() && p.epsilon(u).is_nan() && p.zeta(u).is_nan());
            let (s, c, d) = jacobi_sn_cn_dn(u, m);
            assert!(
                s.is_nan() && c.is_nan() && d.is_nan(),
                "free, m = {m}, u = {u}"
            );
            assert!(jacobi_am(u, m).is_nan());
        }
        // Inside: bounded values (|sn|, |cn| ≤ 1, k′ ≤ dn ≤ 1).
        for u in [0.99 * limit, 1e6, 1e12, -1e13] {
            let (s, c, d) = p.sn_cn_dn(u);
            assert!(
                s.abs() <= 1.0 && c.abs() <= 1.0,
                "m = {m}, u = {u}: {s} {c}"
            );
            assert!(
                d <= 1.0 && d >= p.kp() * (1.0 - 1e-15),
                "m = {m}, u = {u}: {d}"
            );
            assert!((s * s + c * c - 1.0).abs() < 1e-14);
        }
    }
}

#[test]
fn an_out_of_range_parameter_names_the_one_given() {
    let e = Parameter::from_mc(-1e-300).unwrap_err().to_string();
    assert!(e.contains("m_c = -"), "{e}");
    assert!(Parameter::from_m(1.5).is_err() && Parameter::from_k(-0.1).is_err());
}
