//! A trajectory mapped by a symmetry is a trajectory of the mapped system,
//! with the mapped cost.

use hitch_trailer::control::{Dilated, weighted_length};
use hitch_trailer::symmetry::{Dilation, PlaneMotion, reduce_query};
use hitch_trailer::{ControlFn, TrailerPose, TrailerRobot};
use proptest::prelude::*;

fn law(a: f64, b: f64, c: f64) -> ControlFn<impl Fn(f64) -> (f64, f64) + Copy> {
    ControlFn::new(0.0, 3.0, move |t: f64| {
        (a + b * (1.7 * t).cos(), c * (0.9 * t).sin() + 0.3 * b)
    })
    .unwrap()
}

// Ranges: l_r ∈ [0, 2], l_t ∈ [0.5, 3], poses |x|,|y| ≤ 3, angles in [−π, π],
// control coefficients in [−1.5, 1.5], motions |ψ| ≤ π, |a|,|b| ≤ 5, μ ∈ [0.2, 5].
proptest! {
    #![proptest_config(crate::fixed(48))]
    #[test]
    fn plane_motions_map_trajectories(lr in 0.0..2.0f64, lt in 0.5..3.0f64, x in -3.0..3.0f64, y in -3.0..3.0f64,
                                      th in -3.1..3.1f64, ph in -1.5..1.5f64, a in -1.5..1.5f64, b in -1.5..1.5f64,
                                      c in -1.5..1.5f64, psi in -3.1..3.1f64, dx in -5.0..5.0f64, dy in -5.0..5.0f64) {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q0 = TrailerPose::new(x, y, th, ph);
        let g = PlaneMotion::new(psi, dx, dy).unwrap();
        let u = law(a, b, c);
        let t1 = r.simulate(q0, &u).unwrap();
        let t2 = r.simulate(g.apply(&q0), &u).unwrap();
        for i in 0..=6 {
            let t = 0.5 * i as f64;
            let d = g.apply(&t1.pose_at(t).unwrap()).distance(&t2.pose_at(t).unwrap());
            prop_assert!(d < 1e-9, "t = {t}: {d}");
        }
        // Round trip and reduction to the origin.
        prop_assert!(g.inverse().apply(&g.apply(&q0)).distance(&q0) < 1e-12);
        prop_assert!(g.compose(&g.inverse()).apply(&q0).distance(&q0) < 1e-12);
        let (h, _) = reduce_query(&q0, &q0);
        let o = h.apply(&q0);
        prop_assert!(o.x.abs() < 1e-12 && o.y.abs() < 1e-12 && o.theta.abs() < 1e-12 && (o.phi - ph).abs() < 1e-15);
    }

    #[test]
    fn dilations_map_trajectories_and_costs(lr in 0.0..2.0f64, lt in 0.5..3.0f64, x in -3.0..3.0f64, y in -3.0..3.0f64,
                                            th in -3.1..3.1f64, ph in -1.5..1.5f64, a in -1.5..1.5f64, b in -1.5..1.5f64,
                                            c in -1.5..1.5f64, mu in 0.2..5.0f64) {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let d = Dilation::new(mu).unwrap();
        let rm = d.apply_robot(&r).unwrap();
        prop_assert!((rm.l_r() - mu * lr).abs() < 1e-15 && (rm.l_t() - mu * lt).abs() < 1e-15);
        let q0 = TrailerPose::new(x, y, th, ph);
        let u = law(a, b, c);
        let um = Dilated { inner: u.clone(), mu };
        let t1 = r.simulate(q0, &u).unwrap();
        let t2 = rm.simulate(d.apply_pose(&q0), &um).unwrap();
        for i in 0..=6 {
            let t = 0.5 * i as f64;
            let e = d.apply_pose(&t1.pose_at(t).unwrap()).distance(&t2.pose_at(t).unwrap());
            prop_assert!(e < 1e-9 * mu.max(1.0), "t = {t}: {e}");
        }
        let l = weighted_length(&u, 1.0).unwrap();
        let lm = weighted_length(&um, d.alpha()).unwrap();
        prop_assert!((lm - mu * l).abs() < 1e-12 * (1.0 + mu * l), "{lm} vs {}", mu * l);
    }
}

/// The Engel charts are invariant under plane motions of the query, so
/// reducing a query to a start at the origin does not change q̃₁. The
/// second-kind chart is defined on a domain about q₁ (the inverse of its
/// map Ψ continued from q₁ along the segment to q₀); outside it answers
/// `OutsideChart`. The domain is invariant too: for the original, the
/// moved and the reduced query the chart either agrees or is outside for
/// all three. `near` (the start within 0.1 of the goal in every
/// coordinate) requires it to be defined.
#[allow(clippy::too_many_arguments)]
fn check_plane_motion_invariance(
    lr: f64,
    lt: f64,
    q0: TrailerPose,
    q1: TrailerPose,
    psi: f64,
    dx: f64,
    dy: f64,
    near: bool,
) -> Result<(), String> {
    use hitch_trailer::TrailerError;
    use hitch_trailer::coords::{Coords, engel_end_point};
    let r = TrailerRobot::new(lr, lt).unwrap();
    let g = PlaneMotion::new(psi, dx, dy).unwrap();
    let outside = |e: &TrailerError| matches!(e, TrailerError::OutsideChart { .. }) && !near;
    for coords in [Coords::Paper, Coords::Privileged, Coords::SecondKind] {
        let a = engel_end_point(&r, &q0, &q1, coords);
        if let Err(e) = &a
            && !(coords == Coords::SecondKind && outside(e))
        {
            return Err(format!("{coords:?}: {e}"));
        }
        let (h, q1r) = reduce_query(&q0, &q1);
        for (what, p0, p1) in [
            ("moved", g.apply(&q0), g.apply(&q1)),
            ("reduced", h.apply(&q0), q1r),
        ] {
            match (&a, engel_end_point(&r, &p0, &p1, coords)) {
                (Ok(a), Ok(b)) if (a - b).amax() < 1e-11 * (1.0 + a.amax()) => {}
                (Err(_), Err(e)) if outside(&e) => {}
                (a, b) => return Err(format!("{coords:?}, {what} query: {a:?} vs {b:?}")),
            }
        }
    }
    Ok(())
}

