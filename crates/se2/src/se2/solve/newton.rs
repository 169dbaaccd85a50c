//! Damped Newton (Levenberg–Marquardt) on the boundary equations: in the
//! elliptic coordinates of one domain, in covector coordinates, and the
//! homotopies and partner searches built on them.
//!
//! The iterations are [`Elliptic`] and [`Covector`] problems
//! ([`crate::lm3::Equations`]) run on `hitch_core::lm::damped`; this module
//! keeps their arithmetic (Jacobians, step limits, clamps, the cut-time
//! abandon and the early give-up). The homotopy ([`continuation`]) runs on
//! [`crate::homotopy::follow`], the same iteration with the step as `λ`.

use super::domain::{A_MAX, A_MIN, Cand, Domain, coords_of, push};
use super::stage::Stage;
use crate::Pose;
use crate::homotopy;
use crate::lm3::{self, At, Equations, limit_step};
use crate::pose::wrap_pi;
use crate::prec::{CUT_ATOL, CUT_RTOL};
use crate::se2::exp::{Ext, State, wrapped_residual};

/// ∂q/∂(a, φ₀, t) at z, given the state there.
pub(super) fn jacobian(dom: Domain, z: [f64; 3], ext: &Ext, st: &State) -> [[f64; 3]; 3] {
    let (sn, cs) = st.theta.sin_cos();
    let dt = [st.h1 * cs, st.h1 * sn, st.h2];
    let (h10, h20) = ext.h0();
    let rho = match ext {
        Ext::C2 { par, .. } => par.k(),
        _ => 1.0,
    };
    let right = [h10 - h20 * st.y, h20 * st.x, h20];
    let dphi = [
        rho * (dt[0] - right[0]),
        rho * (dt[1] - right[1]),
        rho * (dt[2] - right[2]),
    ];
    let mut h = 1e-6;
    if z[0] + h > A_MAX {
        h = -h;
    }
    let s2 = dom.ext(z[0] + h, z[1]).eval(z[2]);
    let da = [
        (s2.x - st.x) / h,
        (s2.y - st.y) / h,
        wrap_pi(s2.theta - st.theta) / h,
    ];
    // Rows: x, y, θ; columns: a, φ₀, t.
    [
        [da[0], dphi[0], dt[0]],
        [da[1], dphi[1], dt[1]],
        [da[2], dphi[2], dt[2]],
    ]
}

/// Levenberg–Marquardt from z0 in domain `dom` (μ → 0 is Newton); the
/// result must end on the target and satisfy t ≤ t_cut.
pub(super) fn newton(dom: Domain, z0: [f64; 3], target: Pose, tol: f64) -> Option<Cand> {
    let z = newton_inner(dom, z0, target, tol)?;
    let ext = dom.ext(z[0], z[1]);
    let tcut = ext.cut_time();
    if !(z[2] <= tcut * (1.0 + CUT_RTOL) + CUT_ATOL) {
        return None;
    }
    Some(Cand {
        ext,
        t: z[2],
        stage: Stage::Table,
    })
}

/// The boundary equations of one domain in its elliptic coordinates
/// z = (a, φ₀, t), solved by [`newton_inner`].
struct Elliptic {
    dom: Domain,
    target: Pose,
}

impl Equations for Elliptic {
    type Ext = (Ext, State);

    fn eval(&self, z: [f64; 3]) -> Option<((Ext, State), [f64; 3])> {
        let ext = self.dom.ext(z[0], z[1]);
        let st = ext.eval(z[2]);
        let r = wrapped_residual(&st, self.target);
        Some(((ext, st), r))
    }

    fn jacobian(&self, p: &At<(Ext, State)>) -> Option<[[f64; 3]; 3]> {
        Some(jacobian(self.dom, p.z, &p.e.0, &p.e.1))
    }

    fn next(&self, z: [f64; 3], d: [f64; 3]) -> [f64; 3] {
        // Limit the step: |Δw| ≤ 2, |Δφ₀|, |Δt| ≤ 2.
        let d = limit_step(d, [2.0, 2.0, 2.0]);
        [
            (z[0] + d[0]).clamp(A_MIN, A_MAX),
            z[1] + d[1],
            (z[2] + d[2]).max(0.0),
        ]
    }

    fn abandon(&self, q: &At<(Ext, State)>) -> bool {
        // Far beyond the cut time: this candidate would be rejected.
        q.z[2] > 1.25 * cut_bound(&q.e.0)
    }

    fn give_up(&self, it: usize, p: &At<(Ext, State)>, nr0: f64) -> bool {
        // Converging runs gain ~1e-10 in 5–6 steps; a run that has not
        // gained 1e-6 after 12 is in the wrong domain or basin.
        it >= 12 && p.nr > 1e-6 * nr0
    }
}

