//! A problem being built: its layout, the collision check of its start and
//! goal against the same world the scenario loader builds, and its TOML.

use std::fmt::Write as _;

use hitch_core::{Pose, Rng};
use hitch_world::bitmap::{OccupancyMap, Pgm};
use hitch_world::{Footprint, Obstacle, State, Vehicle, World, geom};

use crate::vehicle::Spec;

/// Clearance every generated start and goal keeps from every obstacle and
/// the bounds, in metres (above the planners' default margin of 0.02 m, so
/// that a start is not rejected by the margin alone).
pub const START_CLEARANCE: f64 = 0.05;

/// Rounds to millimetres (lengths are written with three decimals).
pub(crate) fn r3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// Rounds to 1e-4 (angles are written with four decimals).
pub(crate) fn r4(x: f64) -> f64 {
    (x * 10000.0).round() / 10000.0
}

/// The axis-aligned rectangle `[x0, x1] × [y0, y1]`, counter-clockwise.
pub(crate) fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
    Obstacle::Polygon {
        points: vec![
            [r3(x0), r3(y0)],
            [r3(x1), r3(y0)],
            [r3(x1), r3(y1)],
            [r3(x0), r3(y1)],
        ],
    }
}

/// A `length × width` rectangle centred at `(cx, cy)`, long side at angle `a`.
pub(crate) fn rotated_rect(cx: f64, cy: f64, length: f64, width: f64, a: f64) -> Obstacle {
    let (s, c) = a.sin_cos();
    let (hl, hw) = (length / 2.0, width / 2.0);
    let points = [(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)]
        .iter()
        .map(|&(u, v)| [r3(cx + c * u - s * v), r3(cy + s * u + c * v)])
        .collect();
    Obstacle::Polygon { points }
}

/// A disk, rounded.
pub(crate) fn disk(cx: f64, cy: f64, r: f64) -> Obstacle {
    Obstacle::Disk {
        center: [r3(cx), r3(cy)],
        radius: r3(r),
    }
}

/// An image format of a generated map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    Pgm,
    Png,
}

/// A generated occupancy map: 8-bit grey, `0` occupied, `255` free, row 0
/// at the top (the `hitch_world::bitmap` conventions).
#[derive(Debug, Clone)]
pub(crate) struct MapImage {
    pub(crate) file: String,
    pub(crate) format: Format,
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) resolution: f64,
    pub(crate) pixels: Vec<u8>,
}

impl MapImage {
    /// Rasterizes `obstacles` over `width × height` pixels of `resolution`
    /// metres from the origin `(0, 0)`: a pixel is occupied when its centre
    /// is in an obstacle.
    pub(crate) fn raster(
        file: String,
        format: Format,
        width: usize,
        height: usize,
        resolution: f64,
        obstacles: &[Obstacle],
    ) -> MapImage {
        let mut pixels = vec![255u8; width * height];
        for o in obstacles {
            let b = o.bbox();
            let c0 = ((b[0] / resolution).floor().max(0.0)) as usize;
            let c1 = ((b[2] / resolution).ceil().max(0.0) as usize).min(width);
            let r0 = ((b[1] / resolution).floor().max(0.0)) as usize;
            let r1 = ((b[3] / resolution).ceil().max(0.0) as usize).min(height);
            for up in r0..r1 {
                for col in c0..c1 {
                    let p = [
                        (col as f64 + 0.5) * resolution,
                        (up as f64 + 0.5) * resolution,
                    ];
                    if o.contains(p) {
                        pixels[(height - 1 - up) * width + col] = 0;
                    }
                }
            }
        }
        MapImage {
            file,
            format,
            width,
            height,
            resolution,
            pixels,
        }
    }

    fn pgm(&self) -> Pgm {
        Pgm {
            width: self.width,
            height: self.height,
            maxval: 255,
            pixels: self.pixels.iter().map(|&v| v as u16).collect(),
        }
    }

    /// The file's bytes (binary P5, or an 8-bit grey PNG at the best
    /// compression).
    pub(crate) fn encode(&self) -> Result<Vec<u8>, png::EncodingError> {
        match self.format {
            Format::Pgm => Ok(self.pgm().to_p5()),
            Format::Png => {
                let mut out = Vec::new();
                {
                    let mut enc =
                        png::Encoder::new(&mut out, self.width as u32, self.height as u32);
                    enc.set_color(png::ColorType::Grayscale);
                    enc.set_depth(png::BitDepth::Eight);
                    enc.set_compression(png::Compression::High);
                    let mut w = enc.write_header()?;
                    w.write_image_data(&self.pixels)?;
                    w.finish()?;
                }
                Ok(out)
            }
        }
    }
}

