//! Lengths against the independent 40-digit oracle (`tools/oracle.py`,
//! data in `tests/data/car_oracle.csv`; see `tests/data/README.md`).

use crate::common::{TEST_LEN_TOL, assert_reaches};
use hitch_car::{Pose, dubins, reeds_shepp};

const DATA: &str = include_str!("data/car_oracle.csv");
/// 300 close-range queries (`x, y ∈ [−2, 2]`): many `CCC` and `CC_uC_uC`.
const CLOSE: &str = include_str!("data/car_oracle_close.csv");

#[test]
fn lengths_agree_with_the_oracle() {
    assert!(check(DATA, "random") >= 2000);
}

#[test]
fn close_range_lengths_agree_with_the_oracle() {
    assert!(check(CLOSE, "close") >= 300);
}

fn check(data: &str, what: &str) -> usize {
    let mut n = 0;
    let (mut max_d, mut max_r) = (0.0f64, 0.0f64);
    let mut bad = Vec::new();
    for line in data.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 7, "{line}");
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        let g = Pose::new(num(0), num(1), num(2));
        let (od, or) = (num(3), num(5));
        let d = dubins::shortest(Pose::ORIGIN, g, 1.0).unwrap();
        let r = reeds_shepp::shortest(Pose::ORIGIN, g, 1.0).unwrap();
        assert_reaches(&d, g, "oracle query, Dubins");
        assert_reaches(&r, g, "oracle query, Reeds-Shepp");
        let (ed, er) = ((d.length() - od).abs(), (r.length() - or).abs());
        if ed > TEST_LEN_TOL || er > TEST_LEN_TOL {
            bad.push(format!(
                "{g}: dubins {d} vs {od} {}; rs {r} vs {or} {}",
                f[4], f[6]
            ));
        }
        max_d = max_d.max(ed);
        max_r = max_r.max(er);
        n += 1;
    }
    eprintln!("oracle ({what}): {n} queries, max |Δ| Dubins {max_d:e}, Reeds-Shepp {max_r:e}");
    assert!(
        bad.is_empty(),
        "{} disagreements:\n{}",
        bad.len(),
        bad.join("\n")
    );
    n
}

/// Markov's problem against the oracle's shooting solution (1000 points in
/// `[−4, 4]²`, where the two-arc words are common).
#[test]
fn markov_lengths_agree_with_the_oracle() {
    let data = include_str!("data/car_oracle_markov.csv");
    let (mut n, mut max_e) = (0, 0.0f64);
    let mut bad = Vec::new();
    for line in data.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 4, "{line}");
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        let (x, y, om) = (num(0), num(1), num(2));
        let p = hitch_car::dubins::shortest_to_point(Pose::ORIGIN, x, y, 1.0).unwrap();
        let e = p.end_pose();
        assert!(
            (e.x - x).abs() <= 1e-9 * p.length().max(1.0)
                && (e.y - y).abs() <= 1e-9 * p.length().max(1.0)
        );
        let err = (p.length() - om).abs();
        if err > TEST_LEN_TOL {
            bad.push(format!("({x}, {y}): {p} vs {om} {}", f[3]));
        }
        max_e = max_e.max(err);
        n += 1;
    }
    eprintln!("oracle (markov): {n} points, max |Δ| {max_e:e}");
    assert!(n >= 1000);
    assert!(
        bad.is_empty(),
        "{} disagreements:\n{}",
        bad.len(),
        bad.join("\n")
    );
}
