//! Probe: solve targets near the abnormal lines (0, ±T, 0, ±T³/6) that are
//! not made by Exp; prints the failures.
//! `cargo run --release -p hitch-engel --example near_line [n [lo hi]]`:
//! n targets (0, 1, 0, 1/6) + (εa, ε²b, εc, ε²d), a, b, c, d ∈ [−1, 1],
//! log₁₀ ε uniform in [lo, hi] (default [−3, −1]).
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let arg = |i: usize, d: f64| -> f64 {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let (lo, hi) = (arg(2, -3.0), arg(3, -1.0));
    let mut s = 99u64;
    let mut unit = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut fails = 0;
    let t0 = std::time::Instant::now();
    for i in 0..n {
        let t = 1.0;
        let e = 10f64.powf(lo + (hi - lo) * unit());
        let (a, b, c, d) = (
            2.0 * unit() - 1.0,
            2.0 * unit() - 1.0,
            2.0 * unit() - 1.0,
            2.0 * unit() - 1.0,
        );
        let q = [e * a, t + e * e * b, e * c, t * t * t / 6.0 + e * e * d];
        if let Err(err) = hitch_engel::solve(q) {
            fails += 1;
            println!("#{i} e={e:.2e} dy/e²={b:.3} dv/e²={d:.3} x/e={a:.3} z/e={c:.3}: {err}");
        }
    }
    println!(
        "fails {fails} of {n} (log10 eps in [{lo}, {hi}]; {:.1} s)",
        t0.elapsed().as_secs_f64()
    );
}
