//! Carlson's symmetric elliptic integrals R_F, R_D and R_J by the duplication
//! theorem (Carlson, "Numerical computation of real or complex elliptic
//! integrals", Numer. Algorithms 10, 1995; DLMF 19.36(i)).
//!
//! Each step replaces `(x, y, z)` by `((x + λ)/4, …)` with
//! `λ = √x√y + √y√z + √z√x`, which leaves the integral invariant (up to the
//! accumulated sums for R_D and R_J) and shrinks the spread of the arguments by
//! four. The loop stops when the relative spread is below [`DUP_TOL`], and a
//! Taylor polynomial of degree 7 in the elementary symmetric functions of the
//! normalized deviations finishes the job: its truncation error is below
//! `DUP_TOL^8 / 10 < 1e-17`.
//!
//! Arguments must be non-negative with at most one zero (R_F), and z > 0 for
//! R_D; these are internal functions, so the callers guarantee the domain.

/// Relative spread of the arguments at which the duplication stops.
pub(crate) const DUP_TOL: f64 = 0.01;

/// Cap on the duplication steps: the spread shrinks by 4 per step, so 1100
/// steps cover the whole double range (4¹¹⁰⁰ > 10⁶⁰⁰); only infinite
/// arguments reach it.
const MAX_DUP: u32 = 1100;

/// R_F(x, y, z) = ½∫₀^∞ dt / √((t+x)(t+y)(t+z)).
#[inline]
pub(crate) fn rf(mut x: f64, mut y: f64, mut z: f64) -> f64 {
    let mut a = (x + y + z) * (1.0 / 3.0);
    let mut q = (a - x).abs().max((a - y).abs()).max((a - z).abs()); // spread of the arguments, shrinks by 4 per step
    let mut it = 0u32;
    while q >= DUP_TOL * a.abs() && it < MAX_DUP {
        it += 1;
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * (sy + sz) + sy * sz;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
        a = 0.25 * (a + lam);
        q *= 0.25;
    }
    let inv = 1.0 / a;
    let dx = 1.0 - x * inv;
    let dy = 1.0 - y * inv;
    let dz = -(dx + dy);
    let e2 = dx * dy - dz * dz;
    let e3 = dx * dy * dz;
    rf_series(e2, e3) / a.sqrt()
}

#[inline]
fn rf_series(e2: f64, e3: f64) -> f64 {
    // 1 − E2/10 + E3/14 + E2²/24 − 3E2E3/44 − 5E2³/208 + 3E3²/104 + E2²E3/16
    1.0 + e2 * (-0.1 + e2 * (1.0 / 24.0 - e2 * (5.0 / 208.0)))
        + e3 * (1.0 / 14.0 + e2 * (-3.0 / 44.0 + e2 * (1.0 / 16.0)) + e3 * (3.0 / 104.0))
}

/// The degree-7 Taylor polynomial shared by R_D and R_J (Carlson 1995) in the
/// elementary symmetric functions E2…E5 of the normalised deviations.
#[inline]
fn rdj_series(e2: f64, e3: f64, e4: f64, e5: f64) -> f64 {
    1.0 + e2 * (-3.0 / 14.0 + e2 * (9.0 / 88.0 - e2 * (1.0 / 16.0)))
        + e3 * (1.0 / 6.0 + e2 * (-9.0 / 52.0 + e2 * (45.0 / 272.0)) + e3 * (3.0 / 40.0))
        + e4 * (-3.0 / 22.0 + e2 * (3.0 / 20.0) - e3 * (9.0 / 68.0))
        + e5 * (3.0 / 26.0 - e2 * (9.0 / 68.0))
}

/// R_D's series: (x, y, z, z) deviations in the R_J symmetric functions.
#[inline]
fn rd_series(dx: f64, dy: f64, dz: f64) -> f64 {
    let xy = dx * dy;
    let z2 = dz * dz;
    let e2 = xy - 6.0 * z2;
    let e3 = (3.0 * xy - 8.0 * z2) * dz;
    let e4 = 3.0 * (xy - z2) * z2;
    let e5 = xy * z2 * dz;
    rdj_series(e2, e3, e4, e5)
}

