//! Poses of the car: [`hitch_core::Pose`], re-exported, and the
//! normalization of a query to a start at the origin with `R = 1`.

use crate::error::Error;
use crate::prec::{MAX_COORDINATE, MAX_HEADING, MAX_RADIUS, MIN_RADIUS};
pub use hitch_core::Pose;

/// `Ok(())` for a finite pose inside the domain (`crate::prec`:
/// `|x|, |y| ≤ MAX_COORDINATE`, `|θ| ≤ MAX_HEADING`); `which` is `"start"`
/// or `"goal"`.
pub(crate) fn check_pose(which: &'static str, p: Pose) -> Result<(), Error> {
    p.check_finite(which)?;
    let start = which == "start";
    let f = |s: &'static str, g: &'static str| if start { s } else { g };
    check_point(f("start.x", "goal.x"), f("start.y", "goal.y"), p.x, p.y)?;
    if p.theta.abs() > MAX_HEADING {
        return Err(Error::OutOfDomain {
            field: f("start.theta", "goal.theta"),
            value: p.theta,
            domain: "|theta| <= 1e6",
        });
    }
    Ok(())
}

/// `Ok(())` if `|x|, |y| ≤ MAX_COORDINATE` (finite values assumed).
pub(crate) fn check_point(
    name_x: &'static str,
    name_y: &'static str,
    x: f64,
    y: f64,
) -> Result<(), Error> {
    for (field, value) in [(name_x, x), (name_y, y)] {
        if value.abs() > MAX_COORDINATE {
            return Err(Error::OutOfDomain {
                field,
                value,
                domain: "|x|, |y| <= 1e6",
            });
        }
    }
    Ok(())
}

/// Normalize a query: the goal in the start frame, scaled to radius 1.
pub(crate) fn normalize_query(start: Pose, goal: Pose, radius: f64) -> Result<Pose, Error> {
    check_pose("start", start)?;
    check_pose("goal", goal)?;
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

/// `Ok(())` if the radius is finite, positive and in
/// `[MIN_RADIUS, MAX_RADIUS]`.
pub(crate) fn check_radius(radius: f64) -> Result<(), Error> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(Error::InvalidRadius { radius });
    }
    if !(MIN_RADIUS..=MAX_RADIUS).contains(&radius) {
        return Err(Error::OutOfDomain {
            field: "radius",
            value: radius,
            domain: "[1e-6, 1e6]",
        });
    }
    Ok(())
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
            Err(Error::OutOfDomain {
                field: "start.x",
                ..
            })
        ));
    }

    /// Every field of a query just outside its domain is refused, naming
    /// the field; just inside, the query is accepted. Checked through the
    /// public solvers.
    #[test]
    fn the_domain_is_checked_field_by_field() {
        use crate::{dubins, markov, reeds_shepp};
        let o = Pose::ORIGIN;
        let g = Pose::new(1.0, 2.0, 0.5);
        let out = 1.000_001e6;
        let cases: [(&str, Pose, Pose, f64); 9] = [
            ("start.x", Pose::new(out, 0.0, 0.0), g, 1.0),
            ("start.y", Pose::new(0.0, -out, 0.0), g, 1.0),
            ("start.theta", Pose::new(0.0, 0.0, out), g, 1.0),
            ("goal.x", o, Pose::new(-out, 0.0, 0.0), 1.0),
            ("goal.y", o, Pose::new(0.0, out, 0.0), 1.0),
            ("goal.theta", o, Pose::new(1.0, 0.0, -out), 1.0),
            ("radius", o, g, 0.999_999e-6),
            ("radius", o, g, out),
            ("radius", o, g, 1e-12),
        ];
        for (field, s, e, r) in cases {
            for res in [
                dubins::shortest(s, e, r).map(|p| p.length()),
                reeds_shepp::shortest(s, e, r).map(|p| p.length()),
                dubins::distance(s, e, r),
                reeds_shepp::distance(s, e, r),
            ] {
                match res {
                    Err(Error::OutOfDomain {
                        field: f, value, ..
                    }) => {
                        assert_eq!(f, field, "{s} {e} {r}");
                        assert!(value.abs() > 0.0);
                    }
                    other => panic!("{field}: {other:?}"),
                }
            }
            // Markov's problem: the same fields but the goal heading.
            if field != "goal.theta" {
                let res = markov::shortest(s, e.x, e.y, r);
                assert!(
                    matches!(res, Err(Error::OutOfDomain { field: f, .. }) if f == field),
                    "{field}: {res:?}"
                );
            }
        }
        // On the edge of the domain the solvers answer, ending on the goal.
        let (s, e) = (Pose::new(-1e6, 1e6, 1e6), Pose::new(1e6, -1e6, -1e6));
        for r in [1e-6, 1.0, 1e6] {
            let p = reeds_shepp::shortest(s, e, r).unwrap();
            assert!(p.reaches(e, 1e-8), "{r}: {p}");
            let d = dubins::shortest(s, e, r).unwrap();
            assert!(d.length() >= p.length() * (1.0 - 1e-12), "{r}");
        }
    }
}
