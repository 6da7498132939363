//! SmaPid: the paper's LMI-tuned PID with the feed-forward pre-compensator (Fig. 7).
//!
//! T_cmd = T_ff(phi_ref) + Kp·e + Ki·∫e + D, with e = phi − phi_ref in rad (positive when
//! the finger hangs too low, so heating lifts it), clamped to [T_min, T_max]. The default
//! gains are the tuner's (`sma_control::tuned_gains`). The feed-forward is the inverse of the
//! open-loop map of the calibrated finger at the Table I heating points.

use fmi2::decl::{DefaultExperiment, ModelDecl};
use fmi2::model::{StepOutcome, StepResult};
use fmi2::snapshot::{Reader, Writer};
use fmi2::{Model, Variables};
use sma_control::pid::{PidError, PidInputs, PidState};
use sma_control::{FeedForward, Pid, PidParams, tuned_gains};
use sma_physics::{Params, statics, table1};

use crate::units;

fmi2::variables! {
    /// Every variable of SmaPid.fmu, in modelDescription.xml order.
    pub struct PidVars {
        /// reference angle below the horizontal, deg
        phi_ref: Real { vr: 0, causality: Input, variability: Continuous, start: 20.0, unit: "deg" },
        /// measured angle below the horizontal, deg
        phi: Real { vr: 1, causality: Input, variability: Continuous, start: 20.0, unit: "deg" },
        /// wire temperature command, degC
        T_cmd: Real { vr: 10, causality: Output, variability: Discrete, initial: Calculated, unit: "degC", deps: None },
        /// feed-forward part of the command (0 when feed-forward is off), degC
        T_ff: Real { vr: 11, causality: Output, variability: Discrete, initial: Calculated, unit: "degC", deps: None },
        /// proportional gain on e = phi - phi_ref in rad, K/rad
        Kp: Real { vr: 100, causality: Parameter, variability: Tunable, initial: Exact, start: tuned_gains::KP, unit: "K/rad" },
        /// integral gain, K/(rad.s)
        Ki: Real { vr: 101, causality: Parameter, variability: Tunable, initial: Exact, start: tuned_gains::KI, unit: "K/(rad.s)" },
        /// derivative gain (on the measured angle), K.s/rad
        Kd: Real { vr: 102, causality: Parameter, variability: Tunable, initial: Exact, start: tuned_gains::KD, unit: "K.s/rad" },
        /// lowest command, degC (the wire cannot be cooled below ambient)
        T_min: Real { vr: 103, causality: Parameter, variability: Tunable, initial: Exact, start: 23.0, unit: "degC" },
        /// highest command, degC (protects the wire)
        T_max: Real { vr: 104, causality: Parameter, variability: Tunable, initial: Exact, start: 120.0, unit: "degC" },
        /// time constant of the derivative filter, s
        T_filter: Real { vr: 105, causality: Parameter, variability: Tunable, initial: Exact, start: 0.05, unit: "s", min: 0.0 },
        /// sample period of the controller, s
        sample_period: Real { vr: 106, causality: Parameter, variability: Fixed, initial: Exact, start: 0.01, unit: "s", min: 1e-6 },
        /// add the open-loop pre-compensator T_ff(phi_ref) to the PID output
        feedforward: Boolean { vr: 200, causality: Parameter, variability: Tunable, initial: Exact, start: true },
    }
}

/// The one declaration of SmaPid.fmu.
pub static DECL: ModelDecl = ModelDecl {
    model_identifier: "SmaPid",
    model_name: "SmaPid",
    description: "Sampled PID with feed-forward pre-compensator for the SMA finger; gains tuned by LQR posed as LMIs",
    version: env!("CARGO_PKG_VERSION"),
    units: &[
        units::DEG,
        units::DEG_C,
        units::K_PER_RAD,
        units::K_PER_RAD_S,
        units::K_S_PER_RAD,
        units::S,
    ],
    log_categories: fmi2::STANDARD_LOG_CATEGORIES,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 20.0,
        step_size: 1e-3,
    },
    variables: <PidVars as Variables>::TABLE,
};

/// GUID of SmaPid.fmu, derived from [`DECL`].
pub static GUID: [u8; 39] = fmi2::decl::guid(&DECL);

/// The inverse open-loop map: the calibrated finger's quasi-static angle along the heating
/// branch from cold, at the Table I heating temperatures (the paper's operating points).
pub fn feedforward_map() -> Result<FeedForward, String> {
    let temps = table1::HEATING.map(|(t, _)| t);
    let points: Vec<(f64, f64)> = statics::open_loop_sweep(&Params::calibrated(), &temps)
        .iter()
        .map(|p| (p.t, p.phi_deg))
        .collect();
    FeedForward::from_open_loop(&points).map_err(|e| e.to_string())
}

fn pid_params(v: &PidVars) -> PidParams {
    PidParams {
        kp: v.Kp,
        ki: v.Ki,
        kd: v.Kd,
        t_min: v.T_min,
        t_max: v.T_max,
        derivative_filter: v.T_filter,
        sample_period: v.sample_period,
    }
}

