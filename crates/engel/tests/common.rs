//! Shared helpers: a seeded RNG, an independent RK4 integrator of the full
//! Hamiltonian system, and covector builders per class.

#![allow(dead_code)]

use hitch_elliptic::Parameter;
use hitch_engel::Covector;
use std::f64::consts::PI;

/// The workspace's seeded SplitMix64 (`unit()` in [0, 1), `uniform(a, b)`,
/// `sign()`).
pub use hitch_core::Rng;

/// The full canonical Hamiltonian system of H = (h₁² + h₂²)/2 in (q, p) ∈ ℝ⁸.
fn rhs(s: &[f64; 8]) -> [f64; 8] {
    let [x, y, _z, _v, px, py, pz, pv] = *s;
    let h1 = px - 0.5 * y * pz;
    let h2 = py + 0.5 * x * pz + 0.5 * (x * x + y * y) * pv;
    [
        h1,
        h2,
        -0.5 * y * h1 + 0.5 * x * h2,
        0.5 * (x * x + y * y) * h2,
        -h2 * (0.5 * pz + x * pv),
        -(-0.5 * pz * h1 + h2 * y * pv),
        0.0,
        0.0,
    ]
}

/// Classical RK4 with Kahan-compensated updates, `n` steps; returns (x, y, z, v) at t.
pub fn ode_end_point(l: Covector, t: f64) -> [f64; 4] {
    let rate = (l.c * l.c + 4.0 * l.alpha.abs()).sqrt() + 1.0;
    let n = (3000.0 * t * rate).ceil().max(400.0) as usize;
    let h = t / n as f64;
    let mut s = [
        0.0,
        0.0,
        0.0,
        0.0,
        -l.theta.sin(),
        l.theta.cos(),
        l.c,
        l.alpha,
    ];
    let mut comp = [0.0; 8];
    for _ in 0..n {
        let k1 = rhs(&s);
        let mut a = s;
        for i in 0..8 {
            a[i] = s[i] + 0.5 * h * k1[i];
        }
        let k2 = rhs(&a);
        for i in 0..8 {
            a[i] = s[i] + 0.5 * h * k2[i];
        }
        let k3 = rhs(&a);
        for i in 0..8 {
            a[i] = s[i] + h * k3[i];
        }
        let k4 = rhs(&a);
        for i in 0..8 {
            let inc = h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) - comp[i];
            let ns = s[i] + inc;
            comp[i] = (ns - s[i]) - inc;
            s[i] = ns;
        }
    }
    [s[0], s[1], s[2], s[3]]
}

/// Integrate the unit-speed controls u(t) (given as a function) through
/// q' = u₁X₁ + u₂X₂ by RK4 (independent of the crate's formulas).
pub fn integrate_controls(u: &dyn Fn(f64) -> (f64, f64), t1: f64, n: usize) -> [f64; 4] {
    let f = |q: [f64; 4], t: f64| -> [f64; 4] {
        let (u1, u2) = u(t);
        let [x, y, _, _] = q;
        [u1, u2, 0.5 * (x * u2 - y * u1), 0.5 * (x * x + y * y) * u2]
    };
    let h = t1 / n as f64;
    let mut q = [0.0; 4];
    let mut comp = [0.0; 4];
    for i in 0..n {
        let t = i as f64 * h;
        let k1 = f(q, t);
        let mut a = q;
        for j in 0..4 {
            a[j] = q[j] + 0.5 * h * k1[j];
        }
        let k2 = f(a, t + 0.5 * h);
        for j in 0..4 {
            a[j] = q[j] + 0.5 * h * k2[j];
        }
        let k3 = f(a, t + 0.5 * h);
        for j in 0..4 {
            a[j] = q[j] + h * k3[j];
        }
        let k4 = f(a, t + h);
        for j in 0..4 {
            let inc = h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]) - comp[j];
            let ns = q[j] + inc;
            comp[j] = (ns - q[j]) - inc;
            q[j] = ns;
        }
    }
    q
}

