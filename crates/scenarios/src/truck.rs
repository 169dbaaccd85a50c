//! The `truck` family: a car-like tractor towing a trailer (`kind =
//! "truck"`) reverses its trailer into a loading dock (from the side or
//! from the front), into a dock door off an alley, or into a slot between
//! parked trailers of a container yard walled by posts. Vehicles:
//! [`Spec::truck`] (the three `hitch_tractor` presets and random draws).
//! Layouts are sized by the vehicle drawn (its length, width and `R_min`).

use std::f64::consts::{FRAC_PI_2, PI};

use hitch_core::Rng;
use hitch_world::{Obstacle, Vehicle};

use crate::draft::{Draft, disk, placed, r3, random_state, rect, rotated_rect};
use crate::families::{Built, finish, pick, sample, vehicle_text};
use crate::vehicle::Spec;

/// The tractor's minimal turning radius of a truck spec.
fn r_min(spec: &Spec) -> f64 {
    match spec.vehicle {
        Vehicle::Truck {
            wheelbase,
            max_steer,
            ..
        } => wheelbase / max_steer.tan(),
        _ => 0.0,
    }
}

/// The trailer body's length and width.
fn trailer_box(spec: &Spec) -> (f64, f64) {
    match spec.vehicle {
        Vehicle::Truck {
            trailer: hitch_world::Footprint::Rectangle { length, width, .. },
            ..
        } => (length, width),
        _ => (spec.length(), spec.width),
    }
}

/// A parked trailer (a box `width × length` hanging from `top` at `xc`).
fn parked(rng: &mut Rng, xc: f64, top: f64, slot: f64, depth: f64) -> Obstacle {
    let pw = (slot - rng.uniform(0.4, 0.8)).clamp(1.0, 2.6);
    let pl = depth * rng.uniform(0.75, 1.0);
    rect(xc - pw / 2.0, top - 0.2 - pl, xc + pw / 2.0, top - 0.2)
}

/// Problem `i` of the family: `dock` from the side (`i % 4 = 0`), `dock`
/// from the front (`1`), `alley` (`2`), `yard` (`3`).
pub(crate) fn truck(rng: &mut Rng, i: usize) -> Option<Built> {
    let spec = Spec::truck(rng);
    match i % 4 {
        0 => dock(rng, spec, false),
        1 => dock(rng, spec, true),
        2 => alley(rng, spec),
        _ => yard(rng, spec),
    }
}

