//! The tracking controller: hysteresis-aware inverse feed-forward on an internal copy of the
//! finger, corrected by the measured angle, with the delay compensated on the internal model
//! (Smith predictor) and LMI-scheduled feedback (docs/model.md, "The tracking strategy").
//!
//! Every sample (period `sample_period`, on the grid t0 + k·Ts like the PID):
//! 1. **Internal model, delayed copy.** The commands due now reach the `seen` copy (what the
//!    sensor shows now), with the delay the controller has learnt (delay.rs).
//! 2. **Measurement.** The mean of the inputs the master gave since the last sample is the
//!    fresh value; a sample without a new input has none (measure.rs).
//! 3. **Delay estimate.** After a move from rest, the time the measured angle takes to
//!    leave its rest value, against the delayed copy's, corrects the delay (delay.rs).
//! 4. **Observer.** At the start, a measured angle the model cannot explain is a pre-strain
//!    (the finger started elsewhere). Later, once the plant is quiet (a window of fresh values
//!    with a flat least-squares line, long enough for the noise, and no event in the delayed
//!    copy), the measured angle says which ξ the plant has (first look after a move: the
//!    branches are learnt, β_A/β_M and the rates) or, while holding, which load acts on it
//!    (observer.rs).
//! 5. **Inverse (Smith predictor).** From the undelayed copy's ξ the closed-form inverse
//!    says lift (heat to T_A(ξ*)), lower (cool to T_M(ξ*)) or hold (a temperature inside the
//!    band that puts the finger at φ_ref by thermal expansion), aimed at the reference
//!    extrapolated by the link's lag while it moves continuously; after a move the command
//!    stays on the branch for `dwell` s (decide.rs).
//! 6. **Feedback.** While on a branch, a PID with gains scheduled over the 15 Table I
//!    linearisations acts on the part of the measured angle the delayed copy does not
//!    explain; inside the band it is off and its integral cleared.
//! 7. **Supervisor.** Moves that keep reversing while the reference stands still widen the
//!    quiet time and the hold deadband (decide.rs). The command is slew-limited if asked,
//!    clipped to [T_min, T_max] and issued to the internal model.
//!
//! One command per communication step: when the master's step spans several samples, the
//! first decides (it has the fresh input) and the others keep its command, which is what
//! the plant gets.

mod approach;
mod caution;
mod decide;
mod delay;
mod inverse;
mod kinetics;
mod measure;
mod model;
pub mod notice;
mod observer;
mod params;
pub mod schedule;
pub mod snapshot;
mod statics;

use std::fmt;

use sma_physics::{ParamError, Params};

pub use delay::Probe;
pub use inverse::{Inverse, Move};
pub use kinetics::Kinetics;
pub use measure::{Measurements, WINDOW_CAP, Window};
pub use model::{HeatPath, InternalModel, MAX_PENDING, SeenCopy};
pub use params::TrackingParams;
pub use schedule::{Gains, SchedulePoint, gains_at};

/// Most samples one step may run (≈2 µs each, 3.4 µs at p99, so ≈0.03 s of work; 100 s at 10 ms samples):
/// a longer step is refused before any sample, as the PID's (`pid::MAX_SAMPLES_PER_STEP`,
/// larger there because its sample costs 0.04 µs).
pub const MAX_SAMPLES_PER_STEP: f64 = 1.0e4;

