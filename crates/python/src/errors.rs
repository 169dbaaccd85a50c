//! hitch's typed errors as Python exceptions.
//!
//! | exception | base | raised for |
//! |---|---|---|
//! | `HitchError` | `ValueError` | the base of all of them |
//! | `InvalidInputError` | `HitchError` | a value outside its domain (NaN, inf, a negative radius, a wrong shape) |
//! | `NoSolutionError` | `HitchError` | a valid query that the solver could not answer (no path, no convergence, the time limit) |
//! | `ScenarioError` | `HitchError` | a scenario that cannot be read or parsed |
//!
//! Every instance carries `field` (the argument or scenario field at fault)
//! and `reason` (the layer crate's message, which names the value).

use pyo3::prelude::*;

pyo3::create_exception!(
    hitch,
    HitchError,
    pyo3::exceptions::PyValueError,
    "Base of hitch's errors: a ValueError with `field` (the argument at fault) and `reason`."
);
pyo3::create_exception!(
    hitch,
    InvalidInputError,
    HitchError,
    "A value outside its domain (NaN, inf, a non-positive radius, a wrong shape)."
);
pyo3::create_exception!(
    hitch,
    NoSolutionError,
    HitchError,
    "A valid query that the solver could not answer (no path, no convergence, the time limit)."
);
pyo3::create_exception!(
    hitch,
    ScenarioError,
    HitchError,
    "A scenario that cannot be read or parsed."
);

/// Which exception class.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Kind {
    Invalid,
    NoSolution,
    Scenario,
}

/// An exception of `kind` with its `field` and `reason` attributes.
pub(crate) fn error(kind: Kind, field: &str, reason: &str) -> PyErr {
    let message = format!("{field}: {reason}");
    let e = match kind {
        Kind::Invalid => InvalidInputError::new_err(message),
        Kind::NoSolution => NoSolutionError::new_err(message),
        Kind::Scenario => ScenarioError::new_err(message),
    };
    Python::attach(|py| {
        let v = e.value(py);
        // Setting an attribute on a fresh exception instance cannot fail.
        let _ = v.setattr("field", field);
        let _ = v.setattr("reason", reason);
    });
    e
}

/// A bad value of the argument `field`.
pub(crate) fn invalid(field: &str, reason: impl AsRef<str>) -> PyErr {
    error(Kind::Invalid, field, reason.as_ref())
}

/// Extracts an argument, a bad one named as `field` (e.g. a pose of the
/// wrong length, a string).
pub(crate) fn arg<'a, 'py, T>(v: &'a Bound<'py, PyAny>, field: &str, expected: &str) -> PyResult<T>
where
    T: pyo3::FromPyObject<'a, 'py>,
    T::Error: Into<PyErr>,
{
    v.extract::<T>().map_err(|e| {
        let e: PyErr = e.into();
        invalid(field, format!("expected {expected}: {}", e.value(v.py())))
    })
}

/// A car error; `label` prefixes the field (e.g. `starts[3]` in a batch).
pub(crate) fn car(e: hitch_car::Error) -> PyErr {
    use hitch_car::Error as E;
    let reason = e.to_string();
    let (kind, field) = match e {
        E::NonFinitePose { which, .. } => (Kind::Invalid, which),
        E::NonFinitePoint { .. } | E::Overflow { .. } => (Kind::Invalid, "goal"),
        E::InvalidRadius { .. } | E::LengthOverflow { .. } => (Kind::Invalid, "radius"),
        E::InvalidStep { .. } | E::TooManySamples { .. } => (Kind::Invalid, "ds"),
        E::InvalidCost { reverse_factor, .. } => (
            Kind::Invalid,
            if reverse_factor.is_finite() && reverse_factor >= 0.0 {
                "gear_change"
            } else {
                "reverse_factor"
            },
        ),
        E::NoPath { .. } => (Kind::NoSolution, "goal"),
        // "goal.x" → "goal", "radius" → "radius".
        E::OutOfDomain { field, .. } => (Kind::Invalid, field.split('.').next().unwrap_or(field)),
        _ => (Kind::Invalid, "input"),
    };
    error(kind, field, &reason)
}

