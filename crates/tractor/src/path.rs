//! Paths of the tractor: pieces of constant curvature, integrated exactly
//! in closed form, the tractor's arc and the trailer angle alike.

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

    /// The end state (closed form, [`Piece::state_at`]).
    pub fn end(&self, v: &Tractor) -> State {
        let mut q = self.start;
        for p in &self.pieces {
            q = advance(v, q, *p, p.length).state;
        }
        q
    }

    /// The largest `|φ|` along the path: `φ` is monotone along a piece of
    /// constant curvature, so the pieces' ends bound it.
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

/// `dφ/ds` at `φ` on a piece of curvature `k`.
fn phi_rate(lr: f64, lt: f64, k: f64, phi: f64) -> f64 {
    let (sp, cp) = phi.sin_cos();
    -sp / lt - k * (lr * cp / lt + 1.0)
}

/// Integrate `piece` for the signed length `len` (same sign as the piece's)
/// from `q`: the tractor's arc and the trailer angle in closed form
/// ([`phi_after`]); the trailer angle's derivatives by central differences
/// of the closed form (relative accuracy ≈ 1e-10, ample for the
/// Gauss–Newton steps, whose residual is exact).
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
    let phi = phi_after(lr, lt, k, q.phi, len);
    let ep = 1e-6;
    let dphi_dphi0 = (phi_after(lr, lt, k, q.phi + ep, len)
        - phi_after(lr, lt, k, q.phi - ep, len))
        / (2.0 * ep);
    let ek = 1e-6 * (v.max_curvature() + k.abs());
    let dphi_dkappa = (phi_after(lr, lt, k + ek, q.phi, len)
        - phi_after(lr, lt, k - ek, q.phi, len))
        / (2.0 * ek);
    Advance {
        state: State::new(state_xy[0], state_xy[1], q.theta + k * len, phi),
        dphi_dphi0,
        dphi_dkappa,
        dxy_dkappa,
        phi_rate: phi_rate(lr, lt, k, phi),
        // φ is monotone along a piece: its ends bound it.
        max_abs_phi: q.phi.abs().max(phi.abs()),
    }
}

