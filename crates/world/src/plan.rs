//! The car planner: Laumond, Jacobs, Taïx & Murray (1994), the scheme of the
//! seed paper's §3.
//!
//! 1. **Holonomic path** of the footprint centre: A* on an 8-connected grid
//!    over the bounds whose free cells are the centres of disks of radius
//!    [`Footprint::inner_radius`] (the largest centred disk inside the body,
//!    so a blocked cell is blocked for every heading: if no holonomic path
//!    exists, no feasible path does), then string-pulled by exact
//!    disk sweeps.
//! 2. **Subdivision**: configurations along the holonomic path carry the
//!    tangent heading (or its reverse); the Reeds–Shepp shortest path
//!    ([`hitch_car::reeds_shepp::shortest`]) between two of them is
//!    accepted if [`check_path`] certifies it, otherwise the piece is split
//!    at its midpoint, recursively (depth [`Options::max_depth`]).
//! 3. **Optimization** (shortcuts): two arc lengths `s_a < s_b` drawn from a
//!    seeded generator; the stretch between them is replaced by the
//!    Reeds–Shepp path of their poses when that is collision-free and
//!    cheaper (`length + cusp_penalty · cusps`).
//!
//! **Second method** ([`CarMethod::RrtConnect`], `hitch plan --method
//! rrt-connect`): RRT-Connect (Kuffner & LaValle 2000) with Reeds–Shepp
//! steering instead of stages 1–2: trees from the start and the goal, each
//! iteration draws a pose (uniform in the bounds and the heading, every
//! tenth draw the other tree's root), extends one tree towards it by at
//! most 2 m of the Reeds–Shepp path from its nearest node (distance
//! `|Δp| + R|Δθ|`), then connects the other tree to the new node by the
//! whole Reeds–Shepp path if [`check_path`] certifies it (else extends it
//! one step); the trees swap roles. Goal-tree edges are driven backwards
//! (segments reversed, gears flipped). Then stage 3.
//!
//! Deterministic for a given [`Options::seed`] as long as the time limit is
//! not hit (the limit cuts the optimization short and returns the best path
//! so far; hitting it before a first feasible path is [`Error::NoPath`]).

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

use crate::check::{Clearance, check_path};
use crate::error::Error;
use crate::geom::Point;
use crate::scenario::{Scenario, Vehicle};
use crate::world::{Footprint, World};
use hitch_car::{Gear, Path, Pose, Segment, reeds_shepp};

/// Planner options (all have defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Seed of the shortcut generator.
    pub seed: u64,
    /// Wall-clock limit in seconds (`None`: no limit).
    pub time_limit: Option<f64>,
    /// Clearance margin `m` of [`check_path`] (metres): accepted paths keep
    /// every sample `≥ m` away and are certified `≥ m/2` everywhere.
    pub margin: f64,
    /// Grid cell of the holonomic search (metres); `None`: a third of the
    /// inner radius, coarsened to at most [`Options::max_cells`] cells.
    pub grid: Option<f64>,
    /// Cap on the number of grid cells.
    pub max_cells: usize,
    /// Subdivision depth limit.
    pub max_depth: u32,
    /// Cap on Reeds–Shepp steering calls during subdivision.
    pub max_steer_calls: usize,
    /// Number of shortcut attempts.
    pub shortcut_iterations: usize,
    /// Cost of one cusp, in metres, for the optimization (`0`: length only).
    pub cusp_penalty: f64,
    /// The car planner's method.
    pub method: CarMethod,
    /// Shortcut attempts of the trailer planner (each one exact steering
    /// call, 3–300 ms; [`crate::trailer`]).
    pub trailer_shortcuts: usize,
    /// The trailer planner's method ([`crate::trailer::TrailerMethod`]).
    pub trailer_method: crate::trailer::TrailerMethod,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: 0,
            time_limit: None,
            margin: 0.02,
            grid: None,
            max_cells: 250_000,
            max_depth: 16,
            max_steer_calls: 20_000,
            shortcut_iterations: 300,
            cusp_penalty: 0.0,
            trailer_shortcuts: 12,
            trailer_method: crate::trailer::TrailerMethod::Auto,
            method: CarMethod::Laumond,
        }
    }
}

/// The car planner's method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CarMethod {
    /// Laumond, Jacobs, Taïx & Murray: holonomic path, subdivision,
    /// shortcuts (the module docs).
    #[default]
    Laumond,
    /// RRT-Connect (Kuffner & LaValle 2000) with Reeds–Shepp steering,
    /// then the same shortcuts (module docs, "Second method").
    RrtConnect,
}

impl CarMethod {
    /// `laumond` or `rrt-connect` (the CLI's `--method` values).
    pub fn name(self) -> &'static str {
        match self {
            CarMethod::Laumond => "laumond",
            CarMethod::RrtConnect => "rrt-connect",
        }
    }
}

/// A planned car path: consecutive Reeds–Shepp pieces and their certificate.
#[derive(Debug, Clone)]
pub struct CarPlan {
    /// The pieces; each starts where the previous ends (to `1e-9`).
    pub pieces: Vec<Path>,
    /// Total length (metres).
    pub length: f64,
    /// Gear changes along the whole path (inside and between pieces).
    pub cusps: usize,
    /// Clearance certificate of the whole path.
    pub clearance: Clearance,
    /// Planning time, seconds.
    pub seconds: f64,
    /// The holonomic path of the footprint centre (string-pulled).
    pub holonomic: Vec<Point>,
    /// Which holonomic stage gave the path: `outer disk`, `mid disk` or
    /// `footprint (x, y, θ)` (see the module docs).
    pub holonomic_method: &'static str,
    /// Reeds–Shepp steering calls made.
    pub steer_calls: usize,
    /// Shortcuts accepted by the optimization.
    pub shortcuts: usize,
    /// Length before the optimization.
    pub initial_length: f64,
    /// `true` if the time limit ended the optimization early.
    pub timed_out: bool,
}

