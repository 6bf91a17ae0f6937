//! The planners' tunable parameters, defined once with their ranges.
//!
//! Section 2 of the paper lists GTVP's adjustable parameters (the scale
//! coefficient k, the number of feature points, the Bezier order) and its
//! conclusion leaves "how to adjust multiple adjustable parameters" open.
//! Every consumer reads the ranges from here: [`PlannerParams::validate`],
//! the scene loader (which adds the file, line and column), the baselines'
//! [`BaselineParams`](super::BaselineParams), and sweeps. A refused value is
//! a [`ParamError`] naming the field, formatted once by the caller.

use super::problem::Side;

/// A parameter refused by its range: which field, and what it must be.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{field}` {requirement}")]
pub struct ParamError {
    pub field: &'static str,
    /// What the value must be ("must be between 2 and 12").
    pub requirement: String,
}

/// A parameter's name (in scene files, sweeps and messages) and its range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub field: &'static str,
    pub min: f64,
    /// The range excludes `min` itself (a positive length).
    pub min_excluded: bool,
    pub max: f64,
    /// The range excludes `max` itself (a probability below 1).
    pub max_excluded: bool,
}

impl Range {
    /// Greater than zero.
    pub const fn positive(field: &'static str) -> Self {
        Self::above(field, 0.0)
    }

    /// Greater than `min`.
    pub const fn above(field: &'static str, min: f64) -> Self {
        Self {
            field,
            min,
            min_excluded: true,
            max: f64::INFINITY,
            max_excluded: false,
        }
    }

    pub const fn at_least(field: &'static str, min: f64) -> Self {
        Self {
            field,
            min,
            min_excluded: false,
            max: f64::INFINITY,
            max_excluded: false,
        }
    }

    /// From `min` to `max`, both included.
    pub const fn between(field: &'static str, min: f64, max: f64) -> Self {
        Self {
            field,
            min,
            min_excluded: false,
            max,
            max_excluded: false,
        }
    }

    /// The range without its upper end.
    pub const fn below_max(self) -> Self {
        Self {
            max_excluded: true,
            ..self
        }
    }

    pub fn contains(&self, v: f64) -> bool {
        let above_min = if self.min_excluded {
            v > self.min
        } else {
            v >= self.min
        };
        let below_max = if self.max_excluded {
            v < self.max
        } else {
            v <= self.max
        };
        v.is_finite() && above_min && below_max
    }

    /// What a value must be, in words.
    pub fn requirement(&self) -> String {
        let bounded = self.max.is_finite();
        match (self.min_excluded, bounded, self.max_excluded) {
            (true, false, _) if self.min == 0.0 => "must be a positive number".into(),
            (true, false, _) => format!("must be a number greater than {}", self.min),
            (false, false, _) => format!("must be a number of at least {}", self.min),
            (false, true, false) => format!("must be between {} and {}", self.min, self.max),
            (false, true, true) => format!("must be in [{}, {})", self.min, self.max),
            (true, true, _) => format!("must be in ({}, {}]", self.min, self.max),
        }
    }

    pub fn check(&self, v: f64) -> Result<(), ParamError> {
        if self.contains(v) {
            Ok(())
        } else {
            Err(ParamError {
                field: self.field,
                requirement: self.requirement(),
            })
        }
    }
}

/// A parameter that can be set by name ([`PlannerParams::set`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tunable {
    pub range: Range,
    /// A length in metres (a sweep writes it in its own units).
    pub length: bool,
    /// A whole number.
    pub count: bool,
}

impl Tunable {
    const fn number(range: Range) -> Self {
        Self {
            range,
            length: false,
            count: false,
        }
    }

    const fn length(range: Range) -> Self {
        Self {
            range,
            length: true,
            count: false,
        }
    }

    const fn count(range: Range) -> Self {
        Self {
            range,
            length: false,
            count: true,
        }
    }
}

/// How Judge_Side (Algorithm 3, line 4) picks a side.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum SidePolicy {
    /// The paper's rule: pass on the side of the line opposite the fuzzy center C.
    /// While C is within `hysteresis` (m) of the line the previous tick's side is kept.
    OppositeFuzzyCenter { hysteresis: f64 },
    /// Always this side.
    Fixed { side: Side },
}

/// How Algorithm 2 (Mid) finds x_left and x_right.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum MidMethod {
    /// Exact intersection of the segment with the margin region.
    Exact,
    /// The paper's scan with step `delta` (m), Eqs. 2-3.
    Stepping { delta: f64 },
}

