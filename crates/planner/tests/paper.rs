//! The seed paper's eight examples: the paper's algorithm as published and
//! exact steering to ε ≤ 1e-9.

use crate::common::paper_examples::examples;
use crate::common::paper_table::run_all;
use hitch_planner::prec::TARGET_ERROR;
use hitch_planner::repark::FigureEight;
use hitch_trailer::TrailerRobot;
use hitch_trailer::coords::Coords;

#[test]
fn every_paper_example_is_reached_exactly() {
    let rows = run_all().unwrap();
    assert_eq!(rows.len(), 8);
    for r in &rows {
        eprintln!(
            "{:12} paper chart ε = {:.3e} (first {:.3e}), corrected ε = {:.3e} (first {:.3e}), exact ε = {:.1e}, cost {:.4}, {} pieces, {:.3} s",
            r.example.figure,
            r.eps_paper,
            r.first_step_paper,
            r.eps_privileged,
            r.first_step_privileged,
            r.eps_exact,
            r.cost_exact,
            r.pieces_exact,
            r.seconds_exact
        );
        assert!(
            r.eps_exact <= TARGET_ERROR,
            "{}: {}",
            r.example.figure,
            r.eps_exact
        );
        // No wall-clock assertion: on a loaded machine it fails by chance
        // (reparking 1 took 5.9 s under load, issue 19); speed is measured
        // by the benches.
        assert!(r.cost_exact > 0.0 && r.cost_exact.is_finite());
    }
    let by = |f: &str| rows.iter().find(|r| r.example.figure == f).unwrap();
    // The paper's reported accuracies, reproduced with the paper's chart:
    // Fig. reparking1 ε < 0.001; Fig. reparking2 rough (paper: > 0.7,
    // hitch: 0.555 at the best phase); the dilation α = 1.76113 fixes it.
    assert!(by("reparking 1").eps_paper < 1e-3);
    let r2 = by("reparking 2").eps_paper;
    assert!(r2 > 0.5 && r2 < 0.6, "{r2}");
    assert!(by("reparking 3").eps_paper < 1e-3);
    // Parking 1: one step, paper: ε > 0.72.
    let p1 = by("parking 1").eps_paper;
    assert!(p1 > 0.72 && p1 < 1.0, "{p1}");
    // The corrected chart's first step is much closer for parking 1.
    assert!(by("parking 1").eps_privileged < 0.2);
    // Parking 2: the improved algorithm, paper: ε < 0.022.
    assert!(by("parking 2").eps_paper < 0.022);
    // Optimal refinement (direct method on the exact plan(s), multiple and
    // single shooting on the true Hamiltonian system): a verified normal
    // extremal, no costlier than the exact plan, for every example.
    for r in &rows {
        let f = r.example.figure;
        let (c, e) = (r.cost_optimal, r.eps_optimal);
        let (Some(c), Some(e)) = (c, e) else {
            panic!("{f}: optimal refinement failed");
        };
        eprintln!(
            "{f:12} optimal {c:.4} (exact {:.4}), ε {e:.1e}",
            r.cost_exact
        );
        assert!(e <= TARGET_ERROR, "{f}: {e}");
        assert!(c <= r.cost_exact + 1e-9, "{f}: {c} vs {}", r.cost_exact);
    }
    // Parking 4: the exact plan is far from optimal (22.30); the extremal
    // found from it is about a third as long.
    let p4 = by("parking 4");
    assert!(p4.cost_optimal.unwrap() < 0.5 * p4.cost_exact);
}

/// (cont1)–(cont2) equal the forward-pendulum representation of the piece.
#[test]
fn figure_eight_piece_matches_the_papers_controls() {
    for v1 in [3.0, -0.7, 12.5] {
        let fam = FigureEight::new(v1).unwrap();
        for frac in [0.0, 0.3, 0.77] {
            let phase = frac * fam.t_cut;
            let law = fam.piece(phase, 0.0, 1.0).law().unwrap();
            for i in 0..=50 {
                let t = fam.t_cut * i as f64 / 50.0;
                let (a1, a2) = fam.controls(phase, t);
                let (b1, b2) = law.u(t);
                assert!(
                    (a1 - b1).abs() < 1e-12 && (a2 - b2).abs() < 1e-12,
                    "v1 {v1} t {t}: {a1},{a2} vs {b1},{b2}"
                );
            }
        }
    }
}

/// The figure-eight returns the robot to (0, 0, 0) at every phase.
#[test]
fn figure_eight_returns_the_robot() {
    let robot = TrailerRobot::new(1.0, 5.0).unwrap();
    let r = hitch_planner::repark::repark(&robot, 0.4, -0.2, Coords::Paper, 1.0).unwrap();
    assert!(
        r.reached.x.abs() < 1e-10 && r.reached.y.abs() < 1e-10 && r.reached.theta.abs() < 1e-10
    );
    assert!(
        r.error < 1e-9,
        "small reparking has a root of the phase equation: {}",
        r.error
    );
    let _ = examples();
}
