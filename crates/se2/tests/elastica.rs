//! Euler elasticae: closed forms vs ODE, Maxwell bound, BVP vs brute force.

use crate::common::{Rng, lm3, rk4, steps, wrap};
use hitch_se2::elastica::{Class, Elastica, solve};
use hitch_se2::{Pose, max_distance};
use std::f64::consts::PI;

/// (x, y, θ, c, J) for θ̈ = −r sin(θ + γ₀) (θ = γ − γ₀), from θ(0) = 0, c(0) = c0.
fn ode(g0: f64, c0: f64, r: f64, s: f64, h: f64) -> [f64; 5] {
    let f = |y: &[f64; 5]| {
        [
            y[2].cos(),
            y[2].sin(),
            y[3],
            -r * (y[2] + g0).sin(),
            y[3] * y[3],
        ]
    };
    let out = rk4(
        |y: &[f64; 5]| f(y),
        [0.0, 0.0, 0.0, c0, 0.0],
        s,
        steps(s, h),
    );
    // reorder to (x, y, θ, c, J)
    [out[0], out[1], out[2], out[3], out[4]]
}

fn deviation(g0: f64, c0: f64, r: f64, lens: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for &s in lens {
        let e = Elastica::from_pendulum(g0, c0, r, s).unwrap();
        let p = e.point_at(s);
        let o = ode(g0, c0, r, s, 2.5e-4);
        let scale = 1.0f64.max(p.theta.abs()).max(e.energy());
        for (a, b) in [
            (p.x, o[0]),
            (p.y, o[1]),
            (p.theta, o[2]),
            (e.curvature_at(s), o[3]),
            (e.energy(), o[4]),
        ] {
            worst = worst.max((a - b).abs() / scale);
        }
    }
    worst
}

#[test]
fn closed_forms_match_ode_in_every_class() {
    let mut rng = Rng(3);
    for class in [
        Class::Inflectional,
        Class::NonInflectional,
        Class::Critical,
        Class::Circle,
    ] {
        let mut worst = 0.0f64;
        for _ in 0..12 {
            let r = if class == Class::Circle {
                0.0
            } else {
                rng.uniform(0.05, 6.0)
            };
            // γ₀ beyond (−π, π] too: the charts must wrap it.
            let g0 = rng.uniform(-3.0 * PI, 3.0 * PI);
            let ch = (0.5 * g0).cos().abs();
            let s = rng.sign();
            let c0 = match class {
                Class::Inflectional => s * 2.0 * r.sqrt() * ch * rng.uniform(0.0, 0.999),
                Class::NonInflectional => s * 2.0 * r.sqrt() * (ch + rng.uniform(0.01, 2.0)),
                Class::Critical => s * 2.0 * r.sqrt() * ch,
                _ => rng.uniform(-6.0, 6.0),
            };
            let e = Elastica::from_pendulum(g0, c0, r, 1.0).unwrap();
            if class != Class::Critical {
                assert_eq!(e.class(), class, "{g0} {c0} {r}");
            }
            // The separatrix is exponentially unstable: the reference ODE
            // itself loses digits (docs/math/se2-elastica.md#3-numerical-pitfalls), so shorter lengths there.
            let lens: &[f64] = if class == Class::Critical {
                &[0.4, 1.3, 2.0]
            } else {
                &[0.4, 1.3, 3.0]
            };
            worst = worst.max(deviation(g0, c0, r, lens));
        }
        eprintln!("elastica {class:?}: max relative deviation from the ODE {worst:.2e}");
        assert!(worst < 1e-12, "{class:?}: {worst:e}");
    }
    // Near-degenerate: k → 0 (C1), near the separatrix, near circles (C2, k → 0).
    for eps in [1e-4, 1e-8] {
        for (g0, c0, r) in [
            (eps, 0.0, 2.0),
            (0.5, 2.0 * 1.5f64.sqrt() * 0.25f64.cos() * (1.0 - eps), 1.5),
            (0.3, 1.0, eps),
        ] {
            let d = deviation(g0, c0, r, &[0.7, 2.0]);
            assert!(d < 1e-12, "{g0} {c0} {r}: {d:e}");
        }
    }
}

