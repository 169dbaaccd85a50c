//! Diagnostic: the round-trip cases of `tests/roundtrip.rs` (same seed and
//! draws), failures listed with their elliptic coordinates and timings.
//! Run: `cargo run --release -p hitch-engel --example rt_diag [case index]`.
use hitch_elliptic::Parameter;
use hitch_engel::{Covector, cut_time, exp_map, p1_of_mc, solve};
use std::f64::consts::PI;
use std::time::Instant;

pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    pub fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 }
    }
}
fn from_elliptic(
    class1: bool,
    k: f64,
    tau: f64,
    p: f64,
    sigma: f64,
    s: f64,
    neg: bool,
) -> (Covector, f64) {
    let mc = (1.0 - k) * (1.0 + k);
    let par = Parameter::from_mc(mc).unwrap();
    let (l, t) = if class1 {
        let u0 = tau - p;
        let (sn, cn, dn) = par.sn_cn_dn(u0);
        (
            Covector::new(
                2.0 * (k * sn).atan2(dn),
                2.0 * k * sigma * cn,
                sigma * sigma,
            ),
            2.0 * p / sigma,
        )
    } else {
        let w0 = tau - p;
        let (sn, cn, dn) = par.sn_cn_dn(w0);
        (
            Covector::new(
                2.0 * (s * sn).atan2(cn),
                2.0 * s * sigma * dn / k,
                sigma * sigma,
            ),
            2.0 * k * p / sigma,
        )
    };
    if neg {
        (Covector::new(l.theta + PI, l.c, -l.alpha), t)
    } else {
        (l, t)
    }
}
fn case(rng: &mut Rng, region: usize) -> (Covector, f64, String) {
    let sigma = 10f64.powf(rng.range(-3.0, 3.0));
    let neg = rng.uniform() < 0.5;
    let s = rng.sign();
    let class1 = rng.uniform() < 0.6;
    let mut frac = rng.range(0.02, 0.98);
    let k = match region {
        0 => rng.range(0.02, 0.98),
        1 => 1.0 - 10f64.powf(-rng.range(2.0, 9.0)),
        2 => 10f64.powf(-rng.range(2.0, 6.0)),
        3 => {
            frac = 1.0 - 10f64.powf(-rng.range(2.0, 5.0));
            rng.range(0.02, 0.995)
        }
        _ => rng.range(0.05, 0.98),
    };
    let mc = (1.0 - k) * (1.0 + k);
    let kk = hitch_elliptic::ellip_k_mc(mc);
    let (tau, p) = if class1 {
        let tau = if region == 4 {
            kk * (rng.next_u64() % 4) as f64
        } else {
            rng.range(0.0, 4.0 * kk)
        };
        (tau, frac * p1_of_mc(mc))
    } else {
        let tau = if region == 4 {
            kk * (rng.next_u64() % 2) as f64
        } else {
            rng.range(0.0, 2.0 * kk)
        };
        (tau, frac * kk)
    };
    let (l, t) = from_elliptic(class1, k, tau, p, sigma, s, neg);
    (
        l,
        t,
        format!(
            "C{} k={k:.3e} 1-k={:.2e} tau/K={:.4} frac={frac:.6} neg={neg}",
            if class1 { 1 } else { 2 },
            1.0 - k,
            tau / kk
        ),
    )
}
fn main() {
    let only: Option<usize> = std::env::args().nth(1).and_then(|s| s.parse().ok());
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2024);
    let mut rng = Rng(seed);
    let mut idx = 0;
    let _ = solve([1.0, 0.5, 0.3, 0.2]);
    let mut nf = 0;
    let mut tmax = 0.0f64;
    for region in 0..5 {
        for _ in 0..440 {
            let (l, t, desc) = case(&mut rng, region);
            idx += 1;
            if only.is_some_and(|o| o != idx) {
                continue;
            }
            let tc = cut_time(l);
            let q = exp_map(l, t).unwrap();
            let n =
                (q[0].powi(4) + q[1].powi(4) + q[2] * q[2] + q[3].abs().powf(4.0 / 3.0)).powf(0.25);
            let qh = [q[0] / n, q[1] / n, q[2] / (n * n), q[3] / (n * n * n)];
            let eps = qh[0].abs().max(qh[2].abs() / qh[1].abs().max(1e-300));
            let t0 = Instant::now();
            let r = solve(q);
            let us = t0.elapsed().as_secs_f64() * 1e6;
            tmax = tmax.max(us);
            let ok = matches!(&r, Ok(g) if (g.length() - t).abs() / t < 1e-9);
            if !ok || only.is_some() {
                nf += 1;
                let what = match &r {
                    Ok(g) => format!(
                        "WRONG len {} vs {t} rel {:.2e} cert {:?}",
                        g.length(),
                        (g.length() - t) / t,
                        g.certificate()
                    ),
                    Err(e) => format!("ERR {e}"),
                };
                println!(
                    "#{idx} r{region} {desc} sigma*t={:.3} t/tc={:.6} eps={eps:.2e} qh={qh:?} {us:.0}us\n   lambda={l:?} t={t}\n   {what}",
                    l.alpha.abs().sqrt() * t,
                    t / tc
                );
            }
        }
    }
    println!("fails {nf}, max time {tmax:.0} us");
}
