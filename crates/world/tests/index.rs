//! The obstacle index against the linear scans it replaces (the oracle):
//! on seeded random worlds of disks, star polygons (non-convex) and
//! occupancy-map rectangles, including obstacles larger than the grid
//! cells, obstacles partly and wholly outside the bounds, and queries near
//! and outside the bounds, every clearance, its nearest obstacle and every
//! occupancy answer are identical (bit for bit); the distance field's
//! bounds ([`World::clearance_lower_bound`],
//! [`World::point_clearance_bounds`]) hold against the linear scan, and
//! are not vacuous where the field is finer than the clearance.

use hitch_car::Pose;
use hitch_world::bitmap::{OccupancyMap, Pgm};
use hitch_world::{Footprint, Obstacle, World};

/// SplitMix64: a small seeded generator (the test's only randomness).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

fn star(rng: &mut Rng, c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    let n = 3 + (rng.next() % 9) as usize;
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * (k as f64 + rng.range(0.0, 0.8)) / n as f64;
            let rad = r * rng.range(0.3, 1.0);
            [c[0] + rad * a.cos(), c[1] + rad * a.sin()]
        })
        .collect()
}

/// A world of `n` obstacles in `[0, w] × [0, w]`, with a few outside.
fn random_world(seed: u64, n: usize, w: f64) -> World {
    let mut rng = Rng(seed);
    let mut world = World::new([0.0, 0.0, w, w]).unwrap();
    for i in 0..n {
        let c = [rng.range(-0.1 * w, 1.1 * w), rng.range(-0.1 * w, 1.1 * w)];
        // Mostly small, some large (covering many grid cells).
        let r = if rng.next().is_multiple_of(20) {
            rng.range(0.1, 0.4) * w
        } else {
            rng.range(0.05, 0.6) * w / (n as f64).sqrt()
        };
        let o = if rng.next().is_multiple_of(2) {
            Obstacle::Disk {
                center: c,
                radius: r,
            }
        } else {
            Obstacle::Polygon {
                points: star(&mut rng, c, r),
            }
        };
        world.add(o, &format!("o{i}")).unwrap();
    }
    world
}

fn footprints(rng: &mut Rng, w: f64) -> Footprint {
    let s = w / 40.0;
    if rng.next().is_multiple_of(3) {
        Footprint::Disk {
            radius: rng.range(0.1, 1.0) * s,
        }
    } else {
        let length = rng.range(0.5, 2.0) * s;
        Footprint::Rectangle {
            length,
            width: rng.range(0.3, 1.0) * s,
            rear_overhang: rng.range(0.0, 1.0) * length,
        }
    }
}

fn assert_same(world: &World, seed: u64, queries: usize) {
    let b = world.bounds();
    let w = b[2] - b[0];
    let mut rng = Rng(seed ^ 0xABCD);
    for q in 0..queries {
        let fp = footprints(&mut rng, w);
        let pose = Pose::new(
            rng.range(b[0] - 0.05 * w, b[2] + 0.05 * w),
            rng.range(b[1] - 0.05 * w, b[3] + 0.05 * w),
            rng.range(-4.0, 4.0),
        );
        let (a, na) = world.clearance_detail(&fp, pose);
        let (l, nl) = world.clearance_detail_linear(&fp, pose);
        assert!(
            a.to_bits() == l.to_bits() && na == nl,
            "seed {seed} query {q}: index ({a}, {na:?}) vs linear ({l}, {nl:?}) for {fp:?} at {pose:?}"
        );
        // The value-only search (stops at the first overlap) agrees too.
        assert_eq!(world.clearance(&fp, pose).to_bits(), l.to_bits());
        // The distance field's bounds hold: lower ≤ exact (footprint),
        // lower ≤ exact ≤ upper (point).
        let lb = world.clearance_lower_bound(&fp, pose);
        assert!(
            lb <= l && lb >= 0.0,
            "seed {seed} query {q}: bound {lb} above the clearance {l} for {fp:?} at {pose:?}"
        );
        let r = rng.range(0.0, 0.05) * w;
        let p = [pose.x, pose.y];
        let (lo, hi) = world.point_clearance_bounds(p);
        let exact = world.disk_clearance_linear(p, 0.0);
        assert!(
            lo <= exact && exact <= hi,
            "seed {seed} query {q}: point bounds [{lo}, {hi}] miss {exact} at {p:?}"
        );
        let (a, na) = world.disk_clearance_detail(p, r);
        let (l, nl) = world.disk_clearance_detail_linear(p, r);
        assert!(
            a.to_bits() == l.to_bits() && na == nl,
            "seed {seed} query {q}: disk index ({a}, {na:?}) vs linear ({l}, {nl:?})"
        );
        assert_eq!(
            world.disk_clearance(p, r).to_bits(),
            world.disk_clearance_linear(p, r).to_bits()
        );
        assert_eq!(
            world.occupied(p[0], p[1]),
            world.occupied_linear(p[0], p[1]),
            "seed {seed} query {q}: occupied at {p:?}"
        );
    }
}

