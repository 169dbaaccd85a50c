//! The car's path optimization, applied to every method's output (stage 3
//! of the module docs of [`crate::car`]).
//!
//! The path is taken apart into single-segment pieces (each a Reeds–Shepp
//! segment; segments of `≤ 1e-9` m dropped); their junctions are the
//! *waypoints* `w₀ = start, …, w_n = goal`. Every step replaces the pieces
//! between two waypoints `wₐ, w_b` by a Reeds–Shepp path between them
//! (so the goal stays exact) when that is certified collision-free
//! ([`hitch_world::check::check_path`], piece by piece as it will be
//! kept) and better:
//!
//! 1. **Micro-manoeuvres out**: a piece shorter than 1 mm beside a gear
//!    change (a jolt the driver feels for nothing) is merged into its
//!    neighbours: windows of 1, 2, 3, 4 pieces each side are re-steered,
//!    every Reeds–Shepp word tried in order of length, the first certified
//!    one without such a piece kept.
//! 2. **Greedy farthest shortcut**: from `w₀`, the farthest `w_j` it joins
//!    by a certified Reeds–Shepp path cheaper than the pieces it replaces
//!    (spans tried from the whole rest down, each ¾ of the last; per pair
//!    the three shortest Reeds–Shepp words that are cheaper and add no
//!    cusp), then on from `w_j`.
//! 3. **Random shortcuts** (seeded, `shortcut.rs`): two arc lengths drawn,
//!    the stretch between them bridged; the two pieces cut at its ends are
//!    checked as they will be kept.
//! 4. **Cusp removal**: around every cusp, windows of 1, 2, 4, …, 32 pieces
//!    each side re-steered by every Reeds–Shepp word with fewer cusps than
//!    the window, kept when certified and `length + w · cusps` drops, with
//!    `w` the turning radius (one cusp is worth at most `R` of extra
//!    length) or the cusp penalty if larger. Then clusters of cusps bridged
//!    through drawn poses (seeded; [`Optimizer::via_cusps`]).
//! 5. Steps 2 and 1 again; consecutive pieces merged where the merged
//!    piece passes its own check.
//!
//! Cost of a path: `length + cusp_penalty · cusps` (cusps as a driver
//! feels them, [`crate::cusps`]). Every count of attempts is scaled to the
//! path (collision checks at most `40 n + 400` per step for `n` pieces);
//! no decision reads the clock, so the result depends on the seed only
//! (the time limit can only cut the pass short).

use super::ctx::Ctx;
use super::pieces::cusps;
use crate::cusps::DRIVER_MIN;
use hitch_car::{Path, Pose, reeds_shepp};
use hitch_core::Rng;
use std::f64::consts::PI;

/// Reeds–Shepp words (shortest first) checked per greedy pair.
const GREEDY_WORDS: usize = 3;

/// Segments this short (metres) are dropped when a path is taken apart.
const NEGLIGIBLE: f64 = 1e-9;

/// Single-segment pieces of `pieces`, segments `≤ NEGLIGIBLE` dropped (each
/// original piece re-chained from its own start).
pub(crate) fn atomize(pieces: &[Path]) -> Vec<Path> {
    let mut out = Vec::new();
    for p in pieces {
        let mut q = p.start();
        for s in p.segments() {
            if s.length <= NEGLIGIBLE {
                continue;
            }
            let a = Path::from_segments(q, p.radius(), p.model(), &[*s]);
            q = a.end_pose();
            out.push(a);
        }
    }
    out
}

/// [`atomize`] where each piece's single segments pass their own check
/// (the piece was certified whole; a different sampling of it may not
/// be), else the piece kept whole.
pub(crate) fn atomize_checked(cx: &Ctx, pieces: &[Path]) -> Vec<Path> {
    let mut out = Vec::new();
    for p in pieces {
        let atoms = atomize(std::slice::from_ref(p));
        if atoms.iter().all(|a| cx.free(a)) {
            out.extend(atoms);
        } else {
            out.push(*p);
        }
    }
    out
}

