//! From a search result to the answers: the [`Geodesic`]s of the covector,
//! elliptic and glued charts with their certificates, the closed forms
//! (origin, figure-eight), and the Maxwell partners on x = 0 and z = 0
//! (`docs/math/engel.md#maxwell-strata`).

use super::accept::acceptable;
use super::geodesic::{Certificate, EArc, Geodesic, Multiplicity, mid_point_at, midpoint_of};
use super::glued;
use super::glued::model::{Glue, glued_ratio, glued_state_at};
use super::line;
use super::near_line::near_line_within;
use super::newton::{Lm, lm, newton_polish};
use super::normal::{Red, W, norm_inf, normalize, red_code, reduce, unreduce};
use super::options::SolveOptions;
use super::search::{Found, search};
use super::stage::StageId;
use super::tables::Tables;
use crate::covector::wrap;
use crate::cut::{cut_time, k0};
use crate::exp::{Class, Fam, classify, elliptic_covector};
use crate::group::{Point, Symmetry, homogeneous_norm};
use crate::{Covector, EngelError, prec};
use hitch_elliptic::{ellip_e_mc, ellip_k_mc};
use std::f64::consts::PI;

fn make_geodesic(
    w: W,
    mid: Option<W>,
    l: f64,
    target: Point,
    (iterations, starts): (usize, usize),
    mult: Multiplicity,
    stage: StageId,
) -> Geodesic {
    // Unit-time normalized (θ, ĉ, α̂) reaching q̂ in time T; q = δ_L q̂.
    let len = w[3] * l;
    let cov = Covector::new(wrap(w[0]), w[1] / len, w[2] / (len * len));
    let mid = mid.map(|m| Covector::new(wrap(m[0]), m[1] / len, m[2] / (len * len)));
    certify(cov, mid, len, target, (iterations, starts), mult, stage)
}

fn certify(
    cov: Covector,
    mid: Option<Covector>,
    len: f64,
    target: Point,
    (iterations, starts): (usize, usize),
    mult: Multiplicity,
    stage: StageId,
) -> Geodesic {
    let scale = homogeneous_norm(target);
    let midpoint = mid.unwrap_or_else(|| midpoint_of(cov, len));
    let residual = match mid_point_at(midpoint, len, len).ok_or(()) {
        Ok(q) if scale > 0.0 => {
            let s = [scale, scale, scale * scale, scale * scale * scale];
            (0..4)
                .map(|i| (q[i] - target[i]).abs() / s[i])
                .fold(0.0, f64::max)
        }
        Ok(q) => norm_inf(&q),
        Err(_) => f64::INFINITY,
    };
    let (class, km) = classify(cov);
    let tc = cut_time(cov);
    Geodesic {
        covector: cov,
        midpoint,
        length: len,
        target,
        arc: None,
        certificate: Certificate {
            residual,
            class,
            modulus: km.map(|x| x.0),
            cut_time: tc,
            t_over_tcut: if tc.is_finite() { len / tc } else { 0.0 },
            iterations,
            starts,
            multiplicity: mult,
            stage,
        },
    }
}

fn figure_eight(q: Point) -> Geodesic {
    let v = q[3];
    let (k, mc) = k0();
    let kk = ellip_k_mc(mc);
    let e = ellip_e_mc(mc);
    let sigma = (8.0 * e / (3.0 * v.abs())).cbrt();
    let len = 4.0 * kk / sigma;
    // Phase u₀ = 0: θ(0) = 0, c(0) = 2kσ (and ψ of it for v < 0).
    let cov = if v > 0.0 {
        Covector::new(0.0, 2.0 * k * sigma, sigma * sigma)
    } else {
        Covector::new(PI, 2.0 * k * sigma, -sigma * sigma)
    };
    let mut g = certify(
        cov,
        None,
        len,
        q,
        (0, 0),
        Multiplicity::Continuum,
        StageId::FigureEight,
    );
    // k = k₀ exactly: t_cut = 4K(k₀)/σ = ℓ (the numerical p_z meets 2K in a
    // double root there, so it is not recomputed).
    g.certificate.cut_time = len;
    g.certificate.t_over_tcut = 1.0;
    g
}

pub(super) fn validate(target: Point) -> Result<(), EngelError> {
    if target.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(EngelError::NonFiniteTarget { target })
    }
}

