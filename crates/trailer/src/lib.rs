//! # hitch-trailer: a wheeled robot towing a trailer
//!
//! The kinematic model of the seed paper (A. A. Ardentov, *Controlling of a
//! mobile robot with a trailer and its nilpotent approximation*, RCD 2016,
//! §2 and §4–5), with everything a planner needs around it: the vector fields
//! and their Lie brackets in closed form, an adaptive simulator with dense
//! output and sensitivities, the joint limit, the symmetries, the Engel
//! coordinates at a goal pose (the paper's and a corrected version), the
//! footprint, and SVG drawings.
//!
//! Non-goals: solving the Engel problem (crate `hitch-engel`) and planning
//! (crate `hitch-planner`); obstacles other than the joint limit.
//!
//! ## The system
//!
//! A pose is `q = (x, y, θ, φ) ∈ R² × S¹ × S¹` ([`TrailerPose`]): the robot's
//! reference point (midpoint of its rear axle), its heading, and the trailer
//! angle relative to the robot. With `l_r ≥ 0` the distance from the
//! reference point back to the hitch and `l_t > 0` from the hitch back to
//! the trailer axle ([`TrailerRobot`]), the paper's (sysgen)–(vf) read
//!
//! ```text
//! q̇ = u₁ X₁(q) + u₂ X₂(q),
//! X₁ = (cos θ, sin θ, 0, −sin φ / l_t),     X₂ = (0, 0, 1, −(l_r cos φ)/l_t − 1),
//! ```
//!
//! with `u₁` the linear and `u₂` the angular speed of the robot.
//!
//! ## Conventions
//!
//! * **Angles** in radians, counter-clockwise; `θ` and `φ` are not wrapped
//!   by the simulator (they accumulate). The trailer's heading, from its axle
//!   to the hitch, is `θ + φ`; `φ = 0` is the trailer straight behind. The
//!   hitch is at `(x, y) − l_r(cos θ, sin θ)` and the trailer axle
//!   `l_t(cos(θ+φ), sin(θ+φ))` behind the hitch. This is the geometry for
//!   which the paper's `X₁, X₂` say that the trailer wheels roll without side
//!   slip (tested: `geometry::trailer_axle_does_not_slip`). Driving forward
//!   (`u₁ > 0`) straightens the trailer: `tan(φ/2) = tan(φ₀/2) e^{−u₁t/l_t}`.
//! * **Brackets**: `[X, Y] = DY·X − DX·Y`, i.e. `[X,Y]f = X(Yf) − Y(Xf)`.
//!   With this convention the paper's printed brackets are right
//!   ([`TrailerRobot::x3`], [`TrailerRobot::x4`]):
//!   `X₃ = [X₁,X₂] = (sin θ, −cos θ, 0, −(l_r + l_t cos φ)/l_t²)`,
//!   `X₄ = [X₁,X₃] = (0, 0, 0, −(l_t + l_r cos φ)/l_t³)`. Not in the paper:
//!   `[X₂,X₃] = X₁ + c X₄` with `c = −l_r² sin φ/(l_t + l_r cos φ)`
//!   ([`TrailerRobot::x2_x3`]); when `c ≠ 0` the orthonormal frame must be
//!   rotated before the canonical Engel form appears
//!   (`docs/math/trailer.md#the-corrected-privileged-chart`).
//!   `det[X₁ X₂ X₃ X₄] = −(l_t + l_r cos φ)/l_t³`:
//!   the frame is singular only if `l_r ≥ l_t` and `cos φ = −l_t/l_r`
//!   ([`TrailerError::SingularFrame`]).
//! * **Symmetries** ([`symmetry`]): plane motions, and the dilation
//!   `δ_μ: (x, y, θ, φ, l_t, l_r, u₁, u₂) ↦ (μx, μy, θ, φ, μl_t, μl_r, μu₁, u₂)`
//!   (paper eq. (sym)): the weighted length `∫√(u₁'² + α²u₂'²)`, `α = μ`, of
//!   the mapped controls is `μ` times the length `∫√(u₁² + u₂²)` of the
//!   original ones. So an `α`-weighted plan for `(l_r, l_t)` is the
//!   `δ_α`-image of a plain plan for `(l_r/α, l_t/α)`.
//! * **Engel coordinates** ([`coords`]): charts centred at the *goal* `q₁`;
//!   the Engel end point of a query `(q₀, q₁)` is the chart applied to `q₀`.
//!
//! ## Where the paper differs (all tested here; `docs/math/trailer.md`)
//!
//! * The printed general parking formula (§5.2) is `Γ(q₀)⁻¹(q₀ − q₁)`, the
//!   frame at the **start**, although the text centres the approximation at
//!   `q₁` (and writes `cos \phi_0` for `cos φ₀`). With the frame at `q₁` the
//!   same formula holds with `(θ₁, φ₁)`. Both statements are tests
//!   (`paper::printed_parking_formula_uses_the_frame_at_the_start`).
//! * The reparking value `v = l_t³(φ₁ − φ₀)/(l_t + l_r cos φ)` holds with
//!   `φ = φ₁` for the frame at `q₁` (and with `φ₀` at `q₀`).
//! * Reparking (§5.1, test module `reparking`): the figure-eight controls
//!   (cont1)–(cont2) with σ from (sigma) do return the robot to
//!   `(0, 0, 0)` (within 5e-13) with a phase-dependent trailer angle. The
//!   best phase reaches the goal exactly for Fig. reparking1; for
//!   Fig. reparking2 it leaves ε = 0.553 (paper: "> 0.7"); the dilation trick
//!   with α = 1.76113 (Fig. reparking3) reaches it exactly when the plan is
//!   made for the lengths **divided** by α (as the cost algebra of
//!   [`symmetry`] says), and does not when they are multiplied. At a fixed
//!   phase the reparking error is `o(Δφ)`
//!   (`docs/math/trailer.md#reparking-the-figure-eight-family`).
//! * The linear chart `Γ(q₁)⁻¹(q − q₁)` is not a nilpotent approximation
//!   when the motion has a planar part: the order test below measures slopes
//!   2 instead of 3 in `z` and 2 (3 when `φ₁ = 0`) instead of 4 in `v`. The
//!   corrected chart [`coords::PrivilegedFrame`] (frame rotated by
//!   `tan β = c`, last column `√(1+c²) X₄`, polynomial map `P`, controls
//!   `u = R(β)û`; `docs/math/trailer.md#the-corrected-privileged-chart`)
//!   passes it, and so does the independent second-kind chart
//!   [`coords::SecondKindFrame`]
//!   (`docs/math/trailer.md#the-second-kind-chart`).
//!
//! ## Example
//!
//! ```
//! use hitch_trailer::coords::{Coords, engel_end_point};
//! use hitch_trailer::{ControlTable, SimOptions, TrailerPose, TrailerRobot};
//!
//! let robot = TrailerRobot::new(1.0, 4.0)?;
//! // Back up for 2 s while turning, then drive forward for 1 s.
//! let u = ControlTable::piecewise_constant(&[2.0, 1.0], &[(-1.0, 0.3), (1.0, 0.0)])?;
//! let traj = robot.simulate_with(
//!     TrailerPose::new(0.0, 0.0, 0.0, 0.5),
//!     &u,
//!     &SimOptions::default().with_phi_max(1.2),
//! )?;
//! println!("end {}, midway {}", traj.end(), traj.pose_at(1.5)?);
//! assert!(traj.phi_violation().is_none());
//!
//! // The Engel end point of the query (start → goal) in the corrected chart.
//! let q0 = TrailerPose::new(0.0, 0.0, 0.0, 1.047);
//! let q1 = TrailerPose::new(-1.0, 1.0, 1.571, 0.0);
//! let p = engel_end_point(&robot, &q0, &q1, Coords::Privileged)?;
//! assert!(p.iter().all(|c| c.is_finite()));
//! # Ok::<(), hitch_trailer::TrailerError>(())
//! ```
//!
//! ## Algorithms
//!
//! * Simulation: Dormand–Prince 5(4) with Hairer's step-size control and
//!   4th-order dense output (own implementation, module `ode`; reasons: exact
//!   landing on every control switch, dense output of all steps, run-time
//!   state dimension for the variational equations, typed errors). Tables
//!   are integrated segment by segment between knots, so piecewise-constant
//!   controls switch exactly. Variational equations:
//!   [`TrailerRobot::simulate_with_sensitivity`].
//! * Charts ([`coords::Coords`]): [`coords::paper_coordinates`] (paper eq.
//!   (gamma)), [`coords::PrivilegedFrame`] (closed form, the default) and
//!   [`coords::SecondKindFrame`] (closed-form flows, inverted by a
//!   continuation from the goal; a cross-check with a limited domain,
//!   outside which it answers [`TrailerError::OutsideChart`]), all with
//!   inverses.
//!
//! ## Drawing
//!
//! [`svg::trajectory_svg`] draws a trajectory like the paper's figures
//! (robot blue, trailer orange, goal grey). From the command line:
//!
//! ```text
//! hitch simulate crates/trailer/examples/reverse.csv --lr 1 --lt 4 --from 0,0,0,pi/3 \
//!     --interp constant --phi-max 1.3 --goal -2.2,-2.6,0.9,-0.2 --svg reverse.svg
//! ```
//!
//! produces `crates/trailer/examples/reverse.svg`.
//!
//! ## Where next
//!
//! * `docs/math/trailer.md` in the repository: the fields and brackets, the
//!   growth vector, the three charts, the symmetries, the joint limit, the
//!   reparking figure-eight and the parking iterations, with the paper's
//!   equation numbers.
//! * `RESULTS.md` beside this crate: the accuracy of the simulator and the
//!   charts and its speed, with the commands that measure them.
//! * `hitch-planner`, the local planner built on this model.

pub mod control;
pub mod coords;
mod error;
pub mod footprint;
mod ode;
pub mod prec;
mod robot;
mod simulate;
pub mod svg;
pub mod symmetry;

pub use control::{ControlFn, ControlLaw, ControlTable, Interpolation};
pub use error::TrailerError;
pub use robot::{TrailerPose, TrailerRobot, wrap_angle};
pub use simulate::{Sensitivity, SimOptions, SimStats, Trajectory};
