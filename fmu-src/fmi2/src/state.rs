//! The Co-Simulation state machine of FMI 2.0.5 §4.2.4: which function may be called in
//! which state (one bit mask per table row). The states themselves and the per-state
//! settability of variables are the core's (`fmi_core::state`), re-exported here.

pub use fmi_core::state::{State, check_settable};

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
}
