//! The stages of the elastica search, in the order they run.

/// One stage of the elastica search; [`STAGES`] lists them in the order
/// they run (see the module docs for when each runs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Stage {
    /// The straight line to (L, 0, 0), in closed form.
    Line,
    /// Circles through the target, in closed form.
    Circle,
    /// The seed table refined by Levenberg–Marquardt.
    Table,
    /// The 24 table seeds nearest to the target (when nothing was found).
    Nearest,
    /// Homotopies from the nearest seeds' end points (when nothing was found).
    Continuation,
    /// Asymptotic bend–straight–bend seeds near the reachable boundary.
    Boundary,
    /// The glued-separatrix limit near the reachable boundary.
    Glued,
    /// Continuation along the target's ray (when nothing was found near the
    /// boundary).
    Ray,
}

/// The stages of [`solve`](super::solve), in the order they run.
pub const STAGES: [Stage; 8] = [
    Stage::Line,
    Stage::Circle,
    Stage::Table,
    Stage::Nearest,
    Stage::Continuation,
    Stage::Boundary,
    Stage::Glued,
    Stage::Ray,
];