impl CarPlan {
    /// Pose at arc length `s` (clamped to `[0, length]`).
    pub fn pose_at(&self, s: f64) -> Pose {
        let mut rest = if s.is_nan() { 0.0 } else { s.max(0.0) };
        for p in &self.pieces {
            let l = p.length();
            if rest <= l {
                return p.pose_at(rest);
            }
            rest -= l;
        }
        self.end_pose()
    }

    /// The final pose.
    pub fn end_pose(&self) -> Pose {
        self.pieces.last().map_or(Pose::ORIGIN, Path::end_pose)
    }

    /// Poses every `step` along each piece (each piece's end included).
    pub fn sample(&self, step: f64) -> Result<Vec<Pose>, Error> {
        let mut out = Vec::new();
        for p in &self.pieces {
            out.extend(p.sample(step)?);
        }
        Ok(out)
    }
}

/// A progress report of a planner: `(stage, fraction done in [0, 1])`,
/// called on the planning thread now and then (the CLI draws a bar).
pub type Progress<'a> = &'a dyn Fn(&str, f64);

/// Plans the scenario's vehicle from its start to its goal.
pub fn plan(scenario: &Scenario, options: &Options) -> Result<CarPlan, Error> {
    plan_with_progress(scenario, options, None)
}

/// [`plan`] with progress reports.
pub fn plan_with_progress(
    scenario: &Scenario,
    options: &Options,
    progress: Option<Progress>,
) -> Result<CarPlan, Error> {
    match scenario.vehicle {
        Vehicle::Car {
            turning_radius,
            footprint,
        } => plan_car_with(
            &scenario.world,
            &footprint,
            turning_radius,
            scenario.start.pose,
            scenario.goal.pose,
            options,
            progress,
        ),
        Vehicle::Trailer { .. } => Err(Error::Unsupported(
            "plan::plan plans cars; plan a robot with a trailer with trailer::plan_scenario".into(),
        )),
    }
}

/// SplitMix64: a small seeded generator (deterministic across platforms).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

struct Ctx<'a> {
    world: &'a World,
    fp: &'a Footprint,
    radius: f64,
    opt: &'a Options,
    t0: Instant,
    calls: usize,
    /// Steering-call count at which the current subdivision gives up.
    budget: usize,
    progress: Option<Progress<'a>>,
}

impl Ctx<'_> {
    fn out_of_time(&self) -> bool {
        self.opt
            .time_limit
            .is_some_and(|t| self.t0.elapsed().as_secs_f64() > t)
    }

    fn steer(&mut self, a: Pose, b: Pose) -> Option<Path> {
        self.calls += 1;
        reeds_shepp::shortest(a, b, self.radius).ok()
    }

    fn free(&self, p: &Path) -> bool {
        check_path(self.world, self.fp, p, self.opt.margin).is_some()
    }

    fn pose_free(&self, q: Pose) -> bool {
        self.world.clearance(self.fp, q) >= self.opt.margin
    }
}

/// Plans a car with minimal turning radius `radius` and body `footprint`
/// from `start` to `goal` (rear-axle poses) in `world`.
pub fn plan_car(
    world: &World,
    footprint: &Footprint,
    radius: f64,
    start: Pose,
    goal: Pose,
    options: &Options,
) -> Result<CarPlan, Error> {
    plan_car_with(world, footprint, radius, start, goal, options, None)
}

fn plan_car_with(
    world: &World,
    footprint: &Footprint,
    radius: f64,
    start: Pose,
    goal: Pose,
    options: &Options,
    progress: Option<Progress>,
) -> Result<CarPlan, Error> {
    let t0 = Instant::now();
    footprint.validate("footprint")?;
    if !(radius.is_finite() && radius > 0.0) {
        return Err(Error::Invalid {
            field: "turning_radius".into(),
            reason: format!("{radius} is not a positive number"),
        });
    }
    if !(options.margin.is_finite() && options.margin > 0.0) {
        return Err(Error::Invalid {
            field: "margin".into(),
            reason: format!("{} is not a positive number", options.margin),
        });
    }
    let start = start.check_finite("start")?;
    let goal = goal.check_finite("goal")?;
    let mut cx = Ctx {
        world,
        fp: footprint,
        radius,
        opt: options,
        t0,
        calls: 0,
        budget: 0,
        progress,
    };
    for (field, q) in [("start", start), ("goal", goal)] {
        if !cx.pose_free(q) {
            return Err(Error::Collides {
                field,
                what: format!("clearance below the margin {} m", options.margin),
            });
        }
    }
    if options.method == CarMethod::RrtConnect {
        let pieces = rrt_connect(&mut cx, start, goal)?;
        return finish(&mut cx, pieces, start, goal, Vec::new(), "rrt-connect");
    }
    let d = footprint.center_offset();
    // Holonomic stages, cheapest first; the first whose subdivision succeeds
    // wins (see `holonomic_path`).
    let mut pieces = Vec::new();
    let mut holonomic = Vec::new();
    let mut method = "";
    let mut failures = Vec::new();
    FIELD.with(|f| f.set(None));
    for stage in [Stage::OuterDisk, Stage::MidDisk, Stage::Footprint] {
        if let Some(f) = cx.progress {
            f(stage.name(), 0.0);
        }
        if cx.out_of_time() {
            break;
        }
        let path3 = match holonomic_path(world, footprint, start, goal, options, stage) {
            Ok(p) => p,
            Err(e) => {
                failures.push(format!("{}: {e}", stage.name()));
                continue;
            }
        };
        let poly = Path3::new(path3, footprint.outer_radius());
        let total = poly.length;
        cx.budget = cx.calls
            + match stage {
                Stage::MidDisk => options.max_steer_calls / 10,
                _ => options.max_steer_calls,
            };
        let ok = subdivide(
            &mut cx,
            &poly,
            d,
            (start, 0.0),
            (goal, total),
            options.max_depth,
            &mut pieces,
        );
        if ok {
            holonomic = poly.pts.iter().map(|q| [q[0], q[1]]).collect();
            method = stage.name();
            break;
        }
        pieces.clear();
        failures.push(format!(
            "{}: Reeds–Shepp subdivision failed (depth {}, {} steering calls so far)",
            stage.name(),
            options.max_depth,
            cx.calls
        ));
    }
    if method.is_empty() {
        let mut reason = failures.join("; ");
        if cx.out_of_time() {
            reason = format!("time limit reached before a first feasible path ({reason})");
        }
        return Err(Error::NoPath { reason });
    }
    finish(&mut cx, pieces, start, goal, holonomic, method)
}

