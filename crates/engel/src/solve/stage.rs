//! The stages of the inverse solver, as data: [`STAGES`] lists them in the
//! order they are tried (module `search` runs them), and every answer
//! records the stage that produced it ([`Certificate::stage`]).
//!
//! [`Certificate::stage`]: super::Certificate::stage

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
    /// Continuation from the straight segment nearest the target.
    SegmentContinuation,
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
        about: "next to the figure-eight points (d₈ < 0.3): phase shootings in the elliptic chart",
    },
    Stage {
        id: StageId::NearestStarts,
        name: "nearest-starts",
        about: "Levenberg–Marquardt in the covector chart from the 8 nearest table starts",
    },
    Stage {
        id: StageId::SegmentContinuation,
        name: "segment-continuation",
        about: "continuation from the straight segment with the target's (x, y) to the target",
    },
    Stage {
        id: StageId::EightShootingWide,
        name: "eight-shooting-wide",
        about: "the phase shootings farther from the figure-eight points (d₈ in [0.3, 0.6))",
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
pub(super) const SEARCH: &[Stage] = STAGES.split_at(2).1;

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
        let docs = include_str!("../lib.rs");
        for s in STAGES {
            let row = format!("| `{}` | {} |", s.name, s.about);
            assert!(docs.contains(&row), "lib.rs lacks the row {row}");
        }
    }
}