/// R_D(x, y, z) = (3/2)∫₀^∞ dt / (√((t+x)(t+y)) (t+z)^{3/2}), z > 0.
#[inline]
pub(crate) fn rd(mut x: f64, mut y: f64, mut z: f64) -> f64 {
    let mut a = (x + y + 3.0 * z) * 0.2;
    let mut q = (a - x).abs().max((a - y).abs()).max((a - z).abs()); // spread of the arguments, shrinks by 4 per step
    let mut sum = 0.0;
    let mut fac = 1.0;
    let mut it = 0u32;
    while q >= DUP_TOL * a.abs() && it < MAX_DUP {
        it += 1;
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * (sy + sz) + sy * sz;
        sum += fac / (sz * (z + lam));
        fac *= 0.25;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
        a = 0.25 * (a + lam);
        q *= 0.25;
    }
    let inv = 1.0 / a;
    let dx = (a - x) * inv;
    let dy = (a - y) * inv;
    let dz = -(dx + dy) * (1.0 / 3.0);
    fac * rd_series(dx, dy, dz) * inv / a.sqrt() + 3.0 * sum
}

/// R_F(x, y, z) and R_D(x, z, y) together (note the swapped last two arguments
/// of R_D), sharing one duplication loop: the duplication of `(x, y, z)` is
/// symmetric, so the same λ serves both. This is what E(φ|m) in the
/// all-positive form needs.
#[inline]
pub(crate) fn rf_rd_swapped(mut x: f64, mut y: f64, mut z: f64) -> (f64, f64) {
    // R_F uses the mean (x+y+z)/3; R_D(x, z, y) uses (x + z + 3y)/5.
    let mut af = (x + y + z) * (1.0 / 3.0);
    let mut ad = (x + z + 3.0 * y) * 0.2;
    let spread = (af - x).abs().max((af - y).abs()).max((af - z).abs());
    let spread_d = (ad - x).abs().max((ad - y).abs()).max((ad - z).abs());
    let mut q = spread.max(spread_d); // spread of the arguments, shrinks by 4 per step
    let mut sum = 0.0;
    let mut fac = 1.0;
    let mut it = 0u32;
    while q >= DUP_TOL * af.abs().min(ad.abs()) && it < MAX_DUP {
        it += 1;
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lam = sx * (sy + sz) + sy * sz;
        sum += fac / (sy * (y + lam));
        fac *= 0.25;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
        af = 0.25 * (af + lam);
        ad = 0.25 * (ad + lam);
        q *= 0.25;
    }
    let invf = 1.0 / af;
    let fx = 1.0 - x * invf;
    let fy = 1.0 - y * invf;
    let fz = -(fx + fy);
    let rf = rf_series(fx * fy - fz * fz, fx * fy * fz) / af.sqrt();
    let invd = 1.0 / ad;
    let dx = (ad - x) * invd;
    let dz = (ad - z) * invd;
    let dy = -(dx + dz) * (1.0 / 3.0);
    let rd = fac * rd_series(dx, dz, dy) * invd / ad.sqrt() + 3.0 * sum;
    (rf, rd)
}

/// R_C(x, y) = R_F(x, y, y), the degenerate case, in closed form (DLMF 19.2.17–19.2.18).
#[cfg(test)]
pub(crate) fn rc(x: f64, y: f64) -> f64 {
    if x < y {
        let d = y - x;
        (d / x.max(0.0)).sqrt().atan() / d.sqrt()
    } else if x > y {
        let d = x - y;
        ((x / y).sqrt() + (d / y).sqrt()).ln() / d.sqrt()
    } else {
        1.0 / x.sqrt()
    }
}

/// R_C(1, 1 + e) given both e and 1 + e (each computed without
/// cancellation by the caller): atan(√e)/√e for e > 0, and for e < 0
/// atanh(z)/z = ln(1 + 2z(1 + z)/(1 + e))/(2z), z = √−e, which stays accurate as
/// 1 + e → 0; the Taylor series 1 − e/3 + e²/5 − … for |e| < 1e-3.
#[inline]
fn rc_one_plus(e: f64, one_plus_e: f64) -> f64 {
    if e.abs() < 1e-3 {
        1.0 + e * (-1.0 / 3.0 + e * (0.2 + e * (-1.0 / 7.0 + e * (1.0 / 9.0 - e * (1.0 / 11.0)))))
    } else if e > 0.0 {
        let r = e.sqrt();
        r.atan() / r
    } else {
        // (1 + z)²/(1 + e) − 1 = 2z(1 + z)/(1 + e) since −e = z².
        let z = (-e).sqrt();
        (2.0 * z * (1.0 + z) / one_plus_e).ln_1p() / (2.0 * z)
    }
}

