//! The C ABI answers as hitch-world does, called directly.
#![allow(unsafe_code)]

use std::ffi::{CStr, CString, c_char};

use super::ffi::*;
use hitch_car::{Pose, reeds_shepp};
use hitch_world::check::check_path;
use hitch_world::{Scenario, Vehicle};

fn family_file(family: &str, name: &str) -> String {
    format!(
        "{}/../../scenarios/families/{family}/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// SplitMix64 in [0, 1).
struct Rng(u64);
impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pose(&mut self, b: [f64; 4]) -> Pose {
        Pose::new(
            b[0] + (b[2] - b[0]) * self.unit(),
            b[1] + (b[3] - b[1]) * self.unit(),
            std::f64::consts::TAU * self.unit() - std::f64::consts::PI,
        )
    }
}

fn load(path: &str) -> *mut crate::Problem {
    let c = CString::new(path).unwrap();
    let mut err = [0 as c_char; 256];
    // SAFETY: a NUL-terminated path and a 256-byte buffer.
    let p = unsafe { hitch_ompl_load(c.as_ptr(), err.as_mut_ptr(), err.len()) };
    // SAFETY: the buffer is NUL-terminated by `hitch_ompl_load`.
    let msg = unsafe { CStr::from_ptr(err.as_ptr()) };
    assert!(!p.is_null(), "{path}: {msg:?}");
    p
}

#[test]
fn poses_and_motions_are_judged_as_hitch_world_judges_them() {
    let file = family_file("clutter", "clutter-000-car-clutter.toml");
    let sc = Scenario::from_file(&file).unwrap();
    let Vehicle::Car {
        turning_radius,
        footprint,
    } = sc.vehicle
    else {
        panic!("clutter-000 is a car problem")
    };
    let margin = hitch_motion::Options::default().margin;
    let p = load(&file);
    // SAFETY: `p` is a live handle and the out-arrays hold 3 and 4 doubles.
    let (r, start, bounds) = unsafe {
        let mut s = [0.0; 3];
        let mut b = [0.0; 4];
        assert_eq!(hitch_ompl_start(p, s.as_mut_ptr()), 1);
        assert_eq!(hitch_ompl_bounds(p, b.as_mut_ptr()), 1);
        (hitch_ompl_turning_radius(p), s, b)
    };
    assert_eq!(r.to_bits(), turning_radius.to_bits());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&bounds), bits(&sc.world.bounds()));
    assert_eq!(
        bits(&start),
        bits(&[sc.start.pose.x, sc.start.pose.y, sc.start.pose.theta])
    );

    let mut rng = Rng(3);
    let (mut free, mut hit) = (0, 0);
    for _ in 0..2000 {
        let q = rng.pose(bounds);
        let direct = sc.world.clearance(&footprint, q) >= margin;
        // SAFETY: `p` is a live handle.
        let abi = unsafe { hitch_ompl_pose_valid(p, q.x, q.y, q.theta) };
        assert_eq!(abi, direct as i32, "{q:?}");
        if direct { free += 1 } else { hit += 1 }
    }
    // The seeded poses fall on both sides (the test can fail either way).
    assert!(free > 100 && hit > 100, "{free} free, {hit} colliding");

    let (mut ok, mut bad) = (0, 0);
    for _ in 0..150 {
        // Short motions from valid poses: nearly along the heading, either gear.
        let a = loop {
            let q = rng.pose(bounds);
            if sc.world.clearance(&footprint, q) >= margin {
                break q;
            }
        };
        let d = 8.0 * rng.unit() - 4.0;
        let b = Pose::new(
            a.x + d * a.theta.cos(),
            a.y + d * a.theta.sin(),
            a.theta + 0.6 * rng.unit() - 0.3,
        );
        let rs = reeds_shepp::shortest(a, b, turning_radius).unwrap();
        let direct = check_path(&sc.world, &footprint, &rs, margin).is_some();
        // SAFETY: `p` is a live handle.
        let abi = unsafe { hitch_ompl_motion_valid(p, a.x, a.y, a.theta, b.x, b.y, b.theta) };
        assert_eq!(abi, direct as i32, "{a:?} → {b:?}");
        // The re-check of a one-piece path agrees and measures the piece.
        let w = [a.x, a.y, a.theta, b.x, b.y, b.theta];
        let (mut len, mut cusps) = (-1.0, usize::MAX);
        // SAFETY: 2 waypoints, one write each.
        let whole = unsafe { hitch_ompl_check_path(p, w.as_ptr(), 2, &mut len, &mut cusps) };
        assert_eq!(whole, direct as i32);
        assert!((len - rs.length()).abs() <= 1e-12 * (1.0 + rs.length()));
        assert_eq!(cusps, hitch_motion::car::cusps(&[rs]));
        if direct { ok += 1 } else { bad += 1 }
    }
    assert!(ok > 5 && bad > 5, "{ok} certified, {bad} not");
    // SAFETY: `p` is live and not used again.
    unsafe { hitch_ompl_free(p) };
}

