//! Engel coordinates at a goal pose: the paper's linear chart and the
//! corrected privileged chart.
//!
//! Both charts are centred at a pose `q₁` (the goal of a query) and map a
//! pose `q` near `q₁` to `q̃ = (x̃, ỹ, z, v) ∈ R⁴`, the coordinates of the
//! nilpotent sub-Riemannian problem on the Engel group
//!
//! ```text
//! X̃₁ = ∂x − (y/2) ∂z,     X̃₂ = ∂y + (x/2) ∂z + ((x² + y²)/2) ∂v
//! ```
//!
//! with weights `w = (1, 1, 2, 3)` and dilations
//! `δ_ε(x, y, z, v) = (εx, εy, ε²z, ε³v)`.
//!
//! * [`Coords::Paper`]: the paper's eq. (gamma), `q̃ = Γ(q₁)⁻¹(q − q₁)` with
//!   `Γ = [X₁ X₂ X₃ X₄]`, the trailer driven by the Engel controls
//!   unchanged. This is **not** a nilpotent approximation in general
//!   (`docs/math/trailer.md#the-papers-linear-chart`): along a trailer motion of length `ε` the
//!   chart misses the Engel end point by `O(ε²)` in `z` and `v`, the same
//!   order as `z` itself. It is right at leading order for pure reparking
//!   (`q₀ − q₁ ∥ ∂φ`; `docs/math/trailer.md#the-corrected-privileged-chart`).
//! * [`Coords::Privileged`]: the corrected chart of `docs/math/trailer.md#the-corrected-privileged-chart`. With
//!   `c = −l_r² sin φ₁/(l_t + l_r cos φ₁)` and `tan β = c` the frame is
//!   rotated, `Y₁ = cos β X₁ + sin β X₂`, `Y₂ = −sin β X₁ + cos β X₂`,
//!   `Γ_Y = [Y₁ Y₂ X₃ √(1+c²) X₄](q₁)`, `l = Γ_Y⁻¹(q − q₁)`, and then the
//!   polynomial map `q̃ = P(l) = (l₁, l₂, l₃ + A(l₁,l₂), l₄ + B₂(l₁,l₂) +
//!   B₃(l))` whose coefficients come from the first and second derivatives
//!   of `Y₁, Y₂` at `q₁`. The Engel controls `û` drive the trailer through
//!   `u = R(β) û`. The approximation error is `O(ε^{wᵢ+1})` (tested).
//! * [`Coords::SecondKind`]: second-kind coordinates of the same
//!   rotated frame by Newton's method; also `O(ε^{wᵢ+1})`, defined only near
//!   `q₁`, slower. An independent check of the closed-form chart.
//!
//! Angle differences `θ − θ₁`, `φ − φ₁` are wrapped to `(−π, π]` before a
//! chart is applied.

use hitch_core::lm::Stop;
use hitch_core::lm::damped::{self, Damped, Schedule, Trial};
use nalgebra::{Matrix4, Vector4};
use serde::{Deserialize, Serialize};

use crate::control::ControlLaw;
use crate::ode::{Dense, OdeOptions, OdeStats, Work, integrate};
use crate::symmetry::PlaneMotion;
use crate::{TrailerError, TrailerPose, TrailerRobot};

/// Which chart maps trailer poses to Engel coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Coords {
    /// The paper's linear chart `Γ(q₁)⁻¹(q − q₁)` (first-order only for
    /// pure reparking).
    Paper,
    /// The corrected privileged chart (rotated frame plus the polynomial
    /// map `P`, `docs/math/trailer.md#the-corrected-privileged-chart`).
    #[default]
    Privileged,
    /// Second-kind coordinates of the rotated frame, solved by Newton
    /// (`docs/math/trailer.md#the-second-kind-chart`); slower, kept as an independent check of
    /// [`Coords::Privileged`].
    #[serde(rename = "second-kind")]
    SecondKind,
}

/// The paper's chart `q̃ = Γ(q₁)⁻¹(q − q₁)` (eq. (gamma)), with the frame at
/// the goal `q₁`.
///
/// # Errors
/// [`TrailerError::SingularFrame`] where `l_t + l_r cos φ₁ = 0`; non-finite
/// poses.
pub fn paper_coordinates(
    robot: &TrailerRobot,
    q: &TrailerPose,
    q1: &TrailerPose,
) -> Result<Vector4<f64>, TrailerError> {
    q.validate()?;
    q1.validate()?;
    robot.frame_solve(q1, &q.difference(q1))
}

