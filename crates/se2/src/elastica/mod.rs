//! Euler's elastic problem: ẋ = cos θ, ẏ = sin θ, θ̇ = u on [0, L] with
//! (x, y, θ)(0) = 0 and (x, y, θ)(L) = q₁ fixed, minimising the elastic
//! energy J = ∫₀ᴸ u² ds (**no factor ½**; Sachkov's papers use ½∫u²).
//!
//! Extremals (`docs/math/se2-elastica.md#21-extremals-and-their-pendulum`
//! in the repository). With the constant fixed-frame momentum
//! (p_x, p_y) = −r(cos β, sin β), the tangent angle is θ = γ + β where the
//! pendulum γ̈ = −r sin γ, c = γ̇ = u is the curvature; σ = √r:
//!
//! | class | condition | curvature u(s) | t₁^MAX (Maxwell bound) |
//! |---|---|---|---|
//! | [`Class::Inflectional`] (C1) | \|E\| < r | 2kσ cn(σs + φ₀), sin(γ/2) = k sn | 4K/σ (k ≤ k₀), 2p₁ᶻ/σ (k > k₀) |
//! | [`Class::NonInflectional`] (C2) | E > r | 2s₂σ dn(σs/k + φ₀)/k, sin(γ/2) = s₂ sn | 2kK/σ |
//! | [`Class::Critical`] (C3) | E = r, c ≠ 0 | 2s₂σ sech(σs + φ₀) | ∞ |
//! | [`Class::Circle`] | r = 0, c ≠ 0 | c | 2π/\|c\| |
//! | [`Class::Line`] | u ≡ 0 | 0 | ∞ |
//!
//! E = c²/2 − r cos γ, k₀ = 0.9089085575 is the root of 2E(k) = K(k), and
//! p₁ᶻ ∈ (K, 2K) the root of f_z(p) = sn p dn p − (2E(p) − p) cn p. Positions
//! in closed form: x + iy = e^{−iγ₀} ∫₀ˢ e^{iγ}, with ∫cos γ, ∫sin γ in Jacobi
//! functions (∫sn² through Carlson's R_D, so no cancellation as k → 0), and
//! J = 4σk² ∫cn² (C1), (4σ/k) ∫dn² (C2), 4σ Δtanh (C3), c²L (circles).
//!
//! There is no closed-form cut time: [`solve`] compares the energies of all
//! extremals with L ≤ t₁^MAX found from many starts.

mod exp;
mod solve;

pub use exp::{Class, Elastica, max_length};
pub use solve::{ElasticaSolution, STAGES, Solver, Stage, solve, warm_up};
