//! The finger plant: delayed wire temperature → ξ (play rule) → stress → link motion.

use std::fmt;

use crate::delay::DelayLine;
use crate::integrate::{self, MechState};
use crate::model::Model;
use crate::params::{FIELDS, ParamError, Params};

/// Lowest accepted wire temperature (absolute zero), °C.
pub const T_MIN: f64 = -273.15;
/// Highest accepted wire temperature, °C (far above NiTi's melting point; keeps every
/// intermediate product finite).
pub const T_MAX: f64 = 1.0e4;

/// Longest accepted step, s (quasi-static mode, whose work does not grow with h).
pub const H_MAX: f64 = 1.0e4;

/// Most RK4 substeps one `advance` may take in dynamic mode. The substep is at most
/// 0.25 ms (4000 per simulated second at the default parameters) and at least 25 µs (the
/// [`crate::params::RATE_MAX`] floor), so this allows steps of 250 s at the defaults and
/// 25 s for the stiffest accepted set: far beyond any communication step a master uses
/// (1 ms..10 s), while one call stays around 0.1 s of work (measured 128 ms) (docs/model.md, "Work per step").
pub const MAX_SUBSTEPS: f64 = 1.0e6;

/// How the link responds to the tendon force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// eq. 7 with inertia and joint damping, integrated with RK4
    Dynamic,
    /// inertia dropped as in the paper: the link sits at the static equilibrium
    QuasiStatic,
}

/// Instantaneous plant outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs {
    /// link angle below the horizontal (positive down), deg
    pub phi_deg: f64,
    /// link angular rate, positive down, rad/s (0 in quasi-static mode)
    pub phi_dot: f64,
    /// martensite fraction ξ, dimensionless
    pub xi: f64,
    /// wire stress, tension only (0 when slack), Pa
    pub sigma: f64,
    /// total tendon force of all wires, N
    pub force: f64,
    /// wire temperature after the transport delay, °C
    pub t_wire_delayed: f64,
    /// tendon strain, dimensionless
    pub strain: f64,
}

/// Why a step was refused. The plant is unchanged when `InvalidStep`, `TooLong` or
/// `InvalidTemperature` is returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepError {
    /// step size not finite or not positive, s
    InvalidStep(f64),
    /// a step longer than [`Plant::max_step`] (`max`), s: a smaller one would be taken
    TooLong {
        /// the requested step, s
        h: f64,
        /// the longest step, s
        max: f64,
    },
    /// temperature NaN, infinite or outside [`T_MIN`, `T_MAX`], °C
    InvalidTemperature(f64),
    /// the state became non-finite (not reachable with validated parameters; sticky)
    NonFiniteState,
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::InvalidStep(h) => {
                write!(f, "invalid step size h = {h} s: must be finite and > 0")
            }
            StepError::TooLong { h, max } => write!(
                f,
                "step h = {h} s is longer than the largest step this plant takes in one call, {max} s ({MAX_SUBSTEPS:e} substeps)"
            ),
            StepError::InvalidTemperature(t) => {
                write!(
                    f,
                    "invalid wire temperature {t} °C: must be finite and in [{T_MIN}, {T_MAX}]"
                )
            }
            StepError::NonFiniteState => write!(f, "plant state became non-finite"),
        }
    }
}

impl std::error::Error for StepError {}

/// (hi, lo) + h as a renormalised double-double (Knuth's two-sum).
fn add_time(hi: f64, lo: f64, h: f64) -> (f64, f64) {
    let s = hi + h;
    let v = s - hi;
    let err = (hi - (s - v)) + (h - v);
    let lo = lo + err;
    let sum = s + lo;
    (sum, lo - (sum - s))
}

fn temperature_ok(t: f64) -> bool {
    (T_MIN..=T_MAX).contains(&t)
}

/// The SMA-actuated finger.
#[derive(Clone, Debug)]
pub struct Plant {
    pub(crate) params: Params,
    pub(crate) mode: Mode,
    pub(crate) model: Model,
    pub(crate) time: f64,
    /// low part of the time as a double-double (time + time_lo is the exact running sum of h
    /// to ~1e-32 relative), so `time` is the correctly rounded sum and does not drift
    pub(crate) time_lo: f64,
    pub(crate) mech: MechState,
    pub(crate) xi: f64,
    pub(crate) delay: DelayLine,
}

impl Plant {
    /// A plant at rest at time 0. The wire is taken to have been heated from fully martensitic
    /// to `t_wire_initial` (°C), so ξ starts on the heating branch (ξ = 1 below A_s), and the
    /// link starts at the static equilibrium for that state: `phi0` at `t_phi0`, within
    /// ≈0.016°/°C of it elsewhere below A_s. The delay line holds `t_wire_initial` for all
    /// past times.
    pub fn new(params: Params, mode: Mode, t_wire_initial: f64) -> Result<Plant, ParamError> {
        params.validate()?;
        if !temperature_ok(t_wire_initial) {
            return Err(ParamError {
                field: "t_wire_initial",
                value: t_wire_initial,
                reason: "must be finite and in [-273.15, 1e4] °C",
                other: None,
            });
        }
        let model = Model::new(&params);
        let xi = model.kin.update(1.0, t_wire_initial);
        let phi = model.equilibrium(t_wire_initial, xi);
        Ok(Plant {
            params,
            mode,
            model,
            time: 0.0,
            time_lo: 0.0,
            mech: MechState { phi, omega: 0.0 },
            xi,
            delay: DelayLine::new(t_wire_initial),
        })
    }

