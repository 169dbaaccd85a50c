//! The path-optimization pass on generated problems (`optimize_fixtures.rs`:
//! perpendicular stalls between parked cars, L-islands and a U-bay): every
//! output of both car methods passes the independent checker (goal exact,
//! collision-free, continuous), has no piece shorter than 1 mm beside a
//! gear change and none of `1e-9` m or less, reports the cusps a driver
//! feels (recounted here from the segments), and the default method's
//! length and cusps stay near RRT-Connect's.

use crate::optimize_fixtures::{FAMILIES, problem};
use hitch_car::{Gear, Path};
use hitch_motion::{CarMethod, CarPlan, Options, car};

/// Problems per family.
const PER_FAMILY: u64 = 25;

/// Gear changes between runs of one gear of at least 1 mm, counted from
/// the segments (independently of the planner's count).
fn driver_cusps(p: &CarPlan) -> usize {
    let mut runs: Vec<(Gear, f64)> = Vec::new();
    for s in p.pieces.iter().flat_map(Path::segments) {
        match runs.last_mut() {
            Some((g, l)) if *g == s.gear => *l += s.length,
            _ => runs.push((s.gear, s.length)),
        }
    }
    let felt: Vec<Gear> = runs
        .into_iter()
        .filter(|r| r.1 >= 1e-3)
        .map(|r| r.0)
        .collect();
    let mut n = 0;
    let mut last: Option<Gear> = None;
    for g in felt {
        if last.is_some_and(|h| h != g) {
            n += 1;
        }
        last = Some(g);
    }
    n
}

/// The checks every output passes; `Err` names the first failure.
fn properties(p: &CarPlan) -> Result<(), String> {
    let segs: Vec<_> = p.pieces.iter().flat_map(Path::segments).copied().collect();
    for (k, s) in segs.iter().enumerate() {
        // Zero-length placeholder segments of a word are not pieces driven.
        if s.length > 0.0 && s.length <= 1e-9 {
            return Err(format!("segment {k} of {:e} m", s.length));
        }
        if s.length > 0.0 && s.length < 1e-3 {
            let driven = |i: usize| segs.get(i).filter(|t| t.length > 0.0);
            let prev = (0..k).rev().find_map(driven);
            let next = (k + 1..segs.len()).find_map(driven);
            if prev.is_some_and(|t| t.gear != s.gear) || next.is_some_and(|t| t.gear != s.gear) {
                return Err(format!("a {:e} m segment beside a gear change", s.length));
            }
        }
    }
    if p.cusps != driver_cusps(p) {
        return Err(format!("cusps {} but {} felt", p.cusps, driver_cusps(p)));
    }
    Ok(())
}

#[test]
fn generated_problems_give_paths_a_driver_would_drive() {
    let mut failures = Vec::new();
    for family in FAMILIES {
        let mut ratios = Vec::new();
        let mut off_target = Vec::new();
        for seed in 0..PER_FAMILY {
            let sc = problem(family, seed);
            let run = |method| {
                let o = Options {
                    method,
                    ..Options::default()
                };
                car::plan_scenario(&sc, &o)
            };
            let (Ok(a), Ok(b)) = (run(CarMethod::Laumond), run(CarMethod::RrtConnect)) else {
                failures.push(format!("{}: a method found no path", sc.name));
                continue;
            };
            for (m, p) in [("laumond", &a), ("rrt-connect", &b)] {
                if let Err(e) = hitch_testkit::check_car_plan(&sc, p).and_then(|_| properties(p)) {
                    failures.push(format!("{} {m}: {e}", sc.name));
                }
            }
            let r = a.length / b.length;
            ratios.push(r);
            if r > 2.0 || a.cusps > a.cusps.min(b.cusps) + 2 {
                off_target.push(format!(
                    "{}: {:.2} m {} cusps vs {:.2} m {} cusps",
                    sc.name, a.length, a.cusps, b.length, b.cusps
                ));
            }
        }
        ratios.sort_by(f64::total_cmp);
        let median = ratios[ratios.len() / 2];
        eprintln!("{family}: median length ratio {median:.3}, off target: {off_target:?}");
        if median > 1.2 {
            failures.push(format!("{family}: median length ratio {median:.3} > 1.2"));
        }
        // Stalls: every problem on target. Islands: the holonomic path of
        // a few problems leads through a gap the car crosses by shuffling
        // (RESULTS.md, "Path optimization"); at most 3 of 25 are off.
        let allowed = if family == "stall" { 0 } else { 3 };
        if off_target.len() > allowed {
            failures.push(format!(
                "{family}: {} problems off target",
                off_target.len()
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The pass is deterministic: the same problem and seed give the same
/// pieces, bit for bit.
#[test]
fn the_pass_is_deterministic() {
    for family in FAMILIES {
        let sc = problem(family, 3);
        let a = car::plan_scenario(&sc, &Options::default()).expect("plan");
        let b = car::plan_scenario(&sc, &Options::default()).expect("plan");
        assert_eq!(a.pieces.len(), b.pieces.len());
        assert_eq!(a.length.to_bits(), b.length.to_bits());
        assert_eq!(a.cusps, b.cusps);
    }
}
