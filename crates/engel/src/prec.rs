//! Precision policy: the accuracy promises of the solver, which every
//! accepted answer satisfies. (The branch thresholds of the exponential
//! map and the other internal tolerances live here too, crate-private, in
//! one searchable place.)

/// Closed forms in C1/C2/C3 are used when σt is at least this (below it the
/// Taylor series is used; the closed forms lose ≈ ε/(σt)³ in v).
pub(crate) const CLOSED_FORM_MIN_SIGMA_T: f64 = 0.3;

/// Closed forms in C2 are used when the modulus is at least this (below it
/// the C2 formulas cancel like ε/k⁴, `docs/math/engel.md#short-arcs`).
pub(crate) const CLOSED_FORM_MIN_K_ROT: f64 = 0.3;

/// Closed forms in C2 also need σt at least this.
pub(crate) const CLOSED_FORM_MIN_SIGMA_T_ROT: f64 = 0.6;

/// The C6 closed form is used when |ct| is at least this.
pub(crate) const CLOSED_FORM_MIN_CT: f64 = 1.0;

/// Order of the Taylor series branch.
pub(crate) const TAYLOR_ORDER: usize = 24;

/// Sub-step bound max|c|·h of the series branch.
pub(crate) const TAYLOR_MAX_CH: f64 = 1.2;

/// Sub-step bound σ·h of the series branch (the complex singularities of the
/// pendulum are at distance ≥ π/(2σ)).
pub(crate) const TAYLOR_MAX_SIGMA_H: f64 = 0.25;

/// The series branch refuses arcs that need more sub-steps than this.
pub(crate) const TAYLOR_MAX_STEPS: f64 = 1e5;

/// The solver's cap on the series sub-steps of one evaluation.
pub(crate) const TAYLOR_SOLVER_MAX_STEPS: f64 = 64.0;

/// Floor of m_c where m-derivatives are taken on the separatrix.
pub(crate) const MC_FLOOR: f64 = 1e-290;

/// The solver accepts a candidate whose scaled residual
/// max_i |Exp(λ, ℓ)_i − q_i| / N(q)^{w_i} is at most this.
pub const SOLVE_RESIDUAL: f64 = 1e-10;

/// The solver accepts a length only when the relative length correction
/// |δT|/T of a Newton step at the accepted point (row-weighted, as in the
/// blow-up near the abnormal lines) is at most this: a residual alone does
/// not pin the length where Exp is ill-conditioned.
pub const LENGTH_CONVERGED: f64 = 1e-11;

/// Relative slack on t ≤ t_cut(λ) when accepting a candidate.
pub const CUT_SLACK: f64 = 1e-9;

/// Scaled coordinates |x|/N(q) or |z|/N(q)² below this are treated as 0 when
/// looking for Maxwell partners (ε₂ at x = 0, ε₁ at z = 0).
pub const MAXWELL_ZERO: f64 = 1e-9;

/// Two geodesics are the same when their normalized covectors differ by
/// less than this.
pub(crate) const SAME_COVECTOR: f64 = 1e-6;
