//! The options of the planners among obstacles, shared by both vehicles.

use std::time::{Duration, Instant};

use hitch_core::Deadline;

/// Planner options (all have defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Seed of the shortcut generator.
    pub seed: u64,
    /// Wall-clock limit in seconds (`None`: no limit).
    pub time_limit: Option<f64>,
    /// Clearance margin `m` of [`hitch_world::check::check_path`] (metres): accepted paths keep
    /// every sample `≥ m` away and are certified `≥ m/2` everywhere.
    pub margin: f64,
    /// Grid cell of the holonomic search (metres); `None`: a third of the
    /// inner radius, coarsened to at most [`Options::max_cells`] cells.
    pub grid: Option<f64>,
    /// Cap on the number of grid cells.
    pub max_cells: usize,
    /// Subdivision depth limit.
    pub max_depth: u32,
    /// Cap on Reeds–Shepp steering calls during subdivision.
    pub max_steer_calls: usize,
    /// Number of shortcut attempts.
    pub shortcut_iterations: usize,
    /// Cost of one cusp, in metres, for the optimization (`0`: length only).
    pub cusp_penalty: f64,
    /// The car planner's method.
    pub method: CarMethod,
    /// Shortcut attempts of the trailer planner (each one exact steering
    /// call, 3–300 ms; [`crate::trailer`]).
    pub trailer_shortcuts: usize,
    /// The trailer planner's method ([`TrailerMethod`]).
    pub trailer_method: TrailerMethod,
    /// The trailer planner's local steering ([`crate::trailer::Steering`]).
    pub steering: crate::trailer::Steering,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: 0,
            time_limit: None,
            margin: 0.02,
            grid: None,
            max_cells: 250_000,
            max_depth: 16,
            max_steer_calls: 20_000,
            shortcut_iterations: 300,
            cusp_penalty: 0.0,
            trailer_shortcuts: 12,
            trailer_method: TrailerMethod::Auto,
            steering: crate::trailer::Steering::Sr,
            method: CarMethod::Auto,
        }
    }
}

/// The car planner's method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CarMethod {
    /// The default: Hybrid A* within a budget of expansions per planar
    /// cell, else Laumond's scheme (its budget of steering calls), else
    /// RRT-Connect (its iteration cap), else Hybrid A* without a budget
    /// (the resolution-complete answer, a path or "no path at
    /// resolution r"); the first that finds a path, then the same
    /// optimization pass ([`crate::car`], "Auto"). Budgets are counts,
    /// never clocks: the same path whatever the machine's load.
    #[default]
    Auto,
    /// Laumond, Jacobs, Taïx & Murray: holonomic path, subdivision,
    /// shortcuts (the module docs).
    Laumond,
    /// RRT-Connect (Kuffner & LaValle 2000) with Reeds–Shepp steering,
    /// then the same shortcuts (module docs, "Second method").
    RrtConnect,
    /// Hybrid A* in `(x, y, θ)` with analytic Reeds–Shepp expansion, a
    /// resolution-complete search ([`crate::hybrid`]), then the same
    /// shortcuts.
    HybridAStar,
}

impl CarMethod {
    /// Every car method, in the order of the CLI's help.
    pub const ALL: &[CarMethod] = &[
        CarMethod::Auto,
        CarMethod::Laumond,
        CarMethod::RrtConnect,
        CarMethod::HybridAStar,
    ];

    /// `auto`, `laumond`, `rrt-connect` or `hybrid-a*` (the CLI's
    /// `--method` values).
    pub fn name(self) -> &'static str {
        match self {
            CarMethod::Auto => "auto",
            CarMethod::Laumond => "laumond",
            CarMethod::RrtConnect => "rrt-connect",
            CarMethod::HybridAStar => "hybrid-a*",
        }
    }

    /// The method of a [`CarMethod::name`] (`hybrid` is accepted for
    /// `hybrid-a*`); `None` for any other name.
    pub fn from_name(name: &str) -> Option<CarMethod> {
        match name {
            "hybrid" => Some(CarMethod::HybridAStar),
            _ => CarMethod::ALL.iter().copied().find(|m| m.name() == name),
        }
    }
}

