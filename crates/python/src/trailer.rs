//! The robot with a trailer: simulation, parking and reparking.

use hitch_planner::{Method, Plan, PlanOptions, Samples};
use hitch_trailer::coords::Coords;
use hitch_trailer::{
    ControlTable, Interpolation, SimOptions, TrailerPose, TrailerRobot, Trajectory,
};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::engel::{array, check_n};
use crate::errors;

/// At most this many samples in one call (a memory guard, ~400 MB of poses).
pub(crate) const MAX_SAMPLES: f64 = 1e7;

pub(crate) fn pose4(q: &TrailerPose) -> (f64, f64, f64, f64) {
    (q.x, q.y, q.theta, q.phi)
}

fn tpose(p: [f64; 4]) -> TrailerPose {
    TrailerPose::new(p[0], p[1], p[2], p[3])
}

fn robot(lr: f64, lt: f64) -> PyResult<TrailerRobot> {
    TrailerRobot::new(lr, lt).map_err(errors::trailer)
}

/// A simulated trajectory of the robot with a trailer (dense output).
#[pyclass(frozen, module = "hitch", name = "TrailerTrajectory")]
pub(crate) struct PyTrajectory {
    tr: Trajectory,
}

#[pymethods]
impl PyTrajectory {
    /// The start pose ``(x, y, theta, phi)``.
    #[getter]
    fn start(&self) -> (f64, f64, f64, f64) {
        pose4(&self.tr.start())
    }
    /// The final pose ``(x, y, theta, phi)``.
    #[getter]
    fn end(&self) -> (f64, f64, f64, f64) {
        pose4(&self.tr.end())
    }
    /// The time interval ``(t0, t1)``.
    #[getter]
    fn span(&self) -> (f64, f64) {
        self.tr.span()
    }
    /// The first time with ``|phi| > phi_max`` if a limit was given, else None.
    #[getter]
    fn phi_violation(&self) -> Option<f64> {
        self.tr.phi_violation()
    }
    /// The pose at time ``t`` in the interval.
    fn pose_at(&self, t: f64) -> PyResult<(f64, f64, f64, f64)> {
        self.tr
            .pose_at(t)
            .map(|q| pose4(&q))
            .map_err(errors::trailer)
    }
    /// ``n`` ≥ 2 equally spaced samples, shape (n, 5): t, x, y, theta, phi.
    #[pyo3(signature = (n = 200))]
    fn sample<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        check_n(n)?;
        let flat = self
            .tr
            .sample(n)
            .into_iter()
            .flat_map(|(t, q)| [t, q.x, q.y, q.theta, q.phi])
            .collect();
        array(py, flat, 5)
    }
    fn __repr__(&self) -> String {
        let (t0, t1) = self.tr.span();
        format!(
            "TrailerTrajectory(span=({t0}, {t1}), start={:?}, end={:?})",
            pose4(&self.tr.start()),
            pose4(&self.tr.end())
        )
    }
}

/// Integrates the control table ``t, u1, u2`` (1-D arrays of equal length,
/// ``t`` strictly increasing) for the robot with hitch offset ``lr`` and
/// trailer length ``lt`` from ``start = (x, y, theta, phi)`` (default the origin).
#[pyfunction]
#[pyo3(signature = (t, u1, u2, *, lr, lt, start = None, interpolation = "linear", tol = 1e-12, phi_max = None))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    t: &Bound<'_, PyAny>,
    u1: &Bound<'_, PyAny>,
    u2: &Bound<'_, PyAny>,
    lr: f64,
    lt: f64,
    start: Option<&Bound<'_, PyAny>>,
    interpolation: &str,
    tol: f64,
    phi_max: Option<f64>,
) -> PyResult<PyTrajectory> {
    let t: Vec<f64> = errors::arg(t, "controls", "a sequence of times t")?;
    let u1: Vec<f64> = errors::arg(u1, "controls", "a sequence of controls u1")?;
    let u2: Vec<f64> = errors::arg(u2, "controls", "a sequence of controls u2")?;
    let start: [f64; 4] = match start {
        Some(s) => errors::arg(s, "start", "a pose (x, y, theta, phi)")?,
        None => [0.0; 4],
    };
    let r = robot(lr, lt)?;
    let interp = match interpolation {
        "linear" => Interpolation::Linear,
        "constant" => Interpolation::Constant,
        s => {
            return Err(errors::invalid(
                "interpolation",
                format!("expected 'linear' or 'constant', got {s:?}"),
            ));
        }
    };
    if !(tol.is_finite() && tol > 0.0) {
        return Err(errors::invalid(
            "tol",
            format!("tol = {tol} must be finite and > 0"),
        ));
    }
    let table = ControlTable::new(t, u1, u2, interp).map_err(errors::trailer)?;
    let mut o = SimOptions::default().with_tolerance(tol);
    if let Some(p) = phi_max {
        o = o.with_phi_max(p);
    }
    py.detach(|| r.simulate_with(tpose(start), &table, &o))
        .map(|tr| PyTrajectory { tr })
        .map_err(errors::trailer)
}