/// Inverse of [`paper_coordinates`]: `q = q₁ + Γ(q₁) q̃`.
///
/// # Errors
/// [`TrailerError::SingularFrame`] at a singular `q₁` (for symmetry with
/// the forward map); non-finite input.
pub fn paper_coordinates_inverse(
    robot: &TrailerRobot,
    qt: &Vector4<f64>,
    q1: &TrailerPose,
) -> Result<TrailerPose, TrailerError> {
    q1.validate()?;
    check_vec(qt)?;
    robot.frame_denominator(q1.phi)?;
    Ok(TrailerPose::from_vector(
        &(q1.to_vector() + robot.frame(q1) * qt),
    ))
}

/// The corrected (privileged) chart at `q₁`; see [`PrivilegedFrame`].
///
/// # Errors
/// As [`PrivilegedFrame::new`].
pub fn nilpotent_coordinates(
    robot: &TrailerRobot,
    q: &TrailerPose,
    q1: &TrailerPose,
) -> Result<Vector4<f64>, TrailerError> {
    q.validate()?;
    Ok(PrivilegedFrame::new(robot, q1)?.to_engel(q))
}

fn check_vec(v: &Vector4<f64>) -> Result<(), TrailerError> {
    for (name, x) in ["x~", "y~", "z", "v"].iter().zip(v.iter()) {
        if !x.is_finite() {
            return Err(TrailerError::InvalidInput {
                name,
                value: *x,
                reason: "Engel coordinates must be finite",
            });
        }
    }
    Ok(())
}

/// Quadratic form `a₀ l₁² + a₁ l₁l₂ + a₂ l₂²`.
type Quad = [f64; 3];

fn quad(q: &Quad, l1: f64, l2: f64) -> f64 {
    q[0] * l1 * l1 + q[1] * l1 * l2 + q[2] * l2 * l2
}

/// Product of two linear forms `(p₁l₁ + p₂l₂)(r₁l₁ + r₂l₂)`.
fn lin_prod(p: [f64; 2], r: [f64; 2]) -> Quad {
    [p[0] * r[0], p[0] * r[1] + p[1] * r[0], p[1] * r[1]]
}

