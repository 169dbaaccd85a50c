//! Poses of the car: [`hitch_core::Pose`], re-exported, and the
//! normalization of a query to a start at the origin with `R = 1`.

use crate::error::Error;
pub use hitch_core::Pose;

/// Normalize a query: the goal in the start frame, scaled to radius 1.
pub(crate) fn normalize_query(start: Pose, goal: Pose, radius: f64) -> Result<Pose, Error> {
    start.check_finite("start")?;
    goal.check_finite("goal")?;
    check_radius(radius)?;
    let rel = goal.relative_to(start).scaled(1.0 / radius);
    if !rel.is_finite() {
        return Err(Error::Overflow {
            dx: goal.x - start.x,
            dy: goal.y - start.y,
            radius,
        });
    }
    Ok(rel)
}

/// `Ok(())` if the radius is finite and positive.
pub(crate) fn check_radius(radius: f64) -> Result<(), Error> {
    if radius.is_finite() && radius > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidRadius { radius })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_rejects_bad_input() {
        let p = Pose::ORIGIN;
        assert!(matches!(
            normalize_query(p, p, 0.0),
            Err(Error::InvalidRadius { .. })
        ));
        assert!(matches!(
            normalize_query(p, p, f64::NAN),
            Err(Error::InvalidRadius { .. })
        ));
        let bad = Pose::new(f64::INFINITY, 0.0, 0.0);
        assert!(matches!(
            normalize_query(bad, p, 1.0),
            Err(Error::NonFinitePose { which: "start", .. })
        ));
        let big = Pose::new(f64::MAX, 0.0, 0.0);
        let small = Pose::new(-f64::MAX, 0.0, 0.0);
        assert!(matches!(
            normalize_query(small, big, 1.0),
            Err(Error::Overflow { .. })
        ));
    }
}
