//! The paper's reparking recipe (§5.1): the figure-eight controls
//! (cont1)–(cont2) with σ from (sigma) steer the Engel point
//! `(0, 0, 0, v₁)` to the origin, and applied to the trailer from
//! `(0, 0, 0, φ₀)` they return the robot to `(0, 0, 0)` with a changed
//! trailer angle φ̃₁ (the paper's "numerical experiments show" claim).

use hitch_trailer::coords::{Coords, engel_end_point, integrate_engel};
use hitch_trailer::{ControlFn, SimOptions, TrailerPose, TrailerRobot};
use nalgebra::Vector4;
use std::f64::consts::PI;

/// The root of 2E(k) = K(k) (modulus), `docs/math/trailer.md#reparking-the-figure-eight-family`.
const K0: f64 = 0.908_908_557_548_541;

/// Jacobi sn, cn, dn and K by the arithmetic-geometric mean (Abramowitz &
/// Stegun 16.4), modulus k ∈ (0, 1).
fn jacobi(u: f64, k: f64) -> (f64, f64, f64) {
    let mut a = vec![1.0];
    let mut c = vec![k];
    let mut b = (1.0 - k * k).sqrt();
    while c[c.len() - 1].abs() > 1e-17 && a.len() < 20 {
        let an = a[a.len() - 1];
        a.push(0.5 * (an + b));
        c.push(0.5 * (an - b));
        b = (an * b).sqrt();
    }
    let n = a.len() - 1;
    let mut phi = 2f64.powi(n as i32) * a[n] * u;
    let mut prev = phi;
    for i in (1..=n).rev() {
        prev = phi;
        phi = 0.5 * (phi + (c[i] / a[i] * phi.sin()).asin());
    }
    (phi.sin(), phi.cos(), phi.cos() / (prev - phi).cos())
}

fn complete_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    while (a - b).abs() > 1e-16 * a {
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
    }
    PI / (2.0 * a)
}

#[test]
fn jacobi_by_agm_is_right() {
    // sn² + cn² = 1, dn² + k² sn² = 1, and sn(K) = 1.
    let k = K0;
    for i in 0..50 {
        let (s, c, d) = jacobi(0.13 * i as f64 - 2.0, k);
        assert!((s * s + c * c - 1.0).abs() < 1e-14);
        assert!((d * d + k * k * s * s - 1.0).abs() < 1e-14);
    }
    let kk = complete_k(k);
    assert!((jacobi(kk, k).0 - 1.0).abs() < 1e-14);
    // docs/math/engel.md#cut-time: K(k₀) = 2.321049732530421, 2E(k₀) = K(k₀).
    assert!((kk - 2.321_049_732_530_421).abs() < 1e-13);
}

#[test]
fn figure_eight_reparking() {
    let kk = complete_k(K0);
    let e = kk / 2.0; // 2E(k0) = K(k0)
    let opts = SimOptions::default().with_tolerance(1e-13);
    for &(lr, lt, phi0, phi1) in &[
        (0.0, 2.0, PI / 4.0, PI / 2.0),
        (1.0, 5.0, PI / 2.0, -PI / 3.0),
        (2.0, 3.0, 0.3, -0.2),
    ] {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        let q0 = TrailerPose::new(0.0, 0.0, 0.0, phi0);
        let q1 = TrailerPose::new(0.0, 0.0, 0.0, phi1);
        let target = engel_end_point(&robot, &q0, &q1, Coords::Paper).unwrap();
        let v1 = target[3];
        let sigma = (8.0 * e / (3.0 * v1)).cbrt();
        let (sg, sa) = (sigma.signum(), sigma.abs());
        let t_cut = 4.0 * kk / sa;
        for &phase in &[0.0, 0.3 * t_cut, 0.7 * t_cut] {
            let u = move |t: f64| {
                let (sn, _cn, dn) = jacobi(sa * (phase + t_cut - t), K0);
                (sg * 2.0 * K0 * sn * dn, -sg * (2.0 * dn * dn - 1.0))
            };
            let law = ControlFn::new(0.0, t_cut, u).unwrap();
            // On the Engel group: (0, 0, 0, v1) → 0.
            let end = integrate_engel(&law, &Vector4::new(0.0, 0.0, 0.0, v1), 1e-14).unwrap();
            assert!(end.amax() < 1e-10 * (1.0 + v1.abs()), "Engel end {end}");
            // On the trailer: (x, y, θ) return to 0, φ changes.
            let q = robot.simulate_with(q0, &law, &opts).unwrap().end();
            let back = q.x.abs().max(q.y.abs()).max(q.theta.abs());
            eprintln!(
                "lr={lr} lt={lt} phi0={phi0:.3} phi1={phi1:.3} phase={:.2} t_cut: |x|,|y|,|θ| ≤ {back:.1e}, φ̃1 = {:.4} (error {:.3})",
                phase / t_cut,
                q.phi,
                q.phi - phi1
            );
            assert!(back < 1e-10, "robot does not return: {q}");
        }
    }
}

