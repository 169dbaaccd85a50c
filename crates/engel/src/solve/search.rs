//! The search: [`search`] runs the stages of [`STAGES`] after the closed
//! forms on a normalized, reduced target until one returns an accepted
//! answer.

use super::accept::acceptable;
use super::continuation::continuation;
use super::elliptic::{ETable, esearch, esearch_with, etable_starts};
use super::fig8;
use super::glued;
use super::glued::model::Glue;
use super::line;
use super::near_line::{line_starts, near_line, near_line_within};
use super::newton::{Lm, lm, lm_weighted, newton_polish};
use super::normal::{W, residual_of};
use super::options::SolveOptions;
use super::scale::scale_continuation;
#[cfg(doc)]
use super::stage::STAGES;
use super::stage::{SEARCH, StageId};
use super::table::{Table, start_w, starts};
use super::tables::Tables;
use crate::exp::Fam;
use crate::group::Point;
use crate::prec;
use rayon::prelude::*;

/// An accepted answer of the search on a normalized, reduced target.
pub(super) struct Found {
    pub(super) w: W,
    /// The elliptic-chart arc (family, (ln m_c, τ, p, ln σ), ψ-flipped)
    /// when the solution came from [`scale_continuation`].
    pub(super) arc: Option<(Fam, W, bool)>,
    /// The glued-chart arc (sign class, (s₁, s₂, G, ln σ), ψ-flipped)
    /// when the solution came from [`glued`] beyond the elliptic chart.
    pub(super) glue: Option<(Glue, W, bool)>,
    /// The midpoint-chart unknowns when the solution came from there.
    pub(super) mid: Option<W>,
    pub(super) iterations: usize,
    pub(super) starts: usize,
    pub(super) stage: StageId,
}

/// Normalized targets with max(|x̂|, |ŷ|, |ẑ|^{1/2}) below this try the
/// figure-eight phase shooting ([`fig8`]) before the table starts (the
/// measured trade-off is in `crates/engel/RESULTS.md`).
const FIG8_FIRST: f64 = 0.3;

/// Normalized targets with max(|x̂|, |ŷ|, |ẑ|^{1/2}) in [FIG8_FIRST, this)
/// try the figure-eight phase shooting after the nearest table starts.
const FIG8_LAST: f64 = 0.6;

/// The state of one search: the target, what the stages have tried, and
/// the best stuck start of the nearest-starts stage.
struct Search<'a> {
    q: Point,
    opts: &'a SolveOptions,
    tables: &'a Tables,
    tab: &'a Table,
    etab: &'a ETable,
    tried: usize,
    best_res: f64,
    /// Near the abnormal lines (ε < 0.05): the blow-up row weights.
    line: Option<(f64, [f64; 4])>,
    /// Row weights of the final check: the blow-up near the abnormal lines.
    check_rw: [f64; 4],
    /// The best start of the nearest-starts stage that got stuck.
    stuck: Option<Lm>,
}

/// Why the search found no answer.
pub(super) struct Miss {
    /// The best scaled residual any start reached.
    pub(super) best_residual: f64,
    /// Starts tried over all stages.
    pub(super) starts: usize,
    /// The stages that applied to the target (tried at least one start)
    /// and found no certified answer, in order.
    pub(super) stages: Vec<StageId>,
}

/// Run the stages of [`STAGES`] after the closed forms on a normalized,
/// reduced target; a [`Miss`] if none answers.
pub(super) fn search(tables: &Tables, q: Point, opts: &SolveOptions) -> Result<Found, Miss> {
    let line = near_line(q);
    let mut s = Search {
        q,
        opts,
        tables,
        tab: &tables.starts,
        etab: &tables.elliptic,
        tried: 0,
        best_res: f64::INFINITY,
        line,
        check_rw: near_line_within(q, 0.3).map_or([1.0; 4], |x| x.1),
        stuck: None,
    };
    let mut stages = Vec::new();
    for stage in SEARCH {
        let before = s.tried;
        if let Some(f) = s.run(stage.id) {
            return Ok(Found {
                stage: stage.id,
                ..f
            });
        }
        // Every stage counts a start as soon as it applies to the target.
        if s.tried > before {
            stages.push(stage.id);
        }
    }
    Err(Miss {
        best_residual: s.best_res,
        starts: s.tried,
        stages,
    })
}

/// The answer of [`search`] as a plain unit-time chart point, for the far
/// members of the scale continuation (`None` for chart answers).
pub(super) fn far_solve(tables: &Tables, q: Point, opts: &SolveOptions) -> Option<W> {
    let f = search(tables, q, opts).ok()?;
    if f.arc.is_some() || f.glue.is_some() {
        return None;
    }
    Some(f.w)
}

