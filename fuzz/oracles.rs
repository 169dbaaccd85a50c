//! The oracles of the fuzz targets, shared by the cargo-fuzz targets
//! (`fuzz/fuzz_targets/*.rs`, nightly) and the stable replay of the
//! committed corpus (`tests/fuzz_corpus.rs`). Each takes raw bytes and
//! panics on a finding: a panic of the library, a NaN out of finite
//! in-domain input, or a failed cheap check of the result.

use std::path::Path;

use hitch::car::{Pose, dubins, reeds_shepp};
use hitch::trailer::{ControlFn, TrailerPose, TrailerRobot};

/// The CLI's number and tuple parsers (the binary's `src/cli/common.rs`,
/// included by the caller).
pub struct CliParsers {
    /// `parse_number`.
    pub number: fn(&str) -> anyhow::Result<f64>,
    /// `parse_tuple::<3>`.
    pub tuple3: fn(&str) -> anyhow::Result<[f64; 3]>,
    /// `parse_tuple::<4>`.
    pub tuple4: fn(&str) -> anyhow::Result<[f64; 4]>,
}

/// Raw `f64`s from the bytes (little-endian, 8 bytes each; short input is
/// zero-padded), `n` of them.
fn floats<const N: usize>(data: &[u8]) -> [f64; N] {
    let mut out = [0.0; N];
    for (i, o) in out.iter_mut().enumerate() {
        let mut b = [0u8; 8];
        for (j, x) in b.iter_mut().enumerate() {
            *x = data.get(8 * i + j).copied().unwrap_or(0);
        }
        *o = f64::from_le_bytes(b);
    }
    out
}

/// Unit values in `[0, 1]` from the bytes (two bytes each), `n` of them.
fn units<const N: usize>(data: &[u8]) -> [f64; N] {
    let mut out = [0.0; N];
    for (i, o) in out.iter_mut().enumerate() {
        let lo = data.get(2 * i).copied().unwrap_or(0);
        let hi = data.get(2 * i + 1).copied().unwrap_or(0);
        *o = f64::from(u16::from_le_bytes([lo, hi])) / f64::from(u16::MAX);
    }
    out
}

/// `u ∈ [0, 1]` to `[lo, hi]`, logarithmically (both > 0).
fn log_between(u: f64, lo: f64, hi: f64) -> f64 {
    (lo.ln() + u * (hi.ln() - lo.ln())).exp()
}

/// `hitch_world::Scenario::from_toml`: never panics (errors are fine). Map
/// paths resolve against a folder that does not exist.
pub fn scenario(data: &[u8], _: &CliParsers) {
    if let Ok(text) = std::str::from_utf8(data) {
        // A map file named by the scenario could be a device; only paths
        // relative to the (missing) base are read.
        if text.contains("/dev") || text.contains("/proc") {
            return;
        }
        let _ =
            hitch::world::Scenario::from_toml(text, Path::new("/nonexistent-hitch-fuzz"), "fuzz");
    }
}

/// `hitch_world::bitmap::Pgm::decode` (PGM and PNG): never panics (errors
/// are fine).
pub fn map(data: &[u8], _: &CliParsers) {
    let _ = hitch::world::bitmap::Pgm::decode(data, "fuzz.pgm");
}

/// The CLI's number, pose and angle parsing: never panics, and every number
/// it accepts is finite.
pub fn cli_numbers(data: &[u8], p: &CliParsers) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(v) = (p.number)(text) {
        assert!(v.is_finite(), "{text:?} -> {v}");
    }
    if let Ok(v) = (p.tuple3)(text) {
        assert!(v.iter().all(|x| x.is_finite()), "{text:?} -> {v:?}");
    }
    if let Ok(v) = (p.tuple4)(text) {
        assert!(v.iter().all(|x| x.is_finite()), "{text:?} -> {v:?}");
    }
}

