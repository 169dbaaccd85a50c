//! The world: bounds, obstacles, the occupancy predicate `R² → {true, false}`
//! of the paper's §3, footprints and their clearance.

use crate::error::Error;
use crate::geom::{self, Point};
use crate::index::{self, Field, Index};
use hitch_car::Pose;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::sync::OnceLock;

type Point4 = [f64; 4];

/// Per-thread scratch of [`World::nearest`]: the query's stamp, the stamp
/// each obstacle was last looked at, the candidates of a ring.
type Scratch = (u32, Vec<u32>, Vec<Candidate>);

/// A candidate of [`World::nearest`]: a lower bound of its distance and
/// its index, ordered so that a max-heap pops the least bound first (ties:
/// the least index).
struct Candidate(f64, usize);

impl PartialEq for Candidate {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o).is_eq()
    }
}
impl Eq for Candidate {}
impl PartialOrd for Candidate {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Candidate {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

thread_local! {
    static SEEN: std::cell::RefCell<Scratch> = const {
        std::cell::RefCell::new((0, Vec::new(), Vec::new()))
    };
}

/// Obstacles from which [`World::prefers_field`] holds.
pub const FIELD_OBSTACLES: usize = 1024;

/// An obstacle: a closed disk or a closed simple polygon (convex or not).
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacle {
    /// The disk `|p − center| ≤ radius`.
    Disk {
        /// Centre.
        center: Point,
        /// Radius `> 0`.
        radius: f64,
    },
    /// A simple polygon (its interior and boundary), vertices in either order.
    Polygon {
        /// Vertices; the last connects to the first.
        points: Vec<Point>,
    },
}

impl Obstacle {
    /// Bounding box `[x_min, y_min, x_max, y_max]`.
    pub fn bbox(&self) -> [f64; 4] {
        match self {
            Obstacle::Disk { center, radius } => [
                center[0] - radius,
                center[1] - radius,
                center[0] + radius,
                center[1] + radius,
            ],
            Obstacle::Polygon { points } => geom::bbox(points),
        }
    }

    /// `true` if `p` belongs to the obstacle.
    pub fn contains(&self, p: Point) -> bool {
        match self {
            Obstacle::Disk { center, radius } => {
                (p[0] - center[0]).hypot(p[1] - center[1]) <= *radius
            }
            Obstacle::Polygon { points } => geom::point_in_polygon(p, points),
        }
    }

    /// Distance from the closed convex or simple polygon `poly` (a
    /// footprint) to the obstacle; `0` when they overlap.
    pub fn distance_to_polygon(&self, poly: &[Point]) -> f64 {
        match self {
            Obstacle::Disk { center, radius } => {
                (geom::point_polygon_distance(*center, poly) - radius).max(0.0)
            }
            Obstacle::Polygon { points } => geom::polygon_distance(poly, points),
        }
    }

    /// Distance from the point `p` to the obstacle; `0` inside.
    pub fn distance_to_point(&self, p: Point) -> f64 {
        match self {
            Obstacle::Disk { center, radius } => {
                ((p[0] - center[0]).hypot(p[1] - center[1]) - radius).max(0.0)
            }
            Obstacle::Polygon { points } => geom::point_polygon_distance(p, points),
        }
    }
}

/// The shape of a body, in its own frame: `x` forward from the reference
/// point (the rear-axle midpoint for a car, the axle for a trailer), `y` to
/// the left.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Footprint {
    /// The rectangle `[−rear_overhang, length − rear_overhang] × [−width/2, width/2]`.
    Rectangle {
        /// Total length `> 0`.
        length: f64,
        /// Total width `> 0`.
        width: f64,
        /// Distance from the rear bumper forward to the reference point, in `[0, length]`.
        rear_overhang: f64,
    },
    /// The disk of `radius > 0` centred at the reference point.
    Disk {
        /// Radius.
        radius: f64,
    },
}

impl Footprint {
    /// Checks the dimensions; `field` names the footprint in errors.
    pub fn validate(&self, field: &str) -> Result<(), Error> {
        let bad = |f: &str, reason: &str| Error::Invalid {
            field: format!("{field}.{f}"),
            reason: reason.into(),
        };
        match *self {
            Footprint::Rectangle {
                length,
                width,
                rear_overhang,
            } => {
                if !(length.is_finite() && length > 0.0) {
                    return Err(bad("length", &format!("{length} is not a positive number")));
                }
                if !(width.is_finite() && width > 0.0) {
                    return Err(bad("width", &format!("{width} is not a positive number")));
                }
                if !(rear_overhang.is_finite() && (0.0..=length).contains(&rear_overhang)) {
                    return Err(bad(
                        "rear_overhang",
                        &format!("{rear_overhang} is not in [0, length = {length}]"),
                    ));
                }
            }
            Footprint::Disk { radius } => {
                if !(radius.is_finite() && radius > 0.0) {
                    return Err(bad("radius", &format!("{radius} is not a positive number")));
                }
            }
        }
        Ok(())
    }

