//! ROS maps: the `map.yaml` of `map_server` / `map_saver`, the occupancy
//! of its image in the three modes `map_server` defines (`trinary`,
//! `scale`, `raw`), unknown cells, a rotated map (`yaw ≠ 0`), and inflation
//! by an exact Euclidean distance transform.
//!
//! A `map.yaml` as `map_saver` writes it:
//!
//! ```yaml
//! image: warehouse.pgm
//! resolution: 0.050000
//! origin: [-10.000000, -10.000000, 0.000000]
//! negate: 0
//! occupied_thresh: 0.65
//! free_thresh: 0.196
//! ```
//!
//! `image` is relative to the yaml file; `origin` is the world pose
//! `(x, y, yaw)` of the lower-left corner of the lower-left pixel: the map
//! is turned by `yaw` (radians, counter-clockwise) about that corner, and
//! its occupied pixels enter the world as exactly those turned squares
//! ([`world_rectangles`]).
//!
//! **Cell values** ([`MapYaml::value`]), as `map_server` computes them: the
//! pixel's grey level `c` in `0..=255` (a 16-bit image scaled to 255),
//! `255 − c` when `negate: 1`, and its occupancy `p = (255 − c)/255`.
//!
//! * `mode: trinary` (the default): `100` (occupied) when
//!   `p > occupied_thresh`, `0` (free) when `p < free_thresh`, else `−1`
//!   (unknown: grey 205 of a `map_saver` image).
//! * `mode: scale`: `100` and `0` as in trinary; between the thresholds the
//!   value `round(99 (p − free_thresh)/(occupied_thresh − free_thresh))`,
//!   a cost in `0..=99`, not unknown (an image has no alpha here, so no
//!   cell is unknown).
//! * `mode: raw`: the value is `c` itself (`0..=255`); the thresholds are
//!   not used.
//!
//! **Occupied**, in hitch's two-valued world, means what `costmap_2d`'s
//! static layer makes lethal: a value `≥ 100`; a value `−1` (trinary) or
//! `255` (raw) is unknown — occupied unless the scenario says
//! `unknown = "free"`; every other value (`0..=99`, a scale or raw cost)
//! is free.
//!
//! **Why a small parser and not a YAML crate.** The file is seven flat
//! `key: value` lines (one flow list); `serde_yaml` is deprecated and its
//! forks bring a C-derived YAML stack for that. The parser here accepts
//! exactly that subset (`#` comments, quoted or bare scalars, one-line
//! `[a, b, c]` lists) and names the key and the line of anything else.

use crate::error::Error;

/// The fields of a `map.yaml`.
#[derive(Debug, Clone, PartialEq)]
pub struct MapYaml {
    /// The image file, as written (relative to the yaml file's folder).
    pub image: String,
    /// Metres per pixel.
    pub resolution: f64,
    /// `[x, y, yaw]` of the lower-left corner of the lower-left pixel.
    pub origin: [f64; 3],
    /// `true` for `negate: 1` (white is occupied).
    pub negate: bool,
    /// Occupied when the occupancy probability is above this.
    pub occupied_thresh: f64,
    /// Free when the occupancy probability is below this.
    pub free_thresh: f64,
    /// How pixels become cell values (module docs).
    pub mode: Mode,
}

/// The `mode` of a `map.yaml` (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Mode {
    /// Occupied, free or unknown by the two thresholds (the default).
    #[default]
    Trinary,
    /// Occupied and free by the thresholds, a cost `0..=99` between them.
    Scale,
    /// The grey level is the value.
    Raw,
}

/// The cell value `map_server` gives an unknown cell in trinary mode.
pub const UNKNOWN: i16 = -1;
/// The raw value of an unknown cell (`costmap_2d`'s `NO_INFORMATION`).
pub const RAW_UNKNOWN: i16 = 255;
/// Cell values from this up are occupied (`costmap_2d`'s lethal threshold).
pub const LETHAL: i16 = 100;

