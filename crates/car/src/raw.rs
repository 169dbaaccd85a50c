//! Candidate paths in the normalized frame (start at the origin, R = 1):
//! steering letters and signed lengths, before conversion to a [`Path`].

use crate::error::Error;
use crate::path::{Goal, MAX_SEGMENTS, Model, Path, Steer, end_normalized, verify};
use crate::pose::Pose;
use crate::prec::SIGN_TOL;

/// A normalized candidate: `n` segments with signed lengths in units of R.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Raw {
    pub steer: [Steer; MAX_SEGMENTS],
    pub lens: [f64; MAX_SEGMENTS],
    pub n: u8,
    pub total: f64,
}

impl Raw {
    pub(crate) const NONE: Raw = Raw {
        steer: [Steer::Straight; MAX_SEGMENTS],
        lens: [0.0; MAX_SEGMENTS],
        n: 0,
        total: 0.0,
    };

    #[inline]
    pub(crate) fn new(steer: &[Steer], lens: &[f64]) -> Raw {
        let mut r = Raw::NONE;
        let n = steer.len().min(lens.len()).min(MAX_SEGMENTS);
        r.steer[..n].copy_from_slice(&steer[..n]);
        r.lens[..n].copy_from_slice(&lens[..n]);
        r.n = n as u8;
        r.total = lens[..n].iter().map(|l| l.abs()).sum();
        r
    }

    #[inline]
    pub(crate) fn steer(&self) -> &[Steer] {
        &self.steer[..self.n as usize]
    }

    #[inline]
    pub(crate) fn lens(&self) -> &[f64] {
        &self.lens[..self.n as usize]
    }

    /// Mirror in the x axis: left ↔ right, lengths unchanged.
    #[inline]
    pub(crate) fn mirrored(mut self) -> Raw {
        for s in &mut self.steer {
            *s = s.mirrored();
        }
        self
    }

    #[inline]
    pub(crate) fn verify(&self, goal: &Goal) -> bool {
        self.total.is_finite() && verify(self.steer(), self.lens(), goal)
    }

    /// Position-only check (Markov's problem).
    #[inline]
    pub(crate) fn verify_point(&self, x: f64, y: f64) -> bool {
        if !self.total.is_finite() {
            return false;
        }
        let e = end_normalized(self.steer(), self.lens());
        let tol = crate::prec::END_TOL * (1.0 + self.total);
        (e.x - x).abs() <= tol && (e.y - y).abs() <= tol
    }

    /// Forward length, reverse length and cusps (zero-length segments are
    /// skipped).
    pub(crate) fn gear_stats(&self) -> (f64, f64, usize) {
        let (mut f, mut r, mut cusps) = (0.0, 0.0, 0);
        let mut last: Option<bool> = None;
        for &l in self.lens() {
            let forward = if l > 0.0 {
                f += l;
                true
            } else if l < 0.0 {
                r -= l;
                false
            } else {
                continue;
            };
            if last.is_some_and(|g| g != forward) {
                cusps += 1;
            }
            last = Some(forward);
        }
        (f, r, cusps)
    }

    /// The path in physical units; [`Error::LengthOverflow`] if a length times
    /// the radius overflows.
    pub(crate) fn to_path(self, start: Pose, radius: f64, model: Model) -> Result<Path, Error> {
        let p = Path::from_signed(start, radius, model, self.steer(), self.lens());
        if p.length().is_finite() {
            Ok(p)
        } else {
            Err(Error::LengthOverflow {
                normalized_length: self.total,
                radius,
            })
        }
    }
}

/// A fixed-capacity list of raw candidates.
pub(crate) struct RawList<const N: usize> {
    pub items: [Raw; N],
    pub len: usize,
}

impl<const N: usize> RawList<N> {
    #[inline]
    pub(crate) fn new() -> Self {
        RawList {
            items: [Raw::NONE; N],
            len: 0,
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, r: Raw) {
        if self.len < N && r.total.is_finite() {
            self.items[self.len] = r;
            self.len += 1;
        }
    }

    #[inline]
    pub(crate) fn as_slice(&self) -> &[Raw] {
        &self.items[..self.len]
    }

    /// The candidate of least `key` that passes `ok`, checking candidates in
    /// increasing order of key (usually only the first is integrated).
    #[inline]
    pub(crate) fn best_by(
        &mut self,
        key: impl Fn(&Raw) -> f64,
        ok: impl Fn(&Raw) -> bool,
    ) -> Option<Raw> {
        let mut tried = [false; N];
        loop {
            let mut best: Option<(usize, f64)> = None;
            for (i, r) in self.items[..self.len].iter().enumerate() {
                if tried[i] {
                    continue;
                }
                let k = key(r);
                if best.is_none_or(|(_, bk)| k < bk) {
                    best = Some((i, k));
                }
            }
            let (i, _) = best?;
            tried[i] = true;
            if ok(&self.items[i]) {
                return Some(self.items[i]);
            }
        }
    }
}

/// `a ≥ 0` up to [`SIGN_TOL`]; tiny negatives become `0`.
#[inline]
pub(crate) fn nonneg(a: f64) -> Option<f64> {
    if a >= 0.0 {
        Some(a)
    } else if a >= -SIGN_TOL {
        Some(0.0)
    } else {
        None
    }
}

/// `a ≤ 0` up to [`SIGN_TOL`]; tiny positives become `0`.
#[inline]
pub(crate) fn nonpos(a: f64) -> Option<f64> {
    nonneg(-a).map(|b| -b)
}

/// Polar coordinates `(r, φ)` of `(x, y)`.
#[inline]
pub(crate) fn polar(x: f64, y: f64) -> (f64, f64) {
    (fast_hypot(x, y), y.atan2(x))
}

/// `√(x² + y²)`: the plain formula where it neither overflows nor
/// underflows (error ≤ 1 ulp), `f64::hypot` elsewhere.
#[inline]
pub(crate) fn fast_hypot(x: f64, y: f64) -> f64 {
    let s = x * x + y * y;
    if s > 1e-290 && s < 1e290 {
        s.sqrt()
    } else {
        x.hypot(y)
    }
}

/// `√(a² − b²)` for `a ≥ b > 0`, computed as `√(a − b)·√(a + b)` (no
/// overflow for huge `a`, no cancellation). `a` below `b` by less than
/// [`crate::prec::FEAS_TOL`] (relative) gives `0`; further below, `None`.
#[inline]
pub(crate) fn sqrt_diff_sq(a: f64, b: f64) -> Option<f64> {
    if a > b {
        Some((a - b).sqrt() * (a + b).sqrt())
    } else if a >= b * (1.0 - crate::prec::FEAS_TOL) {
        Some(0.0)
    } else {
        None
    }
}
