//! The sampled plan (the JSON contract of `hitch park`) and bad input.

use hitch_planner::{Method, PlanOptions, PlannerError, plan, repark_plan};
use hitch_trailer::{ControlLaw, TrailerPose, TrailerRobot};

/// Cubic (4-point Lagrange) interpolation of sampled controls, smooth
/// between repeated times (the switching times).
struct Cubic {
    t: Vec<f64>,
    u: Vec<(f64, f64)>,
    /// Segment k covers samples seg[k].0 ..= seg[k].1.
    seg: Vec<(usize, usize)>,
}

impl Cubic {
    fn new(t: &[f64], u1: &[f64], u2: &[f64]) -> Self {
        let mut seg = vec![];
        let mut a = 0;
        for i in 1..t.len() {
            #[allow(clippy::float_cmp)] // a switching time appears twice, bit for bit
            if t[i] == t[i - 1] {
                seg.push((a, i - 1));
                a = i;
            }
        }
        seg.push((a, t.len() - 1));
        Self {
            t: t.to_vec(),
            u: u1.iter().copied().zip(u2.iter().copied()).collect(),
            seg,
        }
    }
}

impl ControlLaw for Cubic {
    fn segments(&self) -> usize {
        self.seg.len()
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        (self.t[self.seg[k].0], self.t[self.seg[k].1])
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        let (a, b) = self.seg[k];
        let mut i = a + self.t[a..=b].partition_point(|&s| s <= t).saturating_sub(1);
        i = i.saturating_sub(1).clamp(a, b.saturating_sub(3).max(a));
        let idx: Vec<usize> = (i..(i + 4).min(b + 1)).collect();
        let (mut s1, mut s2) = (0.0, 0.0);
        for &j in &idx {
            let mut w = 1.0;
            for &m in &idx {
                if m != j {
                    w *= (t - self.t[m]) / (self.t[j] - self.t[m]);
                }
            }
            s1 += w * self.u[j].0;
            s2 += w * self.u[j].1;
        }
        (s1, s2)
    }
}

#[test]
fn sampled_controls_reintegrate_to_the_reached_pose() {
    let r = TrailerRobot::new(1.0, 4.0).unwrap();
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_3);
    let q1 = TrailerPose::new(-1.0, 1.0, std::f64::consts::FRAC_PI_2, 0.0);
    let o = PlanOptions {
        method: Method::Improved,
        ..PlanOptions::default()
    };
    let p = plan(&r, &q0, &q1, &o).unwrap();
    assert!(
        p.pieces.len() >= 2,
        "a multi-piece plan has switching times"
    );
    let s = p.sample(1e-3).unwrap();
    assert_eq!(s.t.len(), s.u1.len());
    assert_eq!(s.t.len(), s.u2.len());
    assert_eq!(s.t.len(), s.path.len());
    let mut repeats = 0;
    for w in s.t.windows(2) {
        assert!(w[1] - w[0] <= 1e-3 + 1e-15 && w[1] >= w[0]);
        #[allow(clippy::float_cmp)] // a switching time appears twice, bit for bit
        if w[1] == w[0] {
            repeats += 1;
        }
    }
    assert_eq!(
        repeats,
        p.pieces.len() - 1,
        "each switching time appears twice"
    );
    let last = s.path[s.path.len() - 1];
    let end = TrailerPose::new(last[1], last[2], last[3], last[4]);
    assert!(end.distance(&p.reached) < 1e-9);
    let law = Cubic::new(&s.t, &s.u1, &s.u2);
    let again = r.simulate(q0, &law).unwrap().end();
    let d = again.difference(&p.reached).amax();
    eprintln!("re-integrated sampled controls: |q − reached| = {d:.1e}");
    assert!(d < 1e-6, "{d}");
}

#[test]
fn bad_input_is_an_error() {
    // l_t + l_r cos φ = 0 at φ = 2π/3 for (l_r, l_t) = (2, 1).
    let r = TrailerRobot::new(2.0, 1.0).unwrap();
    let q0 = TrailerPose::new(0.0, 0.0, 0.0, 0.0);
    let q1 = TrailerPose::new(1.0, 0.0, 0.0, 2.0 * std::f64::consts::PI / 3.0);
    let e = plan(&r, &q0, &q1, &PlanOptions::default()).unwrap_err();
    assert!(matches!(e, PlannerError::Singular { .. }), "{e}");
    // Non-finite input.
    let nan = TrailerPose::new(f64::NAN, 0.0, 0.0, 0.0);
    assert!(plan(&r, &q0, &nan, &PlanOptions::default()).is_err());
    let o = PlanOptions {
        alpha: f64::INFINITY,
        ..PlanOptions::default()
    };
    assert!(plan(&r, &q0, &TrailerPose::new(1.0, 0.0, 0.0, 0.0), &o).is_err());
    // A joint limit that every solution violates (the start is outside it).
    let r = TrailerRobot::new(1.0, 4.0).unwrap();
    let o = PlanOptions {
        phi_max: Some(0.01),
        ..PlanOptions::default()
    };
    let e = plan(
        &r,
        &TrailerPose::new(0.0, 0.0, 0.0, 0.5),
        &TrailerPose::new(1.0, 1.0, 0.3, 0.0),
        &o,
    )
    .unwrap_err();
    assert!(matches!(e, PlannerError::Unreached { .. }), "{e}");
    // φ₀ = φ₁ is not a reparking query.
    assert!(repark_plan(&r, 0.3, 0.3, &PlanOptions::default()).is_err());
}

/// An exact plan records the stage of the search that produced it, and its
/// candidate index lies within that stage's starts.
#[test]
fn exact_plans_record_their_stage() {
    use hitch_planner::plan::EXACT_STAGES;
    use hitch_planner::{PlanOptions, Query};
    use hitch_trailer::{TrailerPose, TrailerRobot};
    let q = Query::new(
        TrailerRobot::new(1.0, 4.0).unwrap(),
        TrailerPose::new(0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_3),
        TrailerPose::new(-1.0, 1.0, std::f64::consts::FRAC_PI_2, 0.0),
    );
    let p = q.plan(&PlanOptions::default()).unwrap();
    let s = p.stage.expect("exact plans record their stage");
    let first: usize = EXACT_STAGES[..s].iter().map(|st| st.starts.len()).sum();
    assert!((first..first + EXACT_STAGES[s].starts.len()).contains(&p.candidate));
}
