//! The core's life-cycle states (FMI 2.0.5 §4.2.4's, which the FMI 3.0 skin maps onto its
//! own) and which variables may be set in a state (conditions 1, 3 and 6 of the table).
//! Which function may be called in which state is each skin's table (`fmi2::state::Func`,
//! `fmi3::state::Allowed`).

use crate::check::effective_initial;
use crate::decl::{Causality, Initial, Variability, Variable};

/// Life-cycle state of one instance. (The spec's "start/end" is the absence of an instance.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    /// never entered: `fmi2DoStep` is synchronous and never answers `fmi2Pending`
    StepInProgress,
    /// after `fmi2DoStep` answered `fmi2Discard` (a model's `StepOutcome::Discard` or
    /// `Terminate`): reads, status queries, FMU-state restore, Terminate, Reset
    StepFailed,
    /// never entered: there is no asynchronous step to cancel
    StepCanceled,
    Terminated,
    /// after any call answered `fmi2Error`: only debugging reads, FMU-state restore, Reset
    /// and FreeInstance remain
    Error,
    /// after `fmi2Fatal` (a panic): nothing but FreeInstance
    Fatal,
}

impl State {
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }

    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }

    /// Stable numbers for FMU-state snapshots (independent of the enum's order).
    pub const fn code(self) -> u32 {
        match self {
            State::Instantiated => 1,
            State::InitializationMode => 2,
            State::StepComplete => 3,
            State::StepInProgress => 4,
            State::StepFailed => 5,
            State::StepCanceled => 6,
            State::Terminated => 7,
            State::Error => 8,
            State::Fatal => 9,
        }
    }

    pub const fn from_code(code: u32) -> Option<State> {
        Some(match code {
            1 => State::Instantiated,
            2 => State::InitializationMode,
            3 => State::StepComplete,
            4 => State::StepInProgress,
            5 => State::StepFailed,
            6 => State::StepCanceled,
            7 => State::Terminated,
            8 => State::Error,
            9 => State::Fatal,
            _ => return None,
        })
    }

    /// Whether the model object exists in this state (it is built when initialization mode is
    /// left, or lazily by a read in initialization mode).
    pub const fn has_model(self) -> bool {
        matches!(
            self,
            State::StepComplete
                | State::StepInProgress
                | State::StepFailed
                | State::StepCanceled
                | State::Terminated
        )
    }
}

/// Whether `var` may be set in `state` (spec 2.2.7 `causality`/`variability`/`initial`, and
/// conditions 1, 3, 6 of the §4.2.4 table). `Err` says why not.
pub fn check_settable(var: &Variable, state: State) -> Result<(), &'static str> {
    if var.variability == Variability::Constant {
        return Err("constants can never be set");
    }
    if var.causality == Causality::Independent {
        return Err("the independent variable can never be set");
    }
    let input = var.causality == Causality::Input;
    let initial = effective_initial(var);
    match state {
        // Condition 1 allows exact/approx variables; inputs (which have no `initial`) are
        // accepted too, because fmpy sets the inputs of `start_values` before
        // fmi2EnterInitializationMode (it treats inputs as initial="exact").
        State::Instantiated => {
            if input || matches!(initial, Some(Initial::Exact | Initial::Approx)) {
                Ok(())
            } else {
                Err(
                    "before initialization only inputs and variables with initial=\"exact\" or \"approx\" can be set",
                )
            }
        }
        // Condition 3.
        State::InitializationMode => {
            if input || initial == Some(Initial::Exact) {
                Ok(())
            } else {
                Err(
                    "in initialization mode only inputs and variables with initial=\"exact\" can be set",
                )
            }
        }
        // Condition 6.
        State::StepComplete => {
            let tunable_parameter =
                var.causality == Causality::Parameter && var.variability == Variability::Tunable;
            if input || tunable_parameter {
                Ok(())
            } else {
                Err("at a communication point only inputs and tunable parameters can be set")
            }
        }
        _ => Err("no variable can be set in this state"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_codes_round_trip() {
        for code in 1..=9 {
            assert_eq!(State::from_code(code).map(State::code), Some(code));
        }
        assert_eq!(State::from_code(0), None);
        assert_eq!(State::from_code(10), None);
    }
}
