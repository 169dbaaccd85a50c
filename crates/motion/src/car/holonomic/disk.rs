//! The holonomic stages of a disk: A* on an 8-connected 2-D grid for a disk
//! of radius `r`, then string pulling by exact disk sweeps.

use crate::error::Error;
use crate::grid::grid_neighbours;
use crate::open::OpenList;
use crate::options::Options;
use hitch_world::World;
use hitch_world::geom::Point;

thread_local! {
    /// Distance field of the last 2-D grid (cell size, values), reused by
    /// the next disk stage of the same query; cleared per query.
    pub(crate) static FIELD: std::cell::Cell<Option<(f64, Vec<f64>)>> = const { std::cell::Cell::new(None) };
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
