//! Time per clearance query against the number of obstacles and of map
//! cells, with the obstacle index (`World::clearance`) and without it (the
//! loop of hitch-world before the index: every obstacle in turn, skipped
//! when its bounding box is farther than the best distance so far), in the
//! same run on the same queries.
//!
//! * `obstacles/{index,before}/N`: `N` = 100, 1 000, 10 000 disks and star
//!   polygons (seeded), at a constant density (one per 100 m², a square
//!   world of side `10·√N` m); a 4.4 × 1.8 m car footprint at 256 seeded
//!   poses per iteration.
//! * `map/{index,before}/C`: `C²` cells (`C` = 200, 1 000, 4 000) at 0.05 m
//!   per pixel, one blob (a disk of radius 0.3–1.2 m) per 25 m², as the
//!   map's rectangles; the same car, 256 poses.
//!
//! * `is_simple/{grid,quadratic}/N`: validation of an `N`-vertex star
//!   polygon.
//!
//! Run: `cargo bench -p hitch-world --bench index -- --warm-up-time 1 --measurement-time 3`.
// criterion's macros define undocumented functions.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hitch_car::Pose;
use hitch_world::bitmap::{OccupancyMap, Pgm};
use hitch_world::geom;
use hitch_world::{Footprint, Obstacle, World};
use std::hint::black_box;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

const CAR: Footprint = Footprint::Rectangle {
    length: 4.4,
    width: 1.8,
    rear_overhang: 0.9,
};

/// The clearance loop of hitch-world before the index (the baseline).
fn before(world: &World, fp: &Footprint, pose: Pose) -> f64 {
    let corners = fp.corners(pose).expect("rectangle");
    let b = world.bounds();
    let mut d = f64::INFINITY;
    for c in &corners {
        d = d
            .min(c[0] - b[0])
            .min(b[2] - c[0])
            .min(c[1] - b[1])
            .min(b[3] - c[1]);
    }
    if d.is_nan() || d <= 0.0 {
        return 0.0;
    }
    let fb = geom::bbox(&corners);
    for o in world.obstacles() {
        if geom::bbox_distance(o.bbox(), fb) >= d {
            continue;
        }
        d = d.min(o.distance_to_polygon(&corners));
        if d <= 0.0 {
            return 0.0;
        }
    }
    d
}

fn obstacle_world(n: usize) -> World {
    let mut rng = Rng(n as u64);
    let w = 10.0 * (n as f64).sqrt();
    let mut world = World::new([0.0, 0.0, w, w]).expect("bounds");
    for i in 0..n {
        let c = [rng.range(0.0, w), rng.range(0.0, w)];
        let r = rng.range(0.5, 2.0);
        let o = if i % 2 == 0 {
            Obstacle::Disk {
                center: c,
                radius: r,
            }
        } else {
            let k = 3 + (rng.next() % 8) as usize;
            let points = (0..k)
                .map(|j| {
                    let a = std::f64::consts::TAU * (j as f64 + rng.range(0.0, 0.8)) / k as f64;
                    let q = r * rng.range(0.3, 1.0);
                    [c[0] + q * a.cos(), c[1] + q * a.sin()]
                })
                .collect();
            Obstacle::Polygon { points }
        };
        world.add(o, "o").expect("obstacle");
    }
    world
}

