//! The generators, one function per family. Each draws a layout sized by
//! the vehicle, a start and a goal, and returns `None` when the draw is
//! unusable (a start or goal not clear of the obstacles by
//! [`crate::START_CLEARANCE`]); the driver then draws again. Nothing here
//! asks whether a planner solves the problem.

use std::f64::consts::{FRAC_PI_2, PI};

use hitch_core::Rng;
use hitch_world::{Obstacle, State};

use crate::draft::{
    Checked, Draft, Format, MapImage, disk, placed, r3, random_state, rect, rotated_rect,
};
use crate::vehicle::{Kind, Spec};

/// One generated problem before it is written.
pub(crate) struct Built {
    pub(crate) draft: Draft,
    pub(crate) start: State,
    pub(crate) goal: State,
    /// Short tag of the layout variant, part of the file name.
    pub(crate) variant: &'static str,
    /// One line for the scenario's `description`.
    pub(crate) description: String,
}

pub(crate) fn pick<T: Copy>(rng: &mut Rng, items: &[T]) -> T {
    items[rng.below(items.len())]
}

/// `Some(state)` drawn by `draw` that is free in `world`, within `tries`.
pub(crate) fn sample(
    world: &Checked,
    tries: usize,
    mut draw: impl FnMut() -> State,
    accept: impl Fn(&State) -> bool,
) -> Option<State> {
    (0..tries)
        .map(|_| draw())
        .find(|s| accept(s) && world.free(*s))
}

pub(crate) fn finish(
    draft: Draft,
    start: State,
    goal: State,
    variant: &'static str,
    description: String,
) -> Option<Built> {
    let w = draft.world()?;
    (w.free(start) && w.free(goal)).then_some(Built {
        draft,
        start,
        goal,
        variant,
        description,
    })
}

pub(crate) fn vehicle_text(spec: &Spec) -> String {
    match spec.vehicle {
        hitch_world::Vehicle::Car {
            turning_radius,
            footprint,
        } => {
            let (l, w) = match footprint {
                hitch_world::Footprint::Rectangle { length, width, .. } => (length, width),
                hitch_world::Footprint::Disk { radius } => (2.0 * radius, 2.0 * radius),
            };
            format!("car R = {turning_radius:.2} m, {l:.2} x {w:.2} m")
        }
        hitch_world::Vehicle::Trailer {
            l_r, l_t, phi_max, ..
        } => format!(
            "robot + trailer, l_r = {l_r:.2}, l_t = {l_t:.2}, phi_max = {phi_max:.2}, {:.2} m long",
            spec.length()
        ),
        hitch_world::Vehicle::Truck {
            wheelbase,
            max_steer,
            hitch_offset,
            trailer_length,
            phi_max,
            ..
        } => format!(
            "truck L = {wheelbase:.2} m, R_min = {:.2} m, l_r = {hitch_offset:.2}, l_t = {trailer_length:.2}, phi_max = {phi_max:.2}, {:.2} m long",
            wheelbase / max_steer.tan(),
            spec.length()
        ),
    }
}

