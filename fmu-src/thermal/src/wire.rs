//! One wire's state and its time stepping.
//!
//! - Constant current, latent heat off: the ODE is linear with constant coefficients, so a
//!   step is the exact solution T(t+h) = T_ss + (T − T_ss) exp(−h/τ); any step sequence
//!   lands on the analytic curve to rounding.
//! - Latent heat on, or driver mode: n = ⌈h / h_max⌉ equal classical RK4 substeps on the
//!   specific enthalpy u = c T − L_h ξ (see [`crate::kinetics`]), h_max = min(τ, τ_d)/200.
//!   The truncation error is then far below anything a master's step choice could show,
//!   so results do not depend on the communication step beyond ~1e-9 K.
//!
//! ξ is frozen during a substep and updated by the play rule at its end, which is exact
//! while T moves monotonically within the substep.

use crate::driver::Driver;
use crate::kinetics::Enthalpy;
use crate::{ThermalError, ThermalParams};

/// What drives the wire over one step (held constant over the step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// the current through the wire, A (either sign heats alike)
    Current(f64),
    /// temperature command for the built-in driver, degC (see [`crate::driver`])
    Temperature(f64),
}

/// Everything an FMU reports after a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalOutputs {
    /// wire temperature, degC
    pub t_wire: f64,
    /// electrical resistance, Ω
    pub resistance: f64,
    /// Joule power i²R, W
    pub power: f64,
    /// current through the wire, A (the input, or what the driver delivers now)
    pub current: f64,
}

/// Substeps per shortest time constant; RK4's error then scales as (1/200)⁴.
const SUBSTEPS_PER_TAU: f64 = 200.0;

/// Most RK4 substeps one [`WireThermal::advance`] may take. At the default wire the substep
/// is 2 ms in driver mode (τ_d = 0.4 s) and 4.9 ms with latent heat, so this allows single
/// steps of 2000 s and more, far beyond a master's 1 ms..10 s, while bounding one call to
/// ~0.15 s of work (measured 155 ms) even when τ_d is made tiny mid-run (docs/model.md, "Work per step").
pub const MAX_SUBSTEPS: f64 = 1.0e6;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WireThermal {
    params: ThermalParams,
    enthalpy: Enthalpy,
    driver: Driver,
    /// Ω
    resistance: f64,
    /// h π d L, W/K
    conductance: f64,
    /// kg
    mass: f64,
    /// s
    tau: f64,
    /// longest RK4 substep in current mode / driver mode, s
    max_substep_current: f64,
    max_substep_driver: f64,
    /// wire temperature, degC
    pub(crate) t: f64,
    /// martensite fraction, dimensionless
    pub(crate) xi: f64,
    /// current through the wire since the last step, A
    pub(crate) current: f64,
}

impl WireThermal {
    /// A wire at `t_initial` (degC), carrying no current, on the major heating branch from
    /// full martensite (ξ = 1 below A_s).
    pub fn new(params: ThermalParams, t_initial: f64) -> Result<WireThermal, ThermalError> {
        params.validate()?;
        finite("initial temperature", t_initial)?;
        let enthalpy = Enthalpy::new(&params);
        let tau = params.time_constant();
        let xi = enthalpy.kinetics().play(1.0, t_initial).0;
        Ok(WireThermal {
            params,
            enthalpy,
            driver: Driver::new(&params),
            resistance: params.resistance(),
            conductance: params.conductance(),
            mass: params.thermal_mass() / params.heat_capacity,
            tau,
            max_substep_current: tau / SUBSTEPS_PER_TAU,
            max_substep_driver: tau.min(params.tau_drive) / SUBSTEPS_PER_TAU,
            t: t_initial,
            xi,
            current: 0.0,
        })
    }

    pub fn params(&self) -> &ThermalParams {
        &self.params
    }

    /// Martensite fraction, dimensionless (tracked even with latent heat off).
    pub fn xi(&self) -> f64 {
        self.xi
    }