/// Controls and path of a plan sampled at a fixed step.
#[pyclass(frozen, module = "hitch", name = "TrailerSamples")]
pub(crate) struct PySamples {
    /// Times, shape (N,); a switching time appears twice.
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// u₁(t), shape (N,).
    #[pyo3(get)]
    u1: Py<PyArray1<f64>>,
    /// u₂(t), shape (N,).
    #[pyo3(get)]
    u2: Py<PyArray1<f64>>,
    /// The path, shape (N, 5): t, x, y, theta, phi.
    #[pyo3(get)]
    path: Py<PyArray2<f64>>,
}

#[pymethods]
impl PySamples {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!("TrailerSamples(n={})", self.t.bind(py).len().unwrap_or(0))
    }
    fn __len__(&self, py: Python<'_>) -> usize {
        self.t.bind(py).len().unwrap_or(0)
    }
}

/// A plan of the robot with a trailer between two poses (no obstacles).
#[pyclass(frozen, module = "hitch", name = "TrailerPlan")]
pub(crate) struct PyPlan {
    p: Plan,
}

#[pymethods]
impl PyPlan {
    /// The cost ∫√(u₁² + u₂²) (the length of the motion).
    #[getter]
    fn cost(&self) -> f64 {
        self.p.cost
    }
    /// The weighted cost ∫√(u₁² + α²u₂²).
    #[getter]
    fn weighted_cost(&self) -> f64 {
        self.p.weighted_cost
    }
    /// End error: max norm of reached − goal, angles mod 2π.
    #[getter]
    fn error(&self) -> f64 {
        self.p.error
    }
    /// The start pose ``(x, y, theta, phi)``.
    #[getter]
    fn start(&self) -> (f64, f64, f64, f64) {
        pose4(&self.p.start)
    }
    /// The goal pose.
    #[getter]
    fn goal(&self) -> (f64, f64, f64, f64) {
        pose4(&self.p.goal)
    }
    /// The pose reached by simulating the plan on the true system.
    #[getter]
    fn reached(&self) -> (f64, f64, f64, f64) {
        pose4(&self.p.reached)
    }
    /// ``"nilpotent"``, ``"improved"``, ``"exact"`` or ``"optimal"``.
    #[getter]
    fn method(&self) -> &'static str {
        self.p.method.name()
    }
    /// The weight α.
    #[getter]
    fn alpha(&self) -> f64 {
        self.p.alpha
    }
    /// The duration (control time; unit speed).
    #[getter]
    fn duration(&self) -> f64 {
        self.p.duration()
    }
    /// Number of pieces (an optimal plan is one normal extremal).
    #[getter]
    fn pieces(&self) -> usize {
        if self.p.extremal.is_some() {
            1
        } else {
            self.p.pieces.len()
        }
    }
    /// Intermediate poses between the pieces.
    #[getter]
    fn via(&self) -> Vec<(f64, f64, f64, f64)> {
        self.p.via.iter().map(pose4).collect()
    }
    /// Number of cusps (sign changes of u₁).
    #[getter]
    fn cusps(&self) -> PyResult<usize> {
        self.p.cusps().map_err(errors::planner)
    }
    /// Wall-clock seconds of planning (informative only).
    #[getter]
    fn seconds(&self) -> f64 {
        self.p.seconds
    }
    /// Controls and path at a step ≤ ``dt`` (as the CLI's JSON).
    #[pyo3(signature = (dt = 1e-3))]
    fn sample(&self, py: Python<'_>, dt: f64) -> PyResult<PySamples> {
        if !(dt.is_finite() && dt > 0.0) || self.p.duration() / dt > MAX_SAMPLES {
            return Err(errors::invalid(
                "dt",
                format!("dt = {dt} must be finite, > 0 and give at most 1e7 samples"),
            ));
        }
        let s: Samples = py.detach(|| self.p.sample(dt)).map_err(errors::planner)?;
        let flat: Vec<f64> = s.path.iter().flatten().copied().collect();
        Ok(PySamples {
            t: s.t.into_pyarray(py).unbind(),
            u1: s.u1.into_pyarray(py).unbind(),
            u2: s.u2.into_pyarray(py).unbind(),
            path: array(py, flat, 5)?.unbind(),
        })
    }
    fn __repr__(&self) -> String {
        format!(
            "TrailerPlan(method='{}', cost={}, error={:e}, pieces={}, start={:?}, goal={:?})",
            self.p.method.name(),
            self.p.cost,
            self.p.error,
            self.pieces(),
            pose4(&self.p.start),
            pose4(&self.p.goal)
        )
    }
}