/// The straight segment with the target's (x̂, ŷ) = r(cos a, sin a): its
/// chart point (a − π/2, 0, 0, r) (controls (−sin θ, cos θ) = (cos a,
/// sin a)) and its end point (x̂, ŷ, 0, r³ sin a / 6); `None` for r = 0.
fn segment_start(q: Point) -> Option<(W, Point)> {
    let r = q[0].hypot(q[1]);
    if r.is_nan() || r <= 0.0 {
        return None;
    }
    let a = q[1].atan2(q[0]);
    let w = [a - std::f64::consts::FRAC_PI_2, 0.0, 0.0, r];
    Some((w, [q[0], q[1], 0.0, r * r * q[1] / 6.0]))
}

/// max(|x̂|, |ŷ|, |ẑ|^{1/2}): the distance from the figure-eight points.
fn eight_distance(q: Point) -> f64 {
    q[0].abs().max(q[1].abs()).max(q[2].abs().sqrt())
}

impl Search<'_> {
    /// Every candidate is finished by Newton in the (blown-up) residual and
    /// accepted only if its length is converged (module docs, step 6).
    fn finish(&self, l: Lm, iterations: usize) -> Option<Lm> {
        let q = self.q;
        let mut cands = vec![l];
        if let Some((_, rw)) = self.line
            && let Some(p) = lm_weighted(cands[0].w, q, self.opts.max_iterations, rw)
        {
            cands.push(p);
        }
        for c in &cands {
            let Some((w, res, est)) = newton_polish(c.w, q, self.check_rw, 8) else {
                continue;
            };
            let p = Lm {
                w,
                res,
                iterations: iterations + c.iterations,
            };
            if acceptable(&p) && est <= prec::LENGTH_CONVERGED {
                return Some(p);
            }
        }
        // Lingering arcs (σℓ > 6): judge the length in the midpoint chart.
        cands
            .iter()
            .filter(|c| c.w[2].abs() > 36.0)
            .find_map(|c| line::certify_start(c.w, q, self.check_rw))
            .map(|p| Lm {
                iterations: iterations + p.iterations,
                ..p
            })
    }

    /// A covector-chart answer.
    fn done(&self, l: Lm) -> Found {
        Found {
            w: l.w,
            arc: None,
            glue: None,
            mid: None,
            iterations: l.iterations,
            starts: self.tried,
            stage: StageId::Origin,
        }
    }

    /// Run one stage; `Some` with an accepted answer.
    fn run(&mut self, stage: StageId) -> Option<Found> {
        let q = self.q;
        let max_it = self.opts.max_iterations;
        match stage {
            StageId::Origin | StageId::FigureEight => None,
            StageId::EightShooting => {
                // The table starts and the generic charts stall next to the
                // figure-eight points (the phase direction of the k₀ family
                // is degenerate).
                if eight_distance(q) >= FIG8_FIRST {
                    return None;
                }
                self.tried += 1;
                let l = fig8::fig8_solve(q, max_it, &|l| self.finish(l, 0))?;
                Some(self.done(l))
            }
            StageId::NearestStarts => {
                let near = starts(self.tab, q, 1);
                for &e in near.iter().take(8) {
                    self.tried += 1;
                    if let Some(l) = lm(start_w(self.tab, e), q, max_it) {
                        self.best_res = self.best_res.min(l.res);
                        if !acceptable(&l) {
                            if l.res < 1e-2 && self.stuck.as_ref().is_none_or(|s| l.res < s.res) {
                                self.stuck = Some(l);
                            }
                            continue;
                        }
                        if let Some(l) = self.finish(l, 0) {
                            return Some(self.done(l));
                        }
                    }
                }
                None
            }
            StageId::SegmentContinuation => {
                // Next to the end points of straight segments the table has
                // few starts (its geodesics are bucketed by end point, and
                // the segments are a curve in the normalized targets): start
                // on the segment itself, (θ, ĉ, α̂, T) = (a − π/2, 0, 0, r)
                // for (x̂, ŷ) = r(cos a, sin a), whose end point is
                // (x̂, ŷ, 0, r³ sin a / 6), and follow it to the target.
                let (w, key) = segment_start(q)?;
                self.tried += 1;
                let l = lm(w, q, max_it)
                    .filter(acceptable)
                    .or_else(|| continuation(w, key, q, max_it).filter(acceptable))?;
                let l = self.finish(l, 0)?;
                Some(self.done(l))
            }
            StageId::EightShootingWide => {
                if !(FIG8_FIRST..FIG8_LAST).contains(&eight_distance(q)) {
                    return None;
                }
                self.tried += 1;
                let l = fig8::fig8_solve(q, max_it, &|l| self.finish(l, 0))?;
                Some(self.done(l))
            }
            StageId::StuckContinuation => {
                // From the point the best stuck start reaches (on the image
                // of Exp by construction) to the target.
                let st = self.stuck.take()?;
                let (r, _) = residual_of(st.w, q)?;
                self.tried += 1;
                let key0 = [q[0] + r[0], q[1] + r[1], q[2] + r[2], q[3] + r[3]];
                let l = continuation(st.w, key0, q, max_it).filter(acceptable)?;
                let l = self.finish(l, st.iterations)?;
                Some(self.done(l))
            }
            StageId::LineShooting => {
                let (_, rw) = near_line_within(q, 0.3)?;
                self.tried += 1;
                let (l, mid) = line::line_solve(q, rw)?;
                Some(Found {
                    mid: Some(mid),
                    ..self.done(l)
                })
            }
            StageId::LineStarts => {
                let (_, rw) = self.line?;
                self.tried += 6;
                line_starts(q, rw, max_it)
                    .into_iter()
                    .find_map(|l| self.finish(l, 0))
                    .map(|l| self.done(l))
            }
            StageId::GluedChart => {
                // Two half-solitons and a straight run, for m_c below the
                // elliptic chart's reach; a few ms, cheaper than the stages
                // below.
                let (_, rw) = near_line_within(q, 0.3)?;
                self.tried += 1;
                let (sol, _) = glued::glued_solve(q, rw)?;
                let (arc, glue, w) = match sol {
                    glued::Solution::Elliptic(fam, e, flip, w) => (Some((fam, e, flip)), None, w),
                    glued::Solution::Glued(g, x, flip, w) => (None, Some((g, x, flip)), w),
                };
                Some(Found {
                    w,
                    arc,
                    glue,
                    mid: None,
                    iterations: 0,
                    starts: self.tried,
                    stage,
                })
            }
            StageId::EllipticChart => {
                let mut tried = self.tried;
                let r = esearch(self.etab, q, max_it, &mut tried, &|l| self.finish(l, 0));
                self.tried = tried;
                r.map(|l| self.done(l))
            }
            StageId::MidpointContinuation => {
                let (_, rw) = near_line_within(q, 0.3)?;
                let mut cand: Vec<(W, Point)> = starts(self.tab, q, 1)
                    .iter()
                    .take(24)
                    .map(|&e| (start_w(self.tab, e), self.tab.keys[e as usize]))
                    .collect();
                cand.extend(etable_starts(self.etab, q, 24));
                self.tried += cand.len();
                for rws in [rw, [1.0; 4]] {
                    if let Some((l, mid)) = line::mid_search(q, &cand, rws) {
                        return Some(Found {
                            mid: Some(mid),
                            ..self.done(l)
                        });
                    }
                }
                None
            }
            StageId::EllipticWide => {
                // The arcs with a hook (a swing of the pendulum) at an end
                // of the lingering part.
                near_line_within(q, 0.3)?;
                let mut tried = self.tried;
                let r = esearch_with(self.etab, q, max_it, &mut tried, [1.0; 4], (4, 96), &|l| {
                    self.finish(l, 0)
                });
                self.tried = tried;
                r.map(|l| self.done(l))
            }
            StageId::WideRings => self.wide_rings(),
            StageId::ScaleContinuation => {
                near_line_within(q, 0.3)?;
                self.tried += 1;
                let (opts, tables) = (self.opts, self.tables);
                let (fam, e, flip, w, its) =
                    scale_continuation(q, &|p| far_solve(tables, p, opts))?;
                Some(Found {
                    w,
                    arc: Some((fam, e, flip)),
                    glue: None,
                    mid: None,
                    iterations: its,
                    starts: self.tried,
                    stage,
                })
            }
        }
    }

    /// Continuation from the nearest entries, then wider rings, in
    /// parallel, with a deterministic choice: by (length, start index),
    /// never by arrival.
    fn wide_rings(&mut self) -> Option<Found> {
        let (q, tab, opts) = (self.q, self.tab, self.opts);
        for r in [1i64, 2, 4, 8] {
            let cand: Vec<u32> = starts(tab, q, r);
            let run = |&e: &u32| -> Option<(f64, u32, Lm)> {
                let l = continuation(
                    start_w(tab, e),
                    tab.keys[e as usize],
                    q,
                    opts.max_iterations,
                )?;
                Some((l.w[3], e, l))
            };
            let results: Vec<Option<(f64, u32, Lm)>> = if opts.parallel {
                cand.par_iter().map(run).collect()
            } else {
                cand.iter().map(run).collect()
            };
            self.tried += cand.len();
            let mut good: Vec<(f64, u32, Lm)> = Vec::new();
            for x in results.into_iter().flatten() {
                self.best_res = self.best_res.min(x.2.res);
                if acceptable(&x.2) {
                    good.push(x);
                }
            }
            good.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for (_, _, l) in good {
                if let Some(l) = self.finish(l, 0) {
                    return Some(self.done(l));
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The segment start reaches its end point exactly.
    #[test]
    fn segment_start_reaches_its_end_point() {
        for q in [
            [0.9, 0.3, 0.1, 0.2],
            [1.0, -0.5, 0.0, 0.0],
            [0.0, 1.0, 0.2, 0.3],
        ] {
            let (w, key) = segment_start(q).unwrap();
            let (r, _) = residual_of(w, key).unwrap();
            assert!(r.iter().all(|x| x.abs() < 1e-14), "{q:?}: {r:?}");
        }
        assert!(segment_start([0.0, 0.0, 0.0, 1.0]).is_none());
    }
}