/// A loading dock: `3..=6` bays (the trailer's width `+ [0.9, 1.8]` m)
/// between dividers (`[0.3, 0.6]` trailer lengths) hanging from the
/// building face, parked trailers in the bays beside the goal's (each
/// neighbour with probability 0.8, others 0.5); an apron of `[1.1, 1.8]`
/// vehicle lengths `+ [0.5, 1]·R_min`. The goal: the trailer reversed into
/// its bay, 0.3 m from the face. `front = false`: the start at one end of
/// the apron heading along the face; `true`: the start on the apron's far
/// side facing the building (`±0.3` rad).
fn dock(rng: &mut Rng, spec: Spec, front: bool) -> Option<Built> {
    let l = spec.length();
    let (tl, tw) = trailer_box(&spec);
    let bw = tw + rng.uniform(0.9, 1.8);
    let dl = tl * rng.uniform(0.3, 0.6);
    let apron = l * rng.uniform(1.1, 1.8) + r_min(&spec) * rng.uniform(0.5, 1.0);
    let n = 3 + rng.below(4);
    let t = rng.below(n);
    let margin = l * rng.uniform(0.3, 0.8);
    let x_end = 2.0 * margin + n as f64 * (bw + 0.4) + 0.4;
    let face = apron + dl;
    let top = face + rng.uniform(3.0, 8.0);
    let mut obstacles = vec![rect(0.0, face, x_end, top)];
    let mut x = margin;
    let mut bay_x = 0.0;
    for k in 0..n {
        obstacles.push(rect(x, face - dl, x + 0.4, face));
        x += 0.4;
        let xc = x + bw / 2.0;
        if k == t {
            bay_x = xc;
        } else if rng.unit() < if k + 1 == t || k == t + 1 { 0.8 } else { 0.5 } {
            obstacles.push(parked(rng, xc, face, bw, tl));
        }
        x += bw;
    }
    obstacles.push(rect(x, face - dl, x + 0.4, face));
    let draft = Draft {
        bounds: [0.0, 0.0, r3(x_end), r3(top)],
        obstacles,
        map: None,
        spec,
    };
    let goal = placed(&spec, bay_x, 0.0, -FRAC_PI_2, -(face - 0.3));
    let world = draft.world()?;
    let reach = spec.rear.max(spec.front);
    let (span, heading, dh) = if front {
        let y = spec.rear + 0.6;
        ([reach, y, x_end - reach, y + 1.0], FRAC_PI_2, 0.3)
    } else {
        let yc = (face - dl) / 2.0;
        let left = rng.unit() < 0.5;
        let x = if left {
            spec.rear + 0.6
        } else {
            x_end - spec.rear - 0.6
        };
        (
            [x - 0.5, yc - 1.0, x + 0.5, yc + 1.0],
            if left { 0.0 } else { PI },
            0.1,
        )
    };
    let start = sample(
        &world,
        300,
        || random_state(&spec, rng, span, heading, dh),
        |_| true,
    )?;
    finish(
        draft,
        start,
        goal,
        if front { "dock-front" } else { "dock-side" },
        format!(
            "loading dock, reverse the trailer into bay {} of {n} from {}, {}, bay {:.2} m wide, apron {:.2} m",
            t + 1,
            if front { "the front" } else { "the side" },
            vehicle_text(&spec),
            bw,
            apron
        ),
    )
}

/// Alley docking: a street `[0.45, 0.8]` vehicle lengths `+ [0.3, 0.6]
/// R_min` wide between a building with a dock door (a recess the
/// trailer's width `+ [0.8, 1.6]` m wide, `[0.7, 1]` trailer lengths deep)
/// and a wall with `0..=5` bollards (radius 0.3 m) before it; the start at
/// one end of the alley heading along it, the goal the trailer reversed
/// into the recess.
fn alley(rng: &mut Rng, spec: Spec) -> Option<Built> {
    let l = spec.length();
    let (tl, tw) = trailer_box(&spec);
    let width = l * rng.uniform(0.45, 0.8) + r_min(&spec) * rng.uniform(0.3, 0.6);
    let door = tw + rng.uniform(0.8, 1.6);
    let depth = tl * rng.uniform(0.7, 1.0);
    let x_end = l * rng.uniform(3.0, 4.5) + door;
    let xd = x_end * rng.uniform(0.35, 0.65);
    let y0 = 1.0;
    let y1 = y0 + width;
    let top = y1 + depth + 2.0;
    let mut obstacles = vec![
        rect(0.0, 0.0, x_end, y0),
        rect(0.0, y1, xd - door / 2.0, top),
        rect(xd + door / 2.0, y1, x_end, top),
        rect(xd - door / 2.0, y1 + depth, xd + door / 2.0, top),
    ];
    for _ in 0..rng.below(6) {
        let x = rng.uniform(2.0, x_end - 2.0);
        obstacles.push(disk(x, y0 + 0.5, 0.3));
    }
    let draft = Draft {
        bounds: [0.0, 0.0, r3(x_end), r3(top)],
        obstacles,
        map: None,
        spec,
    };
    let goal = placed(&spec, xd, 0.0, -FRAC_PI_2, -(y1 + depth - 0.3));
    let world = draft.world()?;
    let left = rng.unit() < 0.5;
    let x = if left {
        spec.rear + 0.6
    } else {
        x_end - spec.rear - 0.6
    };
    let yc = 0.5 * (y0 + y1);
    let start = sample(
        &world,
        300,
        || {
            random_state(
                &spec,
                rng,
                [x - 0.5, yc - 0.5, x + 0.5, yc + 0.5],
                if left { 0.0 } else { PI },
                0.1,
            )
        },
        |_| true,
    )?;
    finish(
        draft,
        start,
        goal,
        "alley",
        format!(
            "alley docking, reverse the trailer into a door {door:.2} m wide off a {width:.2} m alley, {}",
            vehicle_text(&spec)
        ),
    )
}

