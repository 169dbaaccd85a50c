//! Paths of the kinematic car: words of arcs and straight segments, their
//! exact integration, sampling and cost.

use crate::angle::wrap_pi;
use crate::error::Error;
use crate::pose::Pose;
use crate::prec::{END_TOL, MAX_SAMPLES};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Deref;

/// The most segments in any word of this crate (Reeds–Shepp `CC|SCC`).
pub const MAX_SEGMENTS: usize = 5;

/// The steering of a segment: the control `u₂ = k/R` with `k = +1` (left),
/// `0` (straight) or `−1` (right), for forward motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Steer {
    /// Wheels turned fully left: an arc of the left turning circle.
    Left,
    /// Wheels straight: a line segment.
    Straight,
    /// Wheels turned fully right: an arc of the right turning circle.
    Right,
}

impl Steer {
    /// The curvature sign `k ∈ {+1, 0, −1}` (left, straight, right).
    pub fn sign(self) -> f64 {
        match self {
            Steer::Left => 1.0,
            Steer::Straight => 0.0,
            Steer::Right => -1.0,
        }
    }

    /// `'L'`, `'S'` or `'R'`.
    pub fn letter(self) -> char {
        match self {
            Steer::Left => 'L',
            Steer::Straight => 'S',
            Steer::Right => 'R',
        }
    }

    /// Left ↔ right (mirror in the heading line).
    pub fn mirrored(self) -> Steer {
        match self {
            Steer::Left => Steer::Right,
            Steer::Straight => Steer::Straight,
            Steer::Right => Steer::Left,
        }
    }
}

/// The gear of a segment: the sign of the linear velocity `u₁ = ±1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Gear {
    /// `u₁ = +1`, written `+`.
    Forward,
    /// `u₁ = −1`, written `−` (ASCII `-` in words).
    Backward,
}

impl Gear {
    /// `+1.0` or `−1.0`.
    pub fn sign(self) -> f64 {
        match self {
            Gear::Forward => 1.0,
            Gear::Backward => -1.0,
        }
    }
}

/// One piece of a path: constant controls `u₁ = ±1`, `u₂ = u₁·k/R` for a
/// length `length ≥ 0` (in the units of the poses). A left arc driven
/// backward (`L−`) lies on the same left turning circle as `L+`; the heading
/// then decreases.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Steering.
    pub steer: Steer,
    /// Gear.
    pub gear: Gear,
    /// Length driven, `≥ 0`, in the units of the poses (not of `R`).
    pub length: f64,
}

impl Segment {
    /// The length with the sign of the gear.
    pub fn signed_length(&self) -> f64 {
        self.gear.sign() * self.length
    }

    /// The heading change `Δθ = u₁ k ℓ / R` of this segment on radius `radius`.
    pub fn turn(&self, radius: f64) -> f64 {
        self.gear.sign() * self.steer.sign() * self.length / radius
    }

    /// Exact integration of `ẋ = u₁ cos θ, ẏ = u₁ sin θ, θ̇ = u₂` over a
    /// length `s` (clamped to `[0, length]`) of this segment from `from`:
    /// a line `Δ = ±s (cos θ, sin θ)` or an arc
    /// `Δ = 2kR sin(Δθ/2) (cos(θ + Δθ/2), sin(θ + Δθ/2))`, the chord form,
    /// which has no cancellation for small `Δθ`.
    pub fn advance(&self, from: Pose, radius: f64, s: f64) -> Pose {
        let s = s.clamp(0.0, self.length);
        advance_signed(from, self.steer.sign(), self.gear.sign() * s, radius)
    }

    /// The pose at the end of this segment driven from `from`.
    pub fn end(&self, from: Pose, radius: f64) -> Pose {
        advance_signed(from, self.steer.sign(), self.signed_length(), radius)
    }
}

