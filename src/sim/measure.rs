//! Measurements on the simulated bodies (not the plan), every physics step:
//! exact distances between every link collider and every obstacle collider
//! (parry3d), per key node as in the paper's Figure 9, and contacts from
//! rapier's narrow phase.
//!
//! Link/obstacle pairs are taken nearest bounding boxes first, with exact
//! distances until a pair's boxes are farther apart than the closest pair
//! found: no farther pair can be closer, so the minimum is exact.

use parry3d::bounding_volume::BoundingVolume;
use parry3d::query;
use rapier3d::math::Pose;

use super::world::SimWorld;
use crate::geometry::{Shape, Vec2, WorldShape, point_shape_distance};

/// What one physics step measured.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Measurement {
    /// Smallest surface distance between any link and any obstacle (m).
    pub min_clearance: f64,
    /// Index of the link and the name of the obstacle of that minimum.
    pub closest: Option<(usize, usize)>,
    /// Per key node (joint centres, then the tip): the distance from the body's
    /// surface there (a ball of the link radius) to the nearest obstacle.
    pub node_clearance: Vec<f64>,
    /// Capsule axes of the links in the plane, base to tip.
    pub link_axes: Vec<(Vec2, Vec2)>,
    /// Link/obstacle pairs touching or penetrating.
    pub contacts: usize,
    /// Deepest penetration among them (m, positive into the obstacle; 0 without contacts).
    pub deepest_penetration: f64,
    /// World contact points and normals, for recording.
    pub contact_points: Vec<(Vec2, Vec2)>,
}

/// Measure `world` as it is now.
pub fn measure(world: &SimWorld, shapes: &[Shape]) -> Measurement {
    let obstacles: Vec<(&Pose, &dyn parry3d::shape::Shape)> = world
        .obstacles
        .iter()
        .filter_map(|o| world.collider_pose(o.collider))
        .collect();
    let obstacle_boxes: Vec<_> = obstacles.iter().map(|(p, s)| s.compute_aabb(p)).collect();
    let mut m = Measurement {
        min_clearance: f64::INFINITY,
        ..Default::default()
    };

    // Every link/obstacle pair, nearest boxes first; exact distances until the
    // next pair's boxes are farther apart than the closest pair found.
    let links: Vec<(&Pose, &dyn parry3d::shape::Shape)> = world
        .links
        .iter()
        .filter_map(|l| world.collider_pose(l.collider))
        .collect();
    let mut pairs: Vec<(f32, usize, usize)> = Vec::with_capacity(links.len() * obstacles.len());
    for (i, (pose, shape)) in links.iter().enumerate() {
        let aabb = shape.compute_aabb(pose);
        pairs.extend(
            obstacle_boxes
                .iter()
                .enumerate()
                .map(|(j, b)| (aabb_gap(&aabb, b), i, j)),
        );
    }
    pairs.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    for (gap, i, j) in pairs {
        if gap as f64 >= m.min_clearance {
            break;
        }
        let ((p1, s1), (p2, s2)) = (links[i], obstacles[j]);
        if let Ok(d) = query::distance(p1, s1, p2, s2)
            && (d.distance as f64) < m.min_clearance
        {
            m.min_clearance = d.distance as f64;
            m.closest = Some((i, j));
        }
    }
    let mut radius = 0.0;
    for link in &world.links {
        if let Some(axis) = world.link_axis(link) {
            m.link_axes.push(axis);
        }
        radius = link.radius;
    }

    // Key nodes: the obstacles are prisms along z and the body lies at z = 0,
    // so a ball's distance to a prism is the planar distance from its centre
    // to the cross-section minus its radius. Node positions are the simulated
    // links' and the cross-sections sit at the obstacle bodies' simulated poses.
    let mut nodes: Vec<Vec2> = m.link_axes.iter().map(|a| a.0).collect();
    if let Some(last) = m.link_axes.last() {
        nodes.push(last.1);
    }
    let sections: Vec<WorldShape> = world
        .obstacles
        .iter()
        .zip(shapes)
        .filter_map(|(o, shape)| world.body_pose(o.body).map(|p| shape.placed(&p)))
        .collect();
    let circles: Vec<(Vec2, f64)> = sections.iter().map(|s| s.bounding_circle()).collect();
    m.node_clearance = nodes
        .iter()
        .map(|p| {
            let mut best = f64::INFINITY;
            for (s, (c, r)) in sections.iter().zip(&circles) {
                if (p - c).norm() - r - radius < best {
                    best = best.min(point_shape_distance(*p, s) - radius);
                }
            }
            best
        })
        .collect();

    for pair in world.physics.narrow_phase.contact_pairs() {
        let link_side = |h| world.links.iter().any(|l| l.collider == h);
        let obstacle_side = |h| world.obstacles.iter().any(|o| o.collider == h);
        let relevant = (link_side(pair.collider1) && obstacle_side(pair.collider2))
            || (link_side(pair.collider2) && obstacle_side(pair.collider1));
        if !relevant || !pair.has_any_active_contact() {
            continue;
        }
        // rapier keeps speculative contacts for pairs closer than its prediction
        // distance (20 mm here); only touching or penetrating points count.
        let Some((manifold, contact)) = pair.find_deepest_contact() else {
            continue;
        };
        if contact.dist > 0.0 {
            continue;
        }
        m.contacts += 1;
        m.deepest_penetration = m.deepest_penetration.max(-(contact.dist as f64));
        if let Some((p1, _)) = world.collider_pose(pair.collider1) {
            let point = p1.transform_point(contact.local_p1);
            let normal = p1.rotation * manifold.local_n1;
            m.contact_points.push((
                Vec2::new(point.x as f64, point.y as f64),
                Vec2::new(normal.x as f64, normal.y as f64),
            ));
        }
    }
    m
}

/// Distance between two boxes (0 when they overlap): a lower bound of their shapes' distance.
fn aabb_gap(a: &parry3d::bounding_volume::Aabb, b: &parry3d::bounding_volume::Aabb) -> f32 {
    if a.intersects(b) {
        return 0.0;
    }
    let d = (a.mins - b.maxs)
        .max(b.mins - a.maxs)
        .max(rapier3d::math::Vector::ZERO);
    d.length()
}
