//! Control laws `t ↦ (u₁(t), u₂(t))`: sampled tables and closures.
//!
//! A control law is split into *segments* on which it is smooth. The
//! simulator integrates each segment separately and lands exactly on every
//! segment boundary, so switches of a piecewise-constant table cost no
//! accuracy.

use serde::{Deserialize, Serialize};

use crate::TrailerError;

/// A control law on a time interval, smooth on each of its segments.
pub trait ControlLaw {
    /// Number of segments (at least 1).
    fn segments(&self) -> usize;
    /// The time interval `[a, b]` of segment `k < segments()`; consecutive
    /// segments share their end points.
    fn segment(&self, k: usize) -> (f64, f64);
    /// The control `(u₁, u₂)` at time `t ∈ [a, b]` of segment `k`. At a
    /// boundary the segment index decides which side's value is used.
    fn control(&self, k: usize, t: f64) -> (f64, f64);

    /// The whole interval `[t₀, t₁]`.
    fn span(&self) -> (f64, f64) {
        let n = self.segments();
        (self.segment(0).0, self.segment(n.saturating_sub(1)).1)
    }

    /// The control at time `t` (the segment containing `t`, the later one at a
    /// boundary; clamped to the interval).
    fn at(&self, t: f64) -> (f64, f64) {
        let n = self.segments();
        let mut k = 0;
        while k + 1 < n && self.segment(k).1 <= t {
            k += 1;
        }
        let (a, b) = self.segment(k);
        self.control(k, t.clamp(a, b))
    }
}

impl<C: ControlLaw + ?Sized> ControlLaw for &C {
    fn segments(&self) -> usize {
        (**self).segments()
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        (**self).segment(k)
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        (**self).control(k, t)
    }
}

/// How a [`ControlTable`] is read between its knots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Interpolation {
    /// `u(t) = u_i` on `[t_i, t_{i+1})`; the last sample is not used.
    Constant,
    /// Linear interpolation between the samples.
    #[default]
    Linear,
}

/// A sampled control table `(t_i, u₁ᵢ, u₂ᵢ)`, `t` strictly increasing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlTable {
    t: Vec<f64>,
    u1: Vec<f64>,
    u2: Vec<f64>,
    interpolation: Interpolation,
}

impl ControlTable {
    /// A validated table.
    ///
    /// # Errors
    /// [`TrailerError::InvalidControlTable`] if the three columns differ in
    /// length, have fewer than 2 rows, contain non-finite values, or `t` is
    /// not strictly increasing.
    pub fn new(
        t: Vec<f64>,
        u1: Vec<f64>,
        u2: Vec<f64>,
        interpolation: Interpolation,
    ) -> Result<Self, TrailerError> {
        if u1.len() != t.len() || u2.len() != t.len() {
            return Err(TrailerError::InvalidControlTable {
                reason: "columns t, u1, u2 have different lengths",
                index: t.len().min(u1.len()).min(u2.len()),
            });
        }
        if t.len() < 2 {
            return Err(TrailerError::InvalidControlTable {
                reason: "need at least two rows",
                index: t.len(),
            });
        }
        for i in 0..t.len() {
            if !(t[i].is_finite() && u1[i].is_finite() && u2[i].is_finite()) {
                return Err(TrailerError::InvalidControlTable {
                    reason: "non-finite value",
                    index: i,
                });
            }
            if i > 0 && t[i] <= t[i - 1] {
                return Err(TrailerError::InvalidControlTable {
                    reason: "times must be strictly increasing",
                    index: i,
                });
            }
        }
        Ok(Self {
            t,
            u1,
            u2,
            interpolation,
        })
    }

    /// A piecewise-constant table from durations and values: `u = values[i]`
    /// during `durations[i]`, starting at `t = 0`.
    ///
    /// # Errors
    /// As [`ControlTable::new`]; also if a duration is not positive.
    pub fn piecewise_constant(
        durations: &[f64],
        values: &[(f64, f64)],
    ) -> Result<Self, TrailerError> {
        if durations.len() != values.len() || durations.is_empty() {
            return Err(TrailerError::InvalidControlTable {
                reason: "need as many durations as values, at least one",
                index: durations.len().min(values.len()),
            });
        }
        let mut t = vec![0.0];
        let mut u1 = Vec::with_capacity(values.len() + 1);
        let mut u2 = Vec::with_capacity(values.len() + 1);
        for (d, v) in durations.iter().zip(values) {
            t.push(t[t.len() - 1] + d);
            u1.push(v.0);
            u2.push(v.1);
        }
        // The last sample is not used by constant interpolation; repeat it.
        u1.push(u1[u1.len() - 1]);
        u2.push(u2[u2.len() - 1]);
        Self::new(t, u1, u2, Interpolation::Constant)
    }