/// All minimizers to `target` (the body of [`super::solve_all_with`]).
pub(super) fn solve_all_with(
    tables: &Tables,
    target: Point,
    opts: &SolveOptions,
) -> Result<Vec<Geodesic>, EngelError> {
    validate(target)?;
    if target.iter().all(|&v| v == 0.0) {
        let g = Geodesic {
            covector: Covector::new(0.0, 0.0, 0.0),
            midpoint: Covector::new(0.0, 0.0, 0.0),
            length: 0.0,
            target,
            arc: None,
            certificate: Certificate {
                residual: 0.0,
                class: Class::C7,
                modulus: None,
                cut_time: f64::INFINITY,
                t_over_tcut: 0.0,
                iterations: 0,
                starts: 0,
                multiplicity: Multiplicity::Unique,
                stage: StageId::Origin,
            },
        };
        return Ok(vec![g]);
    }
    let (l, qh) = normalize(target).ok_or(EngelError::Scale { target })?;
    if qh[0] == 0.0 && qh[1] == 0.0 && qh[2] == 0.0 {
        return Ok(vec![figure_eight(target)]);
    }
    let (red, qr) = reduce(qh);
    let found = search(tables, qr, opts).map_err(|m| EngelError::NoConvergence {
        target,
        best_residual: m.best_residual,
        starts: m.starts,
        stages: m.stages,
    })?;
    // Maxwell partners: ε₁ at z = 0, ε₂ at x = 0, ε₃ at both.
    let xz = qh[0].abs() <= prec::MAXWELL_ZERO;
    let zz = qh[2].abs() <= prec::MAXWELL_ZERO;
    // Maxwell targets answered by a chart arc next to the abnormal lines:
    // the partners are other certified glued-stage arcs of the same length.
    if (xz || zz)
        && (found.arc.is_some() || found.glue.is_some())
        && let Some((_, rw)) = near_line_within(qr, 0.3)
    {
        let mut all: Vec<Geodesic> = Vec::new();
        for (_, sol) in glued::glued_solve_all(qr, rw) {
            let g = match sol {
                glued::Solution::Elliptic(fam, e, flip, w) => {
                    arc_geodesic((fam, e, flip), red, l, &found, Some(w), target)
                }
                glued::Solution::Glued(g, x, flip, w) => {
                    glued_geodesic(g, x, flip, red, l, (w, found.starts), target)
                }
            };
            if all.iter().all(|h| !same(h, &g)) {
                all.push(g);
            }
        }
        if !all.is_empty() {
            return Ok(finish_all(all));
        }
    }
    if let Some((fam, e, flip)) = found.arc {
        let main = arc_geodesic((fam, e, flip), red, l, &found, Some(found.w), target);
        let mut all = vec![main];
        if xz || zz {
            // The images in the chart: the phase τ ↦ 2K − τ (ε₁), −τ (ε₂),
            // τ + 2K (ε₃) in C1, −τ in C2 (`docs/math/engel.md#maxwell-strata`, up to the reduction
            // and the flip, which commute with them); each is kept only if
            // it reaches the target (same m_c, p: same cut ratio).
            let kk = ellip_k_mc(e[0].exp());
            let phases: &[f64] = match fam {
                Fam::C1 => &[2.0 * kk - e[1], -e[1], e[1] + 2.0 * kk],
                Fam::C2(_) => &[-e[1]],
            };
            for &tau in phases {
                let g = arc_geodesic(
                    (fam, [e[0], tau, e[2], e[3]], flip),
                    red,
                    l,
                    &found,
                    None,
                    target,
                );
                if g.certificate.residual <= prec::SOLVE_RESIDUAL
                    && all.iter().all(|h| !same(h, &g))
                {
                    all.push(g);
                }
            }
        }
        return Ok(finish_all(all));
    }
    if let Some((g, x, flip)) = found.glue {
        return Ok(vec![glued_geodesic(
            g,
            x,
            flip,
            red,
            l,
            (found.w, found.starts),
            target,
        )]);
    }
    let w = unreduce(red, found.w);
    // Lingering arcs (σℓ large): the midpoint state computed from the
    // initial covector carries the e^{σℓ/2} amplification; refine it on the
    // target instead.
    let mid = found
        .mid
        .or_else(|| {
            (found.w[2].abs() > 36.0)
                .then(|| line::refine_mid(found.w, qr))
                .flatten()
        })
        .map(|m| unreduce(red, m));
    let main = make_geodesic(
        w,
        mid,
        l,
        target,
        (found.iterations, found.starts),
        Multiplicity::Unique,
        found.stage,
    );
    let mut all = vec![main];
    if xz || zz {
        let mut syms = Vec::new();
        if zz {
            syms.push(Symmetry::Eps1);
        }
        if xz {
            syms.push(Symmetry::Eps2);
        }
        if xz && zz {
            syms.push(Symmetry::Eps3);
        }
        for s in syms {
            let cov = s.apply_covector(main.covector, main.length);
            // Polish the image on the exact target (x̂, ẑ are zero only to
            // MAXWELL_ZERO, and the image ends at the reflected point).
            let len = main.length;
            let wn = [cov.theta, cov.c * len, cov.alpha * len * len, len / l];
            let polished = lm(wn, qh, opts.max_iterations)
                .and_then(|p| {
                    // Full Newton steps while the residual falls (LM stops
                    // at ≈ 1e-10 where the Jacobian is nearly singular,
                    // next to the figure-eight points).
                    let (w, res, _) = newton_polish(p.w, qh, [1.0; 4], 8)?;
                    Some(Lm { w, res, ..p })
                })
                .filter(acceptable)
                .map(|p| {
                    make_geodesic(
                        p.w,
                        None,
                        l,
                        target,
                        (p.iterations, 1),
                        Multiplicity::Unique,
                        found.stage,
                    )
                })
                .filter(|g| g.certificate.residual <= prec::SOLVE_RESIDUAL);
            // Else (lingering arcs, where the covector chart amplifies its
            // rounding by e^{σℓ}) the image's midpoint state is the
            // answer's, reflected (ε₁: (θ, −c), ε₂: (−θ, c), ε₃: (−θ, −c)
            // at ℓ/2): exact up to the reflection of the end point.
            let g = polished.or_else(|| {
                let m = main.midpoint;
                let mid = match s {
                    Symmetry::Eps1 => Covector::new(m.theta, -m.c, m.alpha),
                    Symmetry::Eps2 => Covector::new(wrap(-m.theta), m.c, m.alpha),
                    _ => Covector::new(wrap(-m.theta), -m.c, m.alpha),
                };
                let g = certify(
                    cov,
                    Some(mid),
                    len,
                    target,
                    (0, 1),
                    Multiplicity::Unique,
                    found.stage,
                );
                (g.certificate.residual <= prec::SOLVE_RESIDUAL).then_some(g)
            });
            if let Some(g) = g
                && all.iter().all(|h| !same(h, &g))
            {
                all.push(g);
            }
        }
    }
    Ok(finish_all(all))
}

