//! # hitch-scenarios: seeded families of planning problems
//!
//! The benchmark set of hitch's planners among obstacles is not a handful
//! of hand-made scenarios but *families*: seeded generators of the
//! problems a user meets, each drawn with varied vehicles, written in the
//! scenario format of [`hitch_world::scenario`] so that `hitch plan FILE`
//! runs any of them. The committed set lives in `scenarios/families/`
//! (one folder per family); `hitch-probe families report` plans every
//! problem with every method and `benches/families.rs` times a subset.
//!
//! | family | what | vehicles |
//! |---|---|---|
//! | `parallel` | parallel parking at a kerb between parked vehicles | car, trailer |
//! | `perpendicular` | into a stall of a parked row, nose in (`forward`) or reversing in (`reverse`) | car, trailer |
//! | `dock` | reverse into a loading bay, from the side or from behind the building | car, trailer |
//! | `corridor` | narrow L turns, T junctions, and the turn-around (start facing a dead end, away from the goal) | car, trailer |
//! | `yard` | shipping containers (some stacked or at angles) and pillars | car, trailer |
//! | `clutter` | random non-convex polygons (star, L, U shapes) | car, trailer |
//! | `maps` | occupancy maps (PNG and PGM): rooms with doorways, warehouse racks | car, trailer |
//! | `large-map` | one 1000 × 1000 px PNG map, 50 × 50 m, 320 obstacles | car, trailer |
//! | `truck` | reverse the trailer into a loading dock (from the side, from the front), a door off an alley, a slot of a yard walled by posts | truck |
//!
//! Vehicles: cars of turning radius 3.5–6 m and bodies 3.6–5 × 1.6–2 m;
//! robots towing trailers with `l_r = 0` (half of the draws) or
//! `0.3–0.8` m, `l_t ∈ [1.5, 4]` m, `φ_max ∈ [0.8, 1.3]` (see the
//! generator functions' docs for every range). Even problem numbers are
//! cars, odd ones trailers. Trucks (the `truck` family only): the three
//! vehicles of `hitch_tractor` (a car with a caravan, a semi-trailer, a
//! farm tractor) in a quarter of the draws, else wheelbase `[2.5, 4.5]` m,
//! `R_min ∈ [5, 12]` m, `l_r = 0` or `[0.3, 1.2]` m, `l_t ∈ [3, 9]` m,
//! `φ_max ∈ [0.8, 1.3]`. Layouts are sized by the vehicle drawn (a gap
//! of 1.25–1.8 car lengths, a corridor a few metres wider than the body).
//!
//! Every start and goal is clear of the obstacles and the bounds by
//! [`START_CLEARANCE`] (checked on the world the scenario loader builds,
//! map rectangles included), and within the joint limit. Problems are
//! *not* filtered by whether any planner solves them: a problem no method
//! solves stays in the set, so that the set is not reduced to what hitch
//! already does.
//!
//! Determinism: problem `i` of a family is drawn from
//! `Rng::stream(seed ^ h(family), i)` (`h` a fixed hash of the name), so
//! the same seed writes the same bytes on any machine; the crate's test
//! regenerates the set into a temporary folder and compares it with the
//! committed files byte for byte.
//!
//! ## Example
//!
//! ```
//! use hitch_scenarios::{SEED, generate_family};
//!
//! let problems = generate_family("corridor", SEED, 3)?;
//! assert_eq!(problems.len(), 3);
//! let dir = std::env::temp_dir().join("hitch-scenarios-doc");
//! let files = hitch_scenarios::write(&problems, &dir)?;
//! for f in &files {
//!     // Every file loads, and the loader checks its start and goal again.
//!     let sc = hitch_world::Scenario::from_file(f)?;
//!     assert!(sc.check_free("start", sc.start).is_ok());
//! }
//! # std::fs::remove_dir_all(&dir).ok();
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The whole set: `cargo run --release -p hitch-scenarios --bin generate --
//! --out scenarios/families` (see `scenarios/README.md`).