fn map_world(cells: usize) -> World {
    let h = 0.05;
    let side = cells as f64 * h;
    let mut rng = Rng(cells as u64 + 7);
    let mut pixels = vec![255u16; cells * cells];
    let blobs = (side * side / 25.0) as usize;
    for _ in 0..blobs {
        let (cx, cy, r) = (
            rng.range(0.0, side),
            rng.range(0.0, side),
            rng.range(0.3, 1.2),
        );
        let (c0, c1) = (((cx - r) / h).max(0.0) as usize, ((cx + r) / h) as usize);
        let (r0, r1) = (((cy - r) / h).max(0.0) as usize, ((cy + r) / h) as usize);
        for row in r0..=r1.min(cells - 1) {
            for col in c0..=c1.min(cells - 1) {
                let (x, y) = ((col as f64 + 0.5) * h, (row as f64 + 0.5) * h);
                if (x - cx).hypot(y - cy) <= r {
                    pixels[row * cells + col] = 0;
                }
            }
        }
    }
    let pgm = Pgm {
        width: cells,
        height: cells,
        maxval: 255,
        pixels,
    };
    let map = OccupancyMap::from_pgm(&pgm, h, [0.0, 0.0], 0.5);
    let mut world = World::new([0.0, 0.0, side, side]).expect("bounds");
    for r in map.rectangles() {
        world
            .add(Obstacle::Polygon { points: r.to_vec() }, "map")
            .expect("rectangle");
    }
    world
}

fn poses(world: &World) -> Vec<Pose> {
    let b = world.bounds();
    let mut rng = Rng(99);
    (0..256)
        .map(|_| {
            Pose::new(
                rng.range(b[0] + 3.0, b[2] - 3.0),
                rng.range(b[1] + 3.0, b[3] - 3.0),
                rng.range(-3.1, 3.1),
            )
        })
        .collect()
}

fn run(c: &mut Criterion, group: &str, worlds: Vec<(usize, World)>) {
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    for (n, world) in &worlds {
        let qs = poses(world);
        // Same numbers: the index and the old loop agree on these queries.
        for q in &qs {
            let (a, b) = (world.clearance(&CAR, *q), before(world, &CAR, *q));
            assert!((a - b).abs() <= 1e-12 * (1.0 + b), "{a} vs {b}");
        }
        g.bench_with_input(BenchmarkId::new("index", n), &qs, |bch, qs| {
            bch.iter(|| {
                qs.iter()
                    .map(|&q| world.clearance(&CAR, black_box(q)))
                    .sum::<f64>()
            })
        });
        g.bench_with_input(BenchmarkId::new("before", n), &qs, |bch, qs| {
            bch.iter(|| {
                qs.iter()
                    .map(|&q| before(world, &CAR, black_box(q)))
                    .sum::<f64>()
            })
        });
    }
    g.finish();
}

fn obstacles(c: &mut Criterion) {
    let worlds = [100, 1000, 10_000]
        .into_iter()
        .map(|n| (n, obstacle_world(n)))
        .collect();
    run(c, "obstacles", worlds);
}

fn maps(c: &mut Criterion) {
    for cells in [200, 1000, 4000] {
        let world = map_world(cells);
        run(c, "map", vec![(cells, world)]);
    }
}

/// Validation of a star polygon of `n` vertices (seven lobes, radius
/// 3 ± 0.5 m, and a zigzag of the size of the edge spacing, so not convex):
/// the grid (`geom::is_simple`); the quadratic loop at 10 000.
fn polygons(c: &mut Criterion) {
    let star = |n: usize| -> Vec<[f64; 2]> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                // A 7-lobed outline with a zigzag of the edge spacing.
                let r = 3.0
                    + 0.5 * (7.0 * a).sin()
                    + 0.3 * (20.0 / n as f64) * ((k * 7919) % 13) as f64 / 13.0;
                [r * a.cos(), r * a.sin()]
            })
            .collect()
    };
    let mut g = c.benchmark_group("is_simple");
    g.sample_size(10);
    for n in [1000, 10_000, 100_000] {
        let p = star(n);
        g.bench_with_input(BenchmarkId::new("grid", n), &p, |b, p| {
            b.iter(|| geom::is_simple(black_box(p)))
        });
    }
    let p = star(10_000);
    g.bench_with_input(BenchmarkId::new("quadratic", 10_000), &p, |b, p| {
        b.iter(|| geom::is_simple_quadratic(black_box(p)))
    });
    g.finish();
}

criterion_group!(benches, obstacles, maps, polygons);
criterion_main!(benches);
