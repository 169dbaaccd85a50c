//! The committed fuzz corpus (`fuzz/corpus/<target>/*`) replayed on stable
//! through the same oracles as the cargo-fuzz targets (`fuzz/oracles.rs`):
//! every input the fuzzers kept, and every finding once fixed, stays a
//! regression test of the normal suite.

#[path = "../src/cli/common.rs"]
#[allow(dead_code, unreachable_pub)]
mod common;
#[path = "../fuzz/oracles.rs"]
#[allow(dead_code, unreachable_pub)]
mod oracles;

use oracles::CliParsers;

const PARSERS: CliParsers = CliParsers {
    number: common::parse_number,
    tuple3: common::parse_tuple::<3>,
    tuple4: common::parse_tuple::<4>,
};

type Oracle = fn(&[u8], &CliParsers);

const TARGETS: &[(&str, Oracle)] = &[
    ("scenario", oracles::scenario),
    ("map", oracles::map),
    ("cli_numbers", oracles::cli_numbers),
    ("elliptic", oracles::elliptic),
    ("car", oracles::car),
    ("engel", oracles::engel),
    ("se2", oracles::se2),
    ("trailer", oracles::trailer),
    ("parking", oracles::parking),
];

#[test]
fn the_committed_fuzz_corpus_replays_clean() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    for (target, oracle) in TARGETS {
        let dir = root.join(target);
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("a corpus entry").path())
            .collect();
        files.sort();
        assert!(!files.is_empty(), "no corpus for {target}");
        for f in files {
            let data = std::fs::read(&f).expect("a corpus file");
            oracle(&data, &PARSERS);
        }
    }
}
