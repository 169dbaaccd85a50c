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
//!   rotated frame (closed-form flows, inverted by a continuation from
//!   `q₁`); also `O(ε^{wᵢ+1})`, defined only on a domain about `q₁`
//!   ([`TrailerError::OutsideChart`] beyond), slower. An independent check
//!   of the closed-form chart.
//!
//! Angle differences `θ − θ₁`, `φ − φ₁` are wrapped to `(−π, π]` before a
//! chart is applied.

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
    /// Second-kind coordinates of the rotated frame, inverted by a
    /// continuation from the goal (`docs/math/trailer.md#the-second-kind-chart`);
    /// defined on a domain about the goal, slower, kept as an independent
    /// check of [`Coords::Privileged`].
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
/// `Y₁`-flow first), and mapped to the Engel group by the same product of
/// flows there: `q̃ = E(a) = (a₁, a₂, a₃ + a₁a₂/2, a₄ + a₁a₃ + a₁²a₂/2 +
/// a₂³/6)`. The inverse is explicit: `q = Ψ(E⁻¹(q̃))`.
///
/// `Ψ` is evaluated in closed form: the `(x, y, θ)` part of every field
/// depends on `θ` only (unicycle arcs and translations) and the `φ` part on
/// `φ` only (a scalar Riccati flow, linear in `(cos φ/2, sin φ/2)`). So
/// `Ψ(a) = q` reduces to one scalar equation `G(a₁) = 0` along the fibre of
/// the `(x, y, θ)` part (`docs/math/trailer.md#the-second-kind-chart`).
///
/// **Domain.** `Ψ` is not a global diffeomorphism: it folds
/// (`det DΨ = 0`) and it is not onto (a `Y₄`-flow cannot cross an
/// equilibrium of its `φ` part). The chart is defined as the inverse of
/// `Ψ` near `a = 0` continued along the segment from `q₁` to `q` (in the
/// wrapped differences `q − q₁`): `q` is in the domain exactly when the
/// continuation reaches `q`. Outside, [`SecondKindFrame::to_engel`] returns
/// [`TrailerError::OutsideChart`] with the point where the continuation
/// stops and `det DΨ` there. The domain is open and star-shaped about
/// `q₁`; it shrinks with `l_t`:
///
/// ```
/// use hitch_trailer::coords::SecondKindFrame;
/// use hitch_trailer::{TrailerError, TrailerPose, TrailerRobot};
///
/// let q1 = TrailerPose::new(0.2, -0.3, 0.1, 0.0);
/// let chart = SecondKindFrame::new(&TrailerRobot::new(1.41, 0.5)?, &q1)?;
/// // Near the goal: coordinates a with Ψ(a) = q.
/// let q = TrailerPose::new(0.25, -0.28, 0.05, 0.1);
/// let a = chart.second_kind(&q)?;
/// assert!(chart.from_second_kind(&a)?.distance(&q) < 1e-12);
/// // Farther: outside the domain, with the point where the inverse stops.
/// let far = TrailerPose::new(0.0, 0.0, -0.79, 0.0);
/// match chart.second_kind(&far) {
///     Err(TrailerError::OutsideChart { tau, .. }) => assert!(tau < 1.0),
///     other => panic!("{other:?}"),
/// }
/// # Ok::<(), TrailerError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondKindFrame {
    robot: TrailerRobot,
    /// The centre moved to the origin: `(0, 0, 0, φ₁)`. The solve runs in
    /// this frame, so that the chart is invariant under plane motions by
    /// construction (the fields commute with them) and its rounding does
    /// not grow with the distance of `q₁` from the origin.
    q1: TrailerPose,
    /// The plane motion taking `q₁` to `(0, 0, 0, φ₁)`.
    to_centre: PlaneMotion,
    c: f64,
    beta: f64,
    /// The `φ` parts of `Y₁ … Y₄`.
    g: [PhiField; 4],
}

