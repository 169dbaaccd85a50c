//! The certified no-tunnelling walk along a motion (module docs of
//! [`crate::trailer`], "Certificate").

use super::motion::{Motion, MotionLaw, simulate};
use super::rig::Rig;
use hitch_trailer::TrailerPose;
use hitch_world::World;
use hitch_world::check::Clearance;

/// Certificate of one motion (module docs): body clearance, joint
/// clearance.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cert {
    pub(crate) body: Clearance,
    pub(crate) joint: f64,
}

/// The certified walk over `t ∈ [0, duration]` for poses from `pose_at`.
pub(crate) fn walk(
    world: &World,
    rig: &Rig,
    margin: f64,
    duration: f64,
    speed: f64,
    mut pose_at: impl FnMut(f64) -> Option<TrailerPose>,
) -> Option<Cert> {
    if !(margin.is_finite() && margin > 0.0 && duration.is_finite() && duration >= 0.0) {
        return None;
    }
    let (k_r, k_t, k_phi) = rig.speed_bounds();
    let speed = speed.max(1e-12);
    let ks = [k_r * speed, k_t * speed, k_phi * speed, (k_r + k_t) * speed];
    let mut body = Clearance::NONE;
    let mut joint = f64::INFINITY;
    let mut t = 0.0;
    loop {
        let q = pose_at(t)?;
        let c = rig.clearances(world, &q);
        body.samples += 1;
        if c.iter().any(|v| v.is_nan() || *v < margin) {
            return None;
        }
        let cb = c[0].min(c[1]);
        body.sampled = body.sampled.min(cb);
        if t >= duration {
            body.certified = body.certified.min(cb);
            joint = joint.min(c[2]);
            return Some(Cert { body, joint });
        }
        let mut delta = duration - t;
        for (ci, ki) in c.iter().zip(ks) {
            // The factor 1 − 1e-9 keeps the certified bound ≥ m/2 under rounding.
            delta = delta.min((ci - 0.5 * margin) / ki * (1.0 - 1e-9));
        }
        body.certified = body
            .certified
            .min(c[0] - delta * ks[0])
            .min(c[1] - delta * ks[1]);
        joint = joint.min(c[2] - delta * ks[2]);
        t = if duration - t - delta <= 1e-12 * (1.0 + duration) {
            duration
        } else {
            t + delta
        };
    }
}

/// Certifies `motions` from `start` on the trajectory simulated at
/// tolerance `1e-12`: `Some((body clearance, joint clearance, end pose))`
/// if every sample of every motion keeps all clearances `≥ margin` (module
/// docs: then the whole path keeps them `≥ margin/2`).
pub fn check_motion(
    world: &World,
    rig: &Rig,
    start: TrailerPose,
    motions: &[Motion],
    margin: f64,
) -> Option<(Clearance, f64, TrailerPose)> {
    let tr = simulate(rig, start, motions).ok()?;
    let law = MotionLaw::new(motions).ok()?;
    let mut body = Clearance::NONE;
    let mut joint = f64::INFINITY;
    for (m, w) in motions.iter().zip(law.knots().windows(2)) {
        let t0 = w[0];
        let c = walk(world, rig, margin, m.duration(), m.speed_bound(), |t| {
            tr.pose_at((t0 + t).min(w[1])).ok()
        })?;
        body = body.merge(c.body);
        joint = joint.min(c.joint);
    }
    Some((body, joint, tr.end()))
}

/// Where the certificate of [`check_motion`] first fails along `motions`
/// from `start`: `Some(s)`, the fraction `s ∈ [0, 1]` of the total
/// duration at the first refused sample; `None` if every sample passes
/// (or the motions cannot be simulated: no answer).
pub(crate) fn first_block(
    world: &World,
    rig: &Rig,
    start: TrailerPose,
    motions: &[Motion],
    margin: f64,
) -> Option<f64> {
    let tr = simulate(rig, start, motions).ok()?;
    let law = MotionLaw::new(motions).ok()?;
    let total = law.knots().last().copied().unwrap_or(0.0).max(1e-300);
    for (m, w) in motions.iter().zip(law.knots().windows(2)) {
        let t0 = w[0];
        let last = std::cell::Cell::new(t0);
        let cert = walk(world, rig, margin, m.duration(), m.speed_bound(), |t| {
            last.set(t0 + t);
            tr.pose_at((t0 + t).min(w[1])).ok()
        });
        if cert.is_none() {
            return Some((last.get() / total).clamp(0.0, 1.0));
        }
    }
    None
}
