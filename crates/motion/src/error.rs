//! The crate's error type.

/// Everything that can go wrong when planning among obstacles. Variants
/// name the offending field and carry the values; the messages of the
/// variants shared with [`hitch_world::Error`] read the same.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The world, the scenario or a footprint is invalid (from
    /// `hitch-world`).
    #[error(transparent)]
    World(#[from] hitch_world::Error),
    /// A field has a value outside its domain (non-finite, non-positive,
    /// an empty list of motions, …).
    #[error("invalid `{field}`: {reason}")]
    Invalid {
        /// Name of the field, e.g. `margin`.
        field: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The start or goal collides or keeps less than the margin.
    #[error("`{field}` pose collides: {what}")]
    Collides {
        /// `start` or `goal`.
        field: &'static str,
        /// What it hits, or which clearance is below the margin.
        what: String,
    },
    /// The planner found no collision-free path.
    #[error("no path found: {reason}")]
    NoPath {
        /// Which stage failed (holonomic search, subdivision, time limit).
        reason: String,
    },
    /// The resolution-complete search ([`crate::hybrid`], Hybrid A*)
    /// closed every state reachable from the start at its finest
    /// resolution without reaching the goal: no path exists at that
    /// resolution (a path may still pass between the cells).
    #[error("no path at resolution {resolution} m (hybrid A* closed {closed} states)")]
    NoPathAtResolution {
        /// The planar cell size of the finest level (metres).
        resolution: f64,
        /// States closed (expanded) at that level.
        closed: usize,
    },
    /// A planner was given a vehicle it does not plan (only the
    /// per-vehicle compatibility functions return it; [`crate::plan`]
    /// dispatches on the vehicle).
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// Reeds–Shepp steering or path sampling failed (bad numbers).
    #[error(transparent)]
    Car(#[from] hitch_car::Error),
    /// Exact steering of the robot with a trailer failed (bad numbers).
    #[error(transparent)]
    Planner(#[from] hitch_planner::PlannerError),
    /// The trailer model or its simulation failed (bad numbers).
    #[error(transparent)]
    Trailer(#[from] hitch_trailer::TrailerError),
}

impl From<hitch_core::NonFinitePose> for Error {
    /// A non-finite start or goal is the car's [`hitch_car::Error::NonFinitePose`].
    fn from(e: hitch_core::NonFinitePose) -> Self {
        Error::Car(hitch_car::Error::from(e))
    }
}
