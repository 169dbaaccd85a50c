//! The crate's parallelism: an ordered parallel map, and the one-off build
//! of the Engel solver's tables.
//!
//! The planner runs its multi-start stages with rayon on the caller's pool:
//! the global pool from an ordinary thread, or the pool a caller installs
//! (`pool.install(|| plan(…))`, e.g. a one-thread pool). Results are
//! collected in input order, so they never depend on the thread count.
//!
//! The Engel solver (`hitch-engel`) builds its start tables lazily inside a
//! `OnceLock`, on plain scoped threads rather than rayon. A rayon worker
//! that blocks on that lock therefore cannot starve the build, and the
//! first call may come from anywhere, including from inside a rayon job
//! (tested by `tests/first_call_in_rayon.rs`). [`warm_up`] only moves the
//! build (≈ 1 s) to a moment of the caller's choosing, e.g. before a clock
//! starts.

use rayon::prelude::*;

/// `items.map(f)` in parallel on the current rayon pool, results in the
/// order of `items`.
pub(crate) fn par_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    if items.len() <= 1 {
        return items.iter().map(f).collect();
    }
    items.par_iter().map(f).collect()
}

/// Build the Engel solver's lazily initialized tables now (a one-off
/// ≈ 1 s on the first call; later calls return at once).
pub(crate) fn warm_up() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = hitch_engel::solve([0.3, 1.0, 0.2, 0.1]);
        let _ = hitch_engel::solve([0.0, 0.0, 0.0, 1.0]);
    });
}
