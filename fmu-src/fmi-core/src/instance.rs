//! One FMU instance in safe Rust: life cycle, checked variable access, stepping. Each skin's
//! C boundary turns pointers into slices, checks the call against its state table, and
//! calls these methods; every `Err` here becomes a logged Error (or Discard) status.

use std::path::{Path, PathBuf};

use crate::decl::{Causality, VarType, Variable};
use crate::fmu_state::FmuStates;
use crate::log::{LogSink, LogSinkExt, Status};
use crate::model::{Model, StepOutcome, Variables};
use crate::state::{State, check_settable};

/// Why a call did not succeed; the layer logs `message` prefixed with the function name.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// `Discard` or `Error`
    pub status: Status,
    pub message: String,
    /// an `Error` that changed nothing, so the instance keeps its life-cycle state instead of
    /// entering `error` (a calculated value read in initialization mode while the values set
    /// so far clash: the master is still setting them)
    pub keeps_state: bool,
}

impl Failure {
    pub fn error(message: impl Into<String>) -> Failure {
        Failure {
            status: Status::Error,
            message: message.into(),
            keeps_state: false,
        }
    }
    pub fn discard(message: impl Into<String>) -> Failure {
        Failure {
            status: Status::Discard,
            message: message.into(),
            keeps_state: false,
        }
    }
    /// An `Error` after which the instance stays in its state (see [`Failure::keeps_state`]).
    pub fn refused(message: impl Into<String>) -> Failure {
        Failure {
            keeps_state: true,
            ..Failure::error(message)
        }
    }
}

pub type Answer<T = ()> = Result<T, Failure>;

/// A call that succeeded: `fmi2OK`, or `fmi2Warning` with a message to log.
#[derive(Debug, Clone, PartialEq)]
pub enum Success {
    Ok,
    Warning(String),
}

impl From<()> for Success {
    fn from(_: ()) -> Success {
        Success::Ok
    }
}

