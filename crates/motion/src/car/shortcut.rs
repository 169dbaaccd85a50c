//! Stage 3 of the car planner: random shortcuts, merge, re-check.

use super::ctx::Ctx;
use super::pieces::{cusps, merge_pieces, split_at};
use super::plan::CarPlan;
use crate::error::Error;
use hitch_car::{Path, Pose};
use hitch_core::Rng;
use hitch_world::check::{Clearance, check_path};
use hitch_world::geom::Point;

/// Optimization by random shortcuts, merge, re-check, the [`CarPlan`].
pub(crate) fn finish(
    cx: &mut Ctx,
    mut pieces: Vec<Path>,
    start: Pose,
    goal: Pose,
    holonomic: Vec<Point>,
    method: &'static str,
) -> Result<CarPlan, Error> {
    let (world, footprint, radius, options, t0) = (cx.world, cx.fp, cx.radius, cx.opt, cx.t0);
    let initial_length: f64 = pieces.iter().map(Path::length).sum();

    // Optimization by random shortcuts.
    let mut rng = Rng(options.seed ^ 0x6869_7463_685f_776f);
    let mut shortcuts = 0;
    let mut timed_out = false;
    let cost = |ps: &[Path]| {
        ps.iter().map(Path::length).sum::<f64>() + options.cusp_penalty * cusps(ps) as f64
    };
    let mut best = cost(&pieces);
    for k in 0..options.shortcut_iterations {
        if let Some(f) = cx.progress
            && k.is_multiple_of(16)
        {
            f("shortcuts", k as f64 / options.shortcut_iterations as f64);
        }
        if cx.out_of_time() {
            timed_out = true;
            break;
        }
        let len: f64 = pieces.iter().map(Path::length).sum();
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
            continue;
        }
        let (prefix, rest) = split_at(&pieces, sa);
        let (_, suffix) = split_at(&rest, sb - sa);
        let a = prefix.last().map_or(start, Path::end_pose);
        let b = suffix.first().map_or(goal, Path::start);
        let Some(bridge) = cx.steer(a, b) else {
            continue;
        };
        let mut cand = prefix;
        cand.push(bridge);
        cand.extend(suffix);
        cand.retain(|p| p.length() > 0.0);
        let c = cost(&cand);
        if c < best - 1e-9 && cx.free(&bridge) {
            best = c;
            pieces = cand;
            shortcuts += 1;
        }
    }
    let mut pieces = merge_pieces(&pieces);
    let mut clearance = Clearance::NONE;
    for p in &pieces {
        match check_path(world, footprint, p, options.margin) {
            Some(c) => clearance = clearance.merge(c),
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