/// Continuation budget of [`SecondKindFrame::to_engel`]: corrector runs.
const SK_MAX_CORRECTIONS: usize = 400;
/// The continuation gives up (outside the domain) when its step in the
/// segment parameter falls below this.
const SK_MIN_STEP: f64 = 1.0 / (1u64 << 32) as f64;

impl SecondKindFrame {
    /// Build the chart at `q₁`.
    ///
    /// # Errors
    /// [`TrailerError::SingularFrame`] where `l_t + l_r cos φ₁ = 0`.
    pub fn new(robot: &TrailerRobot, q1: &TrailerPose) -> Result<Self, TrailerError> {
        q1.validate()?;
        let c = robot.bracket_c(q1.phi)?;
        let beta = c.atan();
        let (lr, lt) = (robot.l_r(), robot.l_t());
        let (sb, cb) = beta.sin_cos();
        let k = (1.0 + c * c).sqrt();
        let g = [
            PhiField::new(-cb / lt, -sb * lr / lt, -sb),
            PhiField::new(sb / lt, -cb * lr / lt, -cb),
            PhiField::new(0.0, -1.0 / lt, -lr / (lt * lt)),
            PhiField::new(-sb / lt, -k * lr / (lt * lt * lt), -k / (lt * lt)),
        ];
        Ok(Self {
            robot: *robot,
            q1: TrailerPose::new(0.0, 0.0, 0.0, q1.phi),
            to_centre: PlaneMotion::to_origin(q1),
            c,
            beta,
            g,
        })
    }

    /// `Ψ(a)` in the frame of the centre, angles lifted (not wrapped).
    fn psi_centre(&self, a: &Vector4<f64>) -> [f64; 4] {
        let (sb, cb) = self.beta.sin_cos();
        let (px, py, th) = arcs(sb, cb, a[0], a[1]);
        let (st, ct) = th.sin_cos();
        let fwd = sb * a[3];
        let x = px + a[2] * st + fwd * ct;
        let y = py - a[2] * ct + fwd * st;
        let mut phi = self.q1.phi;
        for (g, t) in self.g.iter().zip(a.iter()) {
            phi = g.flow(*t, phi);
        }
        [x, y, th, phi]
    }

    /// `Ψ(a)`: the pose with second-kind coordinates `a`.
    ///
    /// # Errors
    /// Non-finite `a`.
    pub fn from_second_kind(&self, a: &Vector4<f64>) -> Result<TrailerPose, TrailerError> {
        check_vec(a)?;
        let q = self.psi_centre(a);
        Ok(self
            .to_centre
            .inverse()
            .apply(&TrailerPose::new(q[0], q[1], q[2], q[3])))
    }

    /// `det DΨ(a)` (central differences of the closed-form `Ψ`, step
    /// `1e-6`): zero on the fold of the chart. At `a = 0` it is
    /// `det [Y₁ Y₂ Y₃ Y₄](q₁) ≠ 0`.
    pub fn jacobian_determinant(&self, a: &Vector4<f64>) -> f64 {
        let h = 1e-6;
        let mut j = Matrix4::zeros();
        for k in 0..4 {
            let (mut ap, mut am) = (*a, *a);
            ap[k] += h;
            am[k] -= h;
            let (p, m) = (self.psi_centre(&ap), self.psi_centre(&am));
            for i in 0..4 {
                j[(i, k)] = (p[i] - m[i]) / (2.0 * h);
            }
        }
        j.determinant()
    }

