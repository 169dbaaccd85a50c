//! A holonomic lower bound of the distance a point of the truck must
//! travel to its goal among the obstacles: a Dijkstra search on a square
//! grid from the goal's cell, over the cells a disk of radius `r` about
//! that point may occupy.
//!
//! A cell is *blocked* when its centre is closer than `r + m/2 + h/√2` to
//! an obstacle or the bounds' outside, with `m` the certificate's margin:
//! every point of such a cell is within `r + m/2` of an obstacle, so no
//! certified path (clearance `≥ m/2` for a body that holds the disk) puts
//! the point there. A continuous path of the point therefore crosses free
//! cells only, and a chain of 8-connected free cells follows it with at
//! most the octile factor `1/cos(π/8)` more length, plus the two end
//! cells' half-diagonals. The map's bound is the grid distance less that
//! slack, divided by that factor: never above the true path length.

use crate::grid::grid_neighbours;
use crate::open::OpenList;
use hitch_world::World;

/// `1/cos(π/8)`: the largest ratio of an 8-connected grid path's length to
/// the straight segment it follows.
const OCTILE_FACTOR: f64 = 1.082_392_200_292_394;

/// The distance map of one point of the truck (module docs).
pub(crate) struct Field {
    origin: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    dist: Vec<f64>,
    /// Each cell centre's distance to the obstacles and the bounds'
    /// outside.
    clear: Vec<f64>,
}

impl Field {
    /// The map towards `goal` for a disk of radius `r` about the point, on
    /// cells of size `cell`, with the certificate's `margin`.
    pub(crate) fn towards(world: &World, goal: [f64; 2], r: f64, cell: f64, margin: f64) -> Field {
        let b = world.bounds();
        let nx = (((b[2] - b[0]) / cell).ceil() as usize).max(1);
        let ny = (((b[3] - b[1]) / cell).ceil() as usize).max(1);
        let keep_out = r + 0.5 * margin - cell * std::f64::consts::FRAC_1_SQRT_2;
        let clear: Vec<f64> = (0..nx * ny)
            .map(|k| {
                let c = [
                    b[0] + (0.5 + (k % nx) as f64) * cell,
                    b[1] + (0.5 + (k / nx) as f64) * cell,
                ];
                world.disk_clearance(c, 0.0)
            })
            .collect();
        let blocked: Vec<bool> = clear
            .iter()
            .map(|&c| keep_out > 0.0 && c <= keep_out)
            .collect();
        let mut f = Field {
            origin: [b[0], b[1]],
            cell,
            nx,
            ny,
            dist: vec![f64::INFINITY; nx * ny],
            clear,
        };
        let g = f.index(goal);
        f.dist[g] = 0.0;
        let mut open = OpenList::new();
        open.push(0.0, g);
        while let Some((d, k)) = open.pop() {
            if d > f.dist[k] {
                continue;
            }
            for (n, step) in grid_neighbours(k, nx, ny, cell) {
                if blocked[n] || d + step >= f.dist[n] {
                    continue;
                }
                f.dist[n] = d + step;
                open.push(d + step, n);
            }
        }
        f
    }

    fn index(&self, p: [f64; 2]) -> usize {
        let ix = ((p[0] - self.origin[0]) / self.cell).floor();
        let iy = ((p[1] - self.origin[1]) / self.cell).floor();
        let ix = (ix.max(0.0) as usize).min(self.nx - 1);
        let iy = (iy.max(0.0) as usize).min(self.ny - 1);
        iy * self.nx + ix
    }

    /// A lower bound of the distance from `p` to the obstacles and the
    /// bounds' outside: its cell centre's, less the half-diagonal (the
    /// distance is 1-Lipschitz); `0` outside the grid.
    pub(crate) fn clearance_bound(&self, p: [f64; 2]) -> f64 {
        let x = (p[0] - self.origin[0]) / self.cell;
        let y = (p[1] - self.origin[1]) / self.cell;
        if !(x >= 0.0 && y >= 0.0 && x < self.nx as f64 && y < self.ny as f64) {
            return 0.0;
        }
        self.clear[self.index(p)] - self.cell * std::f64::consts::FRAC_1_SQRT_2
    }

    /// A lower bound of the length of any certified path of the point from
    /// `p` to the goal; `+∞` when `p`'s cell is cut off from the goal's.
    pub(crate) fn bound(&self, p: [f64; 2]) -> f64 {
        let d = self.dist[self.index(p)];
        if d.is_infinite() {
            return d;
        }
        ((d - 2.0 * std::f64::consts::SQRT_2 * self.cell) / OCTILE_FACTOR).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_world::Obstacle;

    /// Below the straight distance in the open, longer than it behind a
    /// wall, infinite behind a sealed one.
    #[test]
    fn bounds_the_distance_and_sees_walls() {
        let mut w = World::new([0.0, 0.0, 30.0, 12.0]).unwrap();
        let g = [25.0, 2.0];
        let open = Field::towards(&w, g, 0.8, 0.5, 0.02);
        for p in [[1.0, 1.0], [12.0, 10.0], [24.6, 2.3]] {
            let e = (p[0] - g[0]).hypot(p[1] - g[1]);
            assert!(open.bound(p) <= e && open.bound(p) >= e / OCTILE_FACTOR - 2.0);
        }
        w.add(
            Obstacle::Polygon {
                points: vec![[14.0, 0.0], [16.0, 0.0], [16.0, 9.0], [14.0, 9.0]],
            },
            "wall",
        )
        .unwrap();
        let walled = Field::towards(&w, g, 0.8, 0.5, 0.02);
        // Up past the wall's end (y ≥ 9.45) and back down: at least
        // 2·√(10² + 7.45²) ≈ 24.9 m of grid distance, so a bound above 21
        // (the straight distance is 20).
        assert!(walled.bound([5.0, 2.0]) > 21.0);
        w.add(
            Obstacle::Polygon {
                points: vec![[14.0, 9.0], [16.0, 9.0], [16.0, 12.0], [14.0, 12.0]],
            },
            "cap",
        )
        .unwrap();
        let sealed = Field::towards(&w, g, 0.8, 0.5, 0.02);
        assert!(sealed.bound([5.0, 2.0]).is_infinite());
    }
}
