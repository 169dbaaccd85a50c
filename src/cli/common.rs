//! Helpers shared by subcommands: parsing of comma-separated tuples.

use anyhow::{Context, bail};

/// Parse `"a,b,c"` into exactly `N` finite numbers. Accepts `pi`, `-pi`,
/// `pi/2`-style fractions of pi for angles.
pub(crate) fn parse_tuple<const N: usize>(s: &str) -> anyhow::Result<[f64; N]> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != N {
        bail!(
            "expected {N} comma-separated numbers, got {} in {s:?}",
            parts.len()
        );
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = parse_number(p).with_context(|| format!("in {s:?}"))?;
    }
    Ok(out)
}

/// Parse one number; `pi`, `-pi`, `pi/3`, `2pi/3`, `-pi/2` are accepted.
pub(crate) fn parse_number(p: &str) -> anyhow::Result<f64> {
    let lower = p.to_ascii_lowercase();
    let v = if let Some(idx) = lower.find("pi") {
        let (coef, rest) = lower.split_at(idx);
        let coef = match coef {
            "" | "+" => 1.0,
            "-" => -1.0,
            c => c
                .parse::<f64>()
                .with_context(|| format!("bad coefficient {c:?}"))?,
        };
        let rest = &rest[2..];
        let div = if rest.is_empty() {
            1.0
        } else if let Some(d) = rest.strip_prefix('/') {
            d.parse::<f64>()
                .with_context(|| format!("bad divisor {d:?}"))?
        } else {
            bail!("cannot parse {p:?}");
        };
        coef * std::f64::consts::PI / div
    } else {
        p.parse::<f64>()
            .with_context(|| format!("cannot parse {p:?} as a number"))?
    };
    if !v.is_finite() {
        bail!("{p:?} is not a finite number");
    }
    Ok(v)
}

/// Largest magnitude of a coordinate or length on the command line (the
/// problem's scale is 1; see each command's help).
pub(crate) const COORD_MAX: f64 = 1e6;
/// Smallest positive length (a turning radius, a link) on the command line.
pub(crate) const LENGTH_MIN: f64 = 1e-6;
/// Largest magnitude of a heading or joint angle, in radians (reduced once,
/// at full precision, inside it).
pub(crate) const ANGLE_MAX: f64 = 1e6;

/// `Ok(value)` if `lo ≤ value ≤ hi`, else an error naming the flag, the
/// value and the domain.
pub(crate) fn check_range(flag: &str, value: f64, lo: f64, hi: f64) -> anyhow::Result<f64> {
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        bail!("{flag} {value}: outside the domain [{lo:e}, {hi:e}]")
    }
}

/// `Ok(value)` if `|value| ≤ max`, else an error naming the flag, the value
/// and the domain.
pub(crate) fn check_abs(flag: &str, value: f64, max: f64) -> anyhow::Result<f64> {
    if value.abs() <= max {
        Ok(value)
    } else {
        bail!("{flag} {value}: outside the domain |{flag}| <= {max:e}")
    }
}

/// Check a pose `x,y,θ` given with `flag`: coordinates within
/// [`COORD_MAX`], heading within [`ANGLE_MAX`].
pub(crate) fn check_pose(flag: &str, p: [f64; 3]) -> anyhow::Result<[f64; 3]> {
    check_abs(&format!("{flag} x"), p[0], COORD_MAX)?;
    check_abs(&format!("{flag} y"), p[1], COORD_MAX)?;
    check_abs(&format!("{flag} θ"), p[2], ANGLE_MAX)?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_pi_fractions() {
        let [a, b, c] = parse_tuple::<3>("1, -pi/2, 2pi/3").unwrap();
        assert!((a - 1.0).abs() < f64::EPSILON);
        assert!((b + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((c - 2.0 * std::f64::consts::PI / 3.0).abs() < 1e-15);
        assert!(parse_tuple::<2>("1,2,3").is_err());
        assert!(parse_tuple::<1>("nan").is_err());
    }
}
