//! The Engel solver (the nilpotent approximation of the trailer robot) and
//! the SE(2) / elastica solvers.

use hitch_engel::{Geodesic, Multiplicity, Point};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

use crate::errors;

/// The certificate of an optimal Engel geodesic.
#[pyclass(frozen, module = "hitch", name = "EngelCertificate")]
pub(crate) struct Certificate {
    /// Relative end-point residual (weights 1, 1, 2, 3 of the homogeneous norm).
    #[pyo3(get)]
    residual: f64,
    /// The class of the covector, ``"C1"`` … ``"C7"``.
    #[pyo3(get, name = "class_")]
    class: &'static str,
    /// The modulus k (C1, C2; 1 on C3, 0 on C4), or None.
    #[pyo3(get)]
    modulus: Option<f64>,
    /// The cut time of the covector (may be inf).
    #[pyo3(get)]
    cut_time: f64,
    /// length / cut time, in [0, 1]: the geodesic is optimal up to its cut time.
    #[pyo3(get)]
    t_over_tcut: f64,
    /// Levenberg–Marquardt iterations of the accepted start.
    #[pyo3(get)]
    iterations: usize,
    /// Number of starts tried.
    #[pyo3(get)]
    starts: usize,
    /// ``"unique"``, ``"finite:N"`` (a Maxwell point with N minimizers) or ``"continuum"``.
    #[pyo3(get)]
    multiplicity: String,
    /// The solver stage that found it.
    #[pyo3(get)]
    stage: &'static str,
}

#[pymethods]
impl Certificate {
    fn __repr__(&self) -> String {
        format!(
            "EngelCertificate(residual={:e}, class_='{}', t_over_tcut={}, stage='{}', multiplicity='{}')",
            self.residual, self.class, self.t_over_tcut, self.stage, self.multiplicity
        )
    }
}

/// An optimal geodesic of the Engel group from the origin to a point
/// ``(x, y, z, v)``, unit speed, time = length.
#[pyclass(frozen, module = "hitch", name = "EngelGeodesic")]
pub(crate) struct EngelGeodesic {
    g: Geodesic,
}

#[pymethods]
impl EngelGeodesic {
    /// The length (sub-Riemannian distance from the origin, = the final time).
    #[getter]
    fn length(&self) -> f64 {
        self.g.length()
    }
    /// The class of the covector, ``"C1"`` … ``"C7"``.
    #[getter]
    fn class_(&self) -> &'static str {
        self.g.certificate().class.name()
    }
    /// The initial covector ``(theta, c, alpha)``.
    #[getter]
    fn covector(&self) -> (f64, f64, f64) {
        let c = self.g.covector();
        (c.theta, c.c, c.alpha)
    }
    /// The target as given.
    #[getter]
    fn target(&self) -> Point {
        self.g.target()
    }
    /// The certificate: residual, class, cut time, stage, multiplicity.
    #[getter]
    fn certificate(&self) -> Certificate {
        let c = self.g.certificate();
        Certificate {
            residual: c.residual,
            class: c.class.name(),
            modulus: c.modulus,
            cut_time: c.cut_time,
            t_over_tcut: c.t_over_tcut,
            iterations: c.iterations,
            starts: c.starts,
            multiplicity: match c.multiplicity {
                Multiplicity::Unique => "unique".into(),
                Multiplicity::Finite(n) => format!("finite:{n}"),
                Multiplicity::Continuum => "continuum".into(),
            },
            stage: c.stage.name(),
        }
    }
    /// The controls ``(u1, u2)`` at time ``t`` (clamped to [0, length]).
    fn controls(&self, t: f64) -> PyResult<(f64, f64)> {
        if t.is_nan() {
            return Err(errors::invalid("t", "t is NaN"));
        }
        Ok(self.g.controls_at(t))
    }
    /// The point ``(x, y, z, v)`` at time ``t`` (clamped to [0, length]).
    fn point_at(&self, t: f64) -> PyResult<Point> {
        if t.is_nan() {
            return Err(errors::invalid("t", "t is NaN"));
        }
        Ok(self.g.point_at(t))
    }
    /// ``n`` ≥ 2 equally spaced samples, shape (n, 7): t, x, y, z, v, u1, u2.
    #[pyo3(signature = (n = 200))]
    fn sample<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        check_n(n)?;
        let l = self.g.length();
        let mut flat = Vec::with_capacity(7 * n);
        for i in 0..n {
            let t = if i == n - 1 {
                l
            } else {
                l * i as f64 / (n - 1) as f64
            };
            let q = self.g.point_at(t);
            let (u1, u2) = self.g.controls_at(t);
            flat.extend([t, q[0], q[1], q[2], q[3], u1, u2]);
        }
        array(py, flat, 7)
    }
    fn __repr__(&self) -> String {
        let q = self.g.target();
        format!(
            "EngelGeodesic(length={}, class_='{}', target=({}, {}, {}, {}))",
            self.g.length(),
            self.class_(),
            q[0],
            q[1],
            q[2],
            q[3]
        )
    }
}

/// Sample counts: 2 ≤ n ≤ 10⁷.
pub(crate) fn check_n(n: usize) -> PyResult<()> {
    if (2..=10_000_000).contains(&n) {
        Ok(())
    } else {
        Err(errors::invalid(
            "n",
            format!("need 2 <= n <= 10^7 samples, got {n}"),
        ))
    }
}

/// A row-major (len/cols, cols) array.
pub(crate) fn array(
    py: Python<'_>,
    flat: Vec<f64>,
    cols: usize,
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let rows = flat.len() / cols;
    Array2::from_shape_vec((rows, cols), flat)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| errors::invalid("n", e.to_string()))
}

/// The optimal Engel geodesic from the origin to ``point = (x, y, z, v)``.
#[pyfunction]
fn engel_solve(py: Python<'_>, point: &Bound<'_, PyAny>) -> PyResult<EngelGeodesic> {
    let point: Point = errors::arg(point, "point", "a point (x, y, z, v)")?;
    py.detach(|| hitch_engel::solve(point))
        .map(|g| EngelGeodesic { g })
        .map_err(errors::engel)
}

/// All optimal Engel geodesics to ``point`` (several at a Maxwell point).
#[pyfunction]
fn engel_solve_all(py: Python<'_>, point: &Bound<'_, PyAny>) -> PyResult<Vec<EngelGeodesic>> {
    let point: Point = errors::arg(point, "point", "a point (x, y, z, v)")?;
    py.detach(|| hitch_engel::solve_all(point))
        .map(|v| v.into_iter().map(|g| EngelGeodesic { g }).collect())
        .map_err(errors::engel)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<EngelGeodesic>()?;
    m.add_class::<Certificate>()?;
    m.add_function(wrap_pyfunction!(engel_solve, m)?)?;
    m.add_function(wrap_pyfunction!(engel_solve_all, m)?)?;
    Ok(())
}
