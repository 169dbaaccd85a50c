//! The eight examples of the seed paper (A. A. Ardentov, *Controlling of a
//! mobile robot with a trailer and its nilpotent approximation*, RCD 2016,
//! §5: Figs. reparking1–3 and parking1–5) as data.
//!
//! Not part of the hitch-planner library: data of the `hitch paper`
//! command, shared with the planner's tests and `hitch-probe planner
//! optimal-paper`, which include this file as a module
//! (`#[path = …] mod paper_examples;`).

#![allow(dead_code)]

use hitch_trailer::TrailerPose;
use std::f64::consts::PI;

/// One example of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Example {
    /// The figure's label, e.g. `"parking 2"`.
    pub(crate) figure: &'static str,
    /// `(l_r, l_t)`.
    pub(crate) lengths: (f64, f64),
    /// Start `q₀`.
    pub(crate) start: TrailerPose,
    /// Goal `q₁`.
    pub(crate) goal: TrailerPose,
    /// Weight `α` of `∫√(u₁² + α²u₂²)` (1 unless stated).
    pub(crate) alpha: f64,
    /// Reparking (figure-eight search) or parking.
    pub(crate) reparking: bool,
    /// The paper's algorithm for the figure: the single nilpotent step
    /// (`false`) or the improved one with restarts (`true`).
    pub(crate) improved: bool,
    /// The paper's reported ε, as printed.
    pub(crate) paper_eps: &'static str,
}

const fn pose(x: f64, y: f64, t: f64, p: f64) -> TrailerPose {
    TrailerPose::new(x, y, t, p)
}

/// The eight examples, in the paper's order.
pub(crate) fn examples() -> [Example; 8] {
    let e = |figure, lengths, start, goal, alpha, reparking, improved, paper_eps| Example {
        figure,
        lengths,
        start,
        goal,
        alpha,
        reparking,
        improved,
        paper_eps,
    };
    [
        e(
            "reparking 1",
            (0.0, 2.0),
            pose(0.0, 0.0, 0.0, PI / 4.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            1.0,
            true,
            false,
            "< 0.001",
        ),
        e(
            "reparking 2",
            (1.0, 5.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            pose(0.0, 0.0, 0.0, -PI / 3.0),
            1.0,
            true,
            false,
            "> 0.7",
        ),
        e(
            "reparking 3",
            (1.0, 5.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            pose(0.0, 0.0, 0.0, -PI / 3.0),
            1.76113,
            true,
            false,
            "improved",
        ),
        e(
            "parking 1",
            (1.0, 4.0),
            pose(0.0, 0.0, 0.0, PI / 3.0),
            pose(-1.0, 1.0, PI / 2.0, 0.0),
            1.0,
            false,
            false,
            "> 0.72",
        ),
        e(
            "parking 2",
            (1.0, 4.0),
            pose(0.0, 0.0, 0.0, PI / 3.0),
            pose(-1.0, 1.0, PI / 2.0, 0.0),
            1.0,
            false,
            true,
            "< 0.022",
        ),
        e(
            "parking 3",
            (2.0, 3.0),
            pose(0.0, 0.0, 0.0, 0.0),
            pose(1.0, 0.5, PI, 0.0),
            1.0,
            false,
            true,
            "≈ 0.935 (first step > 4.1)",
        ),
        e(
            "parking 4",
            (3.0, 2.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            pose(1.0, 3.0, PI, 0.0),
            1.0,
            false,
            true,
            "≈ 0.53 (first step > 6.11)",
        ),
        e(
            "parking 5",
            (0.0, 4.0),
            pose(0.0, 0.0, 0.0, PI / 2.0),
            pose(-3.0, 0.1, PI / 3.0, PI / 2.0),
            1.0,
            false,
            true,
            "≈ 1 (first step > 3.8)",
        ),
    ]
}
