//! The tracking controller: hysteresis-aware inverse feed-forward on an internal copy of the
//! finger, corrected by the measured angle, with the delay compensated on the internal model
//! (Smith predictor) and LMI-scheduled feedback (docs/model.md, "The tracking strategy").
//!
//! Every sample (period `sample_period`, on the grid t0 + k·Ts like the PID):
//! 1. **Internal model, delayed copy.** The commands due now reach the `seen` copy (what the
//!    sensor shows now).
//! 2. **Observer.** Once the plant is quiet (no transformation or large temperature jump in
//!    the seen copy for `settle` seconds, and the measured angle at rest), the measured angle
//!    says which ξ the plant has at the temperature it sees; both copies are corrected to it.
//!    If the plant transformed since the last look, the branch it moved along passes through
//!    (hottest or coldest temperature seen, measured ξ): the model's branch is shifted there
//!    (β_A, β_M). If the model expected a transformation the plant did not make, the branch
//!    is moved past the temperature that failed. That is the branch memory, learnt.
//! 3. **Inverse (Smith predictor).** From the undelayed copy's ξ (all commands so far, the
//!    delay outside the loop) the closed-form inverse says lift (heat to T_A(ξ*)), lower
//!    (cool to T_M(ξ*)) or hold (a temperature inside the band, by a bracketed search, so that thermal
//!    expansion puts the finger at φ_ref). After a move the command stays on the branch for
//!    `dwell` s, then goes to the hold in the middle of the band.
//! 4. **Feedback.** While on a branch (a move and its dwell), a PID with gains scheduled over
//!    the 15 Table I linearisations (written by `sma-tune`) acts on the part of the measured
//!    angle the delayed copy does not explain, φ − φ_seen. Inside the band that
//!    linearisation does not hold (heating lowers the finger there), so the feedback is off
//!    and its integral cleared: the anti-windup, with conditional integration at the
//!    command limits as in the PID.
//! 5. The command is clipped to [T_min, T_max] and issued to the internal model.

mod approach;
mod inverse;
mod kinetics;
mod model;
pub mod schedule;
mod statics;

use std::fmt;

use sma_physics::{ParamError, Params};

pub use inverse::{Inverse, Move};
pub use kinetics::Kinetics;
pub use model::{HeatPath, InternalModel, MAX_PENDING};
pub use schedule::{Gains, SchedulePoint, gains_at};

/// Most samples one step may run (≈2 µs each, 3.4 µs at p99, so ≈0.03 s of work; 100 s at 10 ms samples):
/// a longer step is refused before any sample, as the PID's (`pid::MAX_SAMPLES_PER_STEP`,
/// larger there because its sample costs 0.04 µs).
pub const MAX_SAMPLES_PER_STEP: f64 = 1.0e4;

/// A temperature jump of the delayed copy at least this big restarts the quiet time, °C.
const EVENT_JUMP: f64 = 0.5;
/// The measured angle counts as at rest below this rate, deg/s.
const QUIET_RATE: f64 = 0.5;
/// A change of the observed ξ beyond this counts as a transformation of the plant.
const XI_TOLERANCE: f64 = 3e-3;
/// How far short of the model's branch a temperature may be and still count as having
/// transformed the plant, °C (the plants the controller must handle differ by ±2 °C in
/// A_s..M_f and more in the rates).
const LEARN_WINDOW: f64 = 5.0;
/// How far a branch is moved past a temperature that failed to transform the plant, °C.
const MISS_STEP: f64 = 0.5;
/// Largest learnt branch offset, °C.
const BETA_MAX: f64 = 30.0;
/// Lag added to twice the delay in the hold correction's time constant, s.
const HOLD_LAG: f64 = 0.2;

