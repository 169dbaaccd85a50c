//! Steering the Engel system `ẋ = u₁, ẏ = u₂, ż = (x u₂ − y u₁)/2,
//! v̇ = (x² + y²) u₂/2` from a point `p` to the origin, exactly, with
//! piecewise-constant controls (Lafferriere–Sussmann) or with sinusoids
//! (Murray–Sastry). `docs/math/steering.md` derives every formula.

use nalgebra::Vector4;

use super::law::Wave;

/// The exact end point of the Engel system from `p` under the constant
/// control `(u₁, u₂)` for a time `t`.
pub(crate) fn constant_flow(p: &Vector4<f64>, u1: f64, u2: f64, t: f64) -> Vector4<f64> {
    let (x, y) = (p[0], p[1]);
    let dz = 0.5 * (x * u2 - y * u1) * t;
    let dv = 0.5
        * u2
        * ((x * x + y * y) * t + (x * u1 + y * u2) * t * t + (u1 * u1 + u2 * u2) * t * t * t / 3.0);
    Vector4::new(x + u1 * t, y + u2 * t, p[2] + dz, p[3] + dv)
}

/// One flow of the P. Hall basis element `X₁` (`field = 0`) or `X₂`
/// (`field = 1`) by the signed amplitude `s`: unit speed for `|s|`.
fn flow(field: usize, s: f64) -> Option<Wave> {
    if s == 0.0 {
        return None;
    }
    let (u1, u2) = if field == 0 {
        (s.signum(), 0.0)
    } else {
        (0.0, s.signum())
    };
    Some(Wave::constant(u1, u2, s.abs()))
}

/// Piecewise-constant controls that drive the Engel system from `p` to 0
/// exactly (Lafferriere–Sussmann on the Engel group): the flows of
/// `X₁, X₂` by `−x, −y`; the commutator `(a, b)`: `X₁ a, X₂ b, X₁ −a, X₂ −b`
/// (`Δz = ab`, `Δv = a²b/2`) for the `[X₁, X₂]` coordinate; the pair
/// `(a′, b′), (−a′, b′)` (`Δz = 0`, `Δv = a′²b′`) for the
/// `[X₁, [X₁, X₂]]` coordinate. Consecutive flows of one field are merged.
pub(crate) fn piecewise(p: &Vector4<f64>) -> Vec<Wave> {
    let mut amps: Vec<(usize, f64)> = vec![(0, -p[0]), (1, -p[1])];
    // After the first two flows: (0, 0, z1, v1).
    let q = constant_flow(&constant_flow(p, -p[0], 0.0, 1.0), 0.0, -p[1], 1.0);
    let h3 = -q[2];
    let a = h3.abs().sqrt();
    let b = if a > 0.0 { h3 / a } else { 0.0 };
    amps.extend([(0, a), (1, b), (0, -a), (1, -b)]);
    let h4 = -q[3] - a * a * b / 2.0;
    let a4 = h4.abs().cbrt();
    let b4 = if a4 > 0.0 { h4 / (a4 * a4) } else { 0.0 };
    amps.extend([(0, a4), (1, b4), (0, -a4), (1, -b4)]);
    amps.extend([(0, -a4), (1, b4), (0, a4), (1, -b4)]);
    // Merge consecutive flows of the same field (their amplitudes add).
    let mut merged: Vec<(usize, f64)> = vec![];
    for (f, s) in amps {
        if s == 0.0 {
            continue;
        }
        match merged.last_mut() {
            Some((g, t)) if *g == f => *t += s,
            _ => merged.push((f, s)),
        }
    }
    merged.into_iter().filter_map(|(f, s)| flow(f, s)).collect()
}

/// The Engel end point of a wave from `p`, integrated by classical RK4 on
/// `n` equal steps (the fields are polynomial; `n = 512` gives ~1e-13 on a
/// period of the sinusoids used here).
pub(crate) fn wave_flow(p: &Vector4<f64>, w: &Wave, n: usize) -> Vector4<f64> {
    let f = |tau: f64, q: &Vector4<f64>| {
        let (u1, u2) = w.at(tau);
        Vector4::new(
            u1,
            u2,
            0.5 * (q[0] * u2 - q[1] * u1),
            0.5 * (q[0] * q[0] + q[1] * q[1]) * u2,
        )
    };
    rk4(f, p, w.duration, n)
}

