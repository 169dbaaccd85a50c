//! Stage 1 of the car planner: the holonomic path (grid A* for a disk or
//! for the footprint in `(x, y, θ)`, string pulling).

use std::time::Instant;

use crate::error::Error;
use crate::grid::grid_neighbours;
use crate::open::OpenList;
use crate::options::{Options, deadline_at};
use hitch_car::Pose;
use hitch_core::angle::wrap_pi;
use hitch_world::geom::Point;
use hitch_world::{Footprint, World};

/// A path of the footprint centre in `(x, y, θ)` (θ unwrapped, continuous),
/// linear between nodes, parametrized by `|Δ(x, y)| + ρ|Δθ|`.
pub(crate) struct Path3 {
    pub(crate) pts: Vec<[f64; 3]>,
    pub(crate) cum: Vec<f64>,
    pub(crate) length: f64,
}

impl Path3 {
    pub(crate) fn new(pts: Vec<[f64; 3]>, rho: f64) -> Path3 {
        let mut cum = vec![0.0];
        for w in pts.windows(2) {
            let l = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) + rho * (w[1][2] - w[0][2]).abs();
            cum.push(cum.last().copied().unwrap_or(0.0) + l);
        }
        let length = cum.last().copied().unwrap_or(0.0);
        Path3 { pts, cum, length }
    }

    /// Centre configuration at parameter `t`.
    pub(crate) fn at(&self, t: f64) -> [f64; 3] {
        let n = self.pts.len();
        if n < 2 {
            return self.pts.first().copied().unwrap_or([0.0; 3]);
        }
        let i = match self.cum.iter().position(|&c| c > t) {
            Some(0) => 0,
            Some(i) => i - 1,
            None => n - 2,
        }
        .min(n - 2);
        let (p, q) = (self.pts[i], self.pts[i + 1]);
        let l = self.cum[i + 1] - self.cum[i];
        let u = if l > 0.0 {
            ((t - self.cum[i]) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [
            p[0] + u * (q[0] - p[0]),
            p[1] + u * (q[1] - p[1]),
            p[2] + u * (q[2] - p[2]),
        ]
    }

    /// Rear-axle pose at parameter `t` for a centre offset `d`.
    pub(crate) fn pose(&self, t: f64, d: f64) -> Pose {
        let [x, y, th] = self.at(t);
        Pose::new(x - d * th.cos(), y - d * th.sin(), th).normalized()
    }
}

/// `true` if a disk of radius `r` swept along `[a, b]` keeps clearance
/// `≥ eps` (sphere tracing: step by the clearance, exact with slack `eps`).
pub(crate) fn segment_free(world: &World, a: Point, b: Point, r: f64, eps: f64) -> bool {
    let l = (b[0] - a[0]).hypot(b[1] - a[1]);
    let mut s = 0.0;
    loop {
        let u = if l > 0.0 { s / l } else { 0.0 };
        let p = [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])];
        let c = world.disk_clearance(p, r);
        if c < eps {
            return false;
        }
        if s >= l {
            return true;
        }
        s = (s + c - 0.5 * eps).min(l);
    }
}

