//! # hitch-planner: parking and reparking of a robot with a trailer
//!
//! The planner of the seed paper (A. A. Ardentov, *Controlling of a mobile
//! robot with a trailer and its nilpotent approximation*, RCD 2016, §4–5) —
//! Bellaïche's algorithm with the optimal geodesics of the nilpotent
//! sub-Riemannian problem on the Engel group — reproduced as published, run
//! also with the corrected nilpotent coordinates (digest `engel.md` §11),
//! and refined to **exact steering** of the true system.
//!
//! Non-goals: obstacles other than the joint limit `|φ| ≤ φ_max`; a
//! certificate of global optimality (the extremals of [`optimal`] are
//! candidates).
//!
//! ## The system and the problem
//!
//! `q̇ = u₁X₁(q) + u₂X₂(q)`, `q = (x, y, θ, φ)`,
//! `X₁ = (cos θ, sin θ, 0, −sin φ/l_t)`, `X₂ = (0, 0, 1, −l_r cos φ/l_t − 1)`
//! ([`hitch_trailer`]); steer `q₀ → q₁` with small cost
//! `∫√(u₁² + u₂²) dt` (or `∫√(u₁² + α²u₂²) dt`). The end error is
//! `ε = |q̂₁ − q₁|`, the max-norm over `(x, y, θ, φ)` with `θ, φ` compared
//! mod 2π ([`piece::pose_error`]).
//!
//! ## Algorithms
//!
//! 1. **Nilpotent step** ([`step::nilpotent_step`], paper §4): the chart at
//!    the goal maps the start to the Engel end point
//!    `q̃₁ = chart_{q₁}(q₀)` ([`hitch_trailer::coords::Coords::Paper`]: the
//!    paper's `Γ(q₁)⁻¹(q − q₁)`; `Privileged`: the corrected chart); the
//!    optimal Engel geodesic `0 → q̃₁` ([`hitch_engel::solve_all`]) is
//!    reversed in time and sign and rotated by the chart's `β`:
//!    `u(t) = −R(β)w(T − t)`, and applied to the true system from `q₀`.
//!    Cost `T` (unit speed).
//! 2. **Reparking** ([`repark`], §5.1): for `x = y = θ = 0` at both ends the
//!    Engel end point is `(0, 0, 0, v₁)`, `v₁ = l_t³(φ₁−φ₀)/(l_t + l_r cos φ₁)`,
//!    reached by the figure-eight family (cont1)–(cont2),
//!    `σ = ∛(8E(k₀)/(3v₁))`, `t_cut = 4K(k₀)/|σ|`, phase `ϕ ∈ [0, t_cut)`; a
//!    1-D search (grid, then bisection on the sign changes of `φ̃₁(ϕ) − φ₁`)
//!    picks the best phase. The dilation `δ_α` gives the plan for the
//!    weight `α` (made for the lengths divided by `α`, controls
//!    `(αu₁, u₂)`).
//! 3. **Improved parking** ([`park::improved`], §5.2, Fig. parking2):
//!    restart the nilpotent step from a point `q̂₀` of the current curve
//!    (the best of 16 along the last piece), keep the curve up to it,
//!    repeat while the error decreases; the restart points are the via
//!    points. [`park::iterate`] is the classical iteration from the reached
//!    point.
//! 4. **Exact steering** ([`exact::refine`], [`plan()`] with
//!    [`Method::Exact`]): every piece is a forward pendulum
//!    `ψ'' = −α sin ψ` ([`piece`]), so a plan of `n` pieces has the `4n`
//!    unknowns `(ψ₀, ω₀, α, T)ᵢ`; Levenberg–Marquardt with the end-point
//!    Jacobian `Φ_n⋯Φ_{i+1}S_i` from the variational equations
//!    ([`hitch_trailer::TrailerRobot::simulate_with_sensitivity`]) drives
//!    the end residual to `≤ 1e-10`, verified by a simulation at
//!    `rtol = atol = 1e-12`. The starts come in stages (the nilpotent step;
//!    then the iteration, the other chart and the improved algorithm; then
//!    dilations; then seeded random via points), each stage run in
//!    parallel with rayon; the winner is the cheapest converged candidate
//!    (ties by index), so the result is the same on any number of threads.
//!    Queries along a steady arc (both states on one circle with the joint
//!    at its rest angle: an abnormal curve, where the end-point map is
//!    singular and Newton from the nilpotent step only crawls) also try
//!    the constant arc control ([`exact`] module docs): the short-arc sweep
//!    `cargo run --release -p hitch-planner --example short_arcs` reaches
//!    ε ≤ 1e-9 on 392 / 392 pieces of 0.01–1 m (312 before, worst 1.7e-6),
//!    and on 1176 / 1176 near-steady ones (goal joint angle 1e-8, 1e-6,
//!    1e-4 off its rest angle; 892 before) through finer splits, a
//!    correction manoeuvre off its cut time and an affine-invariant step
//!    test. [`exact::refine_with`] takes a deadline
//!    ([`exact::RefineOptions::deadline`]; past it:
//!    [`PlannerError::TimeLimit`]).
//! 5. **Optimal refinement** ([`optimal`], [`plan()`] with
//!    [`Method::Optimal`]): a normal extremal of the true problem
//!    `min ∫√(u₁² + u₂²)` — `q̇ = h₁X₁ + h₂X₂`, `ṗ = −(h₁DX₁ᵀ + h₂DX₂ᵀ)p`,
//!    `u = (h₁, h₂) = (⟨p, X₁⟩, ⟨p, X₂⟩)` on `[0, 1]`. Its initial covector
//!    comes from the exact plan by the **direct method**
//!    ([`optimal::direct_covector`]: the energy of 240 piecewise-constant
//!    controls minimized on the end-point constraint by gradient projection;
//!    at a fixed point `u_k = J_kᵀν/h`, and `p_k = (∂q_N/∂q_k)ᵀν` is the
//!    discrete covector), then **multiple shooting** over 8 segments
//!    ([`optimal::multiple_shooting`]) and single shooting (coarse RK4 model,
//!    then 2000 steps); the nilpotent steps' covectors (`h₁, h₂` from
//!    `u(0)`, `h₃, h₄` from the pendulum) are further starts. All starts run
//!    in the crate's pool; the cheapest converged extremal wins (ties by
//!    index), verified by the adaptive simulator (`rtol = 1e-12`) on the
//!    interpolated controls. Since the direct method starts from the exact
//!    plan's controls at constant speed (energy `½L²`) and only lowers the
//!    energy, the extremal is no longer than the exact plan (up to the
//!    discretization); the multi-start may find a shorter one. Reparkings
//!    add exact plans refined from the figure-eight at six phases.
//!    [`Plan::extremal`] then drives the robot at unit speed on `[0, L]`.
//!
//! ## Example
//!
//! ```
//! use hitch_planner::{Method, PlanOptions, plan};
//! use hitch_trailer::{TrailerPose, TrailerRobot};
//! use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};
//!
//! // Fig. parking1 of the paper.
//! let robot = TrailerRobot::new(1.0, 4.0)?;
//! let q0 = TrailerPose::new(0.0, 0.0, 0.0, FRAC_PI_3);
//! let q1 = TrailerPose::new(-1.0, 1.0, FRAC_PI_2, 0.0);
//! let paper = plan(&robot, &q0, &q1, &PlanOptions {
//!     method: Method::Nilpotent,
//!     coords: hitch_trailer::coords::Coords::Paper,
//!     ..PlanOptions::default()
//! })?;
//! assert!(paper.error > 0.72); // the paper: ε > 0.72
//! let exact = plan(&robot, &q0, &q1, &PlanOptions::default())?;
//! assert!(exact.error <= 1e-9);
//! let samples = exact.sample(1e-3)?; // controls and path for a robot
//! assert_eq!(samples.t.len(), samples.path.len());
//! # Ok::<(), hitch_planner::PlannerError>(())
//! ```
//!
//! ## Results (measured by `cargo run --release -- paper`, the examples
//! `random_queries` and `optimal_paper`, and `cargo bench --bench planner`;
//! see the crate's tests for the asserted figures)
//!
//! All eight examples of the paper are reached with `ε ≤ 1e-9` (5e-15 …
//! 4e-13), exact steering in 2–400 ms each; `hitch paper` (all eight rows
//! with the optimal refinement, tables and SVGs) takes 13 s on the shared
//! 2-core machine (load ≈ 7). The paper's chart reproduces the paper's
//! first-step errors in kind (parking 1: 0.84, paper "> 0.72"; reparking 2:
//! 0.555 at the best phase, paper "> 0.7"); the improved algorithm with 16
//! candidate restart points per round reaches far below the paper's
//! figures. With the printed formula (frame at the start) and the Euclidean
//! norm, parking 1's first step gives 0.725, matching the paper's "> 0.72".
//!
//! Optimal refinement (`hitch paper`, column "optimal cost"; wall times
//! with all eight rows in parallel, load ≈ 2–3):
//!
//! | figure | exact cost | extremal cost | ε | time (s) |
//! |---|---|---|---|---|
//! | reparking 1 | 9.3308 | 7.7413 | 5e-13 | 2.7 |
//! | reparking 2 | 25.4698 | 23.6002 | 5e-10 | 5.2 |
//! | reparking 3 (α = 1.76113) | 22.3840 | 21.1497 | 4e-11 | 4.1 |
//! | parking 1, 2 | 8.6955 | 8.4203 | 4e-11 | 2.1 |
//! | parking 3 | 21.7641 | 12.7530 | 1e-12 | 2.1 |
//! | parking 4 | 22.3014 | 7.7728 | 5e-11 | 1.6 |
//! | parking 5 | 10.1641 | 8.5700 | 3e-11 | 1.6 |
//!
//! `hitch paper` takes 13.4 s in all at that load (35 s at load 7.7).
//! Every extremal has `| |u| − L |/L ≤ 2e-9` (the Hamiltonian `½|u|²` is
//! conserved) and satisfies the direct method's discrete Pontryagin
//! condition where the exact plan does not
//! (`tests/optimal.rs`). The extremal minimizes the unweighted length even
//! for `α ≠ 1` (reparking 3 starts from the α-weighted exact plan).
//! Parking 4's exact plan (22.30) is far from optimal: the extremal found
//! from it by the direct method is 65 % shorter, with the same end heading
//! `θ = −π` (an earlier version's 13.19 extremal, shot from a nilpotent
//! covector, turned to `θ = −3π`, the same pose mod 2π: another local
//! minimum); both pass `|φ| = 2.30`, where `l_t + l_r cos φ = 0` (no joint
//! limit is set; with `phi_max` violating extremals are rejected). Parking
//! 1 and 3's winners come from other converged candidates of exact
//! steering (its first two stages all seed the direct method); from the
//! default exact plan alone parking 3 reaches 15.89 (a nilpotent covector
//! start) or 19.67 (the direct method). Reparkings need more starts: from
//! the best-phase exact plan alone, the direct method reaches a discrete
//! minimum (≈ 21.15 for reparking 2) whose multiple shooting stalls at a
//! residual of 1.2e-3 (Jacobian singular values 4e-5 … 4.5e2, consistent
//! with a near-conjugate end point near the Engel figure-eight family,
//! whose whole one-parameter family of phases reaches the same reparking
//! point); exact plans refined from the figure-eight at six phases
//! ([`repark::figure_eight_pieces`]) give starts that converge.
//!
//! Random queries (`cargo run --release -p hitch-planner --example
//! random_queries -- 1000 SEED`; `l_r ∈ [0, 3]`, `l_t ∈ [1, 5]`, start at
//! the origin, goal `x, y ∈ [−3, 3]`, `θ, φ ∈ [−π/2, π/2]`), exact
//! steering, shared 2-core machine:
//!
//! | seed | reached `ε ≤ 1e-9` | wall median / p90 / max | CPU median / p90 / max |
//! |---|---|---|---|
//! | 7 | 1000 / 1000 | 2.0 / 9.8 / 269 ms | 3.7 / 8.0 / 175 ms |
//! | 1 | 1000 / 1000 | 2.1 / 10.7 / 184 ms | 4.0 / 8.1 / 264 ms |
//!
//! (load ≈ 2; at load 6–7: medians 2.5 / 3.1 ms, max 299 / 301 ms.) With
//! `-- 100 7 optimal` ([`Method::Optimal`]): 95 / 100 reach a verified
//! extremal (the 5 failures are reported: no shooting start converged),
//! median 1.4 s, max 3.6 s per query, extremal / exact cost mean 0.861
//! (min 0.506).
//!
//! (CPU time of all threads, including rayon's idle spinning.) The Engel
//! solver's one-off table build ([`warm_up`], ≈ 1 s) is excluded from every
//! plan time (it runs before the clock starts).
//!
//! Criterion (`cargo bench --bench planner -- --warm-up-time 1
//! --measurement-time 5`): group `planner_per_query` takes one sample per
//! seeded query (64 queries, seed 7, flat sampling), so its median is the
//! median plan time per query. At load ≈ 1: **median 1.51 ms per query**
//! (criterion's `estimates.json`; mean 3.37 ms, tail-dominated; the bench
//! also prints median 1.53 / p90 5.3 / max 57 ms per query); nilpotent step
//! 0.26 ms, exact parking1 1.92 ms, reparking figure-eight search (paper
//! chart) 31 ms. At load ≈ 7–8: median 3.47 ms, mean 7.7 ms, max 139 ms;
//! nilpotent step 0.76 ms, exact parking1 5.4 ms.
//!
//! ## Small-time locality
//!
//! Exact steering is small-time local: a query whose Engel end point
//! `q̃₁` has homogeneous norm `‖q̃₁‖ = (x⁴ + y⁴ + z² + |v|^{4/3})^{1/4}`
//! (the quasi-norm, weights 1, 1, 2, 3) gets a plan of cost `≤ 8‖q̃₁‖`
//! (`tests/locality.rs`: 16 seeded queries at `‖q̃₁‖ = 1e-1 … 1e-4`, four
//! next to the figure-eight line; measured worst ratio 6.37, the
//! figure-eight's length to `(0, 0, 0, ±1)`). Earlier the tiny query
//! `(0, 0, 0, 0) → (1e-4, 0, 0, 1e-4)` (`l_r = 1, l_t = 4`) got cost 12.2
//! (5.04 for `l_r = 0.6, l_t = 2.5`) with 3–5 cusps: its chart point
//! `(−1e-4, −2e-9, 0, 1.28e-3)` lies next to the figure-eight line
//! (`|x|/‖q̃₁‖ ≈ 1e-3`), where the Engel solver then failed, so every
//! nilpotent start failed and a random via-point start won. The Engel
//! solver now solves every target there (hitch-engel `eight_probe`:
//! 2000 / 2000 from ε = 1e-1 to 1e-8), and [`step`]'s `solve_near` still
//! steers a target within 1 % of the line to `(0, 0, 0, v)` (the
//! figure-eight, ≈ 10 µs) because that is the better Newton start: without
//! it the reported query costs 0.688 = 8.6‖q̃₁‖ for `(0.6, 2.5)`. A target
//! the solver fails on (none is known since the glued chart closed the
//! abnormal-line gap) is perturbed by `η‖q̃₁‖^{w}` (`η = 0.01 … 0.3`) in
//! `x, y` or `z`; Newton absorbs the offset. Measured (`cargo run
//! --release -p hitch-planner --example small_query -- 1e-4 0 0 1e-4
//! [l_r l_t]`): cost 0.700 = 6.4‖q̃₁‖ for `(1, 4)`, 0.622 = 7.8‖q̃₁‖ for
//! `(0.6, 2.5)`, in 0.12–0.3 s (the figure-eight start is
//! Newton-degenerate — its phase is a free parameter — so the first stage
//! fails and the second wins).
//! Random queries after the change (`random_queries -- 1000 7`, load ≈
//! 3.5): 1000 / 1000, median 2.01 ms, p90 8.3 ms, max 163 ms.
//! Locality in the quasi-norm is not locality in the Euclidean size: a
//! sideways shift `d` of the aligned rig is a weight-3 direction,
//! `‖q̃₁‖ ∝ d^{1/3}` (`l_r = 0.6, l_t = 2.5`: a 0.10 m diagonal step with a
//! 0.15 rad turn has `‖q̃₁‖ ≈ 1.04`, cost 7.6; at 0.01 m, cost 3.3).

mod error;
pub mod exact;
mod extremal;
mod fast;
pub mod optimal;
mod par;
pub mod park;
pub mod piece;
pub mod plan;
pub mod prec;
mod query;
pub mod repark;
mod samples;
pub mod step;

pub use error::PlannerError;
pub use plan::{Method, Plan, PlanOptions, Samples, plan, repark_plan};
pub use query::{Query, StepOptions};

/// Build the Engel solver's lazily initialized tables now, on the calling
/// thread (a one-off ≈ 1 s; every entry point does it before its clock
/// starts, so calling it is optional). Deadlock-free from any thread,
/// including from inside a rayon job.
pub fn warm_up() {
    par::warm_up();
}