#[test]
fn index_matches_the_linear_scan_on_random_worlds() {
    for seed in 0..40u64 {
        let n = [0, 1, 5, 30, 200][(seed % 5) as usize];
        let w = [10.0, 100.0, 1e4][(seed % 3) as usize];
        let world = random_world(seed, n, w);
        assert_same(&world, seed, 300);
    }
}

#[test]
fn index_matches_the_linear_scan_on_random_maps() {
    for seed in 0..12u64 {
        let mut rng = Rng(seed + 1000);
        let (width, height) = (
            20 + (rng.next() % 60) as usize,
            20 + (rng.next() % 60) as usize,
        );
        let density = rng.range(0.02, 0.5);
        let pixels = (0..width * height)
            .map(|_| if rng.unit() < density { 0 } else { 255 })
            .collect();
        let pgm = Pgm {
            width,
            height,
            maxval: 255,
            pixels,
        };
        let h = rng.range(0.05, 0.5);
        let map =
            OccupancyMap::from_pgm(&pgm, h, [rng.range(-2.0, 0.0), rng.range(-2.0, 0.0)], 0.5);
        let (wx, wy) = (width as f64 * h, height as f64 * h);
        let mut world = World::new([0.0, 0.0, wx.max(wy), wx.max(wy)]).unwrap();
        for (k, r) in map.rectangles().into_iter().enumerate() {
            world
                .add(Obstacle::Polygon { points: r.to_vec() }, &format!("r{k}"))
                .unwrap();
        }
        // The rectangles' union is the occupied pixels (pixel centres).
        for row in 0..height {
            for col in 0..width {
                let p = [
                    map.origin[0] + (col as f64 + 0.5) * h,
                    map.origin[1] + ((height - 1 - row) as f64 + 0.5) * h,
                ];
                let b = world.bounds();
                if p[0] > b[0] && p[0] < b[2] && p[1] > b[1] && p[1] < b[3] {
                    assert_eq!(world.occupied(p[0], p[1]), map.occupied[row * width + col]);
                }
            }
        }
        // Only the rectangles meeting the bounds, same occupancy inside.
        let mut culled = World::new(world.bounds()).unwrap();
        for r in map.rectangles_in(world.bounds()) {
            culled
                .add(Obstacle::Polygon { points: r.to_vec() }, "r")
                .unwrap();
        }
        assert!(culled.obstacles().len() <= world.obstacles().len());
        let mut rng = Rng(seed);
        let b = world.bounds();
        for _ in 0..2000 {
            let p = [rng.range(b[0], b[2]), rng.range(b[1], b[3])];
            assert_eq!(
                culled.occupied(p[0], p[1]),
                world.occupied(p[0], p[1]),
                "{p:?}"
            );
        }
        assert_same(&world, seed, 400);
    }
}

