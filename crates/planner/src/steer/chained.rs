//! The chained form of the trailer with `l_r = 0` and its sinusoidal
//! steering (Murray–Sastry). `docs/math/steering.md#the-chained-form`.
//!
//! With the trailer axle `p_t = (x, y) − l_t(cos ψ, sin ψ)`, its heading
//! `ψ = θ + φ`, both written in the frame of the goal's trailer
//! (`(X, Y) = R(−ψ_g)(p_t − p_{t,g})`, `Ψ = ψ − ψ_g`):
//!
//! ```text
//! z₁ = X,  z₂ = −tan φ / (l_t cos³Ψ),  z₃ = tan Ψ,  z₄ = Y,
//! ż₁ = w₁, ż₂ = w₂, ż₃ = z₂ w₁, ż₄ = z₃ w₁,
//! u₁ = w₁ / (cos φ cos Ψ),   u₂ = −u₁ sin φ / l_t − (w₂ − f_Ψ Ψ̇)/f_φ,
//! ```
//!
//! on the domain `|Ψ| < π/2`, `|φ| < π/2`.

use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

use hitch_trailer::{TrailerPose, TrailerRobot, wrap_angle};
use nalgebra::Vector4;

use super::engel::{WAVE_STEPS, rk4};
use super::law::{Map, Segment, Wave};

/// The chained-form chart of a robot with `l_r = 0` at a goal pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainedChart {
    l_t: f64,
    /// The goal's trailer axle.
    axle: [f64; 2],
    /// The goal's trailer heading `ψ_g`.
    psi: f64,
}

impl ChainedChart {
    /// The chart at `goal`; `None` unless `l_r = 0`.
    pub fn new(robot: &TrailerRobot, goal: &TrailerPose) -> Option<Self> {
        if robot.l_r() != 0.0 {
            return None;
        }
        let psi = goal.theta + goal.phi;
        let l_t = robot.l_t();
        Some(Self {
            l_t,
            axle: [goal.x - l_t * psi.cos(), goal.y - l_t * psi.sin()],
            psi,
        })
    }

    /// `z(q)`, or `None` outside the domain `|Ψ| < π/2`, `|φ| < π/2`
    /// (angles mod 2π).
    pub fn to_chained(&self, q: &TrailerPose) -> Option<Vector4<f64>> {
        let phi = wrap_angle(q.phi);
        let psi = q.theta + q.phi;
        let big_psi = wrap_angle(psi - self.psi);
        if !(phi.abs() < FRAC_PI_2 && big_psi.abs() < FRAC_PI_2) {
            return None;
        }
        let px = q.x - self.l_t * psi.cos() - self.axle[0];
        let py = q.y - self.l_t * psi.sin() - self.axle[1];
        let (s, c) = self.psi.sin_cos();
        let (x, y) = (c * px + s * py, -s * px + c * py);
        let z2 = -phi.tan() / (self.l_t * big_psi.cos().powi(3));
        let z = Vector4::new(x, z2, big_psi.tan(), y);
        z.iter().all(|v| v.is_finite()).then_some(z)
    }

    /// The pose of `z` (exact inverse of [`ChainedChart::to_chained`] on its
    /// domain; `θ` and `φ` in `(−π, π]` about the goal's).
    pub fn from_chained(&self, z: &Vector4<f64>) -> TrailerPose {
        let big_psi = z[2].atan();
        let phi = (-z[1] * self.l_t * big_psi.cos().powi(3)).atan();
        let psi = big_psi + self.psi;
        let (s, c) = self.psi.sin_cos();
        let px = self.axle[0] + c * z[0] - s * z[3];
        let py = self.axle[1] + s * z[0] + c * z[3];
        TrailerPose::new(
            px + self.l_t * psi.cos(),
            py + self.l_t * psi.sin(),
            psi - phi,
            phi,
        )
    }

    /// The trailer controls `u` whose image under the chart is the chained
    /// control `w` at `z`.
    pub fn trailer_controls(&self, z: &Vector4<f64>, w: (f64, f64)) -> (f64, f64) {
        controls(self.l_t, z, w)
    }

