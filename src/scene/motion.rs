//! Motion laws: an obstacle's reference point and heading as expressions in t,
//! written as the paper prints them (Eqs. 29-33), e.g.
//! `x = "50 * (9*sin(π*t/200) + 5)"`. Parsed once at load by exmex; `π` or
//! `PI`, `sin`, `cos`, `tan`, `exp`, `ln`, `sqrt`, `abs`, `signum`, `floor`, `min`,
//! `max` and `^` are available (exmex's float operators).

use exmex::prelude::*;

/// One expression in the single variable `t` (seconds).
#[derive(Debug, Clone)]
pub struct Expression {
    text: String,
    /// `None` for an expression without `t` (a constant).
    expr: exmex::FlatEx<f64>,
    uses_t: bool,
}

impl Expression {
    /// Parse `text`; the error says what is wrong with it.
    pub fn parse(text: &str) -> Result<Self, String> {
        let expr = exmex::parse::<f64>(text)
            .map_err(|e| format!("cannot parse expression `{text}`: {e}"))?;
        let vars = expr.var_names().to_vec();
        if let Some(bad) = vars.iter().find(|v| v.as_str() != "t") {
            let hint = if bad == "pi" { " (write π or PI)" } else { "" };
            return Err(format!(
                "unknown variable `{bad}` in `{text}`: only `t` is allowed{hint}"
            ));
        }
        Ok(Self {
            text: text.to_string(),
            uses_t: !vars.is_empty(),
            expr,
        })
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// The value at time `t`; NaN when the expression is undefined there.
    pub fn eval(&self, t: f64) -> f64 {
        let r = if self.uses_t {
            self.expr.eval(&[t])
        } else {
            self.expr.eval(&[])
        };
        r.unwrap_or(f64::NAN)
    }
}

/// Reference point (x, y) and heading theta of an obstacle, in scene units
/// (theta in radians).
#[derive(Debug, Clone)]
pub struct MotionLaw {
    pub x: Expression,
    pub y: Expression,
    pub theta: Option<Expression>,
}

impl MotionLaw {
    /// (x, y, theta) at `t`, in scene units.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        (
            self.x.eval(t),
            self.y.eval(t),
            self.theta.as_ref().map_or(0.0, |e| e.eval(t)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_equation_29_evaluates() {
        let x = Expression::parse("50 * (9*sin(π*t/200) + 5)").unwrap();
        assert!((x.eval(100.0) - 700.0).abs() < 1e-9);
        let c = Expression::parse("2*PI").unwrap();
        assert!((c.eval(3.0) - std::f64::consts::TAU).abs() < 1e-12);
    }

    #[test]
    fn lowercase_pi_is_refused_with_a_hint() {
        let e = Expression::parse("sin(pi*t)").unwrap_err();
        assert!(e.contains("write π or PI"), "{e}");
    }
}