#[test]
fn queries_on_cell_and_obstacle_boundaries_agree() {
    // Points exactly on pixel edges and corners (closed sets: touching is
    // occupied), on a lattice aligned with the map.
    let pgm = Pgm {
        width: 8,
        height: 8,
        maxval: 255,
        pixels: (0..64)
            .map(|k| if (k / 8 + k % 8) % 3 == 0 { 0 } else { 255 })
            .collect(),
    };
    let map = OccupancyMap::from_pgm(&pgm, 0.25, [0.0, 0.0], 0.5);
    let mut world = World::new([0.0, 0.0, 2.0, 2.0]).unwrap();
    for (k, r) in map.rectangles().into_iter().enumerate() {
        world
            .add(Obstacle::Polygon { points: r.to_vec() }, &format!("r{k}"))
            .unwrap();
    }
    for i in 0..=16 {
        for j in 0..=16 {
            let p = [i as f64 * 0.125, j as f64 * 0.125];
            assert_eq!(
                world.occupied(p[0], p[1]),
                world.occupied_linear(p[0], p[1])
            );
            assert_eq!(
                world.occupied(p[0], p[1]),
                map.occupied_at(p) || !(p[0] > 0.0 && p[0] < 2.0 && p[1] > 0.0 && p[1] < 2.0)
            );
            let a = world.disk_clearance_detail(p, 0.01);
            let l = world.disk_clearance_detail_linear(p, 0.01);
            assert!(a.0.to_bits() == l.0.to_bits() && a.1 == l.1);
        }
    }
}

/// Random polygons of 65–400 vertices (above the size where the grid is
/// used): stars (simple), stars with two vertices swapped or one moved
/// (usually not simple), and polygons on a small integer lattice
/// (collinear, touching and repeated vertices are frequent).
#[test]
fn grid_polygon_validation_matches_the_quadratic_loop() {
    let mut rng = Rng(77);
    let (mut simple, mut total) = (0, 0);
    for case in 0..600 {
        let n = 65 + (rng.next() % 336) as usize;
        let mut p: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 + rng.range(0.0, 0.9)) / n as f64;
                let r = rng.range(1.0, 10.0);
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        match case % 4 {
            1 => {
                let (i, j) = (rng.next() as usize % n, rng.next() as usize % n);
                p.swap(i, j);
            }
            2 => {
                let i = rng.next() as usize % n;
                p[i] = [rng.range(-10.0, 10.0), rng.range(-10.0, 10.0)];
            }
            3 => {
                for q in &mut p {
                    *q = [(q[0] * 0.4).round(), (q[1] * 0.4).round()];
                }
            }
            _ => {}
        }
        let fast = hitch_world::geom::is_simple(&p);
        assert_eq!(
            fast,
            hitch_world::geom::is_simple_quadratic(&p),
            "case {case}"
        );
        simple += usize::from(fast);
        total += 1;
    }
    // Both outcomes are exercised.
    assert!(simple > 100 && simple < total - 100, "{simple} of {total}");
}

/// The footprint bound is positive for most poses that keep a clearance of
/// a few field cells (it is not a vacuous `0`), and never above the exact
/// clearance.
#[test]
fn the_field_bound_is_useful_where_there_is_room() {
    for seed in 0..6u64 {
        let world = random_world(seed + 77, 120, 40.0);
        let g = world.field_cell();
        let mut rng = Rng(seed);
        let (mut roomy, mut useful) = (0, 0);
        for _ in 0..2000 {
            let fp = Footprint::Rectangle {
                length: rng.range(1.0, 4.0),
                width: rng.range(0.6, 1.8),
                rear_overhang: rng.range(0.0, 0.8),
            };
            let pose = Pose::new(
                rng.range(0.0, 40.0),
                rng.range(0.0, 40.0),
                rng.range(-4.0, 4.0),
            );
            let c = world.clearance_detail_linear(&fp, pose).0;
            let lb = world.clearance_lower_bound(&fp, pose);
            assert!(lb <= c, "seed {seed}: {lb} > {c}");
            if c > 8.0 * g {
                roomy += 1;
                useful += usize::from(lb > 0.0);
            }
        }
        assert!(roomy > 20, "seed {seed}: only {roomy} roomy poses");
        assert!(
            10 * useful >= 9 * roomy,
            "seed {seed}: {useful} of {roomy} useful"
        );
    }
}