/// The controller behind SmaPid.fmu.
pub struct PidController {
    pid: Pid,
    map: FeedForward,
}

/// The feed-forward temperature, degC (0 when feed-forward is off).
fn feedforward(map: &FeedForward, v: &PidVars) -> f64 {
    if v.feedforward {
        map.temperature_for(v.phi_ref)
    } else {
        0.0
    }
}

impl PidController {
    fn inputs(&self, v: &PidVars) -> PidInputs {
        PidInputs {
            phi_ref_deg: v.phi_ref,
            phi_deg: v.phi,
            feedforward: feedforward(&self.map, v),
        }
    }
}

impl Model for PidController {
    type Vars = PidVars;
    const DECL: &'static ModelDecl = &DECL;
    const GUID: &'static [u8; 39] = &GUID;

    fn initialize(vars: &mut PidVars, start_time: f64) -> Result<PidController, String> {
        let map = feedforward_map()?;
        let params = pid_params(vars);
        // Until the first sample the command is what that sample will ask for with an empty
        // integral: feed-forward plus the proportional term.
        let t_ff = feedforward(&map, vars);
        let error = (vars.phi - vars.phi_ref).to_radians();
        let initial = t_ff + params.kp * error;
        let pid = Pid::new(params, start_time, initial).map_err(|e| e.to_string())?;
        vars.T_cmd = pid.output();
        vars.T_ff = t_ff;
        Ok(PidController { pid, map })
    }

    fn do_step(&mut self, vars: &mut PidVars, t: f64, h: f64) -> StepResult {
        let inputs = self.inputs(vars);
        vars.T_cmd = match self.pid.advance(t, h, inputs) {
            Ok(cmd) => cmd,
            // Refused before any sample: the controller is still at t.
            Err(e @ PidError::TooManySamples { .. }) => {
                return Ok(StepOutcome::Discard {
                    reached: t,
                    why: e.to_string(),
                });
            }
            Err(e) => return Err(e.to_string()),
        };
        vars.T_ff = inputs.feedforward;
        Ok(StepOutcome::Ok)
    }

    /// T_cmd and T_ff are held between samples, so new gains act at the next sample and
    /// there is nothing to republish.
    fn tunables_changed(&mut self, vars: &mut PidVars) -> Result<(), String> {
        self.pid
            .set_params(pid_params(vars))
            .map_err(|e| e.to_string())
    }

    fn save(&self, w: &mut Writer) {
        let s = self.pid.state();
        w.f64(s.t0);
        w.u64(s.next_sample);
        w.f64(s.integral);
        w.f64(s.derivative);
        w.f64(s.prev_phi);
        w.f64(s.output);
    }

    fn load(vars: &PidVars, r: &mut Reader) -> Result<PidController, String> {
        let state = PidState {
            t0: r.finite_f64()?,
            next_sample: r.u64()?,
            integral: r.finite_f64()?,
            derivative: r.finite_f64()?,
            // NaN marks "no sample yet", so it is the one non-finite value allowed here.
            prev_phi: r.f64()?,
            output: r.finite_f64()?,
        };
        if state.prev_phi.is_infinite() {
            return Err("FMU state holds an infinite previous angle".into());
        }
        let pid = Pid::from_state(pid_params(vars), state).map_err(|e| e.to_string())?;
        Ok(PidController {
            pid,
            map: feedforward_map()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_declaration_passes_the_layer_checks() {
        fmi2::check_model::<PidController>().expect("valid declaration");
    }

    #[test]
    fn feedforward_inverts_the_open_loop_map() {
        let map = feedforward_map().expect("monotonic map");
        assert!((map.temperature_for(20.0) - 33.0).abs() < 1e-9);
        assert!((map.temperature_for(5.0) - 91.5).abs() < 1e-9);
        assert_eq!(
            map.temperature_for(32.0),
            33.0,
            "clamped beyond the cold end"
        );
        let t10 = map.temperature_for(10.0);
        assert!((67.42..73.0).contains(&t10), "{t10}");
    }

    #[test]
    fn default_gains_are_the_tuners() {
        let v = PidVars::start();
        assert_eq!(
            (v.Kp, v.Ki, v.Kd),
            (tuned_gains::KP, tuned_gains::KI, tuned_gains::KD)
        );
    }

    #[test]
    fn a_low_finger_is_heated_above_the_feedforward() {
        let mut v = PidVars::start();
        v.phi_ref = 10.0;
        v.phi = 15.0;
        let mut c = PidController::initialize(&mut v, 0.0).expect("valid");
        let mut t = 0.0;
        for _ in 0..100 {
            c.do_step(&mut v, t, 0.01).expect("step");
            t += 0.01;
        }
        assert!(v.T_cmd > v.T_ff, "{} vs {}", v.T_cmd, v.T_ff);
    }
}
