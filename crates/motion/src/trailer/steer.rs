//! The local planner: hitch's exact steering of the true system, or one
//! of Laumond's steering methods (piecewise-constant, sinusoidal; the seed
//! paper's survey), certified along the way. [`Steering`] chooses
//! ([`crate::Options::steering`], `hitch plan --steer`).

use super::certify::{check_motion, first_block};
use super::motion::{Motion, simulate};
use super::rig::Rig;
use hitch_core::Deadline;
use hitch_planner::steer::{SteerMethod, SteerOptions, steer};
use hitch_planner::{Method, PlanOptions, Query};
use hitch_trailer::{ControlLaw, TrailerPose};
use hitch_world::World;

/// The trailer planner's local steering method (`hitch plan --steer`).
///
/// * [`Steering::Sr`]: hitch's exact sub-Riemannian steering (the
///   default): the nilpotent step refined by Newton to `ε ≤ 1e-9`.
/// * [`Steering::Piecewise`], [`Steering::Sinusoidal`]: Laumond's methods
///   ([`hitch_planner::steer`]) with the paper's iteration to `ε ≤ 1e-9`.
///   The piecewise-constant controls become [`Motion::Constant`]s exactly;
///   a sinusoidal segment is held constant on sub-intervals of at most
///   [`HOLD_STEP`] (a zero-order hold, as a controller applies it), and the
///   hold's end error is removed by further rounds of the same method from
///   the reached pose (at most [`HOLD_ROUNDS`]), so every accepted bridge
///   ends within `1e-9` of its goal on the true system, like the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Steering {
    /// hitch's exact sub-Riemannian steering.
    #[default]
    Sr,
    /// Piecewise-constant controls (Lafferriere–Sussmann).
    Piecewise,
    /// Sinusoidal controls (Murray–Sastry).
    Sinusoidal,
}

impl Steering {
    /// Every steering method, in the order of the CLI's help.
    pub const ALL: &[Steering] = &[Steering::Sr, Steering::Piecewise, Steering::Sinusoidal];

    /// `sr`, `piecewise` or `sinusoidal` (the CLI's `--steer` values).
    pub fn name(self) -> &'static str {
        match self {
            Steering::Sr => "sr",
            Steering::Piecewise => "piecewise",
            Steering::Sinusoidal => "sinusoidal",
        }
    }

    /// The method of a [`Steering::name`]; `None` for any other name.
    pub fn from_name(name: &str) -> Option<Steering> {
        Steering::ALL.iter().copied().find(|m| m.name() == name)
    }

    fn laumond(self) -> Option<SteerMethod> {
        match self {
            Steering::Sr => None,
            Steering::Piecewise => Some(SteerMethod::Piecewise),
            Steering::Sinusoidal => Some(SteerMethod::Sinusoidal),
        }
    }
}

/// Longest constant hold of a non-constant steering segment.
pub const HOLD_STEP: f64 = 5e-3;
/// Most rounds of Laumond steering that remove the hold's end error.
pub const HOLD_ROUNDS: usize = 4;

/// The motions of a Laumond steering law: constant segments exactly,
/// others held constant on sub-intervals of at most [`HOLD_STEP`] (the
/// control at each sub-interval's midpoint).
fn held<C: ControlLaw>(law: &C) -> Vec<Motion> {
    let mut out = vec![];
    for k in 0..law.segments() {
        let (a, b) = law.segment(k);
        let d = b - a;
        let u0 = law.control(k, a);
        let um = law.control(k, 0.5 * (a + b));
        let u1 = law.control(k, b);
        if u0 == um && um == u1 {
            out.push(Motion::Constant {
                u1: u0.0,
                u2: u0.1,
                duration: d,
            });
            continue;
        }
        let n = ((d / HOLD_STEP).ceil() as usize).max(1);
        let h = d / n as f64;
        for i in 0..n {
            let (u1, u2) = law.control(k, a + (i as f64 + 0.5) * h);
            out.push(Motion::Constant {
                u1,
                u2,
                duration: h,
            });
        }
    }
    out
}

/// Laumond steering `a → b` by `method` to `ε ≤ 1e-9` (joint limit
/// checked on each round), as motions (see [`Steering`]); `None` if the
/// method does not converge.
fn laumond_motions(
    rig: &Rig,
    method: SteerMethod,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Deadline,
) -> Option<Vec<Motion>> {
    let opts = SteerOptions {
        phi_max: Some(rig.phi_max),
        deadline,
        ..SteerOptions::default()
    };
    let mut q = *a;
    let mut motions: Vec<Motion> = vec![];
    for _ in 0..=HOLD_ROUNDS {
        let query = Query::new(rig.robot, q, *b);
        let err = query.error_of(&q);
        if hitch_planner::plan::reached(err) && !motions.is_empty() {
            return Some(motions);
        }
        let p = steer(&query, method, &opts).ok()?;
        if !p.reached_goal(opts.tolerance) || p.phi_violation.is_some() {
            return None;
        }
        let m = held(&p.law);
        if m.is_empty() {
            return (!motions.is_empty()).then_some(motions);
        }
        let end = simulate(rig, q, &m).ok()?.end();
        let e = query.error_of(&end);
        if !(e.is_finite() && e < err) {
            return None;
        }
        motions.extend(m);
        q = end;
    }
    let e = Query::new(rig.robot, q, *b).error_of(&q);
    hitch_planner::plan::reached(e).then_some(motions)
}

