//! The obstacle index: a uniform bucket grid over the obstacles' bounding
//! boxes, so that clearance and occupancy queries touch only the obstacles
//! near the query instead of all of them.
//!
//! **Layout.** The grid covers the world's bounds with `nx × ny` square
//! cells of side `h`, where `h` is the larger of the median obstacle extent
//! and `sqrt(area / (4n + 64))` (so at most about `4n + 64` cells for `n`
//! obstacles). Each obstacle is registered in every cell its bounding box
//! (clipped to the bounds) overlaps; an obstacle that would cover more than
//! [`LARGE`] cells is kept in a short list checked on every query instead.
//! Obstacles entirely outside the open bounds are never nearer than the
//! bounds' complement and are not registered (queries outside the bounds
//! use the linear scan, see `World`).
//!
//! **Search.** A query with bounding box `q` visits the cells of `q`'s cell
//! range (ring 0), then the rings of cells at Chebyshev distance
//! `k = 1, 2, …` from it. An obstacle not met in rings `0..=k` lies in cells
//! at least `k` cells away, at distance `≥ k·h` from `q`; the search stops
//! after ring `k` once `(k − 1)·h` (one ring of safety against rounding in
//! the cell arithmetic) exceeds the best distance plus a slack. Within a
//! ring, candidates are taken in the order of a lower bound of their
//! distance (the box distance, and for a footprint also the distance to
//! its circumscribed disk) and evaluated exactly while that bound does not
//! exceed the best distance plus the slack. The slack (`1e-9` of the coordinates'
//! magnitude) is far above the rounding of the box and the exact
//! distances, so no obstacle the linear scan would take is skipped: the
//! result is the minimum over *all* obstacles, bit for bit, with ties
//! broken to the lowest index, as in the linear scan.
//!
//! **Cost.** Per query, the cells of the rings up to the clearance divided
//! by `h`, and the obstacles registered there — independent of the number
//! of obstacles elsewhere. Memory: one `u32` per (obstacle, cell) pair plus
//! one `u32` offset per cell.

use crate::geom;
use crate::world::Obstacle;

/// Obstacles whose box covers more cells than this are checked on every
/// query (a short list) rather than registered cell by cell.
pub(crate) const LARGE: usize = 64;

/// The bucket grid (compressed: `start[c]..start[c + 1]` indexes `items`).
#[derive(Debug, Clone)]
pub(crate) struct Index {
    origin: [f64; 2],
    h: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
    large: Vec<u32>,
    /// Rounding allowance for the pruning tests (see the module docs).
    pub(crate) slack: f64,
}

