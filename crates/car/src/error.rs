//! The error type of the crate.

/// Everything that can go wrong in `hitch-car`. Every variant carries the
/// offending values.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A pose has a NaN or infinite coordinate.
    #[error("the {which} pose ({x}, {y}, {theta}) is not finite")]
    NonFinitePose {
        /// `"start"`, `"goal"` or `"frame"`.
        which: &'static str,
        /// The x coordinate given.
        x: f64,
        /// The y coordinate given.
        y: f64,
        /// The heading given.
        theta: f64,
    },
    /// A goal point (Markov's problem) has a NaN or infinite coordinate.
    #[error("the goal point ({x}, {y}) is not finite")]
    NonFinitePoint {
        /// The x coordinate given.
        x: f64,
        /// The y coordinate given.
        y: f64,
    },
    /// The turning radius is not a finite positive number.
    #[error("the turning radius must be finite and > 0, got {radius}")]
    InvalidRadius {
        /// The radius given.
        radius: f64,
    },
    /// The query is finite but its scaled coordinates `(goal − start)/R`
    /// overflow `f64`.
    #[error("the query overflows f64: goal − start = ({dx}, {dy}) with radius {radius}")]
    Overflow {
        /// `goal.x − start.x` as computed.
        dx: f64,
        /// `goal.y − start.y` as computed.
        dy: f64,
        /// The radius given.
        radius: f64,
    },
    /// The path length in units of the poses, `R` times the normalized
    /// length, overflows `f64` (a radius near `f64::MAX`).
    #[error("the path length {normalized_length} · R overflows f64 for R = {radius}")]
    LengthOverflow {
        /// The length in units of `R`.
        normalized_length: f64,
        /// The radius given.
        radius: f64,
    },
    /// A finite input outside the solvers' domain (`crate::prec`:
    /// `|x|, |y| ≤ 1e6`, `|θ| ≤ 1e6`, `R ∈ [1e-6, 1e6]`).
    #[error("{field} = {value} is outside the domain {domain}")]
    OutOfDomain {
        /// The input, e.g. `"goal.x"`, `"start.theta"`, `"radius"`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The domain, e.g. `"|x| <= 1e6"`.
        domain: &'static str,
    },
    /// The sampling step is not a finite positive number.
    #[error("the sampling step must be finite and > 0, got {step}")]
    InvalidStep {
        /// The step given.
        step: f64,
    },
    /// Sampling would produce more than [`crate::prec::MAX_SAMPLES`] poses.
    #[error("sampling a path of length {length} at step {step} gives more than {max} poses")]
    TooManySamples {
        /// The path length.
        length: f64,
        /// The step given.
        step: f64,
        /// The limit.
        max: usize,
    },
    /// A cost weight is negative or not finite.
    #[error(
        "invalid cost weights: reverse factor {reverse_factor}, gear change penalty {gear_change}"
    )]
    InvalidCost {
        /// The factor on reverse length given.
        reverse_factor: f64,
        /// The penalty per gear change given.
        gear_change: f64,
    },
    /// No candidate word passed the integration check. This is a bug in
    /// hitch (the families are complete); it is reported instead of returning
    /// a path that misses the goal.
    #[error(
        "no candidate path reaches the goal ({x}, {y}, {theta}) (normalized to R = 1); please report"
    )]
    NoPath {
        /// The goal x in the start frame, in units of R.
        x: f64,
        /// The goal y in the start frame, in units of R.
        y: f64,
        /// The goal heading in the start frame.
        theta: f64,
    },
}

impl From<hitch_core::NonFinitePose> for Error {
    fn from(e: hitch_core::NonFinitePose) -> Self {
        Error::NonFinitePose {
            which: e.which,
            x: e.x,
            y: e.y,
            theta: e.theta,
        }
    }
}
