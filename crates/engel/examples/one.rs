//! Solve one target given on the command line (x y z v) and print the
//! certificate and the time: `cargo run --release -p hitch-engel --example one -- x y z v`.
use std::time::Instant;

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    if a.len() != 4 {
        eprintln!("usage: one x y z v");
        return;
    }
    let q = [a[0], a[1], a[2], a[3]];
    let _ = hitch_engel::solve([1.0, 0.5, 0.3, 0.2]);
    for _ in 0..3 {
        let t = Instant::now();
        let r = hitch_engel::solve(q);
        let us = t.elapsed().as_secs_f64() * 1e6;
        match r {
            Ok(g) => println!("{us:.0} µs: length {} {:?}", g.length(), g.certificate()),
            Err(e) => println!("{us:.0} µs: {e}"),
        }
    }
}
