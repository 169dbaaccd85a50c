//! Occupancy bitmaps: a hand-written PGM (P2 ASCII and P5 binary) reader,
//! PNG images through the `png` crate ([`Pgm::from_png`]: grey levels, RGB
//! by luminance, alpha ignored, palettes expanded), and the conversion of
//! occupied pixels into axis-aligned rectangles.
//!
//! Conventions (those of ROS `map_server`): row 0 of the image is the *top*
//! of the map; pixel `(col, row)` covers the square
//! `[x₀ + col·h, x₀ + (col+1)·h] × [y₀ + (H−1−row)·h, y₀ + (H−row)·h]`
//! where `h` is the resolution in metres per pixel and `(x₀, y₀)` the origin
//! (the lower-left corner of the lower-left pixel). A pixel is occupied when
//! its value is below `threshold · maxval` (dark is occupied).

use crate::error::Error;
use crate::geom::Point;

/// A grey-level image as read from a PGM file.
#[derive(Debug, Clone, PartialEq)]
pub struct Pgm {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Largest grey value (`1..=65535`).
    pub maxval: u16,
    /// Pixel values, row-major, row 0 at the top.
    pub pixels: Vec<u16>,
}

/// Largest accepted image, in pixels (a 4096 × 4096 map).
pub const MAX_PIXELS: usize = 1 << 24;

