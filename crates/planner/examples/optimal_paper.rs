//! Optimal refinement on the paper's eight examples: the exact plan's cost,
//! the direct method's discrete extremal and the shot normal extremal.
//! `cargo run --release -p hitch-planner --example optimal_paper`.
use hitch_planner::optimal::direct_covector;
use hitch_planner::paper::examples;
use hitch_planner::{Method, PlanOptions, plan, repark_plan};
use hitch_trailer::TrailerRobot;
use std::time::Instant;

fn main() {
    hitch_planner::warm_up();
    for ex in examples() {
        let Ok(robot) = TrailerRobot::new(ex.lengths.0, ex.lengths.1) else {
            continue;
        };
        let run = |m: Method| {
            let o = PlanOptions {
                method: m,
                alpha: ex.alpha,
                ..PlanOptions::default()
            };
            if ex.reparking {
                repark_plan(&robot, ex.start.phi, ex.goal.phi, &o)
            } else {
                plan(&robot, &ex.start, &ex.goal, &o)
            }
        };
        let Ok(exact) = run(Method::Exact) else {
            println!("{}: exact failed", ex.figure);
            continue;
        };
        let t = Instant::now();
        let d = direct_covector(&exact);
        let td = t.elapsed().as_secs_f64();
        if let Ok(d) = &d {
            let ms =
                hitch_planner::optimal::multiple_shooting(&robot, &ex.start, &ex.goal, &d.nodes);
            println!(
                "   ms: {:?}",
                ms.map(|p| hitch_planner::optimal::endpoint(&robot, &ex.start, &p)
                    .difference(&ex.goal)
                    .amax())
            );
        }
        let t = Instant::now();
        let o = run(Method::Optimal);
        let to = t.elapsed().as_secs_f64();
        print!("{:12} exact {:8.4} | direct ", ex.figure, exact.cost);
        match d {
            Ok(d) => print!(
                "{:8.4} gram {:.1e} stat {:.1e} it {:3} ({:.3} s) shoot r0 {:.1e}",
                d.cost,
                d.gram_condition,
                d.stationarity,
                d.iterations,
                td,
                hitch_planner::optimal::endpoint(&robot, &ex.start, &d.p0)
                    .difference(&ex.goal)
                    .amax()
            ),
            Err(e) => print!("failed: {e}"),
        }
        match o {
            Ok(p) => {
                let e = p
                    .extremal
                    .as_ref()
                    .map(|e| (e.speed_deviation, e.iterations));
                println!(
                    " | optimal {:8.4} ε {:.1e} dev {:?} ({:.3} s)",
                    p.cost, p.error, e, to
                )
            }
            Err(e) => println!(" | optimal failed: {e} ({to:.3} s)"),
        }
    }
}
