//! The `hitch` command line as a Unix tool: a closed standard output (a pipe
//! whose reader has gone, as in `hitch … | head -0`) ends every subcommand
//! quietly with success, and a full disk (`/dev/full`) is a one-line error
//! with exit status 1 — never a panic with a backtrace.

use std::process::{Command, Stdio};

const COMMANDS: &[&[&str]] = &[
    &["elliptic", "--mc", "1e-12", "--u", "0,1,10"],
    &[
        "dubins", "--from", "0,0,0", "--to", "1,1,pi/2", "--radius", "1",
    ],
    &[
        "reeds-shepp",
        "--from",
        "0,0,0",
        "--to",
        "-1,2,pi/3",
        "--json",
    ],
    &["engel", "--to", "1,0.5,0.3,0.2"],
    &["se2", "--to", "0,1,0", "--json"],
    &["elastica", "--to", "0.5,0,0", "--length", "1"],
    &[
        "repark",
        "--lr",
        "0",
        "--lt",
        "2",
        "--from-phi",
        "pi/4",
        "--to-phi",
        "pi/2",
    ],
];

fn hitch(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hitch"));
    c.args(args).stdin(Stdio::null()).stderr(Stdio::piped());
    c
}

#[test]
fn a_closed_pipe_ends_quietly() {
    for args in COMMANDS {
        // The reader is dropped before the command starts, so its first
        // write fails with EPIPE every time (no race).
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader);
        let out = hitch(args)
            .stdout(writer)
            .output()
            .expect("run the hitch binary");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn a_full_disk_is_a_one_line_error() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        // Not Linux: nothing to test.
        return;
    };
    for args in COMMANDS {
        let out = hitch(args)
            .stdout(full.try_clone().expect("clone /dev/full"))
            .output()
            .expect("run the hitch binary");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error:"), "{args:?}: {err}");
    }
}

#[test]
fn negative_values_reach_the_command_with_or_without_equals() {
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/parallel_parking.toml"
    );
    for args in [
        &["plan", scenario, "--time-limit", "-1"][..],
        &["plan", scenario, "--time-limit=-1"][..],
    ] {
        let out = hitch(args)
            .stdout(Stdio::null())
            .output()
            .expect("run the hitch binary");
        let err = String::from_utf8_lossy(&out.stderr);
        // hitch's own check names the flag and the value; clap's "unexpected
        // argument" with its tip would mean the value never arrived.
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("--time-limit -1"), "{args:?}: {err}");
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
    }
    let out = hitch(&[
        "dubins", "--from", "0,0,0", "--to", "1,1,0", "--radius", "-2",
    ])
    .stdout(Stdio::null())
    .output()
    .expect("run the hitch binary");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("unexpected argument"), "{err}");
}

#[test]
fn an_unusable_output_folder_fails_before_the_work() {
    // A regular file where the folder should be: `paper` must refuse at
    // once — nothing of the table is printed, which it prints only after
    // solving the eight examples.
    let dir = std::env::temp_dir().join(format!("hitch-cli-output-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let file = dir.join("not-a-folder");
    std::fs::write(&file, b"x").expect("a temporary file");
    let out_dir = file.join("paper-out");
    let out = hitch(&["paper", "--out", out_dir.to_str().expect("a UTF-8 path")])
        .stdout(Stdio::piped())
        .output()
        .expect("run the hitch binary");
    let _ = std::fs::remove_dir_all(&dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("creating"), "{err}");
    assert!(
        out.stdout.is_empty(),
        "the run started: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}
