//! Trajectories a controller can follow: a path sampled at a fixed
//! arc-length spacing, with curvature and gear per sample, and a speed
//! profile under user limits.
//!
//! Every vehicle crate of hitch produces a [`Trajectory`] from its own path
//! type (`hitch_car::Path::resample`, the trailer plans of `hitch-planner`
//! and `hitch-motion`); this module holds what they share: the sampling
//! grid, the gears as a driver feels them, and the time parametrization.
//!
//! ## Conventions
//!
//! * `s` is the arc length of the vehicle's reference point (the rear-axle
//!   midpoint of a car, the robot's reference point of a robot with a
//!   trailer), in the units of the poses (metres), counted without sign:
//!   reversing adds to `s`.
//! * Samples lie at `s = 0, ds, 2 ds, …`; every *breakpoint* (the end of a
//!   smooth stretch of the path: a segment end, a cusp) is sampled twice
//!   at the same `s`, once with the values before it and once with the
//!   values after it, so the spacing is exactly `ds` except next to the
//!   breakpoints listed in [`Trajectory::breakpoints`]. The first and the
//!   last sample are the exact ends of the path.
//! * `gear` is `+1` (forward) or `−1` (reverse). A stretch of one gear
//!   shorter than [`MIN_RUN`] between two of the other (a rounding
//!   remnant, e.g. a `4e-15 m` reverse piece at a goal) is not a motion a
//!   driver would feel: it takes its neighbours' gear and makes no cusp.
//! * `kappa` (`κ`, 1/m) is the *steering* curvature `dθ/dσ` along the
//!   signed arc length `σ` (`dσ = gear · ds`), so that `θ̇ = v κ` with the
//!   signed speed `v`: a car turning left has `κ = +1/R` driving forward or
//!   backward. Where the reference point stops while the heading turns (a
//!   trailer robot at a cusp of its path) `κ` is infinite.
//! * `delta` (`δ`, rad) is the steering angle of a steered vehicle of
//!   wheelbase `L`, `δ = atan(L κ)`, once the producer has called
//!   [`Trajectory::set_wheelbase`] (`None` otherwise);
//!   [`Trajectory::time_parametrize_steered`] bounds its rate `|dδ/dt|`.
//! * After [`Trajectory::time_parametrize`], `t` (s) is the time,
//!   `v` (m/s) the signed speed (`gear · |v|`) and `a` (m/s²) the signed
//!   acceleration `dv/dt` on the interval from this sample to the next
//!   (constant acceleration in `s` between samples: `v²` is linear in
//!   `s`). The vehicle stops at every cusp and at both ends.
//!
//! ```
//! use hitch_core::trajectory::{Limits, Point, Stretch, Trajectory};
//! // A straight 1 m forward, then 0.5 m reverse: one cusp at s = 1.
//! let stretches = [Stretch { length: 1.0, gear: 1 }, Stretch { length: 0.5, gear: -1 }];
//! let mut tr = Trajectory::build(&stretches, 0.25, |k, l| {
//!     let x = if k == 0 { l } else { 1.0 - l };
//!     Ok::<_, std::convert::Infallible>(Point::new(x, 0.0, 0.0, 0.0))
//! })
//! .unwrap();
//! assert_eq!(tr.cusps().len(), 1);
//! let s: Vec<f64> = tr.samples().iter().map(|p| p.s).collect();
//! assert_eq!(s, [0.0, 0.25, 0.5, 0.75, 1.0, 1.0, 1.25, 1.5]);
//! tr.time_parametrize(&Limits::default()).unwrap();
//! assert!(tr.samples().iter().all(|p| p.v.abs() <= 1.0));
//! assert_eq!(tr.samples()[4].v, 0.0); // stopped at the cusp
//! ```

use serde::{Serialize, Serializer};
use thiserror::Error;

/// A gear run shorter than this (metres) is not a motion: it takes the gear
/// of its neighbours and makes no cusp.
pub const MIN_RUN: f64 = 1e-9;

/// The most samples one trajectory may have.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Relative slack of the limit checks (floating-point rounding only).
const SLACK: f64 = 1e-9;

/// Errors of the trajectory functions.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TrajectoryError {
    /// A parameter is out of range.
    #[error("{name} = {value}: {reason}")]
    InvalidInput {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is refused.
        reason: &'static str,
    },
    /// `length / ds` exceeds [`MAX_SAMPLES`].
    #[error("length {length} at spacing ds = {ds} needs more than {max} samples")]
    TooManySamples {
        /// Total arc length.
        length: f64,
        /// The spacing asked for.
        ds: f64,
        /// [`MAX_SAMPLES`].
        max: usize,
    },
    /// The vehicle's own evaluation failed (e.g. a trailer simulation).
    #[error("evaluating the path at s = {s}: {reason}")]
    Evaluation {
        /// Where.
        s: f64,
        /// The producer's error, as text.
        reason: String,
    },
}

fn num<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else if v.is_nan() {
        s.serialize_str("nan")
    } else if *v > 0.0 {
        s.serialize_str("inf")
    } else {
        s.serialize_str("-inf")
    }
}

/// The trailer's part of a sample: the joint angle and the pose of the
/// trailer's axle midpoint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrailerSample {
    /// Joint angle `φ` (rad), trailer heading `θ + φ`.
    #[serde(serialize_with = "num")]
    pub phi: f64,
    /// x of the trailer's axle midpoint (m).
    #[serde(serialize_with = "num")]
    pub x: f64,
    /// y of the trailer's axle midpoint (m).
    #[serde(serialize_with = "num")]
    pub y: f64,
    /// Trailer heading `θ + φ` (rad).
    #[serde(serialize_with = "num")]
    pub theta: f64,
}

/// What a vehicle crate computes at one arc length: the pose, the
/// curvature and, for a trailer, the trailer's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading θ (rad).
    pub theta: f64,
    /// Steering curvature κ (1/m), module docs.
    pub kappa: f64,
    /// The trailer, if any.
    pub trailer: Option<TrailerSample>,
}

impl Point {
    /// A point without trailer.
    pub fn new(x: f64, y: f64, theta: f64, kappa: f64) -> Point {
        Point {
            x,
            y,
            theta,
            kappa,
            trailer: None,
        }
    }
}

