//! Swept parameters and fixed constants, with validation.

use crate::ModelError;
use serde::{Deserialize, Serialize};

/// The constants the paper keeps fixed (Sect. "A schematic of the experimental setup").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Constants {
    /// Elastic constant of the tape, `k` (N/m).
    pub k: f64,
    /// Radius of the roll, `R` (m).
    pub r: f64,
    /// Distance from the roll axis `O` to the motor `O'`, `l` (m).
    pub l: f64,
}

impl Default for Constants {
    /// The paper's values: k = 1000 N/m, R = 0.1 m, l = 1 m.
    fn default() -> Self {
        Self {
            k: 1000.0,
            r: 0.1,
            l: 1.0,
        }
    }
}

const POSITIVE: &str = "must be finite and > 0";

fn positive(name: &'static str, value: f64) -> Result<(), ModelError> {
    // `!(value > 0.0)` rather than `value <= 0.0` so that NaN is rejected too.
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::InvalidParameter {
            name,
            value,
            reason: POSITIVE,
        })
    }
}

impl Constants {
    /// Checks that every constant is finite and positive and that `R < l`: with `R >= l` the
    /// motor would sit inside the roll and the peeled length `L` could vanish.
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("stiffness k", self.k)?;
        positive("roll radius R", self.r)?;
        positive("distance l", self.l)?;
        if self.r < self.l {
            Ok(())
        } else {
            Err(ModelError::InvalidParameter {
                name: "roll radius R",
                value: self.r,
                reason: "must be smaller than the distance l from the roll axis to the motor",
            })
        }
    }
}

/// One point of the paper's parameter space: the swept `(I, m, V)` and the constants.
///
/// The fields are public for convenience (and for serde); [`Params::new`],
/// [`Params::with_constants`] and the model constructors all validate, so a hand-built or
/// deserialized value that is out of range is caught before it reaches the equations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Moment of inertia of the roll, `I` (kg m²).
    pub inertia: f64,
    /// Mass of the stretched part of the tape, `m` (kg).
    pub mass: f64,
    /// Pull velocity, `V` (m/s).
    pub velocity: f64,
    /// `k`, `R`, `l`.
    pub constants: Constants,
}

impl Params {
    /// Parameters with the paper's constants ([`Constants::default`]).
    pub fn new(inertia: f64, mass: f64, velocity: f64) -> Result<Self, ModelError> {
        Self::with_constants(inertia, mass, velocity, Constants::default())
    }

    /// Parameters with explicit constants.
    pub fn with_constants(
        inertia: f64,
        mass: f64,
        velocity: f64,
        constants: Constants,
    ) -> Result<Self, ModelError> {
        let params = Self {
            inertia,
            mass,
            velocity,
            constants,
        };
        params.validate()?;
        Ok(params)
    }

    /// Checks every value (see [`Constants::validate`] for the constants).
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("inertia I", self.inertia)?;
        positive("mass m", self.mass)?;
        positive("velocity V", self.velocity)?;
        self.constants.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers() {
        // De & Ananthakrishna (2005): k = 1000 N/m, R = 0.1 m, l = 1 m.
        let c = Constants::default();
        assert_eq!((c.k, c.r, c.l), (1000.0, 0.1, 1.0));
        assert!(c.validate().is_ok());
    }

    #[test]
    fn message_names_parameter_and_value() {
        let err = Params::new(-1.0, 0.1, 1.0).unwrap_err();
        assert_eq!(
            err.to_string(),
            "invalid inertia I = -1: must be finite and > 0"
        );
    }
}