/// Integrate a signed length `l` (negative: backward) with curvature sign `k`.
#[inline]
pub(crate) fn advance_signed(p: Pose, k: f64, l: f64, radius: f64) -> Pose {
    if k == 0.0 {
        let (s, c) = p.theta.sin_cos();
        Pose {
            x: p.x + l * c,
            y: p.y + l * s,
            theta: p.theta,
        }
    } else {
        let dth = k * l / radius;
        let (sh, _) = (0.5 * dth).sin_cos();
        let (s, c) = (p.theta + 0.5 * dth).sin_cos();
        let chord = 2.0 * k * radius * sh;
        Pose {
            x: p.x + chord * c,
            y: p.y + chord * s,
            theta: p.theta + dth,
        }
    }
}

/// Which problem a path solves; decides how its word is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Model {
    /// Dubins car, forward only, fixed final heading.
    Dubins,
    /// Markov's problem: forward only, final heading free.
    Markov,
    /// Reeds–Shepp car, forward and backward.
    ReedsShepp,
}

/// The word of a path, e.g. `"LSR"` (Dubins, Markov) or `"L+S-R-"`
/// (Reeds–Shepp, with the gear after each letter). Stored inline, no
/// allocation; compares equal to `&str`.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Word {
    buf: [u8; 2 * MAX_SEGMENTS],
    len: u8,
}

impl Word {
    /// The word as a string slice.
    pub fn as_str(&self) -> &str {
        // Only ASCII letters and signs are ever written into `buf`.
        std::str::from_utf8(&self.buf[..self.len as usize]).unwrap_or("")
    }
}

impl fmt::Display for Word {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Debug for Word {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

impl PartialEq<str> for Word {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for Word {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl Serialize for Word {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

/// A path of the car: a start pose, a turning radius and up to
/// [`MAX_SEGMENTS`] segments, stored inline (no allocation; `Path` is `Copy`).
///
/// Zero-length segments are kept, so the word names the family that
/// produced the path (e.g. `LSL` with a zero straight).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Path {
    start: Pose,
    radius: f64,
    model: Model,
    segments: [Segment; MAX_SEGMENTS],
    n: u8,
}

const NO_SEGMENT: Segment = Segment {
    steer: Steer::Straight,
    gear: Gear::Forward,
    length: 0.0,
};

impl Path {
    /// A path from explicit segments. Lengths must be finite and `≥ 0`
    /// (negative lengths are taken as `0`); at most [`MAX_SEGMENTS`]
    /// segments are kept.
    pub fn from_segments(start: Pose, radius: f64, model: Model, segments: &[Segment]) -> Path {
        let mut segs = [NO_SEGMENT; MAX_SEGMENTS];
        let n = segments.len().min(MAX_SEGMENTS);
        for (d, s) in segs.iter_mut().zip(segments) {
            *d = Segment {
                length: s.length.max(0.0),
                ..*s
            };
        }
        Path {
            start,
            radius,
            model,
            segments: segs,
            n: n as u8,
        }
    }

    /// Build from steering letters and signed lengths in units of `R`: the
    /// gear is the sign; a zero length takes the gear of its neighbour, so it
    /// adds no cusp.
    pub(crate) fn from_signed(
        start: Pose,
        radius: f64,
        model: Model,
        steer: &[Steer],
        lens: &[f64],
    ) -> Path {
        let mut segs = [NO_SEGMENT; MAX_SEGMENTS];
        let n = steer.len().min(lens.len()).min(MAX_SEGMENTS);
        if lens[..n].iter().all(|&l| l >= 0.0) {
            // Forward only (Dubins, Markov): no gears to infer.
            for i in 0..n {
                segs[i] = Segment {
                    steer: steer[i],
                    gear: Gear::Forward,
                    length: lens[i] * radius,
                };
            }
            return Path {
                start,
                radius,
                model,
                segments: segs,
                n: n as u8,
            };
        }
        let mut gears = [None; MAX_SEGMENTS];
        for i in 0..n {
            gears[i] = if lens[i] > 0.0 {
                Some(Gear::Forward)
            } else if lens[i] < 0.0 {
                Some(Gear::Backward)
            } else {
                None
            };
        }
        // Fill zero-length gears from the previous, then the next, segment.
        for i in 1..n {
            if gears[i].is_none() {
                gears[i] = gears[i - 1];
            }
        }
        for i in (0..n.saturating_sub(1)).rev() {
            if gears[i].is_none() {
                gears[i] = gears[i + 1];
            }
        }
        for i in 0..n {
            segs[i] = Segment {
                steer: steer[i],
                gear: gears[i].unwrap_or(Gear::Forward),
                length: lens[i].abs() * radius,
            };
        }
        Path {
            start,
            radius,
            model,
            segments: segs,
            n: n as u8,
        }
    }

