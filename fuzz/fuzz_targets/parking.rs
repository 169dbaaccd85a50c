//! cargo-fuzz target `parking`: the oracle is `oracles::parking` (shared with the
//! stable replay of the corpus, `tests/fuzz_corpus.rs`).
#![no_main]

#[path = "../../src/cli/common.rs"]
#[allow(dead_code, unreachable_pub)]
mod common;
#[path = "../oracles.rs"]
#[allow(dead_code)]
mod oracles;

// The Engel solver's tables (a one-off build of about 3 s on a loaded
// machine) are built once before fuzzing starts, not inside the first
// input's 1 s timeout.
libfuzzer_sys::fuzz_target!(init: hitch::planner::warm_up(), |data: &[u8]| {
    oracles::parking(
        data,
        &oracles::CliParsers {
            number: common::parse_number,
            tuple3: common::parse_tuple::<3>,
            tuple4: common::parse_tuple::<4>,
        },
    );
});
