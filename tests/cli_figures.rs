//! Every drawing subcommand's `--png FILE`: the PNG decodes, has the size
//! of the SVG written beside it (one pixel per SVG unit), is not blank,
//! and shows the start (green) and the goal (red) where the figure has
//! them; `plan` labels both on the figure, not only in the legend.

use std::path::{Path, PathBuf};
use std::process::Command;

fn dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_figures");
    std::fs::create_dir_all(&d).expect("a temporary folder");
    d
}

fn run(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(args)
        .output()
        .expect("run the hitch binary");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `width="…" height="…"` of the root element.
fn svg_size(svg: &str) -> (u32, u32) {
    let head = &svg[..svg.find('>').expect("a root element")];
    let attr = |name: &str| -> u32 {
        let at = head.find(&format!(" {name}=\"")).expect(name) + name.len() + 3;
        let rest = &head[at..];
        rest[..rest.find('"').expect("quote")]
            .parse::<f64>()
            .expect("a number")
            .round() as u32
    };
    (attr("width"), attr("height"))
}

/// RGB pixels of a PNG.
fn decode(file: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let dec = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(file).expect("the PNG"),
    ));
    let mut reader = dec.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("a PNG frame");
    let ch = info.color_type.samples();
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let px = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|c| match ch {
            1 | 2 => [c[0]; 3],
            _ => [c[0], c[1], c[2]],
        })
        .collect();
    (info.width, info.height, px)
}

/// Pixels within `tol` (per channel) of `#rrggbb`.
fn count_near(px: &[[u8; 3]], hex: &str, tol: i32) -> usize {
    let c = |k: usize| i32::from_str_radix(&hex[1 + 2 * k..3 + 2 * k], 16).expect("hex");
    let want = [c(0), c(1), c(2)];
    px.iter()
        .filter(|p| (0..3).all(|k| (i32::from(p[k]) - want[k]).abs() <= tol))
        .count()
}

/// Draw with `--svg` and `--png`, check the PNG against the SVG; returns
/// the SVG text and the pixels.
fn figure(name: &str, args: &[&str]) -> (String, Vec<[u8; 3]>) {
    let d = dir();
    let (svg, png) = (d.join(format!("{name}.svg")), d.join(format!("{name}.png")));
    let (s, p) = (svg.to_str().expect("UTF-8"), png.to_str().expect("UTF-8"));
    run(&[args, &["--svg", s, "--png", p]].concat());
    let text = std::fs::read_to_string(&svg).expect("the SVG");
    let (w, h, px) = decode(&png);
    assert_eq!((w, h), svg_size(&text), "{name}: PNG size");
    assert_eq!(px.len(), (w * h) as usize);
    let ink = px.iter().filter(|p| p.iter().any(|&v| v < 200)).count() as f64 / px.len() as f64;
    assert!(ink > 0.005 && ink < 0.6, "{name}: ink fraction {ink}");
    (text, px)
}

#[test]
fn every_drawing_subcommand_writes_a_png_of_its_svg() {
    // Start green (#2a9d3a), goal red (#c0392b): strokes of one pixel or
    // more, anti-aliased, so a loose tolerance and a few pixels.
    let start_goal = |name: &str, px: &[[u8; 3]]| {
        let (s, g) = (count_near(px, "#2a9d3a", 40), count_near(px, "#c0392b", 40));
        assert!(s > 20 && g > 20, "{name}: start {s}, goal {g} pixels");
    };
    for (name, args) in [
        ("dubins", &["dubins", "--to", "3,1,pi/2"][..]),
        ("markov", &["markov", "--to", "3,-2"][..]),
        ("reeds-shepp", &["reeds-shepp", "--to", "-1,2,pi/3"][..]),
        ("se2", &["se2", "--to", "0,1,0"][..]),
        (
            "elastica",
            &["elastica", "--to", "0.5,0,0", "--length", "1"][..],
        ),
        (
            "park",
            &[
                "park",
                "--lr",
                "1",
                "--lt",
                "4",
                "--from",
                "0,0,0,0.3",
                "--to",
                "-1,0.5,0.4,0",
            ][..],
        ),
        (
            "repark",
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
            ][..],
        ),
    ] {
        let (_, px) = figure(name, args);
        start_goal(name, &px);
    }
    figure("engel", &["engel", "--to", "1,0.5,0.3,0.2"]);
    figure(
        "time-optimal",
        &[
            "time-optimal",
            "--from",
            "0,0,0,0",
            "--to",
            "0.6,0.3,0.2,0.1",
        ],
    );
    let scen = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/parallel_parking.toml"
    );
    let (svg, px) = figure("plan", &["plan", scen]);
    start_goal("plan", &px);
    // Labelled on the figure: a text element each, besides the legend.
    for label in [">start<", ">goal<"] {
        assert!(
            svg.matches(label).count() >= 2,
            "plan: {label} only in the legend"
        );
    }
    // A bad PNG path is an error naming the file.
    let out = Command::new(env!("CARGO_BIN_EXE_hitch"))
        .args(["dubins", "--to", "1,1,0", "--png", "/nonexistent-dir/x.png"])
        .output()
        .expect("run hitch");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent-dir/x.png"));
}
