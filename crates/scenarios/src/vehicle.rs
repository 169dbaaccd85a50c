//! Seeded vehicles: a car (turning radius, rectangular body) and a robot
//! towing a trailer (both bodies, `l_r = 0` or `l_r > 0`, `l_t`, `φ_max`),
//! with the extents the layouts are sized by.

use hitch_core::Rng;
use hitch_tractor::Tractor;
use hitch_world::{Footprint, Vehicle};

use crate::draft::{r3, r4};

/// Which kind of vehicle a problem uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A car (Reeds–Shepp: forward and reverse).
    Car,
    /// A robot towing a trailer.
    Trailer,
    /// A car-like tractor towing a trailer (`kind = "truck"`).
    Truck,
}

impl Kind {
    /// `"car"` or `"trailer"`, as in the scenario files' `vehicle.kind`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Car => "car",
            Kind::Trailer => "trailer",
            Kind::Truck => "truck",
        }
    }
}

/// A sampled vehicle and its extents along its heading when straight
/// (`φ = 0`): `front` ahead of the reference point, `rear` behind it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Spec {
    pub(crate) vehicle: Vehicle,
    /// Reference point to the front of the first body.
    pub(crate) front: f64,
    /// Reference point to the back of the last body.
    pub(crate) rear: f64,
    /// Largest body width.
    pub(crate) width: f64,
}

impl Spec {
    /// Total length when straight.
    pub(crate) fn length(&self) -> f64 {
        self.front + self.rear
    }

    /// A car: `R ∈ [3.5, 6]` m, body `[3.6, 5] × [1.6, 2]` m, rear
    /// overhang `[0.7, 1]` m; all scaled by `scale` (indoor maps use small
    /// robots).
    pub(crate) fn car(rng: &mut Rng, scale: f64) -> Spec {
        let turning_radius = r3(scale * rng.uniform(3.5, 6.0));
        let length = r3(scale * rng.uniform(3.6, 5.0));
        let width = r3(scale * rng.uniform(1.6, 2.0));
        let rear_overhang = r3(scale * rng.uniform(0.7, 1.0));
        Spec {
            vehicle: Vehicle::Car {
                turning_radius,
                footprint: Footprint::Rectangle {
                    length,
                    width,
                    rear_overhang,
                },
            },
            front: length - rear_overhang,
            rear: rear_overhang,
            width,
        }
    }

    /// A robot with a trailer: robot `[1.4, 2.2] × [1, 1.4]` m (rear
    /// overhang `[0.3, 0.5]`), `l_r = 0` for half of the draws else
    /// `[0.3, 0.8]`, `l_t ∈ [1.5, 4]`, `φ_max ∈ [0.8, 1.3]`, trailer width
    /// `[1.2, 1.6]`, rear overhang `[0.5, 1.2]`, front `[0.6, 1]·(l_t − c)`
    /// ahead of its axle, `c = max(0, robot rear overhang − l_r) + 0.3` (a
    /// tongue stays free: the bodies do not touch when straight); all scaled by `scale`.
    pub(crate) fn trailer(rng: &mut Rng, scale: f64) -> Spec {
        let rl = r3(scale * rng.uniform(1.4, 2.2));
        let rw = r3(scale * rng.uniform(1.0, 1.4));
        let rro = r3(scale * rng.uniform(0.3, 0.5));
        let l_r = if rng.unit() < 0.5 {
            0.0
        } else {
            r3(scale * rng.uniform(0.3, 0.8))
        };
        let l_t = r3(scale * rng.uniform(1.5, 4.0));
        let phi_max = r4(rng.uniform(0.8, 1.3));
        let tw = r3(scale * rng.uniform(1.2, 1.6));
        let tro = r3(scale * rng.uniform(0.5, 1.2));
        // The trailer's front stays 0.3 m (scaled) clear of the robot's
        // rear when straight.
        let clear = (rro - l_r).max(0.0) + 0.3 * scale;
        let tl = r3(tro + rng.uniform(0.6, 1.0) * (l_t - clear));
        Spec {
            vehicle: Vehicle::Trailer {
                l_r,
                l_t,
                phi_max,
                robot: Footprint::Rectangle {
                    length: rl,
                    width: rw,
                    rear_overhang: rro,
                },
                trailer: Footprint::Rectangle {
                    length: tl,
                    width: tw,
                    rear_overhang: tro,
                },
            },
            front: rl - rro,
            rear: (l_r + l_t + tro).max(rro),
            width: rw.max(tw),
        }
    }