/// A container yard walled by posts (point obstacles of radius 0.2 m every
/// metre along the top and side walls): `4..=7` slots along the top wall
/// barely wider than the trailer (its width `+ [0.5, 1.1]` m, `[1, 1.2]`
/// trailer lengths deep) with parked trailers beside the goal's, `4..=9`
/// shipping containers (6.06 or 12.19 × 2.44 m, any angle in a third of
/// the draws) in the lower part; the start anywhere below the containers'
/// band's top at any heading, the goal the trailer reversed into its slot.
fn yard(rng: &mut Rng, spec: Spec) -> Option<Built> {
    let l = spec.length();
    let (tl, tw) = trailer_box(&spec);
    let slot = tw + rng.uniform(0.5, 1.1);
    let sdepth = tl * rng.uniform(1.0, 1.2);
    let n = 4 + rng.below(4);
    let x_end = (l * rng.uniform(2.5, 3.5)).max(n as f64 * slot + 2.0 * l);
    let open = l * rng.uniform(1.0, 1.5) + r_min(&spec);
    let lower = l * rng.uniform(1.2, 2.0);
    let top = lower + open + sdepth + 1.0;
    let wall = top - 0.5;
    let mut obstacles = Vec::new();
    let xs0 = rng.uniform(l * 0.5, x_end - n as f64 * slot - l * 0.5);
    let t = rng.below(n);
    let mut goal_x = 0.0;
    for k in 0..n {
        let xc = xs0 + (k as f64 + 0.5) * slot;
        if k == t {
            goal_x = xc;
        } else if k + 1 == t || k == t + 1 || rng.unit() < 0.6 {
            obstacles.push(parked(rng, xc, wall, slot, sdepth));
        }
    }
    for _ in 0..4 + rng.below(6) {
        let len = if rng.unit() < 0.3 { 12.19 } else { 6.06 };
        let a = if rng.unit() < 0.66 {
            pick(rng, &[0.0, FRAC_PI_2])
        } else {
            rng.uniform(0.0, PI)
        };
        let cx = rng.uniform(2.0, x_end - 2.0);
        let cy = rng.uniform(2.0, lower);
        obstacles.push(rotated_rect(cx, cy, len, 2.44, a));
    }
    // The walls as posts, 1 m apart.
    let posts_x = (x_end - 1.0).floor() as usize;
    for k in 0..=posts_x {
        obstacles.push(disk(0.5 + k as f64, wall, 0.2));
    }
    let posts_y = (wall - 1.0).floor() as usize;
    for k in 0..posts_y {
        let y = wall - 1.0 - k as f64;
        obstacles.push(disk(0.5, y, 0.2));
        obstacles.push(disk(x_end - 0.5, y, 0.2));
    }
    let draft = Draft {
        bounds: [0.0, 0.0, r3(x_end), r3(top)],
        obstacles,
        map: None,
        spec,
    };
    let goal = placed(&spec, goal_x, 0.0, -FRAC_PI_2, -(wall - 0.5));
    let world = draft.world()?;
    let reach = spec.rear.max(spec.front) + 0.8;
    let start = sample(
        &world,
        500,
        || {
            random_state(
                &spec,
                rng,
                [reach, reach, x_end - reach, lower + open * 0.5],
                0.0,
                PI,
            )
        },
        |_| true,
    )?;
    finish(
        draft,
        start,
        goal,
        "yard",
        format!(
            "container yard {x_end:.0} x {top:.0} m walled by posts, reverse the trailer into slot {} of {n} ({slot:.2} m wide), {}",
            t + 1,
            vehicle_text(&spec)
        ),
    )
}
