//! Car paths: Dubins, Markov and Reeds–Shepp, scalar and batched.

use hitch_car::reeds_shepp::Cost;
use hitch_car::{Gear, Path, Pose, dubins as dub, markov as mk, reeds_shepp as rsh};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use rayon::prelude::*;

use crate::errors;

fn pose(p: [f64; 3]) -> Pose {
    Pose::new(p[0], p[1], p[2])
}

/// A pose argument `(x, y, theta)`.
fn pose3(v: &Bound<'_, PyAny>, field: &str) -> PyResult<Pose> {
    // Fast path: a tuple of three floats (the common call).
    if let Ok(t) = v.cast::<PyTuple>()
        && t.len() == 3
        && let (Ok(x), Ok(y), Ok(th)) = (
            t.get_item(0).and_then(|a| a.extract::<f64>()),
            t.get_item(1).and_then(|a| a.extract::<f64>()),
            t.get_item(2).and_then(|a| a.extract::<f64>()),
        )
    {
        return Ok(Pose::new(x, y, th));
    }
    errors::arg(v, field, "a pose (x, y, theta)").map(pose)
}

/// A shortest path of the car: a start pose, a turning radius and up to five
/// segments (`L`, `S`, `R`, each driven forward or in reverse).
///
/// Lengths are in the units of the poses; angles in radians.
#[pyclass(frozen, module = "hitch", name = "CarPath")]
pub(crate) struct CarPath {
    path: Path,
}

#[pymethods]
impl CarPath {
    /// Total length driven (forward plus reverse), in the units of the poses.
    #[getter]
    fn length(&self) -> f64 {
        self.path.length()
    }
    /// The word, e.g. ``"LSR"`` (Dubins, Markov) or ``"L+S-R-"`` (Reeds–Shepp).
    #[getter]
    fn word(&self) -> String {
        self.path.word().as_str().to_owned()
    }
    /// The segments as ``(steer, gear, length)``: steer ``"L"``, ``"S"`` or
    /// ``"R"``, gear ``+1`` (forward) or ``-1`` (reverse), length ≥ 0.
    #[getter]
    fn segments(&self) -> Vec<(String, i8, f64)> {
        self.path
            .segments()
            .iter()
            .map(|s| {
                (
                    s.steer.letter().to_string(),
                    if s.gear == Gear::Forward { 1 } else { -1 },
                    s.length,
                )
            })
            .collect()
    }
    /// Number of gear changes (cusps).
    #[getter]
    fn cusps(&self) -> usize {
        self.path.cusps()
    }
    /// Length driven forward.
    #[getter]
    fn forward_length(&self) -> f64 {
        self.path.forward_length()
    }
    /// Length driven in reverse.
    #[getter]
    fn reverse_length(&self) -> f64 {
        self.path.reverse_length()
    }
    /// The minimal turning radius of the query.
    #[getter]
    fn radius(&self) -> f64 {
        self.path.radius()
    }
    /// The start pose ``(x, y, theta)``.
    #[getter]
    fn start(&self) -> (f64, f64, f64) {
        let p = self.path.start();
        (p.x, p.y, p.theta)
    }
    /// The end pose ``(x, y, theta)``, integrated in closed form, theta in (−π, π].
    #[getter]
    fn end(&self) -> (f64, f64, f64) {
        let p = self.path.end_pose();
        (p.x, p.y, p.theta)
    }
    /// ``forward length + reverse_factor · reverse length + gear_change · cusps``.
    #[pyo3(signature = (reverse_factor = 1.0, gear_change = 0.0))]
    fn cost(&self, reverse_factor: f64, gear_change: f64) -> f64 {
        self.path.cost(reverse_factor, gear_change)
    }
    /// The pose ``(x, y, theta)`` after arc length ``s`` (clamped to [0, length]).
    fn pose_at(&self, s: f64) -> PyResult<(f64, f64, f64)> {
        if s.is_nan() {
            return Err(errors::invalid("s", format!("arc length s = {s} is NaN")));
        }
        let p = self.path.pose_at(s);
        Ok((p.x, p.y, p.theta))
    }
    /// Poses every ``ds`` of arc length along the path, then the end pose,
    /// as an array of shape (N, 3) with columns x, y, theta (radians).
    fn sample<'py>(&self, py: Python<'py>, ds: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let poses = self.path.sample(ds).map_err(errors::car)?;
        let flat: Vec<f64> = poses.iter().flat_map(|p| [p.x, p.y, p.theta]).collect();
        let a = Array2::from_shape_vec((poses.len(), 3), flat)
            .map_err(|e| errors::invalid("ds", e.to_string()))?;
        Ok(a.into_pyarray(py))
    }
    fn __repr__(&self) -> String {
        let s = self.path.start();
        format!(
            "CarPath(word='{}', length={}, cusps={}, start=({}, {}, {}), radius={})",
            self.path.word().as_str(),
            self.path.length(),
            self.path.cusps(),
            s.x,
            s.y,
            s.theta,
            self.path.radius()
        )
    }
}