mod draft;
mod families;
mod truck;
mod vehicle;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use hitch_core::Rng;

pub use draft::START_CLEARANCE;
pub use vehicle::Kind;

/// Seed of the committed set.
pub const SEED: u64 = 14;

/// Draws per problem before the generator reports [`Error::NoDraw`].
const TRIES: usize = 100;

/// One family of the set.
#[derive(Debug, Clone, Copy)]
pub struct Family {
    /// Folder and CLI name (`--family`).
    pub name: &'static str,
    /// One line of what it is.
    pub about: &'static str,
    /// Problems in the committed set.
    pub count: usize,
}

/// The families, in the order of the reports.
pub const FAMILIES: &[Family] = &[
    Family {
        name: "parallel",
        about: "parallel parking at a kerb between parked vehicles, the start ahead of or behind the gap",
        count: 28,
    },
    Family {
        name: "perpendicular",
        about: "into a stall of a parked row, nose in (forward) or reversing in (reverse)",
        count: 32,
    },
    Family {
        name: "dock",
        about: "reverse into a loading bay, approached from the side or from behind the building",
        count: 28,
    },
    Family {
        name: "corridor",
        about: "narrow L turns and T junctions; turnaround: the start faces a dead end, away from the goal",
        count: 36,
    },
    Family {
        name: "yard",
        about: "shipping containers (stacks, any angle) and pillars, start and goal anywhere",
        count: 26,
    },
    Family {
        name: "clutter",
        about: "random non-convex polygons (star, L and U shapes), left to right",
        count: 26,
    },
    Family {
        name: "maps",
        about: "occupancy maps, one per problem: rooms with doorways (PNG), warehouse racks (PNG, PGM)",
        count: 24,
    },
    Family {
        name: "large-map",
        about: "one 1000 x 1000 px PNG map (50 x 50 m, 320 obstacles), start and goal >= 28 m apart",
        count: 10,
    },
    Family {
        name: "truck",
        about: "a truck (car-like tractor + trailer) reverses its trailer into a loading dock from the side or the front, a door off an alley, a yard slot between parked trailers",
        count: 32,
    },
];

/// Errors of the generator.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// No family of that name.
    #[error("family {0:?}: not one of {names}", names = names())]
    UnknownFamily(String),
    /// No usable draw (free start and goal) within the number of tries.
    #[error(
        "family {family}, problem {index}: no draw with a free start and goal in {tries} tries"
    )]
    NoDraw {
        /// Family.
        family: &'static str,
        /// Problem number.
        index: usize,
        /// Draws made.
        tries: usize,
    },
    /// Encoding a map image failed.
    #[error("map {file}: {message}")]
    Image {
        /// The map's file name.
        file: String,
        /// What the encoder said.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// What the system said.
        message: String,
    },
}