/// `true` if every single-segment piece of `p` ([`atomize`]) is certified:
/// the pieces the path will be made of are the ones checked, so the final
/// re-check of each gives the same answer.
pub(crate) fn free_atoms(cx: &Ctx, p: &Path) -> bool {
    atomize(std::slice::from_ref(p)).iter().all(|a| cx.free(a))
}

/// The first piece shorter than [`DRIVER_MIN`] beside a gear change
/// (its neighbour, before or after, in the other gear).
pub(crate) fn first_micro(ps: &[Path], from: usize) -> Option<usize> {
    let gear = |p: &Path| p.segments().first().map(|s| s.gear);
    (from..ps.len()).find(|&k| {
        let g = gear(&ps[k]);
        ps[k].length() < DRIVER_MIN
            && ((k > 0 && gear(&ps[k - 1]) != g) || (k + 1 < ps.len() && gear(&ps[k + 1]) != g))
    })
}

/// Pieces beside a gear change shorter than [`DRIVER_MIN`].
fn micro_count(ps: &[Path]) -> usize {
    let mut n = 0;
    let mut k = 0;
    while let Some(i) = first_micro(ps, k) {
        n += 1;
        k = i + 1;
    }
    n
}

/// The optimizer's state: the single-segment pieces and their goal.
pub(crate) struct Optimizer<'c, 'a> {
    pub(crate) cx: &'c mut Ctx<'a>,
    pub(crate) ps: Vec<Path>,
    pub(crate) goal: Pose,
    /// Accepted replacements.
    pub(crate) accepted: usize,
}

impl Optimizer<'_, '_> {
    /// Waypoint `k`: the start of piece `k`, the goal for `k = n`.
    fn waypoint(&self, k: usize) -> Pose {
        self.ps.get(k).map_or(self.goal, Path::start)
    }

    fn cost_with(&self, ps: &[Path], w: f64) -> f64 {
        ps.iter().map(Path::length).sum::<f64>() + w * cusps(ps) as f64
    }

    /// The path with pieces `a..b` replaced by `bridge` (atomized).
    fn spliced(&self, a: usize, b: usize, bridge: &Path) -> Vec<Path> {
        let mut v = self.ps[..a].to_vec();
        v.extend(atomize(std::slice::from_ref(bridge)));
        v.extend_from_slice(&self.ps[b..]);
        v
    }

    fn collision_budget(&self) -> usize {
        40 * self.ps.len() + 400
    }

