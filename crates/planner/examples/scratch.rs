use hitch_planner::exact::refine;
use hitch_planner::random::random_query;
use hitch_planner::step::nilpotent_step;
use hitch_trailer::coords::Coords;
use std::time::Instant;
fn main() {
    let _ = hitch_engel::solve([0.1, 0.2, 0.3, 0.4]);
    for i in 0..30u64 {
        let (r, q0, q1) = random_query(7, i);
        let t = Instant::now();
        let s = nilpotent_step(&r, &q0, &q1, Coords::Privileged, 1.0).unwrap();
        let t1 = t.elapsed();
        let f = refine(&r, q0, q1, &[s.piece]).unwrap();
        println!("#{i} step err {:.3} ({t1:?}) len {:.2} -> refine err {:.1e} it {} {:?}", s.error, s.piece.length, f.error, f.iterations, t.elapsed());
    }
}
