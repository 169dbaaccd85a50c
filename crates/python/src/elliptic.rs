//! Elliptic functions on contiguous float64 arrays (the Python layer
//! broadcasts scalars and arrays, like `scipy.special`).

use hitch_elliptic as el;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::errors;

/// Above this many values the GIL is released while computing.
const DETACH_LEN: usize = 4096;

fn map<'py, F>(py: Python<'py>, x: &[f64], f: F) -> Bound<'py, PyArray1<f64>>
where
    F: Fn(f64) -> f64 + Send + Sync,
{
    let run = || x.iter().map(|&v| f(v)).collect::<Vec<f64>>();
    let v = if x.len() > DETACH_LEN {
        py.detach(run)
    } else {
        run()
    };
    v.into_pyarray(py)
}

fn slice<'a>(a: &'a PyReadonlyArray1<'_, f64>, field: &str) -> PyResult<&'a [f64]> {
    a.as_slice()
        .map_err(|_| errors::invalid(field, "expected a contiguous float64 array"))
}

/// One-argument functions of the parameter: `name` in "k", "e" (m) or
/// "k_mc", "e_mc" (the complementary parameter).
#[pyfunction]
fn _ell1<'py>(
    py: Python<'py>,
    name: &str,
    p: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = slice(&p, "m")?;
    Ok(match name {
        "k" => map(py, p, el::ellip_k),
        "e" => map(py, p, el::ellip_e),
        "k_mc" => map(py, p, el::ellip_k_mc),
        "e_mc" => map(py, p, el::ellip_e_mc),
        n => return Err(errors::invalid("name", format!("unknown function {n:?}"))),
    })
}

/// Two-argument functions `f(x, p)` on arrays of equal length: `name` in
/// "f", "einc", "am", "eps", "zeta", "zphi" and `mc` selects the
/// complementary parameter.
#[pyfunction]
fn _ell2<'py>(
    py: Python<'py>,
    name: &str,
    x: PyReadonlyArray1<'py, f64>,
    p: PyReadonlyArray1<'py, f64>,
    mc: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let x = slice(&x, "u")?;
    let p = slice(&p, "m")?;
    if x.len() != p.len() {
        return Err(errors::invalid("m", "the arrays differ in length"));
    }
    let f: fn(f64, f64) -> f64 = match (name, mc) {
        ("f", false) => el::ellip_f,
        ("f", true) => el::ellip_f_mc,
        ("einc", false) => el::ellip_e_inc,
        ("einc", true) => el::ellip_e_inc_mc,
        ("am", false) => el::jacobi_am,
        ("am", true) => el::jacobi_am_mc,
        ("eps", false) => el::jacobi_epsilon,
        ("eps", true) => el::jacobi_epsilon_mc,
        ("zeta", false) => el::jacobi_zeta,
        ("zeta", true) => el::jacobi_zeta_mc,
        ("zphi", false) => el::ellip_zeta,
        ("zphi", true) => el::ellip_zeta_mc,
        (n, _) => return Err(errors::invalid("name", format!("unknown function {n:?}"))),
    };
    let run = || {
        x.iter()
            .zip(p)
            .map(|(&a, &b)| f(a, b))
            .collect::<Vec<f64>>()
    };
    let v = if x.len() > DETACH_LEN {
        py.detach(run)
    } else {
        run()
    };
    Ok(v.into_pyarray(py))
}

type Arr<'py> = Bound<'py, PyArray1<f64>>;

/// sn, cn, dn (and the amplitude) on arrays of equal length.
#[pyfunction]
fn _ellj<'py>(
    py: Python<'py>,
    u: PyReadonlyArray1<'py, f64>,
    p: PyReadonlyArray1<'py, f64>,
    mc: bool,
    with_am: bool,
) -> PyResult<(Arr<'py>, Arr<'py>, Arr<'py>, Option<Arr<'py>>)> {
    let u = slice(&u, "u")?;
    let p = slice(&p, "m")?;
    if u.len() != p.len() {
        return Err(errors::invalid("m", "the arrays differ in length"));
    }
    let run = || {
        let n = u.len();
        let (mut s, mut c, mut d) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        let mut a = Vec::with_capacity(if with_am { n } else { 0 });
        for (&x, &q) in u.iter().zip(p) {
            let (sn, cn, dn) = if mc {
                el::jacobi_sn_cn_dn_mc(x, q)
            } else {
                el::jacobi_sn_cn_dn(x, q)
            };
            s.push(sn);
            c.push(cn);
            d.push(dn);
            if with_am {
                a.push(if mc {
                    el::jacobi_am_mc(x, q)
                } else {
                    el::jacobi_am(x, q)
                });
            }
        }
        (s, c, d, a)
    };
    let (s, c, d, a) = if u.len() > DETACH_LEN {
        py.detach(run)
    } else {
        run()
    };
    Ok((
        s.into_pyarray(py),
        c.into_pyarray(py),
        d.into_pyarray(py),
        with_am.then(|| a.into_pyarray(py)),
    ))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_ell1, m)?)?;
    m.add_function(wrap_pyfunction!(_ell2, m)?)?;
    m.add_function(wrap_pyfunction!(_ellj, m)?)?;
    Ok(())
}
