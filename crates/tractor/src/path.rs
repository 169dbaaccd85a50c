//! Paths of the tractor: pieces of constant curvature, integrated exactly
//! for the tractor and by a fine fixed-step RK4 (with its variational
//! equations) for the trailer angle.

use serde::{Deserialize, Serialize};

use crate::Tractor;

/// A state `(x, y, θ, φ)`: the tractor's rear-axle midpoint, its heading and
/// the trailer angle (trailer heading `θ + φ`). Radians, metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// x of the rear-axle midpoint (m).
    pub x: f64,
    /// y of the rear-axle midpoint (m).
    pub y: f64,
    /// Tractor heading (rad).
    pub theta: f64,
    /// Trailer angle relative to the tractor (rad).
    pub phi: f64,
}

impl State {
    /// A state from its coordinates.
    pub const fn new(x: f64, y: f64, theta: f64, phi: f64) -> State {
        State { x, y, theta, phi }
    }

    /// `[x, y, θ, φ]`.
    pub fn to_array(self) -> [f64; 4] {
        [self.x, self.y, self.theta, self.phi]
    }

    /// The largest coordinate difference to `other`, headings compared
    /// modulo 2π.
    pub fn error_to(self, other: State) -> f64 {
        let dth = hitch_core::angle::wrap_pi(self.theta - other.theta);
        (self.x - other.x)
            .abs()
            .max((self.y - other.y).abs())
            .max(dth.abs())
            .max((self.phi - other.phi).abs())
    }

    /// The trailer axle's pose `(x, y, heading)` for a vehicle.
    pub fn trailer_pose(self, v: &Tractor) -> [f64; 3] {
        let (s, c) = self.theta.sin_cos();
        let hx = self.x - v.hitch_offset * c;
        let hy = self.y - v.hitch_offset * s;
        let th = self.theta + self.phi;
        let (s2, c2) = th.sin_cos();
        [hx - v.trailer_length * c2, hy - v.trailer_length * s2, th]
    }
}

/// One piece of a tractor path: a signed length (`> 0` forward, `< 0`
/// reverse, metres of rear-axle travel) at constant curvature (1/m; `> 0`
/// turns left when driving forward).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Piece {
    /// Signed length (m).
    pub length: f64,
    /// Curvature `κ = tan δ / wheelbase` (1/m).
    pub curvature: f64,
}

impl Piece {
    /// `+1` forward, `−1` reverse (`+1` for a zero length).
    pub fn gear(&self) -> i8 {
        if self.length < 0.0 { -1 } else { 1 }
    }
}

/// A tractor path: a start and pieces of constant curvature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TractorPath {
    /// The start state.
    pub start: State,
    /// The pieces, in order.
    pub pieces: Vec<Piece>,
}

/// Pieces shorter than this do not make a gear change.
pub const MIN_PIECE: f64 = 1e-3;

impl TractorPath {
    /// Total rear-axle travel `Σ |length|` (m).
    pub fn length(&self) -> f64 {
        self.pieces.iter().map(|p| p.length.abs()).sum()
    }

    /// Reverse travel (m).
    pub fn reverse_length(&self) -> f64 {
        self.pieces
            .iter()
            .filter(|p| p.length < 0.0)
            .map(|p| -p.length)
            .sum()
    }

    /// Gear changes between pieces of at least [`MIN_PIECE`].
    pub fn cusps(&self) -> usize {
        let mut gear = 0i8;
        let mut n = 0;
        for p in self.pieces.iter().filter(|p| p.length.abs() >= MIN_PIECE) {
            if gear != 0 && p.gear() != gear {
                n += 1;
            }
            gear = p.gear();
        }
        n
    }

    /// `forward + reverse_factor · reverse + gear_change · cusps`, as the car's
    /// Reeds–Shepp costs are given.
    pub fn cost(&self, reverse_factor: f64, gear_change: f64) -> f64 {
        let rev = self.reverse_length();
        self.length() - rev + reverse_factor * rev + gear_change * self.cusps() as f64
    }

    /// The largest `|κ|` of a piece.
    pub fn max_curvature(&self) -> f64 {
        self.pieces
            .iter()
            .map(|p| p.curvature.abs())
            .fold(0.0, f64::max)
    }

    /// The end state (this crate's integrator).
    pub fn end(&self, v: &Tractor) -> State {
        let mut q = self.start;
        for p in &self.pieces {
            q = advance(v, q, *p, p.length).state;
        }
        q
    }

    /// The largest `|φ|` along the path, at the integrator's nodes (about
    /// every 0.5 % of a radian of trailer motion).
    pub fn max_abs_phi(&self, v: &Tractor) -> f64 {
        let mut q = self.start;
        let mut m = q.phi.abs();
        for p in &self.pieces {
            let a = advance(v, q, *p, p.length);
            m = m.max(a.max_abs_phi);
            q = a.state;
        }
        m
    }