impl MapYaml {
    /// Parses a `map.yaml` (see the module docs); `path` labels errors.
    pub fn parse(text: &str, path: &str) -> Result<MapYaml, Error> {
        let parse_err = |line: usize, message: String| Error::Parse {
            path: path.into(),
            message: format!("line {line}: {message}"),
        };
        let invalid = |field: &str, reason: String| Error::Invalid {
            field: format!("{path}: {field}"),
            reason,
        };
        let mut image = None;
        let mut resolution = None;
        let mut origin = None;
        let mut negate = false;
        let mut occupied_thresh = 0.65;
        let mut free_thresh = 0.196;
        let mut mode = Mode::Trinary;
        let mut seen: Vec<String> = Vec::new();
        for (k, raw) in text.lines().enumerate() {
            let line = k + 1;
            let body = strip_comment(raw).trim_end();
            if body.trim().is_empty() || body.trim() == "---" {
                continue;
            }
            if body.starts_with([' ', '\t']) {
                return Err(parse_err(
                    line,
                    "nested values are not part of a map.yaml".into(),
                ));
            }
            let Some((key, value)) = body.split_once(':') else {
                return Err(parse_err(
                    line,
                    format!("expected `key: value`, got `{body}`"),
                ));
            };
            let (key, value) = (key.trim(), unquote(value.trim()));
            if seen.iter().any(|s| s == key) {
                return Err(parse_err(line, format!("`{key}` is given twice")));
            }
            seen.push(key.to_string());
            let number = |v: &str| -> Result<f64, Error> {
                v.trim()
                    .parse::<f64>()
                    .map_err(|_| parse_err(line, format!("`{key}`: `{v}` is not a number")))
            };
            match key {
                "image" => image = Some(value.to_string()),
                "resolution" => resolution = Some(number(value)?),
                "origin" => {
                    let inner = value
                        .strip_prefix('[')
                        .and_then(|v| v.strip_suffix(']'))
                        .ok_or_else(|| {
                            parse_err(
                                line,
                                format!("`origin`: `{value}` is not a list [x, y, yaw]"),
                            )
                        })?;
                    let items: Vec<f64> = inner.split(',').map(number).collect::<Result<_, _>>()?;
                    let o: [f64; 3] = items.as_slice().try_into().map_err(|_| {
                        invalid(
                            "origin",
                            format!("expected 3 numbers [x, y, yaw], got {}", items.len()),
                        )
                    })?;
                    origin = Some(o);
                }
                "negate" => {
                    negate = match value {
                        "0" | "false" => false,
                        "1" | "true" => true,
                        _ => return Err(invalid("negate", format!("`{value}` is not 0 or 1"))),
                    }
                }
                "occupied_thresh" => occupied_thresh = number(value)?,
                "free_thresh" => free_thresh = number(value)?,
                "mode" => {
                    mode = match value {
                        "trinary" => Mode::Trinary,
                        "scale" => Mode::Scale,
                        "raw" => Mode::Raw,
                        _ => {
                            return Err(invalid(
                                "mode",
                                format!(
                                    "`{value}` is not a map_server mode (trinary, scale or raw)"
                                ),
                            ));
                        }
                    }
                }
                _ => return Err(parse_err(line, format!("unknown key `{key}`"))),
            }
        }
        let image = image.ok_or_else(|| invalid("image", "missing".into()))?;
        let resolution = resolution.ok_or_else(|| invalid("resolution", "missing".into()))?;
        let origin = origin.ok_or_else(|| invalid("origin", "missing".into()))?;
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(invalid(
                "resolution",
                format!("{resolution} is not a positive number"),
            ));
        }
        if !origin.iter().all(|v| v.is_finite()) {
            return Err(invalid("origin", format!("{origin:?} is not finite")));
        }
        if origin[2].abs() > 1e6 {
            return Err(invalid(
                "origin",
                format!("yaw {} is outside the domain |yaw| <= 1e6 rad", origin[2]),
            ));
        }
        if !(0.0..=1.0).contains(&occupied_thresh)
            || !(0.0..=1.0).contains(&free_thresh)
            || free_thresh > occupied_thresh
        {
            return Err(invalid(
                "occupied_thresh",
                format!(
                    "need 0 ≤ free_thresh ({free_thresh}) ≤ occupied_thresh ({occupied_thresh}) ≤ 1"
                ),
            ));
        }
        Ok(MapYaml {
            image,
            resolution,
            origin,
            negate,
            occupied_thresh,
            free_thresh,
            mode,
        })
    }

    /// The `map_server` cell value of a pixel of grey level `v` out of
    /// `maxval` (module docs): `−1` unknown or `0..=100` (trinary, scale),
    /// `0..=255` (raw).
    pub fn value(&self, v: u16, maxval: u16) -> i16 {
        let m = f64::from(maxval.max(1));
        let mut c = f64::from(v.min(maxval)) * 255.0 / m;
        if self.negate {
            c = 255.0 - c;
        }
        if self.mode == Mode::Raw {
            return c.round() as i16;
        }
        let p = (255.0 - c) / 255.0;
        if p > self.occupied_thresh {
            LETHAL
        } else if p < self.free_thresh {
            0
        } else if self.mode == Mode::Scale {
            let span = self.occupied_thresh - self.free_thresh;
            if span > 0.0 {
                (99.0 * (p - self.free_thresh) / span).round() as i16
            } else {
                0
            }
        } else {
            UNKNOWN
        }
    }

    /// The occupancy of each pixel of `pgm` (row-major, row 0 at the top):
    /// a value of at least [`LETHAL`], or unknown and `unknown_occupied`
    /// (see the module docs).
    pub fn occupancy(&self, pgm: &crate::bitmap::Pgm, unknown_occupied: bool) -> Vec<bool> {
        let unknown = if self.mode == Mode::Raw {
            RAW_UNKNOWN
        } else {
            UNKNOWN
        };
        pgm.pixels
            .iter()
            .map(|&v| {
                let c = self.value(v, pgm.maxval);
                if c == unknown {
                    unknown_occupied
                } else {
                    c >= LETHAL
                }
            })
            .collect()
    }
}