    /// A truck: one of the three vehicles of `hitch_tractor` (a car with a
    /// caravan, a semi-trailer, a farm tractor; `preset = Some(0..3)`) or a
    /// random draw: wheelbase `[2.5, 4.5]` m, `R_min ∈ [5, 12]` m, `l_r = 0`
    /// (a fifth wheel, half of the draws) or `[0.3, 1.2]` m (a tow ball),
    /// `l_t ∈ [3, 9]` m, `φ_max ∈ [0.8, 1.3]`; the cab `wheelbase +
    /// [0.8, 1.5]` m front overhang `+ [0.6, 1.2]` m rear overhang, `[1.8,
    /// 2.55]` m wide; the trailer `[2, 2.55]` m wide, `[0.5, 2]` m behind its
    /// axle, its front `l_t + [0.3, 1.2]` m ahead of the axle over a fifth
    /// wheel, else `[0.6, 1]·(l_r + l_t − cab rear overhang − 0.3)` (a
    /// drawbar stays free). Every draw passes `hitch_tractor`'s
    /// `Tractor::validate`.
    fn tractor_draw(rng: &mut Rng, preset: Option<usize>) -> Option<Tractor> {
        Some(match preset {
            Some(0) => Tractor::car_with_caravan(),
            Some(1) => Tractor::semi_trailer(),
            Some(_) => Tractor::farm_tractor(),
            None => {
                let wheelbase = r3(rng.uniform(2.5, 4.5));
                let r_min = r3(rng.uniform(5.0, 12.0));
                let l_r = if rng.unit() < 0.5 {
                    0.0
                } else {
                    r3(rng.uniform(0.3, 1.2))
                };
                let l_t = r3(rng.uniform(3.0, 9.0));
                let phi_max = r4(rng.uniform(0.8, 1.3));
                let front = rng.uniform(0.8, 1.5);
                let cab_rear = r3(rng.uniform(0.6, 1.2));
                let cab_width = r3(rng.uniform(1.8, 2.55));
                let tw = r3(rng.uniform(2.0, 2.55));
                let tro = r3(rng.uniform(0.5, 2.0));
                let t_front = if l_r == 0.0 {
                    l_t + rng.uniform(0.3, 1.2)
                } else {
                    rng.uniform(0.6, 1.0) * (l_r + l_t - cab_rear - 0.3)
                };
                let tl = r3(tro + t_front);
                Tractor::with_min_radius(
                    wheelbase,
                    r_min,
                    l_r,
                    l_t,
                    phi_max,
                    Footprint::Rectangle {
                        length: r3(wheelbase + front + cab_rear),
                        width: cab_width,
                        rear_overhang: cab_rear,
                    },
                    Footprint::Rectangle {
                        length: tl,
                        width: tw,
                        rear_overhang: tro,
                    },
                )
                .ok()?
            }
        })
    }

    /// The spec of a tractor and its trailer.
    fn from_tractor(t: &Tractor) -> Spec {
        let extent = |fp: &Footprint| match *fp {
            Footprint::Rectangle {
                length,
                width,
                rear_overhang,
            } => (length - rear_overhang, rear_overhang, width),
            Footprint::Disk { radius } => (radius, radius, 2.0 * radius),
        };
        let (cf, cr, cw) = extent(&t.tractor_body);
        let (_, tr, tw) = extent(&t.trailer_body);
        Spec {
            vehicle: Vehicle::Truck {
                wheelbase: t.wheelbase,
                max_steer: t.max_steer,
                max_steer_rate: t.max_steer_rate,
                hitch_offset: t.hitch_offset,
                trailer_length: t.trailer_length,
                phi_max: t.phi_max,
                tractor: t.tractor_body,
                trailer: t.trailer_body,
            },
            front: cf,
            rear: (t.hitch_offset + t.trailer_length + tr).max(cr),
            width: cw.max(tw),
        }
    }

    /// A truck ([`Spec::tractor_draw`]): a preset in a quarter of the draws
    /// (each of the three equally often), else a random draw.
    pub(crate) fn truck(rng: &mut Rng) -> Spec {
        let u = rng.below(12);
        let preset = (u < 3).then_some(u);
        (0..100)
            .find_map(|_| Spec::tractor_draw(rng, preset))
            .map_or_else(
                || Spec::from_tractor(&Tractor::semi_trailer()),
                |t| Spec::from_tractor(&t),
            )
    }

    /// [`Spec::car`] or [`Spec::trailer`].
    pub(crate) fn sample(kind: Kind, rng: &mut Rng, scale: f64) -> Spec {
        match kind {
            Kind::Car => Spec::car(rng, scale),
            Kind::Trailer => Spec::trailer(rng, scale),
            Kind::Truck => Spec::truck(rng),
        }
    }

    /// The joint limit (trailer), else `None`.
    pub(crate) fn phi_max(&self) -> Option<f64> {
        match self.vehicle {
            Vehicle::Trailer { phi_max, .. } | Vehicle::Truck { phi_max, .. } => Some(phi_max),
            Vehicle::Car { .. } => None,
        }
    }
}