    /// States at arc-length spacing `ds` along each piece, the ends of every
    /// piece included: `(s, state, curvature, gear)` with `s` the travelled
    /// distance.
    ///
    /// `ds` below `1e-6 ·` the path length is raised to it (so the count of
    /// samples stays bounded).
    pub fn sample(&self, v: &Tractor, ds: f64) -> Vec<(f64, State, f64, i8)> {
        let total = self.length();
        let ds = if ds.is_finite() && ds > 0.0 {
            ds
        } else {
            total.max(1e-9)
        };
        let ds = ds.max(total * 1e-6);
        let mut out = vec![(
            0.0,
            self.start,
            self.pieces.first().map_or(0.0, |p| p.curvature),
            1,
        )];
        let mut q = self.start;
        let mut s0 = 0.0;
        for p in &self.pieces {
            let len = p.length.abs();
            let n = ((len / ds).ceil() as usize).max(1);
            for k in 1..=n {
                let frac = k as f64 / n as f64;
                let st = advance(v, q, *p, p.length * frac).state;
                out.push((s0 + len * frac, st, p.curvature, p.gear()));
            }
            q = advance(v, q, *p, p.length).state;
            s0 += len;
        }
        out
    }
}

/// What integrating one piece gives: the end state and the derivatives the
/// local planner needs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Advance {
    pub(crate) state: State,
    /// `∂φ_end/∂φ_start`.
    pub(crate) dphi_dphi0: f64,
    /// `∂φ_end/∂κ` at fixed length.
    pub(crate) dphi_dkappa: f64,
    /// `∂(x, y)_end/∂κ` at fixed length.
    pub(crate) dxy_dkappa: [f64; 2],
    /// `dφ/ds` at the end.
    pub(crate) phi_rate: f64,
    /// `max |φ|` over the nodes.
    pub(crate) max_abs_phi: f64,
}

/// Trailer-angle change per RK4 step, in radians of the fastest rate.
const STEP_RATE: f64 = 0.004;

/// `sin z / z` and its derivative, with series near 0.
fn sinc(z: f64) -> (f64, f64) {
    if z.abs() < 1e-3 {
        let z2 = z * z;
        (1.0 - z2 / 6.0 + z2 * z2 / 120.0, -z / 3.0 + z * z2 / 30.0)
    } else {
        let (s, c) = z.sin_cos();
        (s / z, (z * c - s) / (z * z))
    }
}

/// Integrate `piece` for the signed length `len` (same sign as the piece's)
/// from `q`.
pub(crate) fn advance(v: &Tractor, q: State, piece: Piece, len: f64) -> Advance {
    let k = piece.curvature;
    let (lr, lt) = (v.hitch_offset, v.trailer_length);
    // Tractor: the chord of the arc.
    let half = 0.5 * k * len;
    let (sc, dsc) = sinc(half);
    let mid = q.theta + half;
    let (sm, cm) = mid.sin_cos();
    let chord = len * sc;
    let state_xy = [q.x + chord * cm, q.y + chord * sm];
    // d/dκ of the chord vector: len·[sinc'(h)·(len/2)·e + sinc(h)·(len/2)·e⊥]
    let a = len * dsc * 0.5 * len;
    let b = len * sc * 0.5 * len;
    let dxy_dkappa = [a * cm - b * sm, a * sm + b * cm];
    // Trailer: φ' = f, v' = f_φ v, w' = f_φ w + f_κ over signed s.
    let f = |phi: f64| {
        let (sp, cp) = phi.sin_cos();
        let fv = -sp / lt - k * (lr * cp / lt + 1.0);
        let fphi = -cp / lt + k * lr * sp / lt;
        let fk = -(lr * cp / lt + 1.0);
        (fv, fphi, fk)
    };
    let rate = (1.0 + k.abs() * lr) / lt + k.abs();
    let n = ((len.abs() * rate / STEP_RATE).ceil() as usize).clamp(1, 50_000_000);
    let h = len / n as f64;
    let (mut phi, mut dv, mut dw) = (q.phi, 1.0, 0.0);
    let mut max_abs_phi = phi.abs();
    for _ in 0..n {
        let (f1, a1, c1) = f(phi);
        let (k1, v1, w1) = (f1, a1 * dv, a1 * dw + c1);
        let (f2, a2, c2) = f(phi + 0.5 * h * k1);
        let (k2, v2, w2) = (f2, a2 * (dv + 0.5 * h * v1), a2 * (dw + 0.5 * h * w1) + c2);
        let (f3, a3, c3) = f(phi + 0.5 * h * k2);
        let (k3, v3, w3) = (f3, a3 * (dv + 0.5 * h * v2), a3 * (dw + 0.5 * h * w2) + c3);
        let (f4, a4, c4) = f(phi + h * k3);
        let (k4, v4, w4) = (f4, a4 * (dv + h * v3), a4 * (dw + h * w3) + c4);
        phi += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        dv += h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
        dw += h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4);
        max_abs_phi = max_abs_phi.max(phi.abs());
    }
    Advance {
        state: State::new(state_xy[0], state_xy[1], q.theta + k * len, phi),
        dphi_dphi0: dv,
        dphi_dkappa: dw,
        dxy_dkappa,
        phi_rate: f(phi).0,
        max_abs_phi,
    }
}
