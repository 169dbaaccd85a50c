//! The solver object: the precomputed tables and the entry points.

use super::answer;
use super::geodesic::Geodesic;
use super::options::SolveOptions;
use super::tables::Tables;
use crate::EngelError;
use crate::group::Point;
use std::sync::OnceLock;

/// The inverse solver with its precomputed tables of starts (≈ 2·10⁵
/// geodesics of the optimal domain, and the elliptic-chart starts next to
/// the separatrix).
///
/// [`Solver::new`] builds the tables (a fraction of a second, on plain
/// threads); [`Solver::global`] is one shared solver, built on first use,
/// which the free functions [`solve`](fn@crate::solve),
/// [`solve_all`](crate::solve_all) and their `_with` forms use. The tables
/// never change after construction, so a solver is `Sync` and its answers
/// depend only on the target and the options.
///
/// ```
/// use hitch_engel::Solver;
/// let solver = Solver::new();
/// let g = solver.solve([0.3, 1.0, 0.2, 0.1]).unwrap();
/// assert!(g.certificate().residual < 1e-12);
/// assert_eq!(g, hitch_engel::solve([0.3, 1.0, 0.2, 0.1]).unwrap());
/// ```
pub struct Solver {
    pub(super) tables: Tables,
}

impl std::fmt::Debug for Solver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Solver")
            .field("starts", &self.tables.starts.entries.len())
            .field("elliptic_starts", &self.tables.elliptic.len())
            .finish()
    }
}

impl Default for Solver {
    fn default() -> Self {
        Self::new()
    }
}

impl Solver {
    /// A solver with freshly built tables.
    ///
    /// The tables are built on plain scoped threads, never on rayon's
    /// pool, so this may be called from inside a rayon job; and
    /// [`Solver::global`] builds its solver inside a `OnceLock` this way,
    /// so that rayon workers waiting on the lock cannot starve the build.
    pub fn new() -> Self {
        Solver {
            tables: Tables::build(),
        }
    }

    /// The shared solver of the free functions, built on first use.
    pub fn global() -> &'static Solver {
        static GLOBAL: OnceLock<Solver> = OnceLock::new();
        GLOBAL.get_or_init(Solver::new)
    }

    /// The optimal geodesic from 0 to `target` (see [`solve`](fn@crate::solve)).
    pub fn solve(&self, target: Point) -> Result<Geodesic, EngelError> {
        self.solve_with(target, &SolveOptions::default())
    }

    /// [`Solver::solve`] with options.
    pub fn solve_with(&self, target: Point, opts: &SolveOptions) -> Result<Geodesic, EngelError> {
        let all = self.solve_all_with(target, opts)?;
        // solve_all_with never returns an empty list (it errors instead).
        all.into_iter().next().ok_or(EngelError::NoConvergence {
            target,
            best_residual: f64::INFINITY,
            starts: 0,
            stages: Vec::new(),
        })
    }

    /// All optimal geodesics from 0 to `target` (see [`crate::solve_all`]).
    pub fn solve_all(&self, target: Point) -> Result<Vec<Geodesic>, EngelError> {
        self.solve_all_with(target, &SolveOptions::default())
    }

    /// [`Solver::solve_all`] with options.
    pub fn solve_all_with(
        &self,
        target: Point,
        opts: &SolveOptions,
    ) -> Result<Vec<Geodesic>, EngelError> {
        answer::solve_all_with(&self.tables, target, opts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first call comes from inside a rayon job on a 2-thread pool,
    /// with the other worker asking for the solver too: the build must not
    /// wait on the pool. Other tests of this binary may have built
    /// [`Solver::global`] already, so a lock of its own, initialized
    /// exactly as the global one, makes sure this is the first call.
    #[test]
    fn first_call_from_inside_a_rayon_job() {
        static FRESH: OnceLock<Solver> = OnceLock::new();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let lens: Vec<(f64, f64)> = pool.install(|| {
            use rayon::prelude::*;
            (1..=4)
                .into_par_iter()
                .map(|i| {
                    let q = [0.2 * f64::from(i), 0.5, 0.1, 0.05];
                    let fresh = FRESH.get_or_init(Solver::new).solve(q).unwrap();
                    let global = Solver::global().solve(q).unwrap();
                    (fresh.length(), global.length())
                })
                .collect()
        });
        assert!(
            lens.iter()
                .all(|&(a, b)| a > 0.0 && a.to_bits() == b.to_bits())
        );
    }
}