#[test]
fn known_values() {
    // Closed circle, L = 1: energy 4π².
    let s = solve(Pose::new(0.0, 0.0, 0.0), 1.0).unwrap();
    eprintln!("closed: {} optima {}", s.energy(), s.optima().len());
    assert!((s.energy() - 4.0 * PI * PI).abs() < 1e-8);
    // (0.5, 0, 0): two mirror optima.
    let s = solve(Pose::new(0.5, 0.0, 0.0), 1.0).unwrap();
    eprintln!("(0.5,0,0): {} optima {}", s.energy(), s.optima().len());
    assert_eq!(s.optima().len(), 2);
    // Scaling: J_L(q) = J_1(q/L)/L.
    let a = solve(Pose::new(0.3, 0.2, 0.7), 1.0).unwrap().energy();
    let b = solve(Pose::new(0.6, 0.4, 0.7), 2.0).unwrap().energy();
    assert!((a - 2.0 * b).abs() < 1e-9 * a);
    // Straight line.
    let s = solve(Pose::new(2.0, 0.0, 0.0), 2.0).unwrap();
    assert_eq!(s.energy(), 0.0);
}

#[test]
fn bad_input_is_an_error() {
    assert!(solve(Pose::new(f64::NAN, 0.0, 0.0), 1.0).is_err());
    assert!(solve(Pose::new(0.1, 0.0, 0.0), 0.0).is_err());
    assert!(solve(Pose::new(0.1, 0.0, 0.0), -1.0).is_err());
    assert!(solve(Pose::new(0.1, 0.0, 0.0), f64::INFINITY).is_err());
    assert!(matches!(
        solve(Pose::new(1.0, 0.0, 0.1), 1.0),
        Err(hitch_se2::Error::OutOfReach { .. })
    ));
    assert!(matches!(
        solve(Pose::new(3.0, 4.0, 0.0), 5.0),
        Err(hitch_se2::Error::OutOfReach { .. })
    ));
    assert!(Elastica::from_pendulum(0.0, 1.0, -1.0, 1.0).is_err());
}

/// The elastica Hamiltonian system in (x, y, θ, h₁, h₂, h₃, J):
/// H = h₁ + h₂²/2, u = h₂, ḣ₁ = −h₂h₃, ḣ₂ = h₃, ḣ₃ = h₁h₂, J̇ = h₂².
fn ham(h: [f64; 3], s: f64, step: f64) -> [f64; 7] {
    let f = |y: &[f64; 7]| {
        [
            y[2].cos(),
            y[2].sin(),
            y[4],
            -y[4] * y[5],
            y[5],
            y[3] * y[4],
            y[4] * y[4],
        ]
    };
    rk4(f, [0.0, 0.0, 0.0, h[0], h[1], h[2], 0.0], s, steps(s, step))
}