    /// `ρ`, the largest distance of a footprint point from the reference
    /// point *that moves under a rotation* about it: `hypot(max(r, ℓ − r), w/2)`
    /// for a rectangle, `0` for a disk (rotation-invariant).
    pub fn reach(&self) -> f64 {
        match *self {
            Footprint::Rectangle {
                length,
                width,
                rear_overhang,
            } => rear_overhang.max(length - rear_overhang).hypot(width / 2.0),
            Footprint::Disk { .. } => 0.0,
        }
    }

    /// Radius of the largest disk centred on the body axis that fits inside
    /// the footprint: `w/2` for a rectangle, the radius for a disk (used to
    /// inflate obstacles for the holonomic path).
    pub fn inner_radius(&self) -> f64 {
        match *self {
            Footprint::Rectangle { width, length, .. } => (width / 2.0).min(length / 2.0),
            Footprint::Disk { radius } => radius,
        }
    }

    /// Radius of the smallest disk about the footprint centre that contains
    /// the footprint: `hypot(ℓ/2, w/2)` for a rectangle, the radius for a disk.
    pub fn outer_radius(&self) -> f64 {
        match *self {
            Footprint::Rectangle { width, length, .. } => (width / 2.0).hypot(length / 2.0),
            Footprint::Disk { radius } => radius,
        }
    }

    /// Offset `d` from the reference point forward to the footprint centre.
    pub fn center_offset(&self) -> f64 {
        match *self {
            Footprint::Rectangle {
                length,
                rear_overhang,
                ..
            } => length / 2.0 - rear_overhang,
            Footprint::Disk { .. } => 0.0,
        }
    }

    /// The rectangle's corners at `pose` (counter-clockwise: rear right,
    /// front right, front left, rear left), `p + Rot(θ)·b`.
    pub fn corners(&self, pose: Pose) -> Option<[Point; 4]> {
        let Footprint::Rectangle {
            length,
            width,
            rear_overhang,
        } = *self
        else {
            return None;
        };
        let (s, c) = pose.theta.sin_cos();
        let (xb, xf, h) = (-rear_overhang, length - rear_overhang, width / 2.0);
        let at = |bx: f64, by: f64| [pose.x + c * bx - s * by, pose.y + s * bx + c * by];
        Some([at(xb, -h), at(xf, -h), at(xf, h), at(xb, h)])
    }
}

/// A planning world: an axis-aligned workspace `[x_min, x_max] × [y_min,
/// y_max]` and obstacles. The free set is the open bounds minus the union of
/// the (closed) obstacles.
///
/// Queries go through an obstacle index (a uniform bucket grid over the
/// obstacles' bounding boxes, built on the first query after the last
/// [`World::add`]), so that their cost depends on the obstacles near the
/// query, not on how many there are; the results are those of the linear
/// scans ([`World::clearance_detail_linear`], …), bit for bit.
#[derive(Debug, Clone)]
pub struct World {
    bounds: [f64; 4],
    obstacles: Vec<Obstacle>,
    boxes: Vec<[f64; 4]>,
    names: Vec<String>,
    index: OnceLock<Index>,
    field: OnceLock<Field>,
    /// The distance field's lattice, when set ([`World::set_field_grid`]).
    field_grid: Option<(Point, f64)>,
}

/// `true` if `(d, rank)` is lexicographically below `(best, best_rank)`:
/// nearer, or as near with a lower rank (the bounds rank below every
/// obstacle, obstacle `i` has rank `i + 1`), the linear scan's tie rule.
#[inline]
fn better(d: f64, rank: usize, best: f64, best_rank: usize) -> bool {
    match d.partial_cmp(&best) {
        Some(Ordering::Less) => true,
        Some(Ordering::Equal) => rank < best_rank,
        _ => false,
    }
}

fn rank_of(near: Option<usize>) -> usize {
    near.map_or(0, |i| i + 1)
}

impl World {
    /// An empty world with bounds `[x_min, y_min, x_max, y_max]`.
    pub fn new(bounds: [f64; 4]) -> Result<World, Error> {
        if !(bounds.iter().all(|v| v.is_finite())
            && bounds[0] < bounds[2]
            && bounds[1] < bounds[3]
            && (bounds[2] - bounds[0]).is_finite()
            && (bounds[3] - bounds[1]).is_finite())
        {
            return Err(Error::Invalid {
                field: "bounds".into(),
                reason: format!("{bounds:?} is not a finite box with min < max"),
            });
        }
        Ok(World {
            bounds,
            obstacles: Vec::new(),
            boxes: Vec::new(),
            names: Vec::new(),
            index: OnceLock::new(),
            field: OnceLock::new(),
            field_grid: None,
        })
    }