/// A progress report of a planner: `(stage, fraction done in [0, 1])`,
/// called on the planning thread now and then (the CLI draws a bar).
pub type Progress<'a> = &'a dyn Fn(&str, f64);

/// The trailer planner's method (`hitch plan --method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TrailerMethod {
    /// Hybrid A* (an expansion budget per planar cell), else RRT-Connect
    /// (at most 4,000 iterations), else Laumond's scheme (within a budget
    /// of steering calls per metre of guide), else direct exact steering,
    /// else the primitive search (the first that finds a path; the order
    /// is [`crate::trailer::AUTO_STAGES`], module docs). Budgets are
    /// counts, never clocks: deterministic under load.
    #[default]
    Auto,
    /// Laumond's scheme only: guide ([`crate::trailer::guide`]), subdivision with
    /// exact steering, shortcuts.
    Laumond,
    /// The bidirectional primitive search only (a search-based
    /// fallback), then shortcuts.
    Lattice,
    /// RRT-Connect (Kuffner & LaValle 2000) over closed-form primitives,
    /// the trees joined by exact steering ([`crate::trailer::rrt`]; module docs), then
    /// shortcuts: the sampling-based fallback.
    RrtConnect,
    /// Hybrid A* in `(x, y, θ, φ)` over closed-form primitives with
    /// analytic expansion by exact steering, a resolution-complete search
    /// ([`crate::hybrid`]), then shortcuts.
    HybridAStar,
}

impl TrailerMethod {
    /// Every trailer method, in the order of the CLI's help.
    pub const ALL: &[TrailerMethod] = &[
        TrailerMethod::Auto,
        TrailerMethod::Laumond,
        TrailerMethod::Lattice,
        TrailerMethod::RrtConnect,
        TrailerMethod::HybridAStar,
    ];

    /// `auto`, `laumond`, `lattice`, `rrt-connect` or `hybrid-a*` (the
    /// CLI's `--method` values).
    pub fn name(self) -> &'static str {
        match self {
            TrailerMethod::Auto => "auto",
            TrailerMethod::Laumond => "laumond",
            TrailerMethod::Lattice => "lattice",
            TrailerMethod::RrtConnect => "rrt-connect",
            TrailerMethod::HybridAStar => "hybrid-a*",
        }
    }

    /// The method of a [`TrailerMethod::name`] (`hybrid` is accepted for
    /// `hybrid-a*`); `None` for any other name.
    pub fn from_name(name: &str) -> Option<TrailerMethod> {
        match name {
            "hybrid" => Some(TrailerMethod::HybridAStar),
            _ => TrailerMethod::ALL
                .iter()
                .copied()
                .find(|m| m.name() == name),
        }
    }
}

impl Options {
    /// [`Options::time_limit`] as a [`Deadline`] counted from `t0` (see
    /// [`deadline_at`]).
    pub(crate) fn deadline_from(&self, t0: Instant) -> Deadline {
        deadline_at(t0, self.time_limit)
    }
}

/// The deadline `seconds` after `t0`: none for `None`, `+∞`, NaN or an
/// instant too far to represent; `t0` itself for `seconds ≤ 0` (a limit
/// already passed). Expired when `t0.elapsed() ≥ seconds`.
pub(crate) fn deadline_at(t0: Instant, seconds: Option<f64>) -> Deadline {
    match seconds {
        Some(s) if s.is_finite() && s > 0.0 => Duration::try_from_secs_f64(s)
            .ok()
            .and_then(|d| t0.checked_add(d))
            .map_or(Deadline::none(), Deadline::at),
        Some(s) if s <= 0.0 => Deadline::at(t0),
        _ => Deadline::none(),
    }
}
