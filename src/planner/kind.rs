//! The one list of planners the workbench ships, with their names on the
//! command line and in reports. Nothing here knows how a planner is built
//! (`planner::build` does), so every planner can name itself from
//! this list.

use crate::named::Named;

/// The planners the workbench ships.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlannerKind {
    /// GTVP: Bezier curves from obstacles' feature points (the paper).
    #[default]
    Gtvp,
    /// RRT (LaValle 1998), goal-biased, one tree from x_start.
    Rrt,
    /// RRT-Connect (Kuffner and LaValle 2000): two trees, by the `rrt` crate.
    RrtConnect,
    /// RRT* (Karaman and Frazzoli 2011), a fixed sample budget.
    RrtStar,
}

impl PlannerKind {
    pub const ALL: [PlannerKind; 4] = [
        PlannerKind::Gtvp,
        PlannerKind::Rrt,
        PlannerKind::RrtConnect,
        PlannerKind::RrtStar,
    ];

    /// The name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Gtvp => "gtvp",
            PlannerKind::Rrt => "rrt",
            PlannerKind::RrtConnect => "rrt-connect",
            PlannerKind::RrtStar => "rrt-star",
        }
    }

    /// The name in tables and legends.
    pub fn label(self) -> &'static str {
        match self {
            PlannerKind::Gtvp => "GTVP",
            PlannerKind::Rrt => "RRT",
            PlannerKind::RrtConnect => "RRT-Connect",
            PlannerKind::RrtStar => "RRT*",
        }
    }

    pub fn is_sampling(self) -> bool {
        self != PlannerKind::Gtvp
    }
}

impl Named for PlannerKind {
    const WHAT: &'static str = "planner";
    const CHOICES: &'static [Self] = &PlannerKind::ALL;

    fn name(self) -> &'static str {
        PlannerKind::name(self)
    }
}

crate::from_str_by_name!(PlannerKind);
