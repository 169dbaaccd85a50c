//! Stage 3 of the car planner: random shortcuts, merge, re-check.

use super::ctx::Ctx;
use super::optimize::{Optimizer, atomize, atomize_checked, free_atoms};
use super::pieces::{cusps, merge_pieces, split_at};
use super::plan::CarPlan;
use crate::error::Error;
use crate::shortcut::{self, Shortcuts};
use hitch_car::{Path, Pose};
use hitch_core::Rng;
use hitch_world::check::{Clearance, check_path};
use hitch_world::geom::Point;

/// Optimization by random shortcuts, merge, re-check, the [`CarPlan`].
pub(crate) fn finish(
    cx: &mut Ctx,
    pieces: Vec<Path>,
    start: Pose,
    goal: Pose,
    holonomic: Vec<Point>,
    method: &'static str,
) -> Result<CarPlan, Error> {
    let (world, footprint, radius, options, t0) = (cx.world, cx.fp, cx.radius, cx.opt, cx.t0);
    let initial_length: f64 = pieces.iter().map(Path::length).sum();

    // The optimization pass (`optimize.rs`): micro-manoeuvres out, greedy
    // farthest shortcuts, random shortcuts (rounds of one candidate), cusp
    // removal, greedy and micro-manoeuvres again.
    let ps = atomize_checked(cx, &pieces);
    let mut opt = Optimizer {
        cx,
        ps,
        goal,
        accepted: 0,
    };
    opt.remove_micro();
    opt.greedy();
    let mut rng = Rng(options.seed ^ 0x6869_7463_685f_776f);
    let iterations = options.shortcut_iterations;
    let mut car = CarShortcuts {
        cx: opt.cx,
        pieces: std::mem::take(&mut opt.ps),
        start,
        goal,
    };
    let pass = shortcut::shortcut(&mut car, &mut rng, iterations, 1);
    let mut opt = Optimizer {
        cx: car.cx,
        ps: car.pieces,
        goal,
        accepted: opt.accepted,
    };
    opt.remove_cusps();
    let mut via = Rng(options.seed ^ 0x7669_615f_6375_7370);
    opt.via_cusps(&mut via);
    opt.greedy();
    opt.remove_micro();
    let shortcuts = pass.accepted + opt.accepted;
    let timed_out = pass.timed_out || opt.cx.out_of_time();
    let (cx, atoms) = (opt.cx, opt.ps);
    // Consecutive pieces merged where the merged piece passes its check
    // (a different sampling of the same certified curve may not), else
    // kept as they were certified.
    let mut pieces = Vec::new();
    let mut clearance = Clearance::NONE;
    let mut k = 0;
    while k < atoms.len() {
        let mut best: Option<(usize, Path, Clearance)> = None;
        // The longest run of pieces that merges into one path and passes.
        let mut m = k + 1;
        while m <= atoms.len() {
            let merged = merge_pieces(&atoms[k..m]);
            if merged.len() != 1 {
                break;
            }
            if let Some(c) = check_path(world, footprint, &merged[0], options.margin) {
                best = Some((m, merged[0], c));
            }
            m += 1;
        }
        match best {
            Some((m, p, c)) => {
                pieces.push(p);
                clearance = clearance.merge(c);
                k = m;
            }
            // Invariant: every kept piece passed check_path; re-checking
            // the same piece gives the same answer.
            None => {
                return Err(Error::NoPath {
                    reason: "internal: a kept piece failed its re-check".into(),
                });
            }
        }
    }
    if pieces.is_empty() {
        pieces.push(Path::empty(start, radius, hitch_car::Model::ReedsShepp));
    }
    Ok(CarPlan {
        length: pieces.iter().map(Path::length).sum(),
        cusps: cusps(&pieces),
        pieces,
        clearance,
        seconds: t0.elapsed().as_secs_f64(),
        holonomic,
        holonomic_method: method,
        steer_calls: cx.calls,
        shortcuts,
        initial_length,
        timed_out,
    })
}

/// A car path as the shortcut pass sees it: stretches between two arc
/// lengths `s_a < s_b` (snapped to the ends one draw in ten each), bridged
/// by the Reeds–Shepp path of their poses; the pieces split at `s_a` and
/// `s_b` are checked as they will be kept.
struct CarShortcuts<'c, 'a> {
    cx: &'c mut Ctx<'a>,
    pieces: Vec<Path>,
    start: Pose,
    goal: Pose,
}

/// A drawn stretch: the path before and after it, and its end poses.
struct Stretch {
    prefix: Vec<Path>,
    suffix: Vec<Path>,
    a: Pose,
    b: Pose,
}

impl CarShortcuts<'_, '_> {
    /// `length + cusp_penalty · cusps`.
    fn cost_of(&self, ps: &[Path]) -> f64 {
        ps.iter().map(Path::length).sum::<f64>() + self.cx.opt.cusp_penalty * cusps(ps) as f64
    }
}

impl Shortcuts for CarShortcuts<'_, '_> {
    type Cand = Stretch;
    type Bridge = Path;
    type Path = Vec<Path>;

    fn cost(&self) -> f64 {
        self.cost_of(&self.pieces)
    }

    fn out_of_time(&self) -> bool {
        self.cx.out_of_time()
    }

    fn progress(&self, spent: usize, total: usize) {
        if let Some(f) = self.cx.progress
            && spent.is_multiple_of(16)
        {
            f("shortcuts", spent as f64 / total as f64);
        }
    }

    fn draw(&mut self, rng: &mut Rng) -> Option<Stretch> {
        let len: f64 = self.pieces.iter().map(Path::length).sum();
        let (mut sa, mut sb) = (rng.unit() * len, rng.unit() * len);
        if sa > sb {
            std::mem::swap(&mut sa, &mut sb);
        }
        // Snap to the ends now and then, so the start and goal stretches improve too.
        let r = rng.unit();
        if r < 0.1 {
            sa = 0.0;
        } else if r < 0.2 {
            sb = len;
        }
        if sb - sa < 1e-6 {
            return None;
        }
        let (prefix, rest) = split_at(&self.pieces, sa);
        let (_, suffix) = split_at(&rest, sb - sa);
        let a = prefix.last().map_or(self.start, Path::end_pose);
        let b = suffix.first().map_or(self.goal, Path::start);
        Some(Stretch {
            prefix,
            suffix,
            a,
            b,
        })
    }

    fn steer(&mut self, cands: &[Stretch]) -> Vec<Option<Path>> {
        cands.iter().map(|c| self.cx.steer(c.a, c.b)).collect()
    }

    fn evaluate(
        &mut self,
        c: &Stretch,
        bridge: Path,
        best: f64,
        pick: Option<f64>,
    ) -> Option<(f64, Vec<Path>)> {
        let mut cand = c.prefix.clone();
        cand.extend(atomize(std::slice::from_ref(&bridge)));
        cand.extend_from_slice(&c.suffix);
        // Splits leave no piece of 1e-9 m or less (a gap of at most that).
        cand.retain(|p| p.length() > 1e-9);
        let cost = self.cost_of(&cand);
        (cost < best - 1e-9
            && pick.is_none_or(|p| cost < p)
            && free_atoms(self.cx, &bridge)
            // The pieces split at the stretch's ends, checked as they will
            // be kept.
            && c.prefix.last().is_none_or(|p| self.cx.free(p))
            && c.suffix.first().is_none_or(|p| self.cx.free(p)))
        .then_some((cost, cand))
    }

    fn apply(&mut self, path: Vec<Path>) {
        self.pieces = path;
    }
}
