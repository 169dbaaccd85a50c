//! The seed table: unit-length extremals of every domain on a grid of
//! (w, φ₀, Δφ), bucketed by their end points (x, y, θ).

use super::domain::{Dom, dphi_max};
use crate::elastica::exp::Ext;
use crate::pose::wrap_pi;
use crate::se2::exp::param_of_logit;
use std::f64::consts::PI;
#[derive(Clone, Copy, Debug)]
pub(super) struct Seed {
    pub(super) q: [f32; 3],
    pub(super) z: [f64; 3],
    pub(super) energy: f32,
    pub(super) dom: u8,
}

pub(super) struct Table {
    pub(super) seeds: Vec<Seed>,
    cells: Vec<[u32; NSLOT]>,
}

const NW: usize = 30;
const NP: usize = 32;
const ND: usize = 28;
const NXY: usize = 25;
const H_XY: f64 = 2.0 / NXY as f64;
const NTH: usize = 32;
const EMPTY: u32 = u32::MAX;
/// Seed slots per cell: domain × quarter-period bin ⌊Δφ/K⌋.
const NSLOT: usize = 8;

pub(super) fn grid_w(i: usize) -> f64 {
    -8.0 + 20.0 * (i as f64 + 0.5) / NW as f64
}

pub(super) fn cell_of(x: f64, y: f64, th: f64) -> Option<(usize, usize, usize)> {
    let fx = ((x + 1.0) / H_XY).floor();
    let fy = ((y + 1.0) / H_XY).floor();
    if !(fx >= 0.0 && fx < NXY as f64 && fy >= 0.0 && fy < NXY as f64) {
        return None;
    }
    let ft = (((wrap_pi(th) + PI) / (2.0 * PI)) * NTH as f64).floor() as usize % NTH;
    Some((fx as usize, fy as usize, ft))
}

pub(super) fn cidx(i: usize, j: usize, l: usize) -> usize {
    (i * NXY + j) * NTH + l
}

pub(super) fn centre(i: usize, j: usize, l: usize) -> [f64; 3] {
    [
        -1.0 + (i as f64 + 0.5) * H_XY,
        -1.0 + (j as f64 + 0.5) * H_XY,
        -PI + (l as f64 + 0.5) * 2.0 * PI / NTH as f64,
    ]
}

pub(super) fn dist2(q: [f32; 3], p: [f64; 3]) -> f64 {
    let dx = q[0] as f64 - p[0];
    let dy = q[1] as f64 - p[1];
    let dt = wrap_pi(q[2] as f64 - p[2]);
    dx * dx + dy * dy + 0.1 * dt * dt
}

pub(super) fn slot_of(dom: Dom, phi0: f64, dphi: f64, kk: f64) -> usize {
    let (first, n) = dom.slots();
    let bin = first + ((dphi / kk).floor().max(0.0) as usize).min(n - 1);
    let _ = phi0;
    bin
}

pub(super) fn build() -> Table {
    let mut seeds = Vec::with_capacity(3 * NW * NP * ND);
    for dom in Dom::ALL {
        for iw in 0..NW {
            let w = grid_w(iw);
            let e0 = dom.ext(w, 0.0, 1.0);
            let (par, dmax) = match e0 {
                Ext::C1 { par, .. } | Ext::C2 { par, .. } => (par, dphi_max(dom, &e0)),
                _ => continue,
            };
            for ip in 0..NP {
                let phi0 = par.f(2.0 * PI * ip as f64 / NP as f64);
                for id in 0..ND {
                    // Strictly inside the Maxwell bound: at Δφ = Δφ_max the
                    // two branches of a Maxwell pair share their end point.
                    let dphi = dmax * (id as f64 + 0.75) / ND as f64;
                    let s = dom.ext(w, phi0, dphi).eval(1.0);
                    seeds.push(Seed {
                        q: [s.x as f32, s.y as f32, wrap_pi(s.theta) as f32],
                        z: [w, phi0, dphi],
                        energy: s.energy as f32,
                        dom: dom.0,
                    });
                }
            }
        }
    }
    let mut cells = vec![[EMPTY; NSLOT]; NXY * NXY * NTH];
    let mut best = vec![[f64::INFINITY; NSLOT]; NXY * NXY * NTH];
    for (idx, s) in seeds.iter().enumerate() {
        let Some((i, j, l)) = cell_of(s.q[0] as f64, s.q[1] as f64, s.q[2] as f64) else {
            continue;
        };
        let c = cidx(i, j, l);
        let dom = Dom(s.dom);
        let kk = param_of_logit(s.z[0]).complete_k();
        let sl = slot_of(dom, s.z[1], s.z[2], kk);
        let d = dist2(s.q, centre(i, j, l));
        if d < best[c][sl] {
            best[c][sl] = d;
            cells[c][sl] = idx as u32;
        }
    }
    Table { seeds, cells }
}

pub(super) fn nearest(tab: &Table, p: [f64; 3], n: usize) -> Vec<(f64, usize)> {
    let mut near: Vec<(f64, usize)> = Vec::with_capacity(n + 1);
    for (idx, s) in tab.seeds.iter().enumerate() {
        let d = dist2(s.q, p);
        if near.len() < n || d < near[near.len() - 1].0 {
            let pos = near.partition_point(|e| e.0 < d);
            near.insert(pos, (d, idx));
            near.truncate(n);
        }
    }
    near
}

/// The seeds of the cells around `p`: per slot (domain × quarter-period
/// sheet) the nearest seed of the target's cell, else of its 3 × 3 × 3
/// block, else of its 5 × 5 × 5 block; sorted by energy.
pub(super) fn cell_seeds(tab: &Table, p: [f64; 3]) -> Vec<Seed> {
    let mut slots: [(f64, u32); NSLOT] = [(f64::INFINITY, EMPTY); NSLOT];
    if let Some((i, j, l)) = cell_of(p[0], p[1], p[2]) {
        for radius in [0i64, 1, 2] {
            for di in -radius..=radius {
                for dj in -radius..=radius {
                    for dl in -radius..=radius {
                        if di.abs().max(dj.abs()).max(dl.abs()) != radius {
                            continue;
                        }
                        let (ii, jj) = (i as i64 + di, j as i64 + dj);
                        if ii < 0 || jj < 0 || ii >= NXY as i64 || jj >= NXY as i64 {
                            continue;
                        }
                        let ll = (l as i64 + dl).rem_euclid(NTH as i64) as usize;
                        for (sl, &idx) in tab.cells[cidx(ii as usize, jj as usize, ll)]
                            .iter()
                            .enumerate()
                        {
                            if idx == EMPTY
                                || slots[sl].1 != EMPTY
                                    && radius > 0
                                    && slots[sl].0 < f64::INFINITY
                                    && radius > 1
                            {
                                continue;
                            }
                            let d = dist2(tab.seeds[idx as usize].q, p);
                            if d < slots[sl].0 {
                                slots[sl] = (d, idx);
                            }
                        }
                    }
                }
            }
        }
    }
    let mut order: Vec<Seed> = slots
        .iter()
        .filter(|s| s.1 != EMPTY)
        .map(|s| tab.seeds[s.1 as usize])
        .collect();
    order.sort_by(|a, b| a.energy.total_cmp(&b.energy));
    order
}