fn options(
    method: &str,
    coords: &str,
    alpha: f64,
    phi_max: Option<f64>,
    seed: u64,
) -> PyResult<PlanOptions> {
    let method = match method {
        "nilpotent" => Method::Nilpotent,
        "improved" => Method::Improved,
        "exact" => Method::Exact,
        "optimal" => Method::Optimal,
        m => {
            return Err(errors::invalid(
                "method",
                format!("expected 'nilpotent', 'improved', 'exact' or 'optimal', got {m:?}"),
            ));
        }
    };
    let coords = match coords {
        "paper" => Coords::Paper,
        "privileged" => Coords::Privileged,
        c => {
            return Err(errors::invalid(
                "coords",
                format!("expected 'paper' or 'privileged', got {c:?}"),
            ));
        }
    };
    Ok(PlanOptions {
        method,
        coords,
        alpha,
        phi_max,
        seed,
        ..PlanOptions::default()
    })
}

/// Plans a motion of the robot with a trailer from ``start`` to ``goal``
/// (``(x, y, theta, phi)``, no obstacles): the options of ``hitch park``.
#[pyfunction]
#[pyo3(signature = (start, goal, *, lr, lt, method = "exact", coords = "privileged", alpha = 1.0, phi_max = None, seed = 0))]
#[allow(clippy::too_many_arguments)]
fn park(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    lr: f64,
    lt: f64,
    method: &str,
    coords: &str,
    alpha: f64,
    phi_max: Option<f64>,
    seed: u64,
) -> PyResult<PyPlan> {
    let start: [f64; 4] = errors::arg(start, "start", "a pose (x, y, theta, phi)")?;
    let goal: [f64; 4] = errors::arg(goal, "goal", "a pose (x, y, theta, phi)")?;
    let o = options(method, coords, alpha, phi_max, seed)?;
    let r = robot(lr, lt)?;
    py.detach(|| {
        if o.method == Method::Optimal {
            hitch_planner::warm_up();
        }
        hitch_planner::plan(&r, &tpose(start), &tpose(goal), &o)
    })
    .map(|p| PyPlan { p })
    .map_err(errors::planner)
}

/// Changes the trailer angle only, from ``from_phi`` to ``to_phi`` at
/// x = y = theta = 0: the options of ``hitch repark``.
#[pyfunction]
#[pyo3(signature = (from_phi, to_phi, *, lr, lt, method = "exact", coords = "privileged", alpha = 1.0, phi_max = None, seed = 0))]
#[allow(clippy::too_many_arguments)]
fn repark(
    py: Python<'_>,
    from_phi: f64,
    to_phi: f64,
    lr: f64,
    lt: f64,
    method: &str,
    coords: &str,
    alpha: f64,
    phi_max: Option<f64>,
    seed: u64,
) -> PyResult<PyPlan> {
    let o = options(method, coords, alpha, phi_max, seed)?;
    let r = robot(lr, lt)?;
    py.detach(|| {
        if o.method == Method::Optimal {
            hitch_planner::warm_up();
        }
        hitch_planner::repark_plan(&r, from_phi, to_phi, &o)
    })
    .map(|p| PyPlan { p })
    .map_err(errors::planner)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrajectory>()?;
    m.add_class::<PySamples>()?;
    m.add_class::<PyPlan>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(park, m)?)?;
    m.add_function(wrap_pyfunction!(repark, m)?)?;
    Ok(())
}
