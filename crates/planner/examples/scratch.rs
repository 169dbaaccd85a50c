use hitch_planner::piece::Piece;
use hitch_planner::step::nilpotent_step;
use hitch_trailer::coords::Coords;
use hitch_trailer::{TrailerPose, TrailerRobot};
use std::f64::consts::PI;
fn main() {
    hitch_planner::warm_up();
    let cases = [
        ("parking 1", (1.0, 4.0), [0.0, 0.0, 0.0, PI / 3.0], [-1.0, 1.0, PI / 2.0, 0.0]),
        ("parking 3", (2.0, 3.0), [0.0, 0.0, 0.0, 0.0], [1.0, 0.5, PI, 0.0]),
        ("parking 4", (3.0, 2.0), [0.0, 0.0, 0.0, PI / 2.0], [1.0, 3.0, PI, 0.0]),
        ("parking 5", (0.0, 4.0), [0.0, 0.0, 0.0, PI / 2.0], [-3.0, 0.1, PI / 3.0, PI / 2.0]),
    ];
    for (name, (lr, lt), a, b) in cases {
        let r = TrailerRobot::new(lr, lt).unwrap();
        let q0 = TrailerPose::new(a[0], a[1], a[2], a[3]);
        let q1 = TrailerPose::new(b[0], b[1], b[2], b[3]);
        let s = nilpotent_step(&r, &q0, &q1, Coords::Paper, 1.0).unwrap();
        let e = s.reached;
        let d = e.difference(&q1);
        let raw = e.to_vector() - q1.to_vector();
        // Frame at the start (the printed formula).
        let p = r.frame_solve(&q0, &q0.difference(&q1)).unwrap();
        let g = hitch_engel::solve([p[0], p[1], p[2], p[3]]).unwrap();
        let pc = Piece::from_geodesic(&g, 0.0, 1.0).unwrap();
        let e0 = r.simulate(q0, &pc.law().unwrap()).unwrap().end();
        let d0 = e0.difference(&q1);
        let raw0 = e0.to_vector() - q1.to_vector();
        println!("{name}: frame at q1: max {:.3} eucl {:.3} eucl-unwrapped {:.3} | frame at q0 (printed): max {:.3} eucl {:.3} eucl-unwrapped {:.3}",
            d.amax(), d.norm(), raw.norm(), d0.amax(), d0.norm(), raw0.norm());
    }
}
