//! Dormand–Prince 5(4) with error control and Hairer's 4th-order dense
//! output, on slices of any dimension.
//!
//! Own implementation instead of `ode_solvers`: the simulator must stop
//! exactly at every control switch and at the end time, keep the dense
//! output of every step for `pose_at(t)`, carry a state of run-time
//! dimension for the variational equations, and report errors as values.
//! The coefficients are those of Dormand & Prince (1980) and of Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, §II.6 (`dopri5.f`).

#![allow(clippy::excessive_precision)]
// Index loops over the stage vectors read like the Butcher tableau.
#![allow(clippy::needless_range_loop)]

use crate::TrailerError;
use crate::prec::DEADLINE_CHECK_STEPS;
use hitch_core::Deadline;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Tolerances and budget of one integration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct OdeOptions {
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
    /// The caller's time limit ([`crate::SimOptions::deadline`]).
    pub deadline: Deadline,
}

/// Dense output of accepted steps: step `k` covers `[t[k], t[k] + h[k]]`
/// and keeps the 5 coefficient vectors `r1..r5` (each of length `n`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Dense {
    pub n: usize,
    pub t: Vec<f64>,
    pub h: Vec<f64>,
    pub coef: Vec<f64>,
}

impl Dense {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            ..Self::default()
        }
    }

    /// Evaluate component range `0..out.len()` of step `k` at time `t`.
    pub(crate) fn eval_step(&self, k: usize, t: f64, out: &mut [f64]) {
        let n = self.n;
        let th = (t - self.t[k]) / self.h[k];
        let th1 = 1.0 - th;
        let c = &self.coef[5 * n * k..5 * n * (k + 1)];
        for (i, o) in out.iter_mut().enumerate() {
            *o = c[i]
                + th * (c[n + i] + th1 * (c[2 * n + i] + th * (c[3 * n + i] + th1 * c[4 * n + i])));
        }
    }

    /// Index of the step containing `t` (clamped to the stored steps).
    pub(crate) fn locate(&self, t: f64) -> usize {
        // Largest k with t[k] <= t.
        let k = self.t.partition_point(|&tk| tk <= t);
        k.saturating_sub(1).min(self.t.len().saturating_sub(1))
    }
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct OdeStats {
    pub accepted: usize,
    pub rejected: usize,
    pub evals: usize,
}

/// Work buffers, reused across segments.
pub(crate) struct Work {
    n: usize,
    k: [Vec<f64>; 7],
    ytmp: Vec<f64>,
    ynew: Vec<f64>,
    have_k1: bool,
}

impl Work {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            k: std::array::from_fn(|_| vec![0.0; n]),
            ytmp: vec![0.0; n],
            ynew: vec![0.0; n],
            have_k1: false,
        }
    }
}

fn rms_scaled(v: &[f64], y: &[f64], o: &OdeOptions) -> f64 {
    let mut s = 0.0;
    for (vi, yi) in v.iter().zip(y) {
        let sc = o.atol + o.rtol * yi.abs();
        s += (vi / sc) * (vi / sc);
    }
    (s / v.len() as f64).sqrt()
}

/// Hairer's starting step size.
fn initial_step<F>(
    f: &mut F,
    t: f64,
    y: &[f64],
    span: f64,
    o: &OdeOptions,
    w: &mut Work,
) -> Result<f64, TrailerError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), TrailerError>,
{
    let n = w.n;
    let d0 = rms_scaled(y, y, o);
    let d1 = rms_scaled(&w.k[0], y, o);
    let mut h0 = if d0 < 1e-10 || d1 < 1e-10 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(span);
    for i in 0..n {
        w.ytmp[i] = y[i] + h0 * w.k[0][i];
    }
    let (head, tail) = w.k.split_at_mut(1);
    f(t + h0, &w.ytmp, &mut tail[0])?;
    let mut diff = vec![0.0; n];
    for i in 0..n {
        diff[i] = tail[0][i] - head[0][i];
    }
    let d2 = rms_scaled(&diff, y, o) / h0;
    let m = d1.max(d2);
    let h1 = if m <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / m).powf(0.2)
    };
    Ok((100.0 * h0).min(h1).min(span))
}