fn add(a: Quad, b: Quad) -> Quad {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The corrected privileged chart at a goal pose `q₁` (`docs/math/trailer.md#the-corrected-privileged-chart`).
///
/// Construction (`D_i = Γ_Y⁻¹ DY_i(q₁) Γ_Y`, `m_ij = (D_i)_{3j}`,
/// `n_ij = (D_i)_{4j}`):
///
/// ```text
/// A  = −(m₁₁/2) l₁² − ((m₁₂+m₂₁)/2) l₁l₂ − (m₂₂/2) l₂²        (m₂₁ − m₁₂ = 1)
/// B₂ = −(n₁₁/2) l₁² − n₁₂ l₁l₂ − (n₂₂/2) l₂²                    (n₁₂ = n₂₁)
/// B₃ = c₁₁₁ l₁³ + c₁₁₂ l₁²l₂ + c₁₂₂ l₁l₂² + c₂₂₂ l₂³ + d₁ l₁l₃ + d₂ l₂l₃,  d_i = −n_i3
/// ```
///
/// and the `c`'s solve, for `i = 1, 2`, the weight-2 part of the `v`-row of
/// `P_* Y_i = X̃_i`:
///
/// ```text
/// ∂B₃/∂l_i|quad = T_i − [ ½ Σ_{j,k≤2} (Γ_Y⁻¹ D²Y_i[Γ_Y e_j, Γ_Y e_k])₄ l_j l_k
///                   + Σ_{j≤2} ∂B₂/∂l_j (D_i l)_j + (d₁l₁ + d₂l₂)(m_i1 l₁ + m_i2 l₂) − n_i4 B₂ ]
/// T₁ = 0,  T₂ = (l₁² + l₂²)/2
/// ```
///
/// Six equations for four unknowns; they are consistent exactly when the
/// frame rotation is right, and [`PrivilegedFrame::consistency_residual`]
/// reports the mismatch (round-off, `~1e-15`).
#[derive(Debug, Clone, PartialEq)]
pub struct PrivilegedFrame {
    q1: TrailerPose,
    c: f64,
    beta: f64,
    gamma: Matrix4<f64>,
    gamma_inv: Matrix4<f64>,
    a: Quad,
    b2: Quad,
    b3: [f64; 4],
    d: [f64; 2],
    residual: f64,
}

impl PrivilegedFrame {
    /// Build the chart at `q₁`.
    ///
    /// # Errors
    /// [`TrailerError::SingularFrame`] where `l_t + l_r cos φ₁ = 0`;
    /// [`TrailerError::NonFinitePose`] for a non-finite `q₁`.
    pub fn new(robot: &TrailerRobot, q1: &TrailerPose) -> Result<Self, TrailerError> {
        q1.validate()?;
        let c = robot.bracket_c(q1.phi)?;
        let beta = c.atan();
        let (sb, cb) = beta.sin_cos();
        let s = (1.0 + c * c).sqrt();
        let mut m = Matrix4::identity();
        m[(0, 0)] = cb;
        m[(1, 0)] = sb;
        m[(0, 1)] = -sb;
        m[(1, 1)] = cb;
        m[(3, 3)] = s;
        let gamma = robot.frame(q1) * m;
        let singular = || TrailerError::SingularFrame {
            phi: q1.phi,
            value: robot.l_t() + robot.l_r() * q1.phi.cos(),
            l_r: robot.l_r(),
            l_t: robot.l_t(),
        };
        let gamma_inv = gamma.try_inverse().ok_or_else(singular)?;
        let (dx1, dx2) = robot.field_jacobians(q1);
        let dy = [cb * dx1 + sb * dx2, -sb * dx1 + cb * dx2];
        let di = [gamma_inv * dy[0] * gamma, gamma_inv * dy[1] * gamma];
        let mm = |i: usize, j: usize| di[i][(2, j)];
        let nn = |i: usize, j: usize| di[i][(3, j)];
        let a = [
            -mm(0, 0) / 2.0,
            -(mm(0, 1) + mm(1, 0)) / 2.0,
            -mm(1, 1) / 2.0,
        ];
        let b2 = [
            -nn(0, 0) / 2.0,
            -(nn(0, 1) + nn(1, 0)) / 2.0,
            -nn(1, 1) / 2.0,
        ];
        let d = [-nn(0, 2), -nn(1, 2)];
        // Partial derivatives of B2 as linear forms.
        let db2 = [[2.0 * b2[0], b2[1]], [b2[1], 2.0 * b2[2]]];
        let e = [gamma.column(0).into_owned(), gamma.column(1).into_owned()];
        let mut qs = [[0.0; 3]; 2];
        for i in 0..2 {
            let hess = |j: usize, k: usize| {
                let (h1, h2) = robot.field_hessians(q1, &e[j], &e[k]);
                let hy = if i == 0 {
                    cb * h1 + sb * h2
                } else {
                    -sb * h1 + cb * h2
                };
                (gamma_inv * hy)[3]
            };
            let quad_d = [0.5 * hess(0, 0), hess(0, 1), 0.5 * hess(1, 1)];
            let mut term_b2 = [0.0; 3];
            for (j, db) in db2.iter().enumerate() {
                term_b2 = add(term_b2, lin_prod(*db, [di[i][(j, 0)], di[i][(j, 1)]]));
            }
            let term_d = lin_prod(d, [mm(i, 0), mm(i, 1)]);
            let n4 = nn(i, 3);
            let term_n = [-n4 * b2[0], -n4 * b2[1], -n4 * b2[2]];
            let t = if i == 0 { [0.0; 3] } else { [0.5, 0.0, 0.5] };
            let rhs = add(add(quad_d, term_b2), add(term_d, term_n));
            qs[i] = [t[0] - rhs[0], t[1] - rhs[1], t[2] - rhs[2]];
        }
        // ∂B3/∂l1 = 3c111 l1² + 2c112 l1l2 + c122 l2²;
        // ∂B3/∂l2 = c112 l1² + 2c122 l1l2 + 3c222 l2².
        let c111 = qs[0][0] / 3.0;
        let c112 = qs[0][1] / 2.0;
        let c122 = qs[0][2];
        let c222 = qs[1][2] / 3.0;
        let residual = [
            c112 - qs[1][0],
            2.0 * c122 - qs[1][1],
            mm(1, 0) - mm(0, 1) - 1.0,
            nn(0, 1) - nn(1, 0),
        ]
        .iter()
        .fold(0.0f64, |r, x| r.max(x.abs()));
        Ok(Self {
            q1: *q1,
            c,
            beta,
            gamma,
            gamma_inv,
            a,
            b2,
            b3: [c111, c112, c122, c222],
            d,
            residual,
        })
    }

    /// The centre `q₁`.
    pub fn center(&self) -> TrailerPose {
        self.q1
    }
    /// `c = −l_r² sin φ₁/(l_t + l_r cos φ₁)`.
    pub fn c(&self) -> f64 {
        self.c
    }
    /// The frame rotation `β = atan c`.
    pub fn beta(&self) -> f64 {
        self.beta
    }
    /// `Γ_Y = [Y₁ Y₂ X₃ √(1+c²) X₄](q₁)`.
    pub fn gamma(&self) -> &Matrix4<f64> {
        &self.gamma
    }
    /// Certificate: the largest mismatch of the over-determined equations
    /// (`m₂₁ − m₁₂ − 1`, `n₁₂ − n₂₁`, and the two redundant `B₃` equations).
    pub fn consistency_residual(&self) -> f64 {
        self.residual
    }

    /// The linear privileged coordinates `l = Γ_Y⁻¹(q − q₁)`.
    pub fn linear(&self, q: &TrailerPose) -> Vector4<f64> {
        self.gamma_inv * q.difference(&self.q1)
    }

    /// The polynomial map `P(l)`.
    pub fn polynomial(&self, l: &Vector4<f64>) -> Vector4<f64> {
        let (l1, l2, l3, l4) = (l[0], l[1], l[2], l[3]);
        Vector4::new(
            l1,
            l2,
            l3 + quad(&self.a, l1, l2),
            l4 + quad(&self.b2, l1, l2) + self.b3_value(l1, l2, l3),
        )
    }

    fn b3_value(&self, l1: f64, l2: f64, l3: f64) -> f64 {
        let c = &self.b3;
        c[0] * l1 * l1 * l1
            + c[1] * l1 * l1 * l2
            + c[2] * l1 * l2 * l2
            + c[3] * l2 * l2 * l2
            + (self.d[0] * l1 + self.d[1] * l2) * l3
    }

    /// `q̃ = P(Γ_Y⁻¹(q − q₁))`.
    pub fn to_engel(&self, q: &TrailerPose) -> Vector4<f64> {
        self.polynomial(&self.linear(q))
    }

    /// The exact inverse of [`PrivilegedFrame::to_engel`] (`P` is
    /// triangular): `q = q₁ + Γ_Y P⁻¹(q̃)`.
    pub fn from_engel(&self, qt: &Vector4<f64>) -> TrailerPose {
        let (l1, l2) = (qt[0], qt[1]);
        let l3 = qt[2] - quad(&self.a, l1, l2);
        let l4 = qt[3] - quad(&self.b2, l1, l2) - self.b3_value(l1, l2, l3);
        TrailerPose::from_vector(&(self.q1.to_vector() + self.gamma * Vector4::new(l1, l2, l3, l4)))
    }

    /// Trailer controls for Engel controls: `u = R(β) û`, i.e.
    /// `u₁ = cos β û₁ − sin β û₂`, `u₂ = sin β û₁ + cos β û₂`, so that
    /// `u₁X₁ + u₂X₂ = û₁Y₁ + û₂Y₂`. The rotation is an isometry of the
    /// sub-Riemannian structure: lengths are preserved.
    pub fn trailer_controls(&self, u_hat: (f64, f64)) -> (f64, f64) {
        let (s, c) = self.beta.sin_cos();
        (c * u_hat.0 - s * u_hat.1, s * u_hat.0 + c * u_hat.1)
    }
}

/// Second-kind coordinates of the rotated frame at `q₁` (`docs/math/trailer.md#the-second-kind-chart`).
///
/// With `Y₁, Y₂` the rotated fields of [`PrivilegedFrame`], `Y₃ = [Y₁, Y₂] =
/// X₃` and `Y₄ = [Y₁, Y₃] = √(1+c²) X₄ + sin β X₁`, a pose `q` is written as
/// `q = Ψ(a) = exp(a₄Y₄) ∘ exp(a₃Y₃) ∘ exp(a₂Y₂) ∘ exp(a₁Y₁)(q₁)` (the
/// `Y₁`-flow first; `a` found by Newton's method with a finite-difference
/// Jacobian, flows integrated at tolerance `1e-14`), and mapped to the
/// Engel group by the same product of flows there:
/// `q̃ = E(a) = (a₁, a₂, a₃ + a₁a₂/2, a₄ + a₁a₃ + a₁²a₂/2 + a₂³/6)`.
/// The inverse is explicit: `q = Ψ(E⁻¹(q̃))`.
///
/// The chart covers only a neighbourhood of `q₁` (its size scales with
/// `l_t`); beyond it the damped Newton iteration stalls and
/// [`SecondKindFrame::to_engel`] returns an error. Example seen in the tests:
/// `l_r = 1.41`, `l_t = 0.5`, `q₁ = (0.2, −0.3, 0.1, 0)`,
/// `q = (0, 0, −0.79, 0)`. Slower than [`PrivilegedFrame`] (Newton with a
/// finite-difference Jacobian over numerically integrated flows); use it as
/// a cross-check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondKindFrame {
    robot: TrailerRobot,
    /// The centre moved to the origin: `(0, 0, 0, φ₁)`. The flows and the
    /// Newton solve run in this frame, so that the chart is invariant under
    /// plane motions by construction (the fields commute with them) and its
    /// rounding does not grow with the distance of `q₁` from the origin.
    q1: TrailerPose,
    /// The plane motion taking `q₁` to `(0, 0, 0, φ₁)`.
    to_centre: PlaneMotion,
    c: f64,
    beta: f64,
}

