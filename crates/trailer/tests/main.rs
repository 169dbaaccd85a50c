//! Integration tests of hitch-trailer: one binary, one module per topic.

mod approximation;
mod brackets;
mod geometry;
mod inputs;
mod paper;
mod reparking;
mod second_kind;
mod simulate;
mod symmetry;

/// The proptest configuration of every property test here: `cases` cases
/// from a fixed seed, and no failure persistence, so that no run depends on
/// chance or rewrites a tracked file. A failure found by a wider search
/// (e.g. a seeded sweep) becomes a plain `#[test]` beside its property.
fn fixed(cases: u32) -> proptest::prelude::ProptestConfig {
    proptest::prelude::ProptestConfig {
        cases,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x6869_7463_6821),
        ..proptest::prelude::ProptestConfig::default()
    }
}