/// The reference integration of the trailer angle: fixed-step RK4 with
/// `n` steps (the test oracle of the closed form).
#[cfg(test)]
fn phi_rk4(v: &Tractor, k: f64, phi0: f64, len: f64, n: usize) -> f64 {
    let (lr, lt) = (v.hitch_offset, v.trailer_length);
    let h = len / n as f64;
    let mut phi = phi0;
    for _ in 0..n {
        let k1 = phi_rate(lr, lt, k, phi);
        let k2 = phi_rate(lr, lt, k, phi + 0.5 * h * k1);
        let k3 = phi_rate(lr, lt, k, phi + 0.5 * h * k2);
        let k4 = phi_rate(lr, lt, k, phi + h * k3);
        phi += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    phi
}

/// The trailer angle after the signed arc length `s` of the rear axle at
/// constant curvature `k`, in closed form.
///
/// Along such a piece `dφ/ds = a sin φ + b cos φ + c` with `a = −1/l_t`,
/// `b = −k l_r/l_t`, `c = −k`. With `a sin φ + b cos φ = ρ sin(φ + α)` and
/// `ψ = φ + α`, the half-angle vector `w = (sin ψ/2, cos ψ/2)` moves
/// *linearly*, `w' = M w` with `M = [[ρ/2, c/2], [−c/2, −ρ/2]]`, up to a
/// positive factor (the Riccati equation of `tan ψ/2`). `M² = ω² I` with
/// `ω² = (ρ² − c²)/4`, so `exp(sM) = C I + S M` (hyperbolic for `ω² > 0`,
/// where `ψ` tends to an equilibrium, trigonometric for `ω² < 0`, where `ψ`
/// winds: the trailer cannot follow and jackknifes). `φ` is monotone along
/// the piece (a scalar autonomous equation); the turn of `w` fixes `ψ`
/// modulo 2π and the direction of motion and the count of whole periods
/// fix the rest.
pub(crate) fn phi_after(lr: f64, lt: f64, k: f64, phi0: f64, s: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if s == 0.0 {
        return phi0;
    }
    let (a, b, c) = (-1.0 / lt, -k * lr / lt, -k);
    let rho = a.hypot(b);
    let alpha = b.atan2(a);
    let psi0 = phi0 + alpha;
    let f0 = rho * psi0.sin() + c;
    // Direction of ψ's motion along the signed length (0: at rest).
    let dir = (f0 * s).signum();
    if f0 == 0.0 {
        return phi0;
    }
    let w2 = 0.25 * (rho * rho - c * c);
    let (h0, q0) = (0.5 * psi0).sin_cos();
    // M w0.
    let mw = [
        0.5 * rho * h0 + 0.5 * c * q0,
        -0.5 * c * h0 - 0.5 * rho * q0,
    ];
    // Turn over a signed length t within less than a period: the
    // direction of exp(tM) w0, by a positive multiple.
    let raw_turn = |t: f64| -> f64 {
        let (cc, ss) = if w2 >= 0.0 {
            let om = w2.sqrt();
            let x = om * t;
            // cosh x · (w0 + tanh(x)/ω · M w0): the direction only.
            let th = if x.abs() < 1e-6 {
                t * (1.0 - x * x / 3.0)
            } else {
                x.tanh() / om
            };
            (1.0, th)
        } else {
            let om = (-w2).sqrt();
            let x = om * t;
            let si = if x.abs() < 1e-6 {
                t * (1.0 - x * x / 6.0)
            } else {
                x.sin() / om
            };
            (x.cos(), si)
        };
        let h = cc * h0 + ss * mw[0];
        let q = cc * q0 + ss * mw[1];
        let psi = 2.0 * h.atan2(q);
        // ψ(t) − ψ0 in (−π, π], then on the side of the motion.
        let mut d = (psi - psi0 + PI).rem_euclid(TAU) - PI;
        if d * dir < 0.0 && d.abs() > 1e-9 {
            d += TAU * dir;
        }
        d
    };
    let dpsi = if w2 >= 0.0 {
        raw_turn(s)
    } else {
        // Whole periods π/|ω| of w's direction each turn ψ by 2π.
        let period = PI / (-w2).sqrt();
        let n = (s.abs() / period).floor();
        let rest = s - s.signum() * n * period;
        dir * TAU * n + raw_turn(rest)
    };
    phi0 + dpsi
}

impl Piece {
    /// The state after the signed length `s` (same sign as the piece's
    /// length; `s = length` gives its end) from `q`, in closed form: the
    /// tractor on its arc, the trailer angle by the closed-form solution
    /// of `dφ/ds = −sin φ / l_t − κ (l_r cos φ / l_t + 1)` (exact up to
    /// rounding; `φ` is monotone along the piece).
    pub fn state_at(&self, v: &Tractor, q: State, s: f64) -> State {
        let k = self.curvature;
        let half = 0.5 * k * s;
        let (sc, _) = sinc(half);
        let (sm, cm) = (q.theta + half).sin_cos();
        let chord = s * sc;
        State::new(
            q.x + chord * cm,
            q.y + chord * sm,
            q.theta + k * s,
            phi_after(v.hitch_offset, v.trailer_length, k, q.phi, s),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form agrees with the fine RK4 integration in every regime:
    /// towards an equilibrium (forward), away from it (reverse), and the
    /// winding jackknife of a tight turn with a long trailer.
    #[test]
    fn closed_form_phi_matches_the_integration() {
        let vs = [
            Tractor::car_with_caravan(),
            Tractor::semi_trailer(),
            Tractor::farm_tractor(),
        ];
        let mut worst: f64 = 0.0;
        for v in &vs {
            let kmax = v.max_curvature();
            for &k in &[-kmax, -0.5 * kmax, -1e-9, 0.0, 0.3 * kmax, kmax, 3.0 * kmax] {
                for &phi0 in &[-1.0, -0.3, 0.0, 0.2, 0.9] {
                    for &len in &[-12.0, -3.0, -0.4, 0.5, 4.0, 30.0] {
                        let p = Piece {
                            length: len,
                            curvature: k,
                        };
                        let q = State::new(1.0, -2.0, 0.4, phi0);
                        // RK4 every 2.5 mm: errors far below the tolerance.
                        let n = (len.abs() * 400.0) as usize;
                        let a = phi_rk4(v, k, phi0, len, n);
                        let b = p.state_at(v, q, len);
                        let e = (a - b.phi).abs();
                        worst = worst.max(e);
                        assert!(e < 1e-9, "{v:?} k {k} φ0 {phi0} s {len}: {a} vs {b:?}");
                        // The solver's derivatives against differences of the oracle.
                        let ad = advance(v, q, p, len);
                        assert!((ad.state.phi - b.phi).abs() < 1e-15 * (1.0 + b.phi.abs()));
                        let e = 1e-5;
                        let fd = (phi_rk4(v, k, phi0 + e, len, n)
                            - phi_rk4(v, k, phi0 - e, len, n))
                            / (2.0 * e);
                        assert!(
                            (ad.dphi_dphi0 - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                            "{} vs {fd}",
                            ad.dphi_dphi0
                        );
                    }
                }
            }
        }
        assert!(worst < 1e-7, "{worst}");
    }
}