    /// The empty path at `start` (length 0, no segments).
    pub fn empty(start: Pose, radius: f64, model: Model) -> Path {
        Path {
            start,
            radius,
            model,
            segments: [NO_SEGMENT; MAX_SEGMENTS],
            n: 0,
        }
    }

    /// The start pose.
    pub fn start(&self) -> Pose {
        self.start
    }

    /// The minimal turning radius `R` the path was planned for.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The problem this path solves.
    pub fn model(&self) -> Model {
        self.model
    }

    /// The segments in driving order.
    pub fn segments(&self) -> &[Segment] {
        &self.segments[..self.n as usize]
    }

    /// Total length `Σ ℓᵢ` (for unit speed, also the time).
    pub fn length(&self) -> f64 {
        self.segments().iter().map(|s| s.length).sum()
    }

    /// Length driven forward.
    pub fn forward_length(&self) -> f64 {
        self.segments()
            .iter()
            .filter(|s| s.gear == Gear::Forward)
            .map(|s| s.length)
            .sum()
    }

    /// Length driven backward.
    pub fn reverse_length(&self) -> f64 {
        self.segments()
            .iter()
            .filter(|s| s.gear == Gear::Backward)
            .map(|s| s.length)
            .sum()
    }

    /// Number of cusps (gear changes between consecutive segments of
    /// positive length).
    pub fn cusps(&self) -> usize {
        let mut last = None;
        let mut n = 0;
        for s in self.segments().iter().filter(|s| s.length > 0.0) {
            if let Some(g) = last
                && g != s.gear
            {
                n += 1;
            }
            last = Some(s.gear);
        }
        n
    }

    /// The word, e.g. `LSR` for Dubins and Markov paths and `L+S-R-` for
    /// Reeds–Shepp paths.
    pub fn word(&self) -> Word {
        let mut w = Word {
            buf: [0; 2 * MAX_SEGMENTS],
            len: 0,
        };
        let signs = self.model == Model::ReedsShepp;
        for s in self.segments() {
            w.buf[w.len as usize] = s.steer.letter() as u8;
            w.len += 1;
            if signs {
                w.buf[w.len as usize] = if s.gear == Gear::Forward { b'+' } else { b'-' };
                w.len += 1;
            }
        }
        w
    }

    /// The pose at the end, by exact integration from the start; heading in
    /// `(−π, π]`.
    pub fn end_pose(&self) -> Pose {
        let mut p = self.start;
        for s in self.segments() {
            p = s.end(p, self.radius);
        }
        p.normalized()
    }

    /// The pose after driving an arc length `s` (clamped to
    /// `[0, length()]`); heading in `(−π, π]`.
    pub fn pose_at(&self, s: f64) -> Pose {
        let mut p = self.start;
        let mut rest = if s.is_nan() { 0.0 } else { s.max(0.0) };
        for seg in self.segments() {
            if rest <= seg.length {
                return seg.advance(p, self.radius, rest).normalized();
            }
            rest -= seg.length;
            p = seg.end(p, self.radius);
        }
        p.normalized()
    }