    /// Adds an obstacle after checking it (finite, radius `> 0`, simple
    /// polygon); `name` is used in error messages (e.g. `obstacles[2]`).
    pub fn add(&mut self, obstacle: Obstacle, name: &str) -> Result<(), Error> {
        if self.obstacles.len() >= crate::limits::MAX_OBSTACLES {
            return Err(Error::Invalid {
                field: name.into(),
                reason: format!(
                    "more than {} obstacles (hitch_world::limits::MAX_OBSTACLES)",
                    crate::limits::MAX_OBSTACLES
                ),
            });
        }
        match &obstacle {
            Obstacle::Disk { center, radius } => {
                if !(center[0].is_finite() && center[1].is_finite()) {
                    return Err(Error::Invalid {
                        field: format!("{name}.center"),
                        reason: format!("{center:?} is not finite"),
                    });
                }
                if !(radius.is_finite() && *radius > 0.0) {
                    return Err(Error::Invalid {
                        field: format!("{name}.radius"),
                        reason: format!("{radius} is not a positive number"),
                    });
                }
            }
            Obstacle::Polygon { points } => {
                if points.len() > crate::limits::MAX_POLYGON_VERTICES {
                    return Err(Error::Invalid {
                        field: format!("{name}.points"),
                        reason: format!(
                            "{} vertices, above the cap of {} (hitch_world::limits::MAX_POLYGON_VERTICES)",
                            points.len(),
                            crate::limits::MAX_POLYGON_VERTICES
                        ),
                    });
                }
                if !geom::is_simple(points) {
                    return Err(Error::Invalid {
                        field: format!("{name}.points"),
                        reason: format!(
                            "not a simple polygon (need ≥ 3 finite vertices, non-zero area, no self-intersection): {} vertices",
                            points.len()
                        ),
                    });
                }
            }
        }
        self.boxes.push(obstacle.bbox());
        self.obstacles.push(obstacle);
        self.names.push(name.to_string());
        self.index = OnceLock::new();
        self.field = OnceLock::new();
        Ok(())
    }

    fn index(&self) -> &Index {
        self.index
            .get_or_init(|| Index::build(self.bounds, &self.obstacles, &self.boxes))
    }