    /// The second-kind coordinates `a` of `q` (`Ψ(a) = q`), by the
    /// continuation described at [`SecondKindFrame`].
    ///
    /// # Errors
    /// [`TrailerError::OutsideChart`] outside the chart's domain;
    /// [`TrailerError::NonFinitePose`].
    pub fn second_kind(&self, q: &TrailerPose) -> Result<Vector4<f64>, TrailerError> {
        q.validate()?;
        let d = self.to_centre.apply(q).difference(&self.q1);
        let scale = 1.0 + d.amax();
        let tol = 1e-15 * scale;
        // Residuals below this are the rounding of the flows.
        let floor = 1e-12 * scale;
        let (sb, cb) = self.beta.sin_cos();
        let fibre = |tau: f64| Fibre {
            sb,
            cb,
            g: &self.g,
            phi1: self.q1.phi,
            p: [tau * d[0], tau * d[1]],
            theta: tau * d[2],
            phi: self.q1.phi + tau * d[3],
        };
        // det of the fibre's Jacobian: a constant multiple of det DΨ.
        let det0 = fibre(0.0).jacobian([0.0, 0.0]).1;
        let sigma = det0.signum();
        // The branch (τ, u(τ)), u = (a₁, a₄), its last slope du/dτ, and the
        // step in τ.
        let (mut tau, mut u, mut du, mut step) = (0.0f64, [0.0f64; 2], [0.0f64; 2], 1.0f64);
        let mut last = [0.0; 4];
        for _ in 0..SK_MAX_CORRECTIONS {
            if tau >= 1.0 {
                break;
            }
            let tn = (tau + step).min(1.0);
            let f = fibre(tn);
            // Newton corrector from the predictor, keeping the sign of the
            // Jacobian (the same sheet of Ψ) and contracting.
            let mut x = [u[0] + du[0] * (tn - tau), u[1] + du[1] * (tn - tau)];
            let mut prev = f64::INFINITY;
            let mut found = None;
            // The best point so far: at the rounding floor of the residual
            // (amplified by DΨ) the steps stop contracting.
            let mut best: Option<(f64, [f64; 2], [f64; 4])> = None;
            let mut last_floor = 0.0;
            // Set when the corrector reaches the other sheet (det DΨ of the
            // other sign): then nothing of this run is accepted.
            let mut crossed = false;
            for _ in 0..12 {
                let (r, a) = f.residual(x);
                let size = r[0].abs().max(r[1].abs());
                if size <= tol {
                    found = Some((x, a));
                    break;
                }
                let (j, det) = f.jacobian(x);
                // The rounding floor of the residual: that of the flows,
                // amplified by their derivatives.
                let floor = floor * (1.0 + j.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())));
                last_floor = floor;
                if let Some((bs, bx, ba)) = best
                    && size >= bs
                {
                    found = (bs <= floor).then_some((bx, ba));
                    break;
                }
                if sigma * det <= 0.0 || det.is_nan() {
                    crossed = true;
                    break;
                }
                best = Some((size, x, a));
                let dx = [
                    (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                    (-j[1][0] * r[0] + j[0][0] * r[1]) / det,
                ];
                let len = dx[0].abs().max(dx[1].abs());
                let here = x;
                x = [x[0] - dx[0], x[1] - dx[1]];
                if len <= 1e-13 * (1.0 + x[0].abs().max(x[1].abs())) {
                    found = Some((x, f.residual(x).1));
                    break;
                }
                if len > 0.5 * prev || len.is_nan() {
                    found = (size <= floor).then_some((here, a));
                    break;
                }
                prev = len;
            }
            // Out of iterations (linear convergence where DΨ is large):
            // accept at the rounding floor.
            if found.is_none()
                && !crossed
                && let Some((bs, bx, ba)) = best
                && bs <= last_floor
                && prev.is_finite()
            {
                found = Some((bx, ba));
            }
            match found {
                Some((x, a)) => {
                    du = [(x[0] - u[0]) / (tn - tau), (x[1] - u[1]) / (tn - tau)];
                    (tau, u, last) = (tn, x, a);
                    step = (2.0 * step).min(1.0);
                }
                None => {
                    step /= 2.0;
                    if step < SK_MIN_STEP {
                        break;
                    }
                }
            }
        }
        if tau < 1.0 {
            let det_ratio = fibre(tau).jacobian(u).1 / det0;
            let reason = if det_ratio.abs() <= 1e-2 {
                "det DPsi -> 0: a fold of Psi"
            } else if last.iter().any(|x| x.abs() > 10.0) {
                "the preimage runs off (|a| > 10)"
            } else {
                "the corrector fails beyond (ill-conditioned)"
            };
            return Err(TrailerError::OutsideChart {
                tau,
                det_ratio,
                reason,
            });
        }
        let a = Vector4::from(last);
        // Certificate of the answer: Ψ(a) reproduces q to the corrector's
        // rounding floor (that of the flows amplified by DΨ), or a Newton
        // step there is at the rounding level of a.
        let f = fibre(1.0);
        let (r, _) = f.residual(u);
        let (j, det) = f.jacobian(u);
        let newton = ((j[1][1] * r[0] - j[0][1] * r[1]) / det)
            .abs()
            .max(((-j[1][0] * r[0] + j[0][0] * r[1]) / det).abs());
        let back = self.psi_centre(&a);
        let target = [d[0], d[1], d[2], self.q1.phi + d[3]];
        let err = (0..4).fold(0.0f64, |e, i| e.max((back[i] - target[i]).abs()));
        let amplified = floor * (1.0 + j.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())));
        let converged = err <= amplified || newton <= 1e-11 * (1.0 + a.amax());
        if !converged || err.is_nan() || err > 1e3 * amplified {
            return Err(TrailerError::OutsideChart {
                tau,
                det_ratio: f.jacobian(u).1 / det0,
                reason: "no converged preimage (ill-conditioned)",
            });
        }
        Ok(a)
    }

    /// Map a pose to Engel coordinates: `E(a)` with `a` from
    /// [`SecondKindFrame::second_kind`].
    ///
    /// # Errors
    /// [`TrailerError::OutsideChart`] outside the chart's domain (with the
    /// certificate); [`TrailerError::NonFinitePose`].
    pub fn to_engel(&self, q: &TrailerPose) -> Result<Vector4<f64>, TrailerError> {
        Ok(engel_from_second_kind(&self.second_kind(q)?))
    }

    /// Map Engel coordinates back to a pose (explicit: `Ψ(E⁻¹(q̃))`).
    ///
    /// # Errors
    /// Non-finite input.
    pub fn from_engel(&self, qt: &Vector4<f64>) -> Result<TrailerPose, TrailerError> {
        check_vec(qt)?;
        let (a1, a2) = (qt[0], qt[1]);
        let a3 = qt[2] - a1 * a2 / 2.0;
        let a4 = qt[3] - a1 * a3 - a1 * a1 * a2 / 2.0 - a2 * a2 * a2 / 6.0;
        self.from_second_kind(&Vector4::new(a1, a2, a3, a4))
    }

    /// Trailer controls for Engel controls, `u = R(β) û` (as
    /// [`PrivilegedFrame::trailer_controls`]).
    pub fn trailer_controls(&self, u_hat: (f64, f64)) -> (f64, f64) {
        let (s, c) = self.beta.sin_cos();
        (c * u_hat.0 - s * u_hat.1, s * u_hat.0 + c * u_hat.1)
    }
}