/// Communication points are compared with a relative tolerance: fmpy computes
/// `tc = t0 + n·dt` and SSP masters accumulate `tc += h`, so the next `tc` differs from our
/// `tc + h` by a few ULPs, and an exact comparison would reject correct masters.
pub fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Value references below this are looked up in a table indexed by vr (2 bytes per vr, so at
/// most 8 KiB per instance); a declaration with a larger one falls back to binary search.
const DENSE_VR_LIMIT: u32 = 4096;

/// Where each value reference's variable sits in a model's TABLE. Every fmi2Set* looks each
/// value reference up, so this is on a master's per-step path: the dense form is one bounds
/// check and one load, against ~5 dependent compare-and-branch rounds of a binary search
/// over SmaFinger's 32 variables (measured with the SmaFinger bench's `--callgrind` mode).
#[derive(Debug)]
enum VrIndex {
    /// TABLE index by vr, `u16::MAX` where no variable has that vr
    Dense(Box<[u16]>),
    /// `(vr, TABLE index)` sorted by vr
    Sorted(Box<[(u32, usize)]>),
}

impl VrIndex {
    fn new(table: &[Variable]) -> VrIndex {
        let max_vr = table.iter().map(|v| v.vr).max();
        match max_vr {
            Some(max) if max < DENSE_VR_LIMIT && table.len() < usize::from(u16::MAX) => {
                let mut dense = vec![u16::MAX; max as usize + 1].into_boxed_slice();
                for (i, v) in table.iter().enumerate() {
                    // i < u16::MAX (checked above)
                    dense[v.vr as usize] = i as u16;
                }
                VrIndex::Dense(dense)
            }
            _ => {
                let mut sorted: Vec<(u32, usize)> =
                    table.iter().enumerate().map(|(i, v)| (v.vr, i)).collect();
                sorted.sort_unstable();
                VrIndex::Sorted(sorted.into_boxed_slice())
            }
        }
    }

    /// The TABLE index of `vr`'s variable.
    #[inline]
    fn find(&self, vr: u32) -> Option<usize> {
        match self {
            VrIndex::Dense(dense) => match dense.get(vr as usize) {
                Some(&i) if i != u16::MAX => Some(usize::from(i)),
                _ => None,
            },
            VrIndex::Sorted(sorted) => {
                let i = sorted.binary_search_by_key(&vr, |e| e.0).ok()?;
                Some(sorted[i].1)
            }
        }
    }
}

/// One FMU instance.
pub struct Instance<M: Model> {
    pub(crate) state: State,
    pub(crate) vars: M::Vars,
    /// built by `fmi2ExitInitializationMode` (or by a read in initialization mode)
    pub(crate) model: Option<M>,
    /// inputs/parameters changed since `model` was built in initialization mode
    pub(crate) dirty: bool,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    /// the current communication point: the next `fmi2DoStep` must start here
    pub(crate) time: f64,
    pub(crate) last_successful_time: f64,
    /// the last step ended in [`StepOutcome::Terminate`] (answered by
    /// `fmi2GetBooleanStatus(fmi2Terminated)`); cleared when the state changes otherwise
    pub(crate) terminate_requested: bool,
    /// where each value reference's variable sits in TABLE
    index: VrIndex,
    resource_dir: Option<PathBuf>,
    pub(crate) fmu_states: FmuStates,
}

impl<M: Model> Instance<M> {
    /// A fresh instance in state `instantiated`, with every variable at its start value.
    /// Fails if the declaration is inconsistent (which `export_fmu!` already rules out at
    /// compile time).
    pub fn new(resource_location: Option<&str>, log: &dyn LogSink) -> Result<Instance<M>, String> {
        crate::check::check_model::<M>()?;
        let index = VrIndex::new(<M::Vars as Variables>::TABLE);
        let resource_dir = match resource_location.map(crate::uri::resource_dir) {
            None => None,
            Some(Ok(dir)) => dir,
            // Not fatal: none of the models needs resources to run.
            Some(Err(why)) => {
                log.warning(|| format!("fmi2Instantiate: {why}; continuing without resources"));
                None
            }
        };
        log.event(|| match &resource_dir {
            Some(dir) => format!("instantiated; resources in {}", dir.display()),
            None => "instantiated; no resource location".to_string(),
        });
        Ok(Instance {
            state: State::Instantiated,
            vars: M::Vars::start(),
            model: None,
            dirty: true,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            terminate_requested: false,
            index,
            resource_dir,
            fmu_states: FmuStates::default(),
        })
    }

    pub fn state(&self) -> State {
        self.state
    }

    pub fn vars(&self) -> &M::Vars {
        &self.vars
    }

    /// The directory `fmuResourceLocation` named, if any.
    pub fn resource_dir(&self) -> Option<&Path> {
        self.resource_dir.as_deref()
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    fn variable(&self, vr: u32) -> Option<&'static Variable> {
        <M::Vars as Variables>::TABLE.get(self.index.find(vr)?)
    }

    /// Why `vr` cannot be read or written as a `K`.
    fn not_a<K: Kind>(&self, vr: u32) -> Failure {
        match self.variable(vr) {
            Some(v) => Failure::error(format!(
                "value reference {vr} is `{}`, a {}, not a {}",
                v.name,
                type_name(&v.ty),
                K::NAME
            )),
            None => Failure::error(format!("unknown value reference {vr}")),
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Answer {
        if !start.is_finite() {
            return Err(Failure::error(format!("startTime = {start} is not finite")));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(Failure::error(format!(
                "stopTime = {stop} must be finite and not before startTime = {start}"
            )));
        }
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.last_successful_time = start;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Answer {
        self.state = State::InitializationMode;
        self.dirty = true;
        Ok(())
    }

    /// Builds the model from the current values unless it is up to date.
    fn build_model(&mut self) -> Answer {
        if self.model.is_none() || self.dirty {
            let model = M::initialize(&mut self.vars, self.start_time).map_err(|why| {
                Failure::error(format!("the model rejected its initial values: {why}"))
            })?;
            self.model = Some(model);
            self.dirty = false;
        }
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self, log: &dyn LogSink) -> Answer {
        self.build_model()?;
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        self.state = State::StepComplete;
        log.event(|| format!("initialized at t = {}", self.start_time));
        Ok(())
    }

    pub fn terminate(&mut self, log: &dyn LogSink) -> Answer {
        self.state = State::Terminated;
        log.event(|| format!("terminated at t = {}", self.time));
        Ok(())
    }

    /// Back to `instantiated` with every start value; FMU states stay valid.
    pub fn reset(&mut self, log: &dyn LogSink) -> Answer {
        self.vars = M::Vars::start();
        self.model = None;
        self.dirty = true;
        self.start_time = 0.0;
        self.stop_time = None;
        self.time = 0.0;
        self.last_successful_time = 0.0;
        self.terminate_requested = false;
        self.state = State::Instantiated;
        log.event(|| "reset to the start values".to_string());
        Ok(())
    }

    /// `fmi2Get{Real,Integer,Boolean}`: `out[i]` = value of `vrs[i]` (same length).
    ///
    /// In initialization mode parameters and inputs are returned as set; a calculated value
    /// (an output, a calculated parameter, a local) needs the model built from the values set
    /// so far. If they clash (the master set `T_max` before lowering `T_min`), the read is
    /// refused with the model's message, but the instance stays in initialization mode so
    /// the master can finish setting them.
    pub fn get<K: Kind>(&mut self, vrs: &[u32], out: &mut [K::C]) -> Answer {
        if self.state == State::InitializationMode && vrs.iter().any(|vr| self.is_calculated(*vr)) {
            self.build_model().map_err(|why| {
                Failure::refused(format!(
                    "{}; the instance stays in initialization mode",
                    why.message
                ))
            })?;
        }
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            match K::get(&self.vars, *vr) {
                Some(v) => *slot = v.to_c(),
                None => return Err(self.not_a::<K>(*vr)),
            }
        }
        Ok(())
    }

    /// Whether `vr` is computed by the model (not set by the master).
    fn is_calculated(&self, vr: u32) -> bool {
        self.variable(vr).is_some_and(|v| {
            !matches!(
                v.causality,
                Causality::Parameter | Causality::Input | Causality::Independent
            )
        })
    }

    /// `fmi2Set{Real,Integer,Boolean}`: all-or-nothing. Every value is checked (known VR,
    /// type, settable now, finite, within min/max) before any is stored; tunable parameters
    /// set at a communication point are offered to [`Model::tunables_changed`], and all
    /// values of the call are restored if it refuses them.
    pub fn set<K: Kind>(&mut self, vrs: &[u32], values: &[K::C], log: &dyn LogSink) -> Answer {
        let mut tunables = false;
        for (vr, c) in vrs.iter().zip(values) {
            let Some(var) = self.variable(*vr).filter(|v| K::is(&v.ty)) else {
                return Err(self.not_a::<K>(*vr));
            };
            check_settable(var, self.state).map_err(|why| {
                Failure::error(format!(
                    "`{}` (vr {vr}, {:?} {:?}) cannot be set in state {}: {why}",
                    var.name,
                    var.causality,
                    var.variability,
                    self.state.name()
                ))
            })?;
            K::check_value(&var.ty, K::from_c(*c)).map_err(|why| {
                Failure::error(format!(
                    "value for `{}` (vr {vr}) rejected: {why}",
                    var.name
                ))
            })?;
            tunables |= var.causality == Causality::Parameter;
        }
        let backup = (self.state == State::StepComplete && tunables).then(|| self.vars.clone());
        for (vr, c) in vrs.iter().zip(values) {
            let stored = K::set(&mut self.vars, *vr, K::from_c(*c));
            // the TABLE and the struct come from the same `variables!` lines
            debug_assert!(stored, "TABLE lists vr {vr} but Vars does not store it");
        }
        match self.state {
            // A model built early for a read is stale now: dropped, so an FMU state taken
            // before the next read holds only the variables, never a model contradicting them.
            State::Instantiated | State::InitializationMode => {
                self.dirty = true;
                self.model = None;
            }
            _ => {}
        }
        if let Some(backup) = backup {
            let verdict = match self.model.as_mut() {
                Some(model) => model.tunables_changed(&mut self.vars),
                None => Err("internal: no model at a communication point".to_string()),
            };
            if let Err(why) = verdict {
                self.vars = backup;
                return Err(Failure::error(format!(
                    "the model refused the new tunable parameter values (previous values kept): {why}"
                )));
            }
            log.event(|| format!("tunable parameters changed at t = {}", self.time));
        }
        Ok(())
    }

    /// `fmi2DoStep`: from `tc` (which must be the current time) to `tc + h`. A model's
    /// [`StepOutcome`] maps to `Ok`, a `Warning`, or a `Discard` that leaves the instance in
    /// `stepFailed` at the time the model reached (spec 4.2.3: the master may restore an FMU
    /// state and retry from `tc` with a smaller step).
    pub fn do_step(&mut self, tc: f64, h: f64) -> Answer<Success> {
        match self.step(tc, h)? {
            Stepped::Done(success) => Ok(success),
            Stepped::Cut(cut) => {
                let next = if cut.terminate {
                    "the model asks to end the simulation there (fmi2Terminated = true)".to_string()
                } else {
                    format!(
                        "restore an FMU state of t = {} and retry with a smaller step",
                        cut.tc
                    )
                };
                Err(Failure::discard(format!("{}; {next}", cut.describe())))
            }
        }
    }

    /// The version-independent part of a step: checks the times, runs the model and, when
    /// the model stopped short, moves the instance to `stepFailed` at the time it reached.
    /// The skins word the [`Cut`] for their standard (`fmi2DoStep`: [`Instance::do_step`];
    /// `fmi3DoStep`: the FMI 3.0 skin, which then calls [`Instance::continue_after_discard`]).
    pub fn step(&mut self, tc: f64, h: f64) -> Answer<Stepped> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(Failure::error(format!(
                "communicationStepSize = {h}; it must be positive and finite"
            )));
        }
        if !tc.is_finite() {
            return Err(Failure::error(format!(
                "currentCommunicationPoint = {tc} is not finite"
            )));
        }
        if !same_time(tc, self.time) {
            return Err(Failure::error(format!(
                "currentCommunicationPoint = {tc}, but the FMU is at t = {} (the end of the previous step, or startTime)",
                self.time
            )));
        }
        // Time comes from tc, never from summing h, so rounding cannot accumulate.
        let end = tc + h;
        if let Some(stop) = self.stop_time
            && end > stop
            && !same_time(end, stop)
        {
            return Err(Failure::error(format!(
                "the step from t = {tc} to {end} passes stopTime = {stop}"
            )));
        }
        let Some(model) = self.model.as_mut() else {
            return Err(Failure::error("internal: no model in state stepComplete"));
        };
        let outcome = model.do_step(&mut self.vars, tc, h).map_err(|why| {
            Failure::error(format!(
                "the model failed in the step from t = {tc} to {end}: {why}"
            ))
        })?;
        let (reached, why, terminate) = match outcome {
            StepOutcome::Ok => {
                self.time = end;
                self.last_successful_time = end;
                return Ok(Stepped::Done(Success::Ok));
            }
            StepOutcome::Warning(why) => {
                self.time = end;
                self.last_successful_time = end;
                return Ok(Stepped::Done(Success::Warning(format!(
                    "the step from t = {tc} to {end}: {why}"
                ))));
            }
            StepOutcome::Discard { reached, why } => (reached, why, false),
            StepOutcome::Terminate { reached, why } => (reached, why, true),
        };
        // A model reports where it stopped; anything outside the step is a model bug, and
        // the master must not be told a time the FMU never was at.
        let reached = if reached.is_finite() {
            reached.clamp(tc, end)
        } else {
            tc
        };
        self.time = reached;
        self.last_successful_time = reached;
        self.terminate_requested = terminate;
        self.state = State::StepFailed;
        Ok(Stepped::Cut(Cut {
            tc,
            end,
            reached,
            why,
            terminate,
        }))
    }

    /// After a [`Cut`] that is not a request to terminate: back to `stepComplete` at the time
    /// reached. FMI 3.0 has no stepFailed state: after fmi3Discard the instance stays in Step
    /// Mode, so the next step starts at `lastSuccessfulTime` (or an FMU state is restored).
    pub fn continue_after_discard(&mut self) {
        if self.state == State::StepFailed && !self.terminate_requested {
            self.state = State::StepComplete;
        }
    }

    /// A call answered with an error that ends this instance's run (the skin's `Error`
    /// state): only reads, FMU-state restore, Reset and FreeInstance remain.
    pub fn enter_error(&mut self) {
        if self.state != State::Fatal {
            self.state = State::Error;
        }
    }

    /// A panic: nothing but FreeInstance remains.
    pub fn enter_fatal(&mut self) {
        self.state = State::Fatal;
    }

    /// Number of FMU states this instance holds (for tests of FreeInstance/FreeFMUstate;
    /// feature `test-support` only).
    #[cfg(feature = "test-support")]
    pub fn live_fmu_states(&self) -> usize {
        self.fmu_states.len()
    }

    /// Whether the last step ended with the model asking to stop the simulation.
    pub fn terminate_requested(&self) -> bool {
        self.terminate_requested && self.state == State::StepFailed
    }

    /// `fmi2GetRealStatus`.
    pub fn real_status(&self, kind: StatusKind) -> Answer<f64> {
        match kind {
            StatusKind::LastSuccessfulTime => Ok(self.last_successful_time),
            other => Err(other.not_provided("fmi2Real")),
        }
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is true only after a step the model ended
    /// with [`StepOutcome::Terminate`].
    pub fn boolean_status(&self, kind: StatusKind) -> Answer<bool> {
        match kind {
            StatusKind::Terminated => Ok(self.terminate_requested()),
            other => Err(other.not_provided("fmi2Boolean")),
        }
    }
}

/// What [`Instance::step`] did.
#[derive(Debug, Clone, PartialEq)]
pub enum Stepped {
    /// the whole step, OK or with a warning
    Done(Success),
    /// the model stopped short; the instance is in `stepFailed` at `reached`
    Cut(Cut),
}

/// A step the model did not complete.
#[derive(Debug, Clone, PartialEq)]
pub struct Cut {
    /// the step's start and its intended end, s
    pub tc: f64,
    pub end: f64,
    /// where the model stopped (clamped into [tc, end]), s
    pub reached: f64,
    /// the model's reason
    pub why: String,
    /// the model asks to end the simulation (not to retry)
    pub terminate: bool,
}

impl Cut {
    /// "the step from t = tc to end was computed only up to t = reached: why"
    pub fn describe(&self) -> String {
        format!(
            "the step from t = {} to {} was computed only up to t = {}: {}",
            self.tc, self.end, self.reached, self.why
        )
    }
}

/// `fmi2StatusKind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusKind {
    DoStepStatus,
    PendingStatus,
    LastSuccessfulTime,
    Terminated,
}

impl StatusKind {
    pub fn from_c(kind: i32) -> Answer<StatusKind> {
        Ok(match kind {
            0 => StatusKind::DoStepStatus,
            1 => StatusKind::PendingStatus,
            2 => StatusKind::LastSuccessfulTime,
            3 => StatusKind::Terminated,
            _ => return Err(Failure::error(format!("unknown fmi2StatusKind {kind}"))),
        })
    }

    /// Spec 4.2.3: a status the FMU cannot provide is answered with fmi2Discard. No step is
    /// ever pending here, so DoStepStatus and PendingStatus have nothing to report.
    pub fn not_provided(self, ty: &str) -> Failure {
        Failure::discard(format!(
            "{self:?} is not available as {ty} status: fmi2DoStep is synchronous, so there is never a pending step"
        ))
    }
}

fn type_name(ty: &VarType) -> &'static str {
    match ty {
        VarType::Real { .. } => "Real",
        VarType::Integer { .. } => "Integer",
        VarType::Boolean { .. } => "Boolean",
    }
}