    /// The ring search of the index for the query box `q` (offset `r`):
    /// per ring, the candidates not met before whose lower bound `lower`
    /// does not exceed the best distance plus the slack are sorted by it
    /// and evaluated by `dist` while it still does not; `refine(i)` (a
    /// second, costlier lower bound, or `-∞`) is taken only for those, and
    /// skips an obstacle without a break. `best` holds `(distance, rank)`
    /// (rank 0: the bounds, `i + 1`: obstacle `i`) and ends as the minimum
    /// over all obstacles with the linear scan's tie rule.
    ///
    /// An obstacle is looked at once per query (a per-thread stamp array,
    /// no sort of the repeats): once its bound exceeds the best plus the
    /// slack it always will, as the best only decreases; the bounds are
    /// the same as the exact distances' lower bounds, so the answer is the
    /// lexicographic minimum over all obstacles, whatever is pruned.
    #[allow(clippy::too_many_arguments)]
    fn nearest(
        &self,
        q: Point4,
        r: f64,
        best: &std::cell::Cell<(f64, usize)>,
        lower: impl Fn(usize) -> f64,
        refine: impl Fn(usize) -> f64,
        dist: impl Fn(usize) -> f64,
        value_only: bool,
    ) {
        let idx = self.index();
        let n = self.obstacles.len();
        SEEN.with(|seen| {
            let mut seen = seen.borrow_mut();
            let (stamp, marks, order) = &mut *seen;
            *stamp = stamp.wrapping_add(1);
            if *stamp == 0 || marks.len() < n {
                // A new generation of marks (first use, a larger world, or
                // the counter wrapped).
                marks.clear();
                marks.resize(n.max(marks.capacity()), 0);
                *stamp = 1;
            }
            let stamp = *stamp;
            idx.search(
                q,
                r,
                || best.get().0,
                |ids| {
                    order.clear();
                    let cut = best.get().0 + idx.slack;
                    for &i in ids.iter() {
                        if marks[i] == stamp {
                            continue;
                        }
                        marks[i] = stamp;
                        let b = lower(i);
                        // A NaN bound is kept (evaluated).
                        if b <= cut || b.is_nan() {
                            order.push(Candidate(b, i));
                        }
                    }
                    // A heap, popped in the order of the bound (ties: the
                    // index) until the break: the few nearest candidates
                    // are taken without sorting the rest.
                    let mut heap = std::collections::BinaryHeap::from(std::mem::take(order));
                    while let Some(Candidate(bd, i)) = heap.pop() {
                        let (d, rank) = best.get();
                        // Past a bound above the best, or (for the value only)
                        // once it is 0: no other obstacle changes the value.
                        if bd > d + idx.slack || (value_only && d <= 0.0) {
                            break;
                        }
                        if refine(i) > d + idx.slack {
                            continue;
                        }
                        let di = dist(i);
                        if better(di, i + 1, d, rank) {
                            best.set((di, i + 1));
                        }
                    }
                    *order = heap.into_vec();
                },
            );
        });
    }

    fn inside(&self, p: Point) -> bool {
        let b = self.bounds;
        p[0] > b[0] && p[0] < b[2] && p[1] > b[1] && p[1] < b[3]
    }

    /// The bounds `[x_min, y_min, x_max, y_max]`.
    pub fn bounds(&self) -> [f64; 4] {
        self.bounds
    }

    /// The obstacles, in insertion order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Name of obstacle `i` (as given to [`World::add`]).
    pub fn name(&self, i: usize) -> &str {
        self.names.get(i).map_or("?", String::as_str)
    }

    /// The paper's function `R² → {true, false}`: `true` if `(x, y)` lies in
    /// an obstacle or outside the open bounds.
    pub fn occupied(&self, x: f64, y: f64) -> bool {
        if !self.inside([x, y]) {
            return true;
        }
        self.index().at_point([x, y]).any(|i| {
            let b = self.boxes[i];
            x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3] && self.obstacles[i].contains([x, y])
        })
    }

    /// [`World::occupied`] by the linear scan over all obstacles (the
    /// reference the index is tested against, and the benchmarks' baseline).
    pub fn occupied_linear(&self, x: f64, y: f64) -> bool {
        if !self.inside([x, y]) {
            return true;
        }
        self.obstacles.iter().any(|o| o.contains([x, y]))
    }

    /// Clearance of a disk of radius `r` centred at `p`: distance from the
    /// disk to the obstacles and the bounds' complement, `0` when it touches.
    pub fn disk_clearance(&self, p: Point, r: f64) -> f64 {
        self.disk_clearance_detail(p, r).0
    }

    /// [`World::disk_clearance`] by the linear scan over all obstacles.
    pub fn disk_clearance_linear(&self, p: Point, r: f64) -> f64 {
        self.disk_clearance_detail_linear(p, r).0
    }

    /// Clearance of `footprint` at `pose`: the Euclidean distance between
    /// the footprint and the obstacles ∪ complement of the bounds, `0` when
    /// they overlap. It is 1-Lipschitz in the displacement of the footprint.
    pub fn clearance(&self, footprint: &Footprint, pose: Pose) -> f64 {
        self.clearance_search(footprint, pose, true).0
    }

    /// [`World::clearance`] and what is nearest: `Some(i)` for obstacle `i`,
    /// `None` for the bounds (the bounds win a tie, then the lowest index;
    /// when the footprint overlaps obstacles, the lowest index it overlaps).
    pub fn clearance_detail(&self, footprint: &Footprint, pose: Pose) -> (f64, Option<usize>) {
        self.clearance_search(footprint, pose, false)
    }

