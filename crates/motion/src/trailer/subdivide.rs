//! Laumond's subdivision along a guide with exact steering.

use super::guide::{DS, Guide};
use super::motion::{Motion, SteerCall};
use super::rig::Rig;
use super::steer::{exact_steer, quick_steer};
use hitch_core::Deadline;
use hitch_trailer::TrailerPose;
use hitch_world::World;

/// Guide states between two consecutive waypoints of the first pass
/// (metres of arc length: `WAYPOINT_STEP / DS` states).
pub(crate) const WAYPOINT_STEP: f64 = 1.0;

/// Cap on steering calls of one subdivision.
pub(crate) const MAX_CALLS: usize = 600;

/// The motions of a subdivided guide and the steering calls they consist of.
pub type Steered = (Vec<Motion>, Vec<SteerCall>);

/// The caller's parts of a subdivision: the local fallback at a junction
/// (the primitive search between two states) and the clock.
pub struct Hooks<'a> {
    /// Motions from the first state to the second, or `None`.
    pub local: &'a mut dyn FnMut(&TrailerPose, &TrailerPose) -> Option<Vec<Motion>>,
    /// The time limit: asked before every pass, every piece and every
    /// junction fallback, and passed to the exact steering of each piece.
    pub deadline: Deadline,
}

/// Half-widths (metres of arc length) tried for the pieces that span a
/// junction, in order.
pub(crate) const JUNCTION_SPANS: [f64; 3] = [1.0, 2.0, 3.5];

/// Laumond's subdivision along a guide: exact steering between waypoints
/// (every 1 m and at every gear change), each piece certified
/// by [`crate::trailer::check_motion`] (bodies, joint limit); a refused
/// piece is split at the guide state halfway between its ends, down to
/// adjacent states. A junction (where the natural joint angles do not
/// meet: a forward-to-reverse cusp, a reverse start, a forward arrival at
/// a goal angle the section does not relax to) is not a waypoint: one
/// piece spans `±w` of arc length around it and finds the manoeuvre that
/// makes up the difference (exact steering's first stage, then
/// [`crate::trailer`]'s full exact steering, then [`Hooks::local`]: the
/// primitive search); it is never split, and `w` runs through 1, 2, 3.5 m if
/// it is refused. Each pass steers its pieces in
/// parallel (rayon; the results are collected in order, so they do not
/// depend on the number of threads). `None` if no span works, a piece
/// between adjacent states is refused, or after 600 calls; else
/// the motions and the calls; with the number of steering calls made.
/// [`Hooks::deadline`] is asked before every pass, before every piece
/// of a pass and before the fallbacks of a junction piece (`None` once it
/// says so: a pass then ends after the pieces already being steered).
pub fn subdivide(
    world: &World,
    rig: &Rig,
    margin: f64,
    g: &Guide,
    hooks: &mut Hooks,
) -> (Option<Steered>, usize) {
    let mut calls = 0;
    for w in JUNCTION_SPANS {
        let got = subdivide_with(world, rig, margin, g, w, &mut calls, hooks);
        if let Some(r) = got {
            return (Some(r), calls);
        }
        if g.junctions.is_empty() || calls > MAX_CALLS {
            break;
        }
    }
    (None, calls)
}

pub(crate) type Pieces = Vec<(usize, usize, bool, Option<Vec<Motion>>)>;

pub(crate) fn subdivide_with(
    world: &World,
    rig: &Rig,
    margin: f64,
    g: &Guide,
    span: f64,
    calls: &mut usize,
    hooks: &mut Hooks,
) -> Option<Steered> {
    use rayon::prelude::*;
    let n = g.states.len();
    let per = ((WAYPOINT_STEP / DS).round() as usize).max(1);
    // The waypoints dropped next to a junction: those less than `span`
    // before it (after it, for a junction at the start).
    let near = |c: usize| {
        g.junctions.iter().any(|&k| {
            let d = g.s[c] - g.s[k];
            if k + 1 == n {
                d < 0.0 && d > -span
            } else {
                d > 0.0 && d < span
            }
        })
    };
    let mut cuts = vec![0usize];
    for w in g.stops.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let k = (b - a).div_ceil(per);
        for i in 1..=k {
            let c = a + (b - a) * i / k;
            if c > *cuts.last()? && (c == n - 1 || !near(c)) {
                cuts.push(c);
            }
        }
    }
    let straddles = |i: usize, j: usize| {
        g.junctions
            .iter()
            .any(|&k| if k + 1 == n { j == k } else { i == k })
    };
    let mut pieces: Pieces = cuts
        .windows(2)
        .map(|w| (w[0], w[1], straddles(w[0], w[1]), None))
        .collect();
    loop {
        let todo: Vec<usize> = (0..pieces.len())
            .filter(|&k| pieces[k].3.is_none())
            .collect();
        if todo.is_empty() {
            break;
        }
        if hooks.deadline.expired() {
            return None;
        }
        *calls += todo.len();
        if *calls > MAX_CALLS {
            return None;
        }
        let deadline = hooks.deadline;
        // `None`: skipped, out of time.
        let got: Vec<Option<Option<Vec<Motion>>>> = todo
            .par_iter()
            .map(|&k| {
                if deadline.expired() {
                    return None;
                }
                let (i, j, _, _) = pieces[k];
                let (a, b) = (&g.states[i], &g.states[j]);
                Some(quick_steer(world, rig, margin, a, b, deadline))
            })
            .collect();
        if got.iter().any(Option::is_none) {
            return None;
        }
        let mut next: Pieces = Vec::with_capacity(pieces.len() + todo.len());
        let mut got = got.into_iter();
        for (i, j, junction, m) in pieces {
            if m.is_some() {
                next.push((i, j, junction, m));
                continue;
            }
            let got = got.next()??;
            // A refused junction piece: the full exact steering, then the
            // local primitive search.
            let got = if got.is_none() && junction {
                if hooks.deadline.expired() {
                    return None;
                }
                *calls += 1;
                exact_steer(world, rig, margin, &g.states[i], &g.states[j], deadline)
                    .or_else(|| (hooks.local)(&g.states[i], &g.states[j]))
            } else {
                got
            };
            match got {
                Some(m) => next.push((i, j, junction, Some(m))),
                None if j > i + 1 && !junction => {
                    let mid = (i + j) / 2;
                    next.push((i, mid, false, None));
                    next.push((mid, j, false, None));
                }
                None => {
                    return None;
                }
            }
        }
        pieces = next;
    }
    let mut motions = Vec::new();
    let mut out = Vec::with_capacity(pieces.len());
    for (i, j, _, m) in pieces {
        let m = m?;
        out.push(SteerCall {
            first: motions.len(),
            len: m.len(),
            from: g.states[i],
            to: g.states[j],
        });
        motions.extend(m);
    }
    Some((motions, out))
}
