//! Shared test helpers: a classical RK4 integrator with a fine fixed step
//! (global error ~ h⁴ T ≈ 1e-14 for h = 2.5e-4, T ≤ 10) and a seeded RNG.

/// The workspace's seeded generator (SplitMix64; same numbers on every platform).
pub(crate) use hitch_core::Rng;

/// RK4 with `n` equal steps over [0, t] of ẏ = f(y).
pub(crate) fn rk4<const N: usize>(
    f: impl Fn(&[f64; N]) -> [f64; N],
    y0: [f64; N],
    t: f64,
    n: usize,
) -> [f64; N] {
    let h = t / n as f64;
    let mut y = y0;
    let add = |y: &[f64; N], k: &[f64; N], s: f64| {
        let mut o = *y;
        for i in 0..N {
            o[i] += s * k[i];
        }
        o
    };
    for _ in 0..n {
        let k1 = f(&y);
        let k2 = f(&add(&y, &k1, 0.5 * h));
        let k3 = f(&add(&y, &k2, 0.5 * h));
        let k4 = f(&add(&y, &k3, h));
        for i in 0..N {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    y
}

/// Steps for RK4 with step ≤ h.
pub(crate) fn steps(t: f64, h: f64) -> usize {
    ((t / h).ceil() as usize).max(1)
}

/// The SE(2) Hamiltonian system: (x, y, θ, h1, h2, h3).
pub(crate) fn se2_rhs(s: &[f64; 6]) -> [f64; 6] {
    let [_, _, th, h1, h2, h3] = *s;
    [h1 * th.cos(), h1 * th.sin(), h2, -h2 * h3, h1 * h3, h1 * h2]
}

/// Integrate the SE(2) Hamiltonian system from (0, 0, 0; h) for time t.
pub(crate) fn se2_ode(h: [f64; 3], t: f64, step: f64) -> [f64; 6] {
    rk4(
        se2_rhs,
        [0.0, 0.0, 0.0, h[0], h[1], h[2]],
        t,
        steps(t, step),
    )
}

/// Wrap to (−π, π].
pub(crate) use hitch_core::angle::wrap_pi as wrap;

/// Levenberg–Marquardt on a 3×3 system with forward-difference Jacobian.
/// Returns (z, max |r|).
// Stays off `hitch_core::lm::damped`: it is the tests' independent oracle,
// and its μ shrinks as `μ / 3` (not a multiplication `Schedule::down` can
// reproduce bit for bit) and grows ×5 after the trial, solvable or not.
pub(crate) fn lm3(f: &dyn Fn([f64; 3]) -> [f64; 3], z0: [f64; 3], iters: usize) -> ([f64; 3], f64) {
    let n2 = |r: [f64; 3]| r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    let mut z = z0;
    let mut r = f(z);
    let mut mu = 1e-3;
    for _ in 0..iters {
        if n2(r).sqrt() < 1e-13 {
            break;
        }
        let mut j = [[0.0; 3]; 3];
        for c in 0..3 {
            let h = 1e-7 * z[c].abs().max(1.0);
            let mut zp = z;
            zp[c] += h;
            let rp = f(zp);
            for row in 0..3 {
                j[row][c] = (rp[row] - r[row]) / h;
            }
        }
        // (JᵀJ + μ diag) δ = −Jᵀr
        let mut a = [[0.0; 3]; 3];
        let mut g = [0.0; 3];
        for i in 0..3 {
            for k in 0..3 {
                a[i][k] = (0..3).map(|l| j[l][i] * j[l][k]).sum();
            }
            g[i] = -(0..3).map(|l| j[l][i] * r[l]).sum::<f64>();
        }
        let mut improved = false;
        for _ in 0..12 {
            let mut m = a;
            for i in 0..3 {
                m[i][i] += mu * a[i][i].max(1e-12);
            }
            if let Some(d) = solve3(&m, g) {
                let zn = [z[0] + d[0], z[1] + d[1], z[2] + d[2]];
                let rn = f(zn);
                if n2(rn) < n2(r) {
                    z = zn;
                    r = rn;
                    mu = (mu / 3.0).max(1e-12);
                    improved = true;
                    break;
                }
            }
            mu *= 5.0;
        }
        if !improved {
            break;
        }
    }
    (z, r.iter().fold(0.0f64, |m, v| m.max(v.abs())))
}

/// Cramer's rule for 3×3.
pub(crate) fn solve3(j: &[[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(j);
    if d.abs().partial_cmp(&1e-300) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let mut out = [0.0; 3];
    for c in 0..3 {
        let mut m = *j;
        for row in 0..3 {
            m[row][c] = r[row];
        }
        out[c] = det(&m) / d;
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}