    /// [`World::clearance_detail`]; with `value_only`, the search stops at
    /// the first overlap (the value is `0` whichever obstacle it is).
    fn clearance_search(
        &self,
        footprint: &Footprint,
        pose: Pose,
        value_only: bool,
    ) -> (f64, Option<usize>) {
        let Some(corners) = footprint.corners(pose) else {
            return self.disk_clearance_detail([pose.x, pose.y], footprint.inner_radius());
        };
        let mut d = self.corner_bounds_distance(&corners);
        if d.is_nan() || d <= 0.0 {
            return (0.0, None);
        }
        let fb = geom::bbox(&corners);
        let best = std::cell::Cell::new((d, 0usize));
        // The footprint lies in the disk about its centre through its
        // corners: a second lower bound, tighter than the box when the
        // footprint is turned.
        let c = [
            0.5 * (corners[0][0] + corners[2][0]),
            0.5 * (corners[0][1] + corners[2][1]),
        ];
        let rho = 0.5 * (corners[0][0] - corners[2][0]).hypot(corners[0][1] - corners[2][1]);
        // A third, in the footprint's own frame (where it is the box
        // `[−r, ℓ − r] × [−w/2, w/2]`): the distance from that box to the
        // obstacle's box in the same frame (tight for small obstacles on
        // a turned footprint).
        let frame = footprint_frame(footprint, pose);
        let lower = |i: usize| {
            let bb = self.boxes[i];
            index::box_distance(bb, fb).max(index::box_distance(bb, [c[0], c[1], c[0], c[1]]) - rho)
        };
        let refine = |i: usize| match frame {
            Some(fr) => fr.distance_to(&self.obstacles[i]),
            None => f64::NEG_INFINITY,
        };
        self.nearest(
            fb,
            0.0,
            &best,
            lower,
            refine,
            |i| self.obstacles[i].distance_to_polygon(&corners),
            value_only,
        );
        let (bd, br) = best.get();
        d = bd;
        (d, br.checked_sub(1))
    }

    /// [`World::clearance_detail`] by the linear scan over all obstacles
    /// (the reference the index is tested against, and the benchmarks'
    /// baseline).
    pub fn clearance_detail_linear(
        &self,
        footprint: &Footprint,
        pose: Pose,
    ) -> (f64, Option<usize>) {
        let Some(corners) = footprint.corners(pose) else {
            return self.disk_clearance_detail_linear([pose.x, pose.y], footprint.inner_radius());
        };
        let d = self.corner_bounds_distance(&corners);
        if d.is_nan() || d <= 0.0 {
            return (0.0, None);
        }
        let (mut d, mut near) = (d, None);
        for (i, o) in self.obstacles.iter().enumerate() {
            let di = o.distance_to_polygon(&corners);
            if better(di, i + 1, d, rank_of(near)) {
                d = di;
                near = Some(i);
            }
        }
        (d, near)
    }

    /// Least distance from the corners of a convex footprint to the
    /// bounds' complement (attained at a vertex: the walls are half-planes).
    fn corner_bounds_distance(&self, corners: &[Point; 4]) -> f64 {
        let b = self.bounds;
        let mut d = f64::INFINITY;
        for c in corners {
            d = d
                .min(c[0] - b[0])
                .min(b[2] - c[0])
                .min(c[1] - b[1])
                .min(b[3] - c[1]);
        }
        d
    }

    fn disk_bounds_distance(&self, p: Point, r: f64) -> f64 {
        let b = self.bounds;
        (p[0] - b[0])
            .min(b[2] - p[0])
            .min(p[1] - b[1])
            .min(b[3] - p[1])
            - r
    }

    /// Disk clearance and what is nearest (as [`World::clearance_detail`]).
    pub fn disk_clearance_detail(&self, p: Point, r: f64) -> (f64, Option<usize>) {
        if !(self.inside(p) && r.is_finite() && r >= 0.0) {
            return self.disk_clearance_detail_linear(p, r);
        }
        let q = [p[0], p[1], p[0], p[1]];
        let best = std::cell::Cell::new((self.disk_bounds_distance(p, r), 0usize));
        let lower = |i: usize| index::box_distance(self.boxes[i], q) - r;
        self.nearest(
            q,
            r,
            &best,
            lower,
            |_| f64::NEG_INFINITY,
            |i| self.obstacles[i].distance_to_point(p) - r,
            false,
        );
        let (d, br) = best.get();
        (d.max(0.0), br.checked_sub(1))
    }

