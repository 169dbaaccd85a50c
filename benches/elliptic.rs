//! Speed of hitch-elliptic, with the `ellip` crate in the same groups for the
//! functions it has (K, E, F, E(φ), Z(φ)), so that the ratio comes from one
//! run. Inputs are seeded: m uniform in [0, 0.99), u and φ uniform in [−4, 4].
//! Each iteration evaluates 1024 points; criterion reports the time per
//! element.
//!
//! Run: `cargo bench --bench elliptic -- --warm-up-time 1 --measurement-time 3`
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hitch_core::Rng;
use hitch_elliptic as he;
use std::hint::black_box;

const N: usize = 1024;

fn inputs() -> (Vec<f64>, Vec<f64>) {
    let mut r = Rng::new(20261212);
    let m: Vec<f64> = (0..N).map(|_| 0.99 * r.unit()).collect();
    let x: Vec<f64> = (0..N).map(|_| 8.0 * r.unit() - 4.0).collect();
    (m, x)
}

macro_rules! group {
    ($c:expr, $name:expr, $m:ident, $x:ident, { $($label:expr => $body:expr),+ $(,)? }) => {{
        let mut g = $c.benchmark_group($name);
        g.throughput(Throughput::Elements(N as u64));
        $(
            g.bench_function(BenchmarkId::from_parameter($label), |b| {
                b.iter(|| {
                    let mut acc = 0.0f64;
                    for i in 0..N {
                        let $m = black_box($m[i]);
                        let $x = black_box($x[i]);
                        let _ = $x;
                        acc += $body;
                    }
                    acc
                })
            });
        )+
        g.finish();
    }};
}

fn benches(c: &mut Criterion) {
    let (ms, xs) = inputs();
    let (ms, xs) = (&ms, &xs);
    group!(c, "K", ms, xs, {
        "hitch" => he::ellip_k(ms),
        "ellip" => ellip::ellipk(ms).unwrap_or(f64::NAN),
    });
    group!(c, "E", ms, xs, {
        "hitch" => he::ellip_e(ms),
        "ellip" => ellip::ellipe(ms).unwrap_or(f64::NAN),
    });
    group!(c, "F", ms, xs, {
        "hitch" => he::ellip_f(xs, ms),
        "ellip" => ellip::ellipf(xs, ms).unwrap_or(f64::NAN),
    });
    group!(c, "E_phi", ms, xs, {
        "hitch" => he::ellip_e_inc(xs, ms),
        "ellip" => ellip::ellipeinc(xs, ms).unwrap_or(f64::NAN),
    });
    group!(c, "Z_phi", ms, xs, {
        "hitch" => he::ellip_zeta(xs, ms),
        "ellip" => ellip::jacobi_zeta(xs, ms).unwrap_or(f64::NAN),
    });
    group!(c, "sn_cn_dn", ms, xs, {
        "hitch" => { let (s, cc, d) = he::jacobi_sn_cn_dn(xs, ms); s + cc + d },
    });
    group!(c, "am", ms, xs, { "hitch" => he::jacobi_am(xs, ms) });
    group!(c, "epsilon", ms, xs, { "hitch" => he::jacobi_epsilon(xs, ms) });
    group!(c, "zeta_u", ms, xs, { "hitch" => he::jacobi_zeta(xs, ms) });

    // Many evaluations at one modulus, through the cached Parameter.
    let p = he::Parameter::from_m(0.7).expect("0.7 is in [0, 1]");
    let mut g = c.benchmark_group("parameter_m0.7");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("sn_cn_dn", |b| {
        b.iter(|| {
            xs.iter()
                .map(|&u| {
                    let (s, cc, d) = p.sn_cn_dn(black_box(u));
                    s + cc + d
                })
                .sum::<f64>()
        })
    });
    g.bench_function("epsilon", |b| {
        b.iter(|| xs.iter().map(|&u| p.epsilon(black_box(u))).sum::<f64>())
    });
    g.finish();
}

criterion_group!(elliptic, benches);
criterion_main!(elliptic);
