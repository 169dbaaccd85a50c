//! Writes `crates/se2/tests/data/elastica_brute.csv`: the energies of the
//! independent brute force (`tests/brute_elastica.rs`: multi-start LM in
//! elliptic coordinates, no Maxwell bound, no conjugate test, no seed table)
//! for 40 seeded elastica targets over the whole reachable disc, L = 1.
//!
//! Run: `cargo run -p hitch-se2 --release --example elastica_brute [STARTS]`
//! (8000 starts per target by default, and 4× more when fewer than 8 runs
//! converge). Columns: x, y, θ, brute-force energy,
//! converged runs.

#[path = "../tests/brute_elastica.rs"]
mod brute_elastica;
#[path = "../tests/common.rs"]
#[allow(dead_code)]
mod common;

use std::fmt::Write as _;

fn main() {
    let starts: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(8000);
    let mut rng = common::Rng(4242);
    // 10 in the disc |q| ≤ 0.6, 10 in 0.6–0.9, 12 in 0.9–0.97, 8 in 0.97–0.99.
    let mut qs = brute_elastica::targets(&mut rng, 10, 0.0, 0.6);
    qs.extend(brute_elastica::targets(&mut rng, 10, 0.6, 0.9));
    qs.extend(brute_elastica::targets(&mut rng, 12, 0.9, 0.97));
    qs.extend(brute_elastica::targets(&mut rng, 8, 0.97, 0.99));
    let mut out = String::from("# x, y, theta, brute-force energy, converged runs (L = 1)\n");
    for (i, q) in qs.iter().enumerate() {
        let t0 = std::time::Instant::now();
        // Thin basins near |q| → 1: one more round of 4× the starts if fewer
        // than 8 runs converged; the least energy is kept.
        let mut best: Option<(f64, usize)> = None;
        let mut n = starts;
        for _ in 0..2 {
            if let Some((e, h)) = brute_elastica::brute_force(*q, &mut rng, n) {
                best = Some(best.map_or((e, h), |(b, hb)| (b.min(e), hb + h)));
            }
            if best.is_some_and(|b| b.1 >= 8) {
                break;
            }
            n *= 4;
        }
        let Some((en, hits)) = best else {
            eprintln!("{i}: {q:?}: nothing found");
            continue;
        };
        eprintln!(
            "{i:2} |q| {:.4} J {en:.12} hits {hits} ({:.1} s)",
            q.x.hypot(q.y),
            t0.elapsed().as_secs_f64()
        );
        // Invariant: writing to a String cannot fail.
        writeln!(
            out,
            "{:.17e},{:.17e},{:.17e},{en:.15e},{hits}",
            q.x, q.y, q.theta
        )
        .expect("write to String");
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/elastica_brute.csv");
    if let Err(e) = std::fs::write(path, out) {
        eprintln!("cannot write {path}: {e}");
        std::process::exit(1);
    }
    eprintln!("wrote {path}");
}