    /// Advances by `h` seconds with the wire temperature `t_wire` (°C) applied over
    /// [t, t + h). Internally steps to every delayed-input breakpoint, so the result does not
    /// depend on how a run is cut into calls. Never allocates.
    pub fn advance(&mut self, t_wire: f64, h: f64) -> Result<(), StepError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(StepError::InvalidStep(h));
        }
        let max = self.max_step();
        if h > max {
            return Err(StepError::TooLong { h, max });
        }
        if !temperature_ok(t_wire) {
            return Err(StepError::InvalidTemperature(t_wire));
        }
        let (t_end, t_end_lo) = add_time(self.time, self.time_lo, h);
        if !t_end.is_finite() {
            return Err(StepError::InvalidStep(h));
        }
        if !self.state_is_finite() {
            return Err(StepError::NonFiniteState);
        }
        self.delay.push(self.time, self.params.delay, t_wire);
        loop {
            while let Some(u) = self.delay.pop_due(self.time) {
                self.apply_delayed(u);
            }
            if self.time >= t_end {
                break;
            }
            let seg_end = match self.delay.next_due() {
                Some(due) if due < t_end => due,
                _ => t_end,
            };
            if self.mode == Mode::Dynamic {
                let len = seg_end - self.time;
                self.mech =
                    integrate::segment(&self.model, self.delay.current(), self.xi, self.mech, len);
            }
            self.time = seg_end;
        }
        self.time_lo = t_end_lo;
        if self.state_is_finite() {
            Ok(())
        } else {
            Err(StepError::NonFiniteState)
        }
    }

    /// The delayed temperature jumps to `u`: update ξ, and in quasi-static mode the angle.
    fn apply_delayed(&mut self, u: f64) {
        self.xi = self.model.kin.update(self.xi, u);
        if self.mode == Mode::QuasiStatic {
            self.mech = MechState {
                phi: self.model.equilibrium(u, self.xi),
                omega: 0.0,
            };
        }
    }

    fn state_is_finite(&self) -> bool {
        self.time.is_finite()
            && self.mech.phi.is_finite()
            && self.mech.omega.is_finite()
            && self.xi.is_finite()
    }

    /// Current outputs.
    pub fn outputs(&self) -> Outputs {
        let t = self.delay.current();
        let strain = self.model.finger.strain(self.mech.phi);
        let sigma = self.model.wire.stress(strain, t, self.xi).max(0.0);
        Outputs {
            phi_deg: self.mech.phi.to_degrees(),
            phi_dot: self.mech.omega,
            xi: self.xi,
            sigma,
            force: self.params.wire.count * self.params.wire_area() * sigma,
            t_wire_delayed: t,
            strain,
        }
    }

    /// Simulation time, s: the correctly rounded sum of all `h` (compensated, so steps of
    /// 1e-4 reach 0.5 exactly after 5000 calls, like steps of 1e-2 after 50).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Parameters in force.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Integration mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Changes tunable parameters during a run (`finger.damping_ratio`,
    /// `finger.load_torque`). Any other difference, or an invalid set, is refused and the
    /// plant is left unchanged. In quasi-static mode the angle moves to the new equilibrium.
    pub fn set_params(&mut self, p: Params) -> Result<(), ParamError> {
        p.validate()?;
        if let Some(i) = self.params.first_fixed_difference(&p) {
            return Err(ParamError {
                field: FIELDS[i].name,
                value: p.to_array()[i],
                reason: "cannot change during a run (only finger.damping_ratio and finger.load_torque can)",
                other: Some(("value in force", self.params.to_array()[i])),
            });
        }
        self.params = p;
        self.model = Model::new(&p);
        if self.mode == Mode::QuasiStatic {
            let u = self.delay.current();
            self.mech = MechState {
                phi: self.model.equilibrium(u, self.xi),
                omega: 0.0,
            };
        }
        Ok(())
    }

    /// Pending input changes in the delay line (≤ [`crate::DELAY_CAPACITY`]).
    pub fn pending_inputs(&self) -> usize {
        self.delay.len()
    }

    /// How often the delay line had to merge input changes since construction (0 means
    /// the delay has been exact).
    pub fn delay_merges(&self) -> u64 {
        self.delay.merges()
    }

    /// Longest step one [`Plant::advance`] takes, s: [`MAX_SUBSTEPS`] substeps in dynamic
    /// mode, never more than [`H_MAX`].
    pub fn max_step(&self) -> f64 {
        match self.mode {
            Mode::Dynamic => (MAX_SUBSTEPS * self.model.dt_max).min(H_MAX),
            Mode::QuasiStatic => H_MAX,
        }
    }

    /// Largest internal substep used in dynamic mode, s.
    pub fn max_substep(&self) -> f64 {
        self.model.dt_max
    }
}