    /// [`World::disk_clearance_detail`] by the linear scan over all obstacles.
    pub fn disk_clearance_detail_linear(&self, p: Point, r: f64) -> (f64, Option<usize>) {
        let mut d = self.disk_bounds_distance(p, r);
        let mut near = None;
        for (i, o) in self.obstacles.iter().enumerate() {
            let di = o.distance_to_point(p) - r;
            if better(di, i + 1, d, rank_of(near)) {
                d = di;
                near = Some(i);
            }
        }
        (d.max(0.0), near)
    }

    /// `true` when the world has at least [`FIELD_OBSTACLES`] obstacles:
    /// then an exact clearance query meets many of them and the distance
    /// field's bounds ([`World::clearance_lower_bound`]) cost less than it,
    /// so [`crate::check::check_path`] takes them first; with fewer, the
    /// field's construction (tens of milliseconds) would cost more than it
    /// saves.
    pub fn prefers_field(&self) -> bool {
        self.obstacles.len() >= FIELD_OBSTACLES
    }

    fn field(&self) -> &Field {
        self.field.get_or_init(|| {
            Field::build(self.bounds, &self.obstacles, &self.boxes, self.field_grid)
        })
    }

    /// Builds the distance field behind [`World::clearance_lower_bound`]
    /// and [`World::point_clearance_bounds`] now (it is otherwise built on
    /// their first call after the last [`World::add`]); its cell side, in
    /// metres (by default a square of `area / 262 144`; the lattice's side
    /// after [`World::set_field_grid`]).
    pub fn field_cell(&self) -> f64 {
        self.field().g
    }

    /// Puts the distance field ([`World::point_clearance_bounds`],
    /// [`World::clearance_lower_bound`]) on the lattice of square cells of
    /// side `cell` with a corner at `corner`, covering the bounds (by
    /// default: `512 × 512` cells over the bounds). On an occupancy map's
    /// own pixel lattice (its origin and resolution, no rotation) the field
    /// marks exactly the occupied pixels, and its bounds are within about
    /// `1.4 cell` of the distance: [`Scenario`](crate::Scenario) sets it so
    /// for a scenario with an unrotated map. The field takes one `f32` per
    /// cell (built on the first query, as before).
    ///
    /// Errors: a non-finite corner, a cell that is not a positive number,
    /// or more than [`crate::limits::MAX_FIELD_CELLS`] cells over the
    /// bounds ([`Error::Invalid`] naming `field_grid`); the world is then
    /// unchanged.
    pub fn set_field_grid(&mut self, corner: Point, cell: f64) -> Result<(), Error> {
        let bad = |reason: String| Error::Invalid {
            field: "field_grid".into(),
            reason,
        };
        if !(corner[0].is_finite() && corner[1].is_finite()) {
            return Err(bad(format!("corner {corner:?} is not finite")));
        }
        if !(cell.is_finite() && cell > 0.0) {
            return Err(bad(format!("cell {cell} is not a positive number")));
        }
        let b = self.bounds;
        let nx = ((b[2] - b[0]) / cell).ceil() + 1.0;
        let ny = ((b[3] - b[1]) / cell).ceil() + 1.0;
        let cells = nx * ny;
        if !(cells.is_finite() && cells <= crate::limits::MAX_FIELD_CELLS as f64) {
            return Err(bad(format!(
                "cell {cell} m gives {cells:.3e} cells over the bounds {b:?}, above the cap of {} (hitch_world::limits::MAX_FIELD_CELLS)",
                crate::limits::MAX_FIELD_CELLS
            )));
        }
        self.field_grid = Some((corner, cell));
        self.field = OnceLock::new();
        Ok(())
    }

    /// Bounds `(lower, upper)` of [`World::disk_clearance`]`(p, 0)` (the
    /// distance from `p` to the obstacles and the bounds' complement) from a
    /// distance field: `lower ≤ distance ≤ upper`, `upper − lower ≤ 2√2 g`
    /// (plus the walls' exact distance), `g` = [`World::field_cell`]; a few
    /// nanoseconds, whatever the number of obstacles. `(0, 0)` outside the
    /// open bounds.
    ///
    /// The field marks every cell of side `g` that may hold an obstacle
    /// point (a map's occupied pixels, on its own lattice:
    /// [`World::set_field_grid`]) and takes the exact Euclidean distance
    /// transform of the marks (Felzenszwalb & Huttenlocher); a point's
    /// distance is within `|p − c| + g/√2 ≤ √2 g` of its cell's value (`c`
    /// the cell's centre).
    pub fn point_clearance_bounds(&self, p: Point) -> (f64, f64) {
        if !self.inside(p) {
            return (0.0, 0.0);
        }
        let walls = self.disk_bounds_distance(p, 0.0).max(0.0);
        let f = self.field();
        (f.lower(p).min(walls), f.upper(p).min(walls))
    }