fn cost(reverse_factor: f64, gear_change: f64) -> Option<Cost> {
    let c = Cost {
        reverse_factor,
        gear_change,
    };
    (c != Cost::default()).then_some(c)
}

fn rs(start: Pose, goal: Pose, radius: f64, c: Option<Cost>) -> Result<Path, hitch_car::Error> {
    match c {
        None => rsh::shortest(start, goal, radius),
        Some(c) => rsh::shortest_with_cost(start, goal, radius, c),
    }
}

/// The shortest forward path (Dubins 1957) from ``start`` to ``goal``.
#[pyfunction]
#[pyo3(signature = (start, goal, *, radius = 1.0))]
fn dubins(start: &Bound<'_, PyAny>, goal: &Bound<'_, PyAny>, radius: f64) -> PyResult<CarPath> {
    dub::shortest(pose3(start, "start")?, pose3(goal, "goal")?, radius)
        .map(|path| CarPath { path })
        .map_err(errors::car)
}

/// The shortest path forward and in reverse (Reeds–Shepp 1990), or the one
/// of least cost ``forward + reverse_factor · reverse + gear_change · cusps``.
#[pyfunction]
#[pyo3(signature = (start, goal, *, radius = 1.0, reverse_factor = 1.0, gear_change = 0.0))]
fn reeds_shepp(
    start: [f64; 3],
    goal: [f64; 3],
    radius: f64,
    reverse_factor: f64,
    gear_change: f64,
) -> PyResult<CarPath> {
    rs(
        pose(start),
        pose(goal),
        radius,
        cost(reverse_factor, gear_change),
    )
    .map(|path| CarPath { path })
    .map_err(errors::car)
}

/// The shortest forward path to a point, final heading free (Markov 1887).
#[pyfunction]
#[pyo3(signature = (start, goal, *, radius = 1.0))]
fn markov(start: &Bound<'_, PyAny>, goal: &Bound<'_, PyAny>, radius: f64) -> PyResult<CarPath> {
    let g: [f64; 2] = errors::arg(goal, "goal", "a point (x, y)")?;
    mk::shortest(pose3(start, "start")?, g[0], g[1], radius)
        .map(|path| CarPath { path })
        .map_err(errors::car)
}