/// Why the tracking controller could not be built or stepped.
#[derive(Clone, Debug, PartialEq)]
pub enum TrackingError {
    /// a tuning value breaks its rule: (name, value, rule)
    Param(&'static str, f64, &'static str),
    /// the command limits are reversed (same message as the PID's)
    LimitsReversed { t_min: f64, t_max: f64 },
    /// the internal model's parameters are invalid
    Model(ParamError),
    /// an input is not finite
    BadInput(&'static str),
    /// a step that spans more than [`MAX_SAMPLES_PER_STEP`] samples: `h` and the longest
    /// step allowed, s (refused before any sample is taken)
    TooManySamples { h: f64, max: f64 },
    /// a snapshot that this controller could not have produced
    BadState(String),
}

impl fmt::Display for TrackingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrackingError::Param(name, v, rule) => {
                write!(f, "invalid parameter {name} = {v}: {rule}")
            }
            TrackingError::LimitsReversed { t_min, t_max } => {
                write!(f, "T_min ({t_min} degC) must be below T_max ({t_max} degC)")
            }
            TrackingError::Model(e) => write!(f, "internal finger model: {e}"),
            TrackingError::BadInput(name) => write!(f, "tracking input {name} is not finite"),
            TrackingError::TooManySamples { h, max } => write!(
                f,
                "step h = {h} s spans more than {MAX_SAMPLES_PER_STEP:e} tracking samples; the longest step is {max} s"
            ),
            TrackingError::BadState(why) => write!(f, "tracking state refused: {why}"),
        }
    }
}

impl std::error::Error for TrackingError {}

/// The hunting supervisor's memory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Supervisor {
    /// fallback level: the quiet time and the hold deadband are scaled by 2^level
    pub level: u32,
    /// direction of the last move: 1 heating, −1 cooling, 0 none yet
    pub last_dir: i32,
    /// reference when the count started, deg
    pub anchor: f64,
    /// times of the last reversals, s (−inf: none), newest at `next − 1`
    pub reversals: [f64; 8],
    pub next: u32,
}

impl Supervisor {
    fn new() -> Supervisor {
        Supervisor {
            level: 0,
            last_dir: 0,
            anchor: f64::NAN,
            reversals: [f64::NEG_INFINITY; 8],
            next: 0,
        }
    }

    /// 2^level.
    pub fn scale(&self) -> f64 {
        f64::from(1u32 << self.level.min(3))
    }
}

/// The controller's memory besides the internal model and the measurements; plain data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingState {
    /// start of the sample grid, s
    pub t0: f64,
    /// index of the next sample
    pub next_sample: u64,
    /// command held since the last sample, °C
    pub output: f64,
    /// time of the last transformation or jump of the delayed copy, s
    pub last_event: f64,
    /// the delayed copy's static angle then (or after the last change of the map), deg
    pub event_phi: f64,
    /// ξ at the last observation
    pub xi_observed: f64,
    /// time of the last observation, s (−inf: none)
    pub last_observation: f64,
    /// hottest and coldest temperature the delayed copy applied since then, °C
    pub t_hot: f64,
    pub t_cold: f64,
    /// since then the delayed copy transformed on its heating / its cooling branch
    pub seen_heated: bool,
    pub seen_cooled: bool,
    /// last observed point (T °C, ξ) of the plant's heating branch (NaN: none yet)
    pub heat_point: (f64, f64),
    /// last observed point of its cooling branch
    pub cool_point: (f64, f64),
    /// a move along the heating / cooling branch failed to transform the plant: its branch
    /// lies beyond that temperature (a cautious first move needs no margin there any more)
    pub heat_bounded: bool,
    pub cool_bounded: bool,
    /// the plant has shown that its heating branch is not the model's: the last heating look
    /// moved the learnt offset by more than `doubt_shift` without fitting a new rate, or a
    /// heating failed to transform it; heating moves are then planned on the worst case of
    /// `branch_uncertainty` (caution.rs)
    pub heat_doubt: bool,
    /// hottest temperature that failed to transform the plant along its heating branch since
    /// the last point of it (or its last cooling), °C (NaN: none)
    pub heat_miss: f64,
    /// integral of the feedback error while on a branch, rad·s
    pub integral: f64,
    /// filtered derivative term, °C
    pub derivative: f64,
    /// feedback error at the previous sample, rad (NaN: none)
    pub prev_error: f64,
    /// end of the current dwell on a branch, s (−inf: none)
    pub dwell_until: f64,
    /// branch temperature held during the dwell, °C
    pub dwell_temp: f64,
    /// branch of the last move (the schedule position): true = heating
    pub heating: bool,
    /// time of the last move aimed short by `approach_margin`, s (−inf: none); until the
    /// observer has looked at the plant after that move arrived, the aim is held
    pub approach_at: f64,
    /// inverse and feedback parts of the last command, °C (the T_ff output)
    pub last_feedforward: f64,
    pub last_feedback: f64,
    /// estimated unmodelled load torque, N·m (positive pulling the link down)
    pub load: f64,
    /// learnt cold angle (deg) and the temperature it holds at (°C): the pre-strain of a
    /// finger that started elsewhere (NaN: the declared phi0, T_phi0)
    pub learnt_phi0: f64,
    pub learnt_t_phi0: f64,
    /// the plant is still at its start (no command can have reached it yet)
    pub start_phase: bool,
    /// sum and count of the fresh values at the start
    pub start_sum: f64,
    pub start_count: u64,
    /// the plant was found quiet at the last sample
    pub quiet: bool,
    /// time of the last command that changed by at least `event_jump`, s (−inf: none)
    pub last_change: f64,
    /// reference at the last step (NaN: none), its rate (deg/s) and since when it has
    /// moved continuously in one direction (s)
    pub ref_prev: f64,
    pub ref_rate: f64,
    pub ref_moving_since: f64,
    /// the delay estimate
    pub probe: Probe,
    /// hunting supervisor
    pub supervisor: Supervisor,
    /// warnings already given (bit set of [`notice`]) and those not yet taken
    pub reported: u32,
    pub pending: u32,
}