    /// Poses at arc lengths `0, step, 2·step, …` and at the end (the end is
    /// always the last pose, the start the first).
    pub fn sample(&self, step: f64) -> Result<Vec<Pose>, Error> {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::InvalidStep { step });
        }
        let length = self.length();
        let count = (length / step).floor();
        if count.is_nan() || count >= MAX_SAMPLES as f64 {
            return Err(Error::TooManySamples {
                length,
                step,
                max: MAX_SAMPLES,
            });
        }
        let count = count as usize;
        let mut out = Vec::with_capacity(count + 2);
        // Walk the segments once instead of calling pose_at per sample.
        let mut seg_start = self.start;
        let mut seg_offset = 0.0;
        let mut idx = 0;
        let segs = self.segments();
        for i in 0..=count {
            let s = i as f64 * step;
            while idx < segs.len() && s > seg_offset + segs[idx].length {
                seg_start = segs[idx].end(seg_start, self.radius);
                seg_offset += segs[idx].length;
                idx += 1;
            }
            let p = match segs.get(idx) {
                Some(seg) => seg.advance(seg_start, self.radius, s - seg_offset),
                None => seg_start,
            };
            out.push(p.normalized());
        }
        let end = self.end_pose();
        if length - count as f64 * step > 1e-12 * (1.0 + length) || out.is_empty() {
            out.push(end);
        } else if let Some(last) = out.last_mut() {
            *last = end;
        }
        Ok(out)
    }

    /// The path sampled at the arc-length spacing `ds` with curvature,
    /// gear and (after
    /// [`time_parametrize`](hitch_core::trajectory::Trajectory::time_parametrize))
    /// a speed profile ([`hitch_core::trajectory`]). Poses are exact (the
    /// chord form of [`Segment::advance`]); every segment end is a
    /// breakpoint; `κ = k/R` per segment (`k` the steering sign, whatever
    /// the gear). A reverse remnant shorter than
    /// [`MIN_RUN`](hitch_core::trajectory::MIN_RUN) makes no cusp.
    ///
    /// ```
    /// use hitch_car::{Pose, reeds_shepp};
    /// let p = reeds_shepp::shortest(Pose::ORIGIN, Pose::new(0.0, 1.0, 0.0), 1.0)?;
    /// let tr = p.resample(0.1)?;
    /// assert_eq!(tr.cusps().len(), p.cusps());
    /// assert!(tr.samples().last().unwrap().x.abs() < 1e-12);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`TrajectoryError`](hitch_core::trajectory::TrajectoryError) for a
    /// `ds` not finite and `> 0`, or too many samples.
    pub fn resample(
        &self,
        ds: f64,
    ) -> Result<hitch_core::trajectory::Trajectory, hitch_core::trajectory::TrajectoryError> {
        Path::resample_chain(std::slice::from_ref(self), ds)
    }

    /// Paths driven one after the other (each from its own start, as the
    /// pieces of a planned path), sampled as one trajectory
    /// ([`Path::resample`]).
    ///
    /// # Errors
    /// As [`Path::resample`]; an empty slice.
    pub fn resample_chain(
        paths: &[Path],
        ds: f64,
    ) -> Result<hitch_core::trajectory::Trajectory, hitch_core::trajectory::TrajectoryError> {
        use hitch_core::trajectory::{Point, Stretch, Trajectory};
        // (segment, its start pose, radius) in driving order.
        let mut segs: Vec<(Segment, Pose, f64)> = vec![];
        for p in paths {
            let mut q = p.start;
            for s in p.segments() {
                segs.push((*s, q, p.radius));
                q = s.end(q, p.radius);
            }
            if p.segments().is_empty() {
                segs.push((NO_SEGMENT, p.start, p.radius));
            }
        }
        let stretches: Vec<Stretch> = segs
            .iter()
            .map(|(s, _, _)| Stretch {
                length: s.length,
                gear: if s.gear == Gear::Forward { 1 } else { -1 },
            })
            .collect();
        Trajectory::build(&stretches, ds, |k, l| {
            let (seg, from, r) = segs[k];
            let q = seg.advance(from, r, l).normalized();
            Ok::<_, std::convert::Infallible>(Point::new(q.x, q.y, q.theta, seg.steer.sign() / r))
        })
    }

