//! Sampled PID with a filtered derivative on the measurement and conditional-integration
//! anti-windup.
//!
//! Why these choices:
//! - The derivative acts on the measured angle, not the error, so a reference step gives no
//!   derivative kick (the paper's responses start without one).
//! - Integration stops while the command sits at a limit and the error would push it further:
//!   the wire cannot be cooled below ambient, so a wound-up integral would otherwise hold
//!   the finger high long after the error changed sign.
//! - Samples fall on the fixed grid `t0 + k·sample_period`, independent of the master's
//!   communication steps, so the controller output does not depend on how the master steps.

use std::fmt;

/// Most samples one [`Pid::advance`] runs. At the default 10 ms sample period that is a
/// 10^4 s step, and a 1 s step even at the smallest declared period (1 µs); one call stays
/// in the milliseconds (docs/model.md, "Work per step"). A longer step is refused with
/// [`PidError::TooManySamples`] before any sample is taken.
pub const MAX_SAMPLES_PER_STEP: f64 = 1.0e6;

/// Tuning and limits of the controller. Gains act on e = φ − φ_ref in rad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidParams {
    /// proportional gain, degC/rad
    pub kp: f64,
    /// integral gain, degC/(rad·s)
    pub ki: f64,
    /// derivative gain, degC·s/rad
    pub kd: f64,
    /// lowest temperature command, degC (no active cooling: ambient)
    pub t_min: f64,
    /// highest temperature command, degC (protects the wire)
    pub t_max: f64,
    /// time constant of the first-order derivative filter, s (0 = unfiltered)
    pub derivative_filter: f64,
    /// sample period of the controller, s
    pub sample_period: f64,
}

/// Why parameters were refused.
#[derive(Clone, Debug, PartialEq)]
pub enum PidError {
    NotFinite(&'static str),
    LimitsReversed {
        t_min: f64,
        t_max: f64,
    },
    NegativeFilter(f64),
    NonPositiveSamplePeriod(f64),
    BadInput(&'static str),
    /// a step that spans more than [`MAX_SAMPLES_PER_STEP`] samples: `h` and the longest
    /// step that would be taken, s
    TooManySamples {
        h: f64,
        max: f64,
    },
}

impl fmt::Display for PidError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PidError::NotFinite(name) => write!(f, "PID parameter {name} is not finite"),
            PidError::LimitsReversed { t_min, t_max } => {
                write!(f, "T_min ({t_min} degC) must be below T_max ({t_max} degC)")
            }
            PidError::NegativeFilter(v) => {
                write!(f, "derivative filter time constant must be >= 0 s, got {v}")
            }
            PidError::NonPositiveSamplePeriod(v) => {
                write!(f, "sample period must be > 0 s, got {v}")
            }
            PidError::BadInput(name) => write!(f, "PID input {name} is not finite"),
            PidError::TooManySamples { h, max } => write!(
                f,
                "step h = {h} s spans more than {MAX_SAMPLES_PER_STEP:e} controller samples; the longest step is {max} s"
            ),
        }
    }
}

impl std::error::Error for PidError {}

impl PidParams {
    pub fn validate(&self) -> Result<(), PidError> {
        let named = [
            ("Kp", self.kp),
            ("Ki", self.ki),
            ("Kd", self.kd),
            ("T_min", self.t_min),
            ("T_max", self.t_max),
            ("derivative_filter", self.derivative_filter),
            ("sample_period", self.sample_period),
        ];
        if let Some((name, _)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Err(PidError::NotFinite(name));
        }
        if self.t_min >= self.t_max {
            return Err(PidError::LimitsReversed {
                t_min: self.t_min,
                t_max: self.t_max,
            });
        }
        if self.derivative_filter < 0.0 {
            return Err(PidError::NegativeFilter(self.derivative_filter));
        }
        if self.sample_period <= 0.0 {
            return Err(PidError::NonPositiveSamplePeriod(self.sample_period));
        }
        Ok(())
    }
}

/// The controller's memory; plain data so an FMU can snapshot it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidState {
    /// start of the sample grid, s
    pub t0: f64,
    /// index of the next sample on the grid
    pub next_sample: u64,
    /// integral of the error, rad·s
    pub integral: f64,
    /// filtered derivative term, degC
    pub derivative: f64,
    /// measured angle at the previous sample, rad (NaN before the first sample)
    pub prev_phi: f64,
    /// command held since the last sample, degC
    pub output: f64,
}

/// A sampled PID; call [`Pid::advance`] once per communication step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pid {
    params: PidParams,
    state: PidState,
}

/// Inputs held over one communication step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidInputs {
    /// reference angle below the horizontal, deg
    pub phi_ref_deg: f64,
    /// measured angle below the horizontal, deg
    pub phi_deg: f64,
    /// feed-forward temperature, degC (0 when feed-forward is off)
    pub feedforward: f64,
}