    /// The chained controls `w` of the trailer controls `u` at `q`
    /// (`w₁ = ż₁`, `w₂ = ż₂`); `None` outside the domain.
    pub fn chained_controls(&self, q: &TrailerPose, u: (f64, f64)) -> Option<(f64, f64)> {
        self.to_chained(q)?;
        let phi = wrap_angle(q.phi);
        let big_psi = wrap_angle(q.theta + q.phi - self.psi);
        let l = self.l_t;
        let (sp, cp) = phi.sin_cos();
        let cq = big_psi.cos();
        let w1 = u.0 * cp * cq;
        let psi_dot = -u.0 * sp / l;
        let phi_dot = psi_dot - u.1;
        let (f_phi, f_psi) = partials(l, phi, big_psi);
        Some((w1, f_phi * phi_dot + f_psi * psi_dot))
    }
}

/// `(∂z₂/∂φ, ∂z₂/∂Ψ)` of `z₂ = −tan φ/(l cos³Ψ)`.
fn partials(l: f64, phi: f64, big_psi: f64) -> (f64, f64) {
    let cp = phi.cos();
    let (sq, cq) = big_psi.sin_cos();
    (
        -1.0 / (l * cp * cp * cq.powi(3)),
        -3.0 * phi.tan() * sq / (l * cq.powi(4)),
    )
}

fn controls(l: f64, z: &Vector4<f64>, w: (f64, f64)) -> (f64, f64) {
    let big_psi = z[2].atan();
    let cq = big_psi.cos();
    let phi = (-z[1] * l * cq.powi(3)).atan();
    let (sp, cp) = phi.sin_cos();
    let u1 = w.0 / (cp * cq);
    let psi_dot = -u1 * sp / l;
    let (f_phi, f_psi) = partials(l, phi, big_psi);
    let phi_dot = (w.1 - f_psi * psi_dot) / f_phi;
    (u1, psi_dot - phi_dot)
}

fn chained_rhs(w: (f64, f64), z: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(w.0, w.1, z[1] * w.0, z[2] * w.0)
}

/// A chained-form model path of one segment: the state at `n + 1` equally
/// spaced nodes (RK4), evaluated between nodes by one RK4 step.
#[derive(Debug, Clone)]
pub(crate) struct ChainedPath {
    l_t: f64,
    wave: Wave,
    h: f64,
    nodes: Vec<Vector4<f64>>,
}

impl ChainedPath {
    fn new(l_t: f64, wave: Wave, z0: &Vector4<f64>) -> Self {
        let n = ((wave.duration * WAVE_STEPS as f64).ceil() as usize).max(16);
        let h = wave.duration / n as f64;
        let mut nodes = Vec::with_capacity(n + 1);
        let mut z = *z0;
        nodes.push(z);
        for i in 0..n {
            let t0 = i as f64 * h;
            z = rk4(
                |s, q: &Vector4<f64>| chained_rhs(wave.at(t0 + s), q),
                &z,
                h,
                1,
            );
            nodes.push(z);
        }
        Self {
            l_t,
            wave,
            h,
            nodes,
        }
    }

    fn end(&self) -> Vector4<f64> {
        self.nodes[self.nodes.len() - 1]
    }

    fn state(&self, tau: f64) -> Vector4<f64> {
        let n = self.nodes.len() - 1;
        let i = ((tau / self.h).floor().max(0.0) as usize).min(n);
        let dt = tau - i as f64 * self.h;
        if dt <= 0.0 {
            return self.nodes[i];
        }
        let t0 = i as f64 * self.h;
        let w = self.wave;
        rk4(
            |s, q: &Vector4<f64>| chained_rhs(w.at(t0 + s), q),
            &self.nodes[i],
            dt,
            1,
        )
    }

    pub(crate) fn trailer_controls(&self, tau: f64, w: (f64, f64)) -> (f64, f64) {
        controls(self.l_t, &self.state(tau), w)
    }
}

