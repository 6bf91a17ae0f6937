//! The top view: the plane of motion from above, in the scene's units, as
//! the paper draws it (Figures 7-13). 2-D entities under `top/`: obstacles
//! filled in their colours with their margin outlines, the path coloured by
//! its clearance and its control polygon, the snake's links as filled
//! capsules, GTVP's points E_i, O0, C and K (labelled) for the obstacles
//! that block, and x_start, x_end with their directions.
//!
//! The view is framed on the task ([`TopView::frame`]) and draws y up; the
//! coordinates it shows under the pointer are therefore (x, -y).
//!
//! Limitations: Rerun's 2-D views have no filled polygons; a polygon is
//! filled with scan lines 1/100 of its height apart, a circle is one filled
//! point. The margin outline is the obstacle's outline pushed out along
//! its normals, exact for circles and convex corners, drawn for reading
//! only (the planner's geometry is exact).

use rerun::RecordingStream;

use super::colour;
use super::rows::Rows;
use crate::geometry::{Pose2, Vec2, WorldShape, point_shape_distance};
use crate::planner::{Obstacle, Plan};
use crate::scene::Scene;

/// Samples per Bezier piece of the drawn path.
const PATH_SAMPLES: usize = 8;

/// The 2-D drawing of the plane, in scene units.
pub(super) struct TopView {
    per_metre: f64,
    /// Each obstacle's shape in its own frame (drawn once, moved by a transform).
    local: Vec<WorldShape>,
    /// The margin each obstacle's outline was last drawn with (m).
    margin_drawn: Vec<Option<f64>>,
}

impl TopView {
    pub fn new(scene: &Scene) -> Self {
        let local: Vec<WorldShape> = scene
            .obstacles
            .iter()
            .map(|o| o.shape.placed(&Pose2::new(Vec2::zeros(), 0.0)))
            .collect();
        Self {
            per_metre: scene.units.from_si(),
            margin_drawn: vec![None; local.len()],
            local,
        }
    }

    /// A point of the plane in the view: scene units, y drawn up as the
    /// paper draws it (Rerun's 2-D views put y down, as in images).
    fn p2(&self, p: Vec2) -> [f32; 2] {
        [
            (p.x * self.per_metre) as f32,
            (-p.y * self.per_metre) as f32,
        ]
    }