/// The end trailer angle φ̃₁ of the figure-eight reparking as a function of
/// the phase, for a robot (possibly dilated by μ, paper §5.1's trick).
fn phi_end(
    robot: &TrailerRobot,
    phi0: f64,
    phi1: f64,
    phase_frac: f64,
    frame_at_start: bool,
) -> f64 {
    let kk = complete_k(K0);
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, phi0);
    let q1 = TrailerPose::new(0.0, 0.0, 0.0, phi1);
    let v1 = if frame_at_start {
        robot.frame_solve(&q0, &q0.difference(&q1)).unwrap()[3]
    } else {
        engel_end_point(robot, &q0, &q1, Coords::Paper).unwrap()[3]
    };
    let sigma = (8.0 * (kk / 2.0) / (3.0 * v1)).cbrt();
    let (sg, sa) = (sigma.signum(), sigma.abs());
    let t_cut = 4.0 * kk / sa;
    let phase = phase_frac * t_cut;
    let law = ControlFn::new(0.0, t_cut, move |t: f64| {
        let (sn, _cn, dn) = jacobi(sa * (phase + t_cut - t), K0);
        (sg * 2.0 * K0 * sn * dn, -sg * (2.0 * dn * dn - 1.0))
    })
    .unwrap();
    robot.simulate(q0, &law).unwrap().end().phi
}

/// Best accuracy over the phase (grid of 200, then bisection on a sign
/// change of φ̃₁ − φ₁).
fn best_phase(robot: &TrailerRobot, phi0: f64, phi1: f64, frame_at_start: bool) -> f64 {
    let g = |s: f64| phi_end(robot, phi0, phi1, s, frame_at_start) - phi1;
    let n = 200;
    let vals: Vec<f64> = (0..=n).map(|i| g(i as f64 / n as f64)).collect();
    let mut best = vals.iter().fold(f64::INFINITY, |m, v| m.min(v.abs()));
    for i in 0..n {
        if vals[i].signum() != vals[i + 1].signum() {
            let (mut a, mut b) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
            let ga = vals[i];
            for _ in 0..40 {
                let m = 0.5 * (a + b);
                if g(m).signum() == ga.signum() {
                    a = m
                } else {
                    b = m
                }
            }
            best = best.min(g(0.5 * (a + b)).abs());
        }
    }
    best
}

