//! The error type of the crate.

/// Everything that can go wrong in `hitch-se2`. Every variant carries the
/// offending values.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An input number that must be finite is NaN or infinite.
    #[error("{what} = {value} is not finite")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The weight α of the SE(2) length ∫√(u₁² + α²u₂²) must be finite and > 0.
    #[error("the weight alpha must be finite and > 0, got {alpha}")]
    InvalidAlpha {
        /// α as given.
        alpha: f64,
    },
    /// A covector is not on the level H = ½ (or has a non-finite entry).
    #[error(
        "the covector (h1, h2, h3) = ({h1}, {h2}, {h3}) is not valid (not finite, or h1 = h2 = 0)"
    )]
    InvalidCovector {
        /// h₁ given (γ₀ for [`from_pendulum`](crate::se2::Covector::from_pendulum)).
        h1: f64,
        /// h₂ given.
        h2: f64,
        /// h₃ given (c₀ for `from_pendulum`).
        h3: f64,
    },
    /// A time or length must be finite and ≥ 0 (> 0 for the elastica length).
    #[error("the {what} must be finite and positive, got {value}")]
    InvalidLength {
        /// `"time"` or `"length"`.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter is outside its domain (e.g. the complementary elliptic
    /// parameter m_c of [`Elastica::from_elliptic`](crate::elastica::Elastica::from_elliptic)).
    #[error("the {what} = {value} is outside its domain")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The elastica of length `length` cannot reach the point at distance
    /// `distance` (only the straight line reaches distance = length, with θ₁ = 0).
    #[error("the point at distance {distance} is out of reach for an elastica of length {length}")]
    OutOfReach {
        /// |(x₁, y₁)|.
        distance: f64,
        /// The length L.
        length: f64,
    },
    /// The numerical search found no extremal satisfying the boundary
    /// conditions (never observed in the measured sweeps: `crates/se2/RESULTS.md`).
    #[error("no extremal found to ({x}, {y}, {theta})")]
    NotFound {
        /// Target x.
        x: f64,
        /// Target y.
        y: f64,
        /// Target θ.
        theta: f64,
    },
}
