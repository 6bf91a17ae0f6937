//! RRT* (Karaman and Frazzoli 2011): RRT that, for each new node, picks the
//! cheapest free parent among the nodes within the rewiring radius and then
//! rewires those neighbours through the new node when that shortens them.
//! The radius is OMPL's: min(range, gamma (ln n / n)^(1/2)) with
//! gamma = rewire_factor * 2 (1 + 1/2)^(1/2) (area / pi)^(1/2), the area
//! being the bounds'. Unlike OMPL, which runs until a time limit, it draws a
//! fixed number of samples (`star_samples`) so that a seeded plan is the same
//! on every machine; the path returned is the cheapest to x_end found by
//! then. Every edge is checked exactly against the margin.

use rand::rngs::StdRng;

use super::{Search, nearest};
use crate::geometry::Vec2;
use crate::planner::outcome::Infeasibility;

/// The growing tree: points, parents (the root is its own), cost from the root, children.
struct Tree {
    points: Vec<Vec2>,
    parent: Vec<usize>,
    cost: Vec<f64>,
    children: Vec<Vec<usize>>,
}

impl Tree {
    fn add(&mut self, p: Vec2, parent: usize, cost: f64) -> usize {
        let i = self.points.len();
        self.points.push(p);
        self.parent.push(parent);
        self.cost.push(cost);
        self.children.push(Vec::new());
        if parent != i {
            self.children[parent].push(i);
        }
        i
    }

    /// Hang `node` under `parent` at `cost`, and update its subtree's costs.
    fn rewire(&mut self, node: usize, parent: usize, cost: f64) {
        let old = self.parent[node];
        self.children[old].retain(|&c| c != node);
        self.children[parent].push(node);
        self.parent[node] = parent;
        let delta = cost - self.cost[node];
        let mut stack = vec![node];
        while let Some(i) = stack.pop() {
            self.cost[i] += delta;
            stack.extend_from_slice(&self.children[i]);
        }
    }
}

/// Draw `star_samples` samples, then return the cheapest path to x_end.
pub(super) fn search(s: &Search<'_>, rng: &mut StdRng) -> Result<Vec<Vec2>, Infeasibility> {
    let (problem, checker, params, range) = (s.problem, s.checker, s.params, s.range);
    let gamma = params.rewire_factor
        * 2.0
        * 1.5f64.sqrt()
        * (problem.bounds.area() / std::f64::consts::PI).sqrt();
    let goal = problem.end;
    let mut tree = Tree {
        points: Vec::with_capacity(params.star_samples + 1),
        parent: Vec::with_capacity(params.star_samples + 1),
        cost: Vec::with_capacity(params.star_samples + 1),
        children: Vec::with_capacity(params.star_samples + 1),
    };
    tree.add(problem.start, 0, 0.0);
    // Nodes with a free edge to x_end within range.
    let mut to_goal: Vec<usize> = Vec::new();
    let mut near: Vec<(usize, f64)> = Vec::new();
    let seen = |p: Vec2, tree: &Tree, to_goal: &mut Vec<usize>| {
        if s.sees_goal(p) {
            to_goal.push(tree.points.len() - 1);
        }
    };
    seen(problem.start, &tree, &mut to_goal);
    for _ in 0..params.star_samples {
        let q = s.sample(rng);
        let nearest = nearest(&tree.points, q);
        let Some(new) = s.extend(tree.points[nearest], q) else {
            continue;
        };
        let n = (tree.points.len() + 1) as f64;
        let radius = range.min(gamma * (n.ln() / n).sqrt());
        near.clear();
        for (i, p) in tree.points.iter().enumerate() {
            let d = (p - new).norm();
            if d <= radius {
                near.push((i, d));
            }
        }
        // The cheapest free parent; the nearest node is free already.
        let mut best = (
            nearest,
            tree.cost[nearest] + (new - tree.points[nearest]).norm(),
        );
        for &(i, d) in &near {
            let c = tree.cost[i] + d;
            if c < best.1 && i != nearest && checker.segment_free(tree.points[i], new) {
                best = (i, c);
            }
        }
        let node = tree.add(new, best.0, best.1);
        for &(i, d) in &near {
            let c = best.1 + d;
            if i != best.0 && c < tree.cost[i] && checker.segment_free(new, tree.points[i]) {
                tree.rewire(i, node, c);
            }
        }
        seen(new, &tree, &mut to_goal);
    }
    let leaf = to_goal
        .iter()
        .copied()
        .min_by(|&a, &b| {
            let ca = tree.cost[a] + (goal - tree.points[a]).norm();
            let cb = tree.cost[b] + (goal - tree.points[b]).norm();
            ca.total_cmp(&cb)
        })
        .ok_or_else(|| Infeasibility {
            blocking: vec![],
            reason: format!("RRT* reached no path in {} samples", params.star_samples),
        })?;
    Ok(s.path_to_goal(&tree.points, &tree.parent, leaf))
}
