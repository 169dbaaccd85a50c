//! cargo-fuzz target `trailer`: the oracle is `oracles::trailer` (shared with the
//! stable replay of the corpus, `tests/fuzz_corpus.rs`).
#![no_main]

#[path = "../../src/cli/common.rs"]
#[allow(dead_code, unreachable_pub)]
mod common;
#[path = "../oracles.rs"]
#[allow(dead_code)]
mod oracles;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    oracles::trailer(
        data,
        &oracles::CliParsers {
            number: common::parse_number,
            tuple3: common::parse_tuple::<3>,
            tuple4: common::parse_tuple::<4>,
        },
    );
});