    /// A lower bound of [`World::clearance`]`(footprint, pose)`, from the
    /// distance field of [`World::point_clearance_bounds`], cheap (a few
    /// dozen look-ups): `0` when it cannot tell.
    ///
    /// For a rectangle, first two quick bounds, returned when they reach
    /// `2g`: the circumscribed disk's (its centre's bound less its radius),
    /// then that of `n = ⌈2ℓ/w⌉` disks on the axis covering the rectangle.
    /// Else the field's bounds `b_j` at points `s_j = max(g, b_j/2)`
    /// apart on its boundary give `e = min (min(b_j, b_{j+1}) − s_j/2)`, a
    /// lower bound of the distance from the boundary to the obstacles
    /// (every boundary point is within `s_j/2` of a sample). When `e > 0` the band of the rectangle within `e`
    /// of its boundary is free; the rest, the rectangle shrunk by `e`, is
    /// covered by `n` disks centred on the axis, each of which is free when
    /// its centre's bound reaches its radius. Then no obstacle meets the
    /// rectangle, its distance to them is attained on its boundary, and
    /// `e` (capped by the corners' exact distance to the bounds'
    /// complement) is returned. A disk footprint: its centre's bound less
    /// the radius.
    pub fn clearance_lower_bound(&self, footprint: &Footprint, pose: Pose) -> f64 {
        let f = self.field();
        let Some(corners) = footprint.corners(pose) else {
            let r = footprint.inner_radius();
            let p = [pose.x, pose.y];
            if !self.inside(p) {
                return 0.0;
            }
            let walls = self.disk_bounds_distance(p, r);
            return (f.lower(p) - r).min(walls).max(0.0);
        };
        let walls = self.corner_bounds_distance(&corners);
        if walls.is_nan() || walls <= 0.0 {
            return 0.0;
        }
        let Footprint::Rectangle { length, width, .. } = *footprint else {
            return 0.0;
        };
        let rear = [
            0.5 * (corners[0][0] + corners[3][0]),
            0.5 * (corners[0][1] + corners[3][1]),
        ];
        let (ux, uy) = (pose.theta.cos(), pose.theta.sin());
        // Quick tiers, enough far from the obstacles: the circumscribed
        // disk about the centre, then n = ⌈2ℓ/w⌉ disks on the axis (radius
        // ≤ 1.12 · w/2) covering the rectangle.
        let centre = [rear[0] + 0.5 * length * ux, rear[1] + 0.5 * length * uy];
        let outer = f.lower(centre) - 0.5 * length.hypot(width) * (1.0 + 1e-9);
        if outer >= 2.0 * f.g {
            return outer.min(walls);
        }
        let n = ((2.0 * length / width).ceil() as usize).clamp(1, 64);
        let half = length / (2 * n) as f64;
        let rho = half.hypot(0.5 * width) * (1.0 + 1e-9);
        let mut disks = f64::INFINITY;
        for i in 0..n {
            let t = (2 * i + 1) as f64 * half;
            disks = disks.min(f.lower([rear[0] + t * ux, rear[1] + t * uy]) - rho);
        }
        if disks >= 2.0 * f.g {
            return disks.min(walls);
        }
        let mut e = f64::INFINITY;
        for k in 0..4 {
            let (a, b) = (corners[k], corners[(k + 1) % 4]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            // An adaptive walk: from a sample of bound `β` the next is
            // `s = max(g, β/2)` further (the last at the edge's end);
            // every point between two samples is within `s/2` of one,
            // so the pair gives `min(β, β') − s/2` (1-Lipschitz).
            let (mut t, mut prev) = (0.0f64, f.lower(a));
            let mut steps = 0usize;
            while t < len {
                steps += 1;
                let mut s = (0.5 * prev).max(f.g);
                let p = if t + s >= len || steps > 8192 {
                    s = len - t;
                    t = len;
                    b
                } else {
                    t += s;
                    let u = t / len;
                    [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])]
                };
                let next = f.lower(p);
                e = e.min(prev.min(next) - 0.5 * s * (1.0 + 1e-9) - 1e-12 * len);
                if e <= 0.0 {
                    return 0.0;
                }
                prev = next;
            }
        }
        // The rectangle shrunk by e, covered by n disks on the axis.
        let (il, iw) = (length - 2.0 * e, 0.5 * width - e);
        if il > 0.0 && iw > 0.0 {
            let n = ((2.0 * il / iw).ceil() as usize).clamp(1, 256);
            let half = il / (2 * n) as f64;
            let rho = half.hypot(iw) * (1.0 + 1e-9);
            for i in 0..n {
                let t = e + (2 * i + 1) as f64 * half;
                if f.lower([rear[0] + t * ux, rear[1] + t * uy]) < rho {
                    return 0.0;
                }
            }
        }
        e.max(disks).min(walls).max(0.0)
    }

    /// `true` if the footprint at `pose` touches an obstacle or leaves the
    /// open bounds (exact closed-set predicates, no tolerance).
    pub fn collides(&self, footprint: &Footprint, pose: Pose) -> bool {
        self.clearance(footprint, pose) <= 0.0
    }
}