/// A base type as the C API passes it (`C`) and as the variables struct holds it.
pub trait Kind: Copy {
    type C: Copy;
    const NAME: &'static str;
    fn from_c(c: Self::C) -> Self;
    fn to_c(self) -> Self::C;
    fn is(ty: &VarType) -> bool;
    fn get<V: Variables>(vars: &V, vr: u32) -> Option<Self>;
    fn set<V: Variables>(vars: &mut V, vr: u32, value: Self) -> bool;
    /// Whether the value may be stored in a variable of this type.
    fn check_value(ty: &VarType, value: Self) -> Result<(), String>;
}

impl Kind for f64 {
    type C = f64;
    const NAME: &'static str = "Real";
    fn from_c(c: f64) -> f64 {
        c
    }
    fn to_c(self) -> f64 {
        self
    }
    fn is(ty: &VarType) -> bool {
        matches!(ty, VarType::Real { .. })
    }
    fn get<V: Variables>(vars: &V, vr: u32) -> Option<f64> {
        vars.get_real(vr)
    }
    fn set<V: Variables>(vars: &mut V, vr: u32, value: f64) -> bool {
        vars.set_real(vr, value)
    }
    #[inline]
    fn check_value(ty: &VarType, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("{value} is not a finite number"));
        }
        match ty {
            VarType::Real { min, max, .. } => within(value, *min, *max),
            _ => Ok(()),
        }
    }
}