/// Brute force: multi-start LM shooting over the pendulum initial state
/// (γ₀, c₀, ln r) of the length-1 extremal, evaluated in closed form
/// (`Elastica::from_pendulum`, itself checked against the ODE above); no
/// Maxwell bound, no conjugate test, no seed table, no class domains. The
/// least-energy extremal found is then polished with the ODE (shooting over
/// h = (−r cos γ₀, c₀, −r sin γ₀)) and its ODE energy returned.
fn brute_force(q: Pose, rng: &mut Rng, starts: usize) -> Option<f64> {
    let cf = |z: [f64; 3]| {
        let e = Elastica::from_pendulum(z[0], z[1], z[2].exp(), 1.0).ok()?;
        let p = e.point_at(1.0);
        Some(([p.x - q.x, p.y - q.y, wrap(p.theta - q.theta)], e.energy()))
    };
    let f = |z: [f64; 3]| cf(z).map_or([1e3; 3], |v| v.0);
    let mut found: Vec<([f64; 3], f64)> = Vec::new();
    for i in 0..starts {
        // Half of the starts uniform in the pendulum state, half uniform in
        // elliptic coordinates (modulus logit, phase over a whole period,
        // phase run up to three periods — far beyond any Maxwell bound).
        let z0 = if i % 2 == 0 {
            [
                rng.uniform(-PI, PI),
                35.0 * rng.sign() * rng.uniform(0.0, 1.0f64).powi(2),
                rng.uniform(-3.0, 6.7),
            ]
        } else {
            let w: f64 = rng.uniform(-8.0, 14.0);
            let m = 1.0 / (1.0 + (-w).exp());
            let k = m.sqrt();
            let kk = hitch_elliptic::ellip_k_mc(1.0 / (1.0 + w.exp()));
            let phi0 = rng.uniform(0.0, 4.0 * kk);
            let (sn, cn, dn) = hitch_elliptic::jacobi_sn_cn_dn_mc(phi0, 1.0 / (1.0 + w.exp()));
            if rng.sign() > 0.0 {
                // C1: Δφ = σ ∈ (0, 12K).
                let sigma = rng.uniform(0.01, 12.0 * kk);
                [
                    2.0 * (k * sn).atan2(dn),
                    2.0 * k * sigma * cn,
                    (sigma * sigma).ln(),
                ]
            } else {
                // C2: Δφ = σ/k ∈ (0, 6K).
                let sigma = k * rng.uniform(0.01, 6.0 * kk);
                let s2 = rng.sign();
                let am = hitch_elliptic::jacobi_am_mc(phi0, 1.0 / (1.0 + w.exp()));
                [
                    wrap(2.0 * s2 * am),
                    2.0 * s2 * sigma * dn / k,
                    (sigma * sigma).ln(),
                ]
            }
        };
        let (z, res) = lm3(&f, z0, 60);
        if res < 1e-9
            && z.iter().all(|v| v.is_finite())
            && let Some((_, en)) = cf(z).filter(|v| v.1.is_finite())
        {
            found.push((z, en));
        }
    }
    found.sort_by(|a, b| a.1.total_cmp(&b.1));
    let shoot = |h: [f64; 3], step: f64| {
        let o = ham(h, 1.0, step);
        [o[0] - q.x, o[1] - q.y, wrap(o[2] - q.theta)]
    };
    for (z, _) in found.into_iter().take(6) {
        let r = z[2].exp();
        let h0 = [-r * z[0].cos(), z[1], -r * z[0].sin()];
        // RK4 error ~ (σh)⁴: h = 5e-5 keeps it below 1e-12 for σ ≤ 30.
        let g = |h: [f64; 3]| shoot(h, 5e-5);
        let (h, res) = lm3(&g, h0, 20);
        if res < 1e-10 {
            return Some(ham(h, 1.0, 5e-5)[6]);
        }
    }
    None
}

#[test]
fn random_targets_agree_with_brute_force_and_end_on_target() {
    // Lean live run (the committed data file covers 40 targets up to |q| = 0.99).
    let mut rng = Rng(77);
    let n = 10;
    let mut agree = 0;
    let mut worst = 0.0f64;
    let mut worst_end = 0.0f64;
    for i in 0..n {
        let rho = 0.6 * rng.uniform(0.0, 1.0f64).sqrt();
        let a = rng.uniform(-PI, PI);
        let q = Pose::new(rho * a.cos(), rho * a.sin(), rng.uniform(-PI, PI));
        let sol = solve(q, 1.0).unwrap();
        for e in sol.optima() {
            // Integrate the returned curvature's pendulum forward with the ODE.
            let p = e.point_at(0.0);
            assert_eq!((p.x, p.y, p.theta), (0.0, 0.0, 0.0));
            let end = integrate_curvature(e);
            let d = (end[0] - q.x)
                .abs()
                .max((end[1] - q.y).abs())
                .max(wrap(end[2] - q.theta).abs());
            worst_end = worst_end.max(d);
            assert!(d < 1e-9, "{q:?}: end off by {d:e}");
        }
        let b = brute_force(q, &mut rng, 2500)
            .unwrap_or_else(|| panic!("{i}: brute force found nothing for {q:?}"));
        let dev = sol.energy() - b;
        eprintln!(
            "{i:2} {q:?}: solver {:.10} brute {b:.10} dev {dev:.2e} optima {} class {:?} cands {}",
            sol.energy(),
            sol.optima().len(),
            sol.best().class(),
            sol.candidates()
        );
        assert!(
            dev < 1e-6 * (1.0 + b),
            "{q:?}: brute force has lower energy: {} vs {b}",
            sol.energy()
        );
        if dev.abs() <= 1e-6 * (1.0 + b) {
            agree += 1;
        }
        worst = worst.max(dev.abs() / (1.0 + b));
    }
    eprintln!(
        "elastica brute force: {agree}/{n} agree, max rel |ΔJ| {worst:.2e}, max end error {worst_end:.2e}"
    );
    assert_eq!(agree, n);
}

