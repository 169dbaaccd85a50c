//! The seed table: geodesics of every domain on a grid of (a, φ₀, t) with
//! t ≤ min(t_cut, 12), bucketed by their end points (x, y, θ).

use super::domain::Domain;
use crate::pose::wrap_pi;
use crate::se2::exp::{Ext, p1};
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug)]
pub(super) struct Seed {
    pub(super) q: [f32; 3],
    pub(super) z: [f64; 3],
    pub(super) dom: u8,
}

pub(super) struct Table {
    pub(super) seeds: Vec<Seed>,
    /// Per cell and domain: index of the seed nearest to the cell centre.
    pub(super) cells: Vec<[u32; 4]>,
}

const NA: usize = 40;
const NP: usize = 36;
const NT: usize = 28;
/// Table times stop at min(t_cut, T_TABLE).
const T_TABLE: f64 = 12.0;

/// The modulus grid in the logit w = ln(m/m_c), uniform in [−9, 14]
/// (k from 0.011 to m_c = 8e-7; beyond, geodesics with t ≤ 12 barely change).
pub(super) fn grid_angle(i: usize) -> f64 {
    -9.0 + 23.0 * (i as f64 + 0.5) / NA as f64
}

const HALF: f64 = 6.0;
const H_XY: f64 = 0.3;
pub(super) const NXY: usize = 40;
pub(super) const NTH: usize = 32;
pub(super) const EMPTY: u32 = u32::MAX;

pub(super) fn cell_coords(x: f64, y: f64, th: f64) -> Option<(usize, usize, usize)> {
    let fx = ((x + HALF) / H_XY).floor();
    let fy = ((y + HALF) / H_XY).floor();
    if !(fx >= 0.0 && fx < NXY as f64 && fy >= 0.0 && fy < NXY as f64) {
        return None;
    }
    let ft = (((wrap_pi(th) + PI) / (2.0 * PI)) * NTH as f64).floor() as usize % NTH;
    Some((fx as usize, fy as usize, ft))
}

pub(super) fn cell_index(i: usize, j: usize, l: usize) -> usize {
    (i * NXY + j) * NTH + l
}

pub(super) fn cell_centre(i: usize, j: usize, l: usize) -> [f64; 3] {
    [
        -HALF + (i as f64 + 0.5) * H_XY,
        -HALF + (j as f64 + 0.5) * H_XY,
        -PI + (l as f64 + 0.5) * 2.0 * PI / NTH as f64,
    ]
}

pub(super) fn seed_dist(q: [f32; 3], p: [f64; 3]) -> f64 {
    let dx = q[0] as f64 - p[0];
    let dy = q[1] as f64 - p[1];
    let dt = wrap_pi(q[2] as f64 - p[2]);
    dx * dx + dy * dy + dt * dt
}

pub(super) fn build_table() -> Table {
    let mut seeds = Vec::with_capacity(4 * NA * NP * NT);
    for dom in Domain::ALL {
        for ia in 0..NA {
            let a = grid_angle(ia);
            let e0 = dom.ext(a, 0.0);
            let (par, tcut) = match e0 {
                Ext::C1 { par, .. } => (par, 2.0 * par.complete_k()),
                Ext::C2 { par, .. } => (par, 2.0 * par.k() * p1(&par)),
                _ => continue,
            };
            let tmax = tcut.min(T_TABLE);
            for ip in 0..NP {
                // Uniform in the amplitude: dense where the pendulum is fast.
                let phi0 = par.f(2.0 * PI * ip as f64 / NP as f64);
                let e = dom.ext(a, phi0);
                for it in 0..NT {
                    let t = tmax * (it as f64 + 1.0) / NT as f64;
                    let s = e.eval(t);
                    seeds.push(Seed {
                        q: [s.x as f32, s.y as f32, wrap_pi(s.theta) as f32],
                        z: [a, phi0, t],
                        dom: dom.0,
                    });
                }
            }
        }
    }
    let mut cells = vec![[EMPTY; 4]; NXY * NXY * NTH];
    let mut best = vec![[f64::INFINITY; 4]; NXY * NXY * NTH];
    for (idx, s) in seeds.iter().enumerate() {
        let (x, y, th) = (s.q[0] as f64, s.q[1] as f64, s.q[2] as f64);
        if let Some((i, j, l)) = cell_coords(x, y, th) {
            let c = cell_index(i, j, l);
            let d = seed_dist(s.q, cell_centre(i, j, l));
            let dm = s.dom as usize;
            if d < best[c][dm] {
                best[c][dm] = d;
                cells[c][dm] = idx as u32;
            }
        }
    }
    Table { seeds, cells }
}