impl Kind for i32 {
    type C = i32;
    const NAME: &'static str = "Integer";
    fn from_c(c: i32) -> i32 {
        c
    }
    fn to_c(self) -> i32 {
        self
    }
    fn is(ty: &VarType) -> bool {
        matches!(ty, VarType::Integer { .. })
    }
    fn get<V: Variables>(vars: &V, vr: u32) -> Option<i32> {
        vars.get_integer(vr)
    }
    fn set<V: Variables>(vars: &mut V, vr: u32, value: i32) -> bool {
        vars.set_integer(vr, value)
    }
    fn check_value(ty: &VarType, value: i32) -> Result<(), String> {
        match ty {
            VarType::Integer { min, max, .. } => within(value, *min, *max),
            _ => Ok(()),
        }
    }
}

/// `value` against a declared range (either bound may be absent).
fn within<T: PartialOrd + std::fmt::Display>(
    value: T,
    min: Option<T>,
    max: Option<T>,
) -> Result<(), String> {
    if let Some(min) = min
        && value < min
    {
        return Err(format!("{value} is below min = {min}"));
    }
    if let Some(max) = max
        && value > max
    {
        return Err(format!("{value} is above max = {max}"));
    }
    Ok(())
}

impl Kind for bool {
    /// `fmi2Boolean` is a C `int`; any non-zero value is true.
    type C = i32;
    const NAME: &'static str = "Boolean";
    fn from_c(c: i32) -> bool {
        c != 0
    }
    fn to_c(self) -> i32 {
        self as i32
    }
    fn is(ty: &VarType) -> bool {
        matches!(ty, VarType::Boolean { .. })
    }
    fn get<V: Variables>(vars: &V, vr: u32) -> Option<bool> {
        vars.get_boolean(vr)
    }
    fn set<V: Variables>(vars: &mut V, vr: u32, value: bool) -> bool {
        vars.set_boolean(vr, value)
    }
    fn check_value(_: &VarType, _: bool) -> Result<(), String> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{DENSE_VR_LIMIT, VrIndex, same_time};
    use crate::decl::{Causality, Dependencies, VarType, Variability, Variable};