/// The holonomic path in `(x, y, θ)` of the footprint centre for `stage`:
/// a string-pulled 2-D grid path of a disk with headings from the segment
/// directions, or the `(x, y, θ)` grid path of the footprint.
pub(crate) fn holonomic_path(
    world: &World,
    fp: &Footprint,
    start: Pose,
    goal: Pose,
    opt: &Options,
    stage: Stage,
) -> Result<Vec<[f64; 3]>, Error> {
    let d = fp.center_offset();
    let center = |q: Pose| [q.x + d * q.theta.cos(), q.y + d * q.theta.sin()];
    let (cs, cg) = (center(start), center(goal));
    let r = match stage {
        Stage::OuterDisk => fp.outer_radius(),
        Stage::MidDisk => 0.5 * (fp.outer_radius() + fp.inner_radius()),
        Stage::Footprint => {
            // Coarse first (cell ½ inner radius, 32 headings), then fine
            // (¼ inner radius, 64 headings) where the coarse grid is blocked.
            let ri = fp.inner_radius().min(1.0);
            return grid_se2(world, fp, start, goal, opt, ri / 2.0, 32)
                .or_else(|_| grid_se2(world, fp, start, goal, opt, ri / 4.0, 64));
        }
    };
    let pts = grid_2d(world, r, cs, cg, opt)?;
    // The heading at each segment's midpoint is the segment direction or
    // its reverse (driving backward), chosen by dynamic programming to
    // minimize the total turning `Σ |wrap_pi(θᵢ₊₁ − θᵢ)|` from the start
    // heading to the goal heading, plus 0.1 rad per change of direction;
    // linear in between (the corners get the mean), unwrapped.
    let dirs: Vec<f64> = pts
        .windows(2)
        .map(|w| (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]))
        .collect();
    let n = dirs.len();
    let pi = std::f64::consts::PI;
    let turn = |a: f64, b: f64| wrap_pi(b - a).abs();
    // cost[i][k]: best cost up to segment i driven with sign k (0 fwd, 1 rev).
    let mut cost = vec![[f64::INFINITY; 2]; n];
    let mut from = vec![[0usize; 2]; n];
    for i in 0..n {
        for k in 0..2 {
            let th = dirs[i] + k as f64 * pi;
            if i == 0 {
                cost[i][k] = turn(start.theta, th);
                continue;
            }
            for j in 0..2 {
                let prev = dirs[i - 1] + j as f64 * pi;
                let c = cost[i - 1][j] + turn(prev, th) + if j == k { 0.0 } else { 0.1 };
                if c < cost[i][k] {
                    cost[i][k] = c;
                    from[i][k] = j;
                }
            }
        }
    }
    let mut signs = vec![0usize; n];
    if n > 0 {
        let last = |k: usize| cost[n - 1][k] + turn(dirs[n - 1] + k as f64 * pi, goal.theta);
        signs[n - 1] = if last(1) < last(0) { 1 } else { 0 };
        for i in (1..n).rev() {
            signs[i - 1] = from[i][signs[i]];
        }
    }
    let mut th = start.theta;
    let mut out = vec![[cs[0], cs[1], th]];
    for i in 0..n {
        let (a, b) = (pts[i], pts[i + 1]);
        let t = th + wrap_pi(dirs[i] + signs[i] as f64 * pi - th);
        if i > 0 {
            // The corner between two midpoints: the mean heading.
            out.push([a[0], a[1], 0.5 * (th + t)]);
        }
        out.push([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), t]);
        th = t;
    }
    out.push([cg[0], cg[1], th + wrap_pi(goal.theta - th)]);
    Ok(out)
}

/// The holonomic stages of the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stage {
    /// A disk of the circumscribed radius about the footprint centre on a
    /// 2-D grid: every heading is free along it, so subdivision converges.
    OuterDisk,
    /// A disk of the mean of the inscribed and circumscribed radii:
    /// cheap, not guaranteed (tried with a tenth of the steering budget).
    MidDisk,
    /// The footprint itself on an `(x, y, θ)` grid (an omnidirectional
    /// robot of the same shape): complete at the grid resolution.
    Footprint,
}

/// The holonomic stages in the order the planner tries them.
pub(crate) const HOLONOMIC_STAGES: [Stage; 3] =
    [Stage::OuterDisk, Stage::MidDisk, Stage::Footprint];

impl Stage {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Stage::OuterDisk => "outer disk",
            Stage::MidDisk => "mid disk",
            Stage::Footprint => "footprint (x, y, θ)",
        }
    }
}

thread_local! {
    /// Distance field of the last 2-D grid (cell size, values), reused by
    /// the next disk stage of the same query; cleared per query.
    pub(crate) static FIELD: std::cell::Cell<Option<(f64, Vec<f64>)>> = const { std::cell::Cell::new(None) };
}