/// A rectangular footprint's frame at a pose: origin, heading and the
/// box `[x0, x1] × [−hw, hw]` it occupies there.
#[derive(Clone, Copy)]
struct Frame {
    o: Point,
    c: f64,
    s: f64,
    x0: f64,
    x1: f64,
    hw: f64,
}

fn footprint_frame(footprint: &Footprint, pose: Pose) -> Option<Frame> {
    let Footprint::Rectangle {
        length,
        width,
        rear_overhang,
    } = *footprint
    else {
        return None;
    };
    let (s, c) = pose.theta.sin_cos();
    Some(Frame {
        o: [pose.x, pose.y],
        c,
        s,
        x0: -rear_overhang,
        x1: length - rear_overhang,
        hw: 0.5 * width,
    })
}

impl Frame {
    fn local(&self, p: Point) -> Point {
        let (dx, dy) = (p[0] - self.o[0], p[1] - self.o[1]);
        [self.c * dx + self.s * dy, -self.s * dx + self.c * dy]
    }

    /// A lower bound of the distance from the footprint to `o`: box to box
    /// in this frame (a disk: its centre's distance to the box, less the
    /// radius), up to rounding far below the index's slack.
    fn distance_to(&self, o: &Obstacle) -> f64 {
        let gap = |lo: f64, hi: f64, a: f64, b: f64| (lo - b).max(a - hi).max(0.0);
        match o {
            Obstacle::Disk { center, radius } => {
                let p = self.local(*center);
                let dx = gap(p[0], p[0], self.x0, self.x1);
                let dy = gap(p[1], p[1], -self.hw, self.hw);
                (dx * dx + dy * dy).sqrt() - radius
            }
            Obstacle::Polygon { points } => {
                let mut b = [
                    f64::INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::NEG_INFINITY,
                ];
                for p in points {
                    let q = self.local(*p);
                    b[0] = b[0].min(q[0]);
                    b[1] = b[1].min(q[1]);
                    b[2] = b[2].max(q[0]);
                    b[3] = b[3].max(q[1]);
                }
                let dx = gap(b[0], b[2], self.x0, self.x1);
                let dy = gap(b[1], b[3], -self.hw, self.hw);
                (dx * dx + dy * dy).sqrt()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearance_of_a_car_next_to_a_wall() {
        let mut w = World::new([0.0, 0.0, 20.0, 10.0]).unwrap();
        w.add(
            Obstacle::Polygon {
                points: vec![[10.0, 0.0], [12.0, 0.0], [12.0, 10.0], [10.0, 10.0]],
            },
            "wall",
        )
        .unwrap();
        let car = Footprint::Rectangle {
            length: 4.0,
            width: 2.0,
            rear_overhang: 1.0,
        };
        // Front bumper at x = 3 + 3 = 6: 4 to the wall; 1 to the bottom edge... y = 5 ± 1.
        let c = w.clearance(&car, Pose::new(3.0, 5.0, 0.0));
        assert!((c - 2.0).abs() < 1e-12, "{c}"); // rear bumper at x = 2 to the left bound
        let c = w.clearance(&car, Pose::new(6.0, 5.0, 0.0));
        assert!((c - 1.0).abs() < 1e-12, "{c}"); // front at 9
        assert!(w.collides(&car, Pose::new(8.0, 5.0, 0.0)));
        assert!(w.occupied(11.0, 5.0) && !w.occupied(5.0, 5.0) && w.occupied(-1.0, 5.0));
        assert!((car.reach() - 3f64.hypot(1.0)).abs() < 1e-15);
    }
}