impl SecondKindFrame {
    /// Build the chart at `q₁`.
    ///
    /// # Errors
    /// [`TrailerError::SingularFrame`] where `l_t + l_r cos φ₁ = 0`.
    pub fn new(robot: &TrailerRobot, q1: &TrailerPose) -> Result<Self, TrailerError> {
        q1.validate()?;
        let c = robot.bracket_c(q1.phi)?;
        Ok(Self {
            robot: *robot,
            q1: TrailerPose::new(0.0, 0.0, 0.0, q1.phi),
            to_centre: PlaneMotion::to_origin(q1),
            c,
            beta: c.atan(),
        })
    }

    /// Field `i ∈ 0..4` of the frame `Y₁..Y₄` at `q`.
    fn field(&self, i: usize, q: &TrailerPose) -> Vector4<f64> {
        let r = &self.robot;
        let (sb, cb) = self.beta.sin_cos();
        match i {
            0 => cb * r.x1(q) + sb * r.x2(q),
            1 => -sb * r.x1(q) + cb * r.x2(q),
            2 => r.x3(q),
            _ => (1.0 + self.c * self.c).sqrt() * r.x4(q) + sb * r.x1(q),
        }
    }

    /// `exp(a Y_i)(q)`.
    fn flow(&self, i: usize, a: f64, q: [f64; 4]) -> Result<[f64; 4], TrailerError> {
        if a == 0.0 {
            return Ok(q);
        }
        let o = OdeOptions {
            rtol: 1e-14,
            atol: 1e-15,
            max_steps: 100_000,
        };
        let mut y = q;
        let mut w = Work::new(4);
        let mut st = OdeStats::default();
        let mut h = 0.0;
        let mut f = |_t: f64, q: &[f64], dq: &mut [f64]| {
            let v = a * self.field(i, &TrailerPose::new(q[0], q[1], q[2], q[3]));
            dq.copy_from_slice(v.as_slice());
            Ok(())
        };
        integrate(
            &mut f,
            0.0,
            1.0,
            &mut y,
            &mut h,
            &o,
            &mut w,
            None::<&mut Dense>,
            &mut st,
            |_, _| Ok(false),
        )?;
        Ok(y)
    }