/// Optimization by random shortcuts, merge, re-check, the [`CarPlan`].
fn finish(
    cx: &mut Ctx,
    mut pieces: Vec<Path>,
    start: Pose,
    goal: Pose,
    holonomic: Vec<Point>,
    method: &'static str,
) -> Result<CarPlan, Error> {
    let (world, footprint, radius, options, t0) = (cx.world, cx.fp, cx.radius, cx.opt, cx.t0);
    let initial_length: f64 = pieces.iter().map(Path::length).sum();

    // Optimization by random shortcuts.
    let mut rng = Rng(options.seed ^ 0x6869_7463_685f_776f);
    let mut shortcuts = 0;
    let mut timed_out = false;
    let cost = |ps: &[Path]| {
        ps.iter().map(Path::length).sum::<f64>() + options.cusp_penalty * cusps(ps) as f64
    };
    let mut best = cost(&pieces);
    for k in 0..options.shortcut_iterations {
        if let Some(f) = cx.progress
            && k.is_multiple_of(16)
        {
            f("shortcuts", k as f64 / options.shortcut_iterations as f64);
        }
        if cx.out_of_time() {
            timed_out = true;
            break;
        }
        let len: f64 = pieces.iter().map(Path::length).sum();
        let (mut sa, mut sb) = (rng.unit() * len, rng.unit() * len);
        if sa > sb {
            std::mem::swap(&mut sa, &mut sb);
        }
        // Snap to the ends now and then, so the start and goal stretches improve too.
        let r = rng.unit();
        if r < 0.1 {
            sa = 0.0;
        } else if r < 0.2 {
            sb = len;
        }
        if sb - sa < 1e-6 {
            continue;
        }
        let (prefix, rest) = split_at(&pieces, sa);
        let (_, suffix) = split_at(&rest, sb - sa);
        let a = prefix.last().map_or(start, Path::end_pose);
        let b = suffix.first().map_or(goal, Path::start);
        let Some(bridge) = cx.steer(a, b) else {
            continue;
        };
        let mut cand = prefix;
        cand.push(bridge);
        cand.extend(suffix);
        cand.retain(|p| p.length() > 0.0);
        let c = cost(&cand);
        if c < best - 1e-9 && cx.free(&bridge) {
            best = c;
            pieces = cand;
            shortcuts += 1;
        }
    }
    let mut pieces = merge_pieces(&pieces);
    let mut clearance = Clearance::NONE;
    for p in &pieces {
        match check_path(world, footprint, p, options.margin) {
            Some(c) => clearance = clearance.merge(c),
            // Invariant: every kept piece passed check_path; re-checking
            // the same piece gives the same answer.
            None => {
                return Err(Error::NoPath {
                    reason: "internal: a kept piece failed its re-check".into(),
                });
            }
        }
    }
    if pieces.is_empty() {
        pieces.push(Path::empty(start, radius, hitch_car::Model::ReedsShepp));
    }
    Ok(CarPlan {
        length: pieces.iter().map(Path::length).sum(),
        cusps: cusps(&pieces),
        pieces,
        clearance,
        seconds: t0.elapsed().as_secs_f64(),
        holonomic,
        holonomic_method: method,
        steer_calls: cx.calls,
        shortcuts,
        initial_length,
        timed_out,
    })
}

/// Step of an RRT-Connect extension (metres of Reeds–Shepp path).
const RRT_STEP: f64 = 2.0;

/// Cap on RRT-Connect iterations.
const RRT_ITERATIONS: usize = 20_000;

/// The same curve traversed backwards: segments in reverse order, gears
/// flipped, from the end pose of `p`.
fn reversed(p: &Path) -> Path {
    let segs: Vec<Segment> = p
        .segments()
        .iter()
        .rev()
        .map(|s| Segment {
            gear: match s.gear {
                Gear::Forward => Gear::Backward,
                Gear::Backward => Gear::Forward,
            },
            ..*s
        })
        .collect();
    Path::from_segments(p.end_pose(), p.radius(), p.model(), &segs)
}

