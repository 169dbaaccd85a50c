//! The crate's single error type.

/// Everything that can go wrong in `hitch-trailer`.
///
/// Variants carry the offending values so that a message is useful without
/// a debugger. The enum is `#[non_exhaustive]`: match with a wildcard arm.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrailerError {
    /// A robot length is not finite, or `l_t ≤ 0`, or `l_r < 0`.
    #[error("invalid robot length {name} = {value}: need finite l_t > 0 and finite l_r >= 0")]
    InvalidLength {
        /// `"l_r"` or `"l_t"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A pose coordinate is NaN or infinite.
    #[error("pose coordinate {name} = {value} is not finite")]
    NonFinitePose {
        /// `"x"`, `"y"`, `"theta"` or `"phi"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// Some other numeric input (a tolerance, a dilation factor, a control
    /// value, a time, …) is out of its domain.
    #[error("invalid input {name} = {value}: {reason}")]
    InvalidInput {
        /// Which input.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value should satisfy.
        reason: &'static str,
    },
    /// A control table is malformed (lengths differ, fewer than two knots,
    /// times not strictly increasing, values not finite).
    #[error("invalid control table: {reason} (at index {index})")]
    InvalidControlTable {
        /// What is wrong.
        reason: &'static str,
        /// The first offending index.
        index: usize,
    },
    /// The frame `[X1 X2 X3 X4]` is singular at this trailer angle:
    /// `l_t + l_r cos φ = 0` (possible only when `l_r ≥ l_t`).
    #[error(
        "singular frame at phi = {phi}: l_t + l_r cos(phi) = {value} (l_r = {l_r}, l_t = {l_t})"
    )]
    SingularFrame {
        /// The trailer angle.
        phi: f64,
        /// The value of `l_t + l_r cos φ`.
        value: f64,
        /// Robot hitch offset.
        l_r: f64,
        /// Trailer length.
        l_t: f64,
    },
    /// The control law returned a NaN or infinite value.
    #[error("control law returned a non-finite value ({u1}, {u2}) at t = {t}")]
    NonFiniteControl {
        /// Time of the evaluation.
        t: f64,
        /// First control.
        u1: f64,
        /// Second control.
        u2: f64,
    },
    /// The integrator could not meet the tolerance: the step size
    /// underflowed or the step budget was used up.
    #[error("integration failed at t = {t}: {reason} (step size {h}, {steps} steps)")]
    IntegrationFailed {
        /// Time reached.
        t: f64,
        /// Last step size tried.
        h: f64,
        /// Steps taken so far.
        steps: usize,
        /// Why it stopped.
        reason: &'static str,
    },
    /// The caller's deadline ([`crate::SimOptions::deadline`]) passed during
    /// the integration. It is checked every
    /// [`crate::prec::DEADLINE_CHECK_STEPS`] attempted steps (a count: a
    /// deadline already passed stops a simulation after that many steps,
    /// and one of fewer steps finishes).
    #[error("time limit reached during the simulation at t = {t} ({steps} steps)")]
    TimeLimit {
        /// Time reached.
        t: f64,
        /// Steps taken so far.
        steps: usize,
    },
    /// A pose outside the domain of the second-kind chart
    /// ([`crate::coords::SecondKindFrame`]): the inverse of its map `Ψ`,
    /// continued from the chart's centre along the segment to the pose,
    /// stops at the fraction `tau` of the segment. `det_ratio` is
    /// `det DΨ` there over `det DΨ` at the centre (near 0 at a fold).
    #[error(
        "pose outside the second-kind chart's domain: the inverse continued from the centre stops at tau = {tau} of the segment ({reason}; det DPsi ratio {det_ratio:e})"
    )]
    OutsideChart {
        /// How far along the segment from the centre the inverse reaches.
        tau: f64,
        /// `det DΨ` where the continuation stops, over its value at the
        /// centre.
        det_ratio: f64,
        /// Why it stops.
        reason: &'static str,
    },
    /// A time outside the trajectory's interval was asked for.
    #[error("time {t} is outside the trajectory interval [{t0}, {t1}]")]
    TimeOutOfRange {
        /// The requested time.
        t: f64,
        /// Start of the interval.
        t0: f64,
        /// End of the interval.
        t1: f64,
    },
}
