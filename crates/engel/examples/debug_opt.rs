//! Debug an optimality failure (copy of the brute force).
#![allow(dead_code)]
use hitch_engel::*;


/// SplitMix64, seeded explicitly.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    pub fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 }
    }
}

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
    let mut s = [0.0, 0.0, 0.0, 0.0, -l.theta.sin(), l.theta.cos(), l.c, l.alpha];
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
    (0..4).map(|i| (a[i] - b[i]).abs() / w[i]).fold(0.0, f64::max)
}

/// A C1 covector with modulus k (α = ±σ², phase from θ with |sin(θ/2)| < k).
pub fn c1(rng: &mut Rng, k: f64, sigma: f64) -> Covector {
    let half = (k * rng.range(-0.999, 0.999)).asin();
    let sh = half.sin();
    let c = rng.sign() * 2.0 * sigma * ((k - sh) * (k + sh)).max(0.0).sqrt();
    let a = rng.sign();
    let th = 2.0 * half + if a < 0.0 { std::f64::consts::PI } else { 0.0 };
    Covector::new(th, c, a * sigma * sigma)
}

/// A C2 covector with modulus k.
pub fn c2(rng: &mut Rng, k: f64, sigma: f64) -> Covector {
    let half = rng.range(-1.5, 1.5);
    let sh = half.sin();
    let c = rng.sign() * 2.0 * sigma * (1.0 / (k * k) - sh * sh).sqrt();
    let a = rng.sign();
    let th = 2.0 * half + if a < 0.0 { std::f64::consts::PI } else { 0.0 };
    Covector::new(th, c, a * sigma * sigma)
}
/// r(w) for w = (θ, ĉ, α̂, T): Exp(θ, ĉ/T, α̂/T², T) − q, scaled by N(q).
fn resid(w: [f64; 4], q: [f64; 4], n: f64) -> Option<[f64; 4]> {
    if !(w[3] > 0.0) {
        return None;
    }
    let e = exp_map(Covector::new(w[0], w[1] / w[3], w[2] / (w[3] * w[3])), w[3]).ok()?;
    let s = [n, n, n * n, n * n * n];
    Some([(e[0] - q[0]) / s[0], (e[1] - q[1]) / s[1], (e[2] - q[2]) / s[2], (e[3] - q[3]) / s[3]])
}

fn solve4(a: [[f64; 4]; 4], b: [f64; 4]) -> Option<[f64; 4]> {
    let mut m = [[0.0; 5]; 4];
    for i in 0..4 {
        m[i][..4].copy_from_slice(&a[i]);
        m[i][4] = b[i];
    }
    for c in 0..4 {
        let p = (c..4).max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))?;
        m.swap(c, p);
        if m[c][c].abs() < 1e-300 {
            return None;
        }
        for r in 0..4 {
            if r != c {
                let f = m[r][c] / m[c][c];
                for k in c..5 {
                    m[r][k] -= f * m[c][k];
                }
            }
        }
    }
    Some([m[0][4] / m[0][0], m[1][4] / m[1][1], m[2][4] / m[2][2], m[3][4] / m[3][3]])
}

/// Plain LM with forward differences; returns (T, residual) at the end.
fn brute_lm(mut w: [f64; 4], q: [f64; 4], n: f64) -> Option<(f64, f64, [f64;4])> {
    let norm = |r: &[f64; 4]| r.iter().map(|x| x * x).sum::<f64>();
    let mut r = resid(w, q, n)?;
    let mut mu = 1e-3;
    for _ in 0..200 {
        if norm(&r).sqrt() < 1e-13 {
            break;
        }
        let mut j = [[0.0; 4]; 4];
        for k in 0..4 {
            let h = 1e-7 * (1.0 + w[k].abs());
            let mut wp = w;
            wp[k] += h;
            let rp = resid(wp, q, n)?;
            for i in 0..4 {
                j[i][k] = (rp[i] - r[i]) / h;
            }
        }
        let mut jtj = [[0.0; 4]; 4];
        let mut g = [0.0; 4];
        for a in 0..4 {
            for b in 0..4 {
                jtj[a][b] = (0..4).map(|i| j[i][a] * j[i][b]).sum();
            }
            g[a] = -(0..4).map(|i| j[i][a] * r[i]).sum::<f64>();
        }
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj;
            for d in 0..4 {
                a[d][d] *= 1.0 + mu;
            }
            if let Some(dw) = solve4(a, g) {
                let nw = [w[0] + dw[0], w[1] + dw[1], w[2] + dw[2], w[3] + dw[3]];
                if let Some(nr) = resid(nw, q, n) {
                    if norm(&nr) < norm(&r) {
                        w = nw;
                        r = nr;
                        mu = (mu * 0.3).max(1e-12);
                        improved = true;
                        break;
                    }
                }
            }
            mu *= 10.0;
        }
        if !improved {
            break;
        }
    }
    Some((w[3] * n, norm(&r).sqrt(), w))
}


fn main() {
    let mut rng = Rng(4242);
    for _ in 0..24 {
        let q = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)];
        let n = (q[0].powi(4) + q[1].powi(4) + q[2].powi(2) + q[3].abs().powf(4.0 / 3.0)).powf(0.25);
        let best = solve(q).unwrap().length();
        for _ in 0..120 {
            let w = [rng.range(-3.14159, 3.14159), rng.range(-12.0, 12.0), rng.range(-60.0, 60.0), rng.range(0.3, 3.0)];
            if let Some((len, res, w)) = brute_lm(w, q, n) {
                if res < 1e-9 && len < best * (1.0 - 1e-9) {
                    let l = Covector::new(w[0], w[1] / w[3], w[2] / (w[3] * w[3]));
                    let e = exp_map(l, w[3]).unwrap();
                    let o = ode_end_point(l, w[3]);
                    println!("q {q:?} best {best} brute {len} res {res:e}: {l:?} t={} class {:?} tcut {} ; exp {e:?} ode {o:?}", w[3], classify(l), cut_time(l));
                }
            }
        }
    }
}
