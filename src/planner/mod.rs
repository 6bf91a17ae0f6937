//! The GTVP planner (the paper's Sections 3-5), on 2-D geometry only: no
//! rapier, no rerun, so it can be benchmarked and property-tested alone.
//!
//! # Algorithm 1, step by step
//! | paper | here |
//! |---|---|
//! | Step 1: x_start, d_start, x_end, d_end (Eq. 1) | [`PlanningProblem`] |
//! | Step 2: Obs_Information at t | [`Obstacle`] (shape and pose at one instant) |
//! | Step 3: Algorithm 2, Mid: x_left, x_right, O0 (Eqs. 2-4) | [`center::mid`] (exact, or the paper's stepping with delta) |
//! | Step 4: Algorithm 3, Extract: E_i, C (Eq. 5, 27), Judge_Side | [`features`] |
//! | Step 5: Amplify: K = O0 + k (E - O0) (Eqs. 6-10, 28) | [`amplify`] |
//! | Step 6: Bezier_Function (Eqs. 11-26) | [`bezier`], composed by [`bspline`] |
//! | Step 7: output, certified | [`certify`], [`PathPlanner::plan`] for [`GtvpPlanner`] |
//!
//! # What the paper leaves vague or misprints, and what is done here
//! * **Margin.** The paper avoids the obstacle itself and hopes the scale k
//!   gives room. Here the margin (robot radius + safety distance + an allowance
//!   for links being chords of the curve) is part of the geometry: an obstacle
//!   blocks when the line passes within the margin of it, and Step 5 amplifies
//!   points of the margin-inflated obstacle, so k = 1.3 suffices where the
//!   paper used 2.
//! * **Eq. 6 / Eq. 28** print K = k E - O0; Eq. 7 shows the homothety
//!   K = O0 + k (E - O0), which is used.
//! * **Section 5** writes the breakpoint of f(k) as "1/sqrt(1)9", i.e. 1/sqrt(19),
//!   and its k there is y0 / r, not the scale coefficient. Its proof checks
//!   only p(0.5); `tests/circle_proof.rs` checks the whole curve.
//! * **Multi-obstacle composition (Section 4)** only says the feature points
//!   of all obstacles are "filtered" into one curve. Here every blocking
//!   obstacle contributes its amplified passing points, groups are chained by
//!   their O0 along the line, and the control polygon is the control polygon
//!   of a clamped uniform B-spline of degree n, converted exactly into n-degree
//!   Bezier pieces ([`bspline`]). Why: with one obstacle and n+1 points it is
//!   exactly the paper's Bezier curve; for any number of obstacles it stays
//!   C^{n-1} (G2 for n >= 3) at every joint, keeps each piece in the hull of
//!   n+1 nearby control points (local control: an obstacle moves the path only
//!   near itself, which keeps consecutive plans close) and its order is a free
//!   parameter for Table 2. A single curve of order N over all points would
//!   need N = number of points and pulls away from every feature.
//! * **Certification and repair.** The construction is a heuristic; every
//!   curve is certified with a rigorous lower bound on its clearance
//!   ([`certify`]). If it falls short, a bounded repair raises k for the
//!   offending obstacle, then flips its side, and for obstacles that do not
//!   block the line (but the detour comes near them) moves the control points
//!   that shape the closest approach away from them. If the margin is still
//!   not met the plan is `Infeasible` and names the obstacles.
//! * **Temporal consistency.** [`GtvpPlanner`] remembers each obstacle's side
//!   (Judge_Side keeps it while C is within a hysteresis band of the line) and
//!   its repaired k, which relaxes back by 2 % a tick.
//!
//! # Limitations
//! The path is planned for the centre line; the body's width and the links'
//! chords are covered by the margin. The radius of curvature is not enforced
//! here: [`measure`] reports it on demand, and the controller refuses a path
//! tighter than its body can follow (`robot::follow`'s sweep). Obstacles are
//! passed in the order of their O0 along the line; two blocking obstacles
//! that overlap along the line on opposite sides are chained in that order
//! and left to certification. The side memory holds only within the band:
//! when Judge_Side's side fails at the largest k and the repair's flip
//! certifies, the next tick starts from Judge_Side's side again, so a large
//! obstacle whose C stays well off the line can alternate sides every few
//! ticks (stress_l_shapes_2_113: every 0.2-0.6 s for 4 s). Keeping a flipped
//! side while it certifies stopped that there, but over 500 stress scenes it
//! gave more side switches in all (2285 against 2258), so it is not done.
//!
//! # Beside GTVP
//! [`interface`] is the one trait every planner implements (the simulation
//! and the comparison know planners only through it); [`kind`] is the one
//! list of planner names, and `build` the one place that constructs a
//! planner by kind; [`params`] defines every tunable parameter once, with its
//! range; [`validity`] is the one rule every path is judged by; [`baseline`]
//! holds the sampling planners of the paper's comparison (RRT, RRT-Connect,
//! RRT*); [`measure`] measures any planner's path for those who read it.

pub mod amplify;
pub mod baseline;
pub mod bezier;
pub mod bspline;
mod build;
pub mod center;
pub mod certify;
pub mod features;
pub mod gtvp;
pub mod interface;
pub mod kind;
pub mod measure;
pub mod outcome;
pub mod params;
pub mod problem;
pub mod validity;

pub use baseline::BaselineParams;
pub use bezier::Bezier;
pub use gtvp::GtvpPlanner;
pub use interface::PathPlanner;
pub use kind::PlannerKind;
pub use measure::{Continuity, Metrics};
pub use outcome::{Infeasibility, ObstacleReport, Plan, PlanMethod, PlanStatus, Repair};
pub use params::{MidMethod, ParamError, PlannerParams, Range, SidePolicy, Tunable};
pub use problem::{Bounds, Obstacle, PlanningProblem, Side, shapes};
