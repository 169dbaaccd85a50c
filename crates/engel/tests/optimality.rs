//! Optimality beyond round trips: for random end points (not made by Exp), a
//! brute-force multi-start search written here — plain Levenberg–Marquardt
//! with finite-difference Jacobians from many random covectors, no table, no
//! symmetry reduction, no cut-time filter — never finds a geodesic shorter
//! than the solver's.

use crate::common::*;
use hitch_engel::{Covector, exp_map, solve};
use rayon::prelude::*;

/// r(w) for w = (θ, ĉ, α̂, T): Exp(θ, ĉ/T, α̂/T², T) − q, scaled by N(q).
pub(crate) fn resid(w: [f64; 4], q: [f64; 4], n: f64) -> Option<[f64; 4]> {
    if w[3].is_nan() || w[3] <= 0.0 {
        return None;
    }
    let e = exp_map(Covector::new(w[0], w[1] / w[3], w[2] / (w[3] * w[3])), w[3]).ok()?;
    let s = [n, n, n * n, n * n * n];
    Some([
        (e[0] - q[0]) / s[0],
        (e[1] - q[1]) / s[1],
        (e[2] - q[2]) / s[2],
        (e[3] - q[3]) / s[3],
    ])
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
                let pivot = m[c];
                for (x, p) in m[r].iter_mut().zip(pivot.iter()).skip(c) {
                    *x -= f * p;
                }
            }
        }
    }
    Some([
        m[0][4] / m[0][0],
        m[1][4] / m[1][1],
        m[2][4] / m[2][2],
        m[3][4] / m[3][3],
    ])
}

/// Plain LM with forward differences; returns (T, residual) at the end.
pub(crate) fn brute_lm(mut w: [f64; 4], q: [f64; 4], n: f64) -> Option<(f64, f64)> {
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
            for (d, row) in a.iter_mut().enumerate() {
                row[d] *= 1.0 + mu;
            }
            if let Some(dw) = solve4(a, g) {
                let nw = [w[0] + dw[0], w[1] + dw[1], w[2] + dw[2], w[3] + dw[3]];
                if let Some(nr) = resid(nw, q, n)
                    && norm(&nr) < norm(&r)
                {
                    w = nw;
                    r = nr;
                    mu = (mu * 0.3).max(1e-12);
                    improved = true;
                    break;
                }
            }
            mu *= 10.0;
        }
        if !improved {
            break;
        }
    }
    // w[3] is the time itself (resid evaluates Exp at t = w[3]).
    Some((w[3], norm(&r).sqrt()))
}

#[test]
fn brute_force_never_finds_shorter() {
    let mut rng = Rng(4242);
    let (mut targets, mut with_hits, mut hits, mut agree) = (0, 0, 0, 0);
    for _ in 0..20 {
        let q = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let n =
            (q[0].powi(4) + q[1].powi(4) + q[2].powi(2) + q[3].abs().powf(4.0 / 3.0)).powf(0.25);
        let best = solve(q).unwrap().length();
        targets += 1;
        let starts: Vec<[f64; 4]> = (0..60)
            .map(|_| {
                [
                    rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
                    rng.uniform(-12.0, 12.0),
                    rng.uniform(-60.0, 60.0),
                    rng.uniform(0.3, 3.0) * n,
                ]
            })
            .collect();
        let ends: Vec<Option<(f64, f64)>> = starts.par_iter().map(|w| brute_lm(*w, q, n)).collect();
        let mut found = 0;
        for (len, res) in ends.into_iter().flatten() {
            if res < 1e-9 {
                found += 1;
                assert!(
                    len >= best * (1.0 - 1e-9),
                    "{q:?}: brute force found length {len} < solver {best}"
                );
                if (len - best).abs() < 1e-7 * best {
                    agree += 1;
                }
            }
        }
        hits += found;
        if found > 0 {
            with_hits += 1;
        }
    }
    println!(
        "brute force: {targets} targets, {with_hits} with converged starts, {hits} geodesics found, {agree} equal to the solver's, none shorter"
    );
    assert!(
        with_hits * 10 >= targets * 8,
        "the search is too weak to mean anything: {with_hits}/{targets}"
    );
}