/// Parallel parking at a kerb (`y = 0`) between parked vehicles, the gap
/// `[1.25, 1.8]` (car) or `[1.3, 2]` (trailer) vehicle lengths; a lane of
/// `width + [1.5, 3.5]` m (trailer `+ [2.5, 4.5]`), a second parked row on
/// the far side of the lane in half of the draws; the start in the lane
/// ahead of the gap (70 %) or behind it, heading along the kerb.
pub(crate) fn parallel(rng: &mut Rng, kind: Kind) -> Option<Built> {
    let spec = Spec::sample(kind, rng, 1.0);
    let car = kind == Kind::Car;
    let l = spec.length();
    let kerb = 0.3;
    let pw = if car {
        rng.uniform(1.7, 1.9)
    } else {
        rng.uniform(1.8, 2.2)
    };
    let lane = spec.width
        + if car {
            rng.uniform(1.5, 3.5)
        } else {
            rng.uniform(2.5, 4.5)
        };
    let gap = l * if car {
        rng.uniform(1.25, 1.8)
    } else {
        rng.uniform(1.3, 2.0)
    };
    let parked_len = |rng: &mut Rng| {
        if car {
            rng.uniform(3.8, 5.0)
        } else {
            rng.uniform(4.0, 7.0)
        }
    };
    let mut obstacles = Vec::new();
    let mut x = 1.0;
    let mut gx0 = x;
    for _ in 0..1 + rng.below(3) {
        let pl = parked_len(rng);
        obstacles.push(rect(x, kerb, x + pl, kerb + pw));
        gx0 = x + pl;
        x = gx0 + rng.uniform(0.6, 1.5);
    }
    x = gx0;
    x += gap;
    for _ in 0..1 + rng.below(3) {
        let pl = parked_len(rng);
        obstacles.push(rect(x, kerb, x + pl, kerb + pw));
        x += pl + rng.uniform(0.6, 1.5);
    }
    let x_end = x.max(gx0 + gap + 1.5 * l) + 1.0;
    let lane0 = kerb + pw;
    let mut top = lane0 + lane;
    if rng.unit() < 0.5 {
        let mut xo = rng.uniform(0.0, 3.0);
        while xo < x_end - 4.0 {
            let pl = parked_len(rng).min(x_end - xo);
            obstacles.push(rect(xo, top, xo + pl, top + pw));
            xo += pl + rng.uniform(0.8, 3.0);
        }
        top += pw + kerb;
    }
    let draft = Draft {
        bounds: [0.0, 0.0, r3(x_end), r3(top)],
        obstacles,
        map: None,
        spec,
    };
    let goal = placed(&spec, 0.0, kerb + pw / 2.0, 0.0, gx0 + (gap - l) / 2.0);
    let world = draft.world()?;
    let ahead = rng.unit() < 0.7;
    let yc = lane0 + lane / 2.0;
    let span = if ahead {
        [
            gx0 + gap + spec.rear,
            yc - 0.4,
            x_end - spec.front,
            yc + 0.4,
        ]
    } else {
        [spec.rear, yc - 0.4, gx0 - spec.front + 0.5 * l, yc + 0.4]
    };
    let start = sample(
        &world,
        200,
        || random_state(&spec, rng, span, 0.0, 0.15),
        |_| true,
    )?;
    finish(
        draft,
        start,
        goal,
        if ahead { "ahead" } else { "behind" },
        format!(
            "parallel park, {}, gap {:.2} m = {:.2} lengths, lane {:.2} m",
            vehicle_text(&spec),
            gap,
            gap / l,
            lane
        ),
    )
}