    fn var(vr: u32) -> Variable {
        Variable {
            name: "x",
            vr,
            description: "",
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            ty: VarType::Boolean { start: None },
            dependencies: Dependencies::All,
        }
    }

    #[test]
    fn both_index_forms_find_every_declared_vr_and_nothing_else() {
        // small vrs: the dense table; one vr at the limit: binary search
        for vrs in [vec![7, 0, 3, 200], vec![7, 0, 3, DENSE_VR_LIMIT]] {
            let table: Vec<Variable> = vrs.iter().map(|&vr| var(vr)).collect();
            let index = VrIndex::new(&table);
            assert_eq!(
                matches!(index, VrIndex::Dense(_)),
                vrs.iter().all(|&vr| vr < DENSE_VR_LIMIT)
            );
            for (i, &vr) in vrs.iter().enumerate() {
                assert_eq!(index.find(vr), Some(i), "vr {vr}");
            }
            for vr in [
                1,
                2,
                4,
                199,
                201,
                DENSE_VR_LIMIT - 1,
                DENSE_VR_LIMIT + 1,
                u32::MAX,
            ] {
                assert_eq!(index.find(vr), None, "vr {vr} is not declared");
            }
        }
    }

    #[test]
    fn time_tolerance_accepts_rounding_and_rejects_skips() {
        // fmpy: t0 + n*dt versus our accumulated tc + h
        let dt = 0.1;
        let mut t = 0.0;
        for n in 1..=1000 {
            t += dt;
            assert!(same_time(t, n as f64 * dt), "n = {n}");
        }
        assert!(!same_time(1.0, 1.0 + 1e-6));
        assert!(!same_time(0.0, 1e-8));
        assert!(same_time(1e6, 1e6 + 1e-4));
    }
}