/// Next to the figure-eight points (0, 0, 0, v), where a whole circle of
/// minimizers degenerates (conjugate and cut times meet at k₀): random
/// targets at distance 1e-3…3e-2 from the v-axis, not made by Exp. No
/// brute-force start may end shorter than the solver's geodesic, and
/// enough must converge to mean something. (Targets next to the abnormal
/// lines are not in this test: there the solver still fails on a part of
/// them — crate docs, "Known limitation".)
#[test]
fn brute_force_near_figure_eight() {
    let mut rng = Rng(777);
    let pi = std::f64::consts::PI;
    let mut report = Vec::new();
    for case in 0..5 {
        let v = rng.uniform(0.2, 2.0) * rng.sign();
        let e = 10f64.powf(rng.uniform(-3.0, -1.5));
        let q = [
            e * rng.uniform(-1.0, 1.0),
            e * rng.uniform(-1.0, 1.0),
            e * rng.uniform(-1.0, 1.0),
            v,
        ];
        let n =
            (q[0].powi(4) + q[1].powi(4) + q[2].powi(2) + q[3].abs().powf(4.0 / 3.0)).powf(0.25);
        let best = solve(q).unwrap().length();
        // Starts on and around the figure-eight family
        // (`docs/math/engel.md#figure-eight-points`)
        // (k ≈ k₀ = 0.9089…, T ≈ 4K(k₀)/σ with σ³ = 8E(k₀)/(3|v|), any
        // phase), plus fully random ones.
        let k0 = 0.908_908_557_548_541_f64;
        let sig = (8.0 * 1.160_524_866_265_211 / (3.0 * v.abs())).cbrt();
        let starts: Vec<[f64; 4]> = (0..60)
            .map(|i| {
                if i % 3 == 2 {
                    return [
                        rng.uniform(-pi, pi),
                        rng.uniform(-12.0, 12.0),
                        rng.uniform(-60.0, 60.0),
                        rng.uniform(0.5, 3.0) * n,
                    ];
                }
                let k = k0 * rng.uniform(0.97, 1.02);
                let par = hitch_elliptic::Parameter::from_mc((1.0 - k) * (1.0 + k)).unwrap();
                let kk = par.complete_k();
                let t = 4.0 * kk / sig * rng.uniform(0.98, 1.01);
                let (sn, cn, dn) = par.sn_cn_dn(rng.uniform(0.0, 4.0 * kk));
                let (th, c) = (2.0 * (k * sn).atan2(dn), 2.0 * k * sig * cn);
                // α < 0 is ψ of α > 0 (θ + π).
                if v > 0.0 {
                    [th, c * t, sig * sig * t * t, t]
                } else {
                    [th + pi, c * t, -sig * sig * t * t, t]
                }
            })
            .collect();
        let ends: Vec<Option<(f64, f64)>> = starts.par_iter().map(|w| brute_lm(*w, q, n)).collect();
        let mut found = 0;
        let mut shortest = f64::INFINITY;
        for (len, res) in ends.into_iter().flatten() {
            if res < 1e-9 {
                found += 1;
                shortest = shortest.min(len);
                assert!(
                    len >= best * (1.0 - 1e-9),
                    "{q:?}: brute force found length {len} < solver {best}"
                );
            }
        }
        report.push((case, found, shortest / best));
    }
    println!("near the figure-eight points (case, converged starts, shortest/solver): {report:?}");
    let with_hits = report.iter().filter(|r| r.1 > 0).count();
    assert!(
        with_hits * 2 >= report.len(),
        "the search is too weak to mean anything: {report:?}"
    );
}