/// Scaled distance max_i |a_i − b_i| / s^{w_i}, weights (1, 1, 2, 3).
pub fn scaled_dist(a: [f64; 4], b: [f64; 4], s: f64) -> f64 {
    let w = [s, s, s * s, s * s * s];
    (0..4)
        .map(|i| (a[i] - b[i]).abs() / w[i])
        .fold(0.0, f64::max)
}

/// A C1 covector with modulus k (α = ±σ², phase from θ with |sin(θ/2)| < k).
pub fn c1(rng: &mut Rng, k: f64, sigma: f64) -> Covector {
    let half = (k * rng.uniform(-0.999, 0.999)).asin();
    let sh = half.sin();
    let c = rng.sign() * 2.0 * sigma * ((k - sh) * (k + sh)).max(0.0).sqrt();
    let a = rng.sign();
    let th = 2.0 * half + if a < 0.0 { std::f64::consts::PI } else { 0.0 };
    Covector::new(th, c, a * sigma * sigma)
}

/// A C2 covector with modulus k.
pub fn c2(rng: &mut Rng, k: f64, sigma: f64) -> Covector {
    let half = rng.uniform(-1.5, 1.5);
    let sh = half.sin();
    let c = rng.sign() * 2.0 * sigma * (1.0 / (k * k) - sh * sh).sqrt();
    let a = rng.sign();
    let th = 2.0 * half + if a < 0.0 { std::f64::consts::PI } else { 0.0 };
    Covector::new(th, c, a * sigma * sigma)
}

/// [`integrate_controls`] at n and 2n steps combined by Richardson
/// extrapolation (16 q₂ₙ − qₙ)/15: order 5, so far fewer steps reach the
/// 1e-9 control check. Independent of the crate's formulas (only u(t) is
/// taken from it).
pub fn integrate_controls_richardson(u: &dyn Fn(f64) -> (f64, f64), t1: f64, n: usize) -> [f64; 4] {
    let a = integrate_controls(u, t1, n);
    let b = integrate_controls(u, t1, 2 * n);
    [
        (16.0 * b[0] - a[0]) / 15.0,
        (16.0 * b[1] - a[1]) / 15.0,
        (16.0 * b[2] - a[2]) / 15.0,
        (16.0 * b[3] - a[3]) / 15.0,
    ]
}

/// A target next to a figure-eight point q₈ = δ_ρ(0, 0, 0, ±1) (`docs/math/engel.md#figure-eight-points`),
/// returned with q₈: the perturbation (a, b, c, d) has the components of
/// `mask` (bits x = 1, y = 2, z = 4, v = 8) nonzero, each ±U(0.2, 1) or,
/// with probability ½, exactly ±1; it is applied at the scale ε either
/// Euclidean, q = δ_ρ((0, 0, 0, ±1) + ε(a, b, c, d)) (`weighted` false),
/// or by the group law at the homogeneous scale, q = δ_ρ((0, 0, 0, ±1) ·
/// δ_ε(a, b, c, d)) (`weighted` true: d(q, q₈) = ρ ε N(a, b, c, d)).
/// ρ = 10^U(−1, 1).
pub fn near_eight_target(
    rng: &mut Rng,
    eps: f64,
    mask: u8,
    weighted: bool,
) -> ([f64; 4], [f64; 4]) {
    let s = rng.sign();
    let rho = 10f64.powf(rng.uniform(-1.0, 1.0));
    let mut p = [0.0; 4];
    for (i, pi) in p.iter_mut().enumerate() {
        if mask & (1 << i) != 0 {
            let m = if rng.unit() < 0.5 {
                1.0
            } else {
                rng.uniform(0.2, 1.0)
            };
            *pi = rng.sign() * m;
        }
    }
    let base = [0.0, 0.0, 0.0, s];
    let q = if weighted {
        hitch_engel::group::product(base, hitch_engel::group::dilate(p, eps))
    } else {
        [eps * p[0], eps * p[1], eps * p[2], s + eps * p[3]]
    };
    (
        hitch_engel::group::dilate(q, rho),
        hitch_engel::group::dilate(base, rho),
    )
}

