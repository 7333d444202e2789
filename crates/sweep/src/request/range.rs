//! A setting out of its range, named by the library's name for it, and the checks that
//! find one.

/// The range a setting must lie in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// Finite and `> 0`.
    Positive,
    /// Finite and `>= 0`.
    NonNegative,
    /// Finite and `> -1`: a relative raise that keeps a positive quantity positive.
    AboveMinusOne,
    /// Below the value of another setting, named and given.
    Below { name: &'static str, limit: f64 },
    /// A count of at least 1.
    AtLeastOne,
}

/// A setting out of its range. `name` is the setting's name in the library (`t_end`,
/// `rtol`, `threads`); [`RangeError::message`] lets a front end name it in its own words
/// (the command line's `--t-end`).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{}", self.message(|n| n.to_string()))]
pub struct RangeError {
    pub name: &'static str,
    pub value: f64,
    pub bound: Bound,
}

impl RangeError {
    /// The message, with each setting named by `name` (applied to the library's names).
    pub fn message(&self, name: impl Fn(&str) -> String) -> String {
        let (n, v) = (name(self.name), self.value);
        match self.bound {
            Bound::Positive => format!("{n} must be finite and > 0, got {v}"),
            Bound::NonNegative => format!("{n} must be finite and >= 0, got {v}"),
            Bound::AboveMinusOne => format!("{n} must be finite and > -1, got {v}"),
            Bound::Below { name: m, limit } => {
                format!("{n} ({v}) must be below {} ({limit})", name(m))
            }
            Bound::AtLeastOne => format!("{n} must be at least 1"),
        }
    }
}

/// `v`, if finite and positive.
pub fn positive(name: &'static str, v: f64) -> Result<f64, RangeError> {
    check(name, v, Bound::Positive, v.is_finite() && v > 0.0)
}

/// `v`, if finite and not negative.
pub fn non_negative(name: &'static str, v: f64) -> Result<f64, RangeError> {
    check(name, v, Bound::NonNegative, v.is_finite() && v >= 0.0)
}

/// `p`, the relative raise of `v` at the fixed point that starts a run (`perturb`), if the
/// start keeps `v > 0`.
pub fn perturbation(p: f64) -> Result<f64, RangeError> {
    check(
        "perturb",
        p,
        Bound::AboveMinusOne,
        p.is_finite() && p > -1.0,
    )
}

fn check(name: &'static str, value: f64, bound: Bound, ok: bool) -> Result<f64, RangeError> {
    if ok {
        Ok(value)
    } else {
        Err(RangeError { name, value, bound })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_setting_as_asked() {
        let e = positive("t_end", -1.0).unwrap_err();
        assert_eq!(e.to_string(), "t_end must be finite and > 0, got -1");
        let flag = |n: &str| format!("--{}", n.replace('_', "-"));
        assert_eq!(e.message(flag), "--t-end must be finite and > 0, got -1");
        let below = RangeError {
            name: "transient",
            value: 2.0,
            bound: Bound::Below {
                name: "t_end",
                limit: 1.0,
            },
        };
        assert_eq!(
            below.message(flag),
            "--transient (2) must be below --t-end (1)"
        );
        assert!(non_negative("atol", 0.0).is_ok());
        assert!(non_negative("atol", f64::NAN).is_err());
        assert_eq!(
            perturbation(-2.0).unwrap_err().to_string(),
            "perturb must be finite and > -1, got -2"
        );
    }
}
