//! Operations on a path made of Reeds–Shepp pieces: reverse, split, merge,
//! count cusps.

use hitch_car::{Gear, Path, Segment};

/// The same curve traversed backwards: segments in reverse order, gears
/// flipped, from the end pose of `p`.
pub(crate) fn reversed(p: &Path) -> Path {
    let segs: Vec<Segment> = p
        .segments()
        .iter()
        .rev()
        .map(|s| Segment {
            gear: match s.gear {
                Gear::Forward => Gear::Backward,
                Gear::Backward => Gear::Forward,
            },
            ..*s
        })
        .collect();
    Path::from_segments(p.end_pose(), p.radius(), p.model(), &segs)
}

/// Joins consecutive pieces whose segments (equal neighbours fused,
/// zero-length ones dropped) fit in one [`Path`] of at most
/// [`hitch_car::MAX_SEGMENTS`] segments: the same curve, fewer pieces.
pub(crate) fn merge_pieces(pieces: &[Path]) -> Vec<Path> {
    let mut out: Vec<Path> = Vec::new();
    for p in pieces {
        if let Some(last) = out.last_mut() {
            let mut segs: Vec<Segment> = Vec::new();
            for s in last.segments().iter().chain(p.segments()) {
                if s.length <= 0.0 {
                    continue;
                }
                match segs.last_mut() {
                    Some(t) if t.steer == s.steer && t.gear == s.gear => t.length += s.length,
                    _ => segs.push(*s),
                }
            }
            if segs.len() <= hitch_car::MAX_SEGMENTS {
                *last = Path::from_segments(last.start(), last.radius(), last.model(), &segs);
                continue;
            }
        }
        out.push(*p);
    }
    out
}

/// Gear changes along consecutive pieces as a driver feels them (runs of
/// one gear shorter than 1 mm are not felt): the count of
/// [`CarPlan::cusps`](super::CarPlan::cusps).
pub fn cusps(pieces: &[Path]) -> usize {
    crate::cusps::count(
        pieces
            .iter()
            .flat_map(|p| p.segments())
            .map(|s| (s.gear.sign(), s.length)),
    )
}

/// Splits a sequence of pieces at arc length `s`: pieces before (the last
/// one truncated) and after (the first one starting at the pose at `s`).
pub(crate) fn split_at(pieces: &[Path], s: f64) -> (Vec<Path>, Vec<Path>) {
    let mut before = Vec::new();
    let mut after = Vec::new();
    let mut rest = s;
    let mut done = false;
    for p in pieces {
        if done {
            after.push(*p);
            continue;
        }
        let l = p.length();
        if rest >= l {
            before.push(*p);
            rest -= l;
            continue;
        }
        let (a, b) = split_path(p, rest);
        before.push(a);
        after.push(b);
        done = true;
    }
    (before, after)
}

/// Splits one path at arc length `s` (`0 ≤ s ≤ length`).
pub(crate) fn split_path(p: &Path, s: f64) -> (Path, Path) {
    let mut head: Vec<Segment> = Vec::new();
    let mut tail: Vec<Segment> = Vec::new();
    let mut rest = s;
    for seg in p.segments() {
        if rest >= seg.length {
            head.push(*seg);
            rest -= seg.length;
        } else if rest > 0.0 {
            head.push(Segment {
                length: rest,
                ..*seg
            });
            tail.push(Segment {
                length: seg.length - rest,
                ..*seg
            });
            rest = 0.0;
        } else {
            tail.push(*seg);
        }
    }
    let a = Path::from_segments(p.start(), p.radius(), p.model(), &head);
    let b = Path::from_segments(a.end_pose(), p.radius(), p.model(), &tail);
    (a, b)
}