impl Pid {
    /// A controller whose sample grid starts at `t0`, s; its first command is `initial_output`
    /// clamped to the limits.
    pub fn new(params: PidParams, t0: f64, initial_output: f64) -> Result<Pid, PidError> {
        params.validate()?;
        if !t0.is_finite() || !initial_output.is_finite() {
            return Err(PidError::BadInput("start time or initial output"));
        }
        Ok(Pid {
            params,
            state: PidState {
                t0,
                next_sample: 0,
                integral: 0.0,
                derivative: 0.0,
                prev_phi: f64::NAN,
                output: initial_output.clamp(params.t_min, params.t_max),
            },
        })
    }

    /// Rebuilds a controller from a snapshot.
    pub fn from_state(params: PidParams, state: PidState) -> Result<Pid, PidError> {
        params.validate()?;
        Ok(Pid { params, state })
    }

    pub fn params(&self) -> &PidParams {
        &self.params
    }

    pub fn state(&self) -> &PidState {
        &self.state
    }

    /// Replaces the tuning mid-run (tunable parameters); the memory is kept.
    pub fn set_params(&mut self, params: PidParams) -> Result<(), PidError> {
        params.validate()?;
        // A new sample period restarts the grid at the next sample, so samples stay evenly spaced.
        if params.sample_period != self.params.sample_period {
            let next = self.sample_time(self.state.next_sample);
            self.state.t0 = next;
            self.state.next_sample = 0;
        }
        self.params = params;
        Ok(())
    }

    /// The command currently held, degC.
    pub fn output(&self) -> f64 {
        self.state.output
    }

    /// Runs every sample in [t, t + h) with the inputs held, and returns the command, degC.
    pub fn advance(&mut self, t: f64, h: f64, inputs: PidInputs) -> Result<f64, PidError> {
        if !inputs.phi_ref_deg.is_finite() {
            return Err(PidError::BadInput("phi_ref"));
        }
        if !inputs.phi_deg.is_finite() {
            return Err(PidError::BadInput("phi"));
        }
        if !inputs.feedforward.is_finite() {
            return Err(PidError::BadInput("feed-forward temperature"));
        }
        // A sample within a millionth of a step of the step's end belongs to the next step:
        // masters that accumulate time (ecos: t += h) drift by many ULPs over a long run.
        let end = t + h - 1e-6 * h;
        let due = (end - self.sample_time(self.state.next_sample)) / self.params.sample_period;
        if due > MAX_SAMPLES_PER_STEP {
            return Err(PidError::TooManySamples {
                h,
                max: MAX_SAMPLES_PER_STEP * self.params.sample_period,
            });
        }
        while self.sample_time(self.state.next_sample) < end {
            self.sample(inputs);
            self.state.next_sample += 1;
        }
        Ok(self.state.output)
    }

    fn sample_time(&self, k: u64) -> f64 {
        self.state.t0 + k as f64 * self.params.sample_period
    }