/// RRT-Connect (Kuffner & LaValle 2000) with Reeds–Shepp steering, the
/// second car method ([`CarMethod::RrtConnect`]): trees from the start and
/// from the goal; each iteration draws a pose (uniform in the bounds and
/// in heading, seeded by [`Options::seed`]; every tenth draw is the other
/// tree's root), extends the current tree towards it by at most
/// [`RRT_STEP`] of the Reeds–Shepp path from its nearest node (distance
/// `|Δp| + R|Δθ|`), then tries to connect the other tree to the new node
/// by the whole Reeds–Shepp path from its nearest node, else extends it one
/// step; the trees swap roles. Every edge is certified by [`check_path`].
/// Goal-tree edges are stored from parent to child and driven backwards
/// ([`reversed`]).
fn rrt_connect(cx: &mut Ctx, start: Pose, goal: Pose) -> Result<Vec<Path>, Error> {
    struct Tree {
        poses: Vec<Pose>,
        parent: Vec<usize>,
        edge: Vec<Option<Path>>,
    }
    impl Tree {
        fn nearest(&self, q: Pose, r: f64) -> usize {
            let mut best = (f64::INFINITY, 0);
            for (i, p) in self.poses.iter().enumerate() {
                let d = (p.x - q.x).hypot(p.y - q.y) + r * wrap(p.theta - q.theta).abs();
                if d < best.0 {
                    best = (d, i);
                }
            }
            best.1
        }
        fn add(&mut self, parent: usize, edge: Path) -> usize {
            self.poses.push(edge.end_pose());
            self.parent.push(parent);
            self.edge.push(Some(edge));
            self.poses.len() - 1
        }
        /// Edges from the root to node `k`.
        fn chain(&self, mut k: usize) -> Vec<Path> {
            let mut out = Vec::new();
            while let Some(Some(e)) = self.edge.get(k) {
                out.push(*e);
                k = self.parent[k];
            }
            out.reverse();
            out
        }
    }
    let root = |q: Pose| Tree {
        poses: vec![q],
        parent: vec![usize::MAX],
        edge: vec![None],
    };
    let mut trees = [root(start), root(goal)];
    let mut rng = Rng(cx.opt.seed ^ 0x7272_745f_636f_6e6e);
    let b = cx.world.bounds();
    let r = cx.radius;
    // Extends tree `t` from its nearest node towards `q` by ≤ RRT_STEP.
    let extend = |cx: &mut Ctx, tree: &mut Tree, q: Pose, whole: bool| -> Option<usize> {
        let n = tree.nearest(q, r);
        let p = cx.steer(tree.poses[n], q)?;
        let p = if !whole && p.length() > RRT_STEP {
            split_path(&p, RRT_STEP).0
        } else {
            p
        };
        if p.length() <= 1e-9 || !cx.free(&p) {
            return None;
        }
        Some(tree.add(n, p))
    };
    let mut a = 0;
    for it in 0..RRT_ITERATIONS {
        if cx.out_of_time() {
            return Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path (RRT-Connect, {it} iterations)"
                ),
            });
        }
        let q = if it % 10 == 9 {
            trees[1 - a].poses[0]
        } else {
            Pose::new(
                b[0] + rng.unit() * (b[2] - b[0]),
                b[1] + rng.unit() * (b[3] - b[1]),
                rng.unit() * std::f64::consts::TAU,
            )
        };
        if !cx.pose_free(q) {
            a = 1 - a;
            continue;
        }
        let (ta, tb) = if a == 0 {
            let (x, y) = trees.split_at_mut(1);
            (&mut x[0], &mut y[0])
        } else {
            let (x, y) = trees.split_at_mut(1);
            (&mut y[0], &mut x[0])
        };
        if let Some(k) = extend(cx, ta, q, false) {
            let qn = ta.poses[k];
            // Connect: the whole Reeds–Shepp path from the other tree.
            let m = match extend(cx, tb, qn, true) {
                Some(m) => Some(m),
                None => {
                    let _ = extend(cx, tb, qn, false);
                    None
                }
            };
            if let Some(m) = m
                && tb.poses[m].distance(qn) < 1e-9
            {
                let (ks, kg) = if a == 0 { (k, m) } else { (m, k) };
                let mut out = trees[0].chain(ks);
                out.extend(trees[1].chain(kg).iter().rev().map(reversed));
                // The goal tree's root is the goal exactly.
                return Ok(out);
            }
        }
        a = 1 - a;
    }
    Err(Error::NoPath {
        reason: format!("RRT-Connect: the trees did not connect in {RRT_ITERATIONS} iterations"),
    })
}

/// Joins consecutive pieces whose segments (equal neighbours fused,
/// zero-length ones dropped) fit in one [`Path`] of at most
/// [`hitch_car::MAX_SEGMENTS`] segments: the same curve, fewer pieces.
fn merge_pieces(pieces: &[Path]) -> Vec<Path> {
    let mut out: Vec<Path> = Vec::new();
    for p in pieces {
        if let Some(last) = out.last_mut() {
            let mut segs: Vec<Segment> = Vec::new();
            for s in last.segments().iter().chain(p.segments()) {
                if s.length <= 0.0 {
                    continue;
                }
                match segs.last_mut() {
                    Some(t) if t.steer == s.steer && t.gear == s.gear => t.length += s.length,
                    _ => segs.push(*s),
                }
            }
            if segs.len() <= hitch_car::MAX_SEGMENTS {
                *last = Path::from_segments(last.start(), last.radius(), last.model(), &segs);
                continue;
            }
        }
        out.push(*p);
    }
    out
}

/// Gear changes along consecutive pieces (segments of positive length).
fn cusps(pieces: &[Path]) -> usize {
    let mut last: Option<Gear> = None;
    let mut n = 0;
    for s in pieces
        .iter()
        .flat_map(|p| p.segments())
        .filter(|s| s.length > 0.0)
    {
        if last.is_some_and(|g| g != s.gear) {
            n += 1;
        }
        last = Some(s.gear);
    }
    n
}

/// Splits a sequence of pieces at arc length `s`: pieces before (the last
/// one truncated) and after (the first one starting at the pose at `s`).
fn split_at(pieces: &[Path], s: f64) -> (Vec<Path>, Vec<Path>) {
    let mut before = Vec::new();
    let mut after = Vec::new();
    let mut rest = s;
    let mut done = false;
    for p in pieces {
        if done {
            after.push(*p);
            continue;
        }
        let l = p.length();
        if rest >= l {
            before.push(*p);
            rest -= l;
            continue;
        }
        let (a, b) = split_path(p, rest);
        before.push(a);
        after.push(b);
        done = true;
    }
    (before, after)
}

/// Splits one path at arc length `s` (`0 ≤ s ≤ length`).
fn split_path(p: &Path, s: f64) -> (Path, Path) {
    let mut head: Vec<Segment> = Vec::new();
    let mut tail: Vec<Segment> = Vec::new();
    let mut rest = s;
    for seg in p.segments() {
        if rest >= seg.length {
            head.push(*seg);
            rest -= seg.length;
        } else if rest > 0.0 {
            head.push(Segment {
                length: rest,
                ..*seg
            });
            tail.push(Segment {
                length: seg.length - rest,
                ..*seg
            });
            rest = 0.0;
        } else {
            tail.push(*seg);
        }
    }
    let a = Path::from_segments(p.start(), p.radius(), p.model(), &head);
    let b = Path::from_segments(a.end_pose(), p.radius(), p.model(), &tail);
    (a, b)
}

