//! The holonomic distance-to-goal map of the Hybrid A* heuristics: an
//! 8-connected Dijkstra from the goal over the cells that may hold the
//! centre of a disk of radius `r` (a cell is blocked only where no point of
//! it can: conservative, so the map never cuts a feasible path), turned
//! into a lower bound of the length of any continuous path of that centre.

use crate::grid::grid_neighbours;
use crate::open::OpenList;
use hitch_world::World;
use hitch_world::geom::Point;

/// Largest ratio of the 8-connected grid distance to the Euclidean one,
/// `1/cos(π/8)` (the octile metric's worst direction).
const OCTILE: f64 = 1.082_392_200_292_394;

/// Distance map from one goal point (module docs).
pub(crate) struct DistanceMap {
    b: [f64; 4],
    h: f64,
    nx: usize,
    ny: usize,
    d: Vec<f64>,
    /// A lower bound of the clearance of each cell's centre (`0` inside
    /// obstacles).
    clear: Vec<f64>,
}

impl DistanceMap {
    /// The map of a disk of radius `r ≥ 0` whose centre must reach `goal`,
    /// on cells of size `h` over the world's bounds. A cell is free unless
    /// its centre's clearance is `≤ r + margin/2 − h/√2`: a valid centre
    /// keeps `≥ margin/2` from every obstacle (the certificate's bound), and
    /// every point of the cell is within `h/√2` of its centre.
    pub(crate) fn new(world: &World, goal: Point, r: f64, h: f64, margin: f64) -> DistanceMap {
        let b = world.bounds();
        let (wx, wy) = (b[2] - b[0], b[3] - b[1]);
        let nx = ((wx / h).ceil() as usize).max(1);
        let ny = ((wy / h).ceil() as usize).max(1);
        let center = |k: usize| {
            [
                b[0] + ((k % nx) as f64 + 0.5) * h,
                b[1] + ((k / nx) as f64 + 0.5) * h,
            ]
        };
        let threshold = r + 0.5 * margin - h * std::f64::consts::FRAC_1_SQRT_2;
        // Each centre's clearance; in a world of many obstacles
        // (`prefers_field`) from its distance field (bounds `lo ≤ c ≤ hi`),
        // the exact clearance only where the bounds do not decide the test
        // `c > threshold` (the same answer as the exact test everywhere).
        let mut clear = Vec::with_capacity(nx * ny);
        let mut free = Vec::with_capacity(nx * ny);
        for k in 0..nx * ny {
            let p = center(k);
            let (c, f) = if world.prefers_field() {
                let (lo, hi) = world.point_clearance_bounds(p);
                if threshold <= 0.0 || lo > threshold {
                    (lo, true)
                } else if hi <= threshold {
                    (lo, false)
                } else {
                    let c = world.disk_clearance(p, 0.0);
                    (c, c > threshold)
                }
            } else {
                let c = world.disk_clearance(p, 0.0);
                (c, threshold <= 0.0 || c > threshold)
            };
            clear.push(c);
            free.push(f);
        }
        let mut m = DistanceMap {
            b,
            h,
            nx,
            ny,
            d: vec![f64::INFINITY; nx * ny],
            clear,
        };
        let s = m.cell(goal);
        let mut heap = OpenList::new();
        m.d[s] = 0.0;
        heap.push(0.0, s);
        while let Some((dk, idx)) = heap.pop() {
            if dk > m.d[idx] {
                continue;
            }
            for (nk, step) in grid_neighbours(idx, nx, ny, h) {
                if !free[nk] {
                    continue;
                }
                let nd = dk + step;
                if nd < m.d[nk] {
                    m.d[nk] = nd;
                    heap.push(nd, nk);
                }
            }
        }
        m
    }

    fn cell(&self, p: Point) -> usize {
        let i = (((p[0] - self.b[0]) / self.h).floor().max(0.0) as usize).min(self.nx - 1);
        let j = (((p[1] - self.b[1]) / self.h).floor().max(0.0) as usize).min(self.ny - 1);
        j * self.nx + i
    }

    /// A lower bound of the distance from `p` to the obstacles and the
    /// bounds' complement: its cell centre's clearance bound less `h/√2`
    /// (clearance is 1-Lipschitz); `0` outside the bounds.
    pub(crate) fn clearance_bound(&self, p: Point) -> f64 {
        let inside = p[0] > self.b[0] && p[0] < self.b[2] && p[1] > self.b[1] && p[1] < self.b[3];
        if !inside {
            return 0.0;
        }
        self.clear[self.cell(p)] - self.h * std::f64::consts::FRAC_1_SQRT_2
    }

    /// A lower bound of the length of a continuous path of the disk's
    /// centre from `p` to the goal: the grid distance less the two end
    /// cells' slack `2√2 h`, divided by the octile factor; `+∞` where the
    /// cell is not connected to the goal's (no path exists from there).
    pub(crate) fn lower_bound(&self, p: Point) -> f64 {
        let d = self.d[self.cell(p)];
        if d.is_finite() {
            ((d - 2.0 * std::f64::consts::SQRT_2 * self.h) / OCTILE).max(0.0)
        } else {
            f64::INFINITY
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_world::Obstacle;

    /// The bound never exceeds the straight distance in an empty world
    /// and is at least the straight distance less a few cells.
    #[test]
    fn bound_is_below_the_straight_distance_and_close_to_it() {
        let w = World::new([0.0, 0.0, 20.0, 10.0]).unwrap();
        let g = [15.0, 5.0];
        let m = DistanceMap::new(&w, g, 0.5, 0.25, 0.02);
        for p in [[1.0, 1.0], [3.3, 8.7], [14.9, 5.1], [19.0, 9.0]] {
            let e = (p[0] - g[0]).hypot(p[1] - g[1]);
            let lb = m.lower_bound(p);
            assert!(lb <= e + 1e-12, "{p:?}: {lb} > {e}");
            assert!(lb >= e / OCTILE - 1.0, "{p:?}: {lb} ≪ {e}");
        }
    }

    /// A wall makes the bound grow past the straight distance; a sealed
    /// side is unreachable.
    #[test]
    fn walls_lengthen_or_seal() {
        let mut w = World::new([0.0, 0.0, 20.0, 10.0]).unwrap();
        w.add(
            Obstacle::Polygon {
                points: vec![[9.0, 0.0], [11.0, 0.0], [11.0, 8.0], [9.0, 8.0]],
            },
            "wall",
        )
        .unwrap();
        let m = DistanceMap::new(&w, [15.0, 2.0], 0.5, 0.25, 0.02);
        // Around the wall's top: at least up to y ≈ 8.5 and back down.
        assert!(m.lower_bound([5.0, 2.0]) > 12.0);
        w.add(
            Obstacle::Polygon {
                points: vec![[9.0, 8.0], [11.0, 8.0], [11.0, 10.0], [9.0, 10.0]],
            },
            "cap",
        )
        .unwrap();
        let m = DistanceMap::new(&w, [15.0, 2.0], 0.5, 0.25, 0.02);
        assert!(m.lower_bound([5.0, 2.0]).is_infinite());
    }
}
