use hitch_planner::{Method, PlanOptions, plan, repark_plan};
use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};
use std::f64::consts::PI;
use std::time::Instant;
fn main() {
    let _ = hitch_engel::solve([0.1, 0.2, 0.3, 0.4]);
    let rep = [((0.0, 2.0), PI / 4.0, PI / 2.0, 1.0), ((1.0, 5.0), PI / 2.0, -PI / 3.0, 1.0), ((1.0, 5.0), PI / 2.0, -PI / 3.0, 1.76113)];
    for ((lr, lt), a, b, al) in rep {
        let r = TrailerRobot::new(lr, lt).unwrap();
        for m in [Method::Nilpotent, Method::Exact] {
            for c in [Coords::Paper, Coords::Privileged] {
                let o = PlanOptions { method: m, coords: c, alpha: al, ..Default::default() };
                let t = Instant::now();
                match repark_plan(&r, a, b, &o) {
                    Ok(p) => println!("rep {lr} {lt} {al} {m:?} {c:?}: err {:.3e} cost {:.4} pieces {} it {} {:?}", p.error, p.cost, p.pieces.len(), p.iterations, t.elapsed()),
                    Err(e) => println!("rep {m:?} {c:?}: {e}"),
                }
            }
        }
    }
    let cases = [
        ((1.0, 4.0), [0.0, 0.0, 0.0, PI / 3.0], [-1.0, 1.0, PI / 2.0, 0.0]),
        ((2.0, 3.0), [0.0, 0.0, 0.0, 0.0], [1.0, 0.5, PI, 0.0]),
        ((3.0, 2.0), [0.0, 0.0, 0.0, PI / 2.0], [1.0, 3.0, PI, 0.0]),
        ((0.0, 4.0), [0.0, 0.0, 0.0, PI / 2.0], [-3.0, 0.1, PI / 3.0, PI / 2.0]),
    ];
    for ((lr, lt), a, b) in cases {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q0 = TrailerPose::new(a[0], a[1], a[2], a[3]);
        let q1 = TrailerPose::new(b[0], b[1], b[2], b[3]);
        for m in [Method::Nilpotent, Method::Improved, Method::Exact] {
            for c in [Coords::Paper, Coords::Privileged] {
                let o = PlanOptions { method: m, coords: c, ..Default::default() };
                let t = Instant::now();
                match plan(&r, &q0, &q1, &o) {
                    Ok(p) => println!("park {lr} {lt} {m:?} {c:?}: err {:.3e} cost {:.4} pieces {} cand {} it {} {:?}", p.error, p.cost, p.pieces.len(), p.candidate, p.iterations, t.elapsed()),
                    Err(e) => println!("park {m:?} {c:?}: {e} {:?}", t.elapsed()),
                }
            }
        }
    }
}