    /// `Ψ(a)`.
    fn psi(&self, a: &Vector4<f64>) -> Result<TrailerPose, TrailerError> {
        let mut q = self.q1.to_array();
        for i in 0..4 {
            q = self.flow(i, a[i], q)?;
        }
        Ok(TrailerPose::new(q[0], q[1], q[2], q[3]))
    }

    /// Map a pose to Engel coordinates (Newton on `Ψ(a) = q`, in the frame of
    /// the centre). The iteration is a `SecondKindNewton` problem run by
    /// `hitch_core::lm::damped` as a line search: the Newton step is halved
    /// until the residual decreases (at most 10 trials, `λ = 1 … 2⁻⁹`).
    ///
    /// # Errors
    /// [`TrailerError::IntegrationFailed`] if Newton does not converge in 30
    /// iterations (far from `q₁`), or a flow fails.
    pub fn to_engel(&self, q: &TrailerPose) -> Result<Vector4<f64>, TrailerError> {
        q.validate()?;
        // In the frame of the centre (see the field `q1`).
        let q = &self.to_centre.apply(q);
        let gamma = Matrix4::from_columns(&[
            self.field(0, &self.q1),
            self.field(1, &self.q1),
            self.field(2, &self.q1),
            self.field(3, &self.q1),
        ]);
        let a = gamma.try_inverse().ok_or_else(|| self.singular())? * q.difference(&self.q1);
        let tol = 1e-15 * (1.0 + q.to_vector().amax());
        let r = self.psi(&a)?.difference(q);
        let mut newton = SecondKindNewton {
            frame: self,
            q,
            tol,
            failure: None,
        };
        let schedule = Schedule {
            max_trials: 10,
            ..Schedule::line_search(30)
        };
        let out = damped::iterate(&mut newton, (a, r), &schedule);
        let (a, r) = out.point;
        match out.stop {
            Stop::Converged => Ok(engel_from_second_kind(&a)),
            Stop::NotEvaluable => Err(newton.failure.unwrap_or_else(|| self.singular())),
            Stop::Singular => Err(self.singular()),
            // No decrease, or out of iterations: at round-off level we are
            // done, else fail.
            _ if r.amax() <= 1e3 * tol => Ok(engel_from_second_kind(&a)),
            Stop::Stalled => Err(TrailerError::IntegrationFailed {
                t: 0.0,
                h: out.lambda,
                steps: 0,
                reason: "Newton for second-kind coordinates stalled (pose too far from the chart centre)",
            }),
            _ => Err(TrailerError::IntegrationFailed {
                t: 0.0,
                h: 0.0,
                steps: 30,
                reason: "Newton for second-kind coordinates did not converge",
            }),
        }
    }