impl Index {
    /// Builds the grid for `boxes` (the obstacles' bounding boxes) inside
    /// `bounds`.
    pub(crate) fn build(bounds: [f64; 4], obstacles: &[Obstacle], boxes: &[[f64; 4]]) -> Index {
        let (wx, wy) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let inside: Vec<usize> = (0..boxes.len())
            .filter(|&i| {
                let b = boxes[i];
                b[2] > bounds[0] && b[0] < bounds[2] && b[3] > bounds[1] && b[1] < bounds[3]
            })
            .collect();
        let n = inside.len();
        let mut extents: Vec<f64> = inside
            .iter()
            .map(|&i| {
                let b = clip(boxes[i], bounds);
                (b[2] - b[0]).max(b[3] - b[1])
            })
            .collect();
        let median = if extents.is_empty() {
            0.0
        } else {
            let m = extents.len() / 2;
            *extents.select_nth_unstable_by(m, |a, b| a.total_cmp(b)).1
        };
        let floor = (wx * wy / (4 * n + 64) as f64).sqrt();
        let mut h = median.max(floor);
        if !(h.is_finite() && h > 0.0) {
            h = wx.max(wy);
        }
        let nx = ((wx / h).ceil() as usize).clamp(1, 1 << 15);
        let ny = ((wy / h).ceil() as usize).clamp(1, 1 << 15);
        let h = h.max(wx / nx as f64).max(wy / ny as f64);
        let mut idx = Index {
            origin: [bounds[0], bounds[1]],
            h,
            nx,
            ny,
            start: Vec::new(),
            items: Vec::new(),
            large: Vec::new(),
            slack: 0.0,
        };
        let mut magnitude = bounds.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for &i in &inside {
            magnitude = magnitude.max(boxes[i].iter().fold(0.0f64, |m, v| m.max(v.abs())));
            if let Obstacle::Disk { radius, .. } = obstacles[i] {
                magnitude = magnitude.max(radius);
            }
        }
        idx.slack = 1e-9 * magnitude;
        // Counting sort into cells.
        let mut count = vec![0u32; nx * ny + 1];
        let mut registered = Vec::with_capacity(n);
        for &i in &inside {
            let r = idx.range(boxes[i]);
            let cells = (r[2] - r[0] + 1) * (r[3] - r[1] + 1);
            if cells > LARGE {
                idx.large.push(i as u32);
                continue;
            }
            registered.push((i, r));
            for y in r[1]..=r[3] {
                for x in r[0]..=r[2] {
                    count[y * nx + x + 1] += 1;
                }
            }
        }
        for c in 1..count.len() {
            count[c] += count[c - 1];
        }
        let mut fill = count.clone();
        idx.items = vec![0; count[nx * ny] as usize];
        for (i, r) in registered {
            for y in r[1]..=r[3] {
                for x in r[0]..=r[2] {
                    let c = y * nx + x;
                    idx.items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        idx.start = count;
        idx
    }

    fn cell_x(&self, v: f64) -> usize {
        let f = ((v - self.origin[0]) / self.h).floor();
        if f >= 0.0 {
            (f as usize).min(self.nx - 1)
        } else {
            0
        }
    }

    fn cell_y(&self, v: f64) -> usize {
        let f = ((v - self.origin[1]) / self.h).floor();
        if f >= 0.0 {
            (f as usize).min(self.ny - 1)
        } else {
            0
        }
    }

    /// Cell range `[x0, y0, x1, y1]` (inclusive, clamped) of a box.
    fn range(&self, b: [f64; 4]) -> [usize; 4] {
        [
            self.cell_x(b[0]),
            self.cell_y(b[1]),
            self.cell_x(b[2]),
            self.cell_y(b[3]),
        ]
    }

    fn cell(&self, x: usize, y: usize) -> &[u32] {
        let c = y * self.nx + x;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// The obstacles whose box may contain the point `p` (with repeats
    /// only across the large list; every obstacle registered in `p`'s cell).
    pub(crate) fn at_point(&self, p: [f64; 2]) -> impl Iterator<Item = usize> + '_ {
        self.cell(self.cell_x(p[0]), self.cell_y(p[1]))
            .iter()
            .chain(&self.large)
            .map(|&i| i as usize)
    }

    /// Visits candidate obstacles for a query box `q` in rings of growing
    /// distance: `batch(ids)` is called with the obstacles registered in
    /// each ring (the large list first; an obstacle may repeat across
    /// rings), until `best() + slack < (k − 1)·h` after ring `k`, where
    /// `best` is re-read after every ring (it decreases as `batch` finds
    /// nearer obstacles). `offset` is subtracted from ring distances
    /// (a disk query's radius).
    pub(crate) fn search(
        &self,
        q: [f64; 4],
        offset: f64,
        best: impl Fn() -> f64,
        mut batch: impl FnMut(&mut Vec<usize>),
    ) {
        let mut ids: Vec<usize> = self.large.iter().map(|&i| i as usize).collect();
        if !ids.is_empty() {
            batch(&mut ids);
        }
        let r = self.range(q);
        let mut k = 0usize;
        loop {
            ids.clear();
            let x0 = r[0].saturating_sub(k);
            let y0 = r[1].saturating_sub(k);
            let x1 = (r[2] + k).min(self.nx - 1);
            let y1 = (r[3] + k).min(self.ny - 1);
            // The ring: rows at distance k whole, the columns at distance
            // k between them (clamped rows and columns were visited before).
            for y in y0..=y1 {
                let full_row = k == 0 || y + k == r[1] || y == r[3] + k;
                if full_row {
                    for x in x0..=x1 {
                        ids.extend(self.cell(x, y).iter().map(|&i| i as usize));
                    }
                } else {
                    if x0 + k == r[0] {
                        ids.extend(self.cell(x0, y).iter().map(|&i| i as usize));
                    }
                    if x1 == r[2] + k && x1 != x0 {
                        ids.extend(self.cell(x1, y).iter().map(|&i| i as usize));
                    }
                }
            }
            if !ids.is_empty() {
                batch(&mut ids);
            }
            let covered = x0 == 0 && y0 == 0 && x1 == self.nx - 1 && y1 == self.ny - 1;
            if covered {
                return;
            }
            let reach = (k as f64 - 1.0) * self.h - offset;
            if reach > best() + self.slack {
                return;
            }
            k += 1;
        }
    }
}

/// `b` intersected with `bounds` (assumes they overlap).
fn clip(b: [f64; 4], bounds: [f64; 4]) -> [f64; 4] {
    [
        b[0].max(bounds[0]),
        b[1].max(bounds[1]),
        b[2].min(bounds[2]),
        b[3].min(bounds[3]),
    ]
}

/// The lower bound used to skip an obstacle: its box distance to `q`.
#[inline]
pub(crate) fn box_distance(bb: [f64; 4], q: [f64; 4]) -> f64 {
    geom::bbox_distance(bb, q)
}

/// Cells of the distance field by default (at most; the cell is the side
/// of a square of `area / FIELD_CELLS`), when no lattice was set
/// ([`crate::World::set_field_grid`]).
const FIELD_CELLS: f64 = 262_144.0;

/// A distance field over the world's bounds, for cheap *lower bounds* of
/// the distance to the obstacles (not the bounds' complement).
///
/// **Raster.** Square cells of side `g` on a lattice (by default with a
/// corner at the bounds' lower-left corner; an occupancy map's own pixel
/// lattice when one was set) cover the bounds. A cell is *marked* when it
/// may hold an obstacle point: for an axis-aligned rectangle (a map's
/// pixels) when the rectangle meets the cell's square shrunk by `τ`
/// (`τ = 1e-6 g`; on the map's own lattice exactly its occupied pixels),
/// for any other obstacle when the cell's centre is within `g/√2` of it.
/// Either way every obstacle point `o` inside the field lies within
/// `g/√2 + 3τ` of a marked centre (a rectangle at least `4τ` thick has a
/// point within `2√2 τ` of `o` at least `τ` inside a cell's square; a
/// thinner one is marked by the disk rule). The exact Euclidean distance
/// transform ([`crate::ros::distance_transform`], Felzenszwalb &
/// Huttenlocher) gives, per cell `a`, the distance `D(a)` from its centre
/// `c_a` to the nearest marked centre.
///
/// **Bound.** For `p` in cell `a` and its nearest obstacle point `o`
/// (within `g/√2 + 3τ` of a marked centre `c_b`), `|p − o| ≥ |c_a − c_b| −
/// |p − c_a| − |o − c_b| ≥ D(a) − |p − c_a| − g/√2 − 3τ`: [`Field::lower`]
/// returns that (less a rounding allowance), and [`Field::upper`] `D(a) +
/// |p − c_a| + g/√2`, at least the distance (a marked cell's centre is
/// within `g/√2` of an obstacle point).
///
/// **Memory.** One `f32` per cell (`D` rounded, covered by a relative
/// allowance of `1e-6`): 4 MB for a 1000 × 1000 map at its pixel size.
#[derive(Debug, Clone)]
pub(crate) struct Field {
    origin: [f64; 2],
    pub(crate) g: f64,
    nx: usize,
    ny: usize,
    /// `D(a)` per cell (metres; `+∞` without obstacles).
    d: Vec<f32>,
    /// Absolute allowance: `3τ` and the rounding of the cell arithmetic
    /// (`1e-9` of the coordinates' magnitude).
    slack: f64,
    inv_g: f64,
}

/// `true` for a polygon of four vertices whose edges are axis-parallel
/// (an axis-aligned rectangle, e.g. a map's pixels).
fn axis_rectangle(o: &Obstacle) -> bool {
    let Obstacle::Polygon { points } = o else {
        return false;
    };
    points.len() == 4
        && (0..4).all(|k| {
            let (a, b) = (points[k], points[(k + 1) % 4]);
            #[allow(clippy::float_cmp)]
            let parallel = a[0] == b[0] || a[1] == b[1];
            parallel
        })
}

impl Field {
    /// The field of `obstacles` (boxes `boxes`) over `bounds`, on the
    /// lattice `grid = (corner, cell side)` or, with `None`, on cells of
    /// the side of a square of `area / FIELD_CELLS` from the bounds'
    /// lower-left corner (at most `2^14` cells a side).
    pub(crate) fn build(
        bounds: [f64; 4],
        obstacles: &[Obstacle],
        boxes: &[[f64; 4]],
        grid: Option<([f64; 2], f64)>,
    ) -> Field {
        let (wx, wy) = (bounds[2] - bounds[0], bounds[3] - bounds[1]);
        let (origin, g, nx, ny) = match grid {
            Some((o, g)) => {
                let i0 = ((bounds[0] - o[0]) / g).floor();
                let j0 = ((bounds[1] - o[1]) / g).floor();
                let origin = [o[0] + i0 * g, o[1] + j0 * g];
                let nx = (((bounds[2] - origin[0]) / g).ceil() as usize).max(1);
                let ny = (((bounds[3] - origin[1]) / g).ceil() as usize).max(1);
                (origin, g, nx, ny)
            }
            None => {
                let mut g = (wx * wy / FIELD_CELLS).sqrt();
                if !(g.is_finite() && g > 0.0) {
                    g = wx.max(wy);
                }
                let nx = ((wx / g).ceil() as usize).clamp(1, 1 << 14);
                let ny = ((wy / g).ceil() as usize).clamp(1, 1 << 14);
                let g = g.max(wx / nx as f64).max(wy / ny as f64);
                ([bounds[0], bounds[1]], g, nx, ny)
            }
        };
        let magnitude = bounds
            .iter()
            .chain(&origin)
            .fold(1.0f64, |m, v| m.max(v.abs()));
        let tau = 1e-6 * g;
        let reach = g * std::f64::consts::FRAC_1_SQRT_2 * (1.0 + 1e-9);
        let mut marked = vec![false; nx * ny];
        let cell_of = |v: f64, o: f64, n: usize| -> usize {
            let f = ((v - o) / g).floor();
            if f >= 0.0 { (f as usize).min(n - 1) } else { 0 }
        };
        let top = [origin[0] + nx as f64 * g, origin[1] + ny as f64 * g];
        for (o, b) in obstacles.iter().zip(boxes) {
            if !(b[2] >= origin[0] && b[0] <= top[0] && b[3] >= origin[1] && b[1] <= top[1]) {
                continue;
            }
            let boxed = axis_rectangle(o) && b[2] - b[0] >= 4.0 * tau && b[3] - b[1] >= 4.0 * tau;
            let (x0, x1) = (
                cell_of(b[0] - g, origin[0], nx),
                cell_of(b[2] + g, origin[0], nx),
            );
            let (y0, y1) = (
                cell_of(b[1] - g, origin[1], ny),
                cell_of(b[3] + g, origin[1], ny),
            );
            for y in y0..=y1 {
                let ylo = origin[1] + y as f64 * g;
                let cy = ylo + 0.5 * g;
                for x in x0..=x1 {
                    let k = y * nx + x;
                    if marked[k] {
                        continue;
                    }
                    let xlo = origin[0] + x as f64 * g;
                    if boxed {
                        // The rectangle meets the square shrunk by τ.
                        marked[k] = b[0] <= xlo + g - tau
                            && b[2] >= xlo + tau
                            && b[1] <= ylo + g - tau
                            && b[3] >= ylo + tau;
                        continue;
                    }
                    let c = [xlo + 0.5 * g, cy];
                    // Outside the box grown by the reach: not within it.
                    if c[0] < b[0] - reach
                        || c[0] > b[2] + reach
                        || c[1] < b[1] - reach
                        || c[1] > b[3] + reach
                    {
                        continue;
                    }
                    if o.distance_to_point(c) <= reach {
                        marked[k] = true;
                    }
                }
            }
        }
        let d = crate::ros::distance_transform(nx, ny, &marked)
            .into_iter()
            .map(|d2| (d2.sqrt() * g) as f32)
            .collect();
        Field {
            origin,
            g,
            nx,
            ny,
            d,
            slack: 1e-9 * magnitude + 1e-9 * g + 3.0 * tau,
            inv_g: 1.0 / g,
        }
    }

    /// `D` of `p`'s cell and `|p − c_a|`; `None` outside the field.
    #[inline]
    fn at(&self, p: [f64; 2]) -> Option<(f64, f64)> {
        let fx = (p[0] - self.origin[0]) * self.inv_g;
        let fy = (p[1] - self.origin[1]) * self.inv_g;
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.nx as f64 && fy < self.ny as f64) {
            return None;
        }
        // `as usize` truncates towards zero: the floor for `f ≥ 0`.
        let (ix, iy) = (fx as usize, fy as usize);
        let (dx, dy) = (fx - ix as f64 - 0.5, fy - iy as f64 - 0.5);
        let off = (dx * dx + dy * dy).sqrt() * self.g;
        Some((f64::from(self.d[iy * self.nx + ix]), off))
    }

    /// A lower bound of the distance from `p` to the obstacles (module
    /// docs of [`Field`]); `0` outside the field.
    #[inline]
    pub(crate) fn lower(&self, p: [f64; 2]) -> f64 {
        let Some((d, off)) = self.at(p) else {
            return 0.0;
        };
        // g/√2, and a relative allowance for the rounding of D (f32),
        // the offset and the cell.
        (d - off * (1.0 + 1e-9)
            - std::f64::consts::FRAC_1_SQRT_2 * self.g * (1.0 + 1e-9)
            - 1e-6 * d
            - self.slack)
            .max(0.0)
    }

    /// An upper bound of the distance from `p` (inside the field) to the
    /// obstacles: `D + |p − c_a| + g/√2` (`+∞` without obstacles).
    #[inline]
    pub(crate) fn upper(&self, p: [f64; 2]) -> f64 {
        let Some((d, off)) = self.at(p) else {
            return f64::INFINITY;
        };
        d + off * (1.0 + 1e-9)
            + std::f64::consts::FRAC_1_SQRT_2 * self.g * (1.0 + 1e-9)
            + 1e-6 * d
            + self.slack
    }
}
