//! Every property-test block in the workspace runs on a fixed seed and
//! persists no failures, so that no run depends on chance or on the
//! environment (`PROPTEST_*` variables are overridden by an explicit
//! config) and no run rewrites a tracked `proptest-regressions/` file.
//!
//! A source scan: each block's first item must be a `proptest_config`
//! whose expression (or the helper function it calls, defined in a file of
//! the same directory) names both `RngSeed::Fixed(` and
//! `failure_persistence: None`.

use std::fs;
use std::path::{Path, PathBuf};

/// The macro's name, built so that this file itself holds no block.
fn macro_bang() -> String {
    ["proptest", "!"].concat()
}

/// Every `.rs` file under `dir`, skipping build output and hidden folders.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name();
        let name = name.to_string_lossy();
        if name.starts_with('.') || name == "target" {
            continue;
        }
        if p.is_dir() {
            rust_files(&p, out);
        } else if name.ends_with(".rs") {
            out.push(p);
        }
    }
}

/// Start offsets of the bodies (just after `{`) of every block in `src`.
fn block_bodies(src: &str) -> Vec<usize> {
    let bang = macro_bang();
    let mut starts = Vec::new();
    let mut from = 0;
    while let Some(i) = src[from..].find(&bang) {
        let after = from + i + bang.len();
        let rest = &src[after..];
        let trimmed = rest.trim_start();
        if trimmed.starts_with('{') {
            starts.push(after + (rest.len() - trimmed.len()) + 1);
        }
        from = after;
    }
    starts
}

/// Drops `//` comments (line by line) from `s`.
fn strip_comments(s: &str) -> String {
    s.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether `text` fixes the seed and turns failure persistence off.
fn is_fixed(text: &str) -> bool {
    let t: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
    t.contains("RngSeed::Fixed(") && t.contains("failure_persistence: None")
}

/// The text of `fn name(` and its body (to the first line that is `}`) in
/// any `.rs` file of `dir`.
fn helper_body(dir: &Path, name: &str) -> Option<String> {
    let needle = format!("fn {name}(");
    for e in fs::read_dir(dir).ok()?.flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "rs") {
            let src = fs::read_to_string(&p).ok()?;
            if let Some(i) = src.find(&needle) {
                let body = &src[i..];
                let end = body.find("\n}").map_or(body.len(), |j| j + 2);
                return Some(body[..end].to_string());
            }
        }
    }
    None
}

/// The problems of the blocks in `src` (a file of directory `dir`).
fn check_source(src: &str, dir: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    for start in block_bodies(src) {
        let line = src[..start].lines().count();
        let body = strip_comments(&src[start..]);
        let body = body.trim_start();
        let Some(cfg) = body.strip_prefix("#![proptest_config(") else {
            problems.push(format!("line {line}: no proptest_config as the first item"));
            continue;
        };
        let Some(end) = cfg.find(")]") else {
            problems.push(format!("line {line}: unterminated proptest_config"));
            continue;
        };
        let expr = cfg[..end].trim();
        if is_fixed(expr) {
            continue;
        }
        // A helper call such as `crate::fixed(200)`.
        let callee = expr.split('(').next().unwrap_or("");
        let name = callee.rsplit("::").next().unwrap_or("").trim();
        let ok = !name.is_empty()
            && name.chars().all(|c| c.is_alphanumeric() || c == '_')
            && helper_body(dir, name).is_some_and(|b| is_fixed(&b));
        if !ok {
            problems.push(format!(
                "line {line}: config `{expr}` sets no RngSeed::Fixed with failure_persistence: None"
            ));
        }
    }
    problems
}

#[test]
fn every_property_block_has_a_fixed_seed_and_no_failure_file() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    rust_files(root, &mut files);
    files.sort();
    let mut blocks = 0;
    let mut problems = Vec::new();
    for f in &files {
        let src = fs::read_to_string(f).expect("readable source file");
        blocks += block_bodies(&src).len();
        let dir = f.parent().expect("a file has a directory");
        for p in check_source(&src, dir) {
            problems.push(format!(
                "{}: {p}",
                f.strip_prefix(root).unwrap_or(f).display()
            ));
        }
    }
    // The workspace has property tests in several crates; finding none
    // means the scan is broken, not that all is well.
    assert!(blocks >= 5, "only {blocks} property blocks found");
    assert!(
        problems.is_empty(),
        "unseeded property tests:\n{}",
        problems.join("\n")
    );
}

#[test]
fn the_scan_rejects_an_unseeded_block_and_accepts_a_seeded_one() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let bang = macro_bang();
    let bare = format!("{bang} {{\n    #[test]\n    fn p(x in 0..1u8) {{ }}\n}}\n");
    assert_eq!(check_source(&bare, &dir).len(), 1);
    let seed_only = format!(
        "{bang} {{\n    #![proptest_config(ProptestConfig {{ cases: 5, \
         rng_seed: RngSeed::Fixed(1), ..ProptestConfig::default() }})]\n}}\n"
    );
    assert_eq!(check_source(&seed_only, &dir).len(), 1);
    let unknown_helper = format!("{bang} {{\n    #![proptest_config(crate::nowhere_xyz(5))]\n}}\n");
    assert_eq!(check_source(&unknown_helper, &dir).len(), 1);
    let fixed = format!(
        "{bang} {{\n    // a comment\n    #![proptest_config(ProptestConfig {{\n        cases: 5,\n        \
         failure_persistence: None,\n        rng_seed: RngSeed::Fixed(1),\n        \
         ..ProptestConfig::default()\n    }})]\n}}\n"
    );
    assert!(check_source(&fixed, &dir).is_empty());
}
