//! The sub-Riemannian problem on SE(2): the differential-drive robot
//! ẋ = u₁ cos θ, ẏ = u₁ sin θ, θ̇ = u₂ minimising ∫√(u₁² + α²u₂²).
//!
//! * [`exp_map`]: the geodesic Exp(λ, t) in closed form in every class.
//! * [`cut_time`]: the time after which a geodesic stops being optimal.
//! * [`solve`]: all optimal geodesics from (0, 0, 0) to a target pose.
//!
//! Conventions: frame X₁ = cos θ ∂x + sin θ ∂y, X₂ = ∂θ,
//! X₃ = [X₁, X₂] = sin θ ∂x − cos θ ∂y; hᵢ = ⟨λ, Xᵢ⟩; optimal controls
//! u₁ = h₁, u₂ = h₂ on H = (h₁² + h₂²)/2 = ½ (time = length for α = 1).
//! The vertical subsystem ḣ₁ = −h₂h₃, ḣ₂ = h₁h₃, ḣ₃ = h₁h₂ is the pendulum
//! γ̈ = −sin γ on the double cover γ ∈ ℝ/4πℤ via h₁ = sin(γ/2),
//! h₂ = −cos(γ/2), h₃ = c/2 = γ̇/2.

pub(crate) mod exp;
pub(crate) mod solve;

pub use exp::{Class, Covector, Se2Geodesic, cut_time, exp_map};
pub use solve::{STAGES, Se2Solution, Solver, Stage, solve, warm_up};
