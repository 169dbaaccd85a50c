//! The browser check of every figure (issue 16): each `docs/figures/*.svg`
//! and a fresh figure of every drawing subcommand, rendered by a headless
//! Chromium and by resvg, must be non-blank and agree within a tolerance
//! (not garbled: same size, ink in the same places).
//!
//! Runs only when `HITCH_CHROMIUM` names a Chromium binary: the script
//! `tests/browser/check.sh` installs Chromium and sets it (see
//! `tests/browser/README.md`). Without it the test returns at once — a
//! browser is not part of CI.
//!
//! The comparison: both images in grey, averaged over blocks of 8 × 8
//! pixels (fonts and anti-aliasing differ between renderers, the drawing
//! does not); the mean absolute difference of the blocks must stay below
//! [`MEAN_TOL`], and the ink (non-white) fractions within a factor
//! [`INK_RATIO`] of each other. A negative control (resvg's rendering of
//! each figure with its text removed, against Chromium's) is printed:
//! measured, it fails the comparison for 13 of the 31 figures only, so
//! the check catches blank, missized or grossly different figures but not
//! every lost label.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Largest mean block difference (grey in [0, 1]); measured on the 31
/// figures: 0.0013 to 0.0045 (Chromium 156, resvg 0.51, DejaVu Sans).
const MEAN_TOL: f64 = 0.012;
/// Largest ratio between the two renderings' ink fractions (measured:
/// at most 1.08).
const INK_RATIO: f64 = 1.15;
/// Block size of the comparison (pixels).
const BLOCK: usize = 8;

fn hitch(args: &[&str]) {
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

/// Grey pixels in [0, 1] of a PNG (alpha over white).
fn grey(bytes: &[u8]) -> (usize, usize, Vec<f64>) {
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut r = dec.read_info().expect("a PNG");
    let mut buf = vec![0; r.output_buffer_size().expect("size")];
    let info = r.next_frame(&mut buf).expect("a frame");
    let ch = info.color_type.samples();
    let g = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|c| {
            let (v, a) = match ch {
                1 => (f64::from(c[0]), 255.0),
                2 => (f64::from(c[0]), f64::from(c[1])),
                3 => (
                    (f64::from(c[0]) + f64::from(c[1]) + f64::from(c[2])) / 3.0,
                    255.0,
                ),
                _ => (
                    (f64::from(c[0]) + f64::from(c[1]) + f64::from(c[2])) / 3.0,
                    f64::from(c[3]),
                ),
            };
            (v * a / 255.0 + (255.0 - a)) / 255.0
        })
        .collect();
    (info.width as usize, info.height as usize, g)
}

/// The SVG rendered by resvg (system fonts, on white).
fn resvg_png(svg: &str) -> Vec<u8> {
    use resvg::{tiny_skia, usvg};
    // As `hitch --png` does: `sans-serif` is an installed family.
    let fonts = usvg::FontdbResolver::new(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        let name = [
            "DejaVu Sans",
            "Liberation Sans",
            "Noto Sans",
            "FreeSans",
            "Arial",
        ]
        .into_iter()
        .find(|n| db.faces().any(|f| f.families.iter().any(|(m, _)| m == n)))
        .map(str::to_string)
        .or_else(|| {
            db.faces()
                .next()
                .and_then(|f| f.families.first().map(|(n, _)| n.clone()))
        });
        if let Some(n) = name {
            db.set_sans_serif_family(n);
        }
        db
    });
    let res = usvg::Resolvers {
        font: &fonts,
        ..usvg::Resolvers::default()
    };
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default(), &res).expect("SVG");
    let size = tree.size().to_int_size();
    let mut pm = tiny_skia::Pixmap::new(size.width(), size.height()).expect("a pixmap");
    pm.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pm.as_mut());
    pm.encode_png().expect("PNG")
}

/// The SVG rendered by headless Chromium at its own size.
fn chromium_png(chromium: &str, svg: &Path, w: usize, h: usize, out: &Path) -> Vec<u8> {
    let _ = std::fs::remove_file(out);
    let status = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            "--default-background-color=ffffffff",
            &format!("--window-size={w},{h}"),
            &format!("--screenshot={}", out.display()),
            &format!("file://{}", svg.display()),
        ])
        .output()
        .expect("run chromium");
    assert!(
        out.exists(),
        "chromium wrote no screenshot of {}: {}",
        svg.display(),
        String::from_utf8_lossy(&status.stderr)
    );
    std::fs::read(out).expect("the screenshot")
}

fn blocks(w: usize, h: usize, g: &[f64]) -> Vec<f64> {
    let (bw, bh) = (w / BLOCK, h / BLOCK);
    let mut out = vec![0.0; bw * bh];
    for by in 0..bh {
        for bx in 0..bw {
            let mut s = 0.0;
            for y in 0..BLOCK {
                for x in 0..BLOCK {
                    s += g[(by * BLOCK + y) * w + bx * BLOCK + x];
                }
            }
            out[by * bw + bx] = s / (BLOCK * BLOCK) as f64;
        }
    }
    out
}

/// (mean block difference, ink fractions) of two grey images of one size.
fn metrics(w: usize, h: usize, a: &[f64], b: &[f64]) -> (f64, f64, f64) {
    let ink = |g: &[f64]| g.iter().filter(|&&v| v < 0.8).count() as f64 / g.len() as f64;
    let (ba, bb) = (blocks(w, h, a), blocks(w, h, b));
    let mean = ba.iter().zip(&bb).map(|(x, y)| (x - y).abs()).sum::<f64>() / ba.len() as f64;
    (mean, ink(a), ink(b))
}