/// The map's occupied pixels that meet the world box `bounds = [x_min,
/// y_min, x_max, y_max]`, as polygons in the world frame: the rectangles
/// of [`crate::bitmap::OccupancyMap::rectangles_in`] (exact union of the
/// occupied pixels) turned by `map.yaw` about `map.origin`. With `yaw = 0`
/// these are the axis-aligned rectangles themselves.
pub fn world_rectangles(
    map: &crate::bitmap::OccupancyMap,
    bounds: [f64; 4],
) -> Vec<[crate::geom::Point; 4]> {
    let yaw = map.yaw;
    if yaw == 0.0 {
        return map.rectangles_in(bounds);
    }
    let (s, c) = yaw.sin_cos();
    let o = map.origin;
    // The bounds' corners in the map's frame (turned by −yaw): their box.
    let corners = [
        [bounds[0], bounds[1]],
        [bounds[2], bounds[1]],
        [bounds[2], bounds[3]],
        [bounds[0], bounds[3]],
    ];
    let local: Vec<[f64; 2]> = corners
        .iter()
        .map(|p| {
            let (dx, dy) = (p[0] - o[0], p[1] - o[1]);
            [o[0] + c * dx + s * dy, o[1] - s * dx + c * dy]
        })
        .collect();
    let lo = |k: usize| local.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
    let hi = |k: usize| local.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max);
    map.rectangles_in([lo(0), lo(1), hi(0), hi(1)])
        .into_iter()
        .map(|r| {
            r.map(|p| {
                let (dx, dy) = (p[0] - o[0], p[1] - o[1]);
                [o[0] + c * dx - s * dy, o[1] + s * dx + c * dy]
            })
        })
        .collect()
}

fn strip_comment(line: &str) -> &str {
    // A `#` starts a comment outside quotes.
    let mut quote = None;
    for (i, c) in line.char_indices() {
        match (c, quote) {
            ('"' | '\'', None) => quote = Some(c),
            (q, Some(open)) if q == open => quote = None,
            ('#', None) => return &line[..i],
            _ => {}
        }
    }
    line
}

fn unquote(v: &str) -> &str {
    for q in ['"', '\''] {
        if let Some(inner) = v.strip_prefix(q).and_then(|s| s.strip_suffix(q)) {
            return inner;
        }
    }
    v
}

/// Squared Euclidean distance, in pixels², from each pixel centre to the
/// nearest `true` pixel centre (`+∞` when there is none): the exact
/// distance transform of Felzenszwalb and Huttenlocher (2012), one pass of
/// the lower envelope of parabolas per column and then per row, `O(w·h)`.
pub fn distance_transform(width: usize, height: usize, set: &[bool]) -> Vec<f64> {
    let mut f: Vec<f64> = set
        .iter()
        .map(|&s| if s { 0.0 } else { f64::INFINITY })
        .collect();
    let n = width.max(height);
    let (mut line, mut out) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
    for x in 0..width {
        for y in 0..height {
            line[y] = f[y * width + x];
        }
        edt_1d(&line[..height], &mut out[..height], &mut v, &mut z);
        for y in 0..height {
            f[y * width + x] = out[y];
        }
    }
    for y in 0..height {
        line[..width].copy_from_slice(&f[y * width..(y + 1) * width]);
        edt_1d(&line[..width], &mut out[..width], &mut v, &mut z);
        f[y * width..(y + 1) * width].copy_from_slice(&out[..width]);
    }
    f
}

/// `d(q) = min_p ((q − p)² + f(p))` by the lower envelope of parabolas.
fn edt_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    // Only finite samples carry parabolas.
    let mut k: isize = -1;
    for q in 0..n {
        if !f[q].is_finite() {
            continue;
        }
        let fq = f[q] + (q * q) as f64;
        loop {
            if k < 0 {
                k = 0;
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                break;
            }
            let p = v[k as usize];
            let s = (fq - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= z[k as usize] {
                k -= 1;
                continue;
            }
            k += 1;
            v[k as usize] = q;
            z[k as usize] = s;
            z[k as usize + 1] = f64::INFINITY;
            break;
        }
    }
    if k < 0 {
        d.iter_mut().for_each(|x| *x = f64::INFINITY);
        return;
    }
    let mut j = 0usize;
    for (q, dq) in d.iter_mut().enumerate() {
        while z[j + 1] < q as f64 {
            j += 1;
        }
        let p = v[j];
        let dx = q as f64 - p as f64;
        *dq = dx * dx + f[p];
    }
}

/// `occupied` grown by `radius_px` pixels: a pixel becomes occupied when
/// its centre is within `radius_px` of an occupied pixel's centre.
pub fn inflate(width: usize, height: usize, occupied: &[bool], radius_px: f64) -> Vec<bool> {
    if radius_px <= 0.0 {
        return occupied.to_vec();
    }
    let r2 = radius_px * radius_px;
    distance_transform(width, height, occupied)
        .into_iter()
        .map(|d| d <= r2)
        .collect()
}