/// The length of the figure-eights to (0, 0, 0, v): 4K(k₀)·(3|v|/(8E(k₀)))^{1/3}
/// (`docs/math/engel.md#figure-eight-points`, K(k₀) = 2.321049732530421, E(k₀) = 1.160524866265211).
pub fn eight_length(v: f64) -> f64 {
    4.0 * 2.321_049_732_530_421 * (3.0 * v.abs() / (8.0 * 1.160_524_866_265_211)).cbrt()
}

/// A covector from the elliptic coordinates (`docs/math/engel.md#elliptic-coordinates`) (σ, class, k, τ, p) and
/// the time t; `neg` applies ψ (α < 0).
pub fn from_elliptic(
    class1: bool,
    k: f64,
    tau: f64,
    p: f64,
    sigma: f64,
    s: f64,
    neg: bool,
) -> (Covector, f64) {
    let mc = (1.0 - k) * (1.0 + k);
    let par = Parameter::from_mc(mc).unwrap();
    let (l, t) = if class1 {
        let u0 = tau - p;
        let (sn, cn, dn) = par.sn_cn_dn(u0);
        (
            Covector::new(
                2.0 * (k * sn).atan2(dn),
                2.0 * k * sigma * cn,
                sigma * sigma,
            ),
            2.0 * p / sigma,
        )
    } else {
        let w0 = tau - p;
        let (sn, cn, dn) = par.sn_cn_dn(w0);
        (
            Covector::new(
                2.0 * (s * sn).atan2(cn),
                2.0 * s * sigma * dn / k,
                sigma * sigma,
            ),
            2.0 * k * p / sigma,
        )
    };
    if neg {
        (Covector::new(l.theta + PI, l.c, -l.alpha), t)
    } else {
        (l, t)
    }
}

/// A round-trip case of `region` (0 generic, 1 k → 1, 2 k → 0, 3 next to
/// the cut time, 4 the ε-fixed geodesics x z = 0): covector, time, and a
/// label of its elliptic coordinates.
pub fn round_trip_case(rng: &mut Rng, region: usize) -> (Covector, f64, String) {
    let sigma = 10f64.powf(rng.uniform(-3.0, 3.0));
    let neg = rng.unit() < 0.5;
    let s = rng.sign();
    let class1 = rng.unit() < 0.6;
    let mut frac = rng.uniform(0.02, 0.98);
    let k = match region {
        0 => rng.uniform(0.02, 0.98),
        1 => 1.0 - 10f64.powf(-rng.uniform(2.0, 9.0)),
        2 => 10f64.powf(-rng.uniform(2.0, 6.0)),
        3 => {
            frac = 1.0 - 10f64.powf(-rng.uniform(2.0, 5.0));
            rng.uniform(0.02, 0.995)
        }
        _ => rng.uniform(0.05, 0.98),
    };
    let mc = (1.0 - k) * (1.0 + k);
    let kk = hitch_elliptic::ellip_k_mc(mc);
    let (tau, p) = if class1 {
        let tau = if region == 4 {
            kk * (rng.next_u64() % 4) as f64
        } else {
            rng.uniform(0.0, 4.0 * kk)
        };
        (tau, frac * hitch_engel::p1_of_mc(mc))
    } else {
        let tau = if region == 4 {
            kk * (rng.next_u64() % 2) as f64
        } else {
            rng.uniform(0.0, 2.0 * kk)
        };
        (tau, frac * kk)
    };
    let (l, t) = from_elliptic(class1, k, tau, p, sigma, s, neg);
    (
        l,
        t,
        format!(
            "C{} k={k:.3e} 1-k={:.2e} tau/K={:.4} frac={frac:.6} neg={neg}",
            if class1 { 1 } else { 2 },
            1.0 - k,
            tau / kk
        ),
    )
}
