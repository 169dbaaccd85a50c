//! # hitch-se2: the differential-drive robot and Euler elasticae
//!
//! Two optimal control problems for the kinematic model of sections 1.3–1.4
//! of the seed paper (Ardentov et al.), `ẋ = u₁ cos θ, ẏ = u₁ sin θ, θ̇ = u₂`,
//! from `(0, 0, 0)`:
//!
//! | problem | controls | cost | module |
//! |---|---|---|---|
//! | sub-Riemannian problem on SE(2) (Sachkov 2010–2011) | `(u₁, u₂) ∈ ℝ²` | length `∫√(u₁² + α²u₂²)` | [`se2`]: [`se2::exp_map`], [`se2::cut_time`], [`se2::solve`] |
//! | Euler's elastic problem (Sachkov, Ardentov 2008–2018) | `u₁ = 1`, length L fixed | energy `∫₀ᴸ u₂²` | [`elastica`]: [`elastica::solve`], [`elastica::Elastica`] |
//!
//! Every extremal is written in closed form in Jacobi functions
//! ([`hitch_elliptic`]); the inverse problems are solved by a seed table plus
//! Levenberg–Marquardt in elliptic coordinates and the candidates of every
//! class and domain are compared. Non-goals: obstacles, start poses other
//! than the origin (translate and rotate the goal into the start frame).
//!
//! ## Conventions (stated once, used everywhere)
//! * Parameter `m = k²`, complementary `m_c = 1 − m` formed directly from the
//!   covector (never `1 − k·k`); the Newton coordinate of the modulus is the
//!   logit `w = ln(m/m_c)`, so `k → 0` and the separatrix `k → 1` are both at
//!   finite, well-scaled distance.
//! * SE(2) frame `X₁ = cos θ ∂x + sin θ ∂y`, `X₂ = ∂θ`,
//!   **`X₃ = [X₁, X₂] = sin θ ∂x − cos θ ∂y`** (the opposite sign flips `c`);
//!   `hᵢ = ⟨λ, Xᵢ⟩`, `u₁ = h₁`, `u₂ = h₂` on `H = ½`.
//! * **Double cover**: the SE(2) pendulum angle `γ ∈ ℝ/4πℤ` with
//!   `h₁ = sin(γ/2)`, `h₂ = −cos(γ/2)`, `h₃ = c/2`; the oscillation class C1
//!   has two wells (`s₁ = sign cos(γ/2)`, the direction of rotation
//!   `θ̇ = −s₁ dn φ`). Positions come from the Noether integrals
//!   `x + iy = (∫₀ᵗh₁² − i(h₂(0) − h₂(t)))/(h₁(0) + i h₃(0))`, with
//!   `∫sn²` through Carlson's R_D and `Δdn = m(sn₀² − snₜ²)/(dn₀ + dnₜ)` (no
//!   cancellation as k → 0).
//! * **Weight α** by the dilation of the plane: `d_α(x, y, θ) = α·d₁(x/α, y/α, θ)`.
//! * **Energy** of the elastica is `∫u²` **without** the factor ½ of
//!   Sachkov's papers; under dilation `J_L(q) = J₁(q/L)/L`. The elastica
//!   pendulum is `γ = θ − β` on the circle (no double cover).
//! * Angles in radians; end poses have `θ ∈ (−π, π]` ([`wrap_pi`]), sampled
//!   poses keep θ continuous.
//! * Tolerances by name in [`prec`]. Bad input is an [`Error`]; no input
//!   panics.
//!
//! ## Example
//! ```
//! use hitch_se2::{Pose, elastica, max_distance, se2};
//!
//! // Sideways by one unit: on the cut locus, two minimisers of length 3.3404.
//! let sol = se2::solve(Pose::new(0.0, 1.0, 0.0), 1.0)?;
//! assert!((sol.distance() - 3.340383019).abs() < 1e-8);
//! assert_eq!(sol.minimizers().len(), 2);
//! let g = &sol.minimizers()[0];
//! assert!(max_distance(g.end(), Pose::new(0.0, 1.0, 0.0)) < 1e-9);
//! assert_eq!(g.cusps().len(), 2); // C2 minimisers can have two cusps
//!
//! // The closed circle of length 1 is an optimal elastica (two of them).
//! let el = elastica::solve(Pose::new(0.0, 0.0, 0.0), 1.0)?;
//! assert!((el.energy() - 4.0 * std::f64::consts::PI.powi(2)).abs() < 1e-8);
//! # Ok::<(), hitch_se2::Error>(())
//! ```
//!
//! ## Algorithms and where the formulas live
//! * [`se2::exp_map`]: digest §1.2 closed forms per class (C1 oscillation,
//!   C2 rotation, C3 separatrix, C4 rotation in place, C5 line).
//! * [`se2::cut_time`]: 2K (C1), 2k·p₁(k) (C2, p₁ ∈ (K, 2K) the root of
//!   `cn p (E(p) − p) − dn p sn p`, **not** 2kK), ∞ (C3, C5), π (C4).
//! * [`se2::solve`]: every geodesic is optimal up to its cut time, so a
//!   solution of `Exp(λ, t) = q₁` with `t ≤ t_cut` is a minimiser; the four
//!   domains {C1, C2} × {±} are each seeded and the least `t` kept, Maxwell
//!   partners of a candidate at its cut time are searched among the
//!   reflections of its covectors (all minimisers reported).
//! * [`elastica::solve`]: extremals of the three domains C1, C2± and circles
//!   with `L ≤ t₁^MAX` (Maxwell bound 4K/σ for k ≤ k₀, 2p₁ᶻ/σ above, 2kK/σ,
//!   2π/|c|), seeds per quarter-period sheet, mirror and full-period Maxwell
//!   partners, near the reachable boundary asymptotic bend–straight–bend
//!   seeds, a ray continuation and the glued-separatrix limit (k → 1 with
//!   K > 345), conjugate-point test, least energy — there is no closed-form
//!   cut time (digest trap 10).
//!
//! ## Measured accuracy, success rate and speed
//! `cargo test -p hitch-se2 --release` (23 tests, ≈ 27 s wall at load
//! average 7–11 on the shared 2-core machine, ≈ 20 s CPU):
//! * closed forms against an RK4 integration (h = 2.5e-4) of the Hamiltonian
//!   systems, max relative deviation per class: SE(2) C1 2.9e-14, C2 5.2e-14,
//!   C3 1.8e-14, C4/C5 1.0e-13 (ODE rounding), near k → 0 and k → 1 ≤ 1e-12;
//!   elastica C1 9.8e-15, C2 1.2e-14, C3 1.3e-13, circles 3.1e-13 (γ₀ drawn
//!   from (−3π, 3π), r ∈ (0.05, 6), lengths up to 3);
//! * SE(2): 50/50 random targets in [−2.5, 2.5]² agree with a multi-start
//!   ODE shooting search (no cut time, no table) to 3.6e-12, every minimiser
//!   integrated by the ODE ends within 1.7e-13 of its target; 12/12 targets
//!   with |x|, |y| ≤ 0.05 agree with the same search to ≤ 6e-10 (its RK4
//!   polish); (0, 1, 0) and (0.5, 0.5, π) give d = 3.340383019, 3.295078338
//!   with 2 minimisers; at the C2 cut time 6/6 end points have
//!   |R₂| ≤ 7e-16 and the solver returns two minimisers of length t_cut; the
//!   first sign change of det ∂(x, y, θ)/∂(γ₀, c₀, t) (conjugate time) is
//!   after the cut time in 6/6 C2 geodesics and absent up to 9K in 6/6 C1;
//! * elastica: the committed brute force (`tests/brute_elastica.rs`:
//!   multi-start LM in elliptic coordinates, no Maxwell bound, no conjugate
//!   test, no table; 30,000–120,000 starts per target, data written by
//!   `cargo run -p hitch-se2 --release --example elastica_brute 30000` to
//!   `tests/data/elastica_brute.csv`) for **40 targets over the whole disc up
//!   to |q₁| = 0.99 L** (10 in |q| ≤ 0.6, 10 in 0.6–0.9, 12 in 0.9–0.97,
//!   8 in 0.97–0.99): **40/40 agree**, max relative |ΔJ| 2.4e-9, the solver
//!   never above; live runs: 10/10 (pendulum-coordinate search with ODE
//!   polish, |q| ≤ 0.6) and 4/4 (0.6–0.9); every returned optimum, its
//!   curvature integrated forward, ends within 8e-12 of the target and its
//!   quadrature energy ∫u² matches to 1e-9 (also for 6 targets with
//!   0.99 < |q₁| < 0.9999: ends within 2.1e-11); Maxwell pairs at t₁^MAX (C1,
//!   k ≤ 0.6, 4K/σ; C2, 2kK/σ): 8/8 return two distinct optima of the
//!   extremal's energy; (0.5, 0, 0) has two mirror optima (J = 45.6047),
//!   the closed circle two (J = 4π²).
//!
//! `cargo run -p hitch-se2 --release --example sweep -- se2 N R` and
//! `... -- elastica N R [R0]` (per-query wall time on the shared 2-core
//! machine at load average 4–11, so absolute times are pessimistic):
//! * SE(2), 10,000 targets in [−3, 3]² × [−π, π): **0 failures**, max end
//!   error 2.8e-13, median 17 µs, mean 28–40 µs, p99 86–91 µs; near the
//!   origin (R = 0.3, 0.05, 0.02, 0.001; 10,000 each): **0 failures** (the
//!   Heisenberg seed; before it 2/2,000 at R = 0.05 and 18/10,000 at 0.02),
//!   median 41–46 µs;
//! * elastica, L = 1: disc |q₁| ≤ 0.9, 3,000 targets: **0 failures**, median
//!   155–194 µs; disc ≤ 0.9999, 3,000: **0 failures** (was 33 failures in
//!   3,000 at 0.95), median 207 µs, mean 2 ms; annuli
//!   (`-- elastica 1000 R R0`) 0.9–0.99, 0.99–0.995, 0.995–0.9999:
//!   **0/1,000 failures each**, medians 0.6 ms, 21 ms, 34 ms (continuation
//!   and glued stages), max end error 9.4e-12. Beyond |q₁| ≈ 0.99 L the
//!   optimum is a bend, a straight run of length ≈ L and a bend whose
//!   Jacobi form needs K ≈ D/(2(1 − |q₁|/L)) > 345 (D ∈ (0, 8) the bends'
//!   length deficit), i.e. m_c = 16e^{−2K} < 1e-300: it is carried by the
//!   glued-separatrix limit (two half-solitons and a segment, exact to
//!   e^{−2P}, P = 40), which reproduces the Jacobi optimum to 1e-9 where
//!   both exist (K = 45–345, unit test `glued_limit_matches_the_jacobi_form_in_the_overlap`;
//!   there it also found a lower-energy C1 branch the Jacobi search had
//!   missed, so it is always compared for |q₁| > 0.95 L). Optimality beyond
//!   0.99 L rests on that candidate comparison (the brute force stops at
//!   0.99 L).
//!
//! `cargo bench --bench se2 -- --warm-up-time 1 --measurement-time 5`
//! (criterion, 1,024 seeded random targets; SE(2) in [−3, 3]², elastica
//! in the disc |q₁| ≤ 0.9 L), two runs at load average 6–11:
//! * `se2_solve/median` (per-target median, `iter_custom`): **17.7 and
//!   17.6 µs** (< 20 µs); `elastica_solve/median`: **169 and 150 µs**
//!   (< 200 µs);
//! * `se2_solve/random`, `elastica_solve/random` (mean over targets, slow
//!   fallback tail included): 33 / 41 µs and 400 / 401 µs.
#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0.0)` rejects NaN on purpose

pub mod elastica;
mod error;
mod lm3;
mod pose;
pub mod prec;
pub mod se2;
pub mod svg;

pub use error::Error;
pub use pose::{Pose, max_distance, wrap_pi};