    /// Step 1 (module docs): pieces shorter than 1 mm beside a gear change
    /// merged into their neighbours.
    pub(crate) fn remove_micro(&mut self) {
        let mut budget = self.collision_budget();
        let mut k = 0;
        while let Some(m) = first_micro(&self.ps, k) {
            if self.cx.out_of_time() || budget == 0 {
                return;
            }
            let before = micro_count(&self.ps);
            let mut done = false;
            'windows: for w in 1..=4usize {
                let (a, b) = (m.saturating_sub(w), (m + 1 + w).min(self.ps.len()));
                let (qa, qb) = (self.waypoint(a), self.waypoint(b));
                self.cx.calls += 1;
                let Ok(cands) = reeds_shepp::candidates(qa, qb, self.cx.radius) else {
                    continue;
                };
                for c in cands.iter() {
                    let v = self.spliced(a, b, c);
                    if micro_count(&v) >= before {
                        continue;
                    }
                    if budget == 0 {
                        break 'windows;
                    }
                    budget -= 1;
                    if free_atoms(self.cx, c) {
                        self.ps = v;
                        self.accepted += 1;
                        done = true;
                        break 'windows;
                    }
                }
            }
            // Left as is when no window mends it (it counts no cusp).
            k = if done { m.saturating_sub(4) } else { m + 1 };
        }
    }

    /// Step 2 (module docs): greedy farthest shortcuts.
    pub(crate) fn greedy(&mut self) {
        let pen = self.cx.opt.cusp_penalty;
        let mut budget = self.collision_budget();
        let mut i = 0;
        while i + 1 < self.ps.len() {
            if self.cx.out_of_time() {
                return;
            }
            let n = self.ps.len();
            let mut span = n - i;
            let mut jumped = false;
            while span >= 2 && budget > 0 {
                let j = i + span;
                let old_len: f64 = self.ps[i..j].iter().map(Path::length).sum();
                let (qa, qb) = (self.waypoint(i), self.waypoint(j));
                self.cx.calls += 1;
                let cands = reeds_shepp::candidates(qa, qb, self.cx.radius);
                let cur = self.cost_with(&self.ps, pen);
                let micro = micro_count(&self.ps);
                let cur_cusps = cusps(&self.ps);
                // The shortest words first, at most GREEDY_WORDS checked.
                let mut tried = 0;
                for p in cands.iter().flat_map(|c| c.iter()) {
                    if p.length() >= old_len - 1e-9 || tried == GREEDY_WORDS || budget == 0 {
                        break;
                    }
                    let v = self.spliced(i, j, p);
                    if self.cost_with(&v, pen) >= cur - 1e-9
                        || micro_count(&v) > micro
                        || cusps(&v) > cur_cusps
                    {
                        continue;
                    }
                    tried += 1;
                    budget -= 1;
                    if free_atoms(self.cx, p) {
                        let added = v.len() + span - n;
                        self.ps = v;
                        self.accepted += 1;
                        i += added.max(1);
                        jumped = true;
                        break;
                    }
                }
                if jumped {
                    break;
                }
                span = (span * 3 / 4).min(span - 1);
            }
            if !jumped {
                i += 1;
            }
        }
    }

    /// Step 4 (module docs): cusps re-steered away.
    pub(crate) fn remove_cusps(&mut self) {
        let w = self.cx.opt.cusp_penalty.max(self.cx.radius);
        let mut budget = self.collision_budget();
        let mut k = 1;
        while k < self.ps.len() {
            if self.cx.out_of_time() || budget == 0 {
                return;
            }
            let gear = |p: &Path| p.segments().first().map(|s| s.gear);
            if gear(&self.ps[k - 1]) == gear(&self.ps[k]) {
                k += 1;
                continue;
            }
            let cost = self.cost_with(&self.ps, w);
            let micro = micro_count(&self.ps);
            let mut done = false;
            'windows: for h in [1usize, 2, 4, 8, 16, 32] {
                let (a, b) = (k.saturating_sub(h), (k + h).min(self.ps.len()));
                let window = cusps(&self.ps[a..b]);
                let (qa, qb) = (self.waypoint(a), self.waypoint(b));
                self.cx.calls += 1;
                let Ok(cands) = reeds_shepp::candidates(qa, qb, self.cx.radius) else {
                    continue;
                };
                let window_len: f64 = self.ps[a..b].iter().map(Path::length).sum();
                for c in cands.iter() {
                    // A lower bound first (the cusps at the window's two ends
                    // change the count by at most two).
                    if c.cusps() >= window
                        || c.length() - window_len + w * (c.cusps() as f64 - window as f64)
                            >= 2.0 * w
                    {
                        continue;
                    }
                    let v = self.spliced(a, b, c);
                    if self.cost_with(&v, w) >= cost - 1e-9 || micro_count(&v) > micro {
                        continue;
                    }
                    if budget == 0 {
                        break 'windows;
                    }
                    budget -= 1;
                    if free_atoms(self.cx, c) {
                        self.ps = v;
                        self.accepted += 1;
                        done = true;
                        k = a.max(1);
                        break 'windows;
                    }
                }
            }
            if !done {
                k += 1;
            }
        }
    }
}

