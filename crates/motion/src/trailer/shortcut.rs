//! Shortcuts of a trailer path between steering-call boundaries.

use super::certify::check_motion;
use super::ctx::Ctx;
use super::motion::{Motion, SteerCall, cusps};
use super::steer::{cost_lower_bound, quick_steer_screened};
use crate::shortcut::Shortcuts;
use hitch_core::Rng;
use hitch_trailer::TrailerPose;

/// Shortcut candidates steered in parallel per round.
pub(crate) const SHORTCUT_BATCH: usize = 4;

/// Longest stretch (in motions) a shortcut replaces.
pub(crate) const MAX_SHORTCUT_SPAN: usize = 8;

/// Random shortcuts of a trailer path (module docs of [`crate::trailer`],
/// step 5; the pass of [`crate::shortcut`] in rounds of
/// [`SHORTCUT_BATCH`] candidates steered in parallel): `draws` draws of two
/// steering-call boundaries `i < j` (at most [`MAX_SHORTCUT_SPAN`] calls
/// apart), the stretch between them replaced by [`quick_steer_screened`]'s bridge
/// when that is certified, cheaper (`cost + cusp_penalty · cusps`) and the
/// whole path still ends at the goal. Returns the motions, the calls, the
/// number of accepted shortcuts, and whether the time limit cut it short.
pub(crate) fn shortcut(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    motions: Vec<Motion>,
    calls: Vec<SteerCall>,
    draws: usize,
) -> (Vec<Motion>, Vec<SteerCall>, usize, bool) {
    let mut rng = Rng(cx.opt.seed ^ 0x0074_7261_696c_6572);
    let mut path = TrailerShortcuts {
        cx,
        start,
        goal,
        motions,
        calls,
    };
    let pass = crate::shortcut::shortcut(&mut path, &mut rng, draws, SHORTCUT_BATCH);
    let (motions, calls) = drop_negligible(path.cx, start, goal, path.motions, path.calls);
    (motions, calls, pass.accepted, pass.timed_out)
}

/// Motions of duration `≤ 1e-9` are not pieces a robot drives: they are
/// dropped (their calls shortened, calls left empty removed) when the path
/// without them passes the same certification ([`check_motion`]) and still
/// ends within `1e-7` of the goal; else the path is kept as it is.
fn drop_negligible(
    cx: &Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    motions: Vec<Motion>,
    calls: Vec<SteerCall>,
) -> (Vec<Motion>, Vec<SteerCall>) {
    let keep = |m: &Motion| m.duration() > 1e-9;
    if motions.iter().all(keep) {
        return (motions, calls);
    }
    let mut out = Vec::with_capacity(motions.len());
    let mut cc = Vec::with_capacity(calls.len());
    for c in &calls {
        let first = out.len();
        let end = (c.first + c.len).min(motions.len());
        out.extend(
            motions[c.first.min(end)..end]
                .iter()
                .filter(|m| keep(m))
                .cloned(),
        );
        if out.len() > first {
            cc.push(SteerCall {
                first,
                len: out.len() - first,
                ..*c
            });
        }
    }
    // Calls that do not partition the motions in order (none are
    // expected) keep the path as is.
    let mut next = 0;
    let ordered = calls.iter().all(|c| {
        let ok = c.first == next;
        next = c.first + c.len;
        ok
    });
    if !ordered || next != motions.len() || out.is_empty() {
        return (motions, calls);
    }
    match check_motion(cx.world, &cx.rig, start, &out, cx.opt.margin) {
        Some((_, _, e)) if hitch_planner::piece::pose_error(&e, &goal) <= 1e-7 => (out, cc),
        _ => (motions, calls),
    }
}

/// A trailer path as the shortcut pass sees it: its motions and the
/// steering calls they consist of.
struct TrailerShortcuts<'c, 'a> {
    cx: &'c mut Ctx<'a>,
    start: TrailerPose,
    goal: TrailerPose,
    motions: Vec<Motion>,
    calls: Vec<SteerCall>,
}

/// A drawn stretch: calls `i .. j`, from `qa` to `qb`, of cost `old`.
struct Stretch {
    i: usize,
    j: usize,
    qa: TrailerPose,
    qb: TrailerPose,
    old: f64,
}