/// Tunable parameters (Section 2's list: scale coefficient, feature-point count, ...).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerParams {
    /// Scale coefficient k of the homothety about O0 (Eq. 7). The paper uses 2
    /// on the obstacle itself; here it applies to the margin-inflated obstacle,
    /// which already carries the clearance, so a smaller k suffices.
    pub scale: f64,
    /// Degree n of every Bezier piece (the paper's Table 2 compares 3, 5, 7, 9).
    pub order: usize,
    /// Required clearance of the path's centre line (m).
    pub margin: f64,
    /// Smallest radius of curvature the robot can follow (m); reported against.
    pub min_radius: f64,
    pub side_policy: SidePolicy,
    pub mid: MidMethod,
    /// Rays through O0 for circles (Figure 2 uses 4, 60 degrees apart).
    pub circle_rays: usize,
    /// Longest leg of the control polygon (m); longer legs are subdivided so
    /// that each feature acts locally on the curve.
    pub leg: f64,
    /// Repair iterations before a plan is refused.
    pub max_repairs: usize,
    /// Largest scale coefficient a repair may reach.
    pub max_scale: f64,
    /// Factor by which a repair raises k.
    pub scale_step: f64,
    /// Tightness of the certified bound (m): the bound is within this of the true clearance.
    pub tolerance: f64,
}

impl Default for PlannerParams {
    fn default() -> Self {
        Self {
            scale: 1.3,
            order: 5,
            margin: 0.035,
            min_radius: 0.0,
            side_policy: SidePolicy::OppositeFuzzyCenter { hysteresis: 0.01 },
            mid: MidMethod::Exact,
            circle_rays: 4,
            leg: 0.1,
            max_repairs: 10,
            max_scale: 3.0,
            scale_step: 1.2,
            tolerance: 1e-4,
        }
    }
}

impl PlannerParams {
    pub const SCALE: Range = Range::at_least("scale", 1.0);
    pub const ORDER: Range = Range::between("order", 2.0, 12.0);
    pub const MARGIN: Range = Range::positive("margin");
    pub const MIN_RADIUS: Range = Range::at_least("min_radius", 0.0);
    pub const CIRCLE_RAYS: Range = Range::between("circle_rays", 3.0, 64.0);
    pub const LEG: Range = Range::positive("leg");
    pub const MAX_REPAIRS: Range = Range::between("max_repairs", 0.0, 100.0);
    /// Also at least `scale` ([`Self::validate`] checks that).
    pub const MAX_SCALE: Range = Range::at_least("max_scale", 1.0);
    pub const SCALE_STEP: Range = Range::above("scale_step", 1.0);
    pub const TOLERANCE: Range = Range::positive("tolerance");
    /// Step of the paper's stepping Mid (Eqs. 2-3).
    pub const MID_STEP: Range = Range::positive("mid_step");
    /// Judge_Side's hysteresis band around the line.
    pub const SIDE_HYSTERESIS: Range = Range::at_least("side_hysteresis", 0.0);

    /// The parameters a sweep may set by name, in the order trials list
    /// them: each with its range, and whether it is a length (written in
    /// the sweep's units) or a count.
    pub const TUNABLE: [Tunable; 10] = [
        Tunable::number(Self::SCALE),
        Tunable::count(Self::ORDER),
        Tunable::length(Self::MARGIN),
        Tunable::count(Self::CIRCLE_RAYS),
        Tunable::length(Self::LEG),
        Tunable::count(Self::MAX_REPAIRS),
        Tunable::number(Self::MAX_SCALE),
        Tunable::number(Self::SCALE_STEP),
        Tunable::length(Self::TOLERANCE),
        Tunable::length(Self::SIDE_HYSTERESIS),
    ];

    /// Set the tunable parameter `field` to `value` (SI), checked against its
    /// range (a count must be a whole number). `side_hysteresis` makes
    /// Judge_Side the paper's rule with that band.
    pub fn set(&mut self, field: &str, value: f64) -> Result<(), ParamError> {
        let tunable = Self::TUNABLE
            .iter()
            .find(|t| t.range.field == field)
            .ok_or_else(|| ParamError {
                field: "parameter",
                requirement: format!(
                    "`{field}` is not a tunable parameter: use one of {}",
                    Self::TUNABLE.map(|t| t.range.field).join(", ")
                ),
            })?;
        tunable.range.check(value)?;
        if tunable.count && value.fract() != 0.0 {
            return Err(ParamError {
                field: tunable.range.field,
                requirement: "must be a whole number".into(),
            });
        }
        match field {
            "scale" => self.scale = value,
            "order" => self.order = value as usize,
            "margin" => self.margin = value,
            "circle_rays" => self.circle_rays = value as usize,
            "leg" => self.leg = value,
            "max_repairs" => self.max_repairs = value as usize,
            "max_scale" => self.max_scale = value,
            "scale_step" => self.scale_step = value,
            "tolerance" => self.tolerance = value,
            _ => {
                self.side_policy = SidePolicy::OppositeFuzzyCenter { hysteresis: value };
            }
        }
        Ok(())
    }