/// A problem under construction.
#[derive(Debug, Clone)]
pub(crate) struct Draft {
    pub(crate) bounds: [f64; 4],
    pub(crate) obstacles: Vec<Obstacle>,
    pub(crate) map: Option<MapImage>,
    pub(crate) spec: Spec,
}

/// The world of a draft, as `hitch_world::Scenario` builds it from the
/// file (explicit obstacles, then the map's rectangles).
pub(crate) struct Checked {
    world: World,
    vehicle: Vehicle,
}

impl Draft {
    /// The world, or `None` if an obstacle is rejected (degenerate).
    pub(crate) fn world(&self) -> Option<Checked> {
        let mut world = World::new(self.bounds).ok()?;
        for (i, o) in self.obstacles.iter().enumerate() {
            world.add(o.clone(), &format!("obstacles[{i}]")).ok()?;
        }
        if let Some(m) = &self.map {
            let occ = OccupancyMap::from_pgm(&m.pgm(), m.resolution, [0.0, 0.0], 0.5);
            for (k, r) in occ.rectangles().into_iter().enumerate() {
                world
                    .add(
                        Obstacle::Polygon { points: r.to_vec() },
                        &format!("map rectangle {k}"),
                    )
                    .ok()?;
            }
        }
        Some(Checked {
            world,
            vehicle: self.spec.vehicle,
        })
    }
}

impl Checked {
    /// `true` if every body at `state` keeps [`START_CLEARANCE`] from the
    /// obstacles, the bounds and (robot and trailer) from each other, and
    /// the joint is within its limit.
    pub(crate) fn free(&self, state: State) -> bool {
        if let (Some(phi), Vehicle::Trailer { phi_max, .. } | Vehicle::Truck { phi_max, .. }) =
            (state.phi, self.vehicle)
            && phi.abs() > phi_max
        {
            return false;
        }
        // A semi-trailer's front rides over its tractor (a fifth wheel,
        // `l_r = 0`): the bodies overlap in plan view by design.
        let fifth_wheel =
            matches!(self.vehicle, Vehicle::Truck { hitch_offset, .. } if hitch_offset == 0.0);
        let bodies = self.vehicle.bodies(state);
        let clear = bodies.iter().all(|(fp, pose): &(Footprint, Pose)| {
            self.world.clearance(fp, *pose) >= START_CLEARANCE
        });
        // The robot and its trailer keep the same distance from each other
        // (the trailer planner treats their contact as an obstacle).
        let apart = match bodies.as_slice() {
            [_, _] if fifth_wheel => true,
            [(a, pa), (b, pb)] => match (a.corners(*pa), b.corners(*pb)) {
                (Some(a), Some(b)) => {
                    !geom::polygons_overlap(&a, &b)
                        && geom::polygon_distance(&a, &b) >= START_CLEARANCE
                }
                _ => true,
            },
            _ => true,
        };
        clear && apart
    }
}

/// A rounded state: position to mm, angles to 1e-4 rad; `phi` only for a
/// trailer.
pub(crate) fn state(spec: &Spec, x: f64, y: f64, theta: f64, phi: f64) -> State {
    let theta = r4(hitch_core::angle::wrap_pi(theta));
    State {
        pose: Pose::new(r3(x), r3(y), theta),
        phi: spec.phi_max().map(|_| r4(phi)),
    }
}

/// A state whose straight body spans `[a, b]` along the heading `theta`
/// through the line `(x, y) + s·u(θ)`: the reference point at `s = a + rear`.
pub(crate) fn placed(spec: &Spec, x: f64, y: f64, theta: f64, a: f64) -> State {
    let s = a + spec.rear;
    let (sn, cs) = theta.sin_cos();
    state(spec, x + s * cs, y + s * sn, theta, 0.0)
}

/// A state drawn uniformly in the box `[x0, x1] × [y0, y1]` with heading
/// `θ₀ + U(−dθ, dθ)` and, for a trailer, `φ = U(−φ_max, φ_max)/4`.
pub(crate) fn random_state(
    spec: &Spec,
    rng: &mut Rng,
    b: [f64; 4],
    theta0: f64,
    dtheta: f64,
) -> State {
    let x = rng.uniform(b[0], b[2]);
    let y = rng.uniform(b[1], b[3]);
    let t = theta0 + rng.uniform(-dtheta, dtheta);
    let phi = spec.phi_max().map_or(0.0, |m| rng.uniform(-m, m) / 4.0);
    state(spec, x, y, t, phi)
}

/// Number formatting of the files: lengths `{:.3}`, angles `{:.4}`.
fn f3(x: f64) -> String {
    format!("{x:.3}")
}

