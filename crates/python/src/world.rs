//! Planning among obstacles: a scenario (TOML file or dict) in, the plan out.

use std::path::{Path, PathBuf};

use hitch_motion::{CarMethod, Options, Plan, TrailerMethod};
use hitch_world::{Scenario, Vehicle};
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::engel::array;
use crate::errors::{self, Kind};
use crate::trailer::MAX_SAMPLES;

/// A Python value (dict, list, str, int, float, bool) as TOML.
fn to_toml(v: &Bound<'_, PyAny>, path: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return match v.extract::<i64>() {
            Ok(i) => Ok(toml::Value::Integer(i)),
            Err(_) => Err(errors::invalid(path, "integer out of range")),
        };
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let k: String = k
                .extract()
                .map_err(|_| errors::invalid(path, "dict keys must be strings"))?;
            let sub = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            t.insert(k, to_toml(&x, &sub)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            a.push(to_toml(&x?, &format!("{path}[{i}]"))?);
        }
        return Ok(toml::Value::Array(a));
    }
    // NumPy scalars and arrays: through their Python equivalents.
    if v.hasattr("tolist")? {
        let inner = v.call_method0("tolist")?;
        if !inner.is(v) {
            return to_toml(&inner, path);
        }
    }
    let ty = v.get_type().name()?.to_string();
    Err(errors::invalid(
        if path.is_empty() { "scenario" } else { path },
        format!("cannot write a {ty} in TOML"),
    ))
}

fn load(scenario: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    if let Ok(d) = scenario.cast::<PyDict>() {
        let v = to_toml(d.as_any(), "")?;
        let text = toml::to_string(&v)
            .map_err(|e| errors::error(Kind::Scenario, "scenario", &e.to_string()))?;
        return Scenario::from_toml(&text, Path::new("."), "<dict>").map_err(errors::world);
    }
    let path: PathBuf = scenario.extract().map_err(|_| {
        errors::invalid("scenario", "expected a path (str or os.PathLike) or a dict")
    })?;
    Scenario::from_file(&path).map_err(errors::world)
}

/// A plan among obstacles: a car (Reeds–Shepp pieces) or a robot with a
/// trailer (motions of exact steering).
#[pyclass(frozen, module = "hitch", name = "ScenarioPlan")]
pub(crate) struct ScenarioPlan {
    plan: Plan,
    name: String,
}

