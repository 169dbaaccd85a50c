//! # hitch-engel
//!
//! The nilpotent sub-Riemannian problem on the Engel group, solved exactly:
//! q' = u₁X₁(q) + u₂X₂(q), q = (x, y, z, v) ∈ ℝ⁴, q(0) = 0, q(ℓ) = q₁,
//! length ℓ = ∫√(u₁² + u₂²) → min, with
//! X₁ = ∂x − (y/2)∂z, X₂ = ∂y + (x/2)∂z + ((x² + y²)/2)∂v
//! (seed paper §4.2, eq. (syse)–(vfe)). It is the nilpotent approximation of
//! the robot with a trailer; the planner calls it for every step.
//!
//! Scope: the group ([`group`]), the exponential map with its Jacobian
//! ([`exp_map`], [`exp_map_jacobian`]), the cut time ([`cut_time`]) and the
//! inverse problem ([`solve`], [`solve_all`]). Non-goals: the trailer itself
//! (`hitch-trailer`), planning (`hitch-planner`).
//!
//! ## Conventions
//! * **Covector** λ = (θ, c, α) on H = ½ at 0: h₁ = −sin θ, h₂ = cos θ,
//!   h₃ = c, h₄ = α ([`Covector`]). The pendulum is θ' = c, c' = −α sin θ
//!   (θ'' = −α sin θ), energy E = c²/2 − α cos θ; the unit-speed controls are
//!   **u₁ = −sin θ_t, u₂ = cos θ_t**; x_t = (c_t − c₀)/α.
//! * **Classes** ([`Class`], digest §2.1): C1 oscillation (|E| < |α|), C2
//!   rotation (E > |α|), C3 separatrix, C4/C5 stable/unstable equilibrium,
//!   C6 α = 0 with c ≠ 0 (circles), C7 rest (lines). α < 0 is ψ of α > 0:
//!   Exp(θ, c, α, t) = ψ(Exp(θ − π, c, −α, t)), ψ(x, y, z, v) = (−x, −y, z, −v).
//! * **Elliptic functions** take the parameter m = k²; the complementary
//!   m_c is computed from the pendulum state without cancellation,
//!   m_c = cos²(θ/2) − c²/(4|α|) (C1; C2 divides by sin²(θ/2) + c²/(4|α|)),
//!   never as 1 − k². With σ = √|α|: C1 u = u₀ + σt, sin(θ/2) = k sn u,
//!   cos(θ/2) = dn u, c = 2kσ cn u; C2 w = w₀ + σt/k, sin(θ/2) = s sn w,
//!   cos(θ/2) = cn w, c = 2sσ dn w/k (s = sign c).
//! * **Weights** of (x, y, z, v) are (1, 1, 2, 3): the dilation
//!   δ_r(x, y, z, v) = (rx, ry, r²z, r³v) maps geodesics of length ℓ to length
//!   rℓ, Exp(θ, c/r, α/r², rt) = δ_r Exp(θ, c, α, t). Errors of end points are
//!   measured as max_i |Δq_i| / s^{w_i} at the scale s (the length, or the
//!   homogeneous norm N(q) = (x⁴ + y⁴ + z² + |v|^{4/3})^{1/4}).
//! * **Cut time** (digest §7; Ardentov–Sachkov 2015: the first Maxwell time
//!   of the discrete symmetries): C1 2 min(2K, p_z(k))/σ with p_z the root
//!   of sn p dn p − (2E(p) − p) cn p in (K, 3K) (so 4K/σ for k ≤ k₀ =
//!   0.9089085575…, the root of 2E = K); C2 2kK/σ; C6 2π/|c|; +∞ in C3, C4,
//!   C5, C7. A geodesic is optimal exactly on [0, t_cut].
//!
//! ## Example
//! ```
//! use hitch_engel::{Covector, cut_time, exp_map, solve};
//!
//! // Forward: an oscillating geodesic (C1), well inside its cut time.
//! let lambda = Covector::new(0.4, 0.9, 1.0);
//! assert!(cut_time(lambda) > 2.0);
//! let q = exp_map(lambda, 2.0).unwrap();
//!
//! // Inverse: the optimal geodesic back to q has the same length.
//! let g = solve(q).unwrap();
//! assert!((g.length() - 2.0).abs() < 1e-9);
//! assert!(g.certificate().residual < 1e-10 && g.certificate().t_over_tcut <= 1.0 + 1e-9);
//! let (u1, u2) = g.controls_at(1.0);
//! assert!((u1 * u1 + u2 * u2 - 1.0).abs() < 1e-12);
//! ```
//!
//! ## Algorithms
//! * Exp: closed forms of digest §4 per class, rewritten without 1/k²
//!   (∫sn² through Carlson's R_D); short arcs (σt < 0.3, C2 with k < 0.3, C6
//!   with |ct| < 1), where the closed forms cancel catastrophically (digest
//!   §4.2), by the exact Taylor series of the full system composed by the
//!   group law (order 24, sub-steps σh ≤ ¼, |c|h ≤ 1.2) — see [`exp_map`].
//!   Derivatives by forward-mode dual numbers through the same code.
//! * Inverse: dilation to N(q) = 1, reduction by ε₃ and ψ to x ≥ 0, z ≥ 0,
//!   Levenberg–Marquardt with the analytic Jacobian in the normalized chart
//!   (θ, ĉ = cℓ, α̂ = αℓ², ℓ) from a lazily built table of starts, then (if
//!   needed) continuation from the point a stuck start reaches; near the
//!   abnormal lines a **one-dimensional shooting in α̂ in the midpoint
//!   chart** (the pendulum state at ℓ/2, where lingering arcs are not
//!   exponentially ill-conditioned; closed-form first-order predictor of
//!   the blow-up, sign changes of the weighted v-mismatch refined by regula
//!   falsi, Newton on the blown-up residual — module `solve::line`); the
//!   elliptic chart (ln m_c, τ, p, ln σ) near the separatrix; next to the
//!   figure-eight points (normalized max(|x̂|, |ŷ|, |ẑ|^{1/2}) < 0.3 before
//!   the table starts, < 0.6 after the nearest ones) two **phase shootings** in τ of the elliptic chart
//!   (`solve::fig8`): fit (y, z, v) at fixed τ and shoot on x, or fit
//!   (x, y, v) and shoot on z — the first is singular where
//!   1 − 2k² sn²τ = 0, exactly where the minimizers to z = 0 targets
//!   sit, the second only at sn τ = 0; midpoint-chart continuation from the covector and
//!   elliptic tables and a wider elliptic-chart search (arcs with a hook:
//!   a swing of the pendulum at an end of a lingering part); last,
//!   continuation from wider rings of starts in parallel (rayon;
//!   deterministic choice by (length, index)); last of all, near the
//!   abnormal lines, **continuation in the blow-up scale in the elliptic
//!   chart**: the target (x, y, z, y³/6 + d) is the member λ = 1 of
//!   (λx, y, λz, y³/6 + λ²d); a far member (ελ₀ ∈ {0.4, 0.2, 0.8, 0.1,
//!   0.6, 1.2}) is solved by the stages above and followed back to λ = 1 in
//!   (ln m_c, τ, p, ln σ) (secant predictor in ln λ, column-scaled Newton
//!   on J itself), certified in that chart (residual, p ≤ p₁(m_c), length
//!   converged). Before it (right after the line stages, since it costs
//!   a few ms), the **glued chart** (module `solve::glued`):
//!   next to the separatrix the arc is, to O(G³e^{−G}), the group product
//!   A(s₁)·L(G)·B(s₂) of two renormalized half-solitons (closed forms in
//!   tanh, sech; each relative to its own soliton centre, so nothing is
//!   amplified by e^{σℓ}) and the straight run L(G) at the unstable
//!   equilibrium; unknowns (s₁, s₂, G, ln σ), four sign classes (second
//!   swing back = C1, same swing = C2). A scan in ln σ solves x, y, z for
//!   (s₁, s₂, G) and brackets the v mismatch (regula falsi); answers with
//!   G < 90 are moved to the elliptic chart (G = 2K(m_c) resp. 2kK) and
//!   polished and certified there, those with G ≥ 90 (m_c below 1e-38,
//!   down to below the smallest double) are certified in the glued chart
//!   (cut: p ≤ K + ξ, tanh ξ = 1/(K + ξ − 2) in C1 — the separatrix limit
//!   of p₁(m_c) — and s₂ ≤ s₁ in C2). These answers are near-separatrix
//!   C1 or C2 arcs (swings at both ends of a lingering arc) with σℓ from
//!   ≈ 40 to several thousand: the [`Geodesic`] then evaluates `point_at` /
//!   `controls_at` from the chart, since the midpoint state would amplify
//!   rounding by e^{σℓ/2}. Next to the line the length itself is only
//!   determined by a double-precision target to ≈ ulp(q)/ε²: the glued
//!   chart's length-convergence test allows 4× that floor (|∂ℓ/∂q_i|
//!   ulp(q_i), summed) when it exceeds [`prec::LENGTH_CONVERGED`].
//! * **Acceptance** (every stage): scaled residual ≤ 1e-10, ℓ ≤
//!   t_cut(λ)(1 + 1e-9) — or, in C1, p ≤ 2K(1 + 1e-9) and f_z(p) ≥ −tol
//!   with tol the rounding bound of f_z at the computed (m_c, p), which
//!   stays well-conditioned at the double root of f_z next to the
//!   figure-eight points where t_cut(λ) itself does not (p_z − 2K ∝
//!   (2E − K)^{1/3}; `solve` module docs, step 6) — and the **length converged**: the T-component of a
//!   Newton step at the answer (row-weighted by the blow-up near the
//!   abnormal lines; in the midpoint chart for lingering arcs) is ≤ 1e-11·ℓ
//!   ([`prec::LENGTH_CONVERGED`]). The residual alone does not pin the
//!   length near the abnormal lines: before this check, answers with
//!   residual 9e-11 and length error 4e-9 were accepted.
//! * [`Geodesic::controls_at`] and [`Geodesic::point_at`] evaluate from the
//!   stored midpoint state (forward for t ≥ ℓ/2, the time-reversed pendulum
//!   (θ + π, −c, −α) before): for an arc lingering at the unstable
//!   equilibrium (σℓ up to ≈ 22 in the tests) the initial covector
//!   amplifies its own rounding by e^{σℓ}, the midpoint state by e^{σℓ/2}.
//!   Maxwell partners by ε₁ (z = 0) / ε₂ (x = 0); the figure-eight
//!   continuum at (0, 0, 0, v) in closed form.
//!
//! ## Accuracy and speed (measured; commands below)
//! All figures from this machine (2 shared cores, release build).
//!
//! | check | result | command |
//! |---|---|---|
//! | Exp vs RK4 of the full 8-dim Hamiltonian system (scaled error) | C1 ≤ 1.7e-13, C2 ≤ 8.9e-14, C3 ≤ 3.7e-16, C4/C5/C7 ≤ 1.6e-16, C6 ≤ 1.9e-16 (k from 1e-6 to 1 − 1e-6, σt from 1e-4 to 9; near the separatrix 1 − k down to 1e-12) | `cargo test -p hitch-engel --release --test main exp_ode -- --nocapture` |
//! | Jacobian vs central differences | worst relative difference 5.6e-7 (300 covectors; the difference is the FD error) | same |
//! | round trips solve(Exp(λ, t)), t < t_cut, 2 200 seeded covectors (5 regions: generic, 1 − k ∈ [1e-9, 1e-2], k ∈ [1e-6, 1e-2], t/t_cut ∈ [0.99, 0.99999], x z = 0; σ ∈ [1e-3, 1e3]) | **2 200 / 2 200 (100 %)**, asserted; 1 147 of them within ε < 0.3 of the abnormal lines. Worst relative length error 8.8e-12; the controls of every 6th case (367), integrated independently by RK4 + Richardson, reach the target within 9.3e-12 (every 4th case, 550, measured before the last weight fix: within 1.4e-10) | `cargo test -p hitch-engel --release --test main round_trips -- --nocapture` |
//! | the same draws with 24 further seeds (1–24) | with the test seed **55 000 / 55 000** by the test's length criterion (within 1e-9) | `SEED=s cargo run --release -p hitch-engel --example rt_diag` |
//! | Maxwell points (C1 ε₂ k = 0.5, 0.8, 0.9; C1 ε₁ k = 0.92, 0.95, 0.99; C2 k = 0.3, 0.8; C6) | `solve_all` returns 2 minimizers of equal length (= t_cut to 1e-9), both reach the target, max separation 0.15–0.57 | `… --test main maxwell -- --nocapture` |
//! | brute force (plain LM, forward differences, 60 random covectors per target, no table, no symmetry, no cut filter) on 20 random targets in [−1, 1]⁴ | 474 geodesics found, 405 equal to the solver's, **none shorter** | `… --test main optimality -- --nocapture` |
//! | multi-scale end points not made by Exp: each coordinate 0 (prob. 0.15) or ±10^U(−7, 1.5) independently (planes, axes, mixed scales) | **30 000 / 30 000** (seeds 1–3, 10 000 each, 12 s per seed); worst scaled miss of the integrated controls (every 8th answer) 2.1e-13; the test runs 400 (seed 11) | `MULTISCALE_N=10000 MULTISCALE_SEED=s cargo test -p hitch-engel --release --test main multiscale -- --nocapture` |
//! | brute force next to the figure-eight points (5 random targets at distance 1e-3–3e-2 from the v-axis, not from Exp; 60 starts each, ⅔ of them on and around the k₀ family) | every target has converged starts (1–32), **none shorter** (shortest/solver ≥ 1 − 1.3e-14) | same |
//! | targets next to the figure-eight points δ_ρ(0, 0, 0, ±1), not made by Exp: every mask of perturbed x, y, z, v (exact axis cases included), Euclidean (q₈ + ε(a, b, c, d)) and homogeneous (q₈·δ_ε(a, b, c, d)) perturbations, ε = 1e-1 … 1e-8, ρ ∈ [0.1, 10], 2 000 seeded | **2 000 / 2 000** (seed 8; also seeds 1, 2, 3; before the conditioned cut test and the z-shooting: 1 589, the z = 0 targets failed); worst certificate residual 9.1e-11 (ẑ ≈ 1e-10 next to the singular figure-eight point), controls by RK4 + Richardson within 2.2e-12 (scaled by ℓ), max \|ℓ − ℓ₈\| / d(q, q₈) = 1.23 (d the quasi-norm distance); wall time per solve (single thread, load ≈ 2.5–3): median 75 µs, p90 0.27 ms, **p99 0.58 ms**, max 4.4 ms (seeds 1–3: p99 0.50–0.64 ms, max 1.1–3.0 ms; before the coarse-then-fine phase grid: p99 4.2 ms, max 7.3 ms; before the figure-eight stage went first: median 4.1 ms, p99 18 ms); 10 000 targets with seed 9: **10 000 / 10 000**, worst residual 9.8e-11, controls within 2.4e-12, median 74 µs, p99 0.61 ms, max 3.6 ms; with ε × 5 (up to 0.5): 2 000 / 2 000, p99 0.59 ms, max 3.7 ms | `cargo run --release -p hitch-engel --example eight_probe -- 2000 8` (`-- 10000 9`, `-- 2000 8 1e9 5`) |
//! | the test: the 7 targets of the bug reports + 15 masks × 2 kinds × 8 scales (247) | **247 / 247** asserted; controls of all 247 by RK4 + Richardson within 2.0e-12; \|ℓ − ℓ₈\| ≤ 8 d(q, q₈) asserted (max ratio 1.19); brute force (120 forward-difference LM starts on the k₀ family at random phases, no cut filter) on 6 targets incl. z = 0 and x = 0 ones: all 6 have converged starts (2–100), **none shorter** (shortest/solver ≥ 1 − 2.7e-13) | `… --test main figure_eight -- --nocapture` |
//! | Maxwell partners on x = 0 / z = 0 from every stage (14 targets: figure-eight shooting, table, near-line chart arcs) | every answer's ε₁ / ε₂ / ε₃ image — built from its controls, reaching the target by RK4 — is among the returned geodesics; 2 minimizers on 10 of the 14 | `… --test main partners -- --nocapture` |
//! | random targets in [−2, 2]⁴ (seed 7), single thread, tables warm | **3 000 / 3 000 solved**; worst certificate residual 2.6e-12. **Thread CPU time** per solve: median 27.2 µs, p90 56.8 µs, **p99 581 µs**, max 28 ms; wall time: median 27.4 µs, p90 57.1 µs, p99 1.38 ms, max 41 ms (load ≈ 5 on the 2 shared cores; the wall tail is preemption: at load ≈ 6–10 the wall p99 sat at the 4 ms scheduler slice, the CPU p99 stayed at 0.58–0.64 ms) | `cargo run --release -p hitch-engel --example percentiles -- 3000` |
//! | the same after the figure-eight changes (commits 04a8110 / 2a74376, load ≈ 5 / 5.7) | 3 000 / 3 000 solved; worst residual 2.6e-12; thread CPU: median 26.7 / 30.0 µs, p90 57.0 / 73.6 µs, **p99 668 / 688 µs**, max 27.6 / 32.3 ms; wall: median 27.0 / 30.3 µs, p99 1.20 ms / 724 µs | `cargo run --release -p hitch-engel --example percentiles -- 3000` |
//! | the same, final (commit ab46d78: coarse-then-fine phase grid, load ≈ 2.4) | 3 000 / 3 000 solved; worst residual 2.6e-12; thread CPU: **median 22.7 µs**, p90 48.6 µs, **p99 416 µs**, max 23.7 ms; wall: median 22.9 µs, p99 481 µs | `cargo run --release -p hitch-engel --example percentiles -- 3000` |
//! | criterion, 1 024 of the same targets, tables warm | `engel_solve_random_target`: mean 98.4 µs per solve (95 % CI 91.3–106.0 µs; the mean carries the slow tail). `engel_solve_per_target` (each solve timed inside criterion's loop): 66 883 solves, **100 % solved**, **median 29.2 µs**, p90 64.7 µs, p99 1.49 ms (wall, load ≈ 6), max 66 ms | `cargo bench --bench engel -- --warm-up-time 1 --measurement-time 5` |
//! | the same percentiles on an idle machine (load ≈ 1.4, commit a569c5c) | 3 000 / 3 000 solved; wall: median 26.6 µs, p90 55.3 µs, **p99 552 µs**, max 28 ms; thread CPU: median 26.3 µs, p99 552 µs | `cargo run --release -p hitch-engel --example percentiles -- 3000` |
//! | criterion on an idle machine (load ≈ 1.4–1.7, commit a569c5c) | `engel_solve_random_target`: mean 63.0 µs (95 % CI 61.2–64.8 µs). `engel_solve_per_target`: 97 183 solves, **100 % solved**, **median 26.8 µs**, p90 57.3 µs, **p99 322 µs** (wall), max 30.5 ms | `cargo bench --bench engel -- --warm-up-time 1 --measurement-time 5` |
//! | criterion on an idle machine, final code (load ≈ 1.0, commit 2f93aec: glued chart, figure-eight certificate and phase shooting) | `engel_solve_random_target`: mean 48.8 µs (95 % CI 47.9–49.7 µs). `engel_solve_per_target`: 138 817 solves, **100 % solved**, **median 22.9 µs**, p90 50.5 µs, **p99 297 µs** (wall), max 12.6 ms | `cargo bench --bench engel -- --warm-up-time 1 --measurement-time 5` |
//!
//! **Targets next to the abnormal lines** (0, ±T, 0, ±T³/6) that are
//! *not* made by Exp (once the known gap). Along any horizontal curve
//! v' = ((x² + y²)/2) y', so exactly v − y³/6 = ∫ (x²/2) dy; a curve whose
//! velocity stays within π/2 of the line direction has
//! sign(y)(v − y³/6) ≥ 0 and (time reversal) sign(y)(v − y³/6 − xz) ≥ 0.
//! Targets violating either are reached only by arcs that turn back:
//! swings at the ends of a lingering arc, with m_c → 0 and σℓ → ∞ as
//! ε → 0 (notes: `crates/engel/notes/near-line.md`). Measured, probe
//! (0, 1, 0, 1/6) + (εa, ε²b, εc, ε²d), a, b, c, d ∈ [−1, 1]:
//!
//! | probe | solved | command |
//! |---|---|---|
//! | 1 000 targets, ε ∈ [1e-3, 1e-1] | **1 000 / 1 000** (944 before the glued chart); 15.8 s for the whole probe (186 s with the glued stage last) | `cargo run --release -p hitch-engel --example near_line 1000` |
//! | 1 000 targets, ε ∈ [1e-2, 1e-1] | **1 000 / 1 000**, 10.9 s | `… near_line 1000 -2 -1` |
//! | 1 000 targets, ε ∈ [1e-4, 1e-3] | **1 000 / 1 000**, 25.2 s | `… near_line 1000 -4 -3` |
//! | 200 + 200 + 100 targets, ε ∈ [1e-5, 1e-4], [1e-6, 1e-5], [1e-8, 1e-6] | **all solved** (3.5 s, 3.3 s, 1.0 s) | `… near_line 200 -5 -4` etc. |
//! | one hard target (#357 of the 1 000-probe, C2, G = 593) | 14 ms (1.6–2.5 s with the glued stage last) | `cargo run --release -p hitch-engel --example one -- 0.002298467743056357 1.0000035611640807 -0.0012502663910807167 0.1666684443548064` |
//! | tests: 40 targets T ∈ ±[0.5, 2], ε/|T| ∈ [1e-3, 1e-1]; 24 targets ε/|T| ∈ [1e-4.3, 1e-3] (all four sign classes) | **40 / 40**, **24 / 24**, asserted; residual, t/t_cut, `point_at` and the controls (integrated independently by RK4 + Richardson, ≥ 40 steps per σ-unit) of every near-separatrix answer: worst 2.1e-12 resp. 2.2e-15 scaled (asserted ≤ 1e-9) | `cargo test -p hitch-engel --release --test main near_line -- --nocapture` |
//! | Maxwell points next to the line (x = 0: ε₂, z = 0: ε₁; 8 targets, ε ∈ [10^{−3.5}, 10^{−2.5}]) | `solve_all` returns **2 distinct minimizers** for 8 / 8, equal lengths to 1e-9, both reach the target (controls integrated, ≤ 1e-9 scaled) | `… --test main near_line_maxwell -- --nocapture` |
//! | brute force in the glued family (grid of (s₁, s₂) with σ, G eliminated by x, y, 2-D Newton on z, v; 16 targets, ε ∈ [10^{−4.5}, 10^{−2.5}]) | **nothing shorter** than `solve`; its 8 glued answers re-found (worst relative length difference 2.9e-11) | `cargo test -p hitch-engel --release --lib glued -- --nocapture` |
//! | glued vs elliptic chart | end points agree to 1.6e-16 scaled (G = 45–60); lengths of 15 answers with G from 25.8 to 89.7 (m_c ≈ 1e-10 … 1e-38) agree to max(1e-9, 1e3 G³e^{−G}), the 7 with tolerance 1e-9 to 2.2e-13 (below G ≈ 40 the glued model's own error e^{−G}G³ exceeds 1e-9: there it only gives the start, the elliptic chart certifies) | same |
//!
//! Optimality of these answers rests on the cut-time certificate in the
//! chart (p ≤ p₁(m_c), its separatrix limit, or p ≤ K), checked against
//! the brute force within the glued family only; arcs outside the family
//! (not near the separatrix) are not brute-forced next to the line.
//! A failure is always reported as [`EngelError::NoConvergence`], never as
//! a wrong geodesic: an accepted answer satisfies the residual, cut-time
//! and length-convergence certificate.

mod covector;
mod cut;
mod dual;
mod error;
mod exp;
pub mod group;
pub mod prec;
mod solve;

pub use covector::{Covector, controls, pendulum_state};
pub use cut::{cut_time, k0, p1_of_mc};
pub use error::EngelError;
pub use exp::{Class, classify, exp_map, exp_map_jacobian};
pub use group::{Point, Symmetry};
pub use solve::{
    Certificate, Geodesic, Multiplicity, STAGES, SolveOptions, Solver, Stage, StageId, solve,
    solve_all, solve_all_with, solve_with,
};
