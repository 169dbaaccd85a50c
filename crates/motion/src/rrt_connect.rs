//! RRT-Connect (Kuffner & LaValle 2000), once, over a small state-space
//! trait ([`Space`]) that each vehicle implements: the car with Reeds–Shepp
//! steering ([`crate::car`]), the robot with a trailer with closed-form
//! motion primitives and exact-steering bridges ([`crate::trailer`]).
//!
//! Two trees grow from the start (tree 0) and from the goal (tree 1). Each
//! iteration the space draws a target ([`Space::target`]: a sample, or the
//! other tree's root as a goal bias); the current tree's nearest node
//! ([`Tree::nearest`] under [`Space::distance`], ties by the lower index)
//! is extended towards it ([`Space::extend`]); from the new node the space
//! tries to join the other tree ([`Space::connect`]); then the trees swap
//! roles. A target the space refuses (`None`) swaps the trees too.
//!
//! The loop asks for the time limit before every iteration, then for the
//! iteration cap, so its outcome ([`Outcome`]) says which one stopped it.

/// A node of a [`Tree`]: its state, its parent (`usize::MAX` at the root)
/// and the edge from the parent (`None` at the root).
pub(crate) struct Node<S, E> {
    pub(crate) state: S,
    pub(crate) parent: usize,
    pub(crate) edge: Option<E>,
}

/// A tree of states rooted at node 0.
pub(crate) struct Tree<S, E> {
    pub(crate) nodes: Vec<Node<S, E>>,
}

impl<S: Copy, E: Clone> Tree<S, E> {
    /// The tree of one root.
    pub(crate) fn new(root: S) -> Self {
        Tree {
            nodes: vec![Node {
                state: root,
                parent: usize::MAX,
                edge: None,
            }],
        }
    }

    /// The root's state.
    pub(crate) fn root(&self) -> S {
        self.nodes[0].state
    }

    /// The state of node `k`.
    pub(crate) fn state(&self, k: usize) -> S {
        self.nodes[k].state
    }

    /// Number of nodes.
    pub(crate) fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Adds `state`, reached from `parent` by `edge`; its index.
    pub(crate) fn add(&mut self, parent: usize, state: S, edge: E) -> usize {
        self.nodes.push(Node {
            state,
            parent,
            edge: Some(edge),
        });
        self.nodes.len() - 1
    }

    /// The node nearest to `q` under `dist(node, q)` (ties: the lower
    /// index).
    pub(crate) fn nearest(&self, q: &S, dist: impl Fn(&S, &S) -> f64) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, n) in self.nodes.iter().enumerate() {
            let d = dist(&n.state, q);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    /// The edges from the root to node `k`, in order.
    pub(crate) fn chain(&self, mut k: usize) -> Vec<E> {
        let mut out = Vec::new();
        while let Some(Node {
            edge: Some(e),
            parent,
            ..
        }) = self.nodes.get(k)
        {
            out.push(e.clone());
            k = *parent;
        }
        out.reverse();
        out
    }
}

/// The two trees: start tree 0, goal tree 1.
pub(crate) type Trees<S, E> = [Tree<S, E>; 2];

/// What RRT-Connect needs of a vehicle's configuration space and its
/// steering.
pub(crate) trait Space {
    /// A configuration.
    type State: Copy;
    /// What an edge of a tree stores (a path, a control).
    type Edge: Clone;
    /// What joins the two trees (node indices, a bridge).
    type Join;

    /// `true` once the time limit has passed.
    fn out_of_time(&self) -> bool;

    /// Called before iteration `it` (1-based) of at most `max`.
    fn progress(&self, _it: usize, _max: usize) {}

    /// The target of iteration `it` (0-based) given the other tree's root
    /// (the goal bias), or `None` to skip the iteration.
    fn target(&mut self, it: usize, other_root: &Self::State) -> Option<Self::State>;

    /// The nearest-neighbour distance from a node's state to a target.
    fn distance(&self, node: &Self::State, target: &Self::State) -> f64;

    /// Extends tree `t` from node `from` towards `target`: the new node.
    fn extend(
        &mut self,
        trees: &mut Trees<Self::State, Self::Edge>,
        t: usize,
        from: usize,
        target: &Self::State,
    ) -> Option<usize>;