/// Sinusoidal steering of the chained form from `z0` to `goal`
/// (Murray–Sastry): a straight segment in `(z₁, z₂)` at unit speed, then
/// `w = (a sin 2πτ, b cos 2πτ)` for `z₃` (`Δz₃ = κ₂ab`), then
/// `w = (a′ sin 2πτ, b′ cos 4πτ)` for `z₄` (`Δz₄ = κ₃a′²b′`), each with the
/// response measured by integration. Returns the segments of the trailer
/// law and the model end point; `None` when a segment would be longer
/// than [`MAX_SPAN`] or a wave's amplitude above [`MAX_AMPLITUDE`] (a
/// start far outside the chart's useful range, e.g. next to its singular
/// set, where the model path is meaningless and its nodes would not fit in
/// memory).
pub(crate) fn steer(
    chart: &ChainedChart,
    z0: &Vector4<f64>,
    goal: &Vector4<f64>,
) -> Option<(Vec<Segment>, Vector4<f64>)> {
    let l = chart.l_t;
    let mut out = vec![];
    let mut z = *z0;
    let mut fits = true;
    let mut push = |w: Wave, z: &mut Vector4<f64>| {
        let amplitude = w.c1.abs().max(w.c2.abs()).max(w.a.abs()).max(w.b.abs());
        if !(w.duration <= MAX_SPAN && amplitude <= MAX_AMPLITUDE) {
            fits = false;
            return;
        }
        let p = ChainedPath::new(l, w, z);
        *z = p.end();
        out.push(Segment {
            wave: w,
            map: Map::Chained(Arc::new(p)),
        });
    };
    let (d1, d2) = (goal[0] - z[0], goal[1] - z[1]);
    let r = d1.hypot(d2);
    if r > 0.0 {
        push(Wave::constant(d1 / r, d2 / r, r), &mut z);
    }
    let zero = Vector4::zeros();
    let k2 = ChainedPath::new(l, Wave::sine(1.0, 1.0, 1), &zero).end()[2];
    let need = goal[2] - z[2];
    if need != 0.0 {
        let a = (need / k2).abs().sqrt();
        push(Wave::sine(a, need / (k2 * a), 1), &mut z);
    }
    let k3 = ChainedPath::new(l, Wave::sine(1.0, 1.0, 2), &zero).end()[3];
    let need = goal[3] - z[3];
    if need != 0.0 {
        let a = (need / k3).abs().cbrt();
        push(Wave::sine(a, need / (k3 * a * a), 2), &mut z);
    }
    fits.then_some((out, z))
}

/// The longest chained-form segment [`steer`] builds (model time).
pub(crate) const MAX_SPAN: f64 = 100.0;
/// The largest wave amplitude [`steer`] builds.
pub(crate) const MAX_AMPLITUDE: f64 = 1e3;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chart_inverts() {
        let r = TrailerRobot::new(0.0, 1.7).unwrap();
        let g = TrailerPose::new(0.4, -1.0, 0.7, 0.3);
        let c = ChainedChart::new(&r, &g).unwrap();
        let q = TrailerPose::new(1.2, 0.5, 0.9, -0.6);
        let back = c.from_chained(&c.to_chained(&q).unwrap());
        assert!(back.error_to(&q) < 1e-13, "{back} {q}");
        let zg = c.to_chained(&g).unwrap();
        assert!(zg[0].abs() < 1e-15 && zg[2].abs() < 1e-15 && zg[3].abs() < 1e-15);
    }

    /// A start whose chained coordinates are far away (here `z₂ = 1e7`)
    /// is refused, not built: its first segment would need `10¹⁰` nodes.
    #[test]
    fn far_chained_starts_are_refused() {
        let r = TrailerRobot::new(0.0, 2.0).unwrap();
        let c = ChainedChart::new(&r, &TrailerPose::new(0.0, 0.0, 0.0, 0.0)).unwrap();
        let far = Vector4::new(0.0, 1e7, 0.0, 0.0);
        assert!(steer(&c, &far, &Vector4::zeros()).is_none());
        let amp = Vector4::new(0.0, 0.0, 1e12, 0.0);
        assert!(steer(&c, &amp, &Vector4::zeros()).is_none());
    }

    #[test]
    fn model_steering_reaches_the_goal() {
        let r = TrailerRobot::new(0.0, 2.0).unwrap();
        let g = TrailerPose::new(0.0, 0.0, 0.0, 0.2);
        let c = ChainedChart::new(&r, &g).unwrap();
        let z0 = c
            .to_chained(&TrailerPose::new(-0.5, 0.3, 0.2, -0.1))
            .unwrap();
        let zg = c.to_chained(&g).unwrap();
        let (_, end) = steer(&c, &z0, &zg).unwrap();
        assert!((end - zg).amax() < 1e-9, "{end} {zg}");
    }
}