    /// Knot times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }
    /// Samples of `u₁`.
    pub fn u1(&self) -> &[f64] {
        &self.u1
    }
    /// Samples of `u₂`.
    pub fn u2(&self) -> &[f64] {
        &self.u2
    }
    /// The interpolation rule.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
}

impl ControlLaw for ControlTable {
    fn segments(&self) -> usize {
        self.t.len() - 1
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        (self.t[k], self.t[k + 1])
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        match self.interpolation {
            Interpolation::Constant => (self.u1[k], self.u2[k]),
            Interpolation::Linear => {
                let s = (t - self.t[k]) / (self.t[k + 1] - self.t[k]);
                (
                    self.u1[k] + s * (self.u1[k + 1] - self.u1[k]),
                    self.u2[k] + s * (self.u2[k + 1] - self.u2[k]),
                )
            }
        }
    }
}

/// A control law given by a closure `t ↦ (u₁, u₂)` on `[t₀, t₁]`, with
/// optional interior break points where the closure may jump.
#[derive(Clone)]
pub struct ControlFn<F> {
    f: F,
    knots: Vec<f64>,
}

impl<F: Fn(f64) -> (f64, f64)> ControlFn<F> {
    /// The closure `f` on `[t0, t1]` (smooth on the whole interval).
    ///
    /// # Errors
    /// [`TrailerError::InvalidInput`] unless `t0, t1` are finite and
    /// `t1 ≥ t0`.
    pub fn new(t0: f64, t1: f64, f: F) -> Result<Self, TrailerError> {
        Self::with_breakpoints(t0, t1, &[], f)
    }

    /// The closure `f` on `[t0, t1]`, smooth between the sorted interior
    /// `breakpoints` (which the simulator lands on exactly).
    ///
    /// # Errors
    /// [`TrailerError::InvalidInput`] on non-finite or unsorted times.
    pub fn with_breakpoints(
        t0: f64,
        t1: f64,
        breakpoints: &[f64],
        f: F,
    ) -> Result<Self, TrailerError> {
        if !t0.is_finite() {
            return Err(TrailerError::InvalidInput {
                name: "t0",
                value: t0,
                reason: "must be finite",
            });
        }
        if !(t1.is_finite() && t1 >= t0) {
            return Err(TrailerError::InvalidInput {
                name: "t1",
                value: t1,
                reason: "must be finite and >= t0",
            });
        }
        let mut knots = vec![t0];
        for &b in breakpoints {
            if !(b.is_finite() && b > knots[knots.len() - 1] && b < t1) {
                return Err(TrailerError::InvalidInput {
                    name: "breakpoint",
                    value: b,
                    reason: "break points must be finite, increasing and inside (t0, t1)",
                });
            }
            knots.push(b);
        }
        knots.push(t1);
        Ok(Self { f, knots })
    }
}

impl<F: Fn(f64) -> (f64, f64)> ControlLaw for ControlFn<F> {
    fn segments(&self) -> usize {
        self.knots.len() - 1
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        (self.knots[k], self.knots[k + 1])
    }
    fn control(&self, _k: usize, t: f64) -> (f64, f64) {
        (self.f)(t)
    }
}

impl<F> std::fmt::Debug for ControlFn<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ControlFn")
            .field("knots", &self.knots)
            .finish_non_exhaustive()
    }
}

/// The time-reversed law `ũ(s) = −u(t₀ + t₁ − s)` on the same interval:
/// applied from the end point of `u`'s trajectory it retraces it back to
/// the start (the system is driftless).
#[derive(Debug, Clone)]
pub struct Reversed<C>(pub C);

impl<C: ControlLaw> ControlLaw for Reversed<C> {
    fn segments(&self) -> usize {
        self.0.segments()
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        let n = self.0.segments();
        let (t0, t1) = self.0.span();
        let (a, b) = self.0.segment(n - 1 - k);
        (t0 + t1 - b, t0 + t1 - a)
    }
    fn control(&self, k: usize, s: f64) -> (f64, f64) {
        let n = self.0.segments();
        let (t0, t1) = self.0.span();
        let (u1, u2) = self.0.control(n - 1 - k, t0 + t1 - s);
        (-u1, -u2)
    }
}

/// The law `(μ u₁, u₂)`: the controls of the dilated system `δ_μ`.
#[derive(Debug, Clone)]
pub struct Dilated<C> {
    /// The original law.
    pub inner: C,
    /// The dilation factor `μ`.
    pub mu: f64,
}

