//! The bidirectional weighted A* over closed-form motion primitives, its
//! trees joined by exact steering (the search-based fallback).

use std::collections::{HashMap, HashSet};

use super::certify::walk;
use super::ctx::Ctx;
use super::field::Field;
use super::motion::{Motion, PRIMITIVE_TIME, primitive_pose};
use crate::error::Error;
use crate::open::OpenList;
use hitch_car::Pose;
use hitch_trailer::{TrailerPose, wrap_angle};

/// Expansion cap of the primitive search (both trees).
pub(crate) const MAX_EXPANSIONS: usize = 200_000;

/// Expansion cap of the local primitive search at a junction of the guide.
pub(crate) const LOCAL_EXPANSIONS: usize = 20_000;

/// Least turning radius of the primitives, `1/tan 0.5` (heuristic only).
pub(crate) const RS_RADIUS: f64 = 1.830_487_721_712_452;

pub(crate) struct Node {
    pub(crate) q: TrailerPose,
    pub(crate) g: f64,
    pub(crate) parent: usize,
    /// Primitive from the parent (`usize::MAX` for the root).
    pub(crate) prim: usize,
}

pub(crate) struct Tree {
    pub(crate) nodes: Vec<Node>,
    pub(crate) heap: OpenList,
    pub(crate) cells: HashMap<(i64, i64, i64, i64), usize>,
    pub(crate) coarse: HashMap<(i64, i64, i64), Vec<usize>>,
    pub(crate) field: Field,
}

pub(crate) fn key(q: &TrailerPose) -> (i64, i64, i64, i64) {
    let th = q.theta.rem_euclid(std::f64::consts::TAU);
    (
        (q.x / 0.4).floor() as i64,
        (q.y / 0.4).floor() as i64,
        ((th / 5f64.to_radians()).round() as i64) % 72,
        (wrap_angle(q.phi) / 0.1).round() as i64,
    )
}

pub(crate) fn coarse_key(q: &TrailerPose) -> (i64, i64, i64) {
    let th = q.theta.rem_euclid(std::f64::consts::TAU);
    (
        q.x.floor() as i64,
        q.y.floor() as i64,
        ((th / 15f64.to_radians()).round() as i64) % 24,
    )
}

pub(crate) fn primitives() -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for s in [1.0, -1.0] {
        for a in [0.0f64, 0.25, -0.25, 0.5, -0.5] {
            v.push((s * a.cos(), a.sin()));
        }
    }
    v
}