fn names() -> String {
    FAMILIES
        .iter()
        .map(|f| f.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// One generated problem: its scenario text and the map files it needs.
#[derive(Debug, Clone)]
pub struct Problem {
    /// Family name.
    pub family: &'static str,
    /// Problem number in the family.
    pub index: usize,
    /// The vehicle kind.
    pub kind: Kind,
    /// Layout variant (e.g. `reverse`, `turnaround`, `rooms`).
    pub variant: &'static str,
    /// File name of the scenario, `<family>-<NNN>-<kind>-<variant>.toml`.
    pub file: String,
    /// The scenario file's text.
    pub toml: String,
    /// Map files: path relative to the family folder, bytes.
    pub maps: Vec<(String, Vec<u8>)>,
}

/// A fixed hash of a family's name (FNV-1a, 64 bits), so that families
/// draw from independent streams of one seed.
fn name_hash(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The first `count` problems of family `name` drawn from `seed`
/// (problem `i` does not depend on `count`).
pub fn generate_family(name: &str, seed: u64, count: usize) -> Result<Vec<Problem>, Error> {
    let family = FAMILIES
        .iter()
        .find(|f| f.name == name)
        .ok_or_else(|| Error::UnknownFamily(name.to_string()))?;
    let fseed = seed ^ name_hash(family.name);
    let large = (family.name == "large-map").then(|| families::large_map_image(fseed));
    (0..count)
        .map(|i| {
            let mut rng = Rng::stream(fseed, i as u64);
            let kind = if family.name == "truck" {
                Kind::Truck
            } else if i % 2 == 0 {
                Kind::Car
            } else {
                Kind::Trailer
            };
            let stem = format!("{}-{i:03}", family.name);
            let built = (0..TRIES)
                .find_map(|_| match family.name {
                    "parallel" => families::parallel(&mut rng, kind),
                    "perpendicular" => families::perpendicular(&mut rng, kind, (i / 2) % 2 == 1),
                    "dock" => families::dock(&mut rng, kind, (i / 2) % 2 == 1),
                    "corridor" => families::corridor(&mut rng, kind, (i / 2) % 3),
                    "yard" => families::yard(&mut rng, kind),
                    "clutter" => families::clutter(&mut rng, kind),
                    "maps" => families::map(&mut rng, kind, (i / 2) % 3, &stem),
                    "truck" => truck::truck(&mut rng, i),
                    _ => families::large_map(&mut rng, kind, large.as_ref()?),
                })
                .ok_or(Error::NoDraw {
                    family: family.name,
                    index: i,
                    tries: TRIES,
                })?;
            let header = format!(
                "Generated by hitch-scenarios (family {}, problem {i}, seed {seed}); do not edit.\n\
                 Regenerate: cargo run --release -p hitch-scenarios --bin generate -- --out scenarios/families\n\
                 {}",
                family.name, family.about
            );
            let file = format!("{stem}-{}-{}.toml", kind.name(), built.variant);
            let toml = draft::toml(
                &header,
                &format!("{stem} {} {}", kind.name(), built.variant),
                &built.description,
                &built.draft,
                &built.start,
                &built.goal,
            );
            let maps = match &built.draft.map {
                None => Vec::new(),
                Some(m) => vec![(
                    m.file.clone(),
                    m.encode().map_err(|e| Error::Image {
                        file: m.file.clone(),
                        message: e.to_string(),
                    })?,
                )],
            };
            Ok(Problem {
                family: family.name,
                index: i,
                kind,
                variant: built.variant,
                file,
                toml,
                maps,
            })
        })
        .collect()
}

/// Every family of [`FAMILIES`] with its committed count, from `seed`.
pub fn generate_all(seed: u64) -> Result<Vec<Problem>, Error> {
    let mut v = Vec::new();
    for f in FAMILIES {
        v.extend(generate_family(f.name, seed, f.count)?);
    }
    Ok(v)
}

fn io(path: &Path, e: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `problems` under `out/<family>/` (maps under
/// `out/<family>/maps/`, each shared map once) and returns the scenario
/// files written, in order.
pub fn write(problems: &[Problem], out: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut written = BTreeSet::new();
    let mut files = Vec::new();
    for p in problems {
        let dir = out.join(p.family);
        for (name, bytes) in &p.maps {
            let path = dir.join(name);
            if written.insert(path.clone()) {
                if let Some(parent) = path.parent() {
                    std::fs::create_dir_all(parent).map_err(|e| io(parent, e))?;
                }
                std::fs::write(&path, bytes).map_err(|e| io(&path, e))?;
            }
        }
        std::fs::create_dir_all(&dir).map_err(|e| io(&dir, e))?;
        let path = dir.join(&p.file);
        std::fs::write(&path, &p.toml).map_err(|e| io(&path, e))?;
        files.push(path);
    }
    Ok(files)
}

/// The scenario files of family `name` under `root` (e.g.
/// `scenarios/families`), sorted by name.
pub fn files(root: &Path, name: &str) -> Result<Vec<PathBuf>, Error> {
    let dir = root.join(name);
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| io(&dir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    Ok(v)
}