/// The paper's reported accuracies: Fig. reparking1 ((l_r, l_t) = (0, 2),
/// φ: π/4 → π/2) reaches ε < 0.001; Fig. reparking2 ((1, 5), π/2 → −π/3)
/// only ε > 0.7 with α = 1 (we find 0.553 at the best phase); the paper's
/// fix (Fig. reparking3) is the dilation with α = 1.76113, which works when
/// the plan is made for the lengths divided by α (the cost algebra of
/// `symmetry`), not multiplied.
#[test]
fn paper_reparking_accuracies() {
    let r15 = TrailerRobot::new(1.0, 5.0).unwrap();
    let fig1 = best_phase(
        &TrailerRobot::new(0.0, 2.0).unwrap(),
        PI / 4.0,
        PI / 2.0,
        false,
    );
    let fig2 = best_phase(&r15, PI / 2.0, -PI / 3.0, false);
    let fig2_q0 = best_phase(&r15, PI / 2.0, -PI / 3.0, true);
    // An α-weighted solution for (l_r, l_t) is the δ_μ-image, μ = α, of the
    // plain solution for (l_r/α, l_t/α); φ is not changed by δ_μ.
    let alpha = 1.76113;
    let shrunk = best_phase(
        &TrailerRobot::new(1.0 / alpha, 5.0 / alpha).unwrap(),
        PI / 2.0,
        -PI / 3.0,
        false,
    );
    let grown = best_phase(
        &TrailerRobot::new(alpha, 5.0 * alpha).unwrap(),
        PI / 2.0,
        -PI / 3.0,
        false,
    );
    eprintln!(
        "reparking, best phase: fig1 ε = {fig1:.1e}; fig2 (α = 1) ε = {fig2:.3} (v with cos φ0: {fig2_q0:.3}); \
         lengths / 1.76113: ε = {shrunk:.1e}; lengths × 1.76113: ε = {grown:.3}"
    );
    assert!(fig1 < 1e-3, "paper: ε < 0.001");
    assert!(fig2 > 0.5, "paper: rough accuracy");
    assert!(
        shrunk < 1e-3,
        "the dilation trick, lengths divided by α, fixes it"
    );
    assert!(grown > 0.5, "lengths multiplied by α do not");
}

/// Reference table (`docs/math/trailer.md#reparking-the-figure-eight-family`): the trailer reparking error |q(T) − q₁| at the fixed
/// phase 0.3 t_cut, start φ₀ = φ₁ − Δφ, falls faster than Δφ
/// (first-order approximation). The reference values (an independent
/// Python check) are reproduced to 2 digits.
#[test]
fn reparking_error_is_first_order() {
    let kk = complete_k(K0);
    let reference = [
        [1.2e-2, 4.2e-4, 1.6e-5],
        [1.1e-2, 4.1e-4, 1.7e-5],
        [3.1e-3, 1.3e-4, 1.0e-5],
    ];
    for (case, &(lr, lt, phi1)) in [(0.0, 2.0, 0.8), (1.0, 2.0, 0.8), (2.0, 3.0, -1.2)]
        .iter()
        .enumerate()
    {
        let robot = TrailerRobot::new(lr, lt).unwrap();
        let q1 = TrailerPose::new(0.0, 0.0, 0.0, phi1);
        let mut errs = Vec::new();
        for &dphi in &[1e-1, 1e-2, 1e-3] {
            let q0 = TrailerPose::new(0.0, 0.0, 0.0, phi1 - dphi);
            let v1 = engel_end_point(&robot, &q0, &q1, Coords::Paper).unwrap()[3];
            let sigma = (8.0 * (kk / 2.0) / (3.0 * v1)).cbrt();
            let (sg, sa) = (sigma.signum(), sigma.abs());
            let t_cut = 4.0 * kk / sa;
            let phase = 0.3 * t_cut;
            let law = ControlFn::new(0.0, t_cut, move |t: f64| {
                let (sn, _cn, dn) = jacobi(sa * (phase + t_cut - t), K0);
                (sg * 2.0 * K0 * sn * dn, -sg * (2.0 * dn * dn - 1.0))
            })
            .unwrap();
            let end = robot
                .simulate_with(q0, &law, &SimOptions::default().with_tolerance(1e-13))
                .unwrap()
                .end();
            errs.push(end.distance(&q1));
        }
        eprintln!(
            "reparking (lr={lr}, lt={lt}, phi1={phi1}): |q(T) - q1| for dphi = 1e-1, 1e-2, 1e-3: {:?}",
            errs.iter().map(|e| format!("{e:.1e}")).collect::<Vec<_>>()
        );
        // o(Δφ): each decade of Δφ gains more than a decade of error.
        assert!(
            errs[1] < 0.1 * errs[0] && errs[2] < 0.1 * errs[1],
            "{errs:?}"
        );
        for (e, d) in errs.iter().zip(reference[case]) {
            assert!(
                (e / d - 1.0).abs() < 0.06,
                "reference {d:.1e}, here {e:.2e}"
            );
        }
    }
}