/// The distance field on a map's own pixel lattice
/// ([`World::set_field_grid`]): its bounds hold (lower ≤ exact ≤ upper for
/// points, lower ≤ exact for footprints, the index's answers unchanged),
/// it marks exactly the occupied pixels (every free pixel's centre has a
/// positive lower bound: a pixel next to an occupied one is not taken for
/// occupied), and its bounds are within `√2 g` of the distance.
#[test]
fn the_field_on_the_map_pixels_marks_the_pixels_and_bounds_the_distance() {
    for seed in 0..8u64 {
        let mut rng = Rng(seed + 4242);
        let (width, height) = (
            30 + (rng.next() % 50) as usize,
            30 + (rng.next() % 50) as usize,
        );
        let density = rng.range(0.02, 0.3);
        let pixels = (0..width * height)
            .map(|_| if rng.unit() < density { 0 } else { 255 })
            .collect();
        let pgm = Pgm {
            width,
            height,
            maxval: 255,
            pixels,
        };
        let h = rng.range(0.03, 0.3);
        let origin = [rng.range(-2.0, 0.0), rng.range(-2.0, 0.0)];
        let map = OccupancyMap::from_pgm(&pgm, h, origin, 0.5);
        let top = [origin[0] + width as f64 * h, origin[1] + height as f64 * h];
        let mut world = World::new([origin[0], origin[1], top[0], top[1]]).unwrap();
        for (k, r) in map.rectangles().into_iter().enumerate() {
            world
                .add(Obstacle::Polygon { points: r.to_vec() }, &format!("r{k}"))
                .unwrap();
        }
        world.set_field_grid(origin, h).unwrap();
        assert!((world.field_cell() - h).abs() <= 1e-12 * h);
        let b = world.bounds();
        for row in 0..height {
            for col in 0..width {
                if map.occupied[row * width + col] {
                    continue;
                }
                let p = [
                    origin[0] + (col as f64 + 0.5) * h,
                    origin[1] + ((height - 1 - row) as f64 + 0.5) * h,
                ];
                let (lo, hi) = world.point_clearance_bounds(p);
                let exact = world.disk_clearance_linear(p, 0.0);
                assert!(
                    lo <= exact && exact <= hi,
                    "seed {seed} {p:?}: [{lo}, {hi}] vs {exact}"
                );
                assert!(lo > 0.0, "seed {seed}: free pixel centre {p:?} has bound 0");
                assert!(
                    exact - lo <= 1.5 * h,
                    "seed {seed} {p:?}: {lo} far below {exact}"
                );
            }
        }
        let _ = b;
        assert_same(&world, seed, 300);
        // A lattice offset from the pixels is still sound (not exact).
        world
            .set_field_grid([origin[0] + 0.37 * h, origin[1] - 0.61 * h], 0.9 * h)
            .unwrap();
        assert_same(&world, seed + 100, 300);
    }
    let mut w = World::new([0.0, 0.0, 10.0, 10.0]).unwrap();
    for (corner, cell) in [
        ([0.0, f64::NAN], 0.1),
        ([0.0, 0.0], 0.0),
        ([0.0, 0.0], -1.0),
        ([0.0, 0.0], f64::INFINITY),
        ([0.0, 0.0], 1e-5),
    ] {
        match w.set_field_grid(corner, cell) {
            Err(hitch_world::Error::Invalid { field, .. }) => assert_eq!(field, "field_grid"),
            other => panic!("{corner:?}, {cell}: {other:?}"),
        }
    }
}
