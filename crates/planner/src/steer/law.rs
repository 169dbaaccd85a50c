//! The control laws of the steering methods: segments of constant or
//! sinusoidal "model" controls `w(τ)`, mapped to trailer controls either by
//! the chart's rotation `u = R(β) w` or, through the chained form, by the
//! state feedback evaluated along the model trajectory.

use std::f64::consts::TAU;
use std::sync::Arc;

use hitch_trailer::ControlLaw;
use serde::{Deserialize, Serialize};

use super::chained::ChainedPath;

/// Shortest segment kept in a [`SteerLaw`].
pub(crate) const MIN_DURATION: f64 = 1e-11;

/// Model controls on `τ ∈ [0, duration]`:
/// `w₁ = c₁ + a sin(2πτ)`, `w₂ = c₂ + b cos(2πkτ)` (`a = b = 0`: constant).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wave {
    /// Constant part of `w₁`.
    pub c1: f64,
    /// Constant part of `w₂`.
    pub c2: f64,
    /// Amplitude of `sin(2πτ)` in `w₁`.
    pub a: f64,
    /// Amplitude of `cos(2πkτ)` in `w₂`.
    pub b: f64,
    /// Frequency ratio `k` of `w₂` (1 or 2).
    pub k: u32,
    /// Duration.
    pub duration: f64,
}

impl Wave {
    /// The constant control `(u₁, u₂)` for `duration`.
    pub fn constant(u1: f64, u2: f64, duration: f64) -> Self {
        Self {
            c1: u1,
            c2: u2,
            a: 0.0,
            b: 0.0,
            k: 1,
            duration,
        }
    }

    /// `(a sin 2πτ, b cos 2πkτ)` on `[0, 1]`.
    pub fn sine(a: f64, b: f64, k: u32) -> Self {
        Self {
            c1: 0.0,
            c2: 0.0,
            a,
            b,
            k,
            duration: 1.0,
        }
    }

    /// `w(τ)`.
    pub fn at(&self, tau: f64) -> (f64, f64) {
        if self.a == 0.0 && self.b == 0.0 {
            return (self.c1, self.c2);
        }
        (
            self.c1 + self.a * (TAU * tau).sin(),
            self.c2 + self.b * (TAU * f64::from(self.k) * tau).cos(),
        )
    }

    /// `true` for a constant wave.
    pub fn is_constant(&self) -> bool {
        self.a == 0.0 && self.b == 0.0
    }
}

/// How a segment's model controls become trailer controls.
#[derive(Debug, Clone)]
pub(crate) enum Map {
    /// `u = R(β) w` (the privileged chart's rotation; `β = 0` for none).
    Rotation(f64),
    /// The chained-form feedback along the precomputed model path.
    Chained(Arc<ChainedPath>),
}

/// One segment of a steering law.
#[derive(Debug, Clone)]
pub(crate) struct Segment {
    pub(crate) wave: Wave,
    pub(crate) map: Map,
}

impl Segment {
    fn control(&self, tau: f64) -> (f64, f64) {
        let w = self.wave.at(tau);
        match &self.map {
            Map::Rotation(beta) => {
                let (s, c) = beta.sin_cos();
                (c * w.0 - s * w.1, s * w.0 + c * w.1)
            }
            Map::Chained(p) => p.trailer_controls(tau, w),
        }
    }
}

/// The controls of a steering plan: segments applied one after the other
/// from `t = 0` (a [`ControlLaw`]; the simulator lands on every segment
/// end). Cheap to clone (the chained paths are shared).
#[derive(Debug, Clone, Default)]
pub struct SteerLaw {
    segments: Vec<Segment>,
    knots: Vec<f64>,
}

impl SteerLaw {
    /// Append a segment; segments shorter than [`MIN_DURATION`] are
    /// dropped (at unit speed they move the robot by less than it, and the
    /// simulator cannot resolve them late in a long law).
    pub(crate) fn push(&mut self, s: Segment) {
        if s.wave.duration.is_nan() || s.wave.duration <= MIN_DURATION {
            return;
        }
        if self.knots.is_empty() {
            self.knots.push(0.0);
        }
        let t = self.knots[self.knots.len() - 1] + s.wave.duration;
        self.knots.push(t);
        self.segments.push(s);
    }

    pub(crate) fn extend(&mut self, other: &SteerLaw) {
        for s in &other.segments {
            self.push(s.clone());
        }
    }

    /// The segment end times `0 = t₀ < t₁ < …` (empty for no segment).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The model controls of each segment.
    pub fn waves(&self) -> Vec<Wave> {
        self.segments.iter().map(|s| s.wave).collect()
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// `true` when there is no segment (the start is the goal).
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// The total duration.
    pub fn duration(&self) -> f64 {
        self.knots.last().copied().unwrap_or(0.0)
    }
}

impl ControlLaw for SteerLaw {
    fn segments(&self) -> usize {
        self.segments.len()
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        (self.knots[k], self.knots[k + 1])
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        self.segments[k].control(t - self.knots[k])
    }
}
