//! The shortcut pass, once, for both vehicles: random stretches of a path
//! replaced by a direct steering call when that is certified and cheaper.
//!
//! A pass spends `draws` draws in rounds of at most `batch` candidates
//! ([`Shortcuts::draw`]; a draw may yield no candidate). The round's
//! candidates are steered together ([`Shortcuts::steer`]: in parallel for
//! the trailer, results in draw order); of those the space accepts
//! ([`Shortcuts::evaluate`]: cheaper than the current path and certified),
//! the cheapest wins (ties: the earlier draw) and replaces the path. So the
//! result does not depend on the number of threads. The car uses rounds of
//! one candidate, the trailer rounds of four.
//!
//! The time limit is asked before every round; a pass it cuts short
//! reports so.

use hitch_core::Rng;

/// What a shortcut pass needs of a vehicle's path.
pub(crate) trait Shortcuts {
    /// A drawn stretch (its ends, what it replaces).
    type Cand;
    /// The steering result between a candidate's ends.
    type Bridge;
    /// A whole path with one stretch replaced.
    type Path;

    /// The cost of the current path.
    fn cost(&self) -> f64;

    /// `true` once the time limit has passed.
    fn out_of_time(&self) -> bool;

    /// `true` if the path has nothing left to shorten (ends the pass).
    fn done(&self) -> bool {
        false
    }

    /// Called before a round, `spent` of `total` draws spent.
    fn progress(&self, _spent: usize, _total: usize) {}

    /// One draw: a candidate, or `None` (the draw is spent).
    fn draw(&mut self, rng: &mut Rng) -> Option<Self::Cand>;

    /// Steers the round's candidates, results in their order.
    fn steer(&mut self, cands: &[Self::Cand]) -> Vec<Option<Self::Bridge>>;

    /// The path with `cand` replaced by `bridge`, and its cost, if it is
    /// accepted: cheaper than `best` (the current path's cost) and than
    /// `pick` (the round's best so far), and certified.
    fn evaluate(
        &mut self,
        cand: &Self::Cand,
        bridge: Self::Bridge,
        best: f64,
        pick: Option<f64>,
    ) -> Option<(f64, Self::Path)>;

    /// Makes `path` the current path.
    fn apply(&mut self, path: Self::Path);
}

/// What a pass did.
pub(crate) struct Pass {
    /// Accepted shortcuts.
    pub(crate) accepted: usize,
    /// `true` if the time limit ended the pass.
    pub(crate) timed_out: bool,
}

/// The shortcut pass (module docs): `draws` draws from `rng`, rounds of at
/// most `batch` candidates.
pub(crate) fn shortcut<S: Shortcuts>(s: &mut S, rng: &mut Rng, draws: usize, batch: usize) -> Pass {
    let mut best = s.cost();
    let mut pass = Pass {
        accepted: 0,
        timed_out: false,
    };
    let mut left = draws;
    while left > 0 {
        if s.out_of_time() {
            pass.timed_out = true;
            break;
        }
        if s.done() {
            break;
        }
        s.progress(draws - left, draws);
        let mut cands = Vec::new();
        while cands.len() < batch && left > 0 {
            left -= 1;
            if let Some(c) = s.draw(rng) {
                cands.push(c);
            }
        }
        let bridges = s.steer(&cands);
        let mut pick: Option<(f64, S::Path)> = None;
        for (c, b) in cands.iter().zip(bridges) {
            let Some(b) = b else { continue };
            if let Some(p) = s.evaluate(c, b, best, pick.as_ref().map(|p| p.0)) {
                pick = Some(p);
            }
        }
        if let Some((c, path)) = pick {
            best = c;
            s.apply(path);
            pass.accepted += 1;
        }
    }
    pass
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A "path" of numbers whose cost is their sum; a candidate replaces
    /// element `i` by the bridge value `i`-th draw gives.
    struct Toy {
        path: Vec<f64>,
        next: usize,
    }

    impl Shortcuts for Toy {
        type Cand = usize;
        type Bridge = f64;
        type Path = Vec<f64>;
        fn cost(&self) -> f64 {
            self.path.iter().sum()
        }
        fn out_of_time(&self) -> bool {
            false
        }
        fn draw(&mut self, _: &mut Rng) -> Option<usize> {
            self.next += 1;
            (!self.next.is_multiple_of(3)).then_some(self.next % self.path.len())
        }
        fn steer(&mut self, cands: &[usize]) -> Vec<Option<f64>> {
            cands.iter().map(|&i| Some(self.path[i] * 0.5)).collect()
        }
        fn evaluate(
            &mut self,
            &i: &usize,
            b: f64,
            best: f64,
            pick: Option<f64>,
        ) -> Option<(f64, Vec<f64>)> {
            let mut p = self.path.clone();
            p[i] = b;
            let c: f64 = p.iter().sum();
            (c < best - 1e-9 && pick.is_none_or(|q| c < q)).then_some((c, p))
        }
        fn apply(&mut self, p: Vec<f64>) {
            self.path = p;
        }
    }

    /// Every draw is spent (those without a candidate too), one shortcut
    /// per round at most, and the round's cheapest candidate wins.
    #[test]
    fn rounds_keep_the_cheapest_candidate() {
        let mut t = Toy {
            path: vec![4.0, 1.0, 8.0],
            next: 0,
        };
        // Draws 1, 2 | 4, 5 (3 and 6 give no candidate): rounds of two.
        let pass = shortcut(&mut t, &mut Rng(0), 6, 2);
        assert_eq!(pass.accepted, 2);
        assert!(!pass.timed_out);
        // Round 1: halving element 1 (−0.5) or 2 (−4): 2 wins. Round 2:
        // elements 1 (−0.5) and 2 (−2): 2 wins again.
        assert_eq!(t.path, vec![4.0, 1.0, 2.0]);
    }
}
