//! The stages of the inverse solver, as data: [`STAGES`] lists them in the
//! order they are tried, and [`search`] runs that list on a normalized,
//! reduced target until one stage returns an accepted answer. Every answer
//! records the stage that produced it ([`Certificate::stage`]).
//!
//! [`Certificate::stage`]: super::Certificate::stage

use super::accept::acceptable;
use super::continuation::continuation;
use super::elliptic::{ETable, esearch, esearch_with, etable_starts};
use super::fig8;
use super::glued;
use super::line;
use super::near_line::{line_starts, near_line, near_line_within};
use super::newton::{Lm, lm, lm_weighted, newton_polish};
use super::normal::{W, residual_of};
use super::options::SolveOptions;
use super::scale::scale_continuation;
use super::table::{Table, start_w, starts};
use super::tables::Tables;
use crate::exp::Fam;
use crate::group::Point;
use crate::prec;
use rayon::prelude::*;

/// Which stage of the solver produced an answer (the `id` of a [`Stage`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum StageId {
    /// The target 0.
    Origin,
    /// The figure-eight family to (0, 0, 0, v), in closed form.
    FigureEight,
    /// Phase shooting next to the figure-eight points, before the table.
    EightShooting,
    /// Levenberg–Marquardt from the nearest table starts.
    NearestStarts,
    /// Phase shooting farther from the figure-eight points.
    EightShootingWide,
    /// Continuation from the point a stuck start reaches.
    StuckContinuation,
    /// One-dimensional shooting in the midpoint chart near the abnormal lines.
    LineShooting,
    /// Linearized starts at the abnormal lines.
    LineStarts,
    /// The glued chart next to the separatrix.
    GluedChart,
    /// Search in the elliptic chart.
    EllipticChart,
    /// Midpoint-chart continuation from the covector and elliptic tables.
    MidpointContinuation,
    /// Wider search in the elliptic chart near the abnormal lines.
    EllipticWide,
    /// Continuation from wider rings of table starts, in parallel.
    WideRings,
    /// Continuation in the blow-up scale near the abnormal lines.
    ScaleContinuation,
}

/// One stage of the solver: its id, a short name and what it does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stage {
    /// The id recorded in [`Certificate::stage`](super::Certificate::stage).
    pub id: StageId,
    /// A short name (the serialized form of the id).
    pub name: &'static str,
    /// What the stage does, in one line.
    pub about: &'static str,
}

/// The stages in the order [`solve`](super::solve) tries them. The first
/// two are closed forms decided before the search; the search runs the
/// rest in this order and stops at the first accepted answer.
pub const STAGES: &[Stage] = &[
    Stage {
        id: StageId::Origin,
        name: "origin",
        about: "the target 0: the constant curve, length 0",
    },
    Stage {
        id: StageId::FigureEight,
        name: "figure-eight",
        about: "targets (0, 0, 0, v): the figure-eight family k = k₀ in closed form, phase 0",
    },
    Stage {
        id: StageId::EightShooting,
        name: "eight-shooting",
        about: "next to the figure-eight points (max(|x̂|, |ŷ|, |ẑ|^½) < 0.3): phase shootings in the elliptic chart",
    },
    Stage {
        id: StageId::NearestStarts,
        name: "nearest-starts",
        about: "Levenberg–Marquardt in the covector chart from the 8 nearest table starts",
    },
    Stage {
        id: StageId::EightShootingWide,
        name: "eight-shooting-wide",
        about: "the phase shootings for max(|x̂|, |ŷ|, |ẑ|^½) in [0.3, 0.6)",
    },
    Stage {
        id: StageId::StuckContinuation,
        name: "stuck-continuation",
        about: "continuation from the end point of the best stuck start to the target",
    },
    Stage {
        id: StageId::LineShooting,
        name: "line-shooting",
        about: "near the abnormal lines: one-dimensional shooting in α̂ in the midpoint chart",
    },
    Stage {
        id: StageId::LineStarts,
        name: "line-starts",
        about: "very near the abnormal lines (ε < 0.05): linearized starts, blown-up Levenberg–Marquardt",
    },
    Stage {
        id: StageId::GluedChart,
        name: "glued-chart",
        about: "near the abnormal lines: two half-solitons and a straight run (the glued chart)",
    },
    Stage {
        id: StageId::EllipticChart,
        name: "elliptic-chart",
        about: "search in the elliptic chart (ln m_c, τ, p, ln σ) from the elliptic table",
    },
    Stage {
        id: StageId::MidpointContinuation,
        name: "midpoint-continuation",
        about: "near the abnormal lines: midpoint-chart continuation from both tables",
    },
    Stage {
        id: StageId::EllipticWide,
        name: "elliptic-wide",
        about: "near the abnormal lines: the elliptic chart with the plain metric and more entries",
    },
    Stage {
        id: StageId::WideRings,
        name: "wide-rings",
        about: "continuation from rings of table starts of radius 1, 2, 4, 8, in parallel",
    },
    Stage {
        id: StageId::ScaleContinuation,
        name: "scale-continuation",
        about: "near the abnormal lines: continuation in the blow-up scale from a far member",
    },
];

/// The stages the search runs (after the closed forms).
const SEARCH: &[Stage] = STAGES.split_at(2).1;

impl StageId {
    /// The stage's entry of [`STAGES`].
    pub fn stage(self) -> &'static Stage {
        &STAGES[self as usize]
    }
    /// The stage's short name.
    pub fn name(self) -> &'static str {
        self.stage().name
    }
}

impl std::fmt::Display for StageId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// An accepted answer of the search on a normalized, reduced target.
pub(super) struct Found {
    pub(super) w: W,
    /// The elliptic-chart arc (family, (ln m_c, τ, p, ln σ), ψ-flipped)
    /// when the solution came from [`scale_continuation`].
    pub(super) arc: Option<(Fam, W, bool)>,
    /// The glued-chart arc (sign class, (s₁, s₂, G, ln σ), ψ-flipped)
    /// when the solution came from [`glued`] beyond the elliptic chart.
    pub(super) glue: Option<(glued::Glue, W, bool)>,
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

/// Run the stages of [`STAGES`] after the closed forms on a normalized,
/// reduced target; `Err((best residual, starts tried))` if none answers.
pub(super) fn search(
    tables: &Tables,
    q: Point,
    opts: &SolveOptions,
) -> Result<Found, (f64, usize)> {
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
    for stage in SEARCH {
        if let Some(f) = s.run(stage.id) {
            return Ok(Found {
                stage: stage.id,
                ..f
            });
        }
    }
    Err((s.best_res, s.tried))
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

    #[test]
    fn stage_ids_index_the_list() {
        for (i, s) in STAGES.iter().enumerate() {
            assert_eq!(s.id as usize, i, "{}", s.name);
            let json = serde_json::to_string(&s.id).unwrap();
            assert_eq!(json, format!("\"{}\"", s.name));
        }
    }

    #[test]
    fn the_docs_show_the_list() {
        let docs = include_str!("mod.rs");
        for s in STAGES {
            let row = format!("| `{}` | {} |", s.name, s.about);
            assert!(docs.contains(&row), "solve/mod.rs lacks the row {row}");
        }
    }
}