/// An Engel solver error.
pub(crate) fn engel(e: hitch_engel::EngelError) -> PyErr {
    use hitch_engel::EngelError as E;
    let reason = e.to_string();
    let (kind, field) = match e {
        E::NonFiniteCovector { .. } => (Kind::Invalid, "covector"),
        E::InvalidTime { .. } => (Kind::Invalid, "t"),
        E::NoConvergence { .. } => (Kind::NoSolution, "point"),
        _ => (Kind::Invalid, "point"),
    };
    error(kind, field, &reason)
}

/// An SE(2) / elastica error.
pub(crate) fn se2(e: hitch_se2::Error) -> PyErr {
    use hitch_se2::Error as E;
    let reason = e.to_string();
    let (kind, field) = match e {
        E::NotFinite { .. } => (Kind::Invalid, "goal"),
        E::InvalidAlpha { .. } => (Kind::Invalid, "alpha"),
        E::InvalidLength { .. } => (Kind::Invalid, "length"),
        E::OutOfReach { .. } => (Kind::Invalid, "goal"),
        E::NotFound { .. } => (Kind::NoSolution, "goal"),
        _ => (Kind::Invalid, "input"),
    };
    error(kind, field, &reason)
}

/// The Python name of a trailer argument named `name` in the Rust error.
fn trailer_field(name: &str) -> &str {
    match name {
        "l_r" => "lr",
        "l_t" => "lt",
        n => n,
    }
}

/// A trailer error.
pub(crate) fn trailer(e: hitch_trailer::TrailerError) -> PyErr {
    use hitch_trailer::TrailerError as E;
    let reason = e.to_string();
    let (kind, field) = match e {
        E::InvalidLength { name, .. } => (Kind::Invalid, trailer_field(name)),
        E::NonFinitePose { .. } => (Kind::Invalid, "start"),
        E::InvalidInput { name, .. } => (Kind::Invalid, trailer_field(name)),
        E::InvalidControlTable { .. } | E::NonFiniteControl { .. } => (Kind::Invalid, "controls"),
        E::TimeOutOfRange { .. } => (Kind::Invalid, "t"),
        E::IntegrationFailed { .. } | E::SingularFrame { .. } => (Kind::NoSolution, "controls"),
        _ => (Kind::Invalid, "input"),
    };
    error(kind, field, &reason)
}

/// A planner (park / repark) error.
pub(crate) fn planner(e: hitch_planner::PlannerError) -> PyErr {
    use hitch_planner::PlannerError as E;
    let reason = e.to_string();
    let (kind, field) = match e {
        E::InvalidInput { name, .. } => (Kind::Invalid, trailer_field(name)),
        E::Trailer(t) => return trailer(t),
        E::Engel(g) => return engel(g),
        E::Singular { .. } => (Kind::NoSolution, "goal"),
        E::NotReparking { .. } => (Kind::Invalid, "goal"),
        E::Unreached { .. } | E::TimeLimit { .. } => (Kind::NoSolution, "goal"),
        _ => (Kind::NoSolution, "goal"),
    };
    error(kind, field, &reason)
}

/// A scenario error.
pub(crate) fn world(e: hitch_world::Error) -> PyErr {
    use hitch_world::Error as E;
    let reason = e.to_string();
    match e {
        E::Io { .. } | E::Parse { .. } => error(Kind::Scenario, "scenario", &reason),
        E::Invalid { field, .. } => error(Kind::Invalid, &field, &reason),
        E::Collides { field, .. } => error(Kind::Invalid, field, &reason),
        E::Pgm { .. } => error(Kind::Scenario, "map", &reason),
        E::Car(c) => car(c),
        _ => error(Kind::Scenario, "scenario", &reason),
    }
}

/// A planner-among-obstacles error.
pub(crate) fn motion(e: hitch_motion::Error) -> PyErr {
    use hitch_motion::Error as E;
    let reason = e.to_string();
    match e {
        E::World(w) => world(w),
        E::Invalid { field, .. } => error(Kind::Invalid, &field, &reason),
        E::Collides { field, .. } => error(Kind::Invalid, field, &reason),
        E::NoPath { .. } => error(Kind::NoSolution, "scenario", &reason),
        E::Unsupported(_) => error(Kind::Invalid, "scenario", &reason),
        E::Car(c) => car(c),
        E::Planner(p) => planner(p),
        E::Trailer(t) => trailer(t),
        _ => error(Kind::NoSolution, "scenario", &reason),
    }
}

/// Adds the exception classes to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HitchError", py.get_type::<HitchError>())?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("NoSolutionError", py.get_type::<NoSolutionError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    Ok(())
}