/// Tuning of the tracking controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingParams {
    /// lowest temperature command, °C
    pub t_min: f64,
    /// highest temperature command, °C
    pub t_max: f64,
    /// sample period, s
    pub sample_period: f64,
    /// time the plant must be quiet before the observer compares, s
    pub settle: f64,
    /// margin kept from the band edges while holding, °C
    pub band_margin: f64,
    /// time the command stays on the branch after a move, s
    pub dwell: f64,
    /// how far short of the reference a move along a branch the observer has not yet seen
    /// aims, deg (0: off); the move is completed once the plant has been observed
    pub approach_margin: f64,
    /// time constant of the feedback's derivative filter, s
    pub derivative_filter: f64,
    /// scheduled feedback on (true) or off
    pub feedback: bool,
    /// heat path between the command and the wire in the internal model
    pub heat_path: HeatPath,
}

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
        }
    }
}

impl std::error::Error for TrackingError {}

impl TrackingParams {
    pub fn validate(&self) -> Result<(), TrackingError> {
        let hp = &self.heat_path;
        let checks: [(&'static str, f64, bool, &'static str); 11] = [
            (
                "tau_drive",
                hp.tau_drive,
                hp.tau_drive >= 0.0,
                "must be >= 0",
            ),
            (
                "tau_passive",
                hp.tau_passive,
                hp.tau_passive >= 0.0,
                "must be >= 0",
            ),
            ("T_ambient", hp.t_ambient, true, "must be finite"),
            ("T_min", self.t_min, true, "must be finite"),
            ("T_max", self.t_max, true, "must be finite"),
            (
                "sample_period",
                self.sample_period,
                self.sample_period > 0.0,
                "must be > 0",
            ),
            ("settle", self.settle, self.settle >= 0.0, "must be >= 0"),
            (
                "band_margin",
                self.band_margin,
                self.band_margin >= 0.0,
                "must be >= 0",
            ),
            ("dwell", self.dwell, self.dwell >= 0.0, "must be >= 0"),
            (
                "approach_margin",
                self.approach_margin,
                self.approach_margin >= 0.0,
                "must be >= 0",
            ),
            (
                "T_filter",
                self.derivative_filter,
                self.derivative_filter >= 0.0,
                "must be >= 0",
            ),
        ];
        for (name, v, ok, rule) in checks {
            if !v.is_finite() {
                return Err(TrackingError::Param(name, v, "must be finite"));
            }
            if !ok {
                return Err(TrackingError::Param(name, v, rule));
            }
        }
        if self.t_min >= self.t_max {
            return Err(TrackingError::LimitsReversed {
                t_min: self.t_min,
                t_max: self.t_max,
            });
        }
        Ok(())
    }
}

/// The controller's memory besides the internal model; plain data for snapshots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingState {
    /// start of the sample grid, s
    pub t0: f64,
    /// index of the next sample
    pub next_sample: u64,
    /// command held since the last sample, °C
    pub output: f64,
    /// measured angle at the previous sample, deg (NaN: none)
    pub prev_phi: f64,
    /// time of the last transformation or jump of the delayed copy, s
    pub last_event: f64,
    /// ξ at the last observation
    pub xi_observed: f64,
    /// time of the last observation, s (−inf: none)
    pub last_observation: f64,
    /// hottest and coldest temperature the delayed copy applied since then, °C
    pub t_hot: f64,
    pub t_cold: f64,
    /// last observed point (T °C, ξ) of the plant's heating branch (NaN: none yet)
    pub heat_point: (f64, f64),
    /// last observed point of its cooling branch
    pub cool_point: (f64, f64),
    /// integral of the feedback error while on a branch, rad·s
    pub integral: f64,
    /// filtered derivative term, °C
    pub derivative: f64,
    /// feedback error at the previous sample, rad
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
}

/// Inputs held over one communication step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingInputs {
    /// reference angle below the horizontal, deg
    pub phi_ref_deg: f64,
    /// measured angle below the horizontal, deg
    pub phi_deg: f64,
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
    model_params: Params,
    inverse: Inverse,
    model: InternalModel,
    state: TrackingState,
    last: SampleInfo,
}