/// Perpendicular parking into a stall of a row at the top (stall width
/// `width + [0.5, 1.1]` m, trailer `+ [0.8, 1.6]`; depth `length + [0.3,
/// 0.8]`), both neighbours occupied, other stalls with probability 3/4; an
/// aisle of `[1.1, 1.6]` lengths (trailer `[1, 1.5]` lengths `+ width`),
/// a second row below the aisle in half of the draws. Goal nose-in
/// (`forward`) or nose-out, reversed in (`reverse`); start in the aisle
/// heading along it either way.
pub(crate) fn perpendicular(rng: &mut Rng, kind: Kind, reverse: bool) -> Option<Built> {
    let spec = Spec::sample(kind, rng, 1.0);
    let car = kind == Kind::Car;
    let l = spec.length();
    let sw = spec.width
        + if car {
            rng.uniform(0.5, 1.1)
        } else {
            rng.uniform(0.8, 1.6)
        };
    let depth = l + rng.uniform(0.3, 0.8);
    let aisle = if car {
        l * rng.uniform(1.1, 1.6)
    } else {
        l * rng.uniform(1.0, 1.5) + spec.width
    };
    let n = 5 + rng.below(4);
    let t = 1 + rng.below(n - 2);
    let x0 = rng.uniform(1.0, 4.0);
    let x_end = x0 + n as f64 * sw + rng.uniform(1.0, 4.0);
    let lower_row = rng.unit() < 0.5;
    let y_aisle = if lower_row { depth } else { 0.0 };
    let y_row = y_aisle + aisle;
    let top = y_row + depth;
    let mut obstacles = Vec::new();
    let parked = |rng: &mut Rng, xc: f64, deep: f64, up: bool, obstacles: &mut Vec<Obstacle>| {
        let pw = (sw - rng.uniform(0.3, 0.6)).min(if car { 1.95 } else { 2.2 });
        let pl = if car {
            rng.uniform(3.8, 4.9).min(depth - 0.3)
        } else {
            depth * rng.uniform(0.7, 0.95)
        };
        let (y0, y1) = if up {
            (deep - 0.2 - pl, deep - 0.2)
        } else {
            (deep + 0.2, deep + 0.2 + pl)
        };
        obstacles.push(rect(xc - pw / 2.0, y0, xc + pw / 2.0, y1));
    };
    for k in 0..n {
        let xc = x0 + (k as f64 + 0.5) * sw;
        if k != t && (k + 1 == t || k == t + 1 || rng.unit() < 0.75) {
            parked(rng, xc, top, true, &mut obstacles);
        }
        if lower_row && rng.unit() < 0.75 {
            parked(rng, xc, 0.0, false, &mut obstacles);
        }
    }
    let draft = Draft {
        bounds: [0.0, 0.0, r3(x_end), r3(top)],
        obstacles,
        map: None,
        spec,
    };
    let xc = x0 + (t as f64 + 0.5) * sw;
    let goal = if reverse {
        placed(&spec, xc, 0.0, -FRAC_PI_2, -(top - 0.3))
    } else {
        placed(&spec, xc, 0.0, FRAC_PI_2, top - 0.3 - l)
    };
    let world = draft.world()?;
    let yc = y_aisle + aisle / 2.0;
    let heading = pick(rng, &[0.0, PI]);
    let span = [
        spec.rear.max(spec.front),
        yc - 0.5,
        x_end - spec.rear.max(spec.front),
        yc + 0.5,
    ];
    let start = sample(
        &world,
        200,
        || random_state(&spec, rng, span, heading, 0.2),
        |_| true,
    )?;
    finish(
        draft,
        start,
        goal,
        if reverse { "reverse" } else { "forward" },
        format!(
            "perpendicular park {}, {}, stall {:.2} x {:.2} m, aisle {:.2} m",
            if reverse { "reversing in" } else { "nose in" },
            vehicle_text(&spec),
            sw,
            depth,
            aisle
        ),
    )
}