/// Inputs held over one communication step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingInputs {
    /// reference angle below the horizontal, deg
    pub phi_ref_deg: f64,
    /// measured angle below the horizontal, deg
    pub phi_deg: f64,
    /// measured wire temperature, °C, used with `wire_feedback` on a heat path (NaN: none)
    pub wire_deg: f64,
}

/// What the last sample decided (for outputs and tests).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleInfo {
    /// inverse part of the command, °C
    pub feedforward: f64,
    /// feedback part of the command, °C
    pub feedback: f64,
}

/// The tracking controller; call [`Tracking::advance`] once per communication step.
#[derive(Clone, Debug)]
pub struct Tracking {
    params: TrackingParams,
    schedule: &'static [SchedulePoint],
    /// the internal finger as declared
    model_params: Params,
    /// its wire temperature before the start, °C
    t_wire0: f64,
    /// the inverse on the effective finger (learnt pre-strain, estimated load)
    inverse: Inverse,
    model: InternalModel,
    meas: Measurements,
    state: TrackingState,
}

fn check_model(
    model: &Params,
    params: &TrackingParams,
    t_wire0: f64,
) -> Result<f64, TrackingError> {
    model.validate().map_err(TrackingError::Model)?;
    if !(sma_physics::T_MIN..=sma_physics::T_MAX).contains(&t_wire0) {
        return Err(TrackingError::Param(
            "T_wire0",
            t_wire0,
            "must be finite and in [-273.15, 1e4] degC",
        ));
    }
    let delay_samples = model.delay / params.sample_period;
    if delay_samples + 2.0 > MAX_PENDING as f64 {
        return Err(TrackingError::Param(
            "delay",
            model.delay,
            "must not exceed 4094 sample periods (the internal model's command ring)",
        ));
    }
    params.check_delay(model.delay)?;
    Ok(delay_samples)
}