/// R_J(x, y, z, p) = (3/2)∫₀^∞ dt / (√((t+x)(t+y)(t+z)) (t+p)), p > 0, by
/// duplication (Carlson 1995, Algorithm for R_J with positive p).
#[inline]
pub(crate) fn rj(mut x: f64, mut y: f64, mut z: f64, mut p: f64) -> f64 {
    let mut a = (x + y + z + 2.0 * p) * 0.2;
    let mut q = (a - x)
        .abs()
        .max((a - y).abs())
        .max((a - z).abs())
        .max((a - p).abs()); // spread of the arguments, shrinks by 4 per step
    let mut sum = 0.0;
    let mut fac = 1.0;
    let mut it = 0u32;
    while q >= DUP_TOL * a.abs() && it < MAX_DUP {
        it += 1;
        let (sx, sy, sz, sp) = (x.sqrt(), y.sqrt(), z.sqrt(), p.sqrt());
        let lam = sx * (sy + sz) + sy * sz;
        // d = Π(√p + √xᵢ); e = δₙ/d² = Π(√p − √xᵢ)/Π(√p + √xᵢ), and
        // 1 + e = 2√p (p + √x√y + √x√z + √y√z)/d, both free of cancellation.
        let d = (sp + sx) * (sp + sy) * (sp + sz);
        let e = (sp - sx) * (sp - sy) * (sp - sz) / d;
        let one_plus_e = 2.0 * sp * (p + lam) / d;
        sum += fac * rc_one_plus(e, one_plus_e) / d;
        fac *= 0.25;
        x = 0.25 * (x + lam);
        y = 0.25 * (y + lam);
        z = 0.25 * (z + lam);
        p = 0.25 * (p + lam);
        a = 0.25 * (a + lam);
        q *= 0.25;
    }
    let inv = 1.0 / a;
    let dx = (a - x) * inv;
    let dy = (a - y) * inv;
    let dz = (a - z) * inv;
    let dp = -(dx + dy + dz) * 0.5;
    let p2 = dp * dp;
    let e2 = dx * dy + dx * dz + dy * dz - 3.0 * p2;
    let e3 = dx * dy * dz + 2.0 * e2 * dp + 4.0 * p2 * dp;
    let e4 = (2.0 * dx * dy * dz + e2 * dp + 3.0 * p2 * dp) * dp;
    let e5 = dx * dy * dz * p2;
    fac * rdj_series(e2, e3, e4, e5) * inv / a.sqrt() + 6.0 * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    // Closed forms: R_F(x,x,x) = 1/√x, R_D(x,x,x) = x^{-3/2},
    // R_F(0, 1, 1) = π/2, R_D(0, 1, 1) = 3π/4, R_J(x,x,x,x) = x^{-3/2},
    // R_J(0, 1, 1, 1) = 3π/4 (= R_D(0,1,1)).
    #[test]
    fn closed_forms() {
        let pi = std::f64::consts::PI;
        assert!((rf(2.0, 2.0, 2.0) - 0.5f64.sqrt()).abs() < 2e-16);
        assert!((rf(0.0, 1.0, 1.0) - pi / 2.0).abs() < 4e-16);
        assert!((rd(0.0, 1.0, 1.0) - 0.75 * pi).abs() < 8e-16);
        assert!((rd(3.0, 3.0, 3.0) - 3f64.powf(-1.5)).abs() < 1e-16);
        assert!((rj(0.0, 1.0, 1.0, 1.0) - 0.75 * pi).abs() < 8e-16);
        assert!((rj(2.0, 2.0, 2.0, 2.0) - 2f64.powf(-1.5)).abs() < 1e-16);
        let (f, d) = rf_rd_swapped(0.3, 0.7, 1.0);
        assert!((f - rf(0.3, 0.7, 1.0)).abs() < 2e-16);
        assert!((d - rd(0.3, 1.0, 0.7)).abs() < 1e-15);
        // R_C(0, 1) = π/2, R_C(2, 1) = ln(√2 + 1).
        assert!((rc(0.0, 1.0) - pi / 2.0).abs() < 4e-16);
        assert!((rc(2.0, 1.0) - (2f64.sqrt() + 1.0).ln()).abs() < 4e-16);
    }
}