    /// The error of a singular frame at the centre.
    fn singular(&self) -> TrailerError {
        TrailerError::SingularFrame {
            phi: self.q1.phi,
            value: self.robot.l_t() + self.robot.l_r() * self.q1.phi.cos(),
            l_r: self.robot.l_r(),
            l_t: self.robot.l_t(),
        }
    }

    /// Map Engel coordinates back to a pose (explicit: `Ψ(E⁻¹(q̃))`).
    ///
    /// # Errors
    /// A flow fails (non-finite input).
    pub fn from_engel(&self, qt: &Vector4<f64>) -> Result<TrailerPose, TrailerError> {
        check_vec(qt)?;
        let (a1, a2) = (qt[0], qt[1]);
        let a3 = qt[2] - a1 * a2 / 2.0;
        let a4 = qt[3] - a1 * a3 - a1 * a1 * a2 / 2.0 - a2 * a2 * a2 / 6.0;
        let q = self.psi(&Vector4::new(a1, a2, a3, a4))?;
        Ok(self.to_centre.inverse().apply(&q))
    }

    /// Trailer controls for Engel controls, `u = R(β) û` (as
    /// [`PrivilegedFrame::trailer_controls`]).
    pub fn trailer_controls(&self, u_hat: (f64, f64)) -> (f64, f64) {
        let (s, c) = self.beta.sin_cos();
        (c * u_hat.0 - s * u_hat.1, s * u_hat.0 + c * u_hat.1)
    }
}

/// Newton on `Ψ(a) = q` for [`SecondKindFrame::to_engel`], as a
/// `hitch_core::lm::damped` line search: the point is `(a, Ψ(a) − q)`, the
/// linearization the Newton step (central-difference Jacobian, `h = 1e-7`,
/// LU), the trial for `λ` the point `a − λ·step`, accepted when its residual
/// norm drops or it reaches the tolerance.
struct SecondKindNewton<'a> {
    frame: &'a SecondKindFrame,
    q: &'a TrailerPose,
    tol: f64,
    /// The flow failure that ended a linearization.
    failure: Option<TrailerError>,
}

impl Damped for SecondKindNewton<'_> {
    type Point = (Vector4<f64>, Vector4<f64>);
    type Linear = Vector4<f64>;

    fn merit(&self, p: &Self::Point) -> f64 {
        p.1.norm()
    }

    fn converged(&self, p: &Self::Point) -> bool {
        p.1.amax() <= self.tol
    }

    fn linearize(&mut self, p: &Self::Point) -> Result<Vector4<f64>, Stop> {
        let h = 1e-7;
        let (a, r) = p;
        let mut j = Matrix4::zeros();
        for k in 0..4 {
            let (mut ap, mut am) = (*a, *a);
            ap[k] += h;
            am[k] -= h;
            let d = match (self.frame.psi(&ap), self.frame.psi(&am)) {
                (Ok(p), Ok(m)) => p.difference(&m) / (2.0 * h),
                (Err(e), _) | (_, Err(e)) => {
                    self.failure = Some(e);
                    return Err(Stop::NotEvaluable);
                }
            };
            j.set_column(k, &d);
        }
        j.lu().solve(r).ok_or(Stop::Singular)
    }

    fn trial(&mut self, p: &Self::Point, step: &Vector4<f64>, lambda: f64) -> Trial<Self::Point> {
        let trial = p.0 - lambda * step;
        match self.frame.psi(&trial) {
            Ok(t) => Trial::Point((trial, t.difference(self.q))),
            Err(_) => Trial::NotEvaluable,
        }
    }

    fn accept(&self, current: &Self::Point, trial: &Self::Point) -> bool {
        trial.1.norm() < current.1.norm() || trial.1.amax() <= self.tol
    }
}

/// `E(a)`: second-kind coordinates of the Engel group to its canonical ones.
fn engel_from_second_kind(a: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(
        a[0],
        a[1],
        a[2] + a[0] * a[1] / 2.0,
        a[3] + a[0] * a[2] + a[0] * a[0] * a[1] / 2.0 + a[1].powi(3) / 6.0,
    )
}

/// A chart at a goal pose, of either kind.
#[derive(Debug, Clone, PartialEq)]
pub enum EngelChart {
    /// The paper's linear chart.
    Paper {
        /// The robot.
        robot: TrailerRobot,
        /// The centre `q₁`.
        q1: TrailerPose,
    },
    /// The corrected privileged chart.
    Privileged(Box<PrivilegedFrame>),
    /// Second-kind coordinates (Newton).
    SecondKind(SecondKindFrame),
}

