//! The C ABI over [`Problem`] (declared in `include/hitch_ompl.h`).
//!
//! A problem is an opaque handle from [`hitch_ompl_load`], released by
//! [`hitch_ompl_free`]. Every function accepts a null handle and answers
//! it as "invalid" (`0`, or `-1` where a count or length is returned);
//! none panics across the boundary (no code path here can panic: the
//! answers are the safe [`Problem`] methods). Booleans are `int` `1`/`0`.
//! Poses are three doubles `x, y, θ`.
//!
//! This is the crate's only module with `unsafe` code: exported symbols
//! (`#[unsafe(no_mangle)]`) and the dereference of the caller's pointers,
//! each under the contract stated in its `# Safety` section.
#![allow(unsafe_code)]

use std::ffi::{CStr, c_char, c_int};

use super::Problem;
use hitch_car::Pose;
use hitch_motion::CarMethod;

/// Writes `msg` NUL-terminated into `buf` (truncated to `len − 1` bytes).
///
/// # Safety
/// `buf` is null or valid for writes of `len` bytes.
unsafe fn write_message(buf: *mut c_char, len: usize, msg: &str) {
    if buf.is_null() || len == 0 {
        return;
    }
    let n = msg.len().min(len - 1);
    // SAFETY: the caller gives `len ≥ n + 1` writable bytes at `buf`; the
    // source is a distinct Rust string.
    unsafe {
        std::ptr::copy_nonoverlapping(msg.as_ptr().cast::<c_char>(), buf, n);
        *buf.add(n) = 0;
    }
}

/// The problem behind a handle (`None` for null).
///
/// # Safety
/// `p` is null or a live handle from [`hitch_ompl_load`].
unsafe fn get<'a>(p: *const Problem) -> Option<&'a Problem> {
    // SAFETY: by the contract, a non-null `p` points to a live `Problem`.
    unsafe { p.as_ref() }
}

/// Loads the car problem of the scenario file `path` (UTF-8, NUL-terminated;
/// a map is resolved relative to the file). Returns a handle, or null with
/// a NUL-terminated message (the field, the value and the reason) written
/// to `err` (`err_len` bytes; `err` may be null).
///
/// # Safety
/// `path` is null or a NUL-terminated string; `err` is null or valid for
/// writes of `err_len` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_load(
    path: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> *mut Problem {
    let fail = |msg: &str| {
        // SAFETY: `err`/`err_len` as the caller promised.
        unsafe { write_message(err, err_len, msg) };
        std::ptr::null_mut()
    };
    if path.is_null() {
        return fail("path: null is not a file name");
    }
    // SAFETY: a non-null `path` is NUL-terminated by the contract.
    let bytes = unsafe { CStr::from_ptr(path) };
    let Ok(name) = bytes.to_str() else {
        return fail("path: not UTF-8");
    };
    match Problem::from_file(name) {
        Ok(p) => Box::into_raw(Box::new(p)),
        Err(e) => fail(&e.to_string()),
    }
}

/// Releases a handle (null is ignored).
///
/// # Safety
/// `p` is null or a live handle from [`hitch_ompl_load`], not used again.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_free(p: *mut Problem) {
    if !p.is_null() {
        // SAFETY: `p` came from `Box::into_raw` in `hitch_ompl_load` and is
        // released once.
        drop(unsafe { Box::from_raw(p) });
    }
}

/// Minimal turning radius `R` (metres); `-1` for a null handle.
///
/// # Safety
/// `p` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_turning_radius(p: *const Problem) -> f64 {
    // SAFETY: as promised by the caller.
    unsafe { get(p) }.map_or(-1.0, Problem::turning_radius)
}

/// Clearance margin `m` (metres); `-1` for a null handle.
///
/// # Safety
/// `p` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_margin(p: *const Problem) -> f64 {
    // SAFETY: as promised by the caller.
    unsafe { get(p) }.map_or(-1.0, Problem::margin)
}

/// Writes `values` to `out`; `0` if either is absent.
///
/// # Safety
/// `out` is null or valid for writes of `values.len()` doubles.
unsafe fn write_values(out: *mut f64, values: Option<&[f64]>) -> c_int {
    match values {
        Some(v) if !out.is_null() => {
            // SAFETY: `out` holds `v.len()` doubles by the contract.
            unsafe { std::ptr::copy_nonoverlapping(v.as_ptr(), out, v.len()) };
            1
        }
        _ => 0,
    }
}

/// Writes the start pose `x, y, θ` to `out`; `1`, or `0` (nothing written)
/// for a null handle or `out`.
///
/// # Safety
/// `p` is null or a live handle; `out` is null or holds 3 doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_start(p: *const Problem, out: *mut f64) -> c_int {
    // SAFETY: as promised by the caller.
    let q = unsafe { get(p) }.map(|p| {
        let q = p.start();
        [q.x, q.y, q.theta]
    });
    // SAFETY: as promised by the caller.
    unsafe { write_values(out, q.as_ref().map(|v| v.as_slice())) }
}