fn check_model(model: &Params, sample_period: f64, t_wire0: f64) -> Result<f64, TrackingError> {
    model.validate().map_err(TrackingError::Model)?;
    if !(sma_physics::T_MIN..=sma_physics::T_MAX).contains(&t_wire0) {
        return Err(TrackingError::Param(
            "T_wire0",
            t_wire0,
            "must be finite and in [-273.15, 1e4] degC",
        ));
    }
    let delay_samples = model.delay / sample_period;
    if delay_samples + 2.0 > MAX_PENDING as f64 {
        return Err(TrackingError::Param(
            "delay",
            model.delay,
            "must not exceed 4094 sample periods (the internal model's command ring)",
        ));
    }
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
        let delay_samples = check_model(&model, params.sample_period, t_wire0)?;
        let internal = InternalModel::new(
            Kinetics::new(&model.sma),
            params.heat_path,
            params.sample_period,
            delay_samples,
            t_wire0,
        );
        let state = TrackingState {
            t0,
            next_sample: 0,
            output: t_wire0.clamp(params.t_min, params.t_max),
            prev_phi: f64::NAN,
            last_event: f64::NEG_INFINITY,
            xi_observed: internal.xi_seen,
            last_observation: f64::NEG_INFINITY,
            t_hot: t_wire0,
            t_cold: t_wire0,
            heat_point: (f64::NAN, f64::NAN),
            cool_point: (f64::NAN, f64::NAN),
            integral: 0.0,
            derivative: 0.0,
            prev_error: f64::NAN,
            dwell_until: f64::NEG_INFINITY,
            dwell_temp: t_wire0,
            heating: true,
            approach_at: f64::NEG_INFINITY,
        };
        Ok(Tracking {
            inverse: Inverse::new(&model, params.t_min, params.t_max, params.band_margin),
            params,
            schedule,
            model_params: model,
            model: internal,
            state,
            last: SampleInfo {
                feedforward: t_wire0,
                feedback: 0.0,
            },
        })
    }

    /// Rebuilds a controller from a snapshot's parts; `model` and `t_wire0` are the
    /// parameters the instance was built with (checked as at the start).
    pub fn from_parts(
        params: TrackingParams,
        schedule: &'static [SchedulePoint],
        model: Params,
        internal: InternalModel,
        state: TrackingState,
    ) -> Result<Tracking, TrackingError> {
        params.validate()?;
        let delay_samples = check_model(&model, params.sample_period, internal.t_seen)?;
        let base = Kinetics::new(&model.sma);
        let consistent = internal.delay_samples == delay_samples
            && internal.path == params.heat_path
            && internal.dt == params.sample_period
            && internal.ring.len() == MAX_PENDING
            && internal.applied <= internal.issued
            && internal.issued - internal.applied <= MAX_PENDING as u64
            && base.with_fit(
                internal.kin.k_a,
                internal.kin.k_m,
                internal.kin.beta_a,
                internal.kin.beta_m,
            ) == internal.kin
            && internal.kin.rates_in_bounds()
            && (0.0..=1.0).contains(&internal.xi_now)
            && (0.0..=1.0).contains(&internal.xi_seen)
            && internal.kin.beta_a.abs() <= BETA_MAX
            && internal.kin.beta_m.abs() <= BETA_MAX;
        if !consistent {
            return Err(TrackingError::BadInput(
                "internal model of the snapshot (inconsistent with the parameters)",
            ));
        }
        Ok(Tracking {
            inverse: Inverse::new(&model, params.t_min, params.t_max, params.band_margin),
            params,
            schedule,
            model_params: model,
            model: internal,
            state,
            last: SampleInfo {
                feedforward: state.output,
                feedback: 0.0,
            },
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
        self.last
    }

    /// Replaces the tuning mid-run; the memory is kept. The sample period cannot change.
    pub fn set_params(&mut self, params: TrackingParams) -> Result<(), TrackingError> {
        params.validate()?;
        if params.sample_period != self.params.sample_period {
            return Err(TrackingError::Param(
                "sample_period",
                params.sample_period,
                "cannot change during a run",
            ));
        }
        if params.heat_path != self.params.heat_path {
            return Err(TrackingError::Param(
                "tau_drive",
                params.heat_path.tau_drive,
                "the heat path (tau_drive, tau_passive, T_ambient) cannot change during a run",
            ));
        }
        self.inverse = Inverse::new(
            &self.model_params,
            params.t_min,
            params.t_max,
            params.band_margin,
        );
        self.params = params;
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
        self.inverse = Inverse::new(
            &model,
            self.params.t_min,
            self.params.t_max,
            self.params.band_margin,
        );
        Ok(())
    }

    /// The command the next sample would give for `inputs` at `t`, °C, without changing
    /// anything (the output a master reads after initialization).
    pub fn peek(&self, t: f64, inputs: TrackingInputs) -> f64 {
        let mut copy = self.clone();
        copy.sample(t, inputs);
        copy.state.output
    }

    /// Runs every sample in [t, t + h) with the inputs held; returns the command, °C.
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
        // as in the PID: a sample within a millionth of a step of its end belongs to the next
        let end = t + h - 1e-6 * h;
        let due = (end - self.sample_time(self.state.next_sample)) / self.params.sample_period;
        if due > MAX_SAMPLES_PER_STEP {
            return Err(TrackingError::TooManySamples {
                h,
                max: MAX_SAMPLES_PER_STEP * self.params.sample_period,
            });
        }
        loop {
            let ts = self.sample_time(self.state.next_sample);
            if ts >= end {
                break;
            }
            self.sample(ts, inputs);
            self.state.next_sample += 1;
        }
        Ok(self.state.output)
    }

    fn sample_time(&self, k: u64) -> f64 {
        self.state.t0 + k as f64 * self.params.sample_period
    }

    /// One sample at time `ts`: catch up, observe, decide, issue.
    fn sample(&mut self, ts: f64, inputs: TrackingInputs) {
        let change = self.model.catch_up(self.state.next_sample);
        let s = &mut self.state;
        if change.transformed || change.max_jump >= EVENT_JUMP {
            s.last_event = ts;
        }
        s.t_hot = s.t_hot.max(change.t_hot);
        s.t_cold = s.t_cold.min(change.t_cold);
        self.observe(ts, inputs.phi_deg);
        let (cmd, info) = self.decide(ts, inputs);
        self.state.output = cmd;
        self.last = info;
        self.model.issue(cmd);
    }

    /// Step 2: compare with the plant once it is quiet; learn the branch offsets.
    fn observe(&mut self, ts: f64, phi: f64) {
        let s = &mut self.state;
        let dt = self.params.sample_period;
        let at_rest = !s.prev_phi.is_nan() && (phi - s.prev_phi).abs() <= QUIET_RATE * dt;
        s.prev_phi = phi;
        if !(at_rest && ts - s.last_event >= self.params.settle) {
            return;
        }
        let m = &mut self.model;
        let measured = self.inverse.xi_at(m.t_seen, phi);
        // Right after a move the whole difference is the move's; in a hold it is mostly
        // the expansion mismatch, which a partial correction tracks without ringing
        // through the delay.
        let first_look = s.last_event > s.last_observation;
        // A correction shows in the measurement only a delay later: an integrator closed
        // through the delay stays well damped with its time constant at 2 D + 0.2 s.
        let hold_gain = dt / (dt + 2.0 * m.delay_samples * dt + HOLD_LAG);
        let gain = if first_look { 1.0 } else { hold_gain };
        let xi_plant = m.xi_seen + gain * (measured - m.xi_seen);
        // A change counts as a transformation only near the branch the model knows: the
        // estimate also drifts a little with temperature where the plant's stiffness or
        // expansion differ from the model's.
        let k = &mut m.kin;
        let near_heating = s.t_hot > k.t_heat(s.xi_observed) - LEARN_WINDOW;
        let near_cooling = s.t_cold < k.t_cool(s.xi_observed) + LEARN_WINDOW;
        if xi_plant < s.xi_observed - XI_TOLERANCE && near_heating {
            // the plant moved along its heating branch, at the hottest temperature it saw
            let first = (!s.heat_point.0.is_nan()).then_some(s.heat_point);
            k.fit_heating(first, s.t_hot, xi_plant);
            s.heat_point = (s.t_hot, xi_plant);
        } else if xi_plant > s.xi_observed + XI_TOLERANCE && near_cooling {
            let first = (!s.cool_point.0.is_nan()).then_some(s.cool_point);
            k.fit_cooling(first, s.t_cold, xi_plant);
            s.cool_point = (s.t_cold, xi_plant);
        } else if m.xi_seen < s.xi_observed - XI_TOLERANCE
            && (measured - s.xi_observed).abs() <= XI_TOLERANCE
        {
            // the model lifted, the plant did not: its heating branch lies hotter than the
            // temperature that failed, at the fraction the plant kept
            k.beta_a = k.beta_a.max(k.beta_a + s.t_hot - k.t_heat(s.xi_observed)) + MISS_STEP;
        } else if m.xi_seen > s.xi_observed + XI_TOLERANCE
            && (measured - s.xi_observed).abs() <= XI_TOLERANCE
        {
            k.beta_m = k.beta_m.min(k.beta_m + s.t_cold - k.t_cool(s.xi_observed)) - MISS_STEP;
        }
        k.beta_a = k.beta_a.clamp(-BETA_MAX, BETA_MAX);
        k.beta_m = k.beta_m.clamp(-BETA_MAX, BETA_MAX);
        s.last_observation = ts;
        m.correct(xi_plant);
        s.xi_observed = xi_plant;
        s.t_hot = m.t_seen;
        s.t_cold = m.t_seen;
    }

    /// Steps 3–4: the inverse from the undelayed copy, the dwell, the scheduled feedback.
    fn decide(&mut self, ts: f64, inputs: TrackingInputs) -> (f64, SampleInfo) {
        let p = self.params;
        let dt = p.sample_period;
        let m = &self.model;
        let mut mv = self.inverse.solve(&m.kin, m.xi_now, inputs.phi_ref_deg);
        if p.approach_margin > 0.0 {
            mv = self.approach(ts, mv, inputs.phi_ref_deg);
        }
        let m = &self.model;
        let s = &mut self.state;
        let on_branch;
        let feedforward = match mv {
            Move::Heat { t, .. } | Move::Cool { t, .. } => {
                let heating = matches!(mv, Move::Heat { .. });
                if heating != s.heating || ts >= s.dwell_until {
                    s.integral = 0.0;
                    s.derivative = 0.0;
                }
                s.heating = heating;
                s.dwell_until = ts + p.dwell;
                s.dwell_temp = t;
                on_branch = true;
                t
            }
            Move::Hold(t) => {
                if ts < s.dwell_until {
                    on_branch = true;
                    s.dwell_temp
                } else {
                    on_branch = false;
                    t
                }
            }
        };
        // the part of the measurement the delayed copy does not explain, rad
        let error = (inputs.phi_deg - self.inverse.phi_eq(m.t_seen, m.xi_seen)).to_radians();
        let feedback = if on_branch && p.feedback {
            let g = gains_at(self.schedule, s.heating, m.xi_now);
            let de = if s.prev_error.is_nan() {
                0.0
            } else {
                error - s.prev_error
            };
            s.derivative =
                (p.derivative_filter * s.derivative + g.kd * de) / (p.derivative_filter + dt);
            let fb = g.kp * error + g.ki * s.integral + s.derivative;
            let unclamped = feedforward + fb;
            let pushes_up = g.ki * error > 0.0;
            let winding = (unclamped > p.t_max && pushes_up) || (unclamped < p.t_min && !pushes_up);
            if !winding {
                s.integral += error * dt;
            }
            fb
        } else {
            s.integral = 0.0;
            s.derivative = 0.0;
            0.0
        };
        s.prev_error = error;
        // the command that takes the model's wire to the inverse's temperature
        let drive = m
            .path
            .command_for(m.t_now, feedforward, dt, p.t_min, p.t_max);
        let cmd = (drive + feedback).clamp(p.t_min, p.t_max);
        (
            cmd,
            SampleInfo {
                feedforward,
                feedback,
            },
        )
    }
}
