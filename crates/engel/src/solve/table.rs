//! The table of starts: ≈ 2·10⁵ geodesics sampled in the optimal domain
//! in the elliptic coordinates, mapped into the reduced region and
//! bucketed on a grid of their normalized end points (x̂, ŷ, ẑ, sign v̂).

use super::normal::{W, normalize, reduce, unreduce};
use crate::Covector;
use crate::covector::wrap;
use crate::exp::exp_map;
use crate::group::Point;
use hitch_elliptic::Parameter;
use std::f64::consts::PI;

// ---------------------------------------------------------------------------
// The table of starts.

const NX: usize = 20;
const NY: usize = 40;
const NZ: usize = 20;

pub(super) struct Table {
    /// (θ, ĉ, α̂, T) for each filled cell index (after flood fill, every cell).
    pub(super) cell: Vec<u32>,
    pub(super) entries: Vec<W>,
    pub(super) keys: Vec<Point>,
}

fn cell_coords(q: Point) -> (usize, usize, usize, usize) {
    let f = |v: f64, lo: f64, hi: f64, n: usize| -> usize {
        let t = ((v - lo) / (hi - lo) * n as f64).floor();
        if t.is_nan() {
            0
        } else {
            (t.max(0.0) as usize).min(n - 1)
        }
    };
    (
        f(q[0], 0.0, 1.0, NX),
        f(q[1], -1.0, 1.0, NY),
        f(q[2], 0.0, 1.0, NZ),
        usize::from(q[3] >= 0.0),
    )
}

fn cell_index(i: usize, j: usize, k: usize, s: usize) -> usize {
    ((s * NX + i) * NY + j) * NZ + k
}

fn cell_center(i: usize, j: usize, k: usize, s: usize) -> Point {
    let x = (i as f64 + 0.5) / NX as f64;
    let y = -1.0 + 2.0 * (j as f64 + 0.5) / NY as f64;
    let z = (k as f64 + 0.5) / NZ as f64;
    let r = 1.0 - x.powi(4) - y.powi(4) - z * z;
    let v = r.max(0.0).powf(0.75) * if s == 1 { 1.0 } else { -1.0 };
    [x, y, z, v]
}

pub(super) fn key_dist(a: Point, b: Point) -> f64 {
    (0..4).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>()
}

/// Samples of the optimal domain (normalized covector at unit time with
/// t ≤ t_cut), returned as (θ, ĉ, α̂) with σ = 1, t given.
fn samples() -> Vec<(f64, f64, f64, f64)> {
    let mut out = Vec::new();
    // Moduli: uniform in the middle, geometric towards 0 and 1.
    let mut ks: Vec<f64> = (1..=24).map(|i| i as f64 / 25.0).collect();
    for e in 1..=8 {
        let d = 10f64.powf(-(e as f64) * 0.75 - 1.0);
        ks.push(d);
        ks.push(1.0 - d);
    }
    ks.push(0.9089);
    for &k in &ks {
        let mc = (1.0 - k) * (1.0 + k);
        let Ok(par) = Parameter::from_mc(mc) else {
            continue;
        };
        let kk = par.complete_k();
        // C1.
        let p1 = crate::cut::p1_of_mc(mc);
        let (nt, np) = (40, 24);
        for it in 0..nt {
            let tau = 4.0 * kk * it as f64 / nt as f64;
            for ip in 1..=np {
                let frac = ip as f64 / np as f64;
                let p = p1 * frac * (1.0 - 1e-9);
                let u0 = tau - p;
                let (s, c, d) = par.sn_cn_dn(u0);
                let th = 2.0 * (k * s).atan2(d);
                let cc = 2.0 * k * c;
                out.push((th, cc, 1.0, 2.0 * p));
            }
        }
        // C2.
        for &sg in &[1.0, -1.0] {
            for it in 0..(nt / 2) {
                let tau = 2.0 * kk * it as f64 / (nt / 2) as f64;
                for ip in 1..=np {
                    let p = kk * ip as f64 / np as f64 * (1.0 - 1e-9);
                    let w0 = tau - p;
                    let (s, c, d) = par.sn_cn_dn(w0);
                    let th = 2.0 * (sg * s).atan2(c);
                    let cc = 2.0 * sg * d / k;
                    out.push((th, cc, 1.0, 2.0 * k * p));
                }
            }
        }
    }
    // Circles (C6) and near-lines.
    for it in 0..40 {
        let th = -PI + 2.0 * PI * it as f64 / 40.0;
        for ic in 0..24 {
            let ct = -2.0 * PI + 4.0 * PI * (ic as f64 + 0.5) / 24.0;
            out.push((th, ct, 0.0, 1.0));
        }
    }
    out
}