/// The multiplicity of a list of minimizers, sorted by length, then by
/// covector.
fn finish_all(mut all: Vec<Geodesic>) -> Vec<Geodesic> {
    let n = all.len();
    if n > 1 {
        for g in &mut all {
            g.certificate.multiplicity = Multiplicity::Finite(n);
        }
    }
    all.sort_by(|a, b| {
        a.length
            .total_cmp(&b.length)
            .then(a.covector.theta.total_cmp(&b.covector.theta))
            .then(a.covector.c.total_cmp(&b.covector.c))
    });
    all
}

/// The geodesic of an elliptic-chart arc ([`EArc`]) to the normalized,
/// reduced target, mapped back to `target` (dilation `l`, reduction
/// `red`, ψ if `flip`); its certificate is computed in the chart. The
/// initial covector is the search's start-chart point `w` (unreduced
/// inside), or, when `None` (the Maxwell images), the chart state at the
/// start phase τ − p.
fn arc_geodesic(
    (fam, e, flip): (Fam, W, bool),
    red: Red,
    l: f64,
    found: &Found,
    w: Option<W>,
    target: Point,
) -> Geodesic {
    let arc = EArc {
        fam: match fam {
            Fam::C1 => 0,
            Fam::C2(s) if s > 0.0 => 1,
            Fam::C2(_) => -1,
        },
        e,
        flip,
        red: red_code(red),
        scale: l,
        glue: None,
    };
    // The pendulum state at an elliptic phase: σ = e^{ln σ}/L, then the
    // flip and the reduction (which act on (θ, c, α) pointwise).
    let mc = e[0].exp();
    let sigma = e[3].exp() / l;
    let state_at = |phase: f64| {
        elliptic_covector(fam, mc, phase).map(|(th, c1, _)| {
            let m = [th, c1 * sigma, sigma * sigma, 0.0];
            let m = if flip {
                [m[0] + PI, m[1], -m[2], m[3]]
            } else {
                m
            };
            let m = unreduce(red, m);
            Covector::new(wrap(m[0]), m[1], m[2])
        })
    };
    let len = match fam {
        Fam::C1 => 2.0 * e[2] / e[3].exp(),
        Fam::C2(_) => 2.0 * (-e[0].exp_m1()).sqrt() * e[2] / e[3].exp(),
    } * l;
    // The initial covector: the search's start-chart point, or (images)
    // the state at the start phase τ − p.
    let covector = match w.map(|w| unreduce(red, w)) {
        Some(w) => {
            let len = w[3] * l;
            Covector::new(wrap(w[0]), w[1] / len, w[2] / (len * len))
        }
        None => state_at(e[1] - e[2]).unwrap_or(Covector::new(f64::NAN, f64::NAN, f64::NAN)),
    };
    let len = w.map_or(len, |w| w[3] * l);
    // The midpoint state: phase τ.
    let midpoint = state_at(e[1]).unwrap_or(covector);
    let pmax = match fam {
        Fam::C1 => crate::cut::p1_of_mc(mc),
        Fam::C2(_) => ellip_k_mc(mc),
    };
    let scale = homogeneous_norm(target);
    let sc = [scale, scale, scale * scale, scale * scale * scale];
    let residual = arc.point_at_fraction(1.0).map_or(f64::INFINITY, |q| {
        (0..4)
            .map(|i| (q[i] - target[i]).abs() / sc[i])
            .fold(0.0, f64::max)
    });
    Geodesic {
        covector,
        midpoint,
        length: len,
        target,
        arc: Some(arc),
        certificate: Certificate {
            residual,
            class: match fam {
                Fam::C1 => Class::C1,
                Fam::C2(_) => Class::C2,
            },
            modulus: Some((-e[0].exp_m1()).sqrt()),
            cut_time: len * pmax / e[2],
            t_over_tcut: e[2] / pmax,
            iterations: found.iterations,
            starts: found.starts,
            multiplicity: Multiplicity::Unique,
            stage: found.stage,
        },
    }
}

