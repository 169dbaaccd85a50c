//! The steering output a truck can follow: a [`TractorPath`] sampled at a
//! fixed arc-length spacing of the tractor's rear axle, with the steering
//! angle, the gear and the trailer's pose per sample, and a speed profile
//! under the vehicle's steering-rate limit.
//!
//! The samples are `hitch_core::trajectory` samples (the one trajectory
//! type of hitch): `s` the rear axle's travel, `x, y, θ` its pose, `κ` the
//! piece's curvature, `gear` `±1`, `delta` the steering angle
//! `δ = atan(L κ)`, and `trailer` the joint angle `φ` with the trailer
//! axle's pose. Every piece end is sampled twice (before and after), so a
//! change of curvature or gear always has its own pair of rows.
//!
//! The curvature of a [`TractorPath`] is constant on each piece, so the
//! steering wheel only turns where two pieces meet: with a steering-rate
//! limit ([`Tractor::max_steer_rate`]) the truck stops there and re-steers
//! at rest, which [`TractorPath::trajectory`] times as
//! `|Δδ| / max_steer_rate` seconds at the same `s`.

use hitch_core::trajectory::{Limits, Point, Stretch, TrailerSample, Trajectory, TrajectoryError};

use crate::{Tractor, TractorPath};

impl TractorPath {
    /// The path sampled every `ds` metres of rear-axle travel (the
    /// conventions of `hitch_core::trajectory`): tractor poses and trailer
    /// angle in closed form ([`crate::Piece::state_at`]), `κ` and
    /// `δ = atan(L κ)` of each piece, both ends of every piece included. Not yet timed (`t = v = a = 0`).
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidInput`] for `ds` not finite and `> 0`, a
    /// piece length or curvature that is not finite, or a path without
    /// pieces; [`TrajectoryError::TooManySamples`].
    pub fn resample(&self, v: &Tractor, ds: f64) -> Result<Trajectory, TrajectoryError> {
        if let Some(p) = self
            .pieces
            .iter()
            .find(|p| !(p.length.is_finite() && p.curvature.is_finite()))
        {
            let (name, value) = if p.length.is_finite() {
                ("curvature", p.curvature)
            } else {
                ("length", p.length)
            };
            return Err(TrajectoryError::InvalidInput {
                name,
                value,
                reason: "a piece's length and curvature must be finite",
            });
        }
        let stretches: Vec<Stretch> = self
            .pieces
            .iter()
            .map(|p| Stretch {
                length: p.length.abs(),
                gear: p.gear(),
            })
            .collect();
        // The state at the start of every piece, chained as `end` does.
        let mut starts = Vec::with_capacity(self.pieces.len() + 1);
        let mut q = self.start;
        starts.push(q);
        for p in &self.pieces {
            q = p.state_at(v, q, p.length);
            starts.push(q);
        }
        let mut tr = Trajectory::build(&stretches, ds, |k, l| {
            let p = self.pieces[k];
            // Piece ends are the chained states; inside, the closed form
            // from the piece's start.
            let st = if l >= p.length.abs() {
                starts[k + 1]
            } else {
                p.state_at(v, starts[k], p.length.signum() * l)
            };
            let tp = st.trailer_pose(v);
            Ok::<_, std::convert::Infallible>(Point {
                x: st.x,
                y: st.y,
                theta: st.theta,
                kappa: p.curvature,
                trailer: Some(TrailerSample {
                    phi: st.phi,
                    x: tp[0],
                    y: tp[1],
                    theta: tp[2],
                }),
            })
        })?;
        tr.set_wheelbase(v.wheelbase)?;
        Ok(tr)
    }

    /// [`TractorPath::resample`], then the speed profile under `limits` and
    /// the vehicle's steering-rate limit `max_steer_rate` (if any): the
    /// truck stops at every cusp, at both ends and wherever the steering
    /// angle changes between two pieces, and re-steers at rest
    /// (`hitch_core::trajectory::Trajectory::time_parametrize_steered`).
    ///
    /// # Errors
    /// As [`TractorPath::resample`]; [`TrajectoryError::InvalidInput`] for
    /// invalid limits.
    ///
    /// ```
    /// use hitch_core::trajectory::Limits;
    /// use hitch_tractor::{Piece, State, Tractor, TractorPath};
    ///
    /// let mut truck = Tractor::semi_trailer();
    /// truck.max_steer_rate = Some(0.4); // rad/s
    /// let k = truck.max_curvature();
    /// let path = TractorPath {
    ///     start: State::new(0.0, 0.0, 0.0, 0.0),
    ///     pieces: vec![
    ///         Piece { length: 6.0, curvature: 0.0 },
    ///         Piece { length: 4.0, curvature: k },
    ///         Piece { length: -5.0, curvature: -k },
    ///     ],
    /// };
    /// let tr = path.trajectory(&truck, 0.5, &Limits::default())?;
    /// let max_delta = tr.samples().iter().filter_map(|p| p.delta).fold(0.0, |m, d| d.abs().max(m));
    /// assert!(max_delta <= truck.max_steer + 1e-12);
    /// assert!(tr.steer_rate_violation(0.4) <= 0.0);
    /// assert_eq!(tr.cusps().len(), 1);
    /// # Ok::<(), hitch_core::trajectory::TrajectoryError>(())
    /// ```
    pub fn trajectory(
        &self,
        v: &Tractor,
        ds: f64,
        limits: &Limits,
    ) -> Result<Trajectory, TrajectoryError> {
        let mut tr = self.resample(v, ds)?;
        tr.time_parametrize_steered(limits, v.max_steer_rate.unwrap_or(f64::INFINITY))?;
        Ok(tr)
    }
}