/// `g(φ) = A sin φ + B cos φ + C`: the `φ` part of a field `Y_i`. With
/// `χ = φ/2` and `z = (cos χ, sin χ)` the flow `φ' = t g(φ)` is the linear
/// flow `z' = t N z`, `N = ½[[−A, B − C], [B + C, A]]` (traceless,
/// `N² = μ I`, `μ = (A² + B² − C²)/4`), read off as an angle.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PhiField {
    a: f64,
    b: f64,
    c: f64,
    /// `μ = (A² + B² − C²)/4`: equilibria exist iff `μ ≥ 0`.
    mu: f64,
}

fn cross(p: [f64; 2], q: [f64; 2]) -> f64 {
    p[0] * q[1] - p[1] * q[0]
}

fn dot(p: [f64; 2], q: [f64; 2]) -> f64 {
    p[0] * q[0] + p[1] * q[1]
}

fn half_angle(phi: f64) -> [f64; 2] {
    let (s, c) = (phi / 2.0).sin_cos();
    [c, s]
}

impl PhiField {
    fn new(a: f64, b: f64, c: f64) -> Self {
        let rho = a.hypot(b);
        Self {
            a,
            b,
            c,
            mu: 0.25 * (rho - c.abs()) * (rho + c.abs()),
        }
    }