    fn sample(&mut self, inputs: PidInputs) {
        let p = &self.params;
        let s = &mut self.state;
        let ts = p.sample_period;
        let phi = inputs.phi_deg.to_radians();
        let error = phi - inputs.phi_ref_deg.to_radians();
        let dphi = if s.prev_phi.is_nan() {
            0.0
        } else {
            phi - s.prev_phi
        };
        // Backward Euler of  Tf·dD/dt + D = Kd·dφ/dt: stable for every Tf >= 0.
        s.derivative =
            (p.derivative_filter * s.derivative + p.kd * dphi) / (p.derivative_filter + ts);
        s.prev_phi = phi;
        let unclamped = inputs.feedforward + p.kp * error + p.ki * s.integral + s.derivative;
        let output = unclamped.clamp(p.t_min, p.t_max);
        let pushes_up = p.ki * error > 0.0;
        let winding_up = (unclamped > p.t_max && pushes_up) || (unclamped < p.t_min && !pushes_up);
        if !winding_up {
            s.integral += error * ts;
        }
        s.output = output;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> PidParams {
        PidParams {
            kp: 2.0,
            ki: 5.0,
            kd: 0.1,
            t_min: 23.0,
            t_max: 120.0,
            derivative_filter: 0.05,
            sample_period: 0.01,
        }
    }

    fn inputs(phi_ref: f64, phi: f64) -> PidInputs {
        PidInputs {
            phi_ref_deg: phi_ref,
            phi_deg: phi,
            feedforward: 60.0,
        }
    }

    #[test]
    fn error_sign_heats_a_finger_that_hangs_too_low() {
        let mut pid = Pid::new(params(), 0.0, 23.0).expect("valid");
        let t = pid.advance(0.0, 0.01, inputs(10.0, 15.0)).expect("finite");
        assert!(t > 60.0, "too low -> hotter than feed-forward, got {t}");
        let mut pid = Pid::new(params(), 0.0, 23.0).expect("valid");
        let t = pid.advance(0.0, 0.01, inputs(10.0, 5.0)).expect("finite");
        assert!(t < 60.0, "too high -> cooler than feed-forward, got {t}");
    }

    #[test]
    fn pure_integral_ramps_at_ki_times_error() {
        let p = PidParams {
            kp: 0.0,
            kd: 0.0,
            ..params()
        };
        let mut pid = Pid::new(p, 0.0, 23.0).expect("valid");
        let e = 1.0f64.to_radians();
        let mut t = 0.0;
        for _ in 0..100 {
            pid.advance(t, 0.01, inputs(10.0, 11.0)).expect("finite");
            t += 0.01;
        }
        // 100 samples; the last one uses the integral of the 99 before it.
        let expected = 60.0 + p.ki * e * 0.99;
        assert!((pid.output() - expected).abs() < 1e-9, "{}", pid.output());
    }

    #[test]
    fn output_does_not_depend_on_the_communication_step() {
        let run = |h: f64, n: usize| {
            let mut pid = Pid::new(params(), 0.0, 23.0).expect("valid");
            for k in 0..n {
                let t = k as f64 * h;
                let phi = 15.0 - (t * 10.0).floor() * 0.5; // changes every 0.1 s
                pid.advance(t, h, inputs(10.0, phi)).expect("finite");
            }
            pid.output()
        };
        let a = run(0.001, 2000);
        let b = run(0.01, 200);
        let c = run(0.05, 40);
        assert_eq!(a, b);
        assert_eq!(b, c);
    }

    #[test]
    fn anti_windup_stops_the_integral_at_the_limit() {
        let mut pid = Pid::new(params(), 0.0, 23.0).expect("valid");
        let mut t = 0.0;
        // Saturation needs Ki·∫e ≈ 120 − 60 − Kp·e ≈ 58 degC, i.e. ∫e ≈ 11.6 rad·s (11 s).
        for _ in 0..3000 {
            pid.advance(t, 0.01, inputs(0.0, 60.0)).expect("finite");
            t += 0.01;
        }
        assert_eq!(pid.output(), 120.0);
        let held = pid.state().integral;
        assert!(held < 11.7, "integral wound up to {held} rad·s");
        // Once the error reverses, the command leaves the limit within a few samples.
        for _ in 0..20 {
            pid.advance(t, 0.01, inputs(10.0, 5.0)).expect("finite");
            t += 0.01;
        }
        assert!(pid.output() < 120.0);
    }

    #[test]
    fn derivative_has_no_kick_on_a_reference_step() {
        let mut pid = Pid::new(params(), 0.0, 23.0).expect("valid");
        pid.advance(0.0, 0.01, inputs(10.0, 10.0)).expect("finite");
        pid.advance(0.01, 0.01, inputs(20.0, 10.0)).expect("finite");
        assert_eq!(pid.state().derivative, 0.0);
    }

    #[test]
    fn a_step_beyond_the_sample_cap_is_refused_before_any_sample() {
        let p = PidParams {
            sample_period: 1e-6,
            ..params()
        };
        let mut pid = Pid::new(p, 0.0, 23.0).expect("valid");
        pid.advance(0.0, 1e-3, inputs(10.0, 15.0))
            .expect("1000 samples");
        let before = *pid.state();
        let e = pid.advance(1e-3, 10.0, inputs(10.0, 15.0));
        assert_eq!(e, Err(PidError::TooManySamples { h: 10.0, max: 1.0 }));
        assert_eq!(*pid.state(), before, "no sample was taken");
        // the cap never bites at the default 10 ms period, even for a 10^3 s step
        let mut pid = Pid::new(params(), 0.0, 23.0).expect("valid");
        pid.advance(0.0, 1e3, inputs(10.0, 15.0))
            .expect("10^5 samples");
    }

    #[test]
    fn bad_parameters_and_inputs_are_errors() {
        let bad = PidParams {
            t_min: 130.0,
            ..params()
        };
        assert!(matches!(
            Pid::new(bad, 0.0, 23.0),
            Err(PidError::LimitsReversed { .. })
        ));
        let bad = PidParams {
            sample_period: 0.0,
            ..params()
        };
        assert!(matches!(
            Pid::new(bad, 0.0, 23.0),
            Err(PidError::NonPositiveSamplePeriod(_))
        ));
        let bad = PidParams {
            ki: f64::NAN,
            ..params()
        };
        assert_eq!(Pid::new(bad, 0.0, 23.0), Err(PidError::NotFinite("Ki")));
        let mut pid = Pid::new(params(), 0.0, 23.0).expect("valid");
        assert_eq!(
            pid.advance(0.0, 0.01, inputs(f64::NAN, 1.0)),
            Err(PidError::BadInput("phi_ref"))
        );
    }
}
