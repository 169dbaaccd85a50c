//! The holonomic stage of the footprint: weighted A* on an `(x, y, θ)`
//! grid for the footprint itself (an omnidirectional robot of the same
//! shape).

use crate::error::Error;
use crate::open::OpenList;
use crate::options::Options;
use hitch_car::Pose;
use hitch_core::Deadline;
use hitch_core::angle::wrap_pi;
use hitch_world::{Footprint, World};

/// A* on the `(x, y, θ)` grid for the footprint (centre positions on cells
/// of `cell` metres, headings `2πk/headings`). A move between neighbours changes the body by at most
/// `μ = |Δc| + ρ_c|Δθ|` (`ρ_c` the circumscribed radius about the centre),
/// so it is free when `(c_a + c_b − μ)/2 ≥ margin` (clearances at its ends).
#[allow(clippy::too_many_arguments)]
pub(crate) fn grid_se2(
    world: &World,
    fp: &Footprint,
    start: Pose,
    goal: Pose,
    opt: &Options,
    cell: f64,
    headings: usize,
    deadline: Deadline,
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
    // The query's time limit (the planner's deadline, from its start).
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