    fn n(&self, z: [f64; 2]) -> [f64; 2] {
        [
            0.5 * (-self.a * z[0] + (self.b - self.c) * z[1]),
            0.5 * ((self.b + self.c) * z[0] + self.a * z[1]),
        ]
    }

    /// `π/ω`, the time of one turn of `φ` when `g` has no zero (`μ < 0`,
    /// `ω = √−μ`).
    fn period(&self) -> f64 {
        std::f64::consts::PI / (-self.mu).sqrt()
    }

    /// The time-`t` flow of `φ' = g(φ)` from `phi` (lifted: `φ` is not
    /// wrapped).
    fn flow(&self, t: f64, phi: f64) -> f64 {
        if t == 0.0 || !t.is_finite() {
            return if t == 0.0 { phi } else { f64::NAN };
        }
        let z0 = half_angle(phi);
        if self.mu >= 0.0 {
            // exp(tN) = cosh(rt) (I + tanh(rt)/r N): one sweep of less than
            // a half-turn of z (φ stays between two equilibria).
            let r = self.mu.sqrt();
            let x = r * t;
            let th = if x.abs() < 1e-8 { t } else { x.tanh() / r };
            let nz = self.n(z0);
            let z = [z0[0] + th * nz[0], z0[1] + th * nz[1]];
            return phi + 2.0 * cross(z0, z).atan2(dot(z0, z));
        }
        // Whole turns of φ first (each of period π/ω), then at most two
        // sub-steps with ω|Δt| ≤ π/2, each a sweep of less than a half-turn.
        let w = (-self.mu).sqrt();
        let period = self.period();
        let turns = (t / period).trunc();
        let rest = t - turns * period;
        let mut phi = phi + turns * self.c.signum() * 2.0 * std::f64::consts::PI;
        let dt = rest / 2.0;
        let (c, sh) = ((w * dt).cos(), (w * dt).sin() / w);
        let mut z = half_angle(phi);
        for _ in 0..2 {
            let nz = self.n(z);
            let zn = [c * z[0] + sh * nz[0], c * z[1] + sh * nz[1]];
            phi += 2.0 * cross(z, zn).atan2(dot(z, zn));
            let norm = zn[0].hypot(zn[1]);
            z = [zn[0] / norm, zn[1] / norm];
        }
        phi
    }
}

/// `sin u / u`.
fn sinc(u: f64) -> f64 {
    if u.abs() < 1e-4 {
        1.0 - u * u / 6.0
    } else {
        u.sin() / u
    }
}

/// The end of a unicycle arc from the origin with speed `v` and turning rate
/// `w` for time `t`: `(x, y, θ)`.
fn arc(v: f64, w: f64, t: f64) -> [f64; 3] {
    let u = w * t;
    // (1 − cos u)/u = sin(u/2) · sinc(u/2).
    [v * t * sinc(u), v * t * (u / 2.0).sin() * sinc(u / 2.0), u]
}

/// The `(x, y, θ)` part of `exp(a₂Y₂) ∘ exp(a₁Y₁)` from the origin: the
/// arc of `Y₁` (speed `cos β`, rate `sin β`), then that of `Y₂` (speed
/// `−sin β`, rate `cos β`).
fn arcs(sb: f64, cb: f64, a1: f64, a2: f64) -> (f64, f64, f64) {
    let p1 = arc(cb, sb, a1);
    let p2 = arc(-sb, cb, a2);
    let (s1, c1) = p1[2].sin_cos();
    (
        p1[0] + c1 * p2[0] - s1 * p2[1],
        p1[1] + s1 * p2[0] + c1 * p2[1],
        p1[2] + p2[2],
    )
}

