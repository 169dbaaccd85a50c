//! Scenario files (TOML): bounds, vehicle, start, goal, obstacles and an
//! optional occupancy map. Every field is checked; errors name it.
//!
//! ```toml
//! name = "parallel parking"
//! bounds = [0.0, 0.0, 24.0, 8.0]          # x_min, y_min, x_max, y_max (m)
//! start = [3.0, 4.5, 0.0]                 # x, y, θ (rad); trailer, truck: x, y, θ, φ
//! goal = [11.0, 1.4, 0.0]
//!
//! [vehicle]
//! kind = "car"                            # or "trailer", "truck"
//! turning_radius = 4.0
//! footprint = { shape = "rectangle", length = 4.4, width = 1.8, rear_overhang = 0.9 }
//!
//! [[obstacles]]
//! kind = "polygon"                        # or "disk" with center, radius
//! points = [[0.0, 0.0], [8.0, 0.0], [8.0, 2.0], [0.0, 2.0]]
//!
//! [map]                                   # optional
//! path = "maps/yard.pgm"                  # PGM (P2/P5) or PNG, relative to the scenario file
//! resolution = 0.1                        # metres per pixel
//! origin = [0.0, 0.0]                     # lower-left corner of the image
//! threshold = 0.5                         # occupied if value < threshold·maxval
//! inflation = 0.0                         # optional, metres (see below)
//! ```
//!
//! **ROS maps.** Instead of `path`, a `[map]` may name the `map.yaml` of
//! ROS `map_server` (as `map_saver` writes it); the yaml gives the image,
//! `resolution`, `origin: [x, y, yaw]` (the map turned by yaw about that
//! corner), `occupied_thresh`, `free_thresh`, `negate` and `mode`
//! (`trinary`, the default, `scale` or `raw`),
//! so the scenario must not repeat `resolution`, `origin` or `threshold`
//! ([`crate::ros`] has the occupancy rule):
//!
//! ```toml
//! [map]
//! yaml = "maps/lab.yaml"                  # relative to the scenario file; its image relative to the yaml
//! unknown = "occupied"                    # default; or "free": cells between the two thresholds
//! inflation = 0.3                         # metres: a free pixel is occupied when its centre is
//!                                         # within 0.3 m of an occupied pixel's centre
//! ```
//!
//! `inflation` (`≥ 0`, default 0) applies to both kinds of map; it is
//! computed by an exact Euclidean distance transform of the pixel centres.
//! Only the map's pixels that meet the bounds become obstacles.
//!
//! **Caps** ([`crate::limits`]): files are read only if they are regular
//! files below their size cap (a device or a FIFO is an error at once);
//! images are at most [`crate::bitmap::MAX_PIXELS`] pixels (checked from
//! the header); polygons at most `MAX_POLYGON_VERTICES` vertices; worlds at
//! most `MAX_OBSTACLES` obstacles and `MAX_WORLD_SQUARES` squares of the
//! vehicle's size (its smallest body dimension); lists (`bounds`, points,
//! `center`, `origin`) must have exactly their number of items.
//!
//! A trailer vehicle is
//! `{ kind = "trailer", l_r, l_t, phi_max, robot = <footprint>, trailer = <footprint> }`
//! with the conventions of `hitch-trailer`: the hitch is `l_r` behind the
//! robot's reference point, the trailer axle `l_t` behind the hitch along
//! the heading `θ + φ`, and the trailer footprint is placed at the trailer
//! axle with heading `θ + φ`.
//!
//! A truck — a car-like tractor towing a trailer: a tractor unit with a
//! semi-trailer, a car with a caravan, a farm tractor — is
//!
//! ```toml
//! [vehicle]
//! kind = "truck"
//! wheelbase = 3.8                         # rear axle to front axle (m)
//! min_radius = 7.0                        # R_min (m) of the rear axle; or max_steer = δ_max (rad)
//! max_steer_rate = 0.5                    # optional, rad/s
//! hitch_offset = 0.0                      # l_r ≥ 0: hitch behind the rear axle (0: fifth wheel)
//! trailer_length = 10.0                   # l_t > 0: hitch to trailer axle
//! phi_max = 1.2                           # joint limit |φ| ≤ φ_max, in (0, π)
//! tractor = { shape = "rectangle", length = 6.0, width = 2.5, rear_overhang = 1.0 }
//! trailer = { shape = "rectangle", length = 13.0, width = 2.5, rear_overhang = 2.0 }
//! ```
//!
//! with start and goal `[x, y, θ, φ]` as for the trailer kind (the tractor's
//! rear-axle midpoint and heading, the joint angle). Exactly one of
//! `max_steer` (in `(0, π/2)`) and `min_radius` (`> 0`; `max_steer =
//! atan(wheelbase / min_radius)`) is given. The curvature of the tractor's
//! path is `κ = tan δ / wheelbase`, `|κ| ≤ 1 / R_min`. Each field is
//! checked here; the geometry as a whole (a trailer body overlapping the
//! tractor's straight behind, `l_t + l_r cos φ` vanishing inside the joint
//! limit) is checked by `hitch_tractor::Tractor::validate` when a planner
//! converts the vehicle.