/// Classical RK4 of `q̇ = f(τ, q)` on `[0, t]` with `n` steps.
pub(crate) fn rk4<F: Fn(f64, &Vector4<f64>) -> Vector4<f64>>(
    f: F,
    p: &Vector4<f64>,
    t: f64,
    n: usize,
) -> Vector4<f64> {
    let h = t / n as f64;
    let mut q = *p;
    for i in 0..n {
        let s = i as f64 * h;
        let k1 = f(s, &q);
        let k2 = f(s + h / 2.0, &(q + k1 * (h / 2.0)));
        let k3 = f(s + h / 2.0, &(q + k2 * (h / 2.0)));
        let k4 = f(s + h, &(q + k3 * h));
        q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    q
}

/// RK4 steps per unit period of the sinusoid waves.
pub(crate) const WAVE_STEPS: usize = 2048;

/// Sinusoidal controls (Murray–Sastry on the Engel system) from `p` to 0:
/// a straight segment to `x = y = 0` (unit speed), then
/// `u = (a sin 2πτ, b cos 2πτ)` on `τ ∈ [0, 1]` (moves `z` only, and `v` as
/// a side effect), then `u = (a′ sin 2πτ, b′ cos 4πτ)` (moves `v` only).
/// The responses `Δz = κ₂ab`, `Δv = κ₃a′²b′` are measured once by
/// integration, so the result is exact up to the RK4 error (~1e-13).
pub(crate) fn sinusoidal(p: &Vector4<f64>) -> Vec<Wave> {
    let mut out = vec![];
    let mut q = *p;
    let r = p[0].hypot(p[1]);
    if r > 0.0 {
        let w = Wave::constant(-p[0] / r, -p[1] / r, r);
        q = constant_flow(&q, -p[0] / r, -p[1] / r, r);
        q[0] = 0.0;
        q[1] = 0.0;
        out.push(w);
    }
    let zero = Vector4::zeros();
    let k2 = wave_flow(&zero, &Wave::sine(1.0, 1.0, 1), WAVE_STEPS)[2];
    let need_z = -q[2];
    if need_z != 0.0 {
        let a = (need_z / k2).abs().sqrt();
        let b = need_z / (k2 * a);
        let w = Wave::sine(a, b, 1);
        q = wave_flow(&q, &w, WAVE_STEPS);
        out.push(w);
    }
    let k3 = wave_flow(&zero, &Wave::sine(1.0, 1.0, 2), WAVE_STEPS)[3];
    let need_v = -q[3];
    if need_v != 0.0 {
        let a = (need_v / k3).abs().cbrt();
        let b = need_v / (k3 * a * a);
        out.push(Wave::sine(a, b, 2));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(p: &Vector4<f64>, ws: &[Wave]) -> Vector4<f64> {
        ws.iter().fold(*p, |q, w| {
            if w.is_constant() {
                constant_flow(&q, w.c1, w.c2, w.duration)
            } else {
                wave_flow(&q, w, 4 * WAVE_STEPS)
            }
        })
    }

    #[test]
    fn constant_flow_matches_rk4() {
        let p = Vector4::new(0.3, -0.7, 0.2, 1.1);
        let w = Wave::constant(0.4, -1.3, 0.9);
        let a = constant_flow(&p, 0.4, -1.3, 0.9);
        let b = wave_flow(&p, &w, 64);
        assert!((a - b).amax() < 1e-14, "{a} {b}");
    }

    #[test]
    fn both_steer_to_the_origin() {
        let mut g = hitch_core::Rng(7);
        for _ in 0..50 {
            let p = Vector4::new(
                g.uniform(-1.0, 1.0),
                g.uniform(-1.0, 1.0),
                g.uniform(-1.0, 1.0),
                g.uniform(-1.0, 1.0),
            );
            let e1 = run(&p, &piecewise(&p)).amax();
            let e2 = run(&p, &sinusoidal(&p)).amax();
            assert!(e1 < 1e-12, "piecewise {p} -> {e1}");
            assert!(e2 < 1e-11, "sinusoidal {p} -> {e2}");
        }
    }
}
