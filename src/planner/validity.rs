//! The validity rule every planner's path is held to (OMPL's
//! `StateValidityChecker` and `MotionValidator`, for a planar centre line):
//! the path runs from x_start to x_end, stays inside the problem's bounds,
//! and keeps a centre-line clearance of at least the margin from every
//! obstacle, over the whole continuous path, not only at samples.
//!
//! [`check_path`] judges a finished path of Bezier pieces (a polyline is a
//! chain of degree-1 pieces): the clearance is the certified lower bound of
//! [`certify`](super::certify), which is exact for straight pieces.
//! [`Checker`] answers the sampling planners' point and segment queries with
//! exact distances, skipping obstacles whose bounding circle is far enough.

use super::bezier::Bezier;
use super::certify::certify_all;
use super::outcome::Infeasibility;
use super::problem::{Bounds, PlanningProblem};
use crate::geometry::{
    Units, Vec2, WorldShape, point_segment_distance, point_shape_distance, point_within,
    segment_shape_distance,
};

/// End points may miss x_start and x_end by this much (m): rounding only.
const END_TOLERANCE: f64 = 1e-9;
/// Certified bounds are tight to this (m).
const TOLERANCE: f64 = 1e-5;

/// The verdict on one path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathCheck {
    /// Certified lower bound of the centre line's clearance (m).
    pub clearance: f64,
    /// Every point of the path lies inside the bounds (the control points do:
    /// each piece lies in their hull).
    pub inside_bounds: bool,
    /// The path starts at x_start and ends at x_end.
    pub connects: bool,
    pub margin: f64,
    /// The units [`Self::fault`] speaks.
    pub units: Units,
}

impl PathCheck {
    pub fn is_valid(&self) -> bool {
        self.inside_bounds && self.connects && self.clearance >= self.margin
    }

    /// What is wrong, for a refusal or a test message.
    pub fn fault(&self) -> Option<String> {
        if !self.connects {
            Some("the path does not run from x_start to x_end".into())
        } else if !self.inside_bounds {
            Some("the path leaves the workspace bounds".into())
        } else if self.clearance < self.margin {
            Some(format!(
                "centre-line clearance {} is below the margin {}",
                self.units.length(self.clearance),
                self.units.length(self.margin)
            ))
        } else {
            None
        }
    }
}

/// Judge `pieces` against `problem` with `margin` (m).
pub fn check_path(pieces: &[Bezier], problem: &PlanningProblem, margin: f64) -> PathCheck {
    let (Some(first), Some(last)) = (pieces.first(), pieces.last()) else {
        return PathCheck {
            clearance: f64::NEG_INFINITY,
            inside_bounds: false,
            connects: false,
            margin,
            units: problem.units,
        };
    };
    let chained = pieces
        .windows(2)
        .all(|w| (w[0].points[w[0].degree()] - w[1].points[0]).norm() <= END_TOLERANCE);
    let connects = chained
        && (first.points[0] - problem.start).norm() <= END_TOLERANCE
        && (last.points[last.degree()] - problem.end).norm() <= END_TOLERANCE;
    let inside_bounds = pieces
        .iter()
        .flat_map(|p| &p.points)
        .all(|q| problem.bounds.contains(*q));
    let clearance = certify_all(
        pieces,
        problem.obstacles.iter().map(|o| &o.shape),
        TOLERANCE,
        margin,
    )
    .iter()
    .map(|b| b.lower)
    .fold(f64::INFINITY, f64::min);
    PathCheck {
        clearance,
        inside_bounds,
        connects,
        margin,
        units: problem.units,
    }
}

/// What makes a problem unplannable before any search: coordinates that are
/// not finite numbers, x_start equal to x_end, or x_start or x_end outside
/// the bounds or within `margin` of an obstacle (no path can start or end
/// there). Every planner refuses with this, so they refuse alike.
pub fn problem_fault(problem: &PlanningProblem, margin: f64) -> Option<Infeasibility> {
    let finite = |p: Vec2| p.x.is_finite() && p.y.is_finite();
    let refuse = |blocking: Vec<String>, reason: String| Some(Infeasibility { blocking, reason });
    if ![
        problem.start,
        problem.end,
        problem.start_direction,
        problem.end_direction,
    ]
    .into_iter()
    .chain([problem.bounds.min, problem.bounds.max])
    .all(finite)
    {
        return refuse(
            vec![],
            "the task has coordinates that are not finite numbers".into(),
        );
    }
    if let Some(o) = problem.obstacles.iter().find(|o| !o.shape.is_finite()) {
        return refuse(
            vec![o.name.clone()],
            format!("obstacle `{}` has no finite pose at this instant", o.name),
        );
    }
    if (problem.end - problem.start).norm() <= 0.0 {
        return refuse(vec![], "x_start and x_end coincide".into());
    }
    for (p, what) in [(problem.start, "x_start"), (problem.end, "x_end")] {
        if !problem.bounds.contains(p) {
            return refuse(vec![], format!("{what} is outside the bounds"));
        }
        let near: Vec<String> = problem
            .obstacles
            .iter()
            .filter(|o| point_within(p, &o.shape, margin))
            .map(|o| o.name.clone())
            .collect();
        if !near.is_empty() {
            let reason = format!("{what} is within the margin of {}", near.join(", "));
            return refuse(near, reason);
        }
    }
    None
}