/// One sample of a [`Trajectory`] (units and conventions: module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Arc length of the reference point from the start (m).
    #[serde(serialize_with = "num")]
    pub s: f64,
    /// x (m).
    #[serde(serialize_with = "num")]
    pub x: f64,
    /// y (m).
    #[serde(serialize_with = "num")]
    pub y: f64,
    /// Heading θ (rad).
    #[serde(serialize_with = "num")]
    pub theta: f64,
    /// Steering curvature κ (1/m).
    #[serde(serialize_with = "num")]
    pub kappa: f64,
    /// `+1` forward, `−1` reverse.
    pub gear: i8,
    /// Time (s); `0` before [`Trajectory::time_parametrize`].
    #[serde(serialize_with = "num")]
    pub t: f64,
    /// Signed speed `gear · |v|` (m/s).
    #[serde(serialize_with = "num")]
    pub v: f64,
    /// Signed acceleration `dv/dt` towards the next sample (m/s²).
    #[serde(serialize_with = "num")]
    pub a: f64,
    /// The trailer, for a robot with a trailer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trailer: Option<TrailerSample>,
    /// Steering angle `δ = atan(L κ)` (rad) of a steered vehicle of
    /// wheelbase `L` (set by [`Trajectory::set_wheelbase`]), else `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delta: Option<f64>,
}

/// One smooth stretch of a path, for [`Trajectory::build`]: its arc length
/// and gear (`±1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stretch {
    /// Arc length of the reference point (m), `≥ 0`.
    pub length: f64,
    /// `+1` forward, `−1` reverse.
    pub gear: i8,
}

/// The user's limits of the time parametrization. `Default`: 1 m/s
/// forward and reverse, 1 m/s², no lateral, steering-rate or yaw-rate
/// limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// Largest forward speed (m/s), finite and `> 0`.
    pub v_forward: f64,
    /// Largest reverse speed (m/s), finite and `> 0`.
    pub v_reverse: f64,
    /// Largest `|a|` (m/s²), finite and `> 0`.
    pub a_max: f64,
    /// Largest lateral acceleration `v² |κ|` (m/s²), `> 0`, may be infinite.
    #[serde(serialize_with = "num")]
    pub a_lateral: f64,
    /// Largest steering rate `|dκ/dt|` (1/(m·s)) of a steered vehicle, `> 0`,
    /// may be infinite. A curvature jump (a car's arc meeting a line) then
    /// needs a stop.
    #[serde(serialize_with = "num")]
    pub steer_rate: f64,
    /// Largest yaw rate `|θ̇| = |v κ|` (rad/s), `> 0`, may be infinite; it
    /// also times a turn on the spot.
    #[serde(serialize_with = "num")]
    pub yaw_rate: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            v_forward: 1.0,
            v_reverse: 1.0,
            a_max: 1.0,
            a_lateral: f64::INFINITY,
            steer_rate: f64::INFINITY,
            yaw_rate: f64::INFINITY,
        }
    }
}