use std::path::Path as FsPath;

use crate::bitmap::{OccupancyMap, Pgm};
use crate::error::Error;
use crate::limits;
use crate::ros::{self, MapYaml};
use crate::world::{Footprint, Obstacle, World};
use hitch_car::Pose;
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: Option<String>,
    description: Option<String>,
    bounds: Exact<4>,
    start: Vec<f64>,
    goal: Vec<f64>,
    vehicle: RawVehicle,
    #[serde(default)]
    obstacles: Vec<RawObstacle>,
    map: Option<RawMap>,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum RawObstacle {
    Disk { center: Exact<2>, radius: f64 },
    Polygon { points: Vec<Exact<2>> },
}

/// A list of exactly `N` numbers (serde's arrays drop extra items).
struct Exact<const N: usize>([f64; N]);

impl<'de, const N: usize> Deserialize<'de> for Exact<N> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        let n = v.len();
        v.try_into().map(Exact).map_err(|_| {
            serde::de::Error::custom(format!("expected a list of {N} numbers, got {n}"))
        })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    path: Option<String>,
    yaml: Option<String>,
    resolution: Option<f64>,
    origin: Option<Exact<2>>,
    threshold: Option<f64>,
    unknown: Option<Unknown>,
    #[serde(default)]
    inflation: f64,
}

/// The `[vehicle]` table as written: the truck may give `max_steer` or
/// `min_radius`; the other kinds are [`Vehicle`]'s own fields.
#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum RawVehicle {
    Car {
        turning_radius: f64,
        footprint: Footprint,
    },
    Trailer {
        l_r: f64,
        l_t: f64,
        phi_max: f64,
        robot: Footprint,
        trailer: Footprint,
    },
    Truck {
        wheelbase: f64,
        max_steer: Option<f64>,
        min_radius: Option<f64>,
        max_steer_rate: Option<f64>,
        hitch_offset: f64,
        trailer_length: f64,
        phi_max: f64,
        tractor: Footprint,
        trailer: Footprint,
    },
}

