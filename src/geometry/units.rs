//! The length units a scene is written in. Everything inside is SI; a
//! scene may declare millimetres, converted once at load, and messages
//! speak the scene's units through [`Units::length`] and [`Units::speed`].

/// The unit lengths are written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub enum Units {
    #[serde(rename = "mm")]
    Millimetres,
    /// SI, the default where no scene says otherwise.
    #[default]
    #[serde(rename = "m")]
    Metres,
}

impl Units {
    /// Metres per scene unit.
    pub fn to_si(self) -> f64 {
        match self {
            Units::Millimetres => 1e-3,
            Units::Metres => 1.0,
        }
    }

    /// Scene units per metre.
    pub fn from_si(self) -> f64 {
        1.0 / self.to_si()
    }

    /// The units of a symbol ("mm" or "m").
    pub fn parse(symbol: &str) -> Option<Units> {
        [Units::Millimetres, Units::Metres]
            .into_iter()
            .find(|u| u.symbol() == symbol)
    }

    pub fn symbol(self) -> &'static str {
        match self {
            Units::Millimetres => "mm",
            Units::Metres => "m",
        }
    }

    /// Decimals that print a length in these units to a tenth of a millimetre.
    pub fn decimals(self) -> usize {
        match self {
            Units::Millimetres => 1,
            Units::Metres => 4,
        }
    }

    /// A length (m) in these units with its symbol, to a tenth of a
    /// millimetre: "12.3 mm", "0.0123 m".
    pub fn length(self, metres: f64) -> String {
        format!(
            "{:.*} {}",
            self.decimals(),
            metres * self.from_si(),
            self.symbol()
        )
    }

    /// A speed (m/s) in these units per second: "40 mm/s", "0.040 m/s".
    pub fn speed(self, metres_per_second: f64) -> String {
        match self {
            Units::Millimetres => format!("{:.0} mm/s", metres_per_second * 1e3),
            Units::Metres => format!("{metres_per_second:.3} m/s"),
        }
    }
}