/// hitch-elliptic: any input, no panic; inside the domain (`m ∈ [0, 1]`,
/// `|u| ≤ 2⁴⁷ K`) finite values with `|sn|, |cn| ≤ 1` and
/// `sn² + cn² = 1`; beyond it NaN.
pub fn elliptic(data: &[u8], _: &CliParsers) {
    let [m_raw, u] = floats::<2>(data);
    let _ = hitch::elliptic::jacobi_sn_cn_dn(u, m_raw);
    let _ = hitch::elliptic::ellip_k(m_raw);
    let _ = hitch::elliptic::ellip_f(u, m_raw);
    if !u.is_finite() {
        return;
    }
    let [m] = units::<1>(data.get(16..).unwrap_or(&[]));
    let p = hitch::elliptic::Parameter::from_m(m).expect("m in [0, 1]");
    let (s, c, d) = p.sn_cn_dn(u);
    if u.abs() <= hitch::elliptic::ARGUMENT_MAX_K * p.complete_k() {
        assert!(
            s.is_finite() && c.is_finite() && d.is_finite(),
            "m = {m}, u = {u}"
        );
        assert!(
            s.abs() <= 1.0 && c.abs() <= 1.0 && d.abs() <= 1.0,
            "m = {m}, u = {u}"
        );
        assert!((s * s + c * c - 1.0).abs() < 1e-14, "m = {m}, u = {u}");
    } else {
        assert!(s.is_nan() && c.is_nan() && d.is_nan(), "m = {m}, u = {u}");
    }
}

/// hitch-car: any finite input, no panic; in the CLI's domain (|x|, |y| ≤
/// 1e3, R ∈ [1e-3, 1e3], offset 0 or ≥ 1e-6 R) Dubins and Reeds–Shepp
/// paths exist, have a finite length and end on the goal.
pub fn car(data: &[u8], _: &CliParsers) {
    let raw = floats::<7>(data);
    let (a, b) = (
        Pose::new(raw[0], raw[1], raw[2]),
        Pose::new(raw[3], raw[4], raw[5]),
    );
    let _ = dubins::shortest(a, b, raw[6]);
    let _ = reeds_shepp::shortest(a, b, raw[6]);
    let _ = dubins::shortest_to_point(a, raw[3], raw[4], raw[6]);
    let u = units::<7>(data.get(56..).unwrap_or(&[]));
    let r = log_between(u[6], 1e-3, 1e3);
    let at = |i: usize| 2e3 * (u[i] - 0.5);
    let (s, g) = (
        Pose::new(at(0), at(1), 20.0 * (u[2] - 0.5)),
        Pose::new(at(3), at(4), 20.0 * (u[5] - 0.5)),
    );
    let d = (g.x - s.x).hypot(g.y - s.y);
    if d > 0.0 && d < 1e-6 * r {
        return;
    }
    for p in [
        dubins::shortest(s, g, r).expect("dubins in the domain"),
        reeds_shepp::shortest(s, g, r).expect("reeds-shepp in the domain"),
    ] {
        let l = p.length();
        assert!(
            l.is_finite() && l >= d * (1.0 - 1e-12),
            "{s} -> {g}, R = {r}: {l}"
        );
        let e = p.end_pose();
        assert!(
            e.distance(g) <= 1e-8 * (r + l),
            "{s} -> {g}, R = {r}: ends at {e}"
        );
        assert!(
            e.heading_distance(g) <= 1e-8 * (1.0 + l / r),
            "{s} -> {g}, R = {r}: ends at {e}"
        );
    }
}

/// hitch-engel: any finite target, no panic; a target of homogeneous size in
/// [1e-3, 1e3] gives a finite length at least its distance in the plane.
pub fn engel(data: &[u8], _: &CliParsers) {
    let raw = floats::<4>(data);
    if raw.iter().all(|x| x.is_finite()) {
        let _ = hitch::engel::solve(raw);
    }
    let u = units::<5>(data.get(32..).unwrap_or(&[]));
    let size = log_between(u[4], 1e-3, 1e3);
    let t = [
        size * (2.0 * u[0] - 1.0),
        size * (2.0 * u[1] - 1.0),
        size * size * (2.0 * u[2] - 1.0),
        size * size * size * (2.0 * u[3] - 1.0),
    ];
    if let Ok(g) = hitch::engel::solve(t) {
        let l = g.length();
        assert!(l.is_finite(), "{t:?}: length {l}");
        assert!(l >= t[0].hypot(t[1]) * (1.0 - 1e-9), "{t:?}: {l}");
    }
}