// Ranges: l_r ∈ [0, 2], l_t ∈ [0.5, 3], |x|, |y|, |θ|, |φ₀|, |φ₁| ≤ 1,
// motions |ψ| ≤ 3.1, |a|, |b| ≤ 5.
proptest! {
    #![proptest_config(crate::fixed(64))]
    #[test]
    fn engel_end_point_is_plane_motion_invariant(lr in 0.0..2.0f64, lt in 0.5..3.0f64, x in -1.0..1.0f64, y in -1.0..1.0f64,
                                                 th in -1.0..1.0f64, ph0 in -1.0..1.0f64, ph1 in -1.0..1.0f64,
                                                 psi in -3.1..3.1f64, dx in -5.0..5.0f64, dy in -5.0..5.0f64) {
        let q1 = TrailerPose::new(0.2, -0.3, 0.1, ph1);
        let r = check_plane_motion_invariance(lr, lt, TrailerPose::new(x, y, th, ph0), q1, psi, dx, dy, false);
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }

    #[test]
    fn engel_end_point_near_the_goal_is_plane_motion_invariant(lr in 0.0..2.0f64, lt in 0.5..3.0f64, ex in -0.1..0.1f64, ey in -0.1..0.1f64,
                                                               eth in -0.1..0.1f64, eph in -0.1..0.1f64, ph1 in -1.0..1.0f64,
                                                               psi in -3.1..3.1f64, dx in -5.0..5.0f64, dy in -5.0..5.0f64) {
        let q1 = TrailerPose::new(0.2, -0.3, 0.1, ph1);
        let q0 = TrailerPose::new(0.2 + ex, -0.3 + ey, 0.1 + eth, ph1 + eph);
        let r = check_plane_motion_invariance(lr, lt, q0, q1, psi, dx, dy, true);
        prop_assert!(r.is_ok(), "{}", r.unwrap_err());
    }
}

/// Cases found by wider searches: the two shrunk cases proptest once
/// stored (the second-kind chart undefined at the original query); the
/// moved query on which the former Newton solve failed in world
/// coordinates while the original solved (`hitch-probe planner
/// second-kind-sweep 10000 4`, query 5928); and the two queries of the
/// sweeps over 20 000 queries (seeds 4 and 5, queries 6645 and 13203) on
/// which the first continuation's certificate (`Ψ(a)` within 1e-10 of the
/// pose) rejected the moved or reduced copy: there `DΨ` is large
/// (`det DΨ` 1e4 times its value at the centre) and the rounding of `a`
/// moves `Ψ(a)` by 1e-10; and query 10325 of the sweep of seed 4 (20 000
/// queries) where the final certificate still rejected the original but
/// not its copies (`DΨ` of order 1e7).
#[test]
fn plane_motion_invariance_regressions() {
    /// `(l_r, l_t, q₀, φ₁, ψ, a, b)`.
    type Case = (f64, f64, [f64; 4], f64, f64, f64, f64);
    let cases: &[Case] = &[
        (1.920183212615951, 0.5, [0.0; 4], 0.0, 0.0, 0.0, 0.0),
        (
            1.414325977089714,
            0.5,
            [0.0, 0.0, -0.7869297190610781, 0.0],
            0.0,
            0.0,
            0.0,
            0.0,
        ),
        (
            1.8660868411265665,
            2.7987386330994344,
            [
                0.5950743588250176,
                0.5038333849035366,
                -0.9760726282802814,
                -0.16024498484836447,
            ],
            0.6872766781238706,
            -0.8187312707653378,
            -4.986375904064804,
            2.9825122670823623,
        ),
        (
            1.5413951405202155,
            0.5394769488680189,
            [
                -0.9770578032998116,
                -0.22453331385738884,
                -0.5350072146265401,
                -0.44285025467271644,
            ],
            0.19449373916753498,
            -2.4594925577471214,
            -2.0362315781303666,
            2.6532238392967944,
        ),
        (
            0.9003584454506268,
            0.5140149214236196,
            [
                -0.24333291477619756,
                0.042124135907563476,
                -0.49096912406362314,
                0.6289820690945691,
            ],
            0.25375584919415983,
            -1.1851706866895693,
            -1.845483201448558,
            4.2762856287713475,
        ),
        (
            1.7492791040448514,
            0.7989408553222093,
            [
                -0.5785637629075695,
                0.7159381588739544,
                0.836793241631884,
                0.5083518107314253,
            ],
            -0.06603045688998921,
            -1.7578748430857634,
            -0.920413699669349,
            -1.1492118658749098,
        ),
    ];
    for &(lr, lt, q0, ph1, psi, dx, dy) in cases {
        let q0 = TrailerPose::new(q0[0], q0[1], q0[2], q0[3]);
        let q1 = TrailerPose::new(0.2, -0.3, 0.1, ph1);
        check_plane_motion_invariance(lr, lt, q0, q1, psi, dx, dy, false).unwrap();
    }
}