/// A loading dock: bays between dividers hanging from a building face
/// (bay width `width + [0.8, 1.8]` m, dividers `[0.5, 0.9]` lengths long),
/// parked vehicles in other bays; the goal reversed into a bay, facing out.
/// `side`: the start at one end of the apron heading along the face;
/// `behind`: the start behind the building, which leaves a passage of
/// `width + [1.5, 3]·width` at each end to drive around.
pub(crate) fn dock(rng: &mut Rng, kind: Kind, behind: bool) -> Option<Built> {
    let spec = Spec::sample(kind, rng, 1.0);
    let l = spec.length();
    let w = spec.width;
    let bw = w + rng.uniform(0.8, 1.8);
    let dl = l * rng.uniform(0.5, 0.9);
    let apron = l * rng.uniform(1.5, 2.5);
    let n = 3 + rng.below(3);
    let t = rng.below(n);
    let pass = if behind {
        w + rng.uniform(1.5, 3.0) * w
    } else {
        0.0
    };
    let margin = rng.uniform(2.0, 6.0);
    let bx0 = pass + margin;
    let x_end = bx0 + n as f64 * (bw + 0.4) + 0.4 + margin + pass;
    let face = apron + dl;
    let bdepth = rng.uniform(4.0, 10.0);
    let back = if behind {
        w + rng.uniform(2.0, 4.0) * w
    } else {
        0.0
    };
    let top = face + bdepth + back;
    let mut obstacles = vec![rect(pass, face, x_end - pass, face + bdepth)];
    let mut x = bx0;
    let mut bay_x = 0.0;
    for k in 0..n {
        obstacles.push(rect(x, face - dl, x + 0.4, face));
        x += 0.4;
        if k == t {
            bay_x = x + bw / 2.0;
        } else if rng.unit() < 0.5 {
            let pl = dl * rng.uniform(0.8, 1.1);
            let pw = (bw - rng.uniform(0.4, 0.8)).max(0.5);
            let xc = x + bw / 2.0;
            obstacles.push(rect(
                xc - pw / 2.0,
                face - 0.2 - pl,
                xc + pw / 2.0,
                face - 0.2,
            ));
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
    let left = rng.unit() < 0.5;
    let reach = spec.rear.max(spec.front);
    let (span, heading) = if behind {
        let yc = face + bdepth + back / 2.0;
        (
            [
                reach,
                yc - 0.3 * back / 2.0,
                x_end - reach,
                yc + 0.3 * back / 2.0,
            ],
            pick(rng, &[0.0, PI]),
        )
    } else {
        let yc = (face - dl) / 2.0;
        let x = if left {
            reach + 0.5
        } else {
            x_end - reach - 0.5
        };
        (
            [x - 0.5, yc - 0.5, x + 0.5, yc + 0.5],
            if left { 0.0 } else { PI },
        )
    };
    let start = sample(
        &world,
        200,
        || random_state(&spec, rng, span, heading, 0.15),
        |_| true,
    )?;
    finish(
        draft,
        start,
        goal,
        if behind { "behind" } else { "side" },
        format!(
            "loading dock, reverse into bay {} of {n} from {}, {}, bay {:.2} m wide, apron {:.2} m",
            t + 1,
            if behind {
                "behind the building"
            } else {
                "the side"
            },
            vehicle_text(&spec),
            bw,
            apron
        ),
    )
}

/// Narrow corridors (width `width + [1, 2.6]` m, trailer `+ [1.4, 3]`):
/// an L turn, a T junction (start in the stem, goal in an arm), and the
/// turn-around case (start facing a dead end, away from the goal). Legs are
/// `[2, 3.5]` vehicle lengths long.
pub(crate) fn corridor(rng: &mut Rng, kind: Kind, variant: usize) -> Option<Built> {
    let spec = Spec::sample(kind, rng, 1.0);
    let car = kind == Kind::Car;
    let l = spec.length();
    let cw = spec.width
        + if car {
            rng.uniform(1.0, 2.6)
        } else {
            rng.uniform(1.4, 3.0)
        };
    let a = l * rng.uniform(2.0, 3.5);
    let tee = variant == 1 || (variant == 2 && rng.unit() < 0.5);
    let reach = spec.rear.max(spec.front);
    let (bounds, obstacles, stem_x) = if tee {
        let b = l * rng.uniform(2.0, 3.5);
        (
            [0.0, 0.0, r3(a + cw + b), r3(a + cw)],
            vec![rect(0.0, 0.0, a, a), rect(a + cw, 0.0, a + cw + b, a)],
            a + cw / 2.0,
        )
    } else {
        (
            [0.0, 0.0, r3(a + cw), r3(a + cw)],
            vec![rect(cw, 0.0, a + cw, a)],
            cw / 2.0,
        )
    };
    let draft = Draft {
        bounds,
        obstacles,
        map: None,
        spec,
    };
    let world = draft.world()?;
    let bar_y = a + cw / 2.0;
    let x_max = bounds[2];
    // The arm the goal is in: the right one (an L has only that).
    let arm = [
        stem_x + cw / 2.0 + reach,
        bar_y - 0.2,
        x_max - reach,
        bar_y + 0.2,
    ];
    let stem = [stem_x - 0.2, reach, stem_x + 0.2, a - reach.min(a / 2.0)];
    let tag = ["l-turn", "t-junction", "turnaround"][variant];
    let (start, goal) = if variant < 2 {
        let s = sample(
            &world,
            200,
            || random_state(&spec, rng, stem, FRAC_PI_2, 0.1),
            |_| true,
        )?;
        let out = rng.unit() < 0.7;
        let g = sample(
            &world,
            200,
            || random_state(&spec, rng, arm, if out { 0.0 } else { PI }, 0.0),
            |_| true,
        )?;
        (s, g)
    } else {
        // Facing away from the goal: down the stem towards its dead end,
        // the goal far along the arm; or in the arm facing its end, the
        // goal down the stem.
        if rng.unit() < 0.5 {
            let s = sample(
                &world,
                200,
                || random_state(&spec, rng, stem, -FRAC_PI_2, 0.1),
                |_| true,
            )?;
            let g = sample(
                &world,
                200,
                || random_state(&spec, rng, arm, 0.0, 0.0),
                |_| true,
            )?;
            (s, g)
        } else {
            let s = sample(
                &world,
                200,
                || random_state(&spec, rng, arm, 0.0, 0.1),
                |_| true,
            )?;
            let g = sample(
                &world,
                200,
                || random_state(&spec, rng, stem, -FRAC_PI_2, 0.0),
                |_| true,
            )?;
            (s, g)
        }
    };
    finish(
        draft,
        start,
        goal,
        tag,
        format!(
            "corridor {} ({}), {}, {:.2} m wide",
            tag,
            if tee { "T" } else { "L" },
            vehicle_text(&spec),
            cw
        ),
    )
}

fn far_apart(b: [f64; 4], frac: f64) -> impl Fn(&State, &State) -> bool {
    let d = frac * (b[2] - b[0]).hypot(b[3] - b[1]);
    move |s: &State, g: &State| (s.pose.x - g.pose.x).hypot(s.pose.y - g.pose.y) >= d
}

/// Random start and goal anywhere in the bounds, any heading, at least
/// `frac` of the diagonal apart.
fn random_pair(
    rng: &mut Rng,
    spec: &Spec,
    world: &Checked,
    b: [f64; 4],
    frac: f64,
) -> Option<(State, State)> {
    let inner = [b[0] + 0.5, b[1] + 0.5, b[2] - 0.5, b[3] - 0.5];
    let start = sample(
        world,
        500,
        || random_state(spec, rng, inner, 0.0, PI),
        |_| true,
    )?;
    let apart = far_apart(b, frac);
    let goal = sample(
        world,
        500,
        || random_state(spec, rng, inner, 0.0, PI),
        |g| apart(&start, g),
    )?;
    Some((start, goal))
}

/// A yard (`[35, 50] × [25, 35]` m, trailer ×1.2) with `6..=14` shipping
/// containers (6.06 or 12.19 × 2.44 m, axis-aligned in 60 % of draws, else
/// at any angle, overlaps allowed: stacks) and `4..=13` pillars (radius
/// `[0.25, 0.6]` m); start and goal anywhere, any heading, at least 0.4
/// diagonals apart.
pub(crate) fn yard(rng: &mut Rng, kind: Kind) -> Option<Built> {
    let spec = Spec::sample(kind, rng, 1.0);
    let s = if kind == Kind::Car { 1.0 } else { 1.2 };
    let b = [
        0.0,
        0.0,
        r3(s * rng.uniform(35.0, 50.0)),
        r3(s * rng.uniform(25.0, 35.0)),
    ];
    let mut obstacles = Vec::new();
    for _ in 0..6 + rng.below(9) {
        let len = if rng.unit() < 0.3 { 12.19 } else { 6.06 };
        let a = if rng.unit() < 0.6 {
            pick(rng, &[0.0, FRAC_PI_2])
        } else {
            rng.uniform(0.0, PI)
        };
        let cx = rng.uniform(b[0] + 2.0, b[2] - 2.0);
        let cy = rng.uniform(b[1] + 2.0, b[3] - 2.0);
        obstacles.push(rotated_rect(cx, cy, len, 2.44, a));
    }
    for _ in 0..4 + rng.below(10) {
        obstacles.push(disk(
            rng.uniform(b[0] + 1.0, b[2] - 1.0),
            rng.uniform(b[1] + 1.0, b[3] - 1.0),
            rng.uniform(0.25, 0.6),
        ));
    }
    let n = obstacles.len();
    let draft = Draft {
        bounds: b,
        obstacles,
        map: None,
        spec,
    };
    let world = draft.world()?;
    let (start, goal) = random_pair(rng, &spec, &world, b, 0.4)?;
    finish(
        draft,
        start,
        goal,
        "yard",
        format!(
            "container yard {:.0} x {:.0} m, {n} containers and pillars, {}",
            b[2],
            b[3],
            vehicle_text(&spec)
        ),
    )
}

/// A random simple polygon: star-shaped about `(cx, cy)` (`5..=9`
/// vertices at increasing angles, radii `[0.35, 1]·r`), or an L or U
/// shape of size `2r` at any angle.
fn polygon(rng: &mut Rng, cx: f64, cy: f64, r: f64) -> Obstacle {
    let shape = rng.below(10);
    let pts: Vec<(f64, f64)> = if shape < 6 {
        let k = 5 + rng.below(5);
        (0..k)
            .map(|i| {
                let a = (i as f64 + rng.uniform(0.15, 0.85)) * 2.0 * PI / k as f64;
                let rr = r * rng.uniform(0.35, 1.0);
                (rr * a.cos(), rr * a.sin())
            })
            .collect()
    } else {
        let t = r * rng.uniform(0.3, 0.5);
        if shape < 8 {
            vec![
                (-r, -r),
                (r, -r),
                (r, -r + t),
                (-r + t, -r + t),
                (-r + t, r),
                (-r, r),
            ]
        } else {
            vec![
                (-r, -r),
                (r, -r),
                (r, r),
                (r - t, r),
                (r - t, -r + t),
                (-r + t, -r + t),
                (-r + t, r),
                (-r, r),
            ]
        }
    };
    let a = rng.uniform(0.0, 2.0 * PI);
    let (s, c) = a.sin_cos();
    Obstacle::Polygon {
        points: pts
            .iter()
            .map(|&(u, v)| [r3(cx + c * u - s * v), r3(cy + s * u + c * v)])
            .collect(),
    }
}

/// Random clutter: `10..=25` non-convex polygons (star-shaped, L, U; size
/// `[0.8, 2.2]` m) in `30 × 20` m (trailer `40 × 26`); start in the left
/// third, goal in the right third, any headings.
pub(crate) fn clutter(rng: &mut Rng, kind: Kind) -> Option<Built> {
    let spec = Spec::sample(kind, rng, 1.0);
    let b = if kind == Kind::Car {
        [0.0, 0.0, 30.0, 20.0]
    } else {
        [0.0, 0.0, 40.0, 26.0]
    };
    let n = 10 + rng.below(16);
    let obstacles: Vec<Obstacle> = (0..n)
        .map(|_| {
            let cx = rng.uniform(b[2] * 0.15, b[2] * 0.85);
            let cy = rng.uniform(1.0, b[3] - 1.0);
            let r = rng.uniform(0.8, 2.2);
            polygon(rng, cx, cy, r)
        })
        .collect();
    let draft = Draft {
        bounds: b,
        obstacles,
        map: None,
        spec,
    };
    let world = draft.world()?;
    let left = [0.5, 0.5, b[2] / 3.0, b[3] - 0.5];
    let right = [2.0 * b[2] / 3.0, 0.5, b[2] - 0.5, b[3] - 0.5];
    let start = sample(
        &world,
        500,
        || random_state(&spec, rng, left, 0.0, PI),
        |_| true,
    )?;
    let goal = sample(
        &world,
        500,
        || random_state(&spec, rng, right, 0.0, PI),
        |_| true,
    )?;
    finish(
        draft,
        start,
        goal,
        "clutter",
        format!("{n} random non-convex polygons, {}", vehicle_text(&spec)),
    )
}

/// Rooms: a `nx × ny` grid of rooms (`nx ∈ 2..=3`, `ny = 2`) with walls of
/// 0.3 m, one doorway of `width + [2, 4]` m in every wall between rooms,
/// `3..=8` pieces of furniture; returned as obstacles to rasterize.
fn rooms(rng: &mut Rng, spec: &Spec, b: [f64; 4]) -> Vec<Obstacle> {
    let nx = 2 + rng.below(2);
    let ny = 2;
    let t = 0.3;
    let door = spec.width + rng.uniform(2.0, 4.0);
    let mut v = vec![
        rect(0.0, 0.0, b[2], t),
        rect(0.0, b[3] - t, b[2], b[3]),
        rect(0.0, 0.0, t, b[3]),
        rect(b[2] - t, 0.0, b[2], b[3]),
    ];
    let (dx, dy) = (b[2] / nx as f64, b[3] / ny as f64);
    // Vertical walls between columns, one door per room they bound.
    for i in 1..nx {
        let x = i as f64 * dx;
        for j in 0..ny {
            let (y0, y1) = (j as f64 * dy, (j + 1) as f64 * dy);
            let d0 = rng.uniform(y0 + 1.0, (y1 - door - 1.0).max(y0 + 1.0));
            v.push(rect(x - t / 2.0, y0, x + t / 2.0, d0));
            v.push(rect(x - t / 2.0, d0 + door, x + t / 2.0, y1));
        }
    }
    for j in 1..ny {
        let y = j as f64 * dy;
        for i in 0..nx {
            let (x0, x1) = (i as f64 * dx, (i + 1) as f64 * dx);
            let d0 = rng.uniform(x0 + 1.0, (x1 - door - 1.0).max(x0 + 1.0));
            v.push(rect(x0, y - t / 2.0, d0, y + t / 2.0));
            v.push(rect(d0 + door, y - t / 2.0, x1, y + t / 2.0));
        }
    }
    for _ in 0..3 + rng.below(6) {
        let cx = rng.uniform(2.0, b[2] - 2.0);
        let cy = rng.uniform(2.0, b[3] - 2.0);
        v.push(rotated_rect(
            cx,
            cy,
            rng.uniform(0.6, 2.5),
            rng.uniform(0.5, 1.5),
            pick(rng, &[0.0, FRAC_PI_2]),
        ));
    }
    v
}

/// Warehouse racks: rows of racks (1–1.4 m deep, in runs of 6–14 m with
/// cross aisles of `width + [1.5, 3]`) along `x`, aisles of `width + [1.5,
/// 3]` m between the rows.
fn racks(rng: &mut Rng, spec: &Spec, b: [f64; 4]) -> Vec<Obstacle> {
    let aisle = spec.width + rng.uniform(1.5, 3.0);
    let cross = spec.width + rng.uniform(1.5, 3.0);
    let depth = rng.uniform(1.0, 1.4);
    let mut v = Vec::new();
    let mut y = aisle;
    while y + depth + aisle < b[3] {
        let mut x = cross;
        while x + 6.0 + cross < b[2] {
            let run = rng.uniform(6.0, 14.0).min(b[2] - cross - x);
            v.push(rect(x, y, x + run, y + depth));
            x += run + cross;
        }
        y += depth + aisle;
    }
    v
}

/// Occupancy maps: rooms with doorways (PNG) and warehouse racks (PGM and
/// PNG), 0.2 m per pixel (racks in PGM: 0.25 m), `[36, 48] × [28, 36]` m;
/// each problem has its own map. Start and goal anywhere free, any
/// heading, at least 0.35 diagonals apart.
pub(crate) fn map(rng: &mut Rng, kind: Kind, variant: usize, stem: &str) -> Option<Built> {
    let spec = Spec::sample(kind, rng, 1.0);
    let (format, res, tag) = match variant {
        0 => (Format::Png, 0.2, "rooms"),
        1 => (Format::Png, 0.2, "racks"),
        _ => (Format::Pgm, 0.25, "racks"),
    };
    let wpx = (rng.uniform(36.0, 48.0) / res).round() as usize;
    let hpx = (rng.uniform(28.0, 36.0) / res).round() as usize;
    let b = [0.0, 0.0, r3(wpx as f64 * res), r3(hpx as f64 * res)];
    let shapes = if variant == 0 {
        rooms(rng, &spec, b)
    } else {
        racks(rng, &spec, b)
    };
    let ext = if format == Format::Png { "png" } else { "pgm" };
    let image = MapImage::raster(format!("maps/{stem}.{ext}"), format, wpx, hpx, res, &shapes);
    let draft = Draft {
        bounds: b,
        obstacles: Vec::new(),
        map: Some(image),
        spec,
    };
    let world = draft.world()?;
    let (start, goal) = random_pair(rng, &spec, &world, b, 0.35)?;
    finish(
        draft,
        start,
        goal,
        tag,
        format!(
            "{} map {wpx} x {hpx} px at {res} m ({}), {}",
            if variant == 0 {
                "rooms"
            } else {
                "warehouse racks"
            },
            ext.to_uppercase(),
            vehicle_text(&spec)
        ),
    )
}

/// Side of the large map in pixels.
pub(crate) const LARGE_PX: usize = 1000;

/// The large map's obstacles: 50 × 50 m at 0.05 m per pixel, 220 disks
/// (radius `[0.2, 0.8]` m) and 100 boxes (`[0.5, 3] × [0.4, 1.5]` m, any
/// angle), drawn from `seed` (one map shared by the family).
pub(crate) fn large_map_image(seed: u64) -> MapImage {
    let mut rng = Rng::stream(seed, u64::MAX);
    let side = LARGE_PX as f64 * 0.05;
    let mut shapes = Vec::new();
    for _ in 0..220 {
        shapes.push(disk(
            rng.uniform(1.0, side - 1.0),
            rng.uniform(1.0, side - 1.0),
            rng.uniform(0.2, 0.8),
        ));
    }
    for _ in 0..100 {
        shapes.push(rotated_rect(
            rng.uniform(1.5, side - 1.5),
            rng.uniform(1.5, side - 1.5),
            rng.uniform(0.5, 3.0),
            rng.uniform(0.4, 1.5),
            rng.uniform(0.0, PI),
        ));
    }
    MapImage::raster(
        "maps/large-1000.png".into(),
        Format::Png,
        LARGE_PX,
        LARGE_PX,
        0.05,
        &shapes,
    )
}

/// The large 1000 × 1000 map ([`large_map_image`]), start and goal at
/// least 0.4 diagonals (28 m) apart, any heading.
pub(crate) fn large_map(rng: &mut Rng, kind: Kind, image: &MapImage) -> Option<Built> {
    let spec = Spec::sample(kind, rng, 1.0);
    let side = LARGE_PX as f64 * 0.05;
    let b = [0.0, 0.0, side, side];
    let draft = Draft {
        bounds: b,
        obstacles: Vec::new(),
        map: Some(image.clone()),
        spec,
    };
    let world = draft.world()?;
    let (start, goal) = random_pair(rng, &spec, &world, b, 0.4)?;
    finish(
        draft,
        start,
        goal,
        "large",
        format!(
            "1000 x 1000 px map at 0.05 m, 320 obstacles, {}",
            vehicle_text(&spec)
        ),
    )
}