#[test]
fn a_path_leaving_the_bounds_fails_and_bad_input_is_refused() {
    // The goal of a committed problem is valid (the generator keeps 0.05 m).
    let file = family_file("parallel", "parallel-000-car-behind.toml");
    let p = load(&file);
    // SAFETY: `p` is live; goal holds 3 doubles.
    let goal = unsafe {
        let mut g = [0.0; 3];
        assert_eq!(hitch_ompl_goal(p, g.as_mut_ptr()), 1);
        g
    };
    // SAFETY: `p` is live.
    assert_eq!(
        unsafe { hitch_ompl_pose_valid(p, goal[0], goal[1], goal[2]) },
        1
    );
    // A path leaving the bounds is not valid, but measured.
    let w = [goal[0], goal[1], goal[2], goal[0] + 1e3, goal[1], goal[2]];
    let mut len = 0.0;
    // SAFETY: 2 waypoints; `cusps` may be null.
    let r = unsafe { hitch_ompl_check_path(p, w.as_ptr(), 2, &mut len, std::ptr::null_mut()) };
    assert_eq!(r, 0);
    assert!((len - 1e3).abs() < 1e-9, "{len}");
    // hitch's plan through the ABI is the plan of the scenario (same seed,
    // same options: the same path, bit for bit).
    let sc = Scenario::from_file(&file).unwrap();
    let options = hitch_motion::Options {
        seed: 1,
        ..hitch_motion::Options::default()
    };
    let Ok(hitch_motion::Plan::Car(direct)) = hitch_motion::plan(&sc, &options) else {
        panic!("parallel-000 is solved by the default method")
    };
    let name = CString::new(options.method.name()).unwrap();
    let (mut len, mut cusps) = (0.0, usize::MAX);
    // SAFETY: a live handle, a NUL-terminated name, one write each.
    let r = unsafe { hitch_ompl_plan(p, name.as_ptr(), 1, 0.0, &mut len, &mut cusps) };
    assert_eq!(r, 1);
    assert_eq!(
        (len.to_bits(), cusps),
        (direct.length.to_bits(), direct.cusps)
    );
    let bad = CString::new("rrt*").unwrap();
    // SAFETY: as above; unknown and null method names are refused.
    unsafe {
        assert_eq!(
            hitch_ompl_plan(p, bad.as_ptr(), 1, 0.0, &mut len, &mut cusps),
            -1
        );
        assert_eq!(
            hitch_ompl_plan(p, std::ptr::null(), 1, 0.0, &mut len, &mut cusps),
            -1
        );
    }
    // SAFETY: null or short inputs.
    unsafe {
        assert_eq!(
            hitch_ompl_check_path(p, std::ptr::null(), 2, &mut len, std::ptr::null_mut()),
            -1
        );
        let nan = [f64::NAN, 0.0, 0.0];
        assert_eq!(
            hitch_ompl_check_path(p, nan.as_ptr(), 1, &mut len, std::ptr::null_mut()),
            -1
        );
        assert_eq!(
            hitch_ompl_pose_valid(std::ptr::null(), goal[0], goal[1], goal[2]),
            0
        );
        assert_eq!(hitch_ompl_pose_valid(p, f64::NAN, goal[1], goal[2]), 0);
        assert_eq!(
            hitch_ompl_turning_radius(std::ptr::null()).to_bits(),
            (-1.0f64).to_bits()
        );
        hitch_ompl_free(p);
        hitch_ompl_free(std::ptr::null_mut());
    }

    // A trailer scenario and a missing file are refused with a message.
    for (path, want) in [
        (
            family_file("parallel", "parallel-001-trailer-ahead.toml"),
            "vehicle.kind",
        ),
        (family_file("parallel", "no-such-file.toml"), "no-such-file"),
    ] {
        let c = CString::new(path.clone()).unwrap();
        let mut err = [0 as c_char; 200];
        // SAFETY: a NUL-terminated path and a 200-byte buffer.
        let q = unsafe { hitch_ompl_load(c.as_ptr(), err.as_mut_ptr(), err.len()) };
        assert!(q.is_null());
        // SAFETY: NUL-terminated by `hitch_ompl_load`.
        let msg = unsafe { CStr::from_ptr(err.as_ptr()) }.to_string_lossy();
        assert!(msg.contains(want), "{path}: {msg}");
    }
    // A message longer than the buffer is truncated, still NUL-terminated.
    let c = CString::new(family_file("parallel", "no-such-file.toml")).unwrap();
    let mut err = [1 as c_char; 8];
    // SAFETY: an 8-byte buffer.
    let q = unsafe { hitch_ompl_load(c.as_ptr(), err.as_mut_ptr(), err.len()) };
    assert!(q.is_null() && err[7] == 0);
    // SAFETY: a null path is refused.
    assert!(unsafe { hitch_ompl_load(std::ptr::null(), std::ptr::null_mut(), 0) }.is_null());
}