    /// The cost `forward_length + reverse_factor · reverse_length +
    /// gear_change · cusps()` (see [`crate::reeds_shepp::Cost`]).
    pub fn cost(&self, reverse_factor: f64, gear_change: f64) -> f64 {
        self.forward_length()
            + reverse_factor * self.reverse_length()
            + gear_change * self.cusps() as f64
    }

    /// `true` if the path, integrated from its start, ends within
    /// `tol · (1 + length/R)·R` of `goal` in position and `tol · (1 + length/R)`
    /// in heading.
    pub fn reaches(&self, goal: Pose, tol: f64) -> bool {
        let e = self.end_pose();
        let scale = 1.0 + self.length() / self.radius;
        e.distance(goal) <= tol * scale * self.radius
            && wrap_pi(e.theta - goal.theta).abs() <= tol * scale
    }
}

impl fmt::Display for Path {
    /// `word length [segments]`, e.g. `LSR 5.1416 [L 1.5708, S 2, R 1.5708]`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = f.precision().unwrap_or(6);
        write!(f, "{} {:.p$} [", self.word(), self.length())?;
        for (i, s) in self.segments().iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            let sign = if self.model == Model::ReedsShepp {
                if s.gear == Gear::Forward { "+" } else { "-" }
            } else {
                ""
            };
            write!(f, "{}{} {:.p$}", s.steer.letter(), sign, s.length)?;
        }
        f.write_str("]")
    }
}

impl Serialize for Path {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct View<'a> {
            model: Model,
            word: Word,
            length: f64,
            radius: f64,
            start: Pose,
            end: Pose,
            cusps: usize,
            segments: &'a [Segment],
        }
        View {
            model: self.model,
            word: self.word(),
            length: self.length(),
            radius: self.radius,
            start: self.start,
            end: self.end_pose(),
            cusps: self.cusps(),
            segments: self.segments(),
        }
        .serialize(s)
    }
}

/// Up to `N` paths sorted by length, stored inline. Dereferences to `[Path]`.
#[derive(Debug, Clone, Copy)]
pub struct Candidates<const N: usize> {
    paths: [Path; N],
    len: usize,
}

impl<const N: usize> Candidates<N> {
    pub(crate) fn new() -> Self {
        Candidates {
            paths: [Path::empty(Pose::ORIGIN, 1.0, Model::Dubins); N],
            len: 0,
        }
    }

    pub(crate) fn push(&mut self, p: Path) {
        if self.len < N {
            self.paths[self.len] = p;
            self.len += 1;
        }
    }

    pub(crate) fn sort_by_length(&mut self) {
        self.paths[..self.len].sort_by(|a, b| a.length().total_cmp(&b.length()));
    }
}

impl<const N: usize> Deref for Candidates<N> {
    type Target = [Path];
    fn deref(&self) -> &[Path] {
        &self.paths[..self.len]
    }
}

/// Integrate signed lengths (units of R) from the origin with radius 1.
#[inline]
pub(crate) fn end_normalized(steer: &[Steer], lens: &[f64]) -> Pose {
    let mut p = Pose::ORIGIN;
    for (s, &l) in steer.iter().zip(lens) {
        p = advance_signed(p, s.sign(), l, 1.0);
    }
    p
}

/// A normalized goal with the sine and cosine of its heading, computed once
/// per query and shared by the formulas and the check.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Goal {
    pub pose: Pose,
    pub sp: f64,
    pub cp: f64,
}

impl Goal {
    #[inline]
    pub(crate) fn new(pose: Pose) -> Goal {
        let (sp, cp) = pose.theta.sin_cos();
        Goal { pose, sp, cp }
    }
}