/// Laumond steering certified by [`check_motion`], the end re-simulated
/// from `a` over all motions; `deadline` (the planner's time limit) stops
/// the steering's iteration once passed (`SteerOptions::deadline`).
fn laumond_steer(
    world: &World,
    rig: &Rig,
    margin: f64,
    method: SteerMethod,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Deadline,
) -> Option<Vec<Motion>> {
    let m = laumond_motions(rig, method, a, b, deadline)?;
    let end = simulate(rig, *a, &m).ok()?.end();
    if !hitch_planner::plan::reached(Query::new(rig.robot, *a, *b).error_of(&end)) {
        return None;
    }
    check_motion(world, rig, *a, &m, margin)?;
    Some(m)
}

/// With [`Steering::Sr`], the first stage of exact steering only (fails fast, ≈ 1–10 ms): the
/// nilpotent step in the corrected chart split in 3 pieces, refined by
/// [`hitch_planner::exact::refine_with`] to `ε ≤ 1e-9`, certified by
/// [`check_motion`] (joint limit included). `deadline` (the planner's time
/// limit) stops the refinement within one Newton iteration once passed
/// ([`Deadline::none`] when the caller must finish, e.g. the goal repair).
pub(crate) fn quick_steer(
    world: &World,
    rig: &Rig,
    margin: f64,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Deadline,
) -> Option<Vec<Motion>> {
    // `screened` takes the Laumond branch itself.
    screened(world, rig, margin, a, b, deadline, None)
}

/// A lower bound of the cost of any path `a → b` (no obstacles): the
/// robot's reference point moves at `|u₁| ≤ |u|` while `θ` turns at
/// `|u₂| ≤ |u|`, so `∫|u| ≥ √(|Δp|² + Δθ²)` (Minkowski); the trailer's
/// axle moves at `v` while its heading `ψ = θ + φ` turns at `ω`, with
/// `v² + l_t²ω² ≤ max(1, l_r)²|u|²` (module docs of [`crate::trailer`],
/// "No tunnelling"), so `∫|u| ≥ √(|Δp_t|² + l_t²Δψ²)/max(1, l_r)`.
/// Angles are the wrapped differences (the least a continuous path turns).
pub(crate) fn cost_lower_bound(rig: &Rig, a: &TrailerPose, b: &TrailerPose) -> f64 {
    let (_, ta) = rig.poses(a);
    let (_, tb) = rig.poses(b);
    let robot = (b.x - a.x)
        .hypot(b.y - a.y)
        .hypot(hitch_trailer::wrap_angle(b.theta - a.theta));
    let l_t = rig.robot.l_t();
    let trailer = (tb.x - ta.x)
        .hypot(tb.y - ta.y)
        .hypot(l_t * hitch_trailer::wrap_angle(tb.theta - ta.theta))
        / rig.robot.l_r().max(1.0);
    robot.max(trailer)
}

/// The nilpotent step (the refinement's starting chain) is refused by
/// [`quick_steer_screened`] when it fails the certificate within this
/// fraction of its duration from the start.
pub(crate) const GUESS_BLOCKED_BEFORE: f64 = 0.25;

/// A shortcut's nilpotent step whose cost is at least this factor times
/// the stretch it would replace is not refined.
pub(crate) const STEP_COST_FACTOR: f64 = 1.25;

/// [`quick_steer`] screened before its refinement, for the callers that
/// offer many speculative queries (RRT-Connect's and the lattice's
/// bridges, the shortcuts; not Hybrid A*'s analytic expansion, which ends
/// its search: there the screen refused bridges from the start on the
/// parking families that refine clear):
///
/// * with `below` (a shortcut, which must cost less than the stretch it
///   replaces), a query whose [`cost_lower_bound`] is not below it is
///   refused without a steering call, and so is one whose nilpotent step
///   costs at least [`STEP_COST_FACTOR`] × `below`;
/// * the nilpotent step (the refinement's starting chain) is walked by the
///   certificate ([`check_motion`]'s walk) first, and refused when a
///   sample within [`GUESS_BLOCKED_BEFORE`] of its duration from the start
///   fails: the refinement keeps the start fixed and moves the chain the
///   less the nearer to it, so a chain blocked early rarely ends clear,
///   while a failed refinement costs many times the walk.
///
/// Measured on the shortcut queries of the dock and clutter trailer
/// problems (`crates/scenarios/RESULTS.md`, "Trailer planner, third
/// shift"): of the 1,192 whose step was blocked before 30 % of its
/// duration, 44 (4 %) ended certified and cheaper than their stretch, and
/// their refinements took 32 s of the 38 s spent refining blocked steps
/// (a half instead of a quarter lost too many shortcuts on the parking
/// families). A
/// refusal depends on the query alone (no clock, no count): the same query gets
/// the same answer on any machine.
pub(crate) fn quick_steer_screened(
    world: &World,
    rig: &Rig,
    margin: f64,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Deadline,
    below: Option<f64>,
) -> Option<Vec<Motion>> {
    screened(
        world,
        rig,
        margin,
        a,
        b,
        deadline,
        Some(below.unwrap_or(f64::INFINITY)),
    )
}