    /// The tunable parameter `field`'s value (SI); `None` for another name,
    /// or `side_hysteresis` under a fixed side.
    pub fn get(&self, field: &str) -> Option<f64> {
        Some(match field {
            "scale" => self.scale,
            "order" => self.order as f64,
            "margin" => self.margin,
            "circle_rays" => self.circle_rays as f64,
            "leg" => self.leg,
            "max_repairs" => self.max_repairs as f64,
            "max_scale" => self.max_scale,
            "scale_step" => self.scale_step,
            "tolerance" => self.tolerance,
            "side_hysteresis" => match self.side_policy {
                SidePolicy::OppositeFuzzyCenter { hysteresis } => hysteresis,
                SidePolicy::Fixed { .. } => return None,
            },
            _ => return None,
        })
    }

    /// Check every field against its range.
    pub fn validate(&self) -> Result<(), ParamError> {
        let fields = [
            (Self::SCALE, self.scale),
            (Self::ORDER, self.order as f64),
            (Self::MARGIN, self.margin),
            (Self::MIN_RADIUS, self.min_radius),
            (Self::CIRCLE_RAYS, self.circle_rays as f64),
            (Self::LEG, self.leg),
            (Self::MAX_REPAIRS, self.max_repairs as f64),
            (Self::MAX_SCALE, self.max_scale),
            (Self::SCALE_STEP, self.scale_step),
            (Self::TOLERANCE, self.tolerance),
        ];
        for (range, value) in fields {
            range.check(value)?;
        }
        if self.max_scale < self.scale {
            return Err(ParamError {
                field: Self::MAX_SCALE.field,
                requirement: "must be at least `scale`".into(),
            });
        }
        if let MidMethod::Stepping { delta } = self.mid {
            Self::MID_STEP.check(delta)?;
        }
        if let SidePolicy::OppositeFuzzyCenter { hysteresis } = self.side_policy {
            Self::SIDE_HYSTERESIS.check(hysteresis)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_say_what_a_value_must_be_and_hold_their_ends() {
        let order = PlannerParams::ORDER;
        assert!(order.contains(2.0) && order.contains(12.0) && !order.contains(13.0));
        assert_eq!(order.requirement(), "must be between 2 and 12");
        let margin = PlannerParams::MARGIN;
        assert!(!margin.contains(0.0) && margin.contains(1e-9) && !margin.contains(f64::NAN));
        assert_eq!(margin.requirement(), "must be a positive number");
        let bias = crate::planner::BaselineParams::GOAL_BIAS;
        assert!(bias.contains(0.0) && !bias.contains(1.0));
        assert_eq!(bias.requirement(), "must be in [0, 1)");
    }

    #[test]
    fn every_tunable_parameter_is_set_by_its_name_and_checked() {
        for t in PlannerParams::TUNABLE {
            let mut p = PlannerParams::default();
            let value = if t.range.min_excluded {
                t.range.min + 1.0
            } else {
                t.range.min.max(1.0)
            };
            p.set(t.range.field, value).expect(t.range.field);
            assert_eq!(
                p.get(t.range.field),
                Some(value),
                "{} reads back",
                t.range.field
            );
            assert_ne!(
                p,
                PlannerParams::default(),
                "{} changed nothing",
                t.range.field
            );
            let below = t.range.min - 1.0;
            assert_eq!(
                p.set(t.range.field, below).map_err(|e| e.field),
                Err(t.range.field)
            );
        }
        let mut p = PlannerParams::default();
        assert_eq!(p.set("order", 4.5).map_err(|e| e.field), Err("order"));
        let e = p.set("k", 2.0).expect_err("unknown");
        assert!(
            e.requirement.contains("use one of scale, order, margin"),
            "{e}"
        );
    }

    #[test]
    fn validate_names_the_field_out_of_range() {
        assert_eq!(PlannerParams::default().validate(), Ok(()));
        let bad = PlannerParams {
            circle_rays: 2,
            ..PlannerParams::default()
        };
        let e = bad.validate().expect_err("two rays");
        assert_eq!(e.field, "circle_rays");
        assert_eq!(e.to_string(), "`circle_rays` must be between 3 and 64");
        let below = PlannerParams {
            scale: 2.5,
            max_scale: 2.0,
            ..PlannerParams::default()
        };
        assert_eq!(below.validate().map_err(|e| e.field), Err("max_scale"));
    }
}
