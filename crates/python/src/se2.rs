//! The differential-drive robot (SR geodesics on SE(2)) and Euler elasticae.

use hitch_se2::elastica::{Elastica, ElasticaSolution};
use hitch_se2::se2::{Se2Geodesic, Se2Solution};
use hitch_se2::{Pose, elastica, se2};
use numpy::PyArray2;
use pyo3::prelude::*;

use crate::engel::{array, check_n};
use crate::errors;

fn tuple(p: Pose) -> (f64, f64, f64) {
    (p.x, p.y, p.theta)
}

fn poses(py: Python<'_>, v: Vec<Pose>) -> PyResult<Bound<'_, PyArray2<f64>>> {
    array(py, v.iter().flat_map(|p| [p.x, p.y, p.theta]).collect(), 3)
}

/// A geodesic of the SE(2) problem (length ∫√(u₁² + α²u₂²)) from the origin.
#[pyclass(frozen, module = "hitch", name = "Se2Geodesic")]
pub(crate) struct Geodesic {
    g: Se2Geodesic,
}

#[pymethods]
impl Geodesic {
    /// The length (the sub-Riemannian distance for a minimizer).
    #[getter]
    fn length(&self) -> f64 {
        self.g.length()
    }
    /// The class of the covector (``"Oscillation"``, ``"Rotation"``, ...).
    #[getter]
    fn class_(&self) -> String {
        format!("{:?}", self.g.class())
    }
    /// The modulus k of the elliptic class, or None.
    #[getter]
    fn modulus(&self) -> Option<f64> {
        self.g.modulus()
    }
    /// The end pose ``(x, y, theta)``.
    #[getter]
    fn end(&self) -> (f64, f64, f64) {
        tuple(self.g.end())
    }
    /// Arc lengths of the cusps (sign changes of u₁).
    #[getter]
    fn cusps(&self) -> Vec<f64> {
        self.g.cusps()
    }
    /// The pose at arc length ``s``.
    fn pose_at(&self, s: f64) -> PyResult<(f64, f64, f64)> {
        if !s.is_finite() {
            return Err(errors::invalid("s", format!("s = {s} is not finite")));
        }
        Ok(tuple(self.g.point_at(s)))
    }
    /// The controls ``(u1, u2)`` at arc length ``s``.
    fn controls(&self, s: f64) -> PyResult<(f64, f64)> {
        if !s.is_finite() {
            return Err(errors::invalid("s", format!("s = {s} is not finite")));
        }
        Ok(self.g.controls_at(s))
    }
    /// ``n`` ≥ 2 equally spaced poses, shape (n, 3).
    #[pyo3(signature = (n = 200))]
    fn sample<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        check_n(n)?;
        poses(py, self.g.sample(n - 1))
    }
    fn __repr__(&self) -> String {
        format!(
            "Se2Geodesic(length={}, class_='{:?}', end={:?})",
            self.g.length(),
            self.g.class(),
            tuple(self.g.end())
        )
    }
}

/// All minimizers of the SE(2) problem to a goal.
#[pyclass(frozen, module = "hitch", name = "Se2Solution")]
pub(crate) struct Solution {
    s: Se2Solution,
}

#[pymethods]
impl Solution {
    /// The sub-Riemannian distance.
    #[getter]
    fn distance(&self) -> f64 {
        self.s.distance()
    }
    /// Every minimizer (two or more on the cut locus).
    #[getter]
    fn minimizers(&self) -> Vec<Geodesic> {
        self.s
            .minimizers()
            .iter()
            .map(|g| Geodesic { g: *g })
            .collect()
    }
    /// The first minimizer.
    #[getter]
    fn best(&self) -> Geodesic {
        Geodesic { g: *self.s.best() }
    }
    /// The solver stage that found the best minimizer.
    #[getter]
    fn stage(&self) -> String {
        format!("{:?}", self.s.stage())
    }
    fn __repr__(&self) -> String {
        format!(
            "Se2Solution(distance={}, minimizers={}, target={:?}, alpha={})",
            self.s.distance(),
            self.s.minimizers().len(),
            tuple(self.s.target()),
            self.s.alpha()
        )
    }
}

/// An Euler elastica (energy ∫u², u₁ = 1, fixed length) from the origin.
#[pyclass(frozen, module = "hitch", name = "Elastica")]
pub(crate) struct PyElastica {
    e: Elastica,
}

