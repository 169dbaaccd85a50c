//! The 2-D distance field of the trailer planner: Dijkstra on the
//! 8-connected grid from a goal point over cells whose centre keeps a
//! clearance (the heuristic of the primitive lattice, and the gate of
//! direct exact steering).

use crate::grid::grid_neighbours;
use crate::open::OpenList;
use hitch_world::World;

/// 2-D grid distance field (8-connected Dijkstra) to `to` over cells whose
/// centre clearance is `≥ r`; `+∞` where unreachable.
pub(crate) struct Field {
    pub(crate) b: [f64; 4],
    pub(crate) h: f64,
    pub(crate) nx: usize,
    pub(crate) ny: usize,
    pub(crate) d: Vec<f64>,
}

impl Field {
    pub(crate) fn new(world: &World, to: [f64; 2], r: f64) -> Field {
        let b = world.bounds();
        let (wx, wy) = (b[2] - b[0], b[3] - b[1]);
        let mut h = 0.25;
        if (wx / h) * (wy / h) > 250_000.0 {
            h = (wx * wy / 250_000.0).sqrt();
        }
        let nx = ((wx / h).ceil() as usize).max(1);
        let ny = ((wy / h).ceil() as usize).max(1);
        let center = |k: usize| {
            [
                b[0] + ((k % nx) as f64 + 0.5) * h,
                b[1] + ((k / nx) as f64 + 0.5) * h,
            ]
        };
        let free: Vec<bool> = (0..nx * ny)
            .map(|k| world.disk_clearance(center(k), 0.0) >= r)
            .collect();
        let mut f = Field {
            b,
            h,
            nx,
            ny,
            d: vec![f64::INFINITY; nx * ny],
        };
        let s = f.cell(to);
        let mut heap = OpenList::new();
        f.d[s] = 0.0;
        heap.push(0.0, s);
        while let Some((dk, idx)) = heap.pop() {
            if dk > f.d[idx] {
                continue;
            }
            for (nk, step) in grid_neighbours(idx, nx, ny, h) {
                if !free[nk] {
                    continue;
                }
                let nd = dk + step;
                if nd < f.d[nk] {
                    f.d[nk] = nd;
                    heap.push(nd, nk);
                }
            }
        }
        f
    }

    pub(crate) fn cell(&self, p: [f64; 2]) -> usize {
        let i = (((p[0] - self.b[0]) / self.h).floor().max(0.0) as usize).min(self.nx - 1);
        let j = (((p[1] - self.b[1]) / self.h).floor().max(0.0) as usize).min(self.ny - 1);
        j * self.nx + i
    }

    pub(crate) fn at(&self, p: [f64; 2]) -> f64 {
        self.d[self.cell(p)]
    }
}