/// Checks an (N, 3) float64 array; returns its rows.
fn rows(a: &PyReadonlyArray2<'_, f64>, field: &str, n: Option<usize>) -> PyResult<Vec<[f64; 3]>> {
    let shape = a.shape();
    if shape[1] != 3 {
        return Err(errors::invalid(
            field,
            format!("expected an array of shape (N, 3), got {shape:?}"),
        ));
    }
    if let Some(n) = n
        && shape[0] != n
    {
        return Err(errors::invalid(
            field,
            format!("expected {n} rows like `starts`, got {}", shape[0]),
        ));
    }
    let v = a.as_array();
    Ok(v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
}

/// Rows per rayon task of the batched queries.
const CHUNK: usize = 512;

/// Lengths, and the words when asked.
type Batch<'py> = (Bound<'py, PyArray1<f64>>, Option<Bound<'py, PyList>>);

/// The batched form of `dubins` / `reeds_shepp` (`model` "dubins" or
/// "reeds_shepp"): lengths, and words when asked, of every row pair, on
/// rayon with the GIL released. The first failing row (lowest index) is
/// the error, its field `starts[i]` / `goals[i]` / `radius`.
#[pyfunction]
#[pyo3(signature = (model, starts, goals, radius, reverse_factor, gear_change, words))]
#[allow(clippy::too_many_arguments)]
fn _car_batch<'py>(
    py: Python<'py>,
    model: &str,
    starts: PyReadonlyArray2<'py, f64>,
    goals: PyReadonlyArray2<'py, f64>,
    radius: f64,
    reverse_factor: f64,
    gear_change: f64,
    words: bool,
) -> PyResult<Batch<'py>> {
    let s = rows(&starts, "starts", None)?;
    let g = rows(&goals, "goals", Some(s.len()))?;
    let c = cost(reverse_factor, gear_change);
    let is_rs = match model {
        "dubins" => false,
        "reeds_shepp" => true,
        m => return Err(errors::invalid("model", format!("unknown model {m:?}"))),
    };
    let solve = |a: &[f64; 3], b: &[f64; 3]| {
        if is_rs {
            rs(pose(*a), pose(*b), radius, c)
        } else {
            dub::shortest(pose(*a), pose(*b), radius)
        }
    };
    type Out = Result<(Vec<f64>, Vec<Option<hitch_car::Word>>), (usize, hitch_car::Error)>;
    let out: Out = py.detach(|| {
        // Each chunk writes its rows in place and reports its first error;
        // the least failing index wins, whatever the scheduling.
        let n = s.len();
        let mut lengths = vec![0.0; n];
        let mut ws = vec![None; if words { n } else { 0 }];
        let first_error = if words {
            lengths
                .par_chunks_mut(CHUNK)
                .zip(ws.par_chunks_mut(CHUNK))
                .enumerate()
                .filter_map(|(c, (l, w))| {
                    for (j, (l, w)) in l.iter_mut().zip(w).enumerate() {
                        let i = c * CHUNK + j;
                        match solve(&s[i], &g[i]) {
                            Ok(p) => {
                                *l = p.length();
                                *w = Some(p.word());
                            }
                            Err(e) => return Some((i, e)),
                        }
                    }
                    None
                })
                .min_by_key(|(i, _)| *i)
        } else {
            lengths
                .par_chunks_mut(CHUNK)
                .enumerate()
                .filter_map(|(c, l)| {
                    for (j, l) in l.iter_mut().enumerate() {
                        let i = c * CHUNK + j;
                        match solve(&s[i], &g[i]) {
                            Ok(p) => *l = p.length(),
                            Err(e) => return Some((i, e)),
                        }
                    }
                    None
                })
                .min_by_key(|(i, _)| *i)
        };
        match first_error {
            Some(e) => Err(e),
            None => Ok((lengths, ws)),
        }
    });
    match out {
        Ok((lengths, ws)) => {
            let w = if words {
                Some(PyList::new(
                    py,
                    ws.iter().map(|w| w.as_ref().map_or("", |w| w.as_str())),
                )?)
            } else {
                None
            };
            Ok((lengths.into_pyarray(py), w))
        }
        Err((i, e)) => {
            let err = errors::car(e);
            // Name the row: `starts[i]` / `goals[i]`.
            let v = err.value(py);
            let field: String = v.getattr("field")?.extract()?;
            let field = match field.as_str() {
                "start" => format!("starts[{i}]"),
                "goal" => format!("goals[{i}]"),
                f => f.to_owned(),
            };
            v.setattr("field", &field)?;
            v.setattr("args", (format!("{field}: {}", v.getattr("reason")?),))?;
            Err(err)
        }
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CarPath>()?;
    m.add_function(wrap_pyfunction!(dubins, m)?)?;
    m.add_function(wrap_pyfunction!(reeds_shepp, m)?)?;
    m.add_function(wrap_pyfunction!(markov, m)?)?;
    m.add_function(wrap_pyfunction!(_car_batch, m)?)?;
    Ok(())
}