/// Recursive subdivision: connect `a` to `b` (poses with their parameters
/// on the holonomic path); the midpoint configuration is taken on the
/// holonomic path, which is collision-free with the margin.
fn subdivide(
    cx: &mut Ctx,
    poly: &Path3,
    d: f64,
    a: (Pose, f64),
    b: (Pose, f64),
    depth: u32,
    out: &mut Vec<Path>,
) -> bool {
    if cx.calls >= cx.budget || cx.out_of_time() {
        return false;
    }
    if let Some(p) = cx.steer(a.0, b.0)
        && cx.free(&p)
    {
        out.push(p);
        return true;
    }
    if depth == 0 {
        return false;
    }
    let tm = 0.5 * (a.1 + b.1);
    let q = poly.pose(tm, d);
    let mark = out.len();
    if subdivide(cx, poly, d, a, (q, tm), depth - 1, out)
        && subdivide(cx, poly, d, (q, tm), b, depth - 1, out)
    {
        return true;
    }
    out.truncate(mark);
    false
}

/// A path of the footprint centre in `(x, y, θ)` (θ unwrapped, continuous),
/// linear between nodes, parametrized by `|Δ(x, y)| + ρ|Δθ|`.
struct Path3 {
    pts: Vec<[f64; 3]>,
    cum: Vec<f64>,
    length: f64,
}

impl Path3 {
    fn new(pts: Vec<[f64; 3]>, rho: f64) -> Path3 {
        let mut cum = vec![0.0];
        for w in pts.windows(2) {
            let l = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]) + rho * (w[1][2] - w[0][2]).abs();
            cum.push(cum.last().copied().unwrap_or(0.0) + l);
        }
        let length = cum.last().copied().unwrap_or(0.0);
        Path3 { pts, cum, length }
    }

    /// Centre configuration at parameter `t`.
    fn at(&self, t: f64) -> [f64; 3] {
        let n = self.pts.len();
        if n < 2 {
            return self.pts.first().copied().unwrap_or([0.0; 3]);
        }
        let i = match self.cum.iter().position(|&c| c > t) {
            Some(0) => 0,
            Some(i) => i - 1,
            None => n - 2,
        }
        .min(n - 2);
        let (p, q) = (self.pts[i], self.pts[i + 1]);
        let l = self.cum[i + 1] - self.cum[i];
        let u = if l > 0.0 {
            ((t - self.cum[i]) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [
            p[0] + u * (q[0] - p[0]),
            p[1] + u * (q[1] - p[1]),
            p[2] + u * (q[2] - p[2]),
        ]
    }

    /// Rear-axle pose at parameter `t` for a centre offset `d`.
    fn pose(&self, t: f64, d: f64) -> Pose {
        let [x, y, th] = self.at(t);
        Pose::new(x - d * th.cos(), y - d * th.sin(), th).normalized()
    }
}

#[derive(PartialEq)]
struct Open {
    f: f64,
    idx: usize,
}
impl Eq for Open {}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        // Min-heap on f, ties by index (deterministic).
        o.f.total_cmp(&self.f).then(o.idx.cmp(&self.idx))
    }
}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// `true` if a disk of radius `r` swept along `[a, b]` keeps clearance
/// `≥ eps` (sphere tracing: step by the clearance, exact with slack `eps`).
fn segment_free(world: &World, a: Point, b: Point, r: f64, eps: f64) -> bool {
    let l = (b[0] - a[0]).hypot(b[1] - a[1]);
    let mut s = 0.0;
    loop {
        let u = if l > 0.0 { s / l } else { 0.0 };
        let p = [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])];
        let c = world.disk_clearance(p, r);
        if c < eps {
            return false;
        }
        if s >= l {
            return true;
        }
        s = (s + c - 0.5 * eps).min(l);
    }
}

/// The holonomic path in `(x, y, θ)` of the footprint centre for `stage`:
/// a string-pulled 2-D grid path of a disk with headings from the segment
/// directions, or the `(x, y, θ)` grid path of the footprint.
fn holonomic_path(
    world: &World,
    fp: &Footprint,
    start: Pose,
    goal: Pose,
    opt: &Options,
    stage: Stage,
) -> Result<Vec<[f64; 3]>, Error> {
    let d = fp.center_offset();
    let center = |q: Pose| [q.x + d * q.theta.cos(), q.y + d * q.theta.sin()];
    let (cs, cg) = (center(start), center(goal));
    let r = match stage {
        Stage::OuterDisk => fp.outer_radius(),
        Stage::MidDisk => 0.5 * (fp.outer_radius() + fp.inner_radius()),
        Stage::Footprint => {
            // Coarse first (cell ½ inner radius, 32 headings), then fine
            // (¼ inner radius, 64 headings) where the coarse grid is blocked.
            let ri = fp.inner_radius().min(1.0);
            return grid_se2(world, fp, start, goal, opt, ri / 2.0, 32)
                .or_else(|_| grid_se2(world, fp, start, goal, opt, ri / 4.0, 64));
        }
    };
    let pts = grid_2d(world, r, cs, cg, opt)?;
    // The heading at each segment's midpoint is the segment direction or
    // its reverse (driving backward), chosen by dynamic programming to
    // minimize the total turning `Σ |wrap(θᵢ₊₁ − θᵢ)|` from the start
    // heading to the goal heading, plus 0.1 rad per change of direction;
    // linear in between (the corners get the mean), unwrapped.
    let dirs: Vec<f64> = pts
        .windows(2)
        .map(|w| (w[1][1] - w[0][1]).atan2(w[1][0] - w[0][0]))
        .collect();
    let n = dirs.len();
    let pi = std::f64::consts::PI;
    let turn = |a: f64, b: f64| wrap(b - a).abs();
    // cost[i][k]: best cost up to segment i driven with sign k (0 fwd, 1 rev).
    let mut cost = vec![[f64::INFINITY; 2]; n];
    let mut from = vec![[0usize; 2]; n];
    for i in 0..n {
        for k in 0..2 {
            let th = dirs[i] + k as f64 * pi;
            if i == 0 {
                cost[i][k] = turn(start.theta, th);
                continue;
            }
            for j in 0..2 {
                let prev = dirs[i - 1] + j as f64 * pi;
                let c = cost[i - 1][j] + turn(prev, th) + if j == k { 0.0 } else { 0.1 };
                if c < cost[i][k] {
                    cost[i][k] = c;
                    from[i][k] = j;
                }
            }
        }
    }
    let mut signs = vec![0usize; n];
    if n > 0 {
        let last = |k: usize| cost[n - 1][k] + turn(dirs[n - 1] + k as f64 * pi, goal.theta);
        signs[n - 1] = if last(1) < last(0) { 1 } else { 0 };
        for i in (1..n).rev() {
            signs[i - 1] = from[i][signs[i]];
        }
    }
    let mut th = start.theta;
    let mut out = vec![[cs[0], cs[1], th]];
    for i in 0..n {
        let (a, b) = (pts[i], pts[i + 1]);
        let t = th + wrap(dirs[i] + signs[i] as f64 * pi - th);
        if i > 0 {
            // The corner between two midpoints: the mean heading.
            out.push([a[0], a[1], 0.5 * (th + t)]);
        }
        out.push([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), t]);
        th = t;
    }
    out.push([cg[0], cg[1], th + wrap(goal.theta - th)]);
    Ok(out)
}

