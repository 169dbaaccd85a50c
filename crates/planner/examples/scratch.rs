use hitch_planner::exact::refine;
use hitch_planner::random::random_query;
use hitch_planner::step::nilpotent_step;
use hitch_trailer::coords::Coords;
use std::time::Instant;
fn main() {
    hitch_planner::warm_up();
    for n in [1usize, 2, 3, 4] {
        let (mut ok, mut tt, mut its) = (0, 0.0, 0);
        for i in 0..60u64 {
            let (r, q0, q1) = random_query(7, i);
            let t = Instant::now();
            let s = nilpotent_step(&r, &q0, &q1, Coords::Privileged, 1.0).unwrap();
            let f = refine(&r, q0, q1, &s.piece.split(n).unwrap()).unwrap();
            if f.error < 1e-9 {
                ok += 1;
            }
            its += f.iterations;
            tt += t.elapsed().as_secs_f64();
        }
        println!(
            "split {n}: ok {ok}/60, mean time {:.1} ms, mean it {:.1}",
            tt / 60.0 * 1e3,
            its as f64 / 60.0
        );
    }
}