impl RawVehicle {
    /// The vehicle, with `min_radius` turned into `max_steer =
    /// atan(wheelbase / min_radius)`; field errors for the truck's steering.
    fn into_vehicle(self) -> Result<Vehicle, Error> {
        Ok(match self {
            RawVehicle::Car {
                turning_radius,
                footprint,
            } => Vehicle::Car {
                turning_radius,
                footprint,
            },
            RawVehicle::Trailer {
                l_r,
                l_t,
                phi_max,
                robot,
                trailer,
            } => Vehicle::Trailer {
                l_r,
                l_t,
                phi_max,
                robot,
                trailer,
            },
            RawVehicle::Truck {
                wheelbase,
                max_steer,
                min_radius,
                max_steer_rate,
                hitch_offset,
                trailer_length,
                phi_max,
                tractor,
                trailer,
            } => {
                let bad = |field: &str, reason: String| Error::Invalid {
                    field: format!("vehicle.{field}"),
                    reason,
                };
                if !(wheelbase.is_finite() && wheelbase > 0.0) {
                    return Err(bad(
                        "wheelbase",
                        format!("{wheelbase} is not a positive number"),
                    ));
                }
                let max_steer = match (max_steer, min_radius) {
                    (Some(_), Some(_)) => {
                        return Err(bad(
                            "min_radius",
                            "give either `max_steer` (rad) or `min_radius` (m), not both".into(),
                        ));
                    }
                    (None, None) => {
                        return Err(bad(
                            "max_steer",
                            "missing: give `max_steer` (rad) or `min_radius` (m)".into(),
                        ));
                    }
                    (Some(d), None) => d,
                    (None, Some(r)) => {
                        if !(r.is_finite() && r > 0.0) {
                            return Err(bad("min_radius", format!("{r} is not a positive number")));
                        }
                        (wheelbase / r).atan()
                    }
                };
                Vehicle::Truck {
                    wheelbase,
                    max_steer,
                    max_steer_rate,
                    hitch_offset,
                    trailer_length,
                    phi_max,
                    tractor,
                    trailer,
                }
            }
        })
    }
}

/// What the unknown cells of a ROS map are.
#[derive(Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum Unknown {
    Occupied,
    Free,
}

/// The vehicle of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Vehicle {
    /// A car (Reeds–Shepp: forward and reverse) of minimal turning radius
    /// `turning_radius`; the reference point is the rear-axle midpoint.
    Car {
        /// Minimal turning radius `R` in metres, within hitch-car's domain
        /// `[1e-6, 1e6]` ([`hitch_car::prec::MIN_RADIUS`], `MAX_RADIUS`).
        turning_radius: f64,
        /// The body.
        footprint: Footprint,
    },
    /// A robot towing a trailer (the paper's system (1)).
    Trailer {
        /// Robot reference point to hitch, `l_r ≥ 0`.
        l_r: f64,
        /// Hitch to trailer axle, `l_t > 0`.
        l_t: f64,
        /// Joint limit `|φ| ≤ φ_max`, in `(0, π)`.
        phi_max: f64,
        /// The robot's body (reference point: the robot's axle midpoint).
        robot: Footprint,
        /// The trailer's body (reference point: the trailer axle midpoint).
        trailer: Footprint,
    },
    /// A car-like tractor towing a trailer (a truck with a semi-trailer, a
    /// car with a caravan): the robot with a trailer whose towing body
    /// steers, `|δ| ≤ max_steer`, so its curvature is bounded by
    /// `tan(max_steer) / wheelbase = 1 / R_min`. The conventions of
    /// `hitch-tractor`'s `Tractor` (which checks the geometry as a whole
    /// when a planner converts it).
    Truck {
        /// Rear axle to front axle (m), `> 0`.
        wheelbase: f64,
        /// Steering limit `δ_max` (rad), in `(0, π/2)`. A scenario file may
        /// give `min_radius = R` (m) instead: `δ_max = atan(wheelbase / R)`.
        max_steer: f64,
        /// Steering-rate limit (rad/s), `> 0`, if any.
        #[serde(default)]
        max_steer_rate: Option<f64>,
        /// `l_r ≥ 0`: hitch distance behind the rear axle (m).
        hitch_offset: f64,
        /// `l_t > 0`: hitch to trailer axle (m).
        trailer_length: f64,
        /// Joint limit `|φ| ≤ φ_max`, in `(0, π)`.
        phi_max: f64,
        /// The tractor's body (reference point: its rear-axle midpoint).
        tractor: Footprint,
        /// The trailer's body (reference point: the trailer axle midpoint).
        trailer: Footprint,
    },
}