/// The holonomic stages of the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    /// A disk of the circumscribed radius about the footprint centre on a
    /// 2-D grid: every heading is free along it, so subdivision converges.
    OuterDisk,
    /// A disk of the mean of the inscribed and circumscribed radii:
    /// cheap, not guaranteed (tried with a tenth of the steering budget).
    MidDisk,
    /// The footprint itself on an `(x, y, θ)` grid (an omnidirectional
    /// robot of the same shape): complete at the grid resolution.
    Footprint,
}

impl Stage {
    fn name(self) -> &'static str {
        match self {
            Stage::OuterDisk => "outer disk",
            Stage::MidDisk => "mid disk",
            Stage::Footprint => "footprint (x, y, θ)",
        }
    }
}

thread_local! {
    /// Distance field of the last 2-D grid (cell size, values), reused by
    /// the next disk stage of the same query; cleared per query.
    static FIELD: std::cell::Cell<Option<(f64, Vec<f64>)>> = const { std::cell::Cell::new(None) };
}

/// Grid A* for a disk of radius `r`, then string pulling by exact sweeps.
fn grid_2d(
    world: &World,
    r: f64,
    from: Point,
    to: Point,
    opt: &Options,
) -> Result<Vec<Point>, Error> {
    let b = world.bounds();
    let (wx, wy) = (b[2] - b[0], b[3] - b[1]);
    let mut h = opt.grid.unwrap_or(r.min(1.0) / 3.0);
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::Invalid {
            field: "grid".into(),
            reason: format!("{h} is not a positive number"),
        });
    }
    let cap = opt.max_cells.max(16) as f64;
    if (wx / h) * (wy / h) > cap {
        h = (wx * wy / cap).sqrt();
    }
    let nx = ((wx / h).ceil() as usize).max(1);
    let ny = ((wy / h).ceil() as usize).max(1);
    let cell_of = |p: Point| {
        let i = (((p[0] - b[0]) / h).floor().max(0.0) as usize).min(nx - 1);
        let j = (((p[1] - b[1]) / h).floor().max(0.0) as usize).min(ny - 1);
        j * nx + i
    };
    let center = |k: usize| {
        [
            b[0] + ((k % nx) as f64 + 0.5) * h,
            b[1] + ((k / nx) as f64 + 0.5) * h,
        ]
    };
    let eps = 1.5 * opt.margin;
    if world.disk_clearance(from, r) < eps || world.disk_clearance(to, r) < eps {
        return Err(Error::NoPath {
            reason: format!("a disk of radius {r} does not fit at the start or goal"),
        });
    }
    // The distance field of the cell centres does not depend on `r`: it is
    // computed once per cell size and shared by the disk stages.
    let field = {
        let mut cache = FIELD.with(|f| f.take());
        if !matches!(&cache, Some((hh, v)) if hh.to_bits() == h.to_bits() && v.len() == nx * ny) {
            cache = Some((
                h,
                (0..nx * ny)
                    .map(|k| world.disk_clearance(center(k), 0.0))
                    .collect(),
            ));
        }
        cache.unwrap_or_default()
    };
    let free: Vec<bool> = field.1.iter().map(|&c| c - r >= eps).collect();
    FIELD.with(|f| f.set(Some(field)));
    let (s, g) = (cell_of(from), cell_of(to));
    let mut dist = vec![f64::INFINITY; nx * ny];
    let mut prev = vec![usize::MAX; nx * ny];
    let mut heap = BinaryHeap::new();
    let tc = center(g);
    let heur = |k: usize| {
        let c = center(k);
        (c[0] - tc[0]).hypot(c[1] - tc[1])
    };
    dist[s] = 0.0;
    heap.push(Open { f: heur(s), idx: s });
    while let Some(Open { f, idx }) = heap.pop() {
        if idx == g {
            break;
        }
        if f > dist[idx] + heur(idx) + 1e-12 {
            continue;
        }
        for (nk, step) in grid_neighbours(idx, nx, ny, h) {
            if !(free[nk] || nk == g) {
                continue;
            }
            let nd = dist[idx] + step;
            if nd < dist[nk] {
                dist[nk] = nd;
                prev[nk] = idx;
                heap.push(Open {
                    f: nd + heur(nk),
                    idx: nk,
                });
            }
        }
    }
    if !dist[g].is_finite() {
        return Err(Error::NoPath {
            reason: format!(
                "no holonomic path for a disk of radius {r} (grid {nx}×{ny}, cell {h:.3} m)"
            ),
        });
    }
    let mut cells = vec![g];
    while let Some(&k) = cells.last() {
        if k == s || cells.len() > nx * ny {
            break;
        }
        cells.push(prev[k]);
    }
    cells.reverse();
    let mut raw: Vec<Point> = cells.iter().map(|&k| center(k)).collect();
    raw[0] = from;
    if let Some(last) = raw.last_mut() {
        *last = to;
    }
    // String pulling with exact sweeps; consecutive points must also pass
    // (the grid only certifies cell centres), else the radius is rejected.
    let mut out = vec![raw[0]];
    let mut i = 0;
    while i + 1 < raw.len() {
        let mut j = raw.len() - 1;
        while j > i + 1 && !segment_free(world, raw[i], raw[j], r, eps) {
            j -= 1;
        }
        if !segment_free(world, raw[i], raw[j], r, eps) {
            return Err(Error::NoPath {
                reason: format!("grid path for radius {r} not certified between cells"),
            });
        }
        out.push(raw[j]);
        i = j;
    }
    Ok(out)
}