fn same(a: &Geodesic, b: &Geodesic) -> bool {
    let l = a.length.max(b.length);
    let d = (wrap(a.covector.theta - b.covector.theta)).abs()
        + (a.covector.c - b.covector.c).abs() * l
        + (a.covector.alpha - b.covector.alpha).abs() * l * l;
    d < prec::SAME_COVECTOR
}

/// The [`Geodesic`] of a glued answer to the normalized, reduced target
/// (dilation `l`, reduction `red`, ψ if `flip`), evaluated by the chart
/// (`glued_point_at`, `glued_state_at`) and certified there.
fn glued_geodesic(
    g: Glue,
    x: W,
    flip: bool,
    red: Red,
    l: f64,
    (w_found, starts): (W, usize),
    target: Point,
) -> Geodesic {
    let arc = EArc {
        fam: 0,
        e: x,
        flip,
        red: red_code(red),
        scale: l,
        glue: Some((g.first, g.same)),
    };
    let w = unreduce(red, w_found);
    let len = w[3] * l;
    let covector = Covector::new(wrap(w[0]), w[1] / len, w[2] / (len * len));
    let (th, cs) = glued_state_at(g, &x, 0.5);
    let sigma = x[3].exp() / l;
    let m = [th, cs * sigma, sigma * sigma, len];
    let m = if flip {
        [m[0] + PI, m[1], -m[2], m[3]]
    } else {
        m
    };
    let m = unreduce(red, m);
    let midpoint = Covector::new(wrap(m[0]), m[1], m[2]);
    let scale = homogeneous_norm(target);
    let sc = [scale, scale, scale * scale, scale * scale * scale];
    let residual = arc.point_at_fraction(1.0).map_or(f64::INFINITY, |q| {
        (0..4)
            .map(|i| (q[i] - target[i]).abs() / sc[i])
            .fold(0.0, f64::max)
    });
    let ratio = glued_ratio(g, &x);
    Geodesic {
        covector,
        midpoint,
        length: len,
        target,
        arc: Some(arc),
        certificate: Certificate {
            residual,
            class: if g.same { Class::C2 } else { Class::C1 },
            modulus: Some(1.0),
            cut_time: len / ratio,
            t_over_tcut: ratio,
            iterations: 0,
            starts,
            multiplicity: Multiplicity::Unique,
            stage: StageId::GluedChart,
        },
    }
}
