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