impl EngelChart {
    /// The chart of kind `coords` centred at `q₁`.
    ///
    /// # Errors
    /// [`TrailerError::SingularFrame`] where `l_t + l_r cos φ₁ = 0`.
    pub fn new(
        robot: &TrailerRobot,
        q1: &TrailerPose,
        coords: Coords,
    ) -> Result<Self, TrailerError> {
        q1.validate()?;
        match coords {
            Coords::Paper => {
                robot.frame_denominator(q1.phi)?;
                Ok(Self::Paper {
                    robot: *robot,
                    q1: *q1,
                })
            }
            Coords::Privileged => Ok(Self::Privileged(Box::new(PrivilegedFrame::new(robot, q1)?))),
            Coords::SecondKind => Ok(Self::SecondKind(SecondKindFrame::new(robot, q1)?)),
        }
    }

    /// Map a pose to Engel coordinates.
    ///
    /// # Errors
    /// Non-finite pose.
    pub fn to_engel(&self, q: &TrailerPose) -> Result<Vector4<f64>, TrailerError> {
        q.validate()?;
        match self {
            Self::Paper { robot, q1 } => robot.frame_solve(q1, &q.difference(q1)),
            Self::Privileged(p) => Ok(p.to_engel(q)),
            Self::SecondKind(p) => p.to_engel(q),
        }
    }

    /// Map Engel coordinates back to a pose.
    ///
    /// # Errors
    /// Non-finite input.
    pub fn from_engel(&self, qt: &Vector4<f64>) -> Result<TrailerPose, TrailerError> {
        check_vec(qt)?;
        match self {
            Self::Paper { robot, q1 } => paper_coordinates_inverse(robot, qt, q1),
            Self::Privileged(p) => Ok(p.from_engel(qt)),
            Self::SecondKind(p) => p.from_engel(qt),
        }
    }

    /// Trailer controls for Engel controls (identity for the paper's chart,
    /// `R(β)` for the privileged one).
    pub fn trailer_controls(&self, u_hat: (f64, f64)) -> (f64, f64) {
        match self {
            Self::Paper { .. } => u_hat,
            Self::Privileged(p) => p.trailer_controls(u_hat),
            Self::SecondKind(p) => p.trailer_controls(u_hat),
        }
    }
}

/// The Engel end point of a query `(q₀, q₁)`: the chart at the goal `q₁`
/// applied to the start, `q̃₁ = chart_{q₁}(q₀)`.
///
/// The nilpotent problem is then `0 → q̃₁` on the Engel group; if `w(t)`,
/// `t ∈ [0, T]`, is its optimal control, the trailer is driven from `q₀`
/// by `u(t) = −R(β) w(T − t)` (time reversal, see
/// [`crate::control::Reversed`], and [`EngelChart::trailer_controls`]).
///
/// # Errors
/// As [`EngelChart::new`].
pub fn engel_end_point(
    robot: &TrailerRobot,
    q0: &TrailerPose,
    q1: &TrailerPose,
    coords: Coords,
) -> Result<Vector4<f64>, TrailerError> {
    EngelChart::new(robot, q1, coords)?.to_engel(q0)
}

/// Trailer controls for a query from Engel controls: if `w(t)`,
/// `t ∈ [t₀, t₁]`, steers the Engel system from `0` to the chart image
/// `q̃₁` of the start `q₀`, then `u(t) = chart.trailer_controls(−w(t₀ + t₁ − t))`
/// drives the trailer from `q₀` towards the chart's centre `q₁` (time
/// reversal, then `u = R(β)û`).
#[derive(Debug, Clone)]
pub struct QueryControls<'a, C> {
    chart: &'a EngelChart,
    reversed: crate::control::Reversed<C>,
}

impl<'a, C: ControlLaw> QueryControls<'a, C> {
    /// Wrap the Engel control `engel` for `chart`.
    pub fn new(chart: &'a EngelChart, engel: C) -> Self {
        Self {
            chart,
            reversed: crate::control::Reversed(engel),
        }
    }
}

impl<C: ControlLaw> ControlLaw for QueryControls<'_, C> {
    fn segments(&self) -> usize {
        self.reversed.segments()
    }
    fn segment(&self, k: usize) -> (f64, f64) {
        self.reversed.segment(k)
    }
    fn control(&self, k: usize, t: f64) -> (f64, f64) {
        self.chart.trailer_controls(self.reversed.control(k, t))
    }
}

/// The Engel dilation `δ_ε(x, y, z, v) = (εx, εy, ε²z, ε³v)`.
pub fn engel_dilation(eps: f64, q: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(
        eps * q[0],
        eps * q[1],
        eps * eps * q[2],
        eps * eps * eps * q[3],
    )
}