/// A configuration: the robot pose and, for a trailer or truck vehicle,
/// the joint angle `φ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Robot pose `(x, y, θ)`.
    pub pose: Pose,
    /// Joint angle `φ` (trailer and truck vehicles only).
    pub phi: Option<f64>,
}

impl Vehicle {
    /// `true` for a vehicle with a trailer (a state `(x, y, θ, φ)`): the
    /// trailer and truck kinds.
    pub fn has_trailer(&self) -> bool {
        self.phi_max().is_some()
    }

    /// The joint limit `φ_max` of a vehicle with a trailer, else `None`.
    pub fn phi_max(&self) -> Option<f64> {
        match *self {
            Vehicle::Car { .. } => None,
            Vehicle::Trailer { phi_max, .. } | Vehicle::Truck { phi_max, .. } => Some(phi_max),
        }
    }

    /// The bodies at `state` as `(footprint, pose)` pairs: the robot (or
    /// tractor), then the trailer at `axle = (x, y) − l_r u(θ) − l_t u(θ + φ)`
    /// with heading `θ + φ`, where `u(α) = (cos α, sin α)`.
    pub fn bodies(&self, state: State) -> Vec<(Footprint, Pose)> {
        match *self {
            Vehicle::Car { footprint, .. } => vec![(footprint, state.pose)],
            Vehicle::Trailer {
                l_r,
                l_t,
                robot,
                trailer,
                ..
            }
            | Vehicle::Truck {
                hitch_offset: l_r,
                trailer_length: l_t,
                tractor: robot,
                trailer,
                ..
            } => {
                let p = state.pose;
                let phi = state.phi.unwrap_or(0.0);
                let (s, c) = p.theta.sin_cos();
                let (st, ct) = (p.theta + phi).sin_cos();
                let axle = Pose::new(
                    p.x - l_r * c - l_t * ct,
                    p.y - l_r * s - l_t * st,
                    p.theta + phi,
                );
                vec![(robot, p), (trailer, axle)]
            }
        }
    }

    /// The smallest body dimension (a rectangle's shorter side, a disk's
    /// diameter; for a trailer, the smaller of the two bodies'): the scale
    /// of [`limits::MAX_WORLD_SQUARES`].
    pub fn size(&self) -> f64 {
        let of = |f: &Footprint| match *f {
            Footprint::Rectangle { length, width, .. } => length.min(width),
            Footprint::Disk { radius } => 2.0 * radius,
        };
        match self {
            Vehicle::Car { footprint, .. } => of(footprint),
            Vehicle::Trailer { robot, trailer, .. } => of(robot).min(of(trailer)),
            Vehicle::Truck {
                tractor, trailer, ..
            } => of(tractor).min(of(trailer)),
        }
    }

