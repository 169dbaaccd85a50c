//! The initial covectors read off a plan's first piece (the nilpotent
//! steps' covectors), further starts of single shooting.

use nalgebra::Vector4;

use crate::PlannerError;
use crate::query::Plan;

pub(super) fn covector_starts(plan: &Plan) -> Result<Vec<[f64; 4]>, PlannerError> {
    let robot = &plan.robot;
    let q0 = plan.start;
    let piece = plan.pieces.first().ok_or(PlannerError::InvalidInput {
        name: "pieces",
        value: 0.0,
        reason: "an empty plan has no initial covector",
    })?;
    let l = plan.cost;
    let law = piece.law()?;
    let (u1, u2) = law.u(0.0);
    let ev = crate::piece::PendulumEval::new(piece.kappa)?;
    let (psi, omega) = ev.state(0.0);
    let c = robot.bracket_c(q0.phi)?;
    let gamma = robot.frame(&q0);
    let gt_inv = gamma
        .transpose()
        .try_inverse()
        .ok_or(PlannerError::Singular {
            phi: q0.phi,
            denominator: robot.l_t() + robot.l_r() * q0.phi.cos(),
        })?;
    let (h1, h2) = (l * u1, l * u2);
    let mut starts = vec![];
    for s3 in [1.0, -1.0, 0.0] {
        for s4 in [1.0, -1.0, 0.0] {
            let h3 = s3 * l * omega;
            let den = h1 + c * h2;
            let h4 = if den.abs() > 1e-9 {
                s4 * (-l * l * piece.kappa.alpha * psi.sin() - h1 * h2) / den
            } else {
                0.0
            };
            let p = gt_inv * Vector4::new(h1, h2, h3, h4);
            starts.push([p[0], p[1], p[2], p[3]]);
        }
    }
    Ok(starts)
}