/// The elliptic-coordinate brute force of `brute_elastica.rs` live on 4
/// targets with 0.6 ≤ |q| ≤ 0.9 (the committed data covers the rest).
#[test]
fn live_elliptic_brute_force_in_the_outer_ring() {
    let mut rng = Rng(99);
    for q in crate::brute_elastica::targets(&mut rng, 4, 0.6, 0.9) {
        let sol = solve(q, 1.0).unwrap();
        let (b, hits) = crate::brute_elastica::brute_force(q, &mut rng, 2000)
            .unwrap_or_else(|| panic!("{q:?}: the brute force found nothing"));
        eprintln!("{q:?}: solver {} brute {b} ({hits} runs)", sol.energy());
        assert!(
            (sol.energy() - b).abs() < 1e-7 * b.max(1.0),
            "{q:?}: {} vs {b}",
            sol.energy()
        );
    }
}

/// Maxwell pairs of the elastica (`docs/math/se2-elastica.md#23-the-maxwell-bound`): an extremal run exactly to
/// its Maxwell bound t₁^MAX — C1 with k ≤ 0.6 (4K/σ), C2 (2kK/σ, one full
/// turn of the tangent) — ends where its reflection partner ends, with the
/// same energy. The solver, given that end point, returns (at least) two
/// optima of that energy, distinct curves ending on the target.
#[test]
fn maxwell_pairs_at_the_maxwell_bound() {
    let mut rng = Rng(31);
    for (class, k_lo, k_hi) in [
        (Class::Inflectional, 0.25, 0.6),
        (Class::NonInflectional, 0.4, 0.8),
    ] {
        for _ in 0..4 {
            let k: f64 = rng.uniform(k_lo, k_hi);
            let mc = (1.0 - k) * (1.0 + k);
            let kk = hitch_elliptic::ellip_k_mc(mc);
            let phi0 = rng.uniform(0.0, 4.0 * kk);
            let sign = rng.sign();
            let probe = Elastica::from_elliptic(class, sign, mc, phi0, 1.0, 1.0).unwrap();
            let l = probe.max_length();
            let e = Elastica::from_elliptic(class, sign, mc, phi0, 1.0, l).unwrap();
            let q = e.end();
            let sol = solve(q, l).unwrap();
            eprintln!(
                "{class:?} k {k:.3} L {l:.4}: J {:.10}, solver {:.10}, {} optima",
                e.energy(),
                sol.energy(),
                sol.optima().len()
            );
            assert!(
                (sol.energy() - e.energy()).abs() < 1e-8 * e.energy(),
                "{q:?}: solver {} vs the Maxwell extremal {}",
                sol.energy(),
                e.energy()
            );
            assert!(sol.optima().len() >= 2, "{q:?}: one optimum only");
            let (a, b) = (&sol.optima()[0], &sol.optima()[1]);
            assert!((a.energy() - b.energy()).abs() < 1e-8 * a.energy());
            assert!(max_distance(a.end(), q) < 1e-9 && max_distance(b.end(), q) < 1e-9);
            let differ = (1..8).any(|i| {
                let s = l * i as f64 / 8.0;
                max_distance(a.point_at(s), b.point_at(s)) > 1e-6
            });
            assert!(differ, "{q:?}: the two optima are one curve");
        }
    }
}

/// The last 1 % of the reach, 0.99 < |q| < 0.9999 (the optimum needs
/// K > 345, m_c < 1e-300, beyond the Jacobi form: the glued-separatrix
/// limit): every target is solved, the optima integrated forward end within
/// 1e-9 and their quadrature energy matches. (Optimality there rests on the
/// candidate comparison and on the overlap test of the glued limit with the
/// Jacobi form at 0.975–0.987; the brute force cannot reach these curves.)
#[test]
fn outermost_ring_is_solved_and_ends_on_target() {
    let mut rng = Rng(1234);
    let mut qs = crate::brute_elastica::targets(&mut rng, 4, 0.99, 0.999);
    qs.extend(crate::brute_elastica::targets(&mut rng, 2, 0.999, 0.9999));
    for q in qs {
        let sol = solve(q, 1.0).unwrap_or_else(|e| panic!("{q:?}: {e}"));
        for e in sol.optima() {
            let end = integrate_curvature(e);
            let d = (end[0] - q.x)
                .abs()
                .max((end[1] - q.y).abs())
                .max(wrap(end[2] - q.theta).abs());
            eprintln!(
                "|q| {:.5}: J {:.9} ({:?}), ODE end error {d:.1e}, quadrature J {:.9}",
                q.x.hypot(q.y),
                e.energy(),
                e.class(),
                end[3]
            );
            assert!(d < 1e-9, "{q:?}: end off by {d:e}");
            assert!((end[3] - e.energy()).abs() < 1e-9 * e.energy());
            assert!(e.is_stable() && e.length() <= e.max_length());
        }
    }
}