impl TrailerShortcuts<'_, '_> {
    /// `cost + cusp_penalty · cusps`.
    fn cost_of(&self, m: &[Motion]) -> f64 {
        m.iter().map(Motion::cost).sum::<f64>() + self.cx.opt.cusp_penalty * cusps(m) as f64
    }

    /// The index of the first motion of call `c` (the end for `c = n`).
    fn first(&self, c: usize) -> usize {
        self.calls.get(c).map_or(self.motions.len(), |k| k.first)
    }
}

impl Shortcuts for TrailerShortcuts<'_, '_> {
    type Cand = Stretch;
    type Bridge = Vec<Motion>;
    type Path = (Vec<Motion>, Vec<SteerCall>);

    fn cost(&self) -> f64 {
        self.cost_of(&self.motions)
    }

    fn out_of_time(&self) -> bool {
        self.cx.out_of_time()
    }

    fn done(&self) -> bool {
        self.calls.len() < 2
    }

    fn progress(&self, spent: usize, total: usize) {
        let left = total - spent;
        self.cx
            .report("shortcuts", 1.0 - left as f64 / total.max(1) as f64);
    }

    fn draw(&mut self, rng: &mut Rng) -> Option<Stretch> {
        let n = self.calls.len();
        let (mut i, mut j) = (rng.below(n + 1), rng.below(n + 1));
        if i > j {
            std::mem::swap(&mut i, &mut j);
        }
        j = j.min(i + MAX_SHORTCUT_SPAN);
        if j < i + 2 {
            return None;
        }
        let old = self.cost_of(&self.motions[self.first(i)..self.first(j)]);
        let (qa, qb) = (self.calls[i].from, self.calls[j - 1].to);
        // Any bridge costs at least the lower bound.
        if cost_lower_bound(&self.cx.rig, &qa, &qb) >= old - 0.05 {
            return None;
        }
        Some(Stretch { i, j, qa, qb, old })
    }

    fn steer(&mut self, cands: &[Stretch]) -> Vec<Option<Vec<Motion>>> {
        use rayon::prelude::*;
        self.cx.calls += cands.len();
        let (world, rig, margin, deadline) = (
            self.cx.world,
            self.cx.rig,
            self.cx.opt.margin,
            self.cx.deadline,
        );
        cands
            .par_iter()
            .map(|c| {
                // Past the limit a candidate is skipped (the round then
                // keeps the best of those steered).
                if deadline.expired() {
                    return None;
                }
                quick_steer_screened(world, &rig, margin, &c.qa, &c.qb, deadline, Some(c.old))
            })
            .collect()
    }

    fn evaluate(
        &mut self,
        c: &Stretch,
        bridge: Vec<Motion>,
        best: f64,
        pick: Option<f64>,
    ) -> Option<(f64, (Vec<Motion>, Vec<SteerCall>))> {
        if self.cost_of(&bridge) >= c.old - 1e-9 {
            return None;
        }
        let (mi, mj) = (self.first(c.i), self.first(c.j));
        let mut cand: Vec<Motion> = self.motions[..mi].to_vec();
        let mut cc: Vec<SteerCall> = self.calls[..c.i].to_vec();
        cc.push(SteerCall {
            first: mi,
            len: bridge.len(),
            from: c.qa,
            to: c.qb,
        });
        let shift = mi + bridge.len();
        cand.extend(bridge);
        cand.extend_from_slice(&self.motions[mj..]);
        cc.extend(self.calls[c.j..].iter().map(|k| SteerCall {
            first: k.first - mj + shift,
            ..*k
        }));
        let cost = self.cost_of(&cand);
        if cost >= best - 1e-9 || pick.is_some_and(|p| cost >= p) {
            return None;
        }
        let (_, _, e) = check_motion(
            self.cx.world,
            &self.cx.rig,
            self.start,
            &cand,
            self.cx.opt.margin,
        )?;
        (hitch_planner::piece::pose_error(&e, &self.goal) <= 1e-7).then_some((cost, (cand, cc)))
    }

    fn apply(&mut self, (motions, calls): (Vec<Motion>, Vec<SteerCall>)) {
        self.motions = motions;
        self.calls = calls;
    }
}