    pub fn outputs(&self) -> ThermalOutputs {
        ThermalOutputs {
            t_wire: self.t,
            resistance: self.resistance,
            power: self.current * self.current * self.resistance,
            current: self.current,
        }
    }

    /// Longest step one [`WireThermal::advance`] takes with this kind of input, s
    /// ([`MAX_SUBSTEPS`] substeps; unbounded where the step is solved exactly).
    pub fn max_step(&self, input: Drive) -> f64 {
        match input {
            Drive::Current(_) if !self.params.latent_heat_enabled => f64::INFINITY,
            Drive::Current(_) => MAX_SUBSTEPS * self.max_substep_current,
            Drive::Temperature(_) => MAX_SUBSTEPS * self.max_substep_driver,
        }
    }

    /// Advances the wire by `h` seconds with `input` held. `h = 0` only refreshes the
    /// current for a new input (the driver's current depends on T_cmd without delay).
    /// A step beyond [`WireThermal::max_step`] is refused before any work
    /// ([`ThermalError::StepTooLong`]), leaving the wire unchanged.
    pub fn advance(&mut self, input: Drive, h: f64) -> Result<(), ThermalError> {
        if !(h.is_finite() && h >= 0.0) {
            return Err(ThermalError::BadStep(h));
        }
        let max = self.max_step(input);
        if h > max {
            return Err(ThermalError::StepTooLong { h, max });
        }
        match input {
            Drive::Current(i) => {
                finite("current", i)?;
                if h > 0.0 {
                    self.advance_current(i, h);
                }
                self.current = i;
            }
            Drive::Temperature(t_cmd) => {
                finite("temperature command", t_cmd)?;
                if h > 0.0 {
                    let driver = self.driver;
                    self.substeps(h, self.max_substep_driver, |t| driver.power(t_cmd, t));
                }
                self.current = (self.driver.power(t_cmd, self.t) / self.resistance).sqrt();
            }
        }
        Ok(())
    }

    fn advance_current(&mut self, i: f64, h: f64) {
        let power = i * i * self.resistance;
        if self.params.latent_heat_enabled {
            self.substeps(h, self.max_substep_current, |_| power);
            return;
        }
        let t_ss = self.params.t_ambient + power / self.conductance;
        // exp_m1 keeps full precision for h ≪ τ, where exp(−h/τ) is close to 1.
        self.t += (self.t - t_ss) * (-h / self.tau).exp_m1();
        self.xi = self.enthalpy.kinetics().play(self.xi, self.t).0;
    }

    /// Equal RK4 substeps covering `h`, with the Joule power `power(T)` in W.
    fn substeps(&mut self, h: f64, max_substep: f64, power: impl Fn(f64) -> f64) {
        let n = (h / max_substep).ceil().max(1.0);
        let dt = h / n;
        for _ in 0..n as u64 {
            self.rk4(dt, &power);
        }
    }

    fn rk4(&mut self, dt: f64, power: &impl Fn(f64) -> f64) {
        let xi0 = self.xi;
        let u0 = self.enthalpy.of(self.t, xi0);
        // du/dt, J/(kg s), at temperature t
        let rate = |t: f64| (power(t) - self.conductance * (t - self.params.t_ambient)) / self.mass;
        let temp = |u: f64, guess: f64| self.enthalpy.temperature(u, xi0, guess);
        let k1 = rate(self.t);
        let t2 = temp(u0 + 0.5 * dt * k1, self.t);
        let k2 = rate(t2);
        let t3 = temp(u0 + 0.5 * dt * k2, t2);
        let k3 = rate(t3);
        let t4 = temp(u0 + dt * k3, t3);
        let k4 = rate(t4);
        let u1 = u0 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        self.t = temp(u1, t4);
        self.xi = self.enthalpy.kinetics().play(xi0, self.t).0;
    }
}

fn finite(name: &'static str, value: f64) -> Result<(), ThermalError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ThermalError::NotFinite { name, value })
    }
}
