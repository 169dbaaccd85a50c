//! Writing a figure: the SVG of `--svg FILE` and, rendered from the same
//! SVG by the `resvg` crate, the PNG of `--png FILE`.
//!
//! resvg is a maintained, dependency-light SVG renderer (tiny-skia
//! raster back end, text laid out with the system fonts); a rasterizer of
//! our own would need text shaping and anti-aliasing that it already has.

use std::path::Path;

use anyhow::Context;

/// The families tried for the figures' generic `sans-serif` (fontdb maps
/// it to Arial, which a Linux machine seldom has), first found wins.
const SANS: [&str; 6] = [
    "DejaVu Sans",
    "Liberation Sans",
    "Noto Sans",
    "FreeSans",
    "Arial",
    "Helvetica",
];

/// The system fonts, with `sans-serif` set to one that is installed (else
/// to the first family found, so that text is drawn in some font).
pub(crate) fn fonts() -> resvg::usvg::FontdbResolver {
    resvg::usvg::FontdbResolver::new(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_system_fonts();
        let has = |name: &str| {
            db.faces()
                .any(|f| f.families.iter().any(|(n, _)| n == name))
        };
        let pick = SANS
            .iter()
            .find(|n| has(n))
            .map(|n| (*n).to_string())
            .or_else(|| {
                db.faces()
                    .next()
                    .and_then(|f| f.families.first().map(|(n, _)| n.clone()))
            });
        if let Some(name) = pick {
            db.set_sans_serif_family(name.clone());
            db.set_serif_family(name);
        }
        db
    })
}

/// Render `svg` to PNG bytes at `scale` pixels per SVG unit, on white.
///
/// # Errors
/// The SVG does not parse, or its size is empty or too large.
pub(crate) fn png_bytes(svg: &str, scale: f32) -> anyhow::Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let fonts = fonts();
    let resolvers = usvg::Resolvers {
        font: &fonts,
        ..usvg::Resolvers::default()
    };
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default(), &resolvers)
        .context("parsing the SVG for the PNG")?;
    let size = tree.size().to_int_size().scale_by(scale).with_context(|| {
        format!(
            "the drawing's size {:?} cannot be scaled by {scale}",
            tree.size()
        )
    })?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .with_context(|| format!("a {}×{} image", size.width(), size.height()))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().context("encoding the PNG")
}

/// Write `svg` to `svg_file` and its rendering to `png_file`, each if
/// given.
pub(crate) fn write(
    svg: &str,
    svg_file: Option<&Path>,
    png_file: Option<&Path>,
) -> anyhow::Result<()> {
    if let Some(f) = svg_file {
        std::fs::write(f, svg).with_context(|| format!("writing {}", f.display()))?;
    }
    if let Some(f) = png_file {
        let bytes = png_bytes(svg, 1.0)?;
        std::fs::write(f, bytes).with_context(|| format!("writing {}", f.display()))?;
    }
    Ok(())
}
