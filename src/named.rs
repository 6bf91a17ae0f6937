//! Choices people name on the command line, in scene files and in reports
//! (planners, stress families, adoption and prediction modes): each lists
//! its choices and names them once; parsing a name is written here, once.

/// A closed set of choices, each with one name.
pub trait Named: Copy + 'static {
    /// What a choice is, for messages ("planner", "family").
    const WHAT: &'static str;
    /// Every choice, in the order messages and reports list them.
    const CHOICES: &'static [Self];

    fn name(self) -> &'static str;

    /// The choice of that name, or a message listing the names.
    fn parse(s: &str) -> Result<Self, String> {
        Self::CHOICES
            .iter()
            .copied()
            .find(|c| c.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::CHOICES.iter().map(|c| c.name()).collect();
                format!(
                    "unknown {} `{s}`: use one of {}",
                    Self::WHAT,
                    names.join(", ")
                )
            })
    }
}

/// `FromStr` through [`Named::parse`], for clap and for scene files.
#[macro_export]
macro_rules! from_str_by_name {
    ($t:ty) => {
        impl std::str::FromStr for $t {
            type Err = String;

            fn from_str(s: &str) -> Result<Self, String> {
                <$t as $crate::named::Named>::parse(s)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::Named;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Mode {
        Fast,
        Careful,
    }

    impl Named for Mode {
        const WHAT: &'static str = "mode";
        const CHOICES: &'static [Self] = &[Mode::Fast, Mode::Careful];

        fn name(self) -> &'static str {
            match self {
                Mode::Fast => "fast",
                Mode::Careful => "careful",
            }
        }
    }

    crate::from_str_by_name!(Mode);

    #[test]
    fn every_choice_parses_from_its_name_and_an_unknown_name_lists_them() {
        for m in Mode::CHOICES {
            assert_eq!(m.name().parse::<Mode>(), Ok(*m));
        }
        assert_eq!(
            "slow".parse::<Mode>(),
            Err("unknown mode `slow`: use one of fast, careful".into())
        );
    }
}
