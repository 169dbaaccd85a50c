//! `hitch elliptic`: a table of Jacobi elliptic functions and integrals at
//! one parameter, for checking values by hand against DLMF or mpmath.

use anyhow::{Result, bail};
use hitch_elliptic as he;

/// Arguments of `hitch elliptic`.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// The parameter m = k² (exactly one of --m, --mc, --k; default m = 0.5).
    #[arg(long, allow_hyphen_values = true)]
    m: Option<f64>,
    /// The complementary parameter m_c = 1 − m (full precision near m = 1).
    #[arg(long, allow_hyphen_values = true)]
    mc: Option<f64>,
    /// The modulus k (m = k², m_c = (1 − k)(1 + k)).
    #[arg(long, allow_hyphen_values = true)]
    k: Option<f64>,
    /// Comma-separated arguments u (default: multiples of K/4 from 0 to 2K);
    /// domain |u| ≤ 2⁴⁷ K(m).
    #[arg(long, allow_hyphen_values = true)]
    u: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// One row of the table.
#[derive(serde::Serialize)]
struct Row {
    u: f64,
    sn: f64,
    cn: f64,
    dn: f64,
    am: f64,
    epsilon: f64,
    zeta: f64,
}

/// Print the table.
pub(crate) fn run(a: Args) -> Result<()> {
    let given = [a.m.is_some(), a.mc.is_some(), a.k.is_some()]
        .iter()
        .filter(|&&b| b)
        .count();
    if given > 1 {
        bail!("give at most one of --m, --mc, --k");
    }
    let p = match (a.m, a.mc, a.k) {
        (_, Some(mc), _) => he::Parameter::from_mc(mc)?,
        (_, _, Some(k)) => he::Parameter::from_k(k)?,
        (m, _, _) => he::Parameter::from_m(m.unwrap_or(0.5))?,
    };
    let kk = p.complete_k();
    let us: Vec<f64> = match &a.u {
        Some(list) => list
            .split(',')
            .map(|s| crate::cli::common::parse_number(s.trim()))
            .collect::<Result<_>>()?,
        None if kk.is_finite() => (0..=8).map(|i| f64::from(i) * kk / 4.0).collect(),
        None => vec![0.0, 0.5, 1.0, 2.0, 4.0],
    };
    for &u in &us {
        if u.abs() > he::ARGUMENT_MAX_K * kk {
            bail!(
                "--u {u}: outside the domain |u| <= 2^47 K(m) = {:e} (the rounding of K alone would move the reduced argument by more than K/32)",
                he::ARGUMENT_MAX_K * kk
            );
        }
    }
    let rows: Vec<Row> = us
        .iter()
        .map(|&u| {
            let (sn, cn, dn) = p.sn_cn_dn(u);
            Row {
                u,
                sn,
                cn,
                dn,
                am: p.am(u),
                epsilon: p.epsilon(u),
                zeta: p.zeta(u),
            }
        })
        .collect();
    if a.json {
        let out = serde_json::json!({
            "m": p.m(), "mc": p.mc(), "k": p.k(),
            "K": kk, "E": p.complete_e(),
            "rows": rows,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&crate::cli::output::envelope("elliptic", out))?
        );
        return Ok(());
    }
    println!(
        "m = {:.17e}   m_c = {:.17e}   k = {:.17e}",
        p.m(),
        p.mc(),
        p.k()
    );
    println!("K(m) = {:.17e}   E(m) = {:.17e}", kk, p.complete_e());
    println!();
    println!(
        "{:>12} {:>24} {:>24} {:>24} {:>24} {:>24} {:>24}",
        "u", "sn", "cn", "dn", "am", "E(u)", "Z(u)"
    );
    for r in &rows {
        println!(
            "{:>12.6} {:>24.17e} {:>24.17e} {:>24.17e} {:>24.17e} {:>24.17e} {:>24.17e}",
            r.u, r.sn, r.cn, r.dn, r.am, r.epsilon, r.zeta
        );
    }
    Ok(())
}
