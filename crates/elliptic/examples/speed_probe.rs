//! Instruction-count probe for callgrind: evaluates one function over 10,000
//! seeded points. `valgrind --tool=callgrind target/release/examples/speed_probe sn`
fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "sn".into());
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
}