impl<C: ControlLaw> ControlLaw for Dilated<C> {
    fn segments(&self) -> usize {
        self.inner.segments()
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        self.inner.segment(k)
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        let (u1, u2) = self.inner.control(k, t);
        (self.mu * u1, u2)
    }
}

/// The weighted length `∫ √(u₁² + α² u₂²) dt` of a control law (the paper's
/// functional (intsub2); `α = 1` is the sub-Riemannian length (intsub)).
///
/// Computed by 5-point Gauss–Legendre on 32 equal pieces of every segment:
/// exact for piecewise-constant tables, and accurate to about `1e-14`
/// relative for smooth laws whose speed does not vanish.
///
/// # Errors
/// [`TrailerError::InvalidInput`] unless `α` is finite and `≥ 0`.
pub fn weighted_length<C: ControlLaw + ?Sized>(
    controls: &C,
    alpha: f64,
) -> Result<f64, TrailerError> {
    if !(alpha.is_finite() && alpha >= 0.0) {
        return Err(TrailerError::InvalidInput {
            name: "alpha",
            value: alpha,
            reason: "must be finite and >= 0",
        });
    }
    const X: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683,
        0.0,
        0.538_469_310_105_683,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.236_926_885_056_189_1,
        0.478_628_670_499_366_5,
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
    ];
    const PIECES: usize = 32;
    let mut total = 0.0;
    for k in 0..controls.segments() {
        let (a, b) = controls.segment(k);
        let h = (b - a) / PIECES as f64;
        for p in 0..PIECES {
            let mid = a + (p as f64 + 0.5) * h;
            for (x, w) in X.iter().zip(W) {
                let t = mid + 0.5 * h * x;
                let (u1, u2) = controls.control(k, t);
                total += 0.5 * h * w * (u1 * u1 + alpha * alpha * u2 * u2).sqrt();
            }
        }
    }
    Ok(total)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_validation() {
        assert!(ControlTable::new(vec![0.0], vec![1.0], vec![1.0], Interpolation::Linear).is_err());
        assert!(
            ControlTable::new(
                vec![0.0, 0.0],
                vec![1.0, 1.0],
                vec![1.0, 1.0],
                Interpolation::Linear
            )
            .is_err()
        );
        assert!(
            ControlTable::new(
                vec![0.0, 1.0],
                vec![1.0],
                vec![1.0, 1.0],
                Interpolation::Linear
            )
            .is_err()
        );
        assert!(
            ControlTable::new(
                vec![0.0, 1.0],
                vec![1.0, f64::NAN],
                vec![1.0, 1.0],
                Interpolation::Linear
            )
            .is_err()
        );
        assert!(ControlFn::new(1.0, 0.0, |_| (0.0, 0.0)).is_err());
        assert!(ControlFn::with_breakpoints(0.0, 1.0, &[0.5, 0.4], |_| (0.0, 0.0)).is_err());
    }

    #[test]
    fn table_reads_and_reverses() {
        let c = ControlTable::new(
            vec![0.0, 1.0, 3.0],
            vec![1.0, 3.0, 5.0],
            vec![0.0, -2.0, 2.0],
            Interpolation::Linear,
        )
        .unwrap();
        assert_eq!(c.at(0.5), (2.0, -1.0));
        assert_eq!(c.at(2.0), (4.0, 0.0));
        let k = ControlTable::new(
            vec![0.0, 1.0, 3.0],
            vec![1.0, 3.0, 5.0],
            vec![0.0, -2.0, 2.0],
            Interpolation::Constant,
        )
        .unwrap();
        assert_eq!(k.at(0.999), (1.0, 0.0));
        assert_eq!(k.at(1.0), (3.0, -2.0));
        let r = Reversed(&k);
        assert_eq!(r.segment(0), (0.0, 2.0));
        assert_eq!(r.control(0, 0.5), (-3.0, 2.0));
        assert_eq!(r.control(1, 2.5), (-1.0, -0.0));
    }

    #[test]
    fn weighted_length_of_table_is_exact() {
        let k = ControlTable::piecewise_constant(&[1.0, 2.0], &[(3.0, 4.0), (0.0, 1.0)]).unwrap();
        let l = weighted_length(&k, 1.0).unwrap();
        assert!((l - (5.0 + 2.0)).abs() < 1e-13);
        let l2 = weighted_length(&k, 2.0).unwrap();
        assert!((l2 - (73f64.sqrt() + 4.0)).abs() < 1e-13);
    }
}
