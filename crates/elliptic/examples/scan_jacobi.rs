//! Reads the output of `tools/scan_jacobi.py` on stdin and prints the max,
//! 99.9th percentile and median excess error (error / max(1, κ), in ε) of
//! sn, cn, dn, with the worst line of each:
//! `python3 tools/scan_jacobi.py bulk0 1 3000 | cargo run --release --example scan_jacobi`.
use std::io::BufRead;

fn main() {
    let names = ["sn", "cn", "dn"];
    let mut errs: [Vec<(f64, String)>; 3] = [vec![], vec![], vec![]];
    for line in std::io::stdin().lock().lines() {
        let Ok(line) = line else { break };
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() < 9 {
            continue;
        }
        let num = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
        let (p, u) = (num(f[1]), num(f[2]));
        let got = if f[0] == "m" {
            hitch_elliptic::jacobi_sn_cn_dn(u, p)
        } else {
            hitch_elliptic::jacobi_sn_cn_dn_mc(u, p)
        };
        for (i, v) in [got.0, got.1, got.2].into_iter().enumerate() {
            let (r, kappa) = (num(f[3 + i]), num(f[6 + i]));
            let e = ((v - r) / r).abs() / f64::EPSILON / kappa.max(1.0);
            errs[i].push((if e.is_nan() { f64::INFINITY } else { e }, line.clone()));
        }
    }
    for (name, e) in names.iter().zip(errs.iter_mut()) {
        if e.is_empty() {
            continue;
        }
        e.sort_by(|a, b| a.0.total_cmp(&b.0));
        let n = e.len();
        println!(
            "{name}: n {n} max {:.2} p99.9 {:.2} median {:.3}; worst: {}",
            e[n - 1].0,
            e[n * 999 / 1000].0,
            e[n / 2].0,
            e[n - 1].1
        );
    }
}
