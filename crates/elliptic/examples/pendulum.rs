//! Jacobi elliptic functions, complete integrals and the pendulum.
//!
//! `cargo run --release -p hitch-elliptic --example pendulum`

use hitch_elliptic::{Parameter, Pendulum, ellip_k, jacobi_sn_cn_dn};

fn main() -> Result<(), hitch_elliptic::EllipticError> {
    // The parameter m = k²; near k → 1 give m_c = 1 − m directly.
    let (sn, cn, dn) = jacobi_sn_cn_dn(0.7, 0.5);
    println!("sn, cn, dn (0.7 | m = 0.5) = {sn:.15}, {cn:.15}, {dn:.15}");
    println!("K(0.5) = {:.15}", ellip_k(0.5));

    let p = Parameter::from_mc(1e-12)?; // k = √(1 − 1e-12)
    println!(
        "m_c = 1e-12: K = {:.15}, E = {:.15}, am(3) = {:.15}",
        p.complete_k(),
        p.complete_e(),
        p.am(3.0)
    );

    // θ̈ = −4 sin θ from θ = 0.5 at rest: an oscillation.
    let pend = Pendulum::new(4.0)?;
    let swing = pend.motion(0.5, 0.0)?;
    println!("period {:.12}", swing.period().unwrap_or(f64::NAN));
    for t in [0.0, 0.25, 0.5, 1.0] {
        let (theta, omega) = swing.state_at(t);
        println!("  t = {t:4}: θ = {theta:+.12}, θ̇ = {omega:+.12}");
    }
    Ok(())
}