/// The fibre of the `(x, y, θ)` part of `Ψ` over a target `(x, y, θ, φ)`
/// (centre frame, angles lifted), parametrized by `s = a₁`:
/// `a₂ = (θ − s sin β)/cos β`; the remaining displacement `d = (x, y) −
/// p₁₂(s)` gives `a₃ = d·(sin θ, −cos θ)` and `f(s) = d·(cos θ, sin θ)`;
/// the preimages of the target are the zeros `(s, a₄)` of the residual
/// `(f(s) − sin β · a₄, φ(s, a₄) − φ)`, two equations in two unknowns.
struct Fibre<'a> {
    sb: f64,
    cb: f64,
    g: &'a [PhiField; 4],
    phi1: f64,
    p: [f64; 2],
    theta: f64,
    phi: f64,
}

impl Fibre<'_> {
    /// The residual `(f(s) − sin β · a₄, φ(s, a₄) − φ)` at `u = (s, a₄)`,
    /// and `a`.
    fn residual(&self, u: [f64; 2]) -> ([f64; 2], [f64; 4]) {
        let (sb, cb) = (self.sb, self.cb);
        let (s, a4) = (u[0], u[1]);
        let a2 = (self.theta - s * sb) / cb;
        let (px, py, _) = arcs(sb, cb, s, a2);
        let (st, ct) = self.theta.sin_cos();
        let (dx, dy) = (self.p[0] - px, self.p[1] - py);
        let a3 = dx * st - dy * ct;
        let f = dx * ct + dy * st;
        let mut phi = self.phi1;
        for (g, t) in self.g.iter().zip([s, a2, a3, a4]) {
            phi = g.flow(t, phi);
        }
        ([f - sb * a4, phi - self.phi], [s, a2, a3, a4])
    }

    /// The Jacobian of [`Fibre::residual`] in `u` (central differences)
    /// and its determinant (a nonzero multiple of `det DΨ`).
    fn jacobian(&self, u: [f64; 2]) -> ([[f64; 2]; 2], f64) {
        let mut j = [[0.0; 2]; 2];
        for k in 0..2 {
            let h = 1e-7 * (1.0 + u[k].abs());
            let (mut up, mut um) = (u, u);
            up[k] += h;
            um[k] -= h;
            let (rp, rm) = (self.residual(up).0, self.residual(um).0);
            for i in 0..2 {
                j[i][k] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        (j, j[0][0] * j[1][1] - j[0][1] * j[1][0])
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
    /// Second-kind coordinates (closed-form flows, continuation).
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
    /// Non-finite pose; [`TrailerError::OutsideChart`] outside the domain
    /// of the second-kind chart.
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
        deadline: hitch_core::Deadline::none(),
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

#[cfg(test)]
mod second_kind_tests {
    use super::*;
    use hitch_core::Rng;

    /// `exp(t Y_i)(q)` by the simulator's integrator (tolerance 1e-14): the
    /// independent reference for the closed-form flows.
    fn integrated_flow(fr: &SecondKindFrame, i: usize, t: f64, q: [f64; 4]) -> [f64; 4] {
        let r = &fr.robot;
        let (sb, cb) = fr.beta.sin_cos();
        let field = |q: &TrailerPose| match i {
            0 => cb * r.x1(q) + sb * r.x2(q),
            1 => -sb * r.x1(q) + cb * r.x2(q),
            2 => r.x3(q),
            _ => (1.0 + fr.c * fr.c).sqrt() * r.x4(q) + sb * r.x1(q),
        };
        let o = OdeOptions {
            rtol: 1e-14,
            atol: 1e-15,
            max_steps: 100_000,
            deadline: hitch_core::Deadline::none(),
        };
        let mut y = q;
        let (mut w, mut st, mut h) = (Work::new(4), OdeStats::default(), 0.0);
        let mut f = |_t: f64, q: &[f64], dq: &mut [f64]| {
            let v = t * field(&TrailerPose::new(q[0], q[1], q[2], q[3]));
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
        )
        .unwrap();
        y
    }

    /// `φ₁ ∈ [−φ, φ]`.
    fn random_frame(rng: &mut Rng, phi: f64) -> SecondKindFrame {
        let r = TrailerRobot::new(rng.uniform(0.0, 2.0), rng.uniform(0.5, 3.0)).unwrap();
        loop {
            let q1 = TrailerPose::new(0.2, -0.3, 0.1, rng.uniform(-phi, phi));
            if let Ok(f) = SecondKindFrame::new(&r, &q1) {
                return f;
            }
        }
    }

    /// The closed-form `Ψ` (arcs and Riccati flows) against the integrated
    /// flows of `Y₁ … Y₄`, with flow times up to 4 (several turns of `φ`
    /// for the rotating fields, and sweeps towards equilibria).
    #[test]
    fn closed_form_psi_matches_integrated_flows() {
        let mut rng = Rng(7);
        for _ in 0..200 {
            let fr = random_frame(&mut rng, 2.0);
            let a = Vector4::from_fn(|_, _| rng.uniform(-4.0, 4.0));
            let mut q = fr.q1.to_array();
            for i in 0..4 {
                q = integrated_flow(&fr, i, a[i], q);
            }
            let got = fr.psi_centre(&a);
            let err = (0..4).fold(0.0f64, |e, i| e.max((got[i] - q[i]).abs()));
            assert!(err < 1e-11, "a = {a:?}: {got:?} vs {q:?}");
        }
    }

    /// The closed-form scalar flows are flows: `φ(t₁ + t₂) = φ(t₁)` moved
    /// on by `t₂`, also across whole turns and towards equilibria.
    #[test]
    fn scalar_flows_have_the_group_property() {
        let mut rng = Rng(8);
        for _ in 0..200 {
            let fr = random_frame(&mut rng, 2.0);
            for g in &fr.g {
                let phi = rng.uniform(-3.0, 3.0);
                // Moderate times: backwards from near an equilibrium the
                // flow expands like e^{2√μ t}.
                let span = 3.0 / (1.0 + g.mu.max(0.0).sqrt());
                let (t1, t2) = (rng.uniform(-span, span), rng.uniform(-span, span));
                let a = g.flow(t2, g.flow(t1, phi));
                let b = g.flow(t1 + t2, phi);
                assert!((a - b).abs() < 1e-9, "{g:?}: {a} vs {b}");
            }
        }
    }

    /// The determinant of the fibre's 2 × 2 Jacobian (what the chart's
    /// certificate reports) is a constant multiple of `det DΨ`.
    #[test]
    fn fibre_determinant_is_proportional_to_det_dpsi() {
        let mut rng = Rng(10);
        for _ in 0..50 {
            let fr = random_frame(&mut rng, 1.0);
            let (sb, cb) = fr.beta.sin_cos();
            let fibre = |a: &Vector4<f64>| {
                let q = fr.psi_centre(a);
                Fibre {
                    sb,
                    cb,
                    g: &fr.g,
                    phi1: fr.q1.phi,
                    p: [q[0], q[1]],
                    theta: q[2],
                    phi: q[3],
                }
            };
            let z = Vector4::zeros();
            let d0 = fibre(&z).jacobian([0.0, 0.0]).1 / fr.jacobian_determinant(&z);
            let a = Vector4::from_fn(|_, _| rng.uniform(-0.5, 0.5));
            let d = fibre(&a).jacobian([a[0], a[3]]).1 / fr.jacobian_determinant(&a);
            assert!((d / d0 - 1.0).abs() < 1e-5, "{d} vs {d0}");
        }
    }

    /// The continuation's answer solves `Ψ(a) = q` and varies continuously:
    /// near the centre it is the Newton solution of the linear system.
    #[test]
    fn second_kind_solves_near_the_centre() {
        let mut rng = Rng(9);
        for _ in 0..100 {
            let fr = random_frame(&mut rng, 1.0);
            let a = Vector4::from_fn(|_, _| rng.uniform(-0.1, 0.1));
            let q = fr.from_second_kind(&a).unwrap();
            let q1w = fr.to_centre.inverse().apply(&fr.q1);
            let got = SecondKindFrame::new(&fr.robot, &q1w)
                .unwrap()
                .second_kind(&q)
                .unwrap();
            assert!((got - a).amax() < 1e-12, "{a:?} vs {got:?}");
        }
    }
}
