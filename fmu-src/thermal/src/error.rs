//! Why a parameter set, an input, a step or a saved state was refused.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum ThermalError {
    /// a parameter or input is NaN or infinite
    NotFinite { name: &'static str, value: f64 },
    /// a parameter that must be > 0 is not
    NotPositive {
        name: &'static str,
        value: f64,
        unit: &'static str,
    },
    /// the latent heat is negative, J/kg
    NegativeLatentHeat(f64),
    /// two temperatures that must be ordered `lower < upper` are not, degC
    Unordered {
        lower: &'static str,
        lower_value: f64,
        upper: &'static str,
        upper_value: f64,
    },
    /// the finish fraction p must lie strictly between 0 and 1
    FinishFraction(f64),
    /// a communication step that is negative or not finite, s
    BadStep(f64),
    /// a step longer than the wire takes in one call (`max`, see `WireThermal::max_step`), s
    StepTooLong { h: f64, max: f64 },
    /// a saved state of the wrong length, bytes
    StateLength { expected: usize, got: usize },
    /// a saved state that does not start with this crate's tag
    StateTag,
    /// a saved state written by an unknown format version
    StateVersion(u32),
    /// a saved state with an impossible value
    StateValue { name: &'static str, value: f64 },
}

impl fmt::Display for ThermalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ThermalError::NotFinite { name, value } => {
                write!(f, "{name} must be finite, got {value}")
            }
            ThermalError::NotPositive { name, value, unit } => {
                write!(f, "{name} must be > 0 {unit}, got {value}")
            }
            ThermalError::NegativeLatentHeat(v) => {
                write!(f, "latent heat must be >= 0 J/kg, got {v}")
            }
            ThermalError::Unordered {
                lower,
                lower_value,
                upper,
                upper_value,
            } => write!(
                f,
                "{lower} ({lower_value} degC) must be below {upper} ({upper_value} degC)"
            ),
            ThermalError::FinishFraction(p) => {
                write!(f, "finish fraction must lie in (0, 1), got {p}")
            }
            ThermalError::BadStep(h) => {
                write!(f, "communication step must be finite and >= 0 s, got {h}")
            }
            ThermalError::StepTooLong { h, max } => write!(
                f,
                "step h = {h} s is longer than the largest step the wire takes in one call, {max} s ({:e} substeps of at most {} s)",
                crate::wire::MAX_SUBSTEPS,
                max / crate::wire::MAX_SUBSTEPS
            ),
            ThermalError::StateLength { expected, got } => write!(
                f,
                "saved wire state must be {expected} bytes, got {got} ({})",
                if got < expected {
                    "truncated"
                } else {
                    "trailing bytes"
                }
            ),
            ThermalError::StateTag => write!(f, "bytes are not a saved sma-thermal state"),
            ThermalError::StateVersion(v) => {
                write!(f, "saved wire state has unsupported version {v}")
            }
            ThermalError::StateValue { name, value } => {
                write!(f, "saved wire state has an invalid {name}: {value}")
            }
        }
    }
}

impl std::error::Error for ThermalError {}
