//! Accuracy against the committed 25-digit mpmath reference
//! (`tests/data/reference.csv`, generator `tools/gen_reference.py`).
//!
//! For each point the error is |computed − ref| / |ref| in units of ε = 2⁻⁵²
//! (absolute when ref = 0), and the excess error divides it by max(1, κ),
//! κ the condition number in the argument. The test prints the table of max
//! and median per function, category and parameter kind (run with
//! `--nocapture` to see it) and asserts the targets of `hitch_elliptic::prec`.

use hitch_elliptic::*;
use std::collections::BTreeMap;

const DATA: &str = include_str!("data/reference.csv");

struct Row<'a> {
    func: &'a str,
    cat: &'a str,
    pk: &'a str,
    p: f64,
    x: f64,
    reference: f64,
    cond: f64,
}

fn rows() -> Vec<Row<'static>> {
    DATA.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let num = |s: &str| -> f64 {
                match s {
                    "" => 0.0,
                    "inf" => f64::INFINITY,
                    _ => s
                        .parse()
                        .unwrap_or_else(|_| panic!("bad number {s:?} in {l}")),
                }
            };
            Row {
                func: f[0],
                cat: f[1],
                pk: f[2],
                p: num(f[3]),
                x: num(f[4]),
                reference: num(f[5]),
                cond: num(f[6]),
            }
        })
        .collect()
}

/// Evaluate one row through the entry point its parameter kind selects:
/// `m` → the plain function, `mc` → the `_mc` function, `k` → [`Parameter::from_k`].
fn eval(r: &Row) -> f64 {
    let (x, p) = (r.x, r.p);
    match r.pk {
        "m" => match r.func {
            "K" => ellip_k(p),
            "E" => ellip_e(p),
            "F" => ellip_f(x, p),
            "Einc" => ellip_e_inc(x, p),
            "Zphi" => ellip_zeta(x, p),
            "einv" => ellip_e_inc_inv(x, p),
            "sn" => jacobi_sn_cn_dn(x, p).0,
            "cn" => jacobi_sn_cn_dn(x, p).1,
            "dn" => jacobi_sn_cn_dn(x, p).2,
            "am" => jacobi_am(x, p),
            "eps" => jacobi_epsilon(x, p),
            "zeta" => jacobi_zeta(x, p),
            f => panic!("unknown function {f}"),
        },
        "mc" => match r.func {
            "K" => ellip_k_mc(p),
            "E" => ellip_e_mc(p),
            "F" => ellip_f_mc(x, p),
            "Einc" => ellip_e_inc_mc(x, p),
            "Zphi" => ellip_zeta_mc(x, p),
            "einv" => ellip_e_inc_inv_mc(x, p),
            "sn" => jacobi_sn_cn_dn_mc(x, p).0,
            "cn" => jacobi_sn_cn_dn_mc(x, p).1,
            "dn" => jacobi_sn_cn_dn_mc(x, p).2,
            "am" => jacobi_am_mc(x, p),
            "eps" => jacobi_epsilon_mc(x, p),
            "zeta" => jacobi_zeta_mc(x, p),
            f => panic!("unknown function {f}"),
        },
        "k" => {
            let par = Parameter::from_k(p).expect("k in [0, 1]");
            match r.func {
                "K" => par.complete_k(),
                "E" => par.complete_e(),
                "F" => par.f(x),
                "Einc" => par.e_inc(x),
                "Zphi" => ellip_zeta_mc(x, par.mc()),
                "einv" => ellip_e_inc_inv_mc(x, par.mc()),
                "sn" => par.sn_cn_dn(x).0,
                "cn" => par.sn_cn_dn(x).1,
                "dn" => par.sn_cn_dn(x).2,
                "am" => par.am(x),
                "eps" => par.epsilon(x),
                "zeta" => par.zeta(x),
                f => panic!("unknown function {f}"),
            }
        }
        k => panic!("unknown parameter kind {k}"),
    }
}

