//! The 3 × 3 linear algebra of the Levenberg–Marquardt loops of both
//! solvers (normal equations, a damped step, Cramer's rule).
//!
//! The loops themselves stay with their solvers: each limits its steps and
//! clamps its unknowns in its own way (see the solver modules).

/// Gauss–Newton normal equations of a 3 × 3 system: `A = JᵀJ`, `g = −Jᵀr`.
pub(crate) fn normal_equations(j: &[[f64; 3]; 3], r: &[f64; 3]) -> ([[f64; 3]; 3], [f64; 3]) {
    let mut a = [[0.0; 3]; 3];
    let mut g = [0.0; 3];
    for i in 0..3 {
        for k in 0..3 {
            a[i][k] = j[0][i] * j[0][k] + j[1][i] * j[1][k] + j[2][i] * j[2][k];
        }
        g[i] = -(j[0][i] * r[0] + j[1][i] * r[1] + j[2][i] * r[2]);
    }
    (a, g)
}

/// One Levenberg–Marquardt step: solves `(A + μ diag A + 1e-30 I) d = g`
/// (Marquardt's scaling of the damping); `None` when singular.
pub(crate) fn damped_step(a: &[[f64; 3]; 3], g: [f64; 3], mu: f64) -> Option<[f64; 3]> {
    let mut m = *a;
    for (i, row) in m.iter_mut().enumerate() {
        row[i] += mu * a[i][i] + 1e-30;
    }
    solve3(&m, g)
}

fn solve3(j: &[[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(j);
    if !(d.abs() > 0.0) || !d.is_finite() {
        return None;
    }
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let mut m = *j;
        for row in 0..3 {
            m[row][c] = r[row];
        }
        *o = det(&m) / d;
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}
