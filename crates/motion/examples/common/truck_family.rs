//! A seeded family of truck problems among obstacles, shared by the
//! `truck_family` example (the measured table) and the truck tests: one of
//! the three `hitch-tractor` vehicles, a yard sized by the rig's length
//! with random disks (trees, bollards) and boxes (parked trailers,
//! containers), a start and a goal drawn free of them with a clearance of
//! at least 0.3 m, at least one rig length apart, `|φ| ≤ 0.3 φ_max`.

use hitch_car::Pose;
use hitch_core::Rng;
use hitch_tractor::{State, Tractor};
use hitch_world::{Obstacle, World};

/// One problem of the family.
pub(crate) struct Problem {
    /// Which vehicle (`caravan`, `semi`, `farm`).
    pub(crate) name: &'static str,
    /// The vehicle.
    pub(crate) vehicle: Tractor,
    /// The yard.
    pub(crate) world: World,
    /// Start and goal.
    pub(crate) start: State,
    /// Goal.
    pub(crate) goal: State,
}

/// Problem `index` of the family of seed `seed`.
pub(crate) fn problem(seed: u64, index: u64) -> Problem {
    let mut rng = Rng::stream(seed, index);
    let (name, vehicle) = match index % 3 {
        0 => ("caravan", Tractor::car_with_caravan()),
        1 => ("semi", Tractor::semi_trailer()),
        _ => ("farm", Tractor::farm_tractor()),
    };
    let front = match vehicle.tractor_body {
        hitch_world::Footprint::Rectangle {
            length,
            rear_overhang,
            ..
        } => length - rear_overhang,
        hitch_world::Footprint::Disk { radius } => radius,
    };
    let rig = front + vehicle.hitch_offset + vehicle.trailer_length + 2.0;
    let (w, h) = (rng.uniform(3.5, 4.5) * rig, rng.uniform(2.2, 2.8) * rig);
    let mut world = World::new([0.0, 0.0, w, h]).expect("a valid yard");
    let disks = 3 + (rng.unit() * 6.0) as usize;
    for k in 0..disks {
        let r = rng.uniform(0.4, 1.5);
        let c = [rng.uniform(0.0, w), rng.uniform(0.0, h)];
        world
            .add(
                Obstacle::Disk {
                    center: c,
                    radius: r,
                },
                &format!("disk {k}"),
            )
            .expect("a valid disk");
    }
    let boxes = 1 + (rng.unit() * 3.0) as usize;
    for k in 0..boxes {
        let (bl, bw) = (rng.uniform(0.3, 0.7) * rig, rng.uniform(2.0, 2.8));
        let (cx, cy) = (rng.uniform(0.0, w), rng.uniform(0.0, h));
        let a: f64 = if rng.unit() < 0.6 {
            0.0
        } else {
            rng.uniform(0.0, std::f64::consts::PI)
        };
        let (s, c) = a.sin_cos();
        let pts = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
            .iter()
            .map(|(u, v)| [cx + c * u * bl - s * v * bw, cy + s * u * bl + c * v * bw])
            .collect();
        world
            .add(Obstacle::Polygon { points: pts }, &format!("box {k}"))
            .expect("a valid box");
    }
    let draw = |rng: &mut Rng| loop {
        let q = State::new(
            rng.uniform(0.0, w),
            rng.uniform(0.0, h),
            rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            rng.uniform(-0.3, 0.3) * vehicle.phi_max,
        );
        let a = q.trailer_pose(&vehicle);
        let ct = world.clearance(&vehicle.tractor_body, Pose::new(q.x, q.y, q.theta));
        let cr = world.clearance(&vehicle.trailer_body, Pose::new(a[0], a[1], a[2]));
        if ct >= 0.3 && cr >= 0.3 {
            return q;
        }
    };
    let start = draw(&mut rng);
    let goal = loop {
        let g = draw(&mut rng);
        if (g.x - start.x).hypot(g.y - start.y) >= rig {
            break g;
        }
    };
    Problem {
        name,
        vehicle,
        world,
        start,
        goal,
    }
}