#[pymethods]
impl ScenarioPlan {
    /// ``"car"`` or ``"trailer"``.
    #[getter]
    fn vehicle(&self) -> &'static str {
        match self.plan {
            Plan::Car(_) => "car",
            Plan::Trailer(_) => "trailer",
            Plan::Truck(_) => "truck",
        }
    }
    /// The scenario's name.
    #[getter]
    fn scenario(&self) -> &str {
        &self.name
    }
    /// The cost: a car's length (m); a trailer's ∫√(u₁² + u₂²).
    #[getter]
    fn cost(&self) -> f64 {
        match &self.plan {
            Plan::Car(p) => p.length,
            Plan::Trailer(p) => p.cost,
            Plan::Truck(p) => p.cost,
        }
    }
    /// Number of cusps (gear changes).
    #[getter]
    fn cusps(&self) -> usize {
        match &self.plan {
            Plan::Car(p) => p.cusps,
            Plan::Trailer(p) => p.cusps,
            Plan::Truck(p) => p.cusps,
        }
    }
    /// Clearance to the obstacles, ``(sampled, certified)`` in metres: the
    /// least over the samples, and a proven lower bound over the whole path.
    #[getter]
    fn clearance(&self) -> (f64, f64) {
        let c = match &self.plan {
            Plan::Car(p) => p.clearance,
            Plan::Trailer(p) => p.clearance,
            Plan::Truck(p) => p.clearance,
        };
        (c.sampled, c.certified)
    }
    /// Whether the user's time limit cut the search short.
    #[getter]
    fn timed_out(&self) -> bool {
        match &self.plan {
            Plan::Car(p) => p.timed_out,
            Plan::Trailer(p) => p.timed_out,
            Plan::Truck(_) => false,
        }
    }
    /// Wall-clock seconds of planning (informative only).
    #[getter]
    fn seconds(&self) -> f64 {
        match &self.plan {
            Plan::Car(p) => p.seconds,
            Plan::Trailer(p) => p.seconds,
            Plan::Truck(p) => p.seconds,
        }
    }
    /// Car: the Reeds–Shepp words of the pieces; trailer: empty.
    #[getter]
    fn words(&self) -> Vec<String> {
        match &self.plan {
            Plan::Car(p) => p
                .pieces
                .iter()
                .map(|x| x.word().as_str().to_owned())
                .collect(),
            Plan::Trailer(_) | Plan::Truck(_) => vec![],
        }
    }
    /// The trajectory at a fixed spacing: a car's poses every ``step``
    /// metres of arc length, shape (N, 3) with x, y, theta; a trailer's
    /// every ``step`` of control time, shape (N, 5) with t, x, y, theta, phi.
    #[pyo3(signature = (step = 0.05))]
    fn sample<'py>(&self, py: Python<'py>, step: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let total = self.cost().max(1.0);
        if !(step.is_finite() && step > 0.0) || total / step > MAX_SAMPLES {
            return Err(errors::invalid(
                "step",
                format!("step = {step} must be finite, > 0 and give at most 1e7 samples"),
            ));
        }
        match &self.plan {
            Plan::Car(p) => {
                let v = p.sample(step).map_err(errors::motion)?;
                array(py, v.iter().flat_map(|q| [q.x, q.y, q.theta]).collect(), 3)
            }
            Plan::Trailer(p) => {
                let v = py.detach(|| p.sample(step)).map_err(errors::motion)?;
                array(
                    py,
                    v.iter()
                        .flat_map(|(t, q)| [*t, q.x, q.y, q.theta, q.phi])
                        .collect(),
                    5,
                )
            }
            Plan::Truck(p) => array(
                py,
                p.sample(step)
                    .iter()
                    .flat_map(|(s, q, _, _)| [*s, q.x, q.y, q.theta, q.phi])
                    .collect(),
                5,
            ),
        }
    }
    /// The path at a fixed arc-length spacing ``ds`` (metres of the
    /// reference point: the car's or the robot's rear-axle midpoint),
    /// segment ends and cusps always included, with a speed profile under
    /// ``v_max`` (forward, m/s), ``v_reverse`` (m/s) and ``a_max`` (m/s²)
    /// that stops at every cusp. Returns a dict of 1-D arrays: ``s`` (m),
    /// ``x``, ``y`` (m), ``theta`` (rad), ``kappa`` (1/m), ``gear`` (±1),
    /// ``t`` (s), ``v`` (m/s, signed), ``a`` (m/s²), and for a trailer
    /// ``phi`` (rad).
    #[pyo3(signature = (ds = 0.1, *, v_max = 1.0, v_reverse = 0.5, a_max = 0.5))]
    fn trajectory<'py>(
        &self,
        py: Python<'py>,
        ds: f64,
        v_max: f64,
        v_reverse: f64,
        a_max: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let total = match &self.plan {
            Plan::Car(p) => p.length,
            Plan::Trailer(p) => p.cost,
            Plan::Truck(p) => p.length,
        }
        .max(1.0);
        if !(ds.is_finite() && ds > 0.0) || total / ds > MAX_SAMPLES {
            return Err(errors::invalid(
                "ds",
                format!("ds = {ds} must be finite, > 0 and give at most 1e7 samples"),
            ));
        }
        let limits = hitch_core::trajectory::Limits {
            v_forward: v_max,
            v_reverse,
            a_max,
            ..hitch_core::trajectory::Limits::default()
        };
        let mut tr = py
            .detach(|| self.plan.trajectory(ds))
            .map_err(|e| errors::invalid("ds", e.to_string()))?;
        tr.time_parametrize(&limits)
            .map_err(|e| errors::invalid("limits", e.to_string()))?;
        let rows = tr.samples();
        let col = |f: &dyn Fn(&hitch_core::trajectory::Sample) -> f64| {
            rows.iter().map(f).collect::<Vec<f64>>().into_pyarray(py)
        };
        let d = PyDict::new(py);
        d.set_item("s", col(&|p| p.s))?;
        d.set_item("x", col(&|p| p.x))?;
        d.set_item("y", col(&|p| p.y))?;
        d.set_item("theta", col(&|p| p.theta))?;
        d.set_item("kappa", col(&|p| p.kappa))?;
        d.set_item("gear", col(&|p| f64::from(p.gear)))?;
        d.set_item("t", col(&|p| p.t))?;
        d.set_item("v", col(&|p| p.v))?;
        d.set_item("a", col(&|p| p.a))?;
        if matches!(self.plan, Plan::Trailer(_) | Plan::Truck(_)) {
            d.set_item("phi", col(&|p| p.trailer.map_or(f64::NAN, |t| t.phi)))?;
        }
        Ok(d)
    }
    fn __repr__(&self) -> String {
        let (s, c) = self.clearance();
        format!(
            "ScenarioPlan(scenario='{}', vehicle='{}', cost={}, cusps={}, clearance=({s}, {c}))",
            self.name,
            self.vehicle(),
            self.cost(),
            self.cusps()
        )
    }
}

