//! The solver's options.

/// Options of the solver ([`solve_with`](super::solve_with)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// Maximum Levenberg–Marquardt iterations per start.
    pub max_iterations: usize,
    /// Use rayon for the wide multi-start stage (results are identical
    /// either way).
    pub parallel: bool,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            max_iterations: 60,
            parallel: true,
        }
    }
}