    /// What the view is framed on, as `[x_range, y_range]` in its own
    /// coordinates: the task, and the obstacles' trails where they come
    /// within one task length of its middle (a trail can leave for far
    /// away); at least half a task length high, padded by a twentieth.
    pub fn frame(&self, scene: &Scene, trails: &[Vec<Vec2>]) -> [[f64; 2]; 2] {
        let task = &scene.task;
        let length = (task.end - task.start).norm().max(1e-3);
        let middle = (task.start + task.end) * 0.5;
        let near = trails
            .iter()
            .flatten()
            .filter(|p| (**p - middle).norm() <= length);
        let (mut lo, mut hi) = (task.start.inf(&task.end), task.start.sup(&task.end));
        for p in near {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let half_height = ((hi.y - lo.y) * 0.5).max(0.25 * length);
        let (y_mid, pad) = ((lo.y + hi.y) * 0.5, 0.05 * length);
        let (lo, hi) = (
            Vec2::new(lo.x - pad, y_mid - half_height - pad),
            Vec2::new(hi.x + pad, y_mid + half_height + pad),
        );
        let (a, b) = (self.p2(lo), self.p2(hi));
        [
            [a[0].min(b[0]) as f64, a[0].max(b[0]) as f64],
            [a[1].min(b[1]) as f64, a[1].max(b[1]) as f64],
        ]
    }

    /// The task's ends with their directions, and every obstacle's trail
    /// (`trails`, in metres, one per obstacle).
    pub fn log_static(
        &self,
        rec: &RecordingStream,
        scene: &Scene,
        trails: &[Vec<Vec2>],
    ) -> rerun::RecordingStreamResult<()> {
        let task = &scene.task;
        let arrow = 0.15 * (task.end - task.start).norm();
        let along = |angle: f64| Vec2::new(angle.cos(), angle.sin()) * arrow;
        rec.log_static(
            "top/task",
            &rerun::Arrows2D::from_vectors([
                self.p2(along(task.start_direction)),
                self.p2(along(task.end_direction)),
            ])
            .with_origins([
                self.p2(task.start),
                self.p2(task.end - along(task.end_direction)),
            ])
            .with_labels(["x_start, d_start", "x_end, d_end"])
            .with_colors([rerun::Color::from_rgb(20, 20, 20)]),
        )?;
        for (i, (o, trail)) in scene.obstacles.iter().zip(trails).enumerate() {
            let trail: Vec<[f32; 2]> = trail.iter().map(|p| self.p2(*p)).collect();
            rec.log_static(
                format!("top/obstacles/{}/trail", o.name),
                &rerun::LineStrips2D::new([trail])
                    .with_colors([colour(i)])
                    .with_radii([rerun::Radius::new_ui_points(0.5)]),
            )?;
            // The fill, once, in the obstacle's frame (`body`), which each
            // replan moves by a transform: the scan lines are not sent again.
            let fill = format!("top/obstacles/{}/body/fill", o.name);
            match &self.local[i] {
                WorldShape::Circle { center, radius } => rec.log_static(
                    fill,
                    &rerun::Points2D::new([self.p2(*center)])
                        .with_radii([(radius * self.per_metre) as f32])
                        .with_colors([colour(i)]),
                )?,
                shape @ WorldShape::Polygon { .. } => rec.log_static(
                    fill,
                    &rerun::LineStrips2D::new(self.scan_lines(shape))
                        .with_colors([colour(i)])
                        .with_radii([rerun::Radius::new_ui_points(1.5)]),
                )?,
            }
        }
        Ok(())
    }

    /// The obstacles at their current poses, filled, with margin outlines and
    /// GTVP's points for those that block.
    /// Where an obstacle's frame (its fill and margin) is now. The view
    /// draws y up, (x, -y): a turn by theta is one by -theta there.
    pub fn log_pose(&self, rows: &mut Rows, name: &str, pose: &Pose2) {
        let [x, y] = self.p2(pose.translation);
        rows.log(
            format!("top/obstacles/{name}/body"),
            &rerun::Transform3D::from_translation_rotation(
                [x, y, 0.0],
                rerun::RotationAxisAngle::new(
                    [0.0, 0.0, 1.0],
                    rerun::Angle::from_radians(-pose.angle as f32),
                ),
            ),
        );
    }

    pub fn log_obstacles(
        &mut self,
        rows: &mut Rows,
        (obstacles, poses): (&[Obstacle], &[Pose2]),
        plan: &Plan,
    ) {
        for (i, (o, pose)) in obstacles.iter().zip(poses).enumerate() {
            let path = format!("top/obstacles/{}", o.name);
            let c = colour(i);
            self.log_pose(rows, &o.name, pose);
            if self.margin_drawn[i] != Some(plan.margin) {
                self.margin_drawn[i] = Some(plan.margin);
                rows.log(
                    format!("{path}/body/margin"),
                    &rerun::LineStrips2D::new([self.margin_outline(&self.local[i], plan.margin)])
                        .with_colors([c])
                        .with_radii([rerun::Radius::new_ui_points(0.75)]),
                );
            }
            let report = plan
                .obstacles
                .iter()
                .find(|r| r.name == o.name && r.blocking);
            self.log_gtvp_points(rows, &path, c, report);
        }
    }

    /// E_i, O0, C and K, labelled, while the obstacle blocks; cleared when it does not.
    fn log_gtvp_points(
        &self,
        rows: &mut Rows,
        path: &str,
        c: rerun::Color,
        report: Option<&crate::planner::ObstacleReport>,
    ) {
        let Some(r) = report else {
            return rows.log(format!("{path}/gtvp"), &rerun::Clear::recursive());
        };
        let groups = [
            ("E", &r.feature_points[..], 3.0),
            ("K", &r.amplified_points[..], 3.5),
            ("C", std::slice::from_ref(&r.fuzzy_center), 4.5),
            ("O0", r.center_point.as_slice(), 4.5),
        ];
        for (label, points, size) in groups {
            let n = points.len();
            let labels: Vec<String> = (1..=n)
                .map(|k| {
                    if n > 1 {
                        format!("{label}{k}")
                    } else {
                        label.to_string()
                    }
                })
                .collect();
            rows.log(
                format!("{path}/gtvp/{label}"),
                &rerun::Points2D::new(points.iter().map(|p| self.p2(*p)))
                    .with_labels(labels)
                    .with_colors([c])
                    .with_radii([rerun::Radius::new_ui_points(size)]),
            );
        }
    }

    /// The path in short strips coloured by their centre-line clearance
    /// (red at the margin, green at twice it), and the control polygon thin.
    pub fn log_path(
        &self,
        rows: &mut Rows,
        plan: &Plan,
        pieces: &[crate::planner::Bezier],
        obstacles: &[Obstacle],
    ) {
        let points: Vec<Vec2> = pieces
            .iter()
            .flat_map(|b| (0..PATH_SAMPLES).map(move |j| b.eval(j as f64 / PATH_SAMPLES as f64)))
            .chain(pieces.last().map(|b| b.eval(1.0)))
            .collect();
        let strips: Vec<[[f32; 2]; 2]> = points
            .windows(2)
            .map(|w| [self.p2(w[0]), self.p2(w[1])])
            .collect();
        let colours: Vec<rerun::Color> = points
            .windows(2)
            .map(|w| clearance_colour((w[0] + w[1]) / 2.0, obstacles, plan.margin))
            .collect();
        rows.log_with(
            "top/path",
            &rerun::LineStrips2D::new(strips).with_colors(colours),
            || rerun::LineStrips2D::update_fields().with_radii([rerun::Radius::new_ui_points(2.0)]),
        );
        let polygon: Vec<[f32; 2]> = plan.control_polygon.iter().map(|p| self.p2(*p)).collect();
        rows.log_with(
            "top/path/control_polygon",
            &rerun::LineStrips2D::new([polygon]),
            || {
                rerun::LineStrips2D::update_fields()
                    .with_colors([rerun::Color::from_rgb(120, 120, 120)])
                    .with_radii([rerun::Radius::new_ui_points(0.5)])
            },
        );
    }

    /// The simulated links as filled capsules: strips as wide as the links.
    pub fn log_robot(&self, rows: &mut Rows, axes: &[(Vec2, Vec2)], radius: f64) {
        let strips: Vec<[[f32; 2]; 2]> = axes
            .iter()
            .map(|(a, b)| [self.p2(*a), self.p2(*b)])
            .collect();
        rows.log_with("top/robot", &rerun::LineStrips2D::new(strips), || {
            rerun::LineStrips2D::update_fields()
                .with_colors([rerun::Color::from_rgb(70, 70, 90)])
                .with_radii([(radius * self.per_metre) as f32])
        });
    }

    /// Horizontal scan lines across a polygon (its fill).
    fn scan_lines(&self, shape: &WorldShape) -> Vec<Vec<[f32; 2]>> {
        let ring = shape.outline(0);
        let (lo, hi) = ring
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.y), b.max(p.y))
            });
        let lines = 100;
        let mut out = Vec::with_capacity(lines);
        for k in 0..=lines {
            let y = lo + (hi - lo) * (k as f64 + 0.5) / (lines as f64 + 1.0);
            // The ring is closed: its windows are its edges.
            let mut xs: Vec<f64> = ring
                .windows(2)
                .filter_map(|e| {
                    let (a, b) = (e[0], e[1]);
                    ((a.y <= y) != (b.y <= y)).then(|| a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x))
                })
                .collect();
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                out.push(vec![
                    self.p2(Vec2::new(pair[0], y)),
                    self.p2(Vec2::new(pair[1], y)),
                ]);
            }
        }
        out
    }

    /// The outline pushed out by the margin along its vertex normals.
    fn margin_outline(&self, shape: &WorldShape, margin: f64) -> Vec<[f32; 2]> {
        match shape {
            WorldShape::Circle { center, radius } => {
                let grown = WorldShape::Circle {
                    center: *center,
                    radius: radius + margin,
                };
                grown.outline(64).iter().map(|p| self.p2(*p)).collect()
            }
            WorldShape::Polygon { vertices, .. } => {
                let n = vertices.len();
                let area = crate::geometry::shape::signed_area(vertices);
                let outward = if area >= 0.0 { 1.0 } else { -1.0 };
                let normal = |a: Vec2, b: Vec2| {
                    let d = (b - a).normalize();
                    Vec2::new(d.y, -d.x) * outward
                };
                let mut out: Vec<[f32; 2]> = (0..n)
                    .flat_map(|i| {
                        let (prev, p, next) = (
                            vertices[(i + n - 1) % n],
                            vertices[i],
                            vertices[(i + 1) % n],
                        );
                        let (n0, n1) = (normal(prev, p), normal(p, next));
                        // A round corner: the arc from one edge's normal to the next.
                        let a0 = n0.y.atan2(n0.x);
                        let mut turn = n1.y.atan2(n1.x) - a0;
                        while turn > std::f64::consts::PI {
                            turn -= 2.0 * std::f64::consts::PI;
                        }
                        while turn < -std::f64::consts::PI {
                            turn += 2.0 * std::f64::consts::PI;
                        }
                        let steps = 6;
                        (0..=steps)
                            .map(move |k| {
                                let a = a0 + turn * k as f64 / steps as f64;
                                p + Vec2::new(a.cos(), a.sin()) * margin
                            })
                            .collect::<Vec<_>>()
                    })
                    .map(|p| self.p2(p))
                    .collect();
                if let Some(first) = out.first().copied() {
                    out.push(first);
                }
                out
            }
        }
    }
}

/// Red below the margin through yellow to green at twice the margin.
fn clearance_colour(p: Vec2, obstacles: &[Obstacle], margin: f64) -> rerun::Color {
    let d = obstacles
        .iter()
        .map(|o| point_shape_distance(p, &o.shape))
        .fold(f64::INFINITY, f64::min);
    let x = ((d - margin) / margin).clamp(0.0, 1.0);
    let (r, g) = if x < 0.5 {
        (230.0, 60.0 + 340.0 * x)
    } else {
        (230.0 - 400.0 * (x - 0.5), 230.0)
    };
    rerun::Color::from_rgb(r as u8, g as u8, 60)
}