    /// Tries to join node `k`, just added to tree `t`, to the other tree.
    fn connect(
        &mut self,
        trees: &mut Trees<Self::State, Self::Edge>,
        t: usize,
        k: usize,
    ) -> Option<Self::Join>;
}

/// How a run of [`rrt_connect`] ended.
pub(crate) enum Outcome<J> {
    /// The trees were joined.
    Joined(J),
    /// The time limit passed before iteration `iterations + 1`.
    OutOfTime {
        /// Iterations done.
        iterations: usize,
    },
    /// The iteration cap was reached.
    Exhausted {
        /// Iterations done (the cap).
        iterations: usize,
    },
}

/// RRT-Connect on `trees` (module docs), at most `max` iterations.
pub(crate) fn rrt_connect<P: Space>(
    space: &mut P,
    trees: &mut Trees<P::State, P::Edge>,
    max: usize,
) -> Outcome<P::Join> {
    let mut a = 0;
    let mut it = 0;
    loop {
        if space.out_of_time() {
            return Outcome::OutOfTime { iterations: it };
        }
        if it >= max {
            return Outcome::Exhausted { iterations: it };
        }
        it += 1;
        space.progress(it, max);
        let other_root = trees[1 - a].root();
        let Some(q) = space.target(it - 1, &other_root) else {
            a = 1 - a;
            continue;
        };
        let n = trees[a].nearest(&q, |x, y| space.distance(x, y));
        if let Some(k) = space.extend(trees, a, n, &q)
            && let Some(j) = space.connect(trees, a, k)
        {
            return Outcome::Joined(j);
        }
        a = 1 - a;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on a line, edges of at most 1, joined when within 1e-9: the
    /// trees meet, and the chains lead from each root to the meeting node.
    struct Line {
        draws: Vec<f64>,
    }

    impl Space for Line {
        type State = f64;
        type Edge = f64;
        type Join = (usize, usize);
        fn out_of_time(&self) -> bool {
            false
        }
        fn target(&mut self, it: usize, _: &f64) -> Option<f64> {
            self.draws.get(it).copied()
        }
        fn distance(&self, a: &f64, b: &f64) -> f64 {
            (a - b).abs()
        }
        fn extend(
            &mut self,
            trees: &mut Trees<f64, f64>,
            t: usize,
            from: usize,
            q: &f64,
        ) -> Option<usize> {
            let p = trees[t].state(from);
            let step = (q - p).clamp(-1.0, 1.0);
            (step != 0.0).then(|| trees[t].add(from, p + step, step))
        }
        fn connect(
            &mut self,
            trees: &mut Trees<f64, f64>,
            t: usize,
            k: usize,
        ) -> Option<(usize, usize)> {
            let q = trees[t].state(k);
            let o = 1 - t;
            let m = trees[o].nearest(&q, |x, y| (x - y).abs());
            ((trees[o].state(m) - q).abs() < 1e-9).then_some(if t == 0 { (k, m) } else { (m, k) })
        }
    }

    #[test]
    fn joins_two_trees_on_a_line() {
        let mut trees = [Tree::new(0.0), Tree::new(3.0)];
        let mut s = Line {
            draws: vec![1.0, 2.0, 2.0, 9.0],
        };
        match rrt_connect(&mut s, &mut trees, 10) {
            Outcome::Joined((ks, kg)) => {
                let fwd: f64 = trees[0].chain(ks).iter().sum();
                let back: f64 = trees[1].chain(kg).iter().sum();
                assert!((fwd - trees[0].state(ks)).abs() < 1e-12);
                assert!((3.0 + back - trees[1].state(kg)).abs() < 1e-12);
                assert!((trees[0].state(ks) - trees[1].state(kg)).abs() < 1e-9);
            }
            _ => panic!("not joined"),
        }
        let mut never = Line { draws: vec![] };
        let mut trees = [Tree::new(0.0), Tree::new(3.0)];
        assert!(matches!(
            rrt_connect(&mut never, &mut trees, 5),
            Outcome::Exhausted { iterations: 5 }
        ));
    }
}