/// Writes the goal pose `x, y, θ` to `out`; as [`hitch_ompl_start`].
///
/// # Safety
/// `p` is null or a live handle; `out` is null or holds 3 doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_goal(p: *const Problem, out: *mut f64) -> c_int {
    // SAFETY: as promised by the caller.
    let q = unsafe { get(p) }.map(|p| {
        let q = p.goal();
        [q.x, q.y, q.theta]
    });
    // SAFETY: as promised by the caller.
    unsafe { write_values(out, q.as_ref().map(|v| v.as_slice())) }
}

/// Writes the bounds `x_min, y_min, x_max, y_max` to `out`; as
/// [`hitch_ompl_start`].
///
/// # Safety
/// `p` is null or a live handle; `out` is null or holds 4 doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_bounds(p: *const Problem, out: *mut f64) -> c_int {
    // SAFETY: as promised by the caller.
    let b = unsafe { get(p) }.map(Problem::bounds);
    // SAFETY: as promised by the caller.
    unsafe { write_values(out, b.as_ref().map(|v| v.as_slice())) }
}

/// `1` if the pose is valid ([`Problem::pose_valid`]), else `0`.
///
/// # Safety
/// `p` is null or a live handle.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_pose_valid(
    p: *const Problem,
    x: f64,
    y: f64,
    theta: f64,
) -> c_int {
    // SAFETY: as promised by the caller.
    unsafe { get(p) }.is_some_and(|p| p.pose_valid(Pose::new(x, y, theta))) as c_int
}

/// `1` if the Reeds–Shepp shortest path between the poses is certified
/// ([`Problem::motion_valid`]), else `0`.
///
/// # Safety
/// `p` is null or a live handle.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn hitch_ompl_motion_valid(
    p: *const Problem,
    x0: f64,
    y0: f64,
    theta0: f64,
    x1: f64,
    y1: f64,
    theta1: f64,
) -> c_int {
    // SAFETY: as promised by the caller.
    unsafe { get(p) }
        .is_some_and(|p| p.motion_valid(Pose::new(x0, y0, theta0), Pose::new(x1, y1, theta1)))
        as c_int
}

/// Re-checks the path through `n` waypoints (`poses`: `3n` doubles `x, y,
/// θ`, [`Problem::check_waypoints`]): returns `1` if valid, `0` if not
/// (a piece or the first pose collides), `-1` for a null handle or
/// `poses`, `n = 0` or a non-finite waypoint. Unless `-1`, writes the
/// length to `length` and the cusps to `cusps` (each may be null).
///
/// # Safety
/// `p` is null or a live handle; `poses` is null or holds `3n` doubles;
/// `length` and `cusps` are null or valid for one write each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_check_path(
    p: *const Problem,
    poses: *const f64,
    n: usize,
    length: *mut f64,
    cusps: *mut usize,
) -> c_int {
    // SAFETY: as promised by the caller.
    let Some(p) = (unsafe { get(p) }) else {
        return -1;
    };
    if poses.is_null() || n == 0 {
        return -1;
    }
    let Some(len3) = n.checked_mul(3) else {
        return -1;
    };
    // SAFETY: `poses` holds `3n` doubles by the contract.
    let v = unsafe { std::slice::from_raw_parts(poses, len3) };
    let waypoints: Vec<Pose> = v
        .chunks_exact(3)
        .map(|c| Pose::new(c[0], c[1], c[2]))
        .collect();
    let Some(r) = p.check_waypoints(&waypoints) else {
        return -1;
    };
    // SAFETY: each out-pointer is null or valid for one write.
    unsafe {
        if let Some(l) = length.as_mut() {
            *l = r.length;
        }
        if let Some(c) = cusps.as_mut() {
            *c = r.cusps;
        }
    }
    r.valid as c_int
}

/// Plans the problem with hitch ([`Problem::plan`]): `method` is a `hitch
/// plan --method` name (`laumond`, `rrt-connect`, `hybrid-a*`), `seed` the
/// seed, `time_limit` seconds (`≤ 0` or not finite: none). Returns `1` with
/// the path's length and cusps written (either pointer may be null), `0`
/// if hitch found no path (nothing written), `-1` for a null handle or an
/// unknown or null `method`.
///
/// # Safety
/// `p` is null or a live handle; `method` is null or NUL-terminated;
/// `length` and `cusps` are null or valid for one write each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hitch_ompl_plan(
    p: *const Problem,
    method: *const c_char,
    seed: u64,
    time_limit: f64,
    length: *mut f64,
    cusps: *mut usize,
) -> c_int {
    // SAFETY: as promised by the caller.
    let Some(p) = (unsafe { get(p) }) else {
        return -1;
    };
    if method.is_null() {
        return -1;
    }
    // SAFETY: a non-null `method` is NUL-terminated by the contract.
    let name = unsafe { CStr::from_ptr(method) };
    let Some(m) = name.to_str().ok().and_then(CarMethod::from_name) else {
        return -1;
    };
    let limit = (time_limit.is_finite() && time_limit > 0.0).then_some(time_limit);
    let Ok(plan) = p.plan(m, seed, limit) else {
        return 0;
    };
    // SAFETY: each out-pointer is null or valid for one write.
    unsafe {
        if let Some(l) = length.as_mut() {
            *l = plan.length;
        }
        if let Some(c) = cusps.as_mut() {
            *c = plan.cusps;
        }
    }
    1
}