/// (error in ε, excess error in ε).
fn errors(r: &Row, v: f64) -> (f64, f64) {
    let err = if r.reference == 0.0 {
        v.abs() / prec::EPS
    } else {
        ((v - r.reference) / r.reference).abs() / prec::EPS
    };
    let err = if err.is_nan() { f64::INFINITY } else { err };
    (err, err / r.cond.max(1.0))
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() { 0.0 } else { v[v.len() / 2] }
}

#[test]
fn accuracy_against_mpmath() {
    let rows = rows();
    assert!(
        rows.len() >= 5000,
        "reference data has only {} rows",
        rows.len()
    );
    let mut groups: BTreeMap<(String, String, String), Vec<(f64, f64)>> = BTreeMap::new();
    let mut group_worst: BTreeMap<(String, String, String), (f64, String)> = BTreeMap::new();
    let mut per_func: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let mut worst: BTreeMap<String, (f64, String)> = BTreeMap::new();
    for r in &rows {
        let v = eval(r);
        let (err, excess) = errors(r, v);
        groups
            .entry((r.func.into(), r.cat.into(), r.pk.into()))
            .or_default()
            .push((err, excess));
        per_func.entry(r.func.into()).or_default().push(excess);
        let gw = group_worst
            .entry((r.func.into(), r.cat.into(), r.pk.into()))
            .or_insert((0.0, String::new()));
        if excess > gw.0 {
            *gw = (
                excess,
                format!(
                    "p={:e} x={:e} ref={:e} got={:e} cond={}",
                    r.p, r.x, r.reference, v, r.cond
                ),
            );
        }
        let w = worst.entry(r.func.into()).or_insert((0.0, String::new()));
        if excess > w.0 {
            *w = (
                excess,
                format!(
                    "{} {} p={:e} x={:e} ref={:e} got={:e} cond={}",
                    r.cat, r.pk, r.p, r.x, r.reference, v, r.cond
                ),
            );
        }
    }
    println!("| function | category | param | n | max err/ε | max excess/ε | median excess/ε |");
    println!("|---|---|---|---|---|---|---|");
    for ((f, c, p), v) in &groups {
        let max_err = v.iter().map(|e| e.0).fold(0.0, f64::max);
        let max_ex = v.iter().map(|e| e.1).fold(0.0, f64::max);
        let mut ex: Vec<f64> = v.iter().map(|e| e.1).collect();
        println!(
            "| {f} | {c} | {p} | {} | {max_err:.2} | {max_ex:.2} | {:.2} |",
            v.len(),
            median(&mut ex)
        );
    }
    println!();
    for ((f, c, p), (w, s)) in &group_worst {
        if *w > 4.0 {
            println!("worst {f} {c} {p}: {w:.2} ε at {s}");
        }
    }
    for (f, (w, s)) in &worst {
        println!("worst {f}: {w:.2} ε at {s}");
    }
    let mut failures = Vec::new();
    for (f, v) in per_func.iter_mut() {
        let max = v.iter().cloned().fold(0.0, f64::max);
        let med = median(v);
        let (max_t, med_t) = if f == "K" || f == "E" {
            (prec::COMPLETE_MAX_EPS, prec::MEDIAN_EXCESS_EPS)
        } else {
            target(f)
        };
        println!("{f}: max excess {max:.2} ε (target {max_t}), median {med:.3} ε (target {med_t})");
        if max > max_t || med > med_t {
            failures.push(format!(
                "{f}: max {max:.2} ε > {max_t} or median {med:.3} ε > {med_t}"
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "accuracy targets missed:\n{}",
        failures.join("\n")
    );
}

/// The asserted bound per function: the targets of `prec` (4 ε max, 0.5 ε
/// median excess), which every function meets; a measured shortfall would be
/// recorded here by name.
fn target(_f: &str) -> (f64, f64) {
    (prec::MAX_EXCESS_EPS, prec::MEDIAN_EXCESS_EPS)
}