/// A* on the `(x, y, θ)` grid for the footprint (centre positions on cells
/// of `cell` metres, headings `2πk/headings`). A move between neighbours changes the body by at most
/// `μ = |Δc| + ρ_c|Δθ|` (`ρ_c` the circumscribed radius about the centre),
/// so it is free when `(c_a + c_b − μ)/2 ≥ margin` (clearances at its ends).
fn grid_se2(
    world: &World,
    fp: &Footprint,
    start: Pose,
    goal: Pose,
    opt: &Options,
    cell: f64,
    headings: usize,
) -> Result<Vec<[f64; 3]>, Error> {
    let b = world.bounds();
    let (wx, wy) = (b[2] - b[0], b[3] - b[1]);
    let d = fp.center_offset();
    let rho = fp.outer_radius();
    let mut h = opt.grid.unwrap_or(cell);
    let cap = (opt.max_cells.max(16) * 8) as f64;
    if (wx / h) * (wy / h) * headings as f64 > cap {
        h = (wx * wy * headings as f64 / cap).sqrt();
    }
    let nx = ((wx / h).ceil() as usize).max(1);
    let ny = ((wy / h).ceil() as usize).max(1);
    let nt = headings.max(4);
    let dth = std::f64::consts::TAU / nt as f64;
    let n = nx * ny * nt;
    let node = |k: usize| {
        let t = k % nt;
        let c = k / nt;
        [
            b[0] + ((c % nx) as f64 + 0.5) * h,
            b[1] + ((c / nx) as f64 + 0.5) * h,
            t as f64 * dth,
        ]
    };
    let rear = |q: [f64; 3]| Pose::new(q[0] - d * q[2].cos(), q[1] - d * q[2].sin(), q[2]);
    let mut clear = vec![f64::NAN; n];
    let mut clearance = |k: usize, clear: &mut Vec<f64>| {
        if clear[k].is_nan() {
            clear[k] = world.clearance(fp, rear(node(k)));
        }
        clear[k]
    };
    let snap = |q: Pose| {
        let cx = q.x + d * q.theta.cos();
        let cy = q.y + d * q.theta.sin();
        let i = (((cx - b[0]) / h).floor().max(0.0) as usize).min(nx - 1);
        let j = (((cy - b[1]) / h).floor().max(0.0) as usize).min(ny - 1);
        let t = (q.theta.rem_euclid(std::f64::consts::TAU) / dth).round() as usize % nt;
        (j * nx + i) * nt + t
    };
    let (s, g) = (snap(start), snap(goal));
    // The start and goal connect to their snapped nodes by straight moves.
    let link = |q: Pose,
                k: usize,
                clear: &mut Vec<f64>,
                clearance: &mut dyn FnMut(usize, &mut Vec<f64>) -> f64| {
        let p = node(k);
        let cq = world.clearance(fp, q);
        let dt = crate::plan::wrap(p[2] - q.theta).abs();
        let mu = (p[0] - q.x - d * q.theta.cos()).hypot(p[1] - q.y - d * q.theta.sin()) + rho * dt;
        (cq + clearance(k, clear) - mu) / 2.0 >= opt.margin
    };
    if !link(start, s, &mut clear, &mut clearance) || !link(goal, g, &mut clear, &mut clearance) {
        return Err(Error::NoPath {
            reason: "the start or goal does not connect to the (x, y, θ) grid".into(),
        });
    }
    let gq = node(g);
    let heur = |k: usize| {
        let q = node(k);
        (q[0] - gq[0]).hypot(q[1] - gq[1]) + rho * crate::plan::wrap(q[2] - gq[2]).abs()
    };
    let mut dist = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut heap = BinaryHeap::new();
    dist[s] = 0.0;
    // Weighted A* (w = 2): paths at most twice the shortest, far fewer
    // expansions; the optimization stage shortens the result anyway.
    const W: f64 = 2.0;
    heap.push(Open {
        f: W * heur(s),
        idx: s,
    });
    let t0 = Instant::now();
    while let Some(Open { f, idx }) = heap.pop() {
        if idx == g {
            break;
        }
        if f > dist[idx] + W * heur(idx) + 1e-12 {
            continue;
        }
        if opt
            .time_limit
            .is_some_and(|t| t0.elapsed().as_secs_f64() > t)
        {
            break;
        }
        let ca = clearance(idx, &mut clear);
        let t = (idx % nt) as i64;
        let c = idx / nt;
        let (i, j) = ((c % nx) as i64, (c / nx) as i64);
        let moves: [(i64, i64, i64); 10] = [
            (1, 0, 0),
            (-1, 0, 0),
            (0, 1, 0),
            (0, -1, 0),
            (1, 1, 0),
            (1, -1, 0),
            (-1, 1, 0),
            (-1, -1, 0),
            (0, 0, 1),
            (0, 0, -1),
        ];
        for (di, dj, dt) in moves {
            let (ni, nj) = (i + di, j + dj);
            if ni < 0 || nj < 0 || ni >= nx as i64 || nj >= ny as i64 {
                continue;
            }
            let ntk = (t + dt).rem_euclid(nt as i64) as usize;
            let nk = (nj as usize * nx + ni as usize) * nt + ntk;
            let mu = h * ((di * di + dj * dj) as f64).sqrt() + rho * dth * dt.abs() as f64;
            let nd = dist[idx] + mu;
            if nd >= dist[nk] {
                continue;
            }
            let cb = clearance(nk, &mut clear);
            if (ca + cb - mu) / 2.0 < opt.margin {
                continue;
            }
            dist[nk] = nd;
            prev[nk] = idx;
            heap.push(Open {
                f: nd + W * heur(nk),
                idx: nk,
            });
        }
    }
    if !dist[g].is_finite() {
        return Err(Error::NoPath {
            reason: format!(
                "no holonomic path: the footprint cannot move from start to goal even omnidirectionally ((x, y, θ) grid {nx}×{ny}×{nt}, cell {h:.3} m)"
            ),
        });
    }
    let mut ks = vec![g];
    while let Some(&k) = ks.last() {
        if k == s || ks.len() > n {
            break;
        }
        ks.push(prev[k]);
    }
    ks.reverse();
    // Unwrapped headings, start and goal exact at the ends.
    let sc = [
        start.x + d * start.theta.cos(),
        start.y + d * start.theta.sin(),
        start.theta,
    ];
    let mut out = vec![sc];
    for &k in &ks {
        let q = node(k);
        let prev_th = out.last().map_or(q[2], |p| p[2]);
        out.push([q[0], q[1], prev_th + wrap(q[2] - prev_th)]);
    }
    let last_th = out.last().map_or(goal.theta, |p| p[2]);
    out.push([
        goal.x + d * goal.theta.cos(),
        goal.y + d * goal.theta.sin(),
        last_th + wrap(goal.theta - last_th),
    ]);
    Ok(out)
}