/// Map over the table samples on plain scoped threads, in order. Not rayon:
/// the global solver is built inside `OnceLock::get_or_init`, and rayon
/// workers blocked on the same lock could otherwise starve the pool
/// (deadlock when `solve` is first called from inside a rayon job).
pub(super) fn build_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let n = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 8);
    let chunk = items.len().div_ceil(n).max(1);
    let f = &f;
    std::thread::scope(|sc| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|c| sc.spawn(move || c.iter().map(f).collect::<Vec<R>>()))
            .collect();
        let mut out = Vec::with_capacity(items.len());
        for h in handles {
            match h.join() {
                Ok(v) => out.extend(v),
                // A panicking sample evaluation is a bug; re-raise it.
                Err(e) => std::panic::resume_unwind(e),
            }
        }
        out
    })
}

/// Build the table of starts (on plain threads, [`build_map`]).
pub(super) fn build_table() -> Table {
    let raw = samples();
    let built: Vec<Option<(W, Point)>> = build_map(&raw, |&(th, c, a, t)| {
        let q = exp_map(Covector::new(th, c, a), t).ok()?;
        let (l, qh) = normalize(q)?;
        Some(([th, c * t, a * t * t, t / l], qh))
    });
    let mut entries: Vec<W> = Vec::new();
    let mut keys: Vec<Point> = Vec::new();
    for (w, qh) in built.into_iter().flatten() {
        for (wa, qa) in [
            (w, qh),
            (
                [w[0] + PI, w[1], -w[2], w[3]],
                [-qh[0], -qh[1], qh[2], -qh[3]],
            ),
        ] {
            let (red, qr) = reduce(qa);
            // The reduction maps act on covectors as on end points' preimages.
            let wr = unreduce(red, wa);
            entries.push([wrap(wr[0]), wr[1], wr[2], wr[3]]);
            keys.push(qr);
        }
    }
    let ncell = 2 * NX * NY * NZ;
    let mut best: Vec<(f64, u32)> = vec![(f64::INFINITY, u32::MAX); ncell];
    for (e, q) in keys.iter().enumerate() {
        let (i, j, k, s) = cell_coords(*q);
        let ci = cell_index(i, j, k, s);
        let d = key_dist(*q, cell_center(i, j, k, s));
        if d < best[ci].0 {
            best[ci] = (d, e as u32);
        }
    }
    // Flood fill of empty cells from their filled neighbours (BFS).
    let mut cell: Vec<u32> = best.iter().map(|b| b.1).collect();
    let mut frontier: Vec<usize> = (0..ncell).filter(|&c| cell[c] != u32::MAX).collect();
    while !frontier.is_empty() {
        let mut next = Vec::new();
        for &c in &frontier {
            let k = c % NZ;
            let j = (c / NZ) % NY;
            let i = (c / (NZ * NY)) % NX;
            let s = c / (NZ * NY * NX);
            for (di, dj, dk) in [
                (1i64, 0i64, 0i64),
                (-1, 0, 0),
                (0, 1, 0),
                (0, -1, 0),
                (0, 0, 1),
                (0, 0, -1),
            ] {
                let (a, b, d) = (i as i64 + di, j as i64 + dj, k as i64 + dk);
                if a < 0 || b < 0 || d < 0 || a >= NX as i64 || b >= NY as i64 || d >= NZ as i64 {
                    continue;
                }
                let n = cell_index(a as usize, b as usize, d as usize, s);
                if cell[n] == u32::MAX {
                    cell[n] = cell[c];
                    next.push(n);
                }
            }
        }
        frontier = next;
    }
    Table {
        cell,
        entries,
        keys,
    }
}

/// Start indices around the cell of q within Chebyshev radius r (both signs
/// of v near the equator), sorted by key distance, deduplicated.
pub(super) fn starts(tab: &Table, q: Point, r: i64) -> Vec<u32> {
    let (i, j, k, s) = cell_coords(q);
    let mut out: Vec<u32> = Vec::new();
    let signs: &[usize] = if q[3].abs() < 0.3 {
        &[0, 1]
    } else if s == 1 {
        &[1]
    } else {
        &[0]
    };
    for &ss in signs {
        for di in -r..=r {
            for dj in -r..=r {
                for dk in -r..=r {
                    let (a, b, d) = (i as i64 + di, j as i64 + dj, k as i64 + dk);
                    if a < 0 || b < 0 || d < 0 || a >= NX as i64 || b >= NY as i64 || d >= NZ as i64
                    {
                        continue;
                    }
                    let e = tab.cell[cell_index(a as usize, b as usize, d as usize, ss)];
                    if e != u32::MAX {
                        out.push(e);
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    out.sort_by(|&a, &b| {
        key_dist(tab.keys[a as usize], q)
            .total_cmp(&key_dist(tab.keys[b as usize], q))
            .then(a.cmp(&b))
    });
    out
}

/// Starting covector for a table entry, moved to the target's scale: the
/// entry reaches key κ in time T; the dilation that maps κ's norm (1) to q's
/// norm (1) is the identity, so the entry is used as is.
pub(super) fn start_w(tab: &Table, e: u32) -> W {
    tab.entries[e as usize]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_filled() {
        let t = build_table();
        assert!(t.cell.iter().all(|&c| c != u32::MAX));
        assert!(t.entries.len() > 10_000);
    }
}