fn f4(x: f64) -> String {
    format!("{x:.4}")
}

fn footprint(fp: &Footprint) -> String {
    match *fp {
        Footprint::Rectangle {
            length,
            width,
            rear_overhang,
        } => format!(
            "{{ shape = \"rectangle\", length = {}, width = {}, rear_overhang = {} }}",
            f3(length),
            f3(width),
            f3(rear_overhang)
        ),
        Footprint::Disk { radius } => format!("{{ shape = \"disk\", radius = {} }}", f3(radius)),
    }
}

fn state_text(s: &State) -> String {
    let mut t = format!("[{}, {}, {}", f3(s.pose.x), f3(s.pose.y), f4(s.pose.theta));
    if let Some(phi) = s.phi {
        t += &format!(", {}", f4(phi));
    }
    t + "]"
}

/// The scenario file of `draft` with its header comment.
pub(crate) fn toml(
    header: &str,
    name: &str,
    description: &str,
    d: &Draft,
    start: &State,
    goal: &State,
) -> String {
    let mut s = String::new();
    for line in header.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let _ = writeln!(s, "name = \"{name}\"");
    let _ = writeln!(s, "description = \"{description}\"");
    let b = d.bounds;
    let _ = writeln!(
        s,
        "bounds = [{}, {}, {}, {}]",
        f3(b[0]),
        f3(b[1]),
        f3(b[2]),
        f3(b[3])
    );
    let _ = writeln!(s, "start = {}", state_text(start));
    let _ = writeln!(s, "goal = {}", state_text(goal));
    let _ = writeln!(s, "\n[vehicle]");
    match d.spec.vehicle {
        Vehicle::Car {
            turning_radius,
            footprint: fp,
        } => {
            let _ = writeln!(s, "kind = \"car\"");
            let _ = writeln!(s, "turning_radius = {}", f3(turning_radius));
            let _ = writeln!(s, "footprint = {}", footprint(&fp));
        }
        Vehicle::Trailer {
            l_r,
            l_t,
            phi_max,
            robot,
            trailer,
        } => {
            let _ = writeln!(s, "kind = \"trailer\"");
            let _ = writeln!(s, "l_r = {}", f3(l_r));
            let _ = writeln!(s, "l_t = {}", f3(l_t));
            let _ = writeln!(s, "phi_max = {}", f4(phi_max));
            let _ = writeln!(s, "robot = {}", footprint(&robot));
            let _ = writeln!(s, "trailer = {}", footprint(&trailer));
        }
        Vehicle::Truck {
            wheelbase,
            max_steer,
            max_steer_rate,
            hitch_offset,
            trailer_length,
            phi_max,
            tractor,
            trailer,
        } => {
            let _ = writeln!(s, "kind = \"truck\"");
            let _ = writeln!(s, "wheelbase = {}", f3(wheelbase));
            // Full precision: the steering limit is usually atan(L / R_min).
            let _ = writeln!(s, "max_steer = {max_steer:?}");
            if let Some(r) = max_steer_rate {
                let _ = writeln!(s, "max_steer_rate = {}", f4(r));
            }
            let _ = writeln!(s, "hitch_offset = {}", f3(hitch_offset));
            let _ = writeln!(s, "trailer_length = {}", f3(trailer_length));
            let _ = writeln!(s, "phi_max = {}", f4(phi_max));
            let _ = writeln!(s, "tractor = {}", footprint(&tractor));
            let _ = writeln!(s, "trailer = {}", footprint(&trailer));
        }
    }
    if let Some(m) = &d.map {
        let _ = writeln!(s, "\n[map]");
        let _ = writeln!(s, "path = \"{}\"", m.file);
        let _ = writeln!(s, "resolution = {}", f3(m.resolution));
        let _ = writeln!(s, "origin = [0.0, 0.0]");
        let _ = writeln!(s, "threshold = 0.5");
    }
    for o in &d.obstacles {
        let _ = writeln!(s, "\n[[obstacles]]");
        match o {
            Obstacle::Disk { center, radius } => {
                let _ = writeln!(s, "kind = \"disk\"");
                let _ = writeln!(s, "center = [{}, {}]", f3(center[0]), f3(center[1]));
                let _ = writeln!(s, "radius = {}", f3(*radius));
            }
            Obstacle::Polygon { points } => {
                let _ = writeln!(s, "kind = \"polygon\"");
                let pts: Vec<String> = points
                    .iter()
                    .map(|p| format!("[{}, {}]", f3(p[0]), f3(p[1])))
                    .collect();
                let _ = writeln!(s, "points = [{}]", pts.join(", "));
            }
        }
    }
    s
}
