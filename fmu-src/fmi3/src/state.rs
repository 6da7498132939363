//! The FMI 3.0 Co-Simulation state machine (FMI 3.0.1 §4.2, without Event Mode:
//! `hasEventMode="false"`), as one bit mask per function.
//!
//! The skin keeps no state of its own: an instance's FMI 3.0 state is read off the core's
//! ([`State::of`]), so the two cannot disagree, and a restored FMU state restores both.
//! The core's state moves only through the core's methods, which the skin calls as the
//! FMI 3.0 state machine says; the core's per-state settability rules apply unchanged.

/// Life-cycle state of one FMI 3.0 instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
    /// after a call answered fmi3Error: only reads (for debugging), Reset and FreeInstance
    Error,
    /// after fmi3Fatal (a panic): nothing but FreeInstance
    Fatal,
}

impl State {
    /// The FMI 3.0 state of a core in state `core`. FMI 3.0 Co-Simulation has no stepFailed:
    /// the core is there only after a step whose model asked to end the simulation
    /// (`terminateSimulation = true`), and the instance is then still in Step Mode, where
    /// fmi3DoStep refuses to go on (`ffi::do_step`). The core never enters stepInProgress or
    /// stepCanceled (no asynchronous steps).
    pub const fn of(core: fmi_core::state::State) -> State {
        use fmi_core::state::State as Core;
        match core {
            Core::Instantiated => State::Instantiated,
            Core::InitializationMode => State::InitializationMode,
            Core::StepComplete | Core::StepFailed | Core::StepInProgress | Core::StepCanceled => {
                State::StepMode
            }
            Core::Terminated => State::Terminated,
            Core::Error => State::Error,
            Core::Fatal => State::Fatal,
        }
    }

    pub const fn bit(self) -> u8 {
        1 << self as u8
    }

    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepMode => "StepMode",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    const ALL: [State; 5] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepMode,
        State::Terminated,
        State::Error,
    ];
}

const I: u8 = State::Instantiated.bit();
const N: u8 = State::InitializationMode.bit();
const S: u8 = State::StepMode.bit();
const T: u8 = State::Terminated.bit();
const E: u8 = State::Error.bit();

/// Which states a function may be called in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Allowed(u8);

impl Allowed {
    pub const SET_DEBUG_LOGGING: Allowed = Allowed(I | N | S | T | E);
    pub const ENTER_INITIALIZATION_MODE: Allowed = Allowed(I);
    pub const EXIT_INITIALIZATION_MODE: Allowed = Allowed(N);
    pub const TERMINATE: Allowed = Allowed(S);
    pub const RESET: Allowed = Allowed(I | N | S | T | E);
    /// `fmi3Get*`: in Error "for debugging"; the values are those of the last good call
    pub const GET: Allowed = Allowed(N | S | T | E);
    /// `fmi3Set*`: which variables in which state is the core's `check_settable`
    pub const SET: Allowed = Allowed(I | N | S);
    pub const DO_STEP: Allowed = Allowed(S);
    /// the six FMU-state functions: as in FMI 2.0, everywhere but Fatal (a state may be
    /// restored out of Error)
    pub const FMU_STATE: Allowed = Allowed(I | N | S | T | E);
    /// capabilities the FMU does not have: "not supported" says more than "illegal call
    /// sequence", so they answer that in every state but Fatal
    pub const UNSUPPORTED: Allowed = Allowed(I | N | S | T | E);

    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }

    /// The names of the states allowed, for the "illegal call sequence" message.
    pub fn names(self) -> Vec<&'static str> {
        State::ALL
            .into_iter()
            .filter(|s| self.contains(*s))
            .map(State::name)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_follow_the_fmi3_cs_state_machine() {
        assert!(Allowed::DO_STEP.contains(State::StepMode));
        assert!(!Allowed::DO_STEP.contains(State::InitializationMode));
        assert!(!Allowed::GET.contains(State::Instantiated));
        assert!(Allowed::GET.contains(State::Error));
        assert!(Allowed::SET.contains(State::Instantiated));
        assert!(!Allowed::SET.contains(State::Terminated));
        assert!(!Allowed::TERMINATE.contains(State::Error));
        assert!(Allowed::RESET.contains(State::Error));
        for a in [
            Allowed::SET_DEBUG_LOGGING,
            Allowed::RESET,
            Allowed::GET,
            Allowed::UNSUPPORTED,
        ] {
            assert!(!a.contains(State::Fatal), "{a:?} must be refused in Fatal");
        }
        assert_eq!(Allowed::DO_STEP.names(), ["StepMode"]);
        assert!(Allowed::FMU_STATE.contains(State::Error));
        assert!(!Allowed::FMU_STATE.contains(State::Fatal));
    }

    #[test]
    fn every_core_state_has_its_fmi3_state() {
        use fmi_core::state::State as Core;
        for code in 1..=9 {
            let core = Core::from_code(code).unwrap();
            let skin = State::of(core);
            let expected = match core.name() {
                "instantiated" => "Instantiated",
                "initializationMode" => "InitializationMode",
                "terminated" => "Terminated",
                "error" => "Error",
                "fatal" => "Fatal",
                _ => "StepMode",
            };
            assert_eq!(skin.name(), expected, "{core:?}");
        }
    }
}