/// Bidirectional weighted A* over the primitives; gaps closed by exact
/// steering (module docs).
pub(crate) fn search(
    cx: &mut Ctx,
    start: TrailerPose,
    goal: TrailerPose,
    expansions: &mut usize,
    max_expansions: usize,
    w: f64,
) -> Result<Vec<Vec<Motion>>, Error> {
    const MAX_CONNECT: usize = 60;
    let prims = primitives();
    let rig = cx.rig;
    let r = rig.body.inner_radius().min(rig.trailer.inner_radius());
    let new_tree = |root: TrailerPose, to: &TrailerPose| {
        let field = Field::new(cx.world, [to.x, to.y], r);
        let mut t = Tree {
            nodes: vec![Node {
                q: root,
                g: 0.0,
                parent: usize::MAX,
                prim: usize::MAX,
            }],
            heap: OpenList::new(),
            cells: HashMap::new(),
            coarse: HashMap::new(),
            field,
        };
        t.cells.insert(key(&root), 0);
        t.coarse.entry(coarse_key(&root)).or_default().push(0);
        t.heap.push(0.0, 0);
        t
    };
    let mut trees = [new_tree(start, &goal), new_tree(goal, &start)];
    let mut tried: HashSet<(usize, usize)> = HashSet::new();
    let mut connects = 0;
    let mut turn = 0;
    loop {
        if cx.out_of_time() {
            return Err(Error::NoPath {
                reason: format!(
                    "time limit reached before a first feasible path ({} expansions, {} exact steering calls)",
                    *expansions, cx.calls
                ),
            });
        }
        if *expansions >= max_expansions || connects >= MAX_CONNECT {
            break;
        }
        let side = if trees[turn].heap.is_empty() {
            1 - turn
        } else {
            turn
        };
        turn = 1 - turn;
        let Some((_, idx)) = trees[side].heap.pop() else {
            break;
        };
        *expansions += 1;
        if (*expansions).is_multiple_of(1024) {
            cx.report("search", *expansions as f64 / max_expansions as f64);
        }
        let (q, g, parent_prim) = {
            let n = &trees[side].nodes[idx];
            (n.q, n.g, n.prim)
        };
        for (pi, &(u1, u2)) in prims.iter().enumerate() {
            let q1 = primitive_pose(&rig.robot, &q, u1, u2, PRIMITIVE_TIME);
            let k = key(&q1);
            if trees[side].cells.contains_key(&k) {
                continue;
            }
            let ok = walk(cx.world, &rig, cx.opt.margin, PRIMITIVE_TIME, 1.0, |t| {
                Some(primitive_pose(&rig.robot, &q, u1, u2, t))
            });
            if ok.is_none() {
                continue;
            }
            let mut step = PRIMITIVE_TIME;
            if u1 < 0.0 {
                step *= 1.5;
            }
            if parent_prim != usize::MAX && (prims[parent_prim].0 > 0.0) != (u1 > 0.0) {
                step += 2.0 + cx.opt.cusp_penalty;
            }
            let g1 = g + step;
            let h = trees[side].field.at([q1.x, q1.y]);
            if !h.is_finite() {
                continue;
            }
            // Heading-aware: the Reeds–Shepp length to the other root at
            // the primitives' least turning radius 1/tan 0.5.
            let root = if side == 0 { goal } else { start };
            let rs = hitch_car::reeds_shepp::shortest(
                Pose::new(q1.x, q1.y, q1.theta),
                Pose::new(root.x, root.y, root.theta),
                RS_RADIUS,
            )
            .map_or(0.0, |p| p.length());
            let h = h.max(rs);
            let ni = trees[side].nodes.len();
            trees[side].nodes.push(Node {
                q: q1,
                g: g1,
                parent: idx,
                prim: pi,
            });
            trees[side].cells.insert(k, ni);
            let ck = coarse_key(&q1);
            trees[side].coarse.entry(ck).or_default().push(ni);
            trees[side].heap.push(g1 + w * h, ni);
            // Meet the other tree: closest node of the coarse cell with a
            // similar joint angle.
            let other = 1 - side;
            let mut cands: Vec<(f64, usize)> = Vec::new();
            for (dx, dy, dt) in [(0, 0, 0)] {
                let nk = (ck.0 + dx, ck.1 + dy, (ck.2 + dt).rem_euclid(24));
                let Some(list) = trees[other].coarse.get(&nk) else {
                    continue;
                };
                cands.extend(list.iter().filter_map(|&m| {
                    let o = &trees[other].nodes[m].q;
                    let dphi = wrap_angle(o.phi - q1.phi).abs();
                    let dth = wrap_angle(o.theta - q1.theta).abs();
                    let dxy = (o.x - q1.x).hypot(o.y - q1.y);
                    // Exact steering is cheap and short for gaps small in
                    // φ (the fourth-order direction) and θ.
                    (dphi <= 0.12 && dth <= 0.2 && dxy <= 1.2)
                        .then_some((dxy + 2.0 * dth + 8.0 * dphi, m))
                }));
            }
            cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let Some(&(_, m)) = cands.first() else {
                continue;
            };
            let (a, b) = if side == 0 { (ni, m) } else { (m, ni) };
            if !tried.insert((a, b)) {
                continue;
            }
            connects += 1;
            let (qa, qb) = (trees[0].nodes[a].q, trees[1].nodes[b].q);
            if let Some(bridge) = cx.steer_quick(&qa, &qb) {
                let mut out: Vec<Vec<Motion>> = chain(&trees[0], a, &prims, false)
                    .into_iter()
                    .map(|m| vec![m])
                    .collect();
                out.push(bridge);
                out.extend(
                    chain(&trees[1], b, &prims, true)
                        .into_iter()
                        .map(|m| vec![m]),
                );
                return Ok(out);
            }
        }
    }
    Err(Error::NoPath {
        reason: format!(
            "bidirectional primitive search: the trees did not connect ({} expansions, {} exact steering attempts)",
            *expansions, connects
        ),
    })
}

/// The motions from a tree's root to node `k` (`reverse`: from node `k`
/// back to the root of the goal tree, each primitive driven with `−u`).
pub(crate) fn chain(tree: &Tree, mut k: usize, prims: &[(f64, f64)], reverse: bool) -> Vec<Motion> {
    let mut out = Vec::new();
    while k != 0 && k < tree.nodes.len() {
        let n = &tree.nodes[k];
        let (u1, u2) = prims[n.prim];
        out.push(if reverse {
            Motion::Constant {
                u1: -u1,
                u2: -u2,
                duration: PRIMITIVE_TIME,
            }
        } else {
            Motion::Constant {
                u1,
                u2,
                duration: PRIMITIVE_TIME,
            }
        });
        k = n.parent;
    }
    if !reverse {
        out.reverse();
    }
    out
}