    fn validate(&self) -> Result<(), Error> {
        let bad = |field: &str, reason: String| Error::Invalid {
            field: field.into(),
            reason,
        };
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(field, format!("{v} is not a positive number")))
            }
        };
        let non_negative = |field: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(bad(field, format!("{v} is not a number ≥ 0")))
            }
        };
        let joint_limit = |phi_max: f64| {
            if phi_max.is_finite() && phi_max > 0.0 && phi_max < std::f64::consts::PI {
                Ok(())
            } else {
                Err(bad(
                    "vehicle.phi_max",
                    format!("{phi_max} is not in (0, π)"),
                ))
            }
        };
        match *self {
            Vehicle::Car {
                turning_radius,
                footprint,
            } => {
                if !(turning_radius.is_finite() && turning_radius > 0.0) {
                    return Err(bad(
                        "vehicle.turning_radius",
                        format!("{turning_radius} is not a positive number"),
                    ));
                }
                // hitch-car's domain of radii: a radius of 1e-12 m is a unit
                // error, not a car (it made the subdivision loop).
                let (lo, hi) = (hitch_car::prec::MIN_RADIUS, hitch_car::prec::MAX_RADIUS);
                if !(lo..=hi).contains(&turning_radius) {
                    return Err(bad(
                        "vehicle.turning_radius",
                        format!("{turning_radius} m is outside the domain [{lo:e}, {hi:e}] m"),
                    ));
                }
                footprint.validate("vehicle.footprint")
            }
            Vehicle::Trailer {
                l_r,
                l_t,
                phi_max,
                robot,
                trailer,
            } => {
                non_negative("vehicle.l_r", l_r)?;
                positive("vehicle.l_t", l_t)?;
                joint_limit(phi_max)?;
                robot.validate("vehicle.robot")?;
                trailer.validate("vehicle.trailer")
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
                positive("vehicle.wheelbase", wheelbase)?;
                if !(max_steer.is_finite()
                    && max_steer > 0.0
                    && max_steer < std::f64::consts::FRAC_PI_2)
                {
                    return Err(bad(
                        "vehicle.max_steer",
                        format!("{max_steer} is not in (0, π/2) rad"),
                    ));
                }
                if let Some(r) = max_steer_rate
                    && !(r.is_finite() && r > 0.0)
                {
                    return Err(bad(
                        "vehicle.max_steer_rate",
                        format!("{r} is not a positive number"),
                    ));
                }
                non_negative("vehicle.hitch_offset", hitch_offset)?;
                positive("vehicle.trailer_length", trailer_length)?;
                joint_limit(phi_max)?;
                tractor.validate("vehicle.tractor")?;
                trailer.validate("vehicle.trailer")
            }
        }
    }
}

/// A loaded, checked scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Display name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Bounds, obstacles and the map's occupied pixels (as rectangles).
    pub world: World,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// Start configuration.
    pub start: State,
    /// Goal configuration.
    pub goal: State,
    /// The occupancy map, if the scenario has one.
    pub map: Option<OccupancyMap>,
    /// Number of obstacles given explicitly (the map's rectangles follow).
    pub explicit_obstacles: usize,
}

