//! Placeholder; the elliptic bench lands with crates/elliptic.
fn main() {}