/// Integrate the Engel system `ẋ = u₁, ẏ = u₂, ż = (x u₂ − y u₁)/2,
/// v̇ = (x² + y²) u₂ / 2` from `start` under `controls` (Dormand–Prince 5(4)
/// at tolerance `tol`).
///
/// A minimal reference flow for the approximation-order tests of this
/// crate; geodesics in closed form belong to the `hitch-engel` crate.
///
/// # Errors
/// Non-finite controls, an invalid tolerance, an integration failure.
pub fn integrate_engel<C: ControlLaw + ?Sized>(
    controls: &C,
    start: &Vector4<f64>,
    tol: f64,
) -> Result<Vector4<f64>, TrailerError> {
    check_vec(start)?;
    if !(tol.is_finite() && tol > 0.0) {
        return Err(TrailerError::InvalidInput {
            name: "tol",
            value: tol,
            reason: "a tolerance must be finite and > 0",
        });
    }
    let o = OdeOptions {
        rtol: tol,
        atol: tol,
        max_steps: crate::prec::SIM_MAX_STEPS,
    };
    let mut y = [start[0], start[1], start[2], start[3]];
    let mut w = Work::new(4);
    let mut st = OdeStats::default();
    let mut h = 0.0;
    for k in 0..controls.segments() {
        let (a, b) = controls.segment(k);
        let mut f = |t: f64, q: &[f64], dq: &mut [f64]| {
            let (u1, u2) = controls.control(k, t);
            if !(u1.is_finite() && u2.is_finite()) {
                return Err(TrailerError::NonFiniteControl { t, u1, u2 });
            }
            dq[0] = u1;
            dq[1] = u2;
            dq[2] = 0.5 * (q[0] * u2 - q[1] * u1);
            dq[3] = 0.5 * (q[0] * q[0] + q[1] * q[1]) * u2;
            Ok(())
        };
        integrate(
            &mut f,
            a,
            b,
            &mut y,
            &mut h,
            &o,
            &mut w,
            None::<&mut Dense>,
            &mut st,
            |_, _| Ok(false),
        )?;
    }
    Ok(Vector4::new(y[0], y[1], y[2], y[3]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed forms of `docs/math/trailer.md#the-corrected-privileged-chart` when c = 0.
    #[test]
    fn polynomial_map_matches_closed_forms_when_c_is_zero() {
        let l = Vector4::new(0.3, -0.2, 0.15, 0.07);
        let (l1, l2, l3, l4) = (l[0], l[1], l[2], l[3]);
        // l_r = 0.
        let lt = 2.0;
        let phi1: f64 = 0.8;
        let r = TrailerRobot::new(0.0, lt).unwrap();
        let p = PrivilegedFrame::new(&r, &TrailerPose::new(0.4, -1.0, 0.7, phi1)).unwrap();
        let got = p.polynomial(&l);
        let v = l4
            + l1 * l1 * l2 / 2.0
            + l2.powi(3) / 6.0
            + l1 * l3 * phi1.cos().powi(2)
            + l1 * l1 * (2.0 * phi1).sin() / 4.0
            + l1.powi(3) * (phi1.sin() - (3.0 * phi1).sin()) / (12.0 * lt);
        assert!((got[2] - (l3 + l1 * l2 / 2.0)).abs() < 1e-14);
        assert!((got[3] - v).abs() < 1e-14, "{} vs {v}", got[3]);
        assert!(p.consistency_residual() < 1e-13);
        // φ1 = 0.
        let (lr, lt) = (1.3, 2.0);
        let r = TrailerRobot::new(lr, lt).unwrap();
        let p = PrivilegedFrame::new(&r, &TrailerPose::new(0.0, 0.0, -0.4, 0.0)).unwrap();
        let got = p.polynomial(&l);
        let v = l4 + l1 * l1 * l2 / 2.0 + l1 * l3 + l2.powi(3) * (lr * lr + lr * lt + 1.0) / 6.0;
        assert!((got[3] - v).abs() < 1e-14, "{} vs {v}", got[3]);
    }

    #[test]
    fn charts_invert() {
        let r = TrailerRobot::new(1.0, 2.5).unwrap();
        let q1 = TrailerPose::new(1.0, 2.0, 0.3, -0.9);
        let q = TrailerPose::new(1.2, 1.7, 0.5, -0.4);
        for coords in [Coords::Paper, Coords::Privileged, Coords::SecondKind] {
            let ch = EngelChart::new(&r, &q1, coords).unwrap();
            let back = ch.from_engel(&ch.to_engel(&q).unwrap()).unwrap();
            assert!(back.distance(&q) < 1e-13, "{coords:?}");
        }
    }
}