/// Plans the scenario (a TOML file path or a dict of the same content) with
/// the options of ``hitch plan``: ``method`` (car: ``"auto"`` (the
/// default), ``"laumond"``, ``"rrt-connect"``, ``"hybrid-a*"``; trailer:
/// ``"auto"`` (the default), ``"laumond"``, ``"lattice"``,
/// ``"rrt-connect"``, ``"hybrid-a*"``), ``seed``, ``time_limit`` (seconds, the best path so
/// far is returned) and ``margin`` (clearance margin in metres). A map path
/// in a file is relative to the file, in a dict to the current directory.
#[pyfunction]
#[pyo3(signature = (scenario, *, method = None, seed = 0, time_limit = None, margin = 0.02))]
fn plan(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    method: Option<&str>,
    seed: u64,
    time_limit: Option<f64>,
    margin: f64,
) -> PyResult<ScenarioPlan> {
    let sc = load(scenario)?;
    if let Some(t) = time_limit
        && !(t.is_finite() && t > 0.0)
    {
        return Err(errors::invalid(
            "time_limit",
            format!("{t} is not a positive number of seconds"),
        ));
    }
    let trailer = matches!(sc.vehicle, Vehicle::Trailer { .. });
    let defaults = Options::default();
    let (method, trailer_method) = match (trailer, method) {
        (_, None) => (defaults.method, defaults.trailer_method),
        (false, Some(m)) => match CarMethod::from_name(m) {
            Some(c) => (c, defaults.trailer_method),
            None => {
                return Err(errors::invalid(
                    "method",
                    expected(m, CarMethod::ALL.iter().map(|c| c.name()), "car"),
                ));
            }
        },
        (true, Some(m)) => match TrailerMethod::from_name(m) {
            Some(t) => (defaults.method, t),
            None => {
                return Err(errors::invalid(
                    "method",
                    expected(m, TrailerMethod::ALL.iter().map(|t| t.name()), "trailer"),
                ));
            }
        },
    };
    let options = Options {
        seed,
        time_limit,
        margin,
        method,
        trailer_method,
        ..Options::default()
    };
    let name = sc.name.clone();
    py.detach(|| hitch_motion::plan(&sc, &options))
        .map(|plan| ScenarioPlan { plan, name })
        .map_err(errors::motion)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ScenarioPlan>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    Ok(())
}

/// The error text for an unknown method name: the names the vehicle offers.
fn expected<'a>(m: &str, names: impl Iterator<Item = &'a str>, vehicle: &str) -> String {
    let names: Vec<String> = names.map(|n| format!("'{n}'")).collect();
    format!(
        "{m:?}: expected one of {} for a {vehicle} scenario",
        names.join(", ")
    )
}