impl Pgm {
    /// Decodes a map image by its signature: PNG (`\x89PNG`) or PGM.
    pub fn decode(bytes: &[u8], path: &str) -> Result<Pgm, Error> {
        if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
            Pgm::from_png(bytes, path)
        } else {
            Pgm::parse(bytes, path)
        }
    }

    /// Decodes a PNG image into grey levels: grey as is, RGB(A) by the
    /// luminance `(299 r + 587 g + 114 b)/1000` rounded, alpha ignored,
    /// palettes and bit depths below 8 expanded to 8 bits; `maxval` is 255
    /// for 8-bit and 65535 for 16-bit images. Errors are [`Error::Pgm`]
    /// (the variant of every map image).
    pub fn from_png(bytes: &[u8], path: &str) -> Result<Pgm, Error> {
        let bad = |reason: String| Error::Pgm {
            path: path.into(),
            reason,
        };
        let mut dec = png::Decoder::new(std::io::Cursor::new(bytes));
        dec.set_transformations(png::Transformations::EXPAND);
        let mut reader = dec
            .read_info()
            .map_err(|e| bad(format!("PNG header: {e}")))?;
        let (w, h) = reader.info().size();
        let (width, height) = (w as usize, h as usize);
        if width == 0 || height == 0 || width.saturating_mul(height) > MAX_PIXELS {
            return Err(bad(format!(
                "size {width}×{height} is empty or above {MAX_PIXELS} pixels"
            )));
        }
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| bad("PNG image too large".into()))?;
        let mut buf = vec![0u8; size];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| bad(format!("PNG data: {e}")))?;
        let channels = match info.color_type {
            png::ColorType::Grayscale => 1,
            png::ColorType::GrayscaleAlpha => 2,
            png::ColorType::Rgb => 3,
            png::ColorType::Rgba => 4,
            png::ColorType::Indexed => {
                return Err(bad("PNG palette was not expanded".into()));
            }
        };
        let wide = info.bit_depth == png::BitDepth::Sixteen;
        let bpc = if wide { 2 } else { 1 };
        let line = info.line_size;
        if line < width * channels * bpc || buf.len() < line * height {
            return Err(bad("PNG rows shorter than the image width".into()));
        }
        let mut pixels = Vec::with_capacity(width * height);
        for row in 0..height {
            let r = &buf[row * line..row * line + width * channels * bpc];
            for px in r.chunks_exact(channels * bpc) {
                let ch = |k: usize| -> u32 {
                    if wide {
                        u32::from(u16::from_be_bytes([px[2 * k], px[2 * k + 1]]))
                    } else {
                        u32::from(px[k])
                    }
                };
                let v = if channels >= 3 {
                    (299 * ch(0) + 587 * ch(1) + 114 * ch(2) + 500) / 1000
                } else {
                    ch(0)
                };
                // v ≤ 65535: a weighted mean of channels ≤ 65535.
                pixels.push(v.min(65535) as u16);
            }
        }
        Ok(Pgm {
            width,
            height,
            maxval: if wide { 65535 } else { 255 },
            pixels,
        })
    }

    /// Decodes a P2 or P5 PGM image; `path` only labels errors.
    pub fn parse(bytes: &[u8], path: &str) -> Result<Pgm, Error> {
        let bad = |reason: String| Error::Pgm {
            path: path.into(),
            reason,
        };
        let mut pos = 0usize;
        let magic = bytes.get(0..2).ok_or_else(|| bad("empty file".into()))?;
        let binary = match magic {
            b"P5" => true,
            b"P2" => false,
            _ => return Err(bad("not a PGM file (magic must be P2 or P5)".into())),
        };
        pos += 2;
        let mut header = [0usize; 3];
        for (k, slot) in header.iter_mut().enumerate() {
            let name = ["width", "height", "maxval"][k];
            *slot = match next_token(bytes, &mut pos) {
                None => return Err(bad(format!("missing {name} in the header"))),
                Some(Err(digits)) => {
                    return Err(bad(format!(
                        "{name} {digits} is too large (at most {MAX_PIXELS} pixels in all)"
                    )));
                }
                Some(Ok(v)) => v,
            };
        }
        let [width, height, maxval] = header;
        if width == 0 || height == 0 || width.saturating_mul(height) > MAX_PIXELS {
            return Err(bad(format!(
                "size {width}×{height} is empty or above {MAX_PIXELS} pixels"
            )));
        }
        if !(1..=65535).contains(&maxval) {
            return Err(bad(format!("maxval {maxval} is not in 1..=65535")));
        }
        let n = width * height;
        let mut pixels = Vec::with_capacity(n);
        if binary {
            // Exactly one whitespace byte after maxval.
            pos += 1;
            let bpp = if maxval < 256 { 1 } else { 2 };
            let data = bytes
                .get(pos..pos + n * bpp)
                .ok_or_else(|| bad(format!("pixel data too short: need {} bytes", n * bpp)))?;
            if bpp == 1 {
                pixels.extend(data.iter().map(|&b| b as u16));
            } else {
                pixels.extend(
                    data.chunks_exact(2)
                        .map(|c| u16::from_be_bytes([c[0], c[1]])),
                );
            }
        } else {
            for i in 0..n {
                let v = next_number(bytes, &mut pos)
                    .ok_or_else(|| bad(format!("pixel data too short: {i} of {n} values")))?;
                pixels.push(v.min(65535) as u16);
            }
        }
        if let Some(i) = pixels.iter().position(|&v| v as usize > maxval) {
            return Err(bad(format!("pixel {i} is {} > maxval {maxval}", pixels[i])));
        }
        Ok(Pgm {
            width,
            height,
            maxval: maxval as u16,
            pixels,
        })
    }

    /// Encodes as binary P5 (8-bit when `maxval < 256`).
    pub fn to_p5(&self) -> Vec<u8> {
        let mut out = format!("P5\n{} {}\n{}\n", self.width, self.height, self.maxval).into_bytes();
        for &v in &self.pixels {
            if self.maxval < 256 {
                out.push(v as u8);
            } else {
                out.extend(v.to_be_bytes());
            }
        }
        out
    }

    /// `occupied[row·width + col]` for pixel values `< threshold · maxval`.
    pub fn occupancy(&self, threshold: f64) -> Vec<bool> {
        let t = threshold * self.maxval as f64;
        self.pixels.iter().map(|&v| (v as f64) < t).collect()
    }
}

/// [`next_number`], telling a number too large for `usize` (`Err` with
/// its digits, shortened) from a missing one (`None`).
fn next_token(bytes: &[u8], pos: &mut usize) -> Option<Result<usize, String>> {
    let before = *pos;
    if let Some(v) = next_number(bytes, pos) {
        return Some(Ok(v));
    }
    // Re-scan: digits present but not a usize.
    *pos = before;
    loop {
        match bytes.get(*pos)? {
            b'#' => {
                while *bytes.get(*pos)? != b'\n' {
                    *pos += 1;
                }
            }
            c if c.is_ascii_whitespace() => *pos += 1,
            _ => break,
        }
    }
    let start = *pos;
    while bytes.get(*pos).is_some_and(u8::is_ascii_digit) {
        *pos += 1;
    }
    let digits = &bytes[start..*pos];
    if digits.is_empty() {
        return None;
    }
    let text = String::from_utf8_lossy(&digits[..digits.len().min(40)]).into_owned();
    Some(Err(if digits.len() > 40 {
        text + "…"
    } else {
        text
    }))
}