/// The committed brute-force data (`hitch-probe se2 elastica_brute`, 40 targets
/// over the whole reachable disc up to |q| = 0.99): the solver is never above
/// the brute force and agrees with it, its optima end on the target when
/// their curvature is integrated forward, and their energy ∫u² by quadrature
/// matches.
#[test]
fn brute_force_data_over_the_whole_reachable_disc() {
    let data = include_str!("data/elastica_brute.csv");
    let (mut n, mut agree, mut worst, mut worst_end) = (0, 0, 0.0f64, 0.0f64);
    for line in data
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
    {
        let v: Vec<f64> = line.split(',').map(|t| t.trim().parse().unwrap()).collect();
        let q = Pose::new(v[0], v[1], v[2]);
        let b = v[3];
        let sol = solve(q, 1.0).unwrap_or_else(|e| panic!("{q:?}: {e}"));
        for e in sol.optima() {
            let end = integrate_curvature(e);
            let d = (end[0] - q.x)
                .abs()
                .max((end[1] - q.y).abs())
                .max(wrap(end[2] - q.theta).abs());
            worst_end = worst_end.max(d);
            assert!(d < 1e-9, "{q:?}: end off by {d:e}");
            assert!(
                (end[3] - e.energy()).abs() < 1e-9 * e.energy().max(1.0),
                "{q:?}: quadrature energy {} vs {}",
                end[3],
                e.energy()
            );
        }
        let dev = (sol.energy() - b) / b.max(1.0);
        eprintln!(
            "|q| {:.4} {q:?}: solver {:.10} brute {b:.10} rel dev {dev:.2e} optima {} class {:?} k {:?}",
            q.x.hypot(q.y),
            sol.energy(),
            sol.optima().len(),
            sol.best().class(),
            sol.best().modulus()
        );
        assert!(
            dev < 1e-7,
            "{q:?}: the brute force is lower: {} vs {b}",
            sol.energy()
        );
        n += 1;
        if dev.abs() < 1e-7 {
            agree += 1;
        }
        worst = worst.max(dev.abs());
    }
    eprintln!(
        "brute-force data: {agree}/{n} agree, max rel |ΔJ| {worst:.2e}, max end error {worst_end:.2e}"
    );
    assert!(n >= 30);
    assert_eq!(agree, n);
}

/// ẋ = cos θ, ẏ = sin θ, θ̇ = u(s), J̇ = u² with u from `curvature_at` (RK4,
/// h ≤ 1e-4 and ≤ 0.004/max|u|: the curvature varies on the scale 1/σ).
fn integrate_curvature(e: &Elastica) -> [f64; 4] {
    let l = e.length();
    let umax = (0..=256)
        .map(|i| e.curvature_at(l * i as f64 / 256.0).abs())
        .fold(1.0f64, f64::max);
    let n = steps(l, (1e-4f64).min(0.004 / umax));
    let h = l / n as f64;
    let mut y = [0.0f64; 4];
    let f = |s: f64, y: &[f64; 4]| {
        let u = e.curvature_at(s);
        [y[2].cos(), y[2].sin(), u, u * u]
    };
    for i in 0..n {
        let s = i as f64 * h;
        let k1 = f(s, &y);
        let y2 = [
            y[0] + 0.5 * h * k1[0],
            y[1] + 0.5 * h * k1[1],
            y[2] + 0.5 * h * k1[2],
            y[3] + 0.5 * h * k1[3],
        ];
        let k2 = f(s + 0.5 * h, &y2);
        let y3 = [
            y[0] + 0.5 * h * k2[0],
            y[1] + 0.5 * h * k2[1],
            y[2] + 0.5 * h * k2[2],
            y[3] + 0.5 * h * k2[3],
        ];
        let k3 = f(s + 0.5 * h, &y3);
        let y4 = [
            y[0] + h * k3[0],
            y[1] + h * k3[1],
            y[2] + h * k3[2],
            y[3] + h * k3[3],
        ];
        let k4 = f(s + h, &y4);
        for j in 0..4 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    y
}