#[pymethods]
impl PyElastica {
    /// The length L.
    #[getter]
    fn length(&self) -> f64 {
        self.e.length()
    }
    /// The energy ∫₀ᴸ u₂² (no factor ½).
    #[getter]
    fn energy(&self) -> f64 {
        self.e.energy()
    }
    /// The class (``"Oscillation"``, ``"Rotation"``, ...).
    #[getter]
    fn class_(&self) -> String {
        format!("{:?}", self.e.class())
    }
    /// The end pose ``(x, y, theta)``.
    #[getter]
    fn end(&self) -> (f64, f64, f64) {
        tuple(self.e.end())
    }
    /// Whether it is stable (no conjugate point before L).
    #[getter]
    fn is_stable(&self) -> bool {
        self.e.is_stable()
    }
    /// The curvature u₂ at arc length ``s``.
    fn curvature(&self, s: f64) -> PyResult<f64> {
        if !s.is_finite() {
            return Err(errors::invalid("s", format!("s = {s} is not finite")));
        }
        Ok(self.e.curvature_at(s))
    }
    /// ``n`` ≥ 2 equally spaced poses, shape (n, 3).
    #[pyo3(signature = (n = 200))]
    fn sample<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        check_n(n)?;
        poses(py, self.e.sample(n - 1))
    }
    fn __repr__(&self) -> String {
        format!(
            "Elastica(length={}, energy={}, class_='{:?}', end={:?})",
            self.e.length(),
            self.e.energy(),
            self.e.class(),
            tuple(self.e.end())
        )
    }
}

/// The optimal elasticae to a goal.
#[pyclass(frozen, module = "hitch", name = "ElasticaSolution")]
pub(crate) struct PyElasticaSolution {
    s: ElasticaSolution,
}

#[pymethods]
impl PyElasticaSolution {
    /// The least energy.
    #[getter]
    fn energy(&self) -> f64 {
        self.s.energy()
    }
    /// Every optimum (several at a Maxwell point).
    #[getter]
    fn optima(&self) -> Vec<PyElastica> {
        self.s
            .optima()
            .iter()
            .map(|e| PyElastica { e: *e })
            .collect()
    }
    /// The first optimum.
    #[getter]
    fn best(&self) -> PyElastica {
        PyElastica { e: *self.s.best() }
    }
    /// The solver stage that found the best optimum.
    #[getter]
    fn stage(&self) -> String {
        format!("{:?}", self.s.stage())
    }
    fn __repr__(&self) -> String {
        format!(
            "ElasticaSolution(energy={}, optima={}, stage='{:?}')",
            self.s.energy(),
            self.s.optima().len(),
            self.s.stage()
        )
    }
}

/// All minimizers of the SE(2) problem from the origin to ``goal``.
#[pyfunction]
#[pyo3(signature = (goal, *, alpha = 1.0))]
fn se2_solve(py: Python<'_>, goal: &Bound<'_, PyAny>, alpha: f64) -> PyResult<Solution> {
    let goal: [f64; 3] = errors::arg(goal, "goal", "a pose (x, y, theta)")?;
    let g = Pose::new(goal[0], goal[1], goal[2]);
    py.detach(|| se2::solve(g, alpha))
        .map(|s| Solution { s })
        .map_err(errors::se2)
}

/// The optimal elasticae of ``length`` from the origin to ``goal``.
#[pyfunction]
#[pyo3(signature = (goal, *, length))]
fn elastica_solve(
    py: Python<'_>,
    goal: &Bound<'_, PyAny>,
    length: f64,
) -> PyResult<PyElasticaSolution> {
    let goal: [f64; 3] = errors::arg(goal, "goal", "a pose (x, y, theta)")?;
    let g = Pose::new(goal[0], goal[1], goal[2]);
    py.detach(|| elastica::solve(g, length))
        .map(|s| PyElasticaSolution { s })
        .map_err(errors::se2)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Geodesic>()?;
    m.add_class::<Solution>()?;
    m.add_class::<PyElastica>()?;
    m.add_class::<PyElasticaSolution>()?;
    m.add_function(wrap_pyfunction!(se2_solve, m)?)?;
    m.add_function(wrap_pyfunction!(elastica_solve, m)?)?;
    Ok(())
}