fn passes((mean, ia, ib): (f64, f64, f64)) -> bool {
    let ratio = ia.max(ib) / ia.min(ib).max(1e-12);
    ia >= 0.002 && ib >= 0.002 && mean <= MEAN_TOL && ratio <= INK_RATIO
}

/// The SVG without its text elements.
fn without_text(svg: &str) -> String {
    let mut out = String::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        out.push_str(&rest[..i]);
        rest = rest[i..].find("</text>").map_or("", |j| &rest[i + j + 7..]);
    }
    out.push_str(rest);
    out
}

/// Compare the two renderings of `svg`; returns the metrics and, for the
/// negative control, those of resvg's rendering without the text.
fn compare(chromium: &str, svg: &Path, work: &Path) -> ((f64, f64, f64), (f64, f64, f64)) {
    let text = std::fs::read_to_string(svg).expect("the SVG");
    let (w, h, a) = grey(&resvg_png(&text));
    let shot = work.join(format!(
        "{}.chromium.png",
        svg.file_stem().and_then(|s| s.to_str()).unwrap_or("figure")
    ));
    let (cw, ch, b) = grey(&chromium_png(chromium, svg, w, h, &shot));
    assert_eq!((cw, ch), (w, h), "{}: sizes", svg.display());
    let (_, _, bare) = grey(&resvg_png(&without_text(&text)));
    (metrics(w, h, &a, &b), metrics(w, h, &bare, &b))
}

#[test]
fn every_figure_renders_alike_in_chromium_and_resvg() {
    let Ok(chromium) = std::env::var("HITCH_CHROMIUM") else {
        eprintln!("HITCH_CHROMIUM is not set: run tests/browser/check.sh for the browser check");
        return;
    };
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser");
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).expect("a folder");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut figures: Vec<PathBuf> = std::fs::read_dir(root.join("docs/figures"))
        .expect("docs/figures")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    let fresh = |name: &str, args: &[&str]| -> PathBuf {
        let f = work.join(format!("{name}.svg"));
        hitch(&[args, &["--svg", f.to_str().expect("UTF-8")]].concat());
        f
    };
    let table = work.join("controls.csv");
    std::fs::write(&table, "t,u1,u2\n0,1,0\n1,1,0.5\n2,-1,0.5\n").expect("a table");
    let scen = root.join("scenarios/parallel_parking.toml");
    let trailer = root.join("scenarios/trailer_corridor.toml");
    figures.extend([
        fresh("dubins", &["dubins", "--to", "3,1,pi/2"]),
        fresh("markov", &["markov", "--to", "3,-2"]),
        fresh("reeds-shepp", &["reeds-shepp", "--to", "-1,2,pi/3"]),
        fresh("engel", &["engel", "--to", "1,0.5,0.3,0.2"]),
        fresh("se2", &["se2", "--to", "0,1,0"]),
        fresh(
            "elastica",
            &["elastica", "--to", "0.5,0,0", "--length", "1"],
        ),
        fresh(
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
            ],
        ),
        fresh(
            "park-sinusoidal",
            &[
                "park",
                "--lr",
                "0",
                "--lt",
                "2",
                "--from",
                "0,0,0,0",
                "--to",
                "-0.2,0.1,0.1,0",
                "--steer",
                "sinusoidal",
            ],
        ),
        fresh(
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
            ],
        ),
        fresh(
            "time-optimal",
            &[
                "time-optimal",
                "--from",
                "0,0,0,0",
                "--to",
                "0.6,0.3,0.2,0.1",
            ],
        ),
        fresh(
            "simulate",
            &[
                "simulate",
                table.to_str().expect("UTF-8"),
                "--lr",
                "1",
                "--lt",
                "2",
            ],
        ),
        fresh("plan-car", &["plan", scen.to_str().expect("UTF-8")]),
        fresh("plan-trailer", &["plan", trailer.to_str().expect("UTF-8")]),
    ]);
    // `paper`: its figures.
    let paper = work.join("paper");
    hitch(&["paper", "--out", paper.to_str().expect("UTF-8")]);
    let mut ps: Vec<PathBuf> = std::fs::read_dir(&paper)
        .expect("paper figures")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    ps.sort();
    figures.extend(ps);
    let mut bad = vec![];
    let mut controls_caught = 0;
    for f in &figures {
        let (m, control) = compare(&chromium, f, &work);
        let (mean, ia, ib) = m;
        println!(
            "{:<28} mean block difference {mean:.4}, ink resvg {ia:.4} chromium {ib:.4}; without text {:.4} / {:.4}",
            f.file_name().and_then(|s| s.to_str()).unwrap_or("?"),
            control.0,
            control.1
        );
        if !passes(m) {
            bad.push(format!(
                "{}: mean {mean:.4}, ink {ia:.4} / {ib:.4}",
                f.display()
            ));
        }
        controls_caught += usize::from(!passes(control));
    }
    assert!(bad.is_empty(), "figures that differ or are blank: {bad:#?}");
    // The negative control is reported, not asserted: at these
    // tolerances a rendering that lost its text is caught for 13 of the
    // 31 figures only (those where text is a large share of the ink), so
    // the check finds blank, missized or grossly different figures, not
    // every missing label.
    println!(
        "negative control: {controls_caught} of {} text-less renderings fail the comparison",
        figures.len()
    );
}