/// Grid A* for a disk of radius `r`, then string pulling by exact sweeps.
pub(crate) fn grid_2d(
    world: &World,
    r: f64,
    from: Point,
    to: Point,
    opt: &Options,
) -> Result<Vec<Point>, Error> {
    let b = world.bounds();
    let (wx, wy) = (b[2] - b[0], b[3] - b[1]);
    let mut h = opt.grid.unwrap_or(r.min(1.0) / 3.0);
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::Invalid {
            field: "grid".into(),
            reason: format!("{h} is not a positive number"),
        });
    }
    let cap = opt.max_cells.max(16) as f64;
    if (wx / h) * (wy / h) > cap {
        h = (wx * wy / cap).sqrt();
    }
    let nx = ((wx / h).ceil() as usize).max(1);
    let ny = ((wy / h).ceil() as usize).max(1);
    let cell_of = |p: Point| {
        let i = (((p[0] - b[0]) / h).floor().max(0.0) as usize).min(nx - 1);
        let j = (((p[1] - b[1]) / h).floor().max(0.0) as usize).min(ny - 1);
        j * nx + i
    };
    let center = |k: usize| {
        [
            b[0] + ((k % nx) as f64 + 0.5) * h,
            b[1] + ((k / nx) as f64 + 0.5) * h,
        ]
    };
    let eps = 1.5 * opt.margin;
    if world.disk_clearance(from, r) < eps || world.disk_clearance(to, r) < eps {
        return Err(Error::NoPath {
            reason: format!("a disk of radius {r} does not fit at the start or goal"),
        });
    }
    // The distance field of the cell centres does not depend on `r`: it is
    // computed once per cell size and shared by the disk stages.
    let field = {
        let mut cache = FIELD.with(|f| f.take());
        if !matches!(&cache, Some((hh, v)) if hh.to_bits() == h.to_bits() && v.len() == nx * ny) {
            cache = Some((
                h,
                (0..nx * ny)
                    .map(|k| world.disk_clearance(center(k), 0.0))
                    .collect(),
            ));
        }
        cache.unwrap_or_default()
    };
    let free: Vec<bool> = field.1.iter().map(|&c| c - r >= eps).collect();
    FIELD.with(|f| f.set(Some(field)));
    let (s, g) = (cell_of(from), cell_of(to));
    let mut dist = vec![f64::INFINITY; nx * ny];
    let mut prev = vec![usize::MAX; nx * ny];
    let mut heap = OpenList::new();
    let tc = center(g);
    let heur = |k: usize| {
        let c = center(k);
        (c[0] - tc[0]).hypot(c[1] - tc[1])
    };
    dist[s] = 0.0;
    heap.push(heur(s), s);
    while let Some((f, idx)) = heap.pop() {
        if idx == g {
            break;
        }
        if f > dist[idx] + heur(idx) + 1e-12 {
            continue;
        }
        for (nk, step) in grid_neighbours(idx, nx, ny, h) {
            if !(free[nk] || nk == g) {
                continue;
            }
            let nd = dist[idx] + step;
            if nd < dist[nk] {
                dist[nk] = nd;
                prev[nk] = idx;
                heap.push(nd + heur(nk), nk);
            }
        }
    }
    if !dist[g].is_finite() {
        return Err(Error::NoPath {
            reason: format!(
                "no holonomic path for a disk of radius {r} (grid {nx}×{ny}, cell {h:.3} m)"
            ),
        });
    }
    let mut cells = vec![g];
    while let Some(&k) = cells.last() {
        if k == s || cells.len() > nx * ny {
            break;
        }
        cells.push(prev[k]);
    }
    cells.reverse();
    let mut raw: Vec<Point> = cells.iter().map(|&k| center(k)).collect();
    raw[0] = from;
    if let Some(last) = raw.last_mut() {
        *last = to;
    }
    // String pulling with exact sweeps; consecutive points must also pass
    // (the grid only certifies cell centres), else the radius is rejected.
    let mut out = vec![raw[0]];
    let mut i = 0;
    while i + 1 < raw.len() {
        let mut j = raw.len() - 1;
        while j > i + 1 && !segment_free(world, raw[i], raw[j], r, eps) {
            j -= 1;
        }
        if !segment_free(world, raw[i], raw[j], r, eps) {
            return Err(Error::NoPath {
                reason: format!("grid path for radius {r} not certified between cells"),
            });
        }
        out.push(raw[j]);
        i = j;
    }
    Ok(out)
}