/// Skips whitespace and `#` comments, then reads a decimal number.
fn next_number(bytes: &[u8], pos: &mut usize) -> Option<usize> {
    loop {
        match bytes.get(*pos)? {
            b'#' => {
                while *bytes.get(*pos)? != b'\n' {
                    *pos += 1;
                }
            }
            c if c.is_ascii_whitespace() => *pos += 1,
            _ => break,
        }
    }
    let start = *pos;
    while bytes.get(*pos).is_some_and(u8::is_ascii_digit) {
        *pos += 1;
    }
    std::str::from_utf8(bytes.get(start..*pos)?)
        .ok()?
        .parse()
        .ok()
}

/// An occupancy bitmap placed in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyMap {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Metres per pixel.
    pub resolution: f64,
    /// World position of the lower-left corner of the lower-left pixel.
    pub origin: Point,
    /// The map's rotation about `origin` (radians, counter-clockwise; a ROS
    /// `map.yaml`'s origin yaw); pixel squares are axis-aligned in the
    /// map's own frame.
    pub yaw: f64,
    /// Occupied pixels, row-major, row 0 at the top.
    pub occupied: Vec<bool>,
}

impl OccupancyMap {
    /// The map of `pgm` thresholded at `threshold` (see the module docs).
    pub fn from_pgm(pgm: &Pgm, resolution: f64, origin: Point, threshold: f64) -> OccupancyMap {
        OccupancyMap {
            width: pgm.width,
            height: pgm.height,
            resolution,
            origin,
            yaw: 0.0,
            occupied: pgm.occupancy(threshold),
        }
    }

    /// `true` if pixel `(row, col)` is occupied (`false` outside the image
    /// or past the end of `occupied`).
    pub fn is_occupied(&self, row: usize, col: usize) -> bool {
        col < self.width
            && self
                .occupied
                .get(row.saturating_mul(self.width).saturating_add(col))
                .copied()
                .unwrap_or(false)
    }