/// Point and segment queries against one problem's obstacles and bounds.
#[derive(Debug, Clone)]
pub struct Checker<'a> {
    shapes: Vec<(&'a WorldShape, Vec2, f64)>,
    bounds: Bounds,
    margin: f64,
}

impl<'a> Checker<'a> {
    pub fn new(problem: &'a PlanningProblem, margin: f64) -> Self {
        let shapes = problem
            .obstacles
            .iter()
            .map(|o| {
                let (c, r) = o.shape.bounding_circle();
                (&o.shape, c, r)
            })
            .collect();
        Self {
            shapes,
            bounds: problem.bounds,
            margin,
        }
    }

    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// `p` is inside the bounds and at least `clearance` from every obstacle.
    pub fn point_free(&self, p: Vec2, clearance: f64) -> bool {
        self.bounds.contains(p)
            && self.shapes.iter().all(|(s, c, r)| {
                (p - c).norm() - r >= clearance || point_shape_distance(p, s) >= clearance
            })
    }

    /// The segment `ab` is inside the bounds (the box is convex: its end
    /// points are) and keeps the margin from every obstacle, exactly.
    pub fn segment_free(&self, a: Vec2, b: Vec2) -> bool {
        self.bounds.contains(a)
            && self.bounds.contains(b)
            && self.shapes.iter().all(|(s, c, r)| {
                point_segment_distance(*c, a, b) - r >= self.margin
                    || segment_shape_distance(a, b, s) >= self.margin
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Pose2, Shape};
    use crate::planner::problem::Obstacle;

    fn problem(obstacles: Vec<Obstacle>) -> PlanningProblem {
        PlanningProblem::new(
            Vec2::new(0.0, 0.0),
            0.0,
            Vec2::new(1.0, 0.0),
            0.0,
            obstacles,
        )
    }

    fn disc(x: f64, y: f64, r: f64) -> Obstacle {
        Obstacle {
            name: "disc".into(),
            shape: Shape::Circle { radius: r }.placed(&Pose2::new(Vec2::new(x, y), 0.0)),
        }
    }

    fn straight() -> Vec<Bezier> {
        vec![Bezier::new(vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)])]
    }

    #[test]
    fn a_straight_path_is_judged_by_its_exact_clearance_against_the_margin() {
        // Surface 0.1 from the line: valid at margin 0.09, not at 0.11.
        let p = problem(vec![disc(0.5, 0.2, 0.1)]);
        let ok = check_path(&straight(), &p, 0.09);
        assert!(ok.is_valid(), "{:?}", ok.fault());
        assert!((ok.clearance - 0.1).abs() < 1e-4, "{}", ok.clearance);
        let short = check_path(&straight(), &p, 0.11);
        assert!(!short.is_valid());
        assert!(
            short
                .fault()
                .is_some_and(|f| f.contains("below the margin"))
        );
    }

    #[test]
    fn a_path_that_misses_an_end_or_leaves_the_bounds_is_invalid() {
        let p = problem(vec![]);
        let short = vec![Bezier::new(vec![Vec2::new(0.0, 0.0), Vec2::new(0.9, 0.0)])];
        assert!(!check_path(&short, &p, 0.01).connects);
        let wide = vec![Bezier::new(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.5, 5.0),
            Vec2::new(1.0, 0.0),
        ])];
        let check = check_path(&wide, &p, 0.01);
        assert!(check.connects && !check.inside_bounds);
        assert!(!check_path(&[], &p, 0.01).is_valid());
    }

    #[test]
    fn problems_that_no_path_solves_are_refused_before_any_search() {
        assert!(problem_fault(&problem(vec![]), 0.05).is_none());
        let at_start = problem_fault(&problem(vec![disc(0.03, 0.0, 0.01)]), 0.05).expect("refused");
        assert_eq!(at_start.blocking, ["disc"]);
        assert!(at_start.reason.contains("x_start is within the margin"));
        let mut same = problem(vec![]);
        same.end = same.start;
        assert!(problem_fault(&same, 0.05).is_some_and(|i| i.reason.contains("coincide")));
        let mut nan = problem(vec![]);
        nan.end.x = f64::NAN;
        assert!(problem_fault(&nan, 0.05).is_some_and(|i| i.reason.contains("not finite")));
    }

    #[test]
    fn the_checker_answers_point_and_segment_queries_exactly() {
        let p = problem(vec![disc(0.5, 0.0, 0.1)]);
        let c = Checker::new(&p, 0.05);
        assert!(c.point_free(Vec2::new(0.5, 0.16), 0.05));
        assert!(!c.point_free(Vec2::new(0.5, 0.14), 0.05));
        assert!(c.segment_free(Vec2::new(0.0, 0.2), Vec2::new(1.0, 0.2)));
        assert!(!c.segment_free(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)));
    }
}
