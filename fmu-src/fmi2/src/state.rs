//! The Co-Simulation state machine of FMI 2.0.5 §4.2.4: the states, which function may be
//! called in which state (one bit mask per table row), and which variables may be set in a
//! state (conditions 1, 3 and 6 of the table).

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

const I: u16 = State::Instantiated.bit();
const N: u16 = State::InitializationMode.bit();
const C: u16 = State::StepComplete.bit();
const P: u16 = State::StepInProgress.bit();
const F: u16 = State::StepFailed.bit();
const X: u16 = State::StepCanceled.bit();
const T: u16 = State::Terminated.bit();
const E: u16 = State::Error.bit();

/// Every function of the FMI 2.0 CS API that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Func {
    pub const fn name(self) -> &'static str {
        match self {
            Func::SetDebugLogging => "fmi2SetDebugLogging",
            Func::SetupExperiment => "fmi2SetupExperiment",
            Func::EnterInitializationMode => "fmi2EnterInitializationMode",
            Func::ExitInitializationMode => "fmi2ExitInitializationMode",
            Func::Terminate => "fmi2Terminate",
            Func::Reset => "fmi2Reset",
            Func::GetReal => "fmi2GetReal",
            Func::GetInteger => "fmi2GetInteger",
            Func::GetBoolean => "fmi2GetBoolean",
            Func::GetString => "fmi2GetString",
            Func::SetReal => "fmi2SetReal",
            Func::SetInteger => "fmi2SetInteger",
            Func::SetBoolean => "fmi2SetBoolean",
            Func::SetString => "fmi2SetString",
            Func::GetFMUstate => "fmi2GetFMUstate",
            Func::SetFMUstate => "fmi2SetFMUstate",
            Func::FreeFMUstate => "fmi2FreeFMUstate",
            Func::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Func::SerializeFMUstate => "fmi2SerializeFMUstate",
            Func::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Func::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Func::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Func::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Func::DoStep => "fmi2DoStep",
            Func::CancelStep => "fmi2CancelStep",
            Func::GetStatus => "fmi2GetStatus",
            Func::GetRealStatus => "fmi2GetRealStatus",
            Func::GetIntegerStatus => "fmi2GetIntegerStatus",
            Func::GetBooleanStatus => "fmi2GetBooleanStatus",
            Func::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which the spec's table allows the call. The numbered conditions of the
    /// table (which variables) are checked per variable by [`check_settable`].
    pub const fn allowed(self) -> u16 {
        match self {
            Func::SetDebugLogging => I | N | C | P | F | X | T | E,
            Func::SetupExperiment | Func::EnterInitializationMode => I,
            Func::ExitInitializationMode => N,
            Func::Terminate => C | F,
            Func::Reset
            | Func::GetFMUstate
            | Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => I | N | C | F | X | T | E,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => {
                N | C | F | X | T | E
            }
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => I | N | C,
            Func::DoStep => C,
            Func::GetStatus
            | Func::GetRealStatus
            | Func::GetIntegerStatus
            | Func::GetBooleanStatus
            | Func::GetStringStatus => C | P | F | T,
            // Unsupported capabilities answer "not supported" in every state but fatal, which
            // says more than "illegal call sequence" would (CancelStep's own row, P, is never
            // reached).
            Func::GetDirectionalDerivative
            | Func::SetRealInputDerivatives
            | Func::GetRealOutputDerivatives
            | Func::CancelStep => I | N | C | P | F | X | T | E,
        }
    }

    pub const fn allowed_in(self, state: State) -> bool {
        self.allowed() & state.bit() != 0
    }
}

/// The states a function's row allows, for the "illegal call sequence" message.
pub fn allowed_names(func: Func) -> impl Iterator<Item = &'static str> {
    const ALL: [State; 8] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
    ];
    ALL.into_iter()
        .filter(move |s| func.allowed_in(*s))
        .map(State::name)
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
    fn masks_follow_the_spec_table() {
        assert!(Func::DoStep.allowed_in(State::StepComplete));
        assert!(!Func::DoStep.allowed_in(State::Instantiated));
        assert!(!Func::GetReal.allowed_in(State::Instantiated));
        assert!(Func::GetReal.allowed_in(State::Error));
        assert!(!Func::Terminate.allowed_in(State::Error));
        assert!(Func::Terminate.allowed_in(State::StepFailed));
        assert!(!Func::SetReal.allowed_in(State::Terminated));
        assert!(Func::Reset.allowed_in(State::Error));
        assert!(!Func::Reset.allowed_in(State::StepInProgress));
        for f in [
            Func::Reset,
            Func::GetReal,
            Func::SetDebugLogging,
            Func::CancelStep,
        ] {
            assert!(
                !f.allowed_in(State::Fatal),
                "{f:?} must be refused in fatal"
            );
        }
    }

    #[test]
    fn state_codes_round_trip() {
        for code in 1..=9 {
            assert_eq!(State::from_code(code).map(State::code), Some(code));
        }
        assert_eq!(State::from_code(0), None);
        assert_eq!(State::from_code(10), None);
    }
}
