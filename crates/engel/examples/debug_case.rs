//! Debug one target: prints the solve result.
use hitch_engel::*;
fn main() {
    let a: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let l = Covector::new(a[0], a[1], a[2]);
    let t = a[3];
    let q = exp_map(l, t).unwrap();
    println!("target {q:?} class {:?} tcut {}", classify(l), cut_time(l));
    let n = group::homogeneous_norm(q);
    let qh = group::dilate(q, 1.0 / n);
    let (lp, qp) = if l.alpha < 0.0 {
        (Covector::new(l.theta - std::f64::consts::PI, l.c, -l.alpha), [-qh[0], -qh[1], qh[2], -qh[3]])
    } else {
        (l, qh)
    };
    let (cl, km) = classify(lp);
    let sigma = lp.alpha.sqrt();
    println!("alpha>0 form: {cl:?} {km:?} sigma*t={} ln mc = {:?}; normalized sigma = {}", sigma * t, km.map(|x| x.1.ln()), sigma * n);
    let pend = hitch_elliptic::Pendulum::new(lp.alpha).unwrap().motion(lp.theta, lp.c).unwrap();
    let fe = match pend {
        hitch_elliptic::Motion::Oscillation { mc, sigma: sg, u0, .. } => Some((0usize, mc, sg * t / 2.0, u0)),
        hitch_elliptic::Motion::Rotation { mc, sigma: sg, w0, k, sign, .. } => Some((if sign > 0.0 { 1 } else { 2 }, mc, sg * t / (2.0 * k), w0)),
        _ => None,
    };
    println!("motion {pend:?}");
    if let Some((fi, mc, p, u0)) = fe {
        let e = [mc.ln(), u0 + p, p, (sigma * n).ln()];
        println!("true e {e:?}");
        for &d in &[1e-6, 1e-3, 1e-2, 0.1, 0.3, 1.0] {
            let ep = [e[0] + d, e[1] - d, e[2] * (1.0 - d * 0.1), e[3] + d * 0.1];
            println!("  perturb {d}: {:?}", debug_elm(fi, ep, qp));
        }
    }
    for c in debug_esearch(qp) {
        println!("  cand: res {:.2e} start {:?} -> {:?} (key dist {:.2e})", c.0, c.1, c.2, c.3);
    }
}
#[allow(dead_code)]
fn unused() {}