impl Tracking {
    /// A controller whose internal finger is `model` (its `delay` is the plant's), started at
    /// rest with the wire at `t_wire0` (°C), like SmaFinger. The sample grid starts at `t0`.
    pub fn new(
        params: TrackingParams,
        schedule: &'static [SchedulePoint],
        model: Params,
        t_wire0: f64,
        t0: f64,
    ) -> Result<Tracking, TrackingError> {
        params.validate()?;
        if !t0.is_finite() {
            return Err(TrackingError::BadInput("start time"));
        }
        let delay_samples = check_model(&model, &params, t_wire0)?;
        let internal = InternalModel::new(
            Kinetics::new(&model.sma, params.rate_ratio_max),
            params.heat_path,
            params.sample_period,
            delay_samples,
            t_wire0,
        );
        let output = t_wire0.clamp(params.t_min, params.t_max);
        let state = TrackingState {
            t0,
            next_sample: 0,
            output,
            last_event: f64::NEG_INFINITY,
            event_phi: f64::NAN,
            xi_observed: internal.seen.xi,
            last_observation: f64::NEG_INFINITY,
            t_hot: t_wire0,
            t_cold: t_wire0,
            seen_heated: false,
            seen_cooled: false,
            heat_point: (f64::NAN, f64::NAN),
            cool_point: (f64::NAN, f64::NAN),
            heat_bounded: false,
            cool_bounded: false,
            heat_doubt: false,
            heat_miss: f64::NAN,
            integral: 0.0,
            derivative: 0.0,
            prev_error: f64::NAN,
            dwell_until: f64::NEG_INFINITY,
            dwell_temp: t_wire0,
            heating: true,
            approach_at: f64::NEG_INFINITY,
            last_feedforward: t_wire0,
            last_feedback: 0.0,
            load: 0.0,
            learnt_phi0: f64::NAN,
            learnt_t_phi0: f64::NAN,
            start_phase: true,
            start_sum: 0.0,
            start_count: 0,
            quiet: false,
            last_change: f64::NEG_INFINITY,
            ref_prev: f64::NAN,
            ref_rate: 0.0,
            ref_moving_since: t0,
            probe: Probe::idle(internal.seen),
            supervisor: Supervisor::new(),
            reported: 0,
            pending: 0,
        };
        let inverse = Inverse::new(&model, params.t_min, params.t_max, params.band_margin);
        let state = TrackingState {
            event_phi: inverse.phi_eq(internal.seen.t, internal.seen.xi),
            ..state
        };
        Ok(Tracking {
            inverse,
            params,
            schedule,
            model_params: model,
            t_wire0,
            model: internal,
            meas: Measurements::default(),
            state,
        })
    }

    pub fn params(&self) -> &TrackingParams {
        &self.params
    }

    pub fn state(&self) -> &TrackingState {
        &self.state
    }

    /// The internal model (both copies, the learnt offsets, the commands in flight).
    pub fn model(&self) -> &InternalModel {
        &self.model
    }

    /// The measurement memory (fresh values, noise estimate).
    pub fn measurements(&self) -> &Measurements {
        &self.meas
    }

    /// The internal finger as declared.
    pub fn model_params(&self) -> &Params {
        &self.model_params
    }

    /// The delay the internal model uses now (declared, or learnt), s.
    pub fn delay(&self) -> f64 {
        self.model.delay_samples * self.params.sample_period
    }

    /// The undelayed copy's angle: the Smith-predicted angle, deg.
    pub fn predicted_angle(&self) -> f64 {
        self.inverse.phi_eq(self.model.t_now, self.model.xi_now)
    }

    /// The command currently held, °C.
    pub fn output(&self) -> f64 {
        self.state.output
    }

    /// What the last sample decided.
    pub fn last(&self) -> SampleInfo {
        SampleInfo {
            feedforward: self.state.last_feedforward,
            feedback: self.state.last_feedback,
        }
    }

    /// Rebuilds the inverse after the tuning, the declared model or a learnt value changed.
    fn rebuild_inverse(&mut self) {
        self.inverse = build_inverse(&self.params, &self.model_params, &self.state);
        self.map_changed();
    }

