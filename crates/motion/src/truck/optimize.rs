//! The truck's path-optimization pass: greedy shortcuts by the exact
//! local planner ([`hitch_tractor::steer_accepting`]), every shortcut
//! certified by the same walk as the search's primitives.
//!
//! From each piece boundary `i` (in order) the pass steers to a later
//! boundary `j`: first the goal's, then halfway there, and so on down to
//! `i + 2`. A steered path replaces the pieces between `i` and `j` when
//! every one of its pieces passes the certified walk, the whole path's
//! cost falls, and the new path still ends at the goal within half the
//! steering's tolerance (the pieces after `j` are driven from the steered
//! end, which is the old boundary state only up to rounding). The work is
//! a count of steering calls, never a clock.

use super::{Truck, certify_piece, steer_options};
use hitch_tractor::{Piece, State, TractorPath};

/// Steering calls the pass may spend.
pub(crate) const SHORTCUT_CALLS: usize = 32;

/// The shortcut pieces and the number of shortcuts taken.
pub(crate) fn shortcut(t: &Truck, pieces: Vec<Piece>) -> (Vec<Piece>, usize) {
    let v = &t.vehicle;
    let opts = steer_options(t.opt);
    let cost = |p: &[Piece]| {
        TractorPath {
            start: t.start,
            pieces: p.to_vec(),
        }
        .cost(1.0, t.opt.cusp_penalty)
    };
    let cusps = |p: &[Piece]| {
        TractorPath {
            start: t.start,
            pieces: p.to_vec(),
        }
        .cusps()
    };
    // With a zero cusp penalty a gear change costs nothing in the user's
    // cost, yet no driver takes one more for free: the pass then never adds
    // one (lexicographic: not more gear changes, then a lower cost).
    let free_cusps = t.opt.cusp_penalty.is_nan() || t.opt.cusp_penalty <= 0.0;
    let boundaries = |p: &[Piece]| {
        let mut q = t.start;
        let mut out = vec![q];
        for x in p {
            q = x.state_at(v, q, x.length);
            out.push(q);
        }
        out
    };
    let end_ok = |p: &[Piece]| {
        let q: State = boundaries(p).last().copied().unwrap_or(t.start);
        // Half the tolerance: room for the rounding of the final merge of
        // equal pieces.
        q.error_to(t.goal) <= 0.5 * opts.tolerance
    };
    let mut path = pieces;
    let mut calls = 0;
    let mut taken = 0;
    let mut i = 0;
    while i + 2 <= path.len() && calls < SHORTCUT_CALLS {
        if t.deadline.expired() {
            break;
        }
        let states = boundaries(&path);
        let old = cost(&path);
        let old_cusps = cusps(&path);
        let mut j = path.len();
        let mut replaced = None;
        while j >= i + 2 && calls < SHORTCUT_CALLS {
            calls += 1;
            let accept = |cand: &TractorPath| {
                let mut new: Vec<Piece> = path[..i].to_vec();
                new.extend_from_slice(&cand.pieces);
                new.extend_from_slice(&path[j..]);
                if cost(&new) >= old - 1e-9
                    || (free_cusps && cusps(&new) > old_cusps)
                    || !end_ok(&new)
                {
                    return false;
                }
                let mut at = states[i];
                cand.pieces.iter().all(|p| {
                    let ok = certify_piece(t, at, *p, None).is_some();
                    at = p.state_at(v, at, p.length);
                    ok
                })
            };
            if let Ok(s) = hitch_tractor::steer_accepting(v, states[i], states[j], &opts, accept) {
                let mut new: Vec<Piece> = path[..i].to_vec();
                new.extend(s.path.pieces);
                new.extend_from_slice(&path[j..]);
                replaced = Some(new);
                break;
            }
            j = i + (j - i) / 2;
        }
        if let Some(new) = replaced {
            path = new;
            taken += 1;
        }
        i += 1;
    }
    (path, taken)
}