/// The quick steering; with `screen` (the cost to beat, `+∞` for none),
/// screened as [`quick_steer_screened`] says.
fn screened(
    world: &World,
    rig: &Rig,
    margin: f64,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Deadline,
    screen: Option<f64>,
) -> Option<Vec<Motion>> {
    if let Some(m) = rig.steering.laumond() {
        return laumond_steer(world, rig, margin, m, a, b, deadline);
    }
    if screen.is_some_and(|c| cost_lower_bound(rig, a, b) >= c) {
        return None;
    }
    let robot = &rig.robot;
    let st = hitch_planner::step::nilpotent_step(
        robot,
        a,
        b,
        hitch_trailer::coords::Coords::Privileged,
        1.0,
    )
    .ok()?;
    let pieces = st.piece.split(3).ok()?;
    if let Some(c) = screen {
        if st.cost >= STEP_COST_FACTOR * c {
            return None;
        }
        let guess: Vec<Motion> = pieces.iter().map(|x| Motion::Steered(*x)).collect();
        if first_block(world, rig, *a, &guess, margin).is_some_and(|f| f < GUESS_BLOCKED_BEFORE) {
            return None;
        }
    }
    let ro = hitch_planner::exact::RefineOptions {
        deadline,
        ..Default::default()
    };
    let r = hitch_planner::exact::refine_with(robot, *a, *b, &pieces, &ro).ok()?;
    if !hitch_planner::plan::reached(r.error) {
        return None;
    }
    let m: Vec<Motion> = r.pieces.iter().map(|x| Motion::Steered(*x)).collect();
    check_motion(world, rig, *a, &m, margin)?;
    Some(m)
}

/// With [`Steering::Sr`], exact steering `a → b` ([`hitch_planner::plan()`],
/// [`Method::Exact`], joint limit `φ_max`, seed 0), certified by
/// [`check_motion`]; `deadline` (the planner's time limit) is the
/// steering's `PlanOptions::deadline`.
pub(crate) fn exact_steer(
    world: &World,
    rig: &Rig,
    margin: f64,
    a: &TrailerPose,
    b: &TrailerPose,
    deadline: Deadline,
) -> Option<Vec<Motion>> {
    if let Some(m) = rig.steering.laumond() {
        return laumond_steer(world, rig, margin, m, a, b, deadline);
    }
    let o = PlanOptions {
        method: Method::Exact,
        phi_max: Some(rig.phi_max),
        deadline,
        ..PlanOptions::default()
    };
    let p = hitch_planner::plan(&rig.robot, a, b, &o).ok()?;
    let m: Vec<Motion> = p.pieces.iter().map(|x| Motion::Steered(*x)).collect();
    check_motion(world, rig, *a, &m, margin)?;
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hitch_trailer::TrailerRobot;
    use hitch_world::Footprint;

    fn rig(l_r: f64, steering: Steering) -> Rig {
        let fp = Footprint::Disk { radius: 0.3 };
        Rig {
            robot: TrailerRobot::new(l_r, 2.0).unwrap(),
            body: fp,
            trailer: fp,
            // Wide: the piecewise loops swing the joint (a tighter limit
            // makes laumond_motions refuse the query, as it should).
            phi_max: 3.1,
            steering,
        }
    }

    #[test]
    fn names_round_trip() {
        for s in Steering::ALL {
            assert_eq!(Steering::from_name(s.name()), Some(*s));
        }
        assert_eq!(Steering::from_name("exact"), None);
        assert_eq!(Steering::default(), Steering::Sr);
    }

    /// Both Laumond methods, as motions (the sinusoids through the hold and
    /// its correcting rounds), end within 1e-9 of the goal on an
    /// independent re-simulation of the motions.
    #[test]
    fn laumond_motions_reach_the_goal() {
        for (l_r, s) in [
            (0.0, Steering::Piecewise),
            (0.0, Steering::Sinusoidal),
            (1.0, Steering::Piecewise),
        ] {
            let r = rig(l_r, s);
            let a = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
            let b = if l_r > 0.0 {
                TrailerPose::new(0.1, 0.05, 0.05, 0.1)
            } else {
                TrailerPose::new(0.3, 0.1, 0.1, -0.1)
            };
            let m = laumond_motions(&r, s.laumond().unwrap(), &a, &b, Deadline::none())
                .unwrap_or_else(|| panic!("{s:?} l_r = {l_r}"));
            assert!(m.iter().all(|x| matches!(x, Motion::Constant { .. })));
            let end = simulate(&r, a, &m).unwrap().end();
            assert!(end.error_to(&b) <= 1e-9, "{s:?}: {}", end.error_to(&b));
        }
    }
}