/// The LM iteration ([`Elliptic`] on `hitch_core::lm::damped`): z with max
/// |residual| ≤ tol and t > 0, or `None`.
pub(super) fn newton_inner(dom: Domain, z0: [f64; 3], target: Pose, tol: f64) -> Option<[f64; 3]> {
    let p = lm3::solve(&Elliptic { dom, target }, z0, tol, MAX_ITER, 16).ok()?;
    (p.z[2] > 0.0).then_some(p.z)
}

const MAX_ITER: usize = 30;

/// A cheap upper bound of the cut time: 2K in C1, 4kK ≥ 2k·p₁ in C2.
pub(super) fn cut_bound(e: &Ext) -> f64 {
    match e {
        Ext::C1 { par, .. } => 2.0 * par.complete_k(),
        Ext::C2 { par, .. } => 4.0 * par.k() * par.complete_k(),
        _ => f64::INFINITY,
    }
}

/// Homotopy from the seed's own end point to the target (adaptive steps);
/// intermediate targets are solved without the cut-time test, the last with it.
pub(super) fn continuation(dom: Domain, z0: [f64; 3], target: Pose, tol: f64) -> Option<Cand> {
    let o = dom.ext(z0[0], z0[1]).eval(z0[2]);
    let dth = wrap_pi(target.theta - o.theta);
    let step = |&(z, _): &([f64; 3], Option<Cand>), f: f64| {
        let g = Pose::new(
            o.x + f * (target.x - o.x),
            o.y + f * (target.y - o.y),
            o.theta + f * dth,
        );
        if f >= 1.0 {
            newton(dom, z, g, tol).map(|c| (z, Some(c)))
        } else {
            newton_raw(dom, z, g, 1e-9 * (1.0 + g.x.abs().max(g.y.abs()))).map(|zn| (zn, None))
        }
    };
    homotopy::follow((z0, None), 1e-3, step)?.1
}

/// [`newton`] returning z without the cut-time test (continuation steps).
pub(super) fn newton_raw(dom: Domain, z0: [f64; 3], target: Pose, tol: f64) -> Option<[f64; 3]> {
    let c = newton_inner(dom, z0, target, tol)?;
    Some(c)
}

/// Seeds from the 8 sign-reflections of the initial and the final covector.
pub(super) fn partners(c: &Cand, target: Pose, tol: f64, cands: &mut Vec<Cand>) {
    let s0 = c.ext.eval(0.0);
    let s1 = c.ext.eval(c.t);
    for h in [[s0.h1, s0.h2, s0.h3], [s1.h1, s1.h2, s1.h3]] {
        for m in 0..8u8 {
            let sg = |b: u8| if m & b != 0 { -1.0 } else { 1.0 };
            let e = Ext::from_h(sg(1) * h[0], sg(2) * h[1], sg(4) * h[2]);
            if let Some((dom, z)) = coords_of(&e, c.t)
                && let Some(p) = newton(dom, z, target, tol)
            {
                push(cands, p, Stage::Partners);
            }
        }
    }
}

/// Levenberg–Marquardt in covector coordinates z = (ψ, h₃, t), (h₁, h₂) =
/// (cos ψ, sin ψ), forward-difference Jacobian. Smooth across the
/// separatrix E = 1 (no class switch), so it refines the Heisenberg seed of
/// short geodesics with E ≈ 1, where the logit w of the elliptic
/// coordinates has a vanishing column (∂q/∂w ~ m_c).
pub(super) fn newton_covector(z0: [f64; 3], target: Pose, tol: f64) -> Option<Cand> {
    let p = lm3::solve(&Covector { target }, z0, tol, MAX_ITER, 16).ok()?;
    let (ext, z) = (p.e, p.z);
    let ok = z[2] > 0.0 && z[2] <= ext.cut_time() * (1.0 + CUT_RTOL) + CUT_ATOL;
    ok.then_some(Cand {
        ext,
        t: z[2],
        stage: Stage::Heisenberg,
    })
}

/// The boundary equations in covector coordinates, solved by
/// [`newton_covector`].
struct Covector {
    target: Pose,
}

impl Equations for Covector {
    type Ext = Ext;

    fn eval(&self, z: [f64; 3]) -> Option<(Ext, [f64; 3])> {
        let e = Ext::from_h(z[0].cos(), z[0].sin(), z[1]);
        let st = e.eval(z[2]);
        Some((e, wrapped_residual(&st, self.target)))
    }

    fn jacobian(&self, p: &At<Ext>) -> Option<[[f64; 3]; 3]> {
        let step = |_, v: f64| 1e-7 * v.abs().max(1e-2);
        lm3::forward_jacobian(p.z, &p.r, step, |_, z| Some(self.eval(z)?.1))
    }

    fn next(&self, z: [f64; 3], d: [f64; 3]) -> [f64; 3] {
        let d = limit_step(d, [0.5; 3]);
        [z[0] + d[0], z[1] + d[1], (z[2] + d[2]).max(0.0)]
    }
}