impl Limits {
    /// Check every field.
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidInput`] naming the first bad field.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        for (name, value) in [
            ("v_forward", self.v_forward),
            ("v_reverse", self.v_reverse),
            ("a_max", self.a_max),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(TrajectoryError::InvalidInput {
                    name,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        for (name, value) in [
            ("a_lateral", self.a_lateral),
            ("steer_rate", self.steer_rate),
            ("yaw_rate", self.yaw_rate),
        ] {
            if value.is_nan() || value <= 0.0 {
                return Err(TrajectoryError::InvalidInput {
                    name,
                    value,
                    reason: "must be > 0 (infinite: no limit)",
                });
            }
        }
        Ok(())
    }

    fn v_max(&self, gear: i8) -> f64 {
        if gear < 0 {
            self.v_reverse
        } else {
            self.v_forward
        }
    }
}

/// `|δ_{i+1} − δ_i|` where both samples carry a steering angle, else `0`.
fn delta_step(samples: &[Sample], i: usize) -> f64 {
    match (samples[i].delta, samples[i + 1].delta) {
        (Some(p), Some(q)) => (q - p).abs(),
        _ => 0.0,
    }
}

/// A path sampled at a fixed arc-length spacing (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    ds: f64,
    samples: Vec<Sample>,
    breakpoints: Vec<usize>,
    cusps: Vec<usize>,
    timed: bool,
    /// The time step of [`Trajectory::resample_time`], if it made this.
    #[serde(skip_serializing_if = "Option::is_none")]
    dt: Option<f64>,
}

/// The gears of `stretches` as a driver feels them: every maximal run of
/// one gear whose total length is below [`MIN_RUN`] takes the gear of the
/// run before it (of the run after it at the start).
pub fn felt_gears(stretches: &[Stretch]) -> Vec<i8> {
    let mut gears: Vec<i8> = stretches
        .iter()
        .map(|s| if s.gear < 0 { -1 } else { 1 })
        .collect();
    // Runs (start, end exclusive, length).
    let mut runs: Vec<(usize, usize, f64)> = vec![];
    for (i, st) in stretches.iter().enumerate() {
        match runs.last_mut() {
            Some(r) if gears[r.0] == gears[i] => {
                r.1 = i + 1;
                r.2 += st.length.max(0.0);
            }
            _ => runs.push((i, i + 1, st.length.max(0.0))),
        }
    }
    let long = |r: &(usize, usize, f64)| r.2 >= MIN_RUN;
    let Some(first_long) = runs.iter().position(long) else {
        return gears; // all negligible: keep them as they are
    };
    let mut current = gears[runs[first_long].0];
    for r in &runs {
        if long(r) {
            current = gears[r.0];
        } else {
            for g in &mut gears[r.0..r.1] {
                *g = current;
            }
        }
    }
    gears
}

impl Trajectory {
    /// Sample a path made of `stretches` at spacing `ds`: `eval(k, l)`
    /// returns the point at arc length `l ∈ [0, length_k]` of stretch `k`
    /// (at `l = length_k` with the values at the end of the stretch, at
    /// `l = 0` with those at its start). Stretches shorter than
    /// [`MIN_RUN`] get no samples of their own (their end is still
    /// sampled when it is the end of the path).
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidInput`] for `ds` not finite and `> 0` or
    /// a length not finite and `≥ 0`; [`TrajectoryError::TooManySamples`];
    /// [`TrajectoryError::Evaluation`] when `eval` fails.
    pub fn build<E, F>(stretches: &[Stretch], ds: f64, mut eval: F) -> Result<Self, TrajectoryError>
    where
        E: std::fmt::Display,
        F: FnMut(usize, f64) -> Result<Point, E>,
    {
        if !(ds.is_finite() && ds > 0.0) {
            return Err(TrajectoryError::InvalidInput {
                name: "ds",
                value: ds,
                reason: "must be finite and > 0",
            });
        }
        if let Some(st) = stretches
            .iter()
            .find(|s| !(s.length.is_finite() && s.length >= 0.0))
        {
            return Err(TrajectoryError::InvalidInput {
                name: "length",
                value: st.length,
                reason: "a stretch length must be finite and >= 0",
            });
        }
        if stretches.is_empty() {
            return Err(TrajectoryError::InvalidInput {
                name: "stretches",
                value: 0.0,
                reason: "a path needs at least one stretch",
            });
        }
        let total: f64 = stretches.iter().map(|s| s.length).sum();
        let count = (total / ds).ceil() + 2.0 * stretches.len() as f64;
        if count.is_nan() || count >= MAX_SAMPLES as f64 {
            return Err(TrajectoryError::TooManySamples {
                length: total,
                ds,
                max: MAX_SAMPLES,
            });
        }
        let gears = felt_gears(stretches);
        let kept: Vec<usize> = (0..stretches.len())
            .filter(|&k| stretches[k].length >= MIN_RUN)
            .collect();
        let mut out = Trajectory {
            ds,
            samples: Vec::with_capacity(count as usize),
            breakpoints: vec![],
            cusps: vec![],
            timed: false,
            dt: None,
        };
        let mut push =
            |out: &mut Trajectory, k: usize, l: f64, s: f64| -> Result<(), TrajectoryError> {
                let p = eval(k, l).map_err(|e| TrajectoryError::Evaluation {
                    s,
                    reason: e.to_string(),
                })?;
                out.samples.push(Sample {
                    s,
                    x: p.x,
                    y: p.y,
                    theta: p.theta,
                    kappa: p.kappa,
                    gear: gears[k],
                    t: 0.0,
                    v: 0.0,
                    a: 0.0,
                    trailer: p.trailer,
                    delta: None,
                });
                Ok(())
            };
        let last = stretches.len() - 1;
        if kept.is_empty() {
            // A path of negligible length: its two ends.
            push(&mut out, 0, 0.0, 0.0)?;
            push(&mut out, last, stretches[last].length, total)?;
            out.breakpoints = vec![0, 1];
            return Ok(out);
        }
        // Offsets of every stretch.
        let mut offset = vec![0.0; stretches.len() + 1];
        for k in 0..stretches.len() {
            offset[k + 1] = offset[k] + stretches[k].length;
        }
        let mut next_k = 0u64; // next grid index k·ds
        for (j, &k) in kept.iter().enumerate() {
            let (a, len) = (offset[k], stretches[k].length);
            // The stretch's first sample: at its start (the path's start
            // for the first one).
            out.breakpoints.push(out.samples.len());
            if j == 0 {
                push(&mut out, 0, 0.0, 0.0)?;
                out.samples[0].gear = gears[k];
            } else {
                push(&mut out, k, 0.0, a)?;
            }
            if j > 0 {
                let prev = out.samples.len() - 2;
                if out.samples[prev].gear != out.samples[prev + 1].gear {
                    out.cusps.push(prev + 1);
                }
            }
            // Interior grid points strictly inside (a, a + len), away
            // from the ends by more than rounding.
            let end = a + len;
            let eps = 1e-12 * (1.0 + end.abs());
            while (next_k as f64) * ds <= a + eps {
                next_k += 1;
            }
            while (next_k as f64) * ds < end - eps {
                let s = next_k as f64 * ds;
                push(&mut out, k, s - a, s)?;
                next_k += 1;
            }
            // Its end: the path's end for the last kept stretch (which
            // also covers negligible stretches after it).
            out.breakpoints.push(out.samples.len());
            if j + 1 == kept.len() {
                push(&mut out, last, stretches[last].length, total)?;
                // The end of the path carries the gear of the last kept
                // stretch (negligible stretches after it are not felt).
                let n = out.samples.len() - 1;
                out.samples[n].gear = gears[k];
            } else {
                push(&mut out, k, len, end)?;
            }
        }
        Ok(out)
    }

    /// The spacing asked for (m).
    pub fn ds(&self) -> f64 {
        self.ds
    }

    /// The samples, in driving order.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Indices of the samples at the ends of the smooth stretches (both
    /// samples of each breakpoint pair, the first and the last sample).
    pub fn breakpoints(&self) -> &[usize] {
        &self.breakpoints
    }

    /// Indices of the cusps: the first sample after each gear change (the
    /// sample before it is at the same `s` with the old gear).
    pub fn cusps(&self) -> &[usize] {
        &self.cusps
    }

    /// Total arc length (m).
    pub fn length(&self) -> f64 {
        self.samples.last().map_or(0.0, |p| p.s)
    }

    /// Total time (s), `0` before [`Trajectory::time_parametrize`].
    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |p| p.t)
    }

    /// `true` once [`Trajectory::time_parametrize`] has run.
    pub fn is_timed(&self) -> bool {
        self.timed
    }

    /// Time-parametrize the samples under `limits` (module docs): the
    /// largest speed at each sample allowed by the speed, lateral
    /// acceleration, yaw and steering rates, zero at both ends and at
    /// every cusp, then a forward and a backward pass that bound the
    /// acceleration (`v²` changes by at most `2 a_max Δs` per interval).
    /// Fills `t`, `v`, `a`.
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidInput`] for invalid limits.
    pub fn time_parametrize(&mut self, limits: &Limits) -> Result<(), TrajectoryError> {
        self.parametrize(limits, f64::INFINITY)
    }

    /// Record the wheelbase `L` (m) of a steered vehicle: every sample's
    /// steering angle becomes `δ = atan(L κ)` (rad; `±π/2` where `κ` is
    /// infinite).
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidInput`] for `wheelbase` not finite and `> 0`.
    pub fn set_wheelbase(&mut self, wheelbase: f64) -> Result<(), TrajectoryError> {
        if !(wheelbase.is_finite() && wheelbase > 0.0) {
            return Err(TrajectoryError::InvalidInput {
                name: "wheelbase",
                value: wheelbase,
                reason: "must be finite and > 0",
            });
        }
        for p in &mut self.samples {
            p.delta = Some((wheelbase * p.kappa).atan());
        }
        Ok(())
    }

    /// [`Trajectory::time_parametrize`] for a steered vehicle whose steering
    /// angle turns at most `max_steer_rate` rad/s (`|dδ/dt|`, the samples'
    /// `delta`, [`Trajectory::set_wheelbase`]): on every interval the speed
    /// is capped so that `|Δδ| / Δt ≤ max_steer_rate`, and where `δ` jumps
    /// at one arc length (the curvature of two pieces meeting) the vehicle
    /// stops and re-steers at rest, which takes `|Δδ| / max_steer_rate`
    /// seconds (so `t` grows at the same `s`). Samples without `delta` do
    /// not constrain the speed. An infinite rate is
    /// [`Trajectory::time_parametrize`].
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidInput`] for invalid limits or a rate that
    /// is not `> 0`.
    pub fn time_parametrize_steered(
        &mut self,
        limits: &Limits,
        max_steer_rate: f64,
    ) -> Result<(), TrajectoryError> {
        if max_steer_rate.is_nan() || max_steer_rate <= 0.0 {
            return Err(TrajectoryError::InvalidInput {
                name: "max_steer_rate",
                value: max_steer_rate,
                reason: "must be > 0 (infinite: no limit)",
            });
        }
        self.parametrize(limits, max_steer_rate)
    }

    /// The largest steering-rate violation `|Δδ| / (Δt · max_steer_rate) − 1`
    /// over the intervals between samples that both carry `delta` (`≤ 0`
    /// when the rate holds, up to rounding; `−∞` when no interval turns
    /// the wheel).
    pub fn steer_rate_violation(&self, max_steer_rate: f64) -> f64 {
        let mut worst = f64::NEG_INFINITY;
        for w in self.samples.windows(2) {
            if let (Some(a), Some(b)) = (w[0].delta, w[1].delta) {
                let dd = (b - a).abs();
                if dd > 0.0 {
                    worst = worst.max(dd / ((w[1].t - w[0].t) * max_steer_rate) - 1.0);
                }
            }
        }
        worst - SLACK
    }

    /// The time parametrization with an optional steering-angle rate
    /// (`INFINITY`: none).
    fn parametrize(&mut self, limits: &Limits, delta_rate: f64) -> Result<(), TrajectoryError> {
        limits.validate()?;
        let n = self.samples.len();
        let mut cap: Vec<f64> = self
            .samples
            .iter()
            .map(|p| {
                let k = p.kappa.abs();
                let mut c = limits.v_max(p.gear);
                if !k.is_finite() {
                    return 0.0;
                }
                if k > 0.0 {
                    c = c
                        .min((limits.a_lateral / k).sqrt())
                        .min(limits.yaw_rate / k);
                }
                c
            })
            .collect();
        if n > 0 {
            cap[0] = 0.0;
            cap[n - 1] = 0.0;
        }
        for &c in &self.cusps {
            cap[c] = 0.0;
            cap[c - 1] = 0.0;
        }
        // Steering rate: |Δκ| / Δt ≤ σ with Δt ≥ Δs / max(v_i, v_{i+1}).
        if limits.steer_rate.is_finite() {
            for i in 0..n.saturating_sub(1) {
                let (p, q) = (&self.samples[i], &self.samples[i + 1]);
                let dk = (q.kappa - p.kappa).abs();
                if dk > 0.0 || dk.is_nan() {
                    let ds = q.s - p.s;
                    let c = if dk.is_finite() {
                        limits.steer_rate * ds / dk
                    } else {
                        0.0
                    };
                    cap[i] = cap[i].min(c);
                    cap[i + 1] = cap[i + 1].min(c);
                }
            }
        }
        // Steering angle: |Δδ| / Δt ≤ delta_rate, as for the curvature.
        if delta_rate.is_finite() {
            for i in 0..n.saturating_sub(1) {
                let dd = delta_step(&self.samples, i);
                if dd > 0.0 || dd.is_nan() {
                    let ds = self.samples[i + 1].s - self.samples[i].s;
                    let c = if dd.is_finite() {
                        delta_rate * ds / dd
                    } else {
                        0.0
                    };
                    cap[i] = cap[i].min(c);
                    cap[i + 1] = cap[i + 1].min(c);
                }
            }
        }
        let a = limits.a_max;
        let mut v = cap;
        for i in 1..n {
            let ds = self.samples[i].s - self.samples[i - 1].s;
            v[i] = v[i].min((v[i - 1] * v[i - 1] + 2.0 * a * ds).sqrt());
        }
        for i in (0..n.saturating_sub(1)).rev() {
            let ds = self.samples[i + 1].s - self.samples[i].s;
            v[i] = v[i].min((v[i + 1] * v[i + 1] + 2.0 * a * ds).sqrt());
        }
        let mut t = 0.0;
        for i in 0..n {
            self.samples[i].t = t;
            let g = f64::from(self.samples[i].gear);
            self.samples[i].v = g * v[i] + 0.0; // no -0
            self.samples[i].a = 0.0;
            if i + 1 < n {
                let (p, q) = (&self.samples[i], &self.samples[i + 1]);
                let ds = q.s - p.s;
                let sum = v[i] + v[i + 1];
                let dt = if ds > 0.0 && sum > 0.0 {
                    2.0 * ds / sum
                } else if ds > 0.0 {
                    // Both ends held at rest (an infinite curvature or a
                    // steering-rate stop at both): accelerate and brake.
                    2.0 * (ds / a).sqrt()
                } else if limits.yaw_rate.is_finite() {
                    // A turn on the spot.
                    (q.theta - p.theta).abs() / limits.yaw_rate
                } else {
                    0.0
                };
                // Re-steering at rest where δ jumps (the speed caps above
                // already give every moving interval time enough).
                let dt = if delta_rate.is_finite() && sum == 0.0 {
                    let dd = delta_step(&self.samples, i);
                    if dd.is_finite() {
                        dt.max(dd / delta_rate)
                    } else {
                        dt
                    }
                } else {
                    dt
                };
                if ds > 0.0 {
                    self.samples[i].a = g * (v[i + 1] * v[i + 1] - v[i] * v[i]) / (2.0 * ds) + 0.0;
                }
                t += dt;
            }
        }
        self.timed = true;
        Ok(())
    }

    /// The time step of a trajectory made by [`Trajectory::resample_time`]
    /// (s); `None` for one sampled in arc length.
    pub fn dt(&self) -> Option<f64> {
        self.dt
    }

    /// The same motion sampled at a fixed *time* step: samples at `t = 0,
    /// dt, 2 dt, …` of the time parametrization, and every breakpoint
    /// sample (segment ends, cusps, both ends) kept as it is, so the time
    /// spacing is exactly `dt` except next to the breakpoints listed in
    /// [`Trajectory::breakpoints`] of the result. [`Trajectory::ds`] stays
    /// the arc-length spacing the time parametrization was computed on.
    ///
    /// Between two samples of `self` the speed follows the time
    /// parametrization exactly (constant acceleration; accelerate then
    /// brake where both ends are at rest; a turn on the spot at a linear
    /// yaw rate) and the pose is interpolated from the two samples' poses
    /// and curvatures: **exact** on a stretch of constant curvature (every
    /// car path: arcs and lines), otherwise a cubic in the heading with
    /// matching curvatures at both samples, integrated by Gauss–Legendre
    /// quadrature and closed onto the next sample (error `O(Δs³ κ'')`
    /// between samples `Δs` apart, so sample `self` finely for a trailer).
    /// The trailer's `φ` and axle pose are interpolated linearly (error
    /// `O(Δs²)`). Each row's `a` is the mean acceleration to the next row
    /// (`v` of the next row is `v + a Δt`); where the profile's
    /// acceleration changes between two rows, driving the rows' `v` and
    /// `a` covers an arc length that differs from the rows' `s` by at most
    /// `a_max Δt² / 4`.
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidInput`] for `dt` not finite and `> 0` or
    /// an untimed trajectory (`name: "timed"`);
    /// [`TrajectoryError::TooManySamples`] if `duration / dt` exceeds
    /// [`MAX_SAMPLES`].
    pub fn resample_time(&self, dt: f64) -> Result<Trajectory, TrajectoryError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(TrajectoryError::InvalidInput {
                name: "dt",
                value: dt,
                reason: "must be finite and > 0",
            });
        }
        if !self.timed {
            return Err(TrajectoryError::InvalidInput {
                name: "timed",
                value: 0.0,
                reason: "time-parametrize the trajectory before resampling it in time",
            });
        }
        let total = self.duration();
        let count = (total / dt).ceil() + self.breakpoints.len() as f64 + 2.0;
        if count.is_nan() || count >= MAX_SAMPLES as f64 {
            return Err(TrajectoryError::TooManySamples {
                length: total,
                ds: dt,
                max: MAX_SAMPLES,
            });
        }
        let n = self.samples.len();
        let mut is_break = vec![false; n];
        for &b in &self.breakpoints {
            is_break[b] = true;
        }
        let mut is_cusp = vec![false; n];
        for &c in &self.cusps {
            is_cusp[c] = true;
        }
        let mut out = Trajectory {
            ds: self.ds,
            samples: Vec::with_capacity(count as usize),
            breakpoints: vec![],
            cusps: vec![],
            timed: true,
            dt: Some(dt),
        };
        let mut next_k = 1u64; // next grid index k·dt (t = 0 is the start)
        for i in 0..n {
            let p = &self.samples[i];
            if i == 0 || is_break[i] || i + 1 == n {
                out.breakpoints.push(out.samples.len());
                if is_cusp[i] {
                    out.cusps.push(out.samples.len());
                }
                out.samples.push(*p);
            }
            let Some(q) = self.samples.get(i + 1) else {
                break;
            };
            let (t0, t1) = (p.t, q.t);
            let eps = 1e-12 * (1.0 + t1.abs());
            while (next_k as f64) * dt <= t0 + eps {
                next_k += 1;
            }
            // A grid time at a dropped sample of `self` (within rounding)
            // is taken here; one at a kept sample is that sample.
            let kept_next = is_break[i + 1] || i + 2 == n;
            let end = if kept_next { t1 - eps } else { t1 + eps };
            while (next_k as f64) * dt < end {
                let t = next_k as f64 * dt;
                out.samples.push(interpolate(p, q, t.min(t1)));
                next_k += 1;
            }
        }
        out.breakpoints.dedup();
        // `a` of each row: the mean acceleration to the next row, so that
        // `v` of the next row is `v + a Δt` (the profile's acceleration
        // may change at a sample of `self` between two rows).
        for i in 0..out.samples.len().saturating_sub(1) {
            let (p, q) = (&out.samples[i], &out.samples[i + 1]);
            let dt = q.t - p.t;
            if dt > 0.0 && p.gear == q.gear {
                out.samples[i].a = (q.v - p.v) / dt + 0.0;
            }
        }
        Ok(out)
    }

    /// The largest violation of `limits` over the samples, relative to the
    /// limit (`≤ 0` when every limit holds, up to rounding): speed, `|a|`,
    /// lateral acceleration, yaw rate, and rest at the ends and cusps.
    pub fn limit_violation(&self, limits: &Limits) -> f64 {
        let mut worst = f64::NEG_INFINITY;
        let n = self.samples.len();
        for (i, p) in self.samples.iter().enumerate() {
            let sp = p.v.abs();
            worst = worst.max(sp / limits.v_max(p.gear) - 1.0);
            worst = worst.max(p.a.abs() / limits.a_max - 1.0);
            let k = p.kappa.abs();
            if sp > 0.0 {
                worst = worst.max(sp * sp * k / limits.a_lateral - 1.0);
                worst = worst.max(sp * k / limits.yaw_rate - 1.0);
            }
            let at_cusp = self.cusps.contains(&i) || self.cusps.contains(&(i + 1));
            if (i == 0 || i + 1 == n || at_cusp) && sp > 0.0 {
                worst = worst.max(sp);
            }
            if let Some(q) = self.samples.get(i + 1) {
                let dk = (q.kappa - p.kappa).abs();
                let dt = q.t - p.t;
                if dk > 0.0 && limits.steer_rate.is_finite() && (sp > 0.0 || q.v != 0.0) {
                    worst = worst.max(dk / (dt * limits.steer_rate) - 1.0);
                }
            }
        }
        worst - SLACK
    }
}

/// `z ↦ sin z / z`, `1` at `0`.
fn sinc(z: f64) -> f64 {
    if z.abs() < 1e-4 {
        1.0 - z * z / 6.0
    } else {
        z.sin() / z
    }
}

/// `a − b` reduced to `(−π, π]`.
fn wrap(d: f64) -> f64 {
    let r = d.rem_euclid(std::f64::consts::TAU);
    if r > std::f64::consts::PI {
        r - std::f64::consts::TAU
    } else {
        r
    }
}

/// The sample at time `t ∈ (p.t, q.t)` between two consecutive samples
/// (see [`Trajectory::resample_time`]).
fn interpolate(p: &Sample, q: &Sample, t: f64) -> Sample {
    let big_t = q.t - p.t;
    let tau = t - p.t;
    let (vp, vq) = (p.v.abs(), q.v.abs());
    let len = q.s - p.s;
    let g = f64::from(p.gear);
    // Distance u travelled since p, speed and signed acceleration.
    let (u, speed, acc) = if vp + vq > 0.0 {
        let alpha = (vq - vp) / big_t;
        (
            (vp * tau + 0.5 * alpha * tau * tau).clamp(0.0, len.max(0.0)),
            vp + alpha * tau,
            alpha,
        )
    } else if len > 0.0 {
        // At rest at both ends: accelerate, then brake.
        let alpha = 4.0 * len / (big_t * big_t);
        if tau <= 0.5 * big_t {
            (0.5 * alpha * tau * tau, alpha * tau, alpha)
        } else {
            let r = big_t - tau;
            (len - 0.5 * alpha * r * r, alpha * r, -alpha)
        }
    } else {
        (0.0, 0.0, 0.0)
    };
    let w = if len > 0.0 {
        (u / len).clamp(0.0, 1.0)
    } else {
        tau / big_t
    };
    let lerp = |a: f64, b: f64| a + (b - a) * w;
    let sigma_end = g * len;
    let sigma = g * u;
    let (kp, kq) = (p.kappa, q.kappa);
    let (x, y, theta, kappa) = if len <= 0.0 || !(kp.is_finite() && kq.is_finite()) {
        // A turn on the spot, or a stop of the reference point.
        let dth = wrap(q.theta - p.theta);
        (
            lerp(p.x, q.x),
            lerp(p.y, q.y),
            p.theta + dth * w,
            if len <= 0.0 { p.kappa } else { f64::INFINITY },
        )
    } else {
        let predicted = 0.5 * (kp + kq) * sigma_end;
        let dth = predicted + wrap(q.theta - p.theta - predicted);
        let arc = (kp - kq).abs() <= 1e-12 * (1.0 + kp.abs())
            && (dth - kp * sigma_end).abs() <= 1e-9 * (1.0 + dth.abs());
        if arc {
            // Exact: a circular arc (or a line) of curvature kp.
            let half = 0.5 * kp * sigma;
            let c = sigma * sinc(half);
            (
                p.x + c * (p.theta + half).cos(),
                p.y + c * (p.theta + half).sin(),
                p.theta + kp * sigma,
                kp,
            )
        } else {
            // θ(w): the cubic Hermite with θ' = κ Σ at both ends.
            let th = |w: f64| {
                let (w2, w3) = (w * w, w * w * w);
                p.theta * (2.0 * w3 - 3.0 * w2 + 1.0)
                    + kp * sigma_end * (w3 - 2.0 * w2 + w)
                    + (p.theta + dth) * (-2.0 * w3 + 3.0 * w2)
                    + kq * sigma_end * (w3 - w2)
            };
            let dth_dw = |w: f64| {
                let w2 = w * w;
                p.theta * (6.0 * w2 - 6.0 * w)
                    + kp * sigma_end * (3.0 * w2 - 4.0 * w + 1.0)
                    + (p.theta + dth) * (-6.0 * w2 + 6.0 * w)
                    + kq * sigma_end * (3.0 * w2 - 2.0 * w)
            };
            let integral = |w_end: f64| {
                // 8-point Gauss–Legendre on [0, w_end] of (cos θ, sin θ) Σ dw.
                const X: [f64; 4] = [
                    0.183_434_642_495_649_8,
                    0.525_532_409_916_329,
                    0.796_666_477_413_626_7,
                    0.960_289_856_497_536_3,
                ];
                const W: [f64; 4] = [
                    0.362_683_783_378_362,
                    0.313_706_645_877_887_3,
                    0.222_381_034_453_374_5,
                    0.101_228_536_290_376_3,
                ];
                let (mut cx, mut cy) = (0.0, 0.0);
                for (xi, wi) in X.iter().zip(W) {
                    for sgn in [-1.0, 1.0] {
                        let ww = 0.5 * w_end * (1.0 + sgn * xi);
                        let a = th(ww);
                        cx += wi * a.cos();
                        cy += wi * a.sin();
                    }
                }
                (0.5 * w_end * sigma_end * cx, 0.5 * w_end * sigma_end * cy)
            };
            let (ex, ey) = integral(1.0);
            let (ix, iy) = integral(w);
            (
                p.x + ix + w * (q.x - p.x - ex),
                p.y + iy + w * (q.y - p.y - ey),
                th(w),
                dth_dw(w) / sigma_end,
            )
        }
    };
    let trailer = match (p.trailer, q.trailer) {
        (Some(a), Some(b)) => Some(TrailerSample {
            phi: lerp(a.phi, b.phi),
            x: lerp(a.x, b.x),
            y: lerp(a.y, b.y),
            theta: a.theta + wrap(b.theta - a.theta) * w,
        }),
        (a, _) => a,
    };
    Sample {
        s: p.s + u,
        x,
        y,
        theta,
        kappa,
        gear: p.gear,
        t,
        v: g * speed + 0.0,
        a: g * acc + 0.0,
        // Constant between two rows: rows bound every piece of constant
        // curvature.
        delta: p.delta,
        trailer,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Rng;

    fn st(length: f64, gear: i8) -> Stretch {
        Stretch { length, gear }
    }

    #[test]
    fn negligible_gear_runs_take_their_neighbours_gear() {
        assert_eq!(felt_gears(&[st(1.0, 1), st(4.4e-15, -1)]), [1, 1]);
        assert_eq!(felt_gears(&[st(1e-12, -1), st(1.0, 1)]), [1, 1]);
        assert_eq!(
            felt_gears(&[st(1.0, 1), st(1e-10, -1), st(1.0, 1)]),
            [1, 1, 1]
        );
        assert_eq!(
            felt_gears(&[st(1.0, 1), st(1e-3, -1), st(1.0, 1)]),
            [1, -1, 1]
        );
        // Two short pieces of one run that together are long count.
        assert_eq!(
            felt_gears(&[st(1.0, 1), st(6e-10, -1), st(6e-10, -1)]),
            [1, -1, -1]
        );
    }

    /// Straight stretches with random gears and lengths: spacing, cusps and
    /// the limits under random limits (200 seeded cases).
    #[test]
    fn grid_cusps_and_limits_on_random_stretches() {
        let mut rng = Rng::new(5);
        for case in 0..200 {
            let n = 1 + (rng.uniform(0.0, 5.0) as usize);
            let stretches: Vec<Stretch> = (0..n)
                .map(|_| {
                    st(
                        rng.uniform(0.0, 3.0),
                        if rng.uniform(0.0, 1.0) < 0.5 { 1 } else { -1 },
                    )
                })
                .collect();
            let ds = rng.uniform(0.05, 0.7);
            let mut tr = Trajectory::build(&stretches, ds, |_, _| {
                Ok::<_, std::convert::Infallible>(Point::new(0.0, 0.0, 0.0, 0.5))
            })
            .unwrap();
            let s = tr.samples();
            let total: f64 = stretches.iter().map(|x| x.length).sum();
            assert!((s[s.len() - 1].s - total).abs() <= 1e-12 * (1.0 + total));
            for w in s.windows(2) {
                assert!(
                    w[1].s >= w[0].s && w[1].s - w[0].s <= ds * (1.0 + 1e-12),
                    "case {case}"
                );
            }
            let felt = felt_gears(&stretches);
            let changes = felt.windows(2).filter(|w| w[0] != w[1]).count();
            assert_eq!(tr.cusps().len(), changes, "case {case}");
            let limits = Limits {
                v_forward: rng.uniform(0.1, 3.0),
                v_reverse: rng.uniform(0.1, 3.0),
                a_max: rng.uniform(0.1, 3.0),
                a_lateral: rng.uniform(0.1, 3.0),
                steer_rate: rng.uniform(0.1, 3.0),
                yaw_rate: rng.uniform(0.1, 3.0),
            };
            tr.time_parametrize(&limits).unwrap();
            assert!(tr.limit_violation(&limits) <= 0.0, "case {case}");
            for w in tr.samples().windows(2) {
                assert!(w[1].t >= w[0].t);
            }
        }
        let bad = Limits {
            a_max: f64::NAN,
            ..Limits::default()
        };
        let mut tr = Trajectory::build(&[st(1.0, 1)], 0.1, |_, _| {
            Ok::<_, std::convert::Infallible>(Point::new(0.0, 0.0, 0.0, 0.0))
        })
        .unwrap();
        assert!(matches!(
            tr.time_parametrize(&bad),
            Err(TrajectoryError::InvalidInput { name: "a_max", .. })
        ));
        assert!(
            Trajectory::build(&[st(1.0, 1)], 0.0, |_, _| {
                Ok::<_, std::convert::Infallible>(Point::new(0.0, 0.0, 0.0, 0.0))
            })
            .is_err()
        );
    }

    /// A line then an arc then a reverse arc: the steering-rate limit
    /// stops the vehicle where δ jumps and re-steers it at rest for
    /// `|Δδ| / rate`; without `delta` or with an infinite rate the profile
    /// is the plain one.
    #[test]
    fn steering_rate_limit_re_steers_at_rest() {
        let stretches = [st(2.0, 1), st(1.5, 1), st(1.0, -1)];
        let kappas = [0.0, 0.2, -0.2];
        let build = || {
            Trajectory::build(&stretches, 0.3, |k, _| {
                Ok::<_, std::convert::Infallible>(Point::new(0.0, 0.0, 0.0, kappas[k]))
            })
            .unwrap()
        };
        let limits = Limits::default();
        let mut plain = build();
        plain.time_parametrize(&limits).unwrap();
        let mut unsteered = build();
        unsteered.time_parametrize_steered(&limits, 0.5).unwrap();
        assert_eq!(plain, unsteered);
        let mut free = build();
        free.set_wheelbase(3.0).unwrap();
        free.time_parametrize_steered(&limits, f64::INFINITY)
            .unwrap();
        let mut with_delta = build();
        with_delta.set_wheelbase(3.0).unwrap();
        with_delta.time_parametrize(&limits).unwrap();
        assert_eq!(free, with_delta);
        let mut tr = build();
        tr.set_wheelbase(3.0).unwrap();
        tr.time_parametrize_steered(&limits, 0.5).unwrap();
        assert!(tr.steer_rate_violation(0.5) <= 0.0);
        assert!(tr.limit_violation(&limits) <= 0.0);
        let s = tr.samples();
        let d = |k: f64| (3.0 * k).atan();
        let mut rest = 0.0;
        for w in s.windows(2) {
            if w[0].delta != w[1].delta {
                assert_eq!((w[0].s, w[0].v, w[1].v), (w[1].s, 0.0, 0.0));
                rest += w[1].t - w[0].t;
            }
        }
        // δ: 0 → atan 0.6 → −atan 0.6.
        let expect = (d(0.2) + 2.0 * d(0.2)) / 0.5;
        assert!((rest - expect).abs() <= 1e-12, "{rest} vs {expect}");
        assert!(tr.duration() > plain.duration() + expect - 1e-9);
        assert!(tr.time_parametrize_steered(&limits, 0.0).is_err());
        assert!(tr.set_wheelbase(f64::NAN).is_err());
    }

    /// A car-like path (arcs and lines, forward and reverse) with its
    /// exact pose at arc length `l` of stretch `k` (closed form).
    fn car_path(rng: &mut Rng) -> (Vec<Stretch>, Vec<f64>, Vec<[f64; 3]>) {
        let n = 1 + (rng.uniform(0.0, 5.0) as usize);
        let mut stretches = vec![];
        let mut kappas = vec![];
        let mut starts = vec![[0.3, -0.2, 0.4]];
        for _ in 0..n {
            let gear = if rng.uniform(0.0, 1.0) < 0.6 { 1 } else { -1 };
            let k = [0.0, 1.0, -1.0, 0.5][rng.uniform(0.0, 4.0) as usize];
            let length = rng.uniform(0.05, 2.0);
            let q = *starts.last().unwrap_or(&[0.0; 3]);
            let sig = f64::from(gear) * length;
            let half = 0.5 * k * sig;
            let c = sig * sinc(half);
            starts.push([
                q[0] + c * (q[2] + half).cos(),
                q[1] + c * (q[2] + half).sin(),
                q[2] + k * sig,
            ]);
            stretches.push(Stretch { length, gear });
            kappas.push(k);
        }
        (stretches, kappas, starts)
    }

    /// `--dt` resampling of car-like paths (300 seeded cases): the time
    /// spacing is dt except at breakpoints, every breakpoint and cusp of
    /// the arc-length trajectory is kept, each sample lies on the exact
    /// path at its `s`, and integrating the sampled controls (speed with
    /// the sampled acceleration, curvature) by RK4 from each sample gives
    /// the next.
    #[test]
    fn time_resampling_is_exact_on_car_paths_and_reintegrates() {
        let mut rng = Rng::new(11);
        for case in 0..300 {
            let (stretches, kappas, starts) = car_path(&mut rng);
            let exact = |k: usize, l: f64| {
                let q = starts[k];
                let sig = f64::from(stretches[k].gear) * l;
                let half = 0.5 * kappas[k] * sig;
                let c = sig * sinc(half);
                Point::new(
                    q[0] + c * (q[2] + half).cos(),
                    q[1] + c * (q[2] + half).sin(),
                    q[2] + kappas[k] * sig,
                    kappas[k],
                )
            };
            let ds = rng.uniform(0.02, 0.4);
            let mut tr = Trajectory::build(&stretches, ds, |k, l| {
                Ok::<_, std::convert::Infallible>(exact(k, l))
            })
            .unwrap();
            let limits = Limits {
                v_forward: rng.uniform(0.3, 2.0),
                v_reverse: rng.uniform(0.3, 2.0),
                a_max: rng.uniform(0.3, 2.0),
                a_lateral: rng.uniform(0.3, 2.0),
                ..Limits::default()
            };
            tr.time_parametrize(&limits).unwrap();
            let dt = rng.uniform(0.01, 0.3);
            let tt = tr.resample_time(dt).unwrap();
            assert_eq!(tt.dt(), Some(dt));
            let s = tt.samples();
            // Ends, breakpoints and cusps kept.
            let key = |p: Option<&Sample>| p.map(|p| [p.s, p.x, p.y, p.theta, p.t, p.v]);
            assert_eq!(key(s.first()), key(tr.samples().first()), "case {case}");
            assert_eq!(key(s.last()), key(tr.samples().last()), "case {case}");
            let kept: Vec<(f64, f64)> =
                tt.breakpoints().iter().map(|&i| (s[i].s, s[i].t)).collect();
            let orig: Vec<(f64, f64)> = tr
                .breakpoints()
                .iter()
                .map(|&i| (tr.samples()[i].s, tr.samples()[i].t))
                .collect();
            assert_eq!(kept, orig, "case {case}");
            assert_eq!(tt.cusps().len(), tr.cusps().len(), "case {case}");
            for &c in tt.cusps() {
                assert!(s[c].gear != s[c - 1].gear && s[c].v == 0.0, "case {case}");
            }
            // Spacing: exactly k·dt away from breakpoints.
            for (i, p) in s.iter().enumerate() {
                if !tt.breakpoints().contains(&i) {
                    let k = (p.t / dt).round();
                    assert!((p.t - k * dt).abs() <= 1e-9 * (1.0 + p.t), "case {case}");
                }
            }
            for w in s.windows(2) {
                assert!(
                    w[1].t >= w[0].t && w[1].t - w[0].t <= dt * (1.0 + 1e-9),
                    "case {case}"
                );
                assert!(w[1].s >= w[0].s, "case {case}");
            }
            // On the exact path at its s.
            let mut offset = vec![0.0];
            for st in &stretches {
                offset.push(offset.last().unwrap_or(&0.0) + st.length);
            }
            for p in s {
                let k = (0..stretches.len())
                    .find(|&k| p.s <= offset[k + 1] + 1e-12)
                    .unwrap_or(stretches.len() - 1);
                let q = exact(k, p.s - offset[k]);
                let err = (q.x - p.x).hypot(q.y - p.y) + wrap(q.theta - p.theta).abs();
                assert!(err <= 1e-9, "case {case}: {err} at s = {}", p.s);
            }
            // Re-integration of the controls between consecutive rows: the
            // speed linear (v + a τ), the curvature of the row (constant
            // between rows of a car path: segment ends are rows), by RK4;
            // the next row within the speed profile's bound a_max Δt²/4.
            for w in s.windows(2) {
                let (p, q) = (&w[0], &w[1]);
                let big_t = q.t - p.t;
                if big_t <= 0.0 {
                    continue;
                }
                assert!((p.v + p.a * big_t - q.v).abs() <= 1e-9, "case {case}");
                let steps = 64;
                let h = big_t / f64::from(steps);
                let v = |tau: f64| p.v + p.a * tau;
                let f = |tau: f64, z: [f64; 3]| {
                    [v(tau) * z[2].cos(), v(tau) * z[2].sin(), v(tau) * p.kappa]
                };
                let mut z = [p.x, p.y, p.theta];
                for j in 0..steps {
                    let tau = f64::from(j) * h;
                    let k1 = f(tau, z);
                    let z2: [f64; 3] = std::array::from_fn(|c| z[c] + 0.5 * h * k1[c]);
                    let k2 = f(tau + 0.5 * h, z2);
                    let z3: [f64; 3] = std::array::from_fn(|c| z[c] + 0.5 * h * k2[c]);
                    let k3 = f(tau + 0.5 * h, z3);
                    let z4: [f64; 3] = std::array::from_fn(|c| z[c] + h * k3[c]);
                    let k4 = f(tau + h, z4);
                    z = std::array::from_fn(|c| {
                        z[c] + h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c])
                    });
                }
                let err = (z[0] - q.x).hypot(z[1] - q.y) + wrap(z[2] - q.theta).abs();
                let bound = limits.a_max * big_t * big_t / 4.0 * (1.0 + p.kappa.abs()) + 1e-9;
                assert!(
                    err <= bound,
                    "case {case}: re-integration error {err} > {bound}"
                );
            }
        }
        let mut tr = Trajectory::build(&[st(1.0, 1)], 0.1, |_, l| {
            Ok::<_, std::convert::Infallible>(Point::new(l, 0.0, 0.0, 0.0))
        })
        .unwrap();
        assert!(matches!(
            tr.resample_time(0.1),
            Err(TrajectoryError::InvalidInput { name: "timed", .. })
        ));
        tr.time_parametrize(&Limits::default()).unwrap();
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                tr.resample_time(bad),
                Err(TrajectoryError::InvalidInput { name: "dt", .. })
            ));
        }
    }

    /// A path of varying curvature (a clothoid-like heading θ = c l² on a
    /// forward stretch): resampled in time from a fine arc-length
    /// trajectory, each sample lies within a small distance of the exact
    /// path at its `s`.
    #[test]
    fn time_resampling_of_a_varying_curvature_path_is_close() {
        let c = 0.8;
        // Exact pose by fine midpoint quadrature of (cos, sin)(c l²).
        let exact = |l: f64| {
            let n = 4000;
            let h = l / f64::from(n);
            let (mut x, mut y) = (0.0, 0.0);
            for j in 0..n {
                let m = (f64::from(j) + 0.5) * h;
                x += h * (c * m * m).cos();
                y += h * (c * m * m).sin();
            }
            Point::new(x, y, c * l * l, 2.0 * c * l)
        };
        let mut tr = Trajectory::build(&[st(2.0, 1)], 0.05, |_, l| {
            Ok::<_, std::convert::Infallible>(exact(l))
        })
        .unwrap();
        tr.time_parametrize(&Limits::default()).unwrap();
        let tt = tr.resample_time(0.07).unwrap();
        let mut worst: f64 = 0.0;
        for p in tt.samples() {
            let q = exact(p.s);
            worst = worst.max((q.x - p.x).hypot(q.y - p.y) + (q.theta - p.theta).abs());
            assert!((p.kappa - q.kappa).abs() <= 1e-3);
        }
        assert!(worst <= 1e-5, "{worst}");
    }
}