/// Integrate `y' = f(t, y)` from `t0` to `t1 > t0` in place, landing
/// exactly on `t1`. `h` is the proposed first step (0: choose one) and is
/// updated to the proposal for a following segment. Every accepted step is
/// appended to `dense` (if given) and reported to `on_step(t_old, h)`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate<F, S>(
    f: &mut F,
    t0: f64,
    t1: f64,
    y: &mut [f64],
    h: &mut f64,
    o: &OdeOptions,
    w: &mut Work,
    mut dense: Option<&mut Dense>,
    stats: &mut OdeStats,
    mut on_step: S,
) -> Result<(), TrailerError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), TrailerError>,
    S: FnMut(&Dense, usize) -> Result<bool, TrailerError>,
{
    let n = w.n;
    debug_assert_eq!(y.len(), n);
    if t1 <= t0 {
        return Ok(());
    }
    let span = t1 - t0;
    let mut t = t0;
    // A control switch changes f: the FSAL stage of the previous segment is
    // not valid here, so always re-evaluate.
    f(t, y, &mut w.k[0])?;
    stats.evals += 1;
    w.have_k1 = true;
    if !(h.is_finite() && *h > 0.0) {
        *h = initial_step(f, t, y, span, o, w)?;
        stats.evals += 1;
    }
    let mut hh = h.min(span);
    let mut last_rejected = false;
    loop {
        let tried = stats.accepted + stats.rejected;
        if tried > 0 && tried.is_multiple_of(DEADLINE_CHECK_STEPS) && o.deadline.expired() {
            return Err(TrailerError::TimeLimit {
                t,
                steps: stats.accepted,
            });
        }
        if tried >= o.max_steps {
            return Err(TrailerError::IntegrationFailed {
                t,
                h: hh,
                steps: stats.accepted,
                reason: "step budget exhausted",
            });
        }
        let last = t + hh >= t1 - 1e-14 * span.max(t1.abs());
        let hprop = hh;
        if last {
            hh = t1 - t;
        } else if hh <= 1e-15 * t.abs().max(1.0) {
            return Err(TrailerError::IntegrationFailed {
                t,
                h: hh,
                steps: stats.accepted,
                reason: "step size underflow",
            });
        }
        let [k1, k2, k3, k4, k5, k6, k7] = &mut w.k;
        let yt = &mut w.ytmp;
        for i in 0..n {
            yt[i] = y[i] + hh * A21 * k1[i];
        }
        f(t + C2 * hh, yt, k2)?;
        for i in 0..n {
            yt[i] = y[i] + hh * (A31 * k1[i] + A32 * k2[i]);
        }
        f(t + C3 * hh, yt, k3)?;
        for i in 0..n {
            yt[i] = y[i] + hh * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        f(t + C4 * hh, yt, k4)?;
        for i in 0..n {
            yt[i] = y[i] + hh * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        f(t + C5 * hh, yt, k5)?;
        for i in 0..n {
            yt[i] =
                y[i] + hh * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        let tn = if last { t1 } else { t + hh };
        f(tn, yt, k6)?;
        let yn = &mut w.ynew;
        for i in 0..n {
            yn[i] =
                y[i] + hh * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        f(tn, yn, k7)?;
        stats.evals += 6;
        let mut err = 0.0;
        for i in 0..n {
            let e =
                hh * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sc = o.atol + o.rtol * y[i].abs().max(yn[i].abs());
            err += (e / sc) * (e / sc);
        }
        let err = (err / n as f64).sqrt();
        if !err.is_finite() {
            // Treat as a failed step and shrink hard.
            stats.rejected += 1;
            hh *= 0.1;
            last_rejected = true;
            continue;
        }
        let fac = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        if err <= 1.0 {
            stats.accepted += 1;
            if let Some(d) = dense.as_deref_mut() {
                d.t.push(t);
                d.h.push(hh);
                let base = d.coef.len();
                d.coef.resize(base + 5 * n, 0.0);
                let c = &mut d.coef[base..];
                for i in 0..n {
                    let dy = yn[i] - y[i];
                    let bspl = hh * k1[i] - dy;
                    c[i] = y[i];
                    c[n + i] = dy;
                    c[2 * n + i] = bspl;
                    c[3 * n + i] = dy - hh * k7[i] - bspl;
                    c[4 * n + i] = hh
                        * (D1 * k1[i]
                            + D3 * k3[i]
                            + D4 * k4[i]
                            + D5 * k5[i]
                            + D6 * k6[i]
                            + D7 * k7[i]);
                }
            }
            y.copy_from_slice(yn);
            std::mem::swap(k1, k7);
            let hnext = if last_rejected {
                hh * fac.min(1.0)
            } else {
                hh * fac
            };
            last_rejected = false;
            if let Some(d) = dense.as_deref() {
                let stop = on_step(d, d.t.len() - 1)?;
                if stop {
                    *h = hnext;
                    return Ok(());
                }
            }
            if last {
                // A step clipped to land on t1 says little about the scale:
                // hand the unclipped proposal to the next segment.
                *h = if hh < hprop { hprop } else { hnext };
                return Ok(());
            }
            t = tn;
            hh = hnext;
        } else {
            stats.rejected += 1;
            last_rejected = true;
            hh *= fac.min(1.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(
        f: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), TrailerError>,
        y0: &[f64],
        t1: f64,
        tol: f64,
    ) -> (Vec<f64>, Dense, OdeStats) {
        let o = OdeOptions {
            rtol: tol,
            atol: tol,
            max_steps: 1_000_000,
            deadline: Deadline::none(),
        };
        let mut w = Work::new(y0.len());
        let mut y = y0.to_vec();
        let mut d = Dense::new(y0.len());
        let mut st = OdeStats::default();
        let mut h = 0.0;
        integrate(
            f,
            0.0,
            t1,
            &mut y,
            &mut h,
            &o,
            &mut w,
            Some(&mut d),
            &mut st,
            |_, _| Ok(false),
        )
        .unwrap();
        (y, d, st)
    }

    #[test]
    fn tiny_and_huge_segments() {
        let mut f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[0];
            Ok(())
        };
        let o = OdeOptions {
            rtol: 1e-12,
            atol: 1e-12,
            max_steps: 100,
            deadline: Deadline::none(),
        };
        let mut w = Work::new(1);
        let mut st = OdeStats::default();
        let (mut y, mut h) = ([1.0], 0.0);
        integrate(
            &mut f,
            0.0,
            1e-300,
            &mut y,
            &mut h,
            &o,
            &mut w,
            None,
            &mut st,
            |_, _| Ok(false),
        )
        .unwrap();
        assert!((y[0] - 1.0).abs() < 1e-15);
        let r = integrate(
            &mut f,
            0.0,
            1e6,
            &mut y,
            &mut h,
            &o,
            &mut w,
            None,
            &mut st,
            |_, _| Ok(false),
        );
        assert!(matches!(r, Err(TrailerError::IntegrationFailed { .. })));
    }

    #[test]
    fn harmonic_oscillator_to_tolerance() {
        let mut f = |_t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
            Ok(())
        };
        let (y, d, _) = run(&mut f, &[1.0, 0.0], 10.0, 1e-12);
        assert!((y[0] - 10f64.cos()).abs() < 1e-10, "{}", y[0] - 10f64.cos());
        assert!((y[1] + 10f64.sin()).abs() < 1e-10);
        // Dense output between the nodes.
        let mut out = [0.0; 2];
        for j in 0..100 {
            let t = 0.1 * j as f64 + 0.037;
            let k = d.locate(t);
            d.eval_step(k, t, &mut out);
            assert!(
                (out[0] - t.cos()).abs() < 1e-10,
                "t={t} {}",
                out[0] - t.cos()
            );
        }
    }

    #[test]
    fn fifth_order_convergence_at_fixed_tolerance_ratio() {
        // Error must fall roughly like tol (tolerance proportionality).
        let mut f = |t: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[0] * t.cos();
            Ok(())
        };
        let exact = (5f64).sin().exp();
        let (a, _, sa) = run(&mut f, &[1.0], 5.0, 1e-8);
        let (b, _, sb) = run(&mut f, &[1.0], 5.0, 1e-11);
        assert!((a[0] - exact).abs() < 1e-6);
        assert!((b[0] - exact).abs() < 1e-9);
        // 1000x tighter tolerance costs about 1000^(1/5) ≈ 4x the steps.
        let ratio = sb.accepted as f64 / sa.accepted as f64;
        assert!(ratio > 2.5 && ratio < 6.0, "ratio {ratio}");
    }
}