/// Angle wrapped to `(−π, π]`.
fn wrap(a: f64) -> f64 {
    hitch_car::angle::wrap_pi(a)
}

/// The 8-connected neighbours of cell `idx` of a row-major `nx × ny` grid
/// with cell size `h`, each with the Euclidean step to it (`h` or `h√2`).
pub(crate) fn grid_neighbours(
    idx: usize,
    nx: usize,
    ny: usize,
    h: f64,
) -> impl Iterator<Item = (usize, f64)> {
    const STEPS: [(i64, i64); 8] = [
        (1, 0),
        (-1, 0),
        (0, 1),
        (0, -1),
        (1, 1),
        (1, -1),
        (-1, 1),
        (-1, -1),
    ];
    let (i, j) = ((idx % nx) as i64, (idx / nx) as i64);
    STEPS.into_iter().filter_map(move |(di, dj)| {
        let (ni, nj) = (i + di, j + dj);
        if ni < 0 || nj < 0 || ni >= nx as i64 || nj >= ny as i64 {
            return None;
        }
        let step = if di != 0 && dj != 0 {
            h * std::f64::consts::SQRT_2
        } else {
            h
        };
        Some((nj as usize * nx + ni as usize, step))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::Obstacle;

    #[test]
    fn split_path_keeps_the_geometry() {
        let p =
            reeds_shepp::shortest(Pose::new(0.0, 0.0, 0.0), Pose::new(3.0, 4.0, 2.0), 1.5).unwrap();
        for s in [0.0, 0.3, 1.0, p.length() * 0.7, p.length()] {
            let (a, b) = split_path(&p, s);
            assert!((a.length() + b.length() - p.length()).abs() < 1e-12);
            assert!(a.end_pose().distance(p.pose_at(s)) < 1e-12);
            assert!(b.end_pose().distance(p.end_pose()) < 1e-9);
        }
    }

    #[test]
    fn plans_around_a_wall_and_reports_no_path_when_sealed() {
        let car = Footprint::Rectangle {
            length: 2.0,
            width: 1.0,
            rear_overhang: 0.5,
        };
        let mut w = World::new([0.0, 0.0, 30.0, 20.0]).unwrap();
        w.add(
            Obstacle::Polygon {
                points: vec![[14.0, 0.0], [16.0, 0.0], [16.0, 14.0], [14.0, 14.0]],
            },
            "wall",
        )
        .unwrap();
        let (a, b) = (Pose::new(5.0, 5.0, 0.0), Pose::new(25.0, 5.0, 0.0));
        let plan = plan_car(&w, &car, 2.0, a, b, &Options::default()).unwrap();
        assert!(plan.end_pose().distance(b) < 1e-6);
        assert!(plan.length >= 20.0 && plan.length <= plan.initial_length + 1e-9);
        assert!(plan.clearance.certified >= 0.5 * 0.02);
        // Deterministic for a seed; another seed may give another path.
        let again = plan_car(&w, &car, 2.0, a, b, &Options::default()).unwrap();
        assert_eq!(again.length.to_bits(), plan.length.to_bits());
        // A time limit too short for a first path is a clear error.
        let hurry = Options {
            time_limit: Some(1e-9),
            ..Options::default()
        };
        match plan_car(&w, &car, 2.0, a, b, &hurry) {
            Err(Error::NoPath { reason }) => assert!(reason.contains("time limit"), "{reason}"),
            other => panic!("expected a time-limit error, got {other:?}"),
        }
        let mut sealed = w.clone();
        sealed
            .add(
                Obstacle::Polygon {
                    points: vec![[14.0, 14.0], [16.0, 14.0], [16.0, 20.0], [14.0, 20.0]],
                },
                "cap",
            )
            .unwrap();
        assert!(matches!(
            plan_car(&sealed, &car, 2.0, a, b, &Options::default()),
            Err(Error::NoPath { .. })
        ));
    }
}
