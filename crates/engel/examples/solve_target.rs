//! Solve one target: the shortest horizontal curve from 0 to q on the
//! Engel group, its certificate, and its controls.
//!
//! `cargo run --release -p hitch-engel --example solve_target [x y z v]`

use hitch_engel::solve;

fn main() -> Result<(), hitch_engel::EngelError> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let q = match args[..] {
        [x, y, z, v] => [x, y, z, v],
        _ => [1.0, 0.5, 0.3, 0.2],
    };
    let g = solve(q)?;
    let c = g.certificate();
    println!("target   {q:?}");
    println!("length   {:.12}", g.length());
    match c.modulus {
        Some(k) => println!("class    {} (k = {k:.6})", c.class.name()),
        None => println!("class    {}", c.class.name()),
    }
    println!("t/t_cut  {:.6} (optimal up to 1)", c.t_over_tcut);
    println!("residual {:.1e}", c.residual);
    println!("stage    {} ({})", c.stage, c.stage.stage().about);
    // The unit-speed controls along the curve, and the end point reached.
    for i in 0..=4 {
        let t = g.length() * f64::from(i) / 4.0;
        let (u1, u2) = g.controls_at(t);
        println!("  t = {t:.4}: u = ({u1:+.6}, {u2:+.6})");
    }
    println!("end      {:?}", g.point_at(g.length()));
    Ok(())
}
