//! Criterion benches of hitch-se2 (filled in below).
fn main() {}
