//! Probes of `hitch-elliptic`: the bulk Jacobi accuracy scan against
//! mpmath and the instruction-count probe (`hitch-probe elliptic NAME`).

use crate::Probe;
use anyhow::Result;
use std::io::BufRead;

pub(crate) fn probes() -> Vec<Probe> {
    vec![
        Probe {
            area: "elliptic",
            name: "scan_jacobi",
            about: "max, p99.9 and median excess error of sn, cn, dn on the output of tools/scan_jacobi.py (stdin)",
            run: scan_jacobi,
        },
        Probe {
            area: "elliptic",
            name: "speed_probe",
            about: "one function (sn|k|eps|f) over 10,000 seeded points, for callgrind",
            run: speed_probe,
        },
    ]
}

/// Reads the output of `crates/elliptic/tools/scan_jacobi.py` on stdin and
/// prints the max, 99.9th percentile and median excess error
/// (error / max(1, κ), in ε) of sn, cn, dn, with the worst line of each:
/// `python3 crates/elliptic/tools/scan_jacobi.py bulk0 1 3000 | cargo run --release -p hitch-probe -- elliptic scan_jacobi`.
fn scan_jacobi(_args: &[String]) -> Result<()> {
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
    Ok(())
}

/// Instruction-count probe for callgrind: evaluates one function over 10,000
/// seeded points (its own LCG, so the counts stay comparable):
/// `valgrind --tool=callgrind target/release/hitch-probe elliptic speed_probe sn`.
fn speed_probe(args: &[String]) -> Result<()> {
    let which = args.first().cloned().unwrap_or_else(|| "sn".into());
    let mut state = 12345u64;
    let mut rnd = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let pts: Vec<(f64, f64)> = (0..10_000)
        .map(|_| (8.0 * rnd() - 4.0, 0.99 * rnd()))
        .collect();
    let mut acc = 0.0;
    for &(u, m) in &pts {
        acc += match which.as_str() {
            "sn" => {
                let (s, c, d) = hitch_elliptic::jacobi_sn_cn_dn(u, m);
                s + c + d
            }
            "k" => hitch_elliptic::ellip_k(m),
            "eps" => hitch_elliptic::jacobi_epsilon(u, m),
            "f" => hitch_elliptic::ellip_f(u, m),
            _ => 0.0,
        };
    }
    println!("{acc}");
    Ok(())
}