    /// `true` if the world point lies in an occupied pixel (closed squares).
    pub fn occupied_at(&self, p: Point) -> bool {
        let p = if self.yaw == 0.0 {
            p
        } else {
            // Into the map's frame: turned by −yaw about the origin.
            let (s, c) = self.yaw.sin_cos();
            let (dx, dy) = (p[0] - self.origin[0], p[1] - self.origin[1]);
            [
                self.origin[0] + c * dx + s * dy,
                self.origin[1] - s * dx + c * dy,
            ]
        };
        let h = self.resolution;
        let fx = (p[0] - self.origin[0]) / h;
        let fy = (p[1] - self.origin[1]) / h;
        // A point on a pixel edge belongs to both neighbours.
        let cols = [fx.floor(), (fx - 1.0).ceil()];
        let rows_up = [fy.floor(), (fy - 1.0).ceil()];
        for c in cols {
            for r in rows_up {
                if c >= 0.0 && r >= 0.0 && (c as usize) < self.width && (r as usize) < self.height {
                    let row = self.height - 1 - r as usize;
                    if self.is_occupied(row, c as usize) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The occupied pixels as axis-aligned rectangles (counter-clockwise
    /// vertex lists) whose union is exactly the occupied set: runs of
    /// occupied pixels per row, merged with the run directly above when it
    /// has the same columns.
    pub fn rectangles(&self) -> Vec<[Point; 4]> {
        self.window(0, self.width, 0, self.height, usize::MAX)
    }

    /// The rectangles of [`OccupancyMap::rectangles`] that meet the open
    /// box `bounds = [x_min, y_min, x_max, y_max]`, computed on the pixels
    /// that meet it only (a map far outside the bounds costs nothing):
    /// rectangles crossing the bounds are cut at the first pixel column or
    /// row wholly outside, so their union with the complement of the
    /// bounds is that of all the map's rectangles.
    pub fn rectangles_in(&self, bounds: [f64; 4]) -> Vec<[Point; 4]> {
        let h = self.resolution;
        // Pixel columns c with [x₀ + c·h, x₀ + (c+1)·h] meeting (b₀, b₂),
        // widened by one pixel against rounding, then culled exactly.
        let span = |lo: f64, hi: f64, o: f64, n: usize| -> (usize, usize) {
            let a = ((lo - o) / h).floor() - 1.0;
            let b = ((hi - o) / h).ceil() + 1.0;
            let clamp = |v: f64| {
                if v <= 0.0 {
                    0
                } else if v >= n as f64 {
                    n
                } else {
                    v as usize
                }
            };
            (clamp(a), clamp(b))
        };
        let (c0, c1) = span(bounds[0], bounds[2], self.origin[0], self.width);
        // Rows count from the top: row r covers y-pixels H−1−r.
        let (y0, y1) = span(bounds[1], bounds[3], self.origin[1], self.height);
        let (r0, r1) = (self.height - y1, self.height - y0);
        // Past the obstacle cap the world refuses them anyway: stop there
        // (allowing for the rectangles of the one-pixel border culled below).
        let limit = crate::limits::MAX_OBSTACLES + 1 + 2 * (c1 - c0 + r1 - r0);
        self.window(c0, c1, r0, r1, limit)
            .into_iter()
            .filter(|r| {
                r[1][0] > bounds[0]
                    && r[0][0] < bounds[2]
                    && r[2][1] > bounds[1]
                    && r[0][1] < bounds[3]
            })
            .collect()
    }

    /// The rectangles of the pixels in columns `c0..c1`, rows `r0..r1`
    /// (the extraction stops once more than `limit` are found).
    fn window(&self, c0: usize, c1: usize, r0: usize, r1: usize, limit: usize) -> Vec<[Point; 4]> {
        // (col0, col1, row_top, row_bottom) of open rectangles, by column span.
        let mut done: Vec<(usize, usize, usize, usize)> = Vec::new();
        let mut open: Vec<(usize, usize, usize, usize)> = Vec::new();
        for row in r0..r1 {
            let mut runs = Vec::new();
            let mut col = c0;
            while col < c1 {
                if self.is_occupied(row, col) {
                    let c0 = col;
                    while col < c1 && self.is_occupied(row, col) {
                        col += 1;
                    }
                    runs.push((c0, col));
                } else {
                    col += 1;
                }
            }
            // `open` and `runs` are sorted by column and disjoint: a merge
            // pairs each run with the open rectangle of the same span.
            let mut next = Vec::with_capacity(runs.len());
            let mut j = 0;
            for (c0, c1) in runs {
                while j < open.len() && open[j].0 < c0 {
                    done.push(open[j]);
                    j += 1;
                }
                if j < open.len() && open[j].0 == c0 && open[j].1 == c1 {
                    let mut r = open[j];
                    r.3 = row + 1;
                    next.push(r);
                    j += 1;
                } else {
                    next.push((c0, c1, row, row + 1));
                }
            }
            done.extend_from_slice(&open[j..]);
            open = next;
            if done.len() + open.len() > limit {
                break;
            }
        }
        done.append(&mut open);
        done.sort_unstable();
        let h = self.resolution;
        done.into_iter()
            .map(|(c0, c1, r0, r1)| {
                let x0 = self.origin[0] + c0 as f64 * h;
                let x1 = self.origin[0] + c1 as f64 * h;
                let y0 = self.origin[1] + (self.height - r1) as f64 * h;
                let y1 = self.origin[1] + (self.height - r0) as f64 * h;
                [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p2_and_p5_agree_and_rectangles_cover_exactly() {
        let p2 = b"P2\n# a comment\n4 3\n255\n0 0 255 255\n0 0 255 0\n255 255 255 0\n";
        let a = Pgm::parse(p2, "a.pgm").unwrap();
        let b = Pgm::parse(&a.to_p5(), "b.pgm").unwrap();
        assert_eq!(a, b);
        let m = OccupancyMap::from_pgm(&a, 0.5, [1.0, 2.0], 0.5);
        let rects = m.rectangles();
        assert_eq!(rects.len(), 2); // 2×2 block top-left, and col 3 rows 1–2
        for row in 0..3 {
            for col in 0..4 {
                let p = [
                    1.0 + (col as f64 + 0.5) * 0.5,
                    2.0 + (2.0 - row as f64 + 0.5) * 0.5,
                ];
                let inside = rects.iter().any(|r| crate::geom::point_in_polygon(p, r));
                assert_eq!(inside, m.occupied[row * 4 + col], "{row} {col}");
                assert_eq!(m.occupied_at(p), inside);
            }
        }
        assert!(Pgm::parse(b"P5\n4 3\n255\n\0\0", "short.pgm").is_err());
        assert!(Pgm::parse(b"P6\n1 1\n255\n\0", "ppm").is_err());
        assert!(Pgm::parse(b"P2\n1 1\n9\n10\n", "over").is_err());
    }
}
