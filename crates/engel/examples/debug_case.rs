//! Debug one target: prints the solve result.
use hitch_engel::*;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let l = Covector::new(a[0], a[1], a[2]);
    let t = a[3];
    let q = exp_map(l, t).unwrap();
    println!("target {q:?} class {:?} tcut {}", classify(l), cut_time(l));
    let n = group::homogeneous_norm(q);
    let qh = group::dilate(q, 1.0 / n);
    let w = [l.theta, l.c * t, l.alpha * t * t, t / n];
    println!("normalized q {qh:?} w {w:?}");
    for &d in &[1e-8, 1e-6, 1e-4, 1e-3, 1e-2] {
        let wp = [w[0] + d, w[1] - d, w[2] * (1.0 + d), w[3] * (1.0 - d)];
        println!("perturb {d}: {:?}", debug_lm(wp, qh));
    }
    match solve(q) {
        Ok(g) => println!("{:?} len {}", g.certificate(), g.length()),
        Err(e) => println!("{e}"),
    }
}