/// A* on the `(x, y, θ)` grid for the footprint (centre positions on cells
/// of `cell` metres, headings `2πk/headings`). A move between neighbours changes the body by at most
/// `μ = |Δc| + ρ_c|Δθ|` (`ρ_c` the circumscribed radius about the centre),
/// so it is free when `(c_a + c_b − μ)/2 ≥ margin` (clearances at its ends).
pub(crate) fn grid_se2(
    world: &World,
    fp: &Footprint,
    start: Pose,
    goal: Pose,
    opt: &Options,
    cell: f64,
    headings: usize,
) -> Result<Vec<[f64; 3]>, Error> {
    let b = world.bounds();
    let (wx, wy) = (b[2] - b[0], b[3] - b[1]);
    let d = fp.center_offset();
    let rho = fp.outer_radius();
    let mut h = opt.grid.unwrap_or(cell);
    let cap = (opt.max_cells.max(16) * 8) as f64;
    if (wx / h) * (wy / h) * headings as f64 > cap {
        h = (wx * wy * headings as f64 / cap).sqrt();
    }
    let nx = ((wx / h).ceil() as usize).max(1);
    let ny = ((wy / h).ceil() as usize).max(1);
    let nt = headings.max(4);
    let dth = std::f64::consts::TAU / nt as f64;
    let n = nx * ny * nt;
    let node = |k: usize| {
        let t = k % nt;
        let c = k / nt;
        [
            b[0] + ((c % nx) as f64 + 0.5) * h,
            b[1] + ((c / nx) as f64 + 0.5) * h,
            t as f64 * dth,
        ]
    };
    let rear = |q: [f64; 3]| Pose::new(q[0] - d * q[2].cos(), q[1] - d * q[2].sin(), q[2]);
    let mut clear = vec![f64::NAN; n];
    let mut clearance = |k: usize, clear: &mut Vec<f64>| {
        if clear[k].is_nan() {
            clear[k] = world.clearance(fp, rear(node(k)));
        }
        clear[k]
    };
    let snap = |q: Pose| {
        let cx = q.x + d * q.theta.cos();
        let cy = q.y + d * q.theta.sin();
        let i = (((cx - b[0]) / h).floor().max(0.0) as usize).min(nx - 1);
        let j = (((cy - b[1]) / h).floor().max(0.0) as usize).min(ny - 1);
        let t = (q.theta.rem_euclid(std::f64::consts::TAU) / dth).round() as usize % nt;
        (j * nx + i) * nt + t
    };
    let (s, g) = (snap(start), snap(goal));
    // The start and goal connect to their snapped nodes by straight moves.
    let link = |q: Pose,
                k: usize,
                clear: &mut Vec<f64>,
                clearance: &mut dyn FnMut(usize, &mut Vec<f64>) -> f64| {
        let p = node(k);
        let cq = world.clearance(fp, q);
        let dt = wrap_pi(p[2] - q.theta).abs();
        let mu = (p[0] - q.x - d * q.theta.cos()).hypot(p[1] - q.y - d * q.theta.sin()) + rho * dt;
        (cq + clearance(k, clear) - mu) / 2.0 >= opt.margin
    };
    if !link(start, s, &mut clear, &mut clearance) || !link(goal, g, &mut clear, &mut clearance) {
        return Err(Error::NoPath {
            reason: "the start or goal does not connect to the (x, y, θ) grid".into(),
        });
    }
    let gq = node(g);
    let heur = |k: usize| {
        let q = node(k);
        (q[0] - gq[0]).hypot(q[1] - gq[1]) + rho * wrap_pi(q[2] - gq[2]).abs()
    };
    let mut dist = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut heap = OpenList::new();
    dist[s] = 0.0;
    // Weighted A* (w = 2): paths at most twice the shortest, far fewer
    // expansions; the optimization stage shortens the result anyway.
    const W: f64 = 2.0;
    heap.push(W * heur(s), s);
    // The grid search gets the whole limit from its own start.
    let deadline = deadline_at(Instant::now(), opt.time_limit);
    while let Some((f, idx)) = heap.pop() {
        if idx == g {
            break;
        }
        if f > dist[idx] + W * heur(idx) + 1e-12 {
            continue;
        }
        if deadline.expired() {
            break;
        }
        let ca = clearance(idx, &mut clear);
        let t = (idx % nt) as i64;
        let c = idx / nt;
        let (i, j) = ((c % nx) as i64, (c / nx) as i64);
        let moves: [(i64, i64, i64); 10] = [
            (1, 0, 0),
            (-1, 0, 0),
            (0, 1, 0),
            (0, -1, 0),
            (1, 1, 0),
            (1, -1, 0),
            (-1, 1, 0),
            (-1, -1, 0),
            (0, 0, 1),
            (0, 0, -1),
        ];
        for (di, dj, dt) in moves {
            let (ni, nj) = (i + di, j + dj);
            if ni < 0 || nj < 0 || ni >= nx as i64 || nj >= ny as i64 {
                continue;
            }
            let ntk = (t + dt).rem_euclid(nt as i64) as usize;
            let nk = (nj as usize * nx + ni as usize) * nt + ntk;
            let mu = h * ((di * di + dj * dj) as f64).sqrt() + rho * dth * dt.abs() as f64;
            let nd = dist[idx] + mu;
            if nd >= dist[nk] {
                continue;
            }
            let cb = clearance(nk, &mut clear);
            if (ca + cb - mu) / 2.0 < opt.margin {
                continue;
            }
            dist[nk] = nd;
            prev[nk] = idx;
            heap.push(nd + W * heur(nk), nk);
        }
    }
    if !dist[g].is_finite() {
        return Err(Error::NoPath {
            reason: format!(
                "no holonomic path: the footprint cannot move from start to goal even omnidirectionally ((x, y, θ) grid {nx}×{ny}×{nt}, cell {h:.3} m)"
            ),
        });
    }
    let mut ks = vec![g];
    while let Some(&k) = ks.last() {
        if k == s || ks.len() > n {
            break;
        }
        ks.push(prev[k]);
    }
    ks.reverse();
    // Unwrapped headings, start and goal exact at the ends.
    let sc = [
        start.x + d * start.theta.cos(),
        start.y + d * start.theta.sin(),
        start.theta,
    ];
    let mut out = vec![sc];
    for &k in &ks {
        let q = node(k);
        let prev_th = out.last().map_or(q[2], |p| p[2]);
        out.push([q[0], q[1], prev_th + wrap_pi(q[2] - prev_th)]);
    }
    let last_th = out.last().map_or(goal.theta, |p| p[2]);
    out.push([
        goal.x + d * goal.theta.cos(),
        goal.y + d * goal.theta.sin(),
        last_th + wrap_pi(goal.theta - last_th),
    ]);
    Ok(out)
}