/// `true` if the signed lengths drive the origin to `goal` (units of R)
/// within [`END_TOL`] `· (1 + L)`.
///
/// The heading is checked first (it is the sum `Σ kᵢ ℓᵢ`); the positions
/// are then integrated exactly, `Δ = k (sin θ₁ − sin θ₀, cos θ₀ − cos θ₁)` per
/// arc, with `sin, cos` of every junction heading evaluated directly except
/// after the last arc, whose heading is the goal's (just checked), so a
/// `CSC` word costs one `sin_cos`. The absolute error, a few ulps per
/// segment, is all a check at `1e-10` needs; [`Path::end_pose`] uses the
/// chord form, accurate also relatively.
#[inline]
pub(crate) fn verify(steer: &[Steer], lens: &[f64], goal: &Goal) -> bool {
    let mut th = 0.0f64;
    let mut l_total = 0.0;
    let mut last_arc = None;
    for (i, (st, &l)) in steer.iter().zip(lens).enumerate() {
        l_total += l.abs();
        let k = st.sign();
        if k != 0.0 {
            th += k * l;
            last_arc = Some(i);
        }
    }
    let tol = END_TOL * (1.0 + l_total);
    if wrap_pi(th - goal.pose.theta).abs() > tol {
        return false;
    }
    let (mut x, mut y) = (0.0f64, 0.0f64);
    let (mut s, mut c) = (0.0f64, 1.0f64);
    let mut th = 0.0f64;
    for (i, (st, &l)) in steer.iter().zip(lens).enumerate() {
        let k = st.sign();
        if k == 0.0 {
            x += l * c;
            y += l * s;
        } else {
            th += k * l;
            let (s1, c1) = if Some(i) == last_arc {
                (goal.sp, goal.cp)
            } else {
                th.sin_cos()
            };
            x += k * (s1 - s);
            y += k * (c - c1);
            s = s1;
            c = c1;
        }
    }
    (x - goal.pose.x).abs() <= tol && (y - goal.pose.y).abs() <= tol
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these tests
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn quarter_turns() {
        let r = 2.0;
        let l = Segment {
            steer: Steer::Left,
            gear: Gear::Forward,
            length: r * FRAC_PI_2,
        };
        let e = l.end(Pose::ORIGIN, r);
        assert!(
            (e.x - 2.0).abs() < 1e-15
                && (e.y - 2.0).abs() < 1e-15
                && (e.theta - FRAC_PI_2).abs() < 1e-15
        );
        let rb = Segment {
            steer: Steer::Right,
            gear: Gear::Backward,
            length: r * FRAC_PI_2,
        };
        let e = rb.end(Pose::ORIGIN, r);
        // Backing with the wheels right: the right circle, centre (0, −2).
        assert!(
            (e.x + 2.0).abs() < 1e-15
                && (e.y + 2.0).abs() < 1e-15
                && (e.theta - FRAC_PI_2).abs() < 1e-15
        );
    }

    #[test]
    fn word_cusps_and_sampling() {
        let p = Path::from_signed(
            Pose::ORIGIN,
            1.0,
            Model::ReedsShepp,
            &[Steer::Left, Steer::Straight, Steer::Right],
            &[1.0, -2.0, 0.0],
        );
        assert_eq!(p.word(), "L+S-R-");
        assert_eq!(p.cusps(), 1);
        assert!((p.length() - 3.0).abs() < 1e-15);
        let s = p.sample(0.5).unwrap();
        assert_eq!(s.len(), 7);
        assert_eq!(*s.last().unwrap(), p.end_pose());
        for (i, q) in s.iter().enumerate() {
            let r = p.pose_at(i as f64 * 0.5);
            assert!(q.distance(r) < 1e-14);
        }
        assert!(p.sample(0.0).is_err());
        assert!(p.sample(1e-300).is_err());
        let circle = Path::from_signed(
            Pose::ORIGIN,
            1.0,
            Model::Dubins,
            &[Steer::Left],
            &[2.0 * PI],
        );
        assert!(circle.end_pose().distance(Pose::ORIGIN) < 1e-15);
        assert_eq!(circle.word(), "L");
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // grid positions are exact multiples of ds
mod trajectory_tests {
    use super::*;
    use hitch_core::Rng;
    use hitch_core::trajectory::Limits;

    fn random_path(rng: &mut Rng) -> Path {
        let a = Pose::new(
            rng.uniform(-5.0, 5.0),
            rng.uniform(-5.0, 5.0),
            rng.uniform(-3.0, 3.0),
        );
        let b = Pose::new(
            rng.uniform(-5.0, 5.0),
            rng.uniform(-5.0, 5.0),
            rng.uniform(-3.0, 3.0),
        );
        crate::reeds_shepp::shortest(a, b, rng.uniform(0.5, 3.0)).unwrap()
    }

    /// 300 seeded Reeds–Shepp paths: the grid is exact, re-integrating the
    /// sampled controls (constant κ and gear per interval) reproduces every
    /// sample to 1e-12·(1 + L), cusps are the path's, and the time
    /// parametrization keeps every limit.
    #[test]
    fn resampled_paths_are_exact_and_keep_the_limits() {
        let mut rng = Rng::new(16);
        let mut worst = 0.0f64;
        for case in 0..300 {
            let p = random_path(&mut rng);
            let ds = rng.uniform(0.01, 0.5);
            let mut tr = p.resample(ds).unwrap();
            let s = tr.samples();
            let b = tr.breakpoints();
            assert_eq!(tr.cusps().len(), p.cusps(), "case {case}");
            assert_eq!(s[0].x, p.start().x);
            let e = p.end_pose();
            let last = s.last().unwrap();
            assert!((last.x - e.x).hypot(last.y - e.y) <= 1e-12 * (1.0 + p.length()));
            for i in 0..s.len() - 1 {
                if !(b.contains(&i) || b.contains(&(i + 1))) {
                    let k = (s[i].s / ds).round();
                    assert_eq!(s[i].s, k * ds, "case {case} sample {i}");
                    assert_eq!(s[i + 1].s, (k + 1.0) * ds, "case {case} sample {i}");
                }
                // Re-integrate the interval with the sample's controls.
                let steer = s[i].kappa * p.radius();
                let l = f64::from(s[i].gear) * (s[i + 1].s - s[i].s);
                let q = advance_signed(Pose::new(s[i].x, s[i].y, s[i].theta), steer, l, p.radius());
                let d = (q.x - s[i + 1].x).hypot(q.y - s[i + 1].y);
                worst = worst.max(d / (1.0 + p.length()));
            }
            let limits = Limits {
                v_forward: rng.uniform(0.5, 3.0),
                v_reverse: rng.uniform(0.2, 1.0),
                a_max: rng.uniform(0.2, 2.0),
                a_lateral: rng.uniform(0.2, 2.0),
                steer_rate: if case % 2 == 0 {
                    rng.uniform(0.1, 1.0)
                } else {
                    f64::INFINITY
                },
                yaw_rate: rng.uniform(0.3, 2.0),
            };
            tr.time_parametrize(&limits).unwrap();
            assert!(tr.limit_violation(&limits) <= 0.0, "case {case}");
            assert!(tr.duration().is_finite() && tr.duration() > 0.0 || p.length() == 0.0);
        }
        assert!(worst <= 1e-12, "{worst:e}");
    }

    /// A forward path with a 4.4e-15 m reverse remnant at the goal has no
    /// cusp as a driver feels it, and its last sample is the exact end.
    #[test]
    fn a_reverse_remnant_makes_no_cusp() {
        let segs = [
            Segment {
                steer: Steer::Left,
                gear: Gear::Forward,
                length: 2.0,
            },
            Segment {
                steer: Steer::Straight,
                gear: Gear::Backward,
                length: 4.4e-15,
            },
        ];
        let p = Path::from_segments(Pose::ORIGIN, 1.0, Model::ReedsShepp, &segs);
        let tr = p.resample(0.3).unwrap();
        assert!(tr.cusps().is_empty());
        assert!(tr.samples().iter().all(|q| q.gear == 1));
        let last = tr.samples().last().unwrap();
        assert_eq!((last.x, last.y), (p.end_pose().x, p.end_pose().y));
        assert!(p.resample(0.0).is_err() && p.resample(f64::NAN).is_err());
    }
}