impl Scenario {
    /// Reads and checks a scenario file; a map path is taken relative to
    /// the file's directory.
    pub fn from_file(path: impl AsRef<FsPath>) -> Result<Scenario, Error> {
        let path = path.as_ref();
        let bytes = limits::read_file(path, limits::MAX_SCENARIO_BYTES)?;
        let text = String::from_utf8(bytes).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: format!("not UTF-8 text: {e}"),
        })?;
        let dir = path.parent().unwrap_or(FsPath::new("."));
        Scenario::from_toml(&text, dir, &path.display().to_string())
    }

    /// Parses and checks scenario text; `base` resolves the map path and
    /// `label` names the source in errors.
    pub fn from_toml(text: &str, base: &FsPath, label: &str) -> Result<Scenario, Error> {
        let raw: Raw = toml::from_str(text).map_err(|e| Error::Parse {
            path: label.into(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let vehicle = raw.vehicle.into_vehicle()?;
        vehicle.validate()?;
        let mut world = World::new(raw.bounds.0)?;
        let b = raw.bounds.0;
        let s = vehicle.size();
        let squares = ((b[2] - b[0]) / s) * ((b[3] - b[1]) / s);
        if squares.is_nan() || squares > limits::MAX_WORLD_SQUARES {
            return Err(Error::Invalid {
                field: "bounds".into(),
                reason: format!(
                    "{b:?} is {squares:.3e} squares of the vehicle's size {s} m, above the cap of {:.0e} (hitch_world::limits::MAX_WORLD_SQUARES)",
                    limits::MAX_WORLD_SQUARES
                ),
            });
        }
        if raw.obstacles.len() > limits::MAX_OBSTACLES {
            return Err(Error::Invalid {
                field: "obstacles".into(),
                reason: format!(
                    "{} obstacles, above the cap of {}",
                    raw.obstacles.len(),
                    limits::MAX_OBSTACLES
                ),
            });
        }
        for (i, o) in raw.obstacles.iter().enumerate() {
            let o = match o {
                RawObstacle::Disk { center, radius } => Obstacle::Disk {
                    center: center.0,
                    radius: *radius,
                },
                RawObstacle::Polygon { points } => Obstacle::Polygon {
                    points: points.iter().map(|p| p.0).collect(),
                },
            };
            world.add(o, &format!("obstacles[{i}]"))?;
        }
        let explicit_obstacles = raw.obstacles.len();
        let map = match &raw.map {
            None => None,
            Some(m) => {
                let map = load_map(m, base)?;
                for (k, r) in ros::world_rectangles(&map, b).into_iter().enumerate() {
                    world.add(
                        Obstacle::Polygon { points: r.to_vec() },
                        &format!("map rectangle {k}"),
                    )?;
                }
                // The distance field on the map's own pixels (exactly its
                // occupied pixels marked) when it is not rotated and not
                // too large for the field's cap (else the default field).
                if map.yaw == 0.0 {
                    let _ = world.set_field_grid(map.origin, map.resolution);
                }
                Some(map)
            }
        };
        let start = state("start", &raw.start, &vehicle)?;
        let goal = state("goal", &raw.goal, &vehicle)?;
        let scenario = Scenario {
            name: raw.name.unwrap_or_else(|| label.to_string()),
            description: raw.description.unwrap_or_default(),
            world,
            vehicle,
            start,
            goal,
            map,
            explicit_obstacles,
        };
        scenario.check_free("start", start)?;
        scenario.check_free("goal", goal)?;
        Ok(scenario)
    }

    /// `Ok` if every body at `state` is clear of obstacles and inside the
    /// bounds, else [`Error::Collides`] naming what is hit.
    pub fn check_free(&self, field: &'static str, state: State) -> Result<(), Error> {
        for (fp, pose) in self.vehicle.bodies(state) {
            let (c, near) = self.world.clearance_detail(&fp, pose);
            if c <= 0.0 {
                let what = match near {
                    Some(i) => self.world.name(i).to_string(),
                    None => "the bounds".to_string(),
                };
                return Err(Error::Collides { field, what });
            }
        }
        Ok(())
    }
}

/// Reads the map of a scenario's `[map]` table: an image with
/// `resolution`, `origin`, `threshold`, or a ROS `map.yaml`; then the
/// unknown cells and the inflation.
fn load_map(m: &RawMap, base: &FsPath) -> Result<OccupancyMap, Error> {
    let invalid = |field: &str, reason: String| Error::Invalid {
        field: format!("map.{field}"),
        reason,
    };
    if !(m.inflation.is_finite() && m.inflation >= 0.0) {
        return Err(invalid(
            "inflation",
            format!("{} is not a number ≥ 0", m.inflation),
        ));
    }
    let (pgm, resolution, origin, yaw, occupied) = match (&m.path, &m.yaml) {
        (Some(_), Some(_)) => {
            return Err(invalid(
                "yaml",
                "give either `path` (an image) or `yaml` (a ROS map.yaml), not both".into(),
            ));
        }
        (None, None) => {
            return Err(invalid(
                "path",
                "missing: give `path` (an image) or `yaml` (a ROS map.yaml)".into(),
            ));
        }
        (Some(path), None) => {
            if m.unknown.is_some() {
                return Err(invalid(
                    "unknown",
                    "applies to a ROS map (`yaml`) only".into(),
                ));
            }
            let resolution = m
                .resolution
                .ok_or_else(|| invalid("resolution", "missing (metres per pixel)".into()))?;
            let origin = m.origin.as_ref().map_or([0.0, 0.0], |o| o.0);
            check_placement(resolution, origin)?;
            let threshold = m.threshold.unwrap_or(0.5);
            if !(threshold.is_finite() && threshold > 0.0 && threshold <= 1.0) {
                return Err(invalid(
                    "threshold",
                    format!("{threshold} is not in (0, 1]"),
                ));
            }
            let file = base.join(path);
            let bytes = limits::read_file(&file, limits::MAX_MAP_BYTES)?;
            let pgm = Pgm::decode(&bytes, &file.display().to_string())?;
            let occupied = pgm.occupancy(threshold);
            (pgm, resolution, origin, 0.0, occupied)
        }
        (None, Some(yaml)) => {
            for (set, key) in [
                (m.resolution.is_some(), "resolution"),
                (m.origin.is_some(), "origin"),
                (m.threshold.is_some(), "threshold"),
            ] {
                if set {
                    return Err(invalid(
                        key,
                        "is given by the map.yaml; remove it here".into(),
                    ));
                }
            }
            let file = base.join(yaml);
            let label = file.display().to_string();
            let bytes = limits::read_file(&file, limits::MAX_MAP_BYTES)?;
            let text = String::from_utf8(bytes).map_err(|e| Error::Io {
                path: label.clone(),
                message: format!("not UTF-8 text: {e}"),
            })?;
            let y = MapYaml::parse(&text, &label)?;
            let dir = file.parent().unwrap_or(FsPath::new("."));
            let image = dir.join(&y.image);
            let bytes = limits::read_file(&image, limits::MAX_MAP_BYTES)?;
            let pgm = Pgm::decode(&bytes, &image.display().to_string())?;
            let occupied = y.occupancy(&pgm, m.unknown != Some(Unknown::Free));
            let yaw = y.origin[2];
            (pgm, y.resolution, [y.origin[0], y.origin[1]], yaw, occupied)
        }
    };
    check_placement(resolution, origin)?;
    // Pixel edges must be distinct, well-separated numbers: a resolution
    // of at least 1 µm and at least 2⁻⁴⁰ of the map's coordinates.
    let extent = pgm.width.max(pgm.height) as f64 * resolution;
    let magnitude = origin[0].abs().max(origin[1].abs()) + extent;
    if resolution < 1e-6 || resolution < magnitude * 2f64.powi(-40) {
        return Err(invalid(
            "resolution",
            format!(
                "{resolution} m per pixel is too small (at least 1e-6 m and 2^-40 of the map's coordinates, {magnitude:.3e} m)"
            ),
        ));
    }
    let occupied = ros::inflate(pgm.width, pgm.height, &occupied, m.inflation / resolution);
    Ok(OccupancyMap {
        width: pgm.width,
        height: pgm.height,
        resolution,
        origin,
        yaw,
        occupied,
    })
}

fn check_placement(resolution: f64, origin: [f64; 2]) -> Result<(), Error> {
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(Error::Invalid {
            field: "map.resolution".into(),
            reason: format!("{resolution} is not a positive number"),
        });
    }
    if !origin.iter().all(|v| v.is_finite()) {
        return Err(Error::Invalid {
            field: "map.origin".into(),
            reason: format!("{origin:?} is not finite"),
        });
    }
    Ok(())
}

fn state(field: &'static str, v: &[f64], vehicle: &Vehicle) -> Result<State, Error> {
    let trailer = vehicle.has_trailer();
    let want = if trailer { 4 } else { 3 };
    if v.len() != want {
        return Err(Error::Invalid {
            field: field.into(),
            reason: format!(
                "expected {want} numbers ({}), got {}",
                if trailer { "x, y, θ, φ" } else { "x, y, θ" },
                v.len()
            ),
        });
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(Error::Invalid {
            field: field.into(),
            reason: format!("{x} is not finite"),
        });
    }
    let phi = if trailer { Some(v[3]) } else { None };
    if let (Some(phi), Some(phi_max)) = (phi, vehicle.phi_max())
        && phi.abs() > phi_max
    {
        return Err(Error::Invalid {
            field: field.into(),
            reason: format!(
                "joint angle |φ| = {} exceeds phi_max = {phi_max}",
                phi.abs()
            ),
        });
    }
    Ok(State {
        pose: Pose::new(v[0], v[1], v[2]),
        phi,
    })
}