/// hitch-se2: any finite input, no panic; in the CLI's domain an answer
/// ends on its goal.
pub fn se2(data: &[u8], _: &CliParsers) {
    let raw = floats::<4>(data);
    if raw.iter().all(|x| x.is_finite()) {
        let _ = hitch::se2::se2::solve(hitch::se2::Pose::new(raw[0], raw[1], raw[2]), raw[3]);
    }
    let u = units::<4>(data.get(32..).unwrap_or(&[]));
    let goal = hitch::se2::Pose::new(20.0 * (u[0] - 0.5), 20.0 * (u[1] - 0.5), 8.0 * (u[2] - 0.5));
    let alpha = log_between(u[3], 0.1, 10.0);
    if let Ok(sol) = hitch::se2::se2::solve(goal, alpha) {
        let best = sol.best();
        let e = best.end();
        assert!(best.length().is_finite(), "{goal:?}, alpha {alpha}");
        assert!(
            e.distance(goal) <= 1e-6 * (1.0 + goal.x.hypot(goal.y))
                && e.heading_distance(goal) <= 1e-6,
            "{goal:?}, alpha {alpha}: ends at {e:?}"
        );
    }
}

/// hitch-trailer simulate: a robot in the CLI's domain under smooth
/// controls: a finite trajectory whose end the reverse controls bring back
/// to the start's `x, y, θ`.
pub fn trailer(data: &[u8], _: &CliParsers) {
    let u = units::<7>(data);
    let lr = 3.0 * u[0];
    let lt = 0.1 + 3.0 * u[1];
    let r = TrailerRobot::new(lr, lt).expect("lengths in the domain");
    let (a, b, c) = (4.0 * (u[2] - 0.5), 4.0 * (u[3] - 0.5), 4.0 * (u[4] - 0.5));
    let t1 = 0.1 + 4.0 * u[5];
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, 2.0 * (u[6] - 0.5));
    let law = ControlFn::new(0.0, t1, move |t: f64| (a + b * t.cos(), c * t.sin())).expect("a law");
    let Ok(traj) = r.simulate(q0, &law) else {
        // A singular frame (l_t + l_r cos φ = 0) may be reached: an error.
        return;
    };
    let end = traj.end();
    assert!(end.to_vector().iter().all(|x| x.is_finite()), "{end:?}");
    let back = ControlFn::new(0.0, t1, move |t: f64| {
        let s = t1 - t;
        (-(a + b * s.cos()), -(c * s.sin()))
    })
    .expect("a law");
    if let Ok(tb) = r.simulate(end, &back) {
        // x, y, θ do not depend on φ: the reversed controls bring them back
        // (φ is unstable backwards, its error grows like e^{|u₁| t / l_t}).
        let back_end = tb.end();
        let e = (back_end.x - q0.x)
            .abs()
            .max((back_end.y - q0.y).abs())
            .max((back_end.theta - q0.theta).abs());
        assert!(
            e < 1e-6 * (1.0 + t1 * (a.abs() + b.abs() + c.abs())),
            "back to {:?}: {e}",
            tb.end()
        );
    }
}

/// hitch-planner parking (the nilpotent step, bounded work): queries in
/// the CLI's domain never panic, and a plan's reported error is finite and
/// what its controls achieve.
pub fn parking(data: &[u8], _: &CliParsers) {
    use hitch::planner::{Method, PlanOptions, plan};
    let u = units::<8>(data);
    let (lr, lt) = (2.0 * u[0], 0.5 + 2.5 * u[1]);
    let Ok(r) = TrailerRobot::new(lr, lt) else {
        return;
    };
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, 1.6 * (u[2] - 0.5));
    let q1 = TrailerPose::new(
        4.0 * (u[3] - 0.5),
        4.0 * (u[4] - 0.5),
        2.0 * (u[5] - 0.5),
        1.6 * (u[6] - 0.5),
    );
    let o = PlanOptions {
        method: if u[7] < 0.5 {
            Method::Nilpotent
        } else {
            Method::Improved
        },
        ..PlanOptions::default()
    };
    if let Ok(p) = plan(&r, &q0, &q1, &o) {
        assert!(p.error.is_finite() && p.cost.is_finite(), "{q1:?}: {p:?}");
        if let Ok(t) = p.trajectory() {
            let e = hitch::planner::piece::pose_error(&t.end(), &p.reached);
            assert!(
                e < 1e-6,
                "{q1:?}: reached {:?}, simulated {:?}",
                p.reached,
                t.end()
            );
        }
    }
}
