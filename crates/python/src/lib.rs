//! # hitch-python: the Python bindings of hitch
//!
//! The native module `hitch._hitch` of the Python package `hitch`
//! (`pip install ./crates/python`). Python users read the package's
//! docstrings and `crates/python/README.md`; this crate documents how the
//! bindings map the Rust API:
//!
//! * every function binds a public function of a layer crate (no algorithm
//!   lives here), with keyword arguments in Python's conventions;
//! * poses are sequences of floats, arrays are NumPy `float64` arrays;
//! * every error of a layer crate becomes a Python exception derived from
//!   `hitch.HitchError` (a `ValueError`) with the attributes `field` (the
//!   argument or scenario field at fault) and `reason` (the message); see
//!   [`errors`];
//! * batched queries run on rayon with the GIL released.
//!
//! Built by maturin with the `extension-module` feature; the workspace
//! builds, lints and documents the crate without it.

use pyo3::prelude::*;

mod car;
mod elliptic;
mod engel;
pub mod errors;
mod se2;
mod trailer;
mod world;

/// The native module `hitch._hitch`; the Python package re-exports it.
#[pymodule]
#[pyo3(name = "_hitch")]
fn hitch_python(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    elliptic::register(m)?;
    car::register(m)?;
    engel::register(m)?;
    se2::register(m)?;
    trailer::register(m)?;
    world::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
