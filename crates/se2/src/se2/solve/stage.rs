//! The stages of the SE(2) search, in the order they run.

/// One stage of the SE(2) search; [`STAGES`] lists them in the order they
/// run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Stage {
    /// The identity, rotations in place (0, 0, θ) and lines (x, 0, 0), in
    /// closed form; no other stage runs.
    Special,
    /// The nearest table seed of each domain in the 3×3×3 block of cells,
    /// refined by damped Newton.
    Table,
    /// Targets with max(|x|, |y|, |θ|) < 1: the Heisenberg seed.
    Heisenberg,
    /// Nothing found yet: the 6 nearest other seeds of the 5×5×5 block.
    Block,
    /// Nothing found yet: the 8 nearest table points of every domain.
    Nearest,
    /// Nothing found yet: continuation from the end points of the nearest
    /// seeds.
    Continuation,
    /// The Maxwell partners of a candidate at its cut time.
    Partners,
}

/// The stages of [`solve`](super::solve), in the order they run.
pub const STAGES: [Stage; 7] = [
    Stage::Special,
    Stage::Table,
    Stage::Heisenberg,
    Stage::Block,
    Stage::Nearest,
    Stage::Continuation,
    Stage::Partners,
];