impl Optimizer<'_, '_> {
    /// Step 4b (module docs): clusters of cusps bridged through a drawn
    /// pose. Around every remaining cusp, for windows of 4, 16 and 64
    /// pieces each side, [`VIA_DRAWS`] poses are drawn (seeded: uniform in
    /// the disk of radius `2R` around the window's middle, any heading);
    /// the first whose two Reeds–Shepp paths (window start → pose → window
    /// end) are certified and lower `length + w · cusps` replaces the
    /// window.
    pub(crate) fn via_cusps(&mut self, rng: &mut Rng) {
        let w = self.cx.opt.cusp_penalty.max(self.cx.radius);
        let r = self.cx.radius;
        let mut budget = self.collision_budget();
        let mut k = 1;
        while k < self.ps.len() {
            if self.cx.out_of_time() || budget == 0 {
                return;
            }
            let gear = |p: &Path| p.segments().first().map(|s| s.gear);
            if gear(&self.ps[k - 1]) == gear(&self.ps[k]) {
                k += 1;
                continue;
            }
            let mut done = false;
            'windows: for h in [4usize, 16, 64] {
                let (a, b) = (k.saturating_sub(h), (k + h).min(self.ps.len()));
                let cost = self.cost_with(&self.ps, w);
                let window_cost = self.cost_with(&self.ps[a..b], w);
                let (qa, qb) = (self.waypoint(a), self.waypoint(b));
                let mid = self.waypoint((a + b) / 2);
                for _ in 0..VIA_DRAWS {
                    let (rho, phi) = (2.0 * r * rng.unit().sqrt(), rng.uniform(-PI, PI));
                    let q = Pose::new(
                        mid.x + rho * phi.cos(),
                        mid.y + rho * phi.sin(),
                        rng.uniform(-PI, PI),
                    );
                    self.cx.calls += 2;
                    let (Some(p1), Some(p2)) = (self.cx.steer(qa, q), self.cx.steer(q, qb)) else {
                        continue;
                    };
                    // A lower bound first (two more cusps at most at the
                    // ends and at the drawn pose).
                    let lb = p1.length() + p2.length() + w * (p1.cusps() + p2.cusps()) as f64;
                    if lb >= window_cost + 2.0 * w {
                        continue;
                    }
                    let mut v = self.ps[..a].to_vec();
                    v.extend(atomize(&[p1, p2]));
                    v.extend_from_slice(&self.ps[b..]);
                    if self.cost_with(&v, w) >= cost - 1e-9
                        || micro_count(&v) > micro_count(&self.ps)
                    {
                        continue;
                    }
                    if budget < 2 {
                        break 'windows;
                    }
                    budget -= 2;
                    if free_atoms(self.cx, &p1) && free_atoms(self.cx, &p2) {
                        self.ps = v;
                        self.accepted += 1;
                        done = true;
                        k = a.max(1);
                        break 'windows;
                    }
                }
            }
            if !done {
                k += 1;
            }
        }
    }
}

/// Poses drawn per window by [`Optimizer::via_cusps`].
const VIA_DRAWS: usize = 16;

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_car::{Gear, Model, Segment, Steer};

    fn seg(gear: Gear, length: f64) -> Segment {
        Segment {
            steer: Steer::Straight,
            gear,
            length,
        }
    }

    #[test]
    fn atomize_drops_negligible_segments_and_keeps_the_curve() {
        let p = Path::from_segments(
            Pose::ORIGIN,
            1.0,
            Model::ReedsShepp,
            &[
                seg(Gear::Forward, 2.0),
                seg(Gear::Backward, 1e-12),
                seg(Gear::Backward, 5e-4),
            ],
        );
        let a = atomize(&[p]);
        assert_eq!(a.len(), 2);
        assert!(a[1].end_pose().distance(p.end_pose()) < 1e-11);
        assert_eq!(first_micro(&a, 0), Some(1));
        assert_eq!(cusps(&a), 0);
    }
}