    /// The static map changed (a learnt load or pre-strain, new parameters): the delayed
    /// copy's angle moves with it, which is not an event of the plant.
    fn map_changed(&mut self) {
        let m = &self.model;
        self.state.event_phi = self.inverse.phi_eq(m.seen.t, m.seen.xi);
    }

    /// Replaces the tuning mid-run; the memory is kept. The sample period, the heat path and
    /// the bounds of what is learnt cannot change.
    pub fn set_params(&mut self, params: TrackingParams) -> Result<(), TrackingError> {
        params.validate()?;
        let fixed: [(&'static str, f64, f64); 7] = [
            (
                "sample_period",
                params.sample_period,
                self.params.sample_period,
            ),
            (
                "rate_ratio_max",
                params.rate_ratio_max,
                self.params.rate_ratio_max,
            ),
            ("beta_max", params.beta_max, self.params.beta_max),
            ("delay_min", params.delay_min, self.params.delay_min),
            ("delay_max", params.delay_max, self.params.delay_max),
            (
                "delay_estimation",
                f64::from(u8::from(params.delay_estimation)),
                f64::from(u8::from(self.params.delay_estimation)),
            ),
            (
                "wire_feedback",
                f64::from(u8::from(params.wire_feedback)),
                f64::from(u8::from(self.params.wire_feedback)),
            ),
        ];
        for (name, new, old) in fixed {
            if new != old {
                return Err(TrackingError::Param(
                    name,
                    new,
                    "cannot change during a run",
                ));
            }
        }
        if params.heat_path != self.params.heat_path {
            return Err(TrackingError::Param(
                "tau_drive",
                params.heat_path.tau_drive,
                "the heat path (tau_drive, tau_passive, T_ambient) cannot change during a run",
            ));
        }
        self.params = params;
        self.rebuild_inverse();
        Ok(())
    }

    /// Changes the tunable physics of the internal model (damping, load); the rest is fixed.
    pub fn set_model(&mut self, model: Params) -> Result<(), TrackingError> {
        model.validate().map_err(TrackingError::Model)?;
        if let Some(i) = self.model_params.first_fixed_difference(&model) {
            return Err(TrackingError::Model(ParamError {
                field: sma_physics::FIELDS[i].name,
                value: model.to_array()[i],
                reason: "cannot change during a run (only finger.damping_ratio and finger.load_torque can)",
                other: None,
            }));
        }
        self.model_params = model;
        self.rebuild_inverse();
        Ok(())
    }

    /// The command the next sample would give for `inputs` at `t`, °C, without changing
    /// anything (the output a master reads after initialization).
    pub fn peek(&self, t: f64, inputs: TrackingInputs) -> f64 {
        let mut copy = self.clone();
        copy.meas.receive(
            inputs.phi_deg,
            self.params.sample_period,
            false,
            copy.state.start_phase,
        );
        copy.sample(t, inputs, true, 1);
        copy.state.output
    }

    /// Runs every sample in [t, t + h) with the inputs held; returns the command, °C. The
    /// first sample of the step takes the input as a fresh measurement and decides; the
    /// others keep that command (the plant holds it over the step).
    pub fn advance(
        &mut self,
        t: f64,
        h: f64,
        inputs: TrackingInputs,
    ) -> Result<f64, TrackingError> {
        if !inputs.phi_ref_deg.is_finite() {
            return Err(TrackingError::BadInput("phi_ref"));
        }
        if !inputs.phi_deg.is_finite() {
            return Err(TrackingError::BadInput("phi"));
        }
        let wire = self.params.wire_feedback && self.params.heat_path.is_on();
        if wire && !inputs.wire_deg.is_finite() {
            return Err(TrackingError::BadInput("T_wire_measured"));
        }
        // as in the PID: a sample within a millionth of a step of its end belongs to the next
        let end = t + h - 1e-6 * h;
        let first = self.sample_time(self.state.next_sample);
        let due = (end - first) / self.params.sample_period;
        if due > MAX_SAMPLES_PER_STEP {
            return Err(TrackingError::TooManySamples {
                h,
                max: MAX_SAMPLES_PER_STEP * self.params.sample_period,
            });
        }
        let still = self.state.quiet || t - self.state.last_event >= self.params.settle;
        self.meas
            .receive(inputs.phi_deg, h, still, self.state.start_phase);
        self.track_reference(t, h, inputs.phi_ref_deg);
        // samples of this step: the first decides for all of them
        let mut count = 0u64;
        while self.sample_time(self.state.next_sample + count) < end {
            count += 1;
        }
        for i in 0..count {
            let ts = self.sample_time(self.state.next_sample);
            self.sample(ts, inputs, i == 0, count);
            self.state.next_sample += 1;
        }
        Ok(self.state.output)
    }

    fn sample_time(&self, k: u64) -> f64 {
        self.state.t0 + k as f64 * self.params.sample_period
    }

    /// One sample at time `ts`: catch up, measure, estimate, observe, decide, issue. `decides`:
    /// the first sample of a step (the others keep its command); `span`: samples in the step.
    fn sample(&mut self, ts: f64, inputs: TrackingInputs, decides: bool, span: u64) {
        let k = self.state.next_sample;
        let wire = (self.params.wire_feedback && decides).then_some(inputs.wire_deg);
        let change = self.model.catch_up(k, wire.filter(|w| w.is_finite()));
        self.note_change(ts, change);
        self.state.quiet = false;
        if let Some(phi) = self.meas.take(ts) {
            self.probe_check(ts, k, phi);
            if self.state.start_phase {
                self.start_update(ts, phi);
            } else {
                self.observe(ts);
            }
        }
        let cmd = if decides {
            let (cmd, info) = self.decide(ts, inputs, span);
            self.state.last_feedforward = info.feedforward;
            self.state.last_feedback = info.feedback;
            cmd
        } else {
            self.state.output
        };
        if decides {
            self.probe_start(ts, cmd);
        }
        if (cmd - self.state.output).abs() >= self.params.event_jump {
            self.state.last_change = ts;
        }
        self.state.output = cmd;
        self.model.issue(cmd);
        self.check_notices();
    }

    /// Records what the delayed copy did at this sample: an event is a transformation, a
    /// jump of its temperature by `event_jump`, or a drift of its static angle by
    /// `event_angle` since the last event (a hold that follows a slowly moving reference
    /// moves the angle through expansion in steps too small to be jumps).
    fn note_change(&mut self, ts: f64, change: model::SeenChange) {
        let m = &self.model;
        let phi = self.inverse.phi_eq(m.seen.t, m.seen.xi);
        let s = &mut self.state;
        let drift = (phi - s.event_phi).abs() > self.params.event_angle;
        if change.transformed || change.max_jump >= self.params.event_jump || drift {
            s.last_event = ts;
            s.event_phi = phi;
        }
        s.t_hot = s.t_hot.max(change.t_hot);
        s.t_cold = s.t_cold.min(change.t_cold);
        s.seen_heated |= change.heated;
        s.seen_cooled |= change.cooled;
    }
}

/// The internal finger with the learnt pre-strain.
fn effective(model: &Params, s: &TrackingState) -> Params {
    let mut p = *model;
    if s.learnt_phi0.is_finite() {
        p.phi0 = s.learnt_phi0;
        p.t_phi0 = s.learnt_t_phi0;
    }
    p
}

fn build_inverse(params: &TrackingParams, model: &Params, s: &TrackingState) -> Inverse {
    let mut inv = Inverse::new(
        &effective(model, s),
        params.t_min,
        params.t_max,
        params.band_margin,
    );
    inv.set_extra_load(s.load);
    inv
}

#[cfg(test)]
mod step_loop;
#[cfg(test)]
mod tests;
