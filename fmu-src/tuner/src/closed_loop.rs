//! The nonlinear closed loop of the paper's Fig. 7, used to judge a gain set before it becomes
//! the default: the project's own feed-forward and PID law (`sma_control`, as in the PID FMU:
//! e = φ − φ_ref in rad, derivative on the measurement, conditional-integration anti-windup,
//! command clipped to [T_CMD_MIN, T_CMD_MAX]) driving the strain-coupled finger
//! (`sma_physics::Plant`, 0.4 s input delay), started cold at 32° (model note §5).
//!
//! Design-check settings: sample period `DT`, no derivative filter.

use sma_control::{FeedForward, Pid, PidParams, pid::PidInputs};
use sma_physics::statics::open_loop_sweep;
use sma_physics::{Mode, Params, Plant, table1};

use crate::gains_file::PidGains;

/// Controller sample period and plant step, s.
pub const DT: f64 = 5e-4;
/// Command limits, °C (no active cooling below ambient).
pub const T_CMD_MIN: f64 = 23.0;
pub const T_CMD_MAX: f64 = 120.0;
/// Start: cold (23 °C), fully martensitic, at 32° below the horizontal.
pub const T_START: f64 = 23.0;
pub const PHI_START_DEG: f64 = 32.0;

/// Result of one step response.
#[derive(Debug, Clone, Copy)]
pub struct StepResponse {
    /// Reference, deg.
    pub phi_ref: f64,
    /// Angle at the end, deg.
    pub phi_end: f64,
    /// Largest excursion past the reference (above it, i.e. φ < φ_ref), deg (≥ 0).
    pub overshoot: f64,
    /// Time after which |φ − φ_ref| stays within the band, s (None: outside at the end).
    pub settle_time: Option<f64>,
    /// Highest commanded temperature, °C.
    pub t_cmd_max: f64,
}

/// Which plant the loop runs on.
#[derive(Debug, Clone, Copy)]
pub struct LoopSetup {
    /// Model the feed-forward is computed from (the design model, 20° cold start).
    pub feed_forward: Params,
    /// The simulated plant (may differ from the design model, for robustness checks).
    pub plant: Params,
    /// Dynamic (inertia + damping) or quasi-static (the paper's open loop).
    pub mode: Mode,
}

impl LoopSetup {
    /// Feed-forward from `nominal`, plant = `nominal` started at 32° cold, dynamic.
    pub fn nominal(nominal: &Params) -> Self {
        Self {
            feed_forward: *nominal,
            plant: closed_loop_params(nominal),
            mode: Mode::Dynamic,
        }
    }
}

/// The closed-loop plant: `nominal` with the wire detwinned further so the cold equilibrium
/// at 23 °C is 32° (sma-physics `Params::phi0`; model note §5).
pub fn closed_loop_params(nominal: &Params) -> Params {
    Params {
        phi0: PHI_START_DEG,
        t_phi0: T_START,
        ..*nominal
    }
}

/// The feed-forward map: open-loop heating sweep of `p` through the Table I heating points,
/// keeping only points where the angle still falls (with LITERAL kinetics the finger sinks
/// again slightly above A_f by thermal expansion, which no inverse map can use).
pub fn feed_forward(p: &Params) -> Option<FeedForward> {
    let temps: Vec<f64> = table1::HEATING.iter().map(|&(t, _)| t).collect();
    let mut points: Vec<(f64, f64)> = Vec::with_capacity(temps.len());
    for s in open_loop_sweep(p, &temps) {
        if points.last().is_none_or(|&(_, phi)| s.phi_deg < phi) {
            points.push((s.t, s.phi_deg));
        }
    }
    FeedForward::from_open_loop(&points).ok()
}

/// Simulates a step to `phi_ref_deg` for `duration` s; `band` (deg) defines settling.
/// `None` if the plant, map or controller refuses its inputs.
pub fn step_response(
    setup: &LoopSetup,
    gains: &PidGains,
    phi_ref_deg: f64,
    duration: f64,
    band: f64,
) -> Option<StepResponse> {
    let ff = feed_forward(&setup.feed_forward)?;
    let mut plant = Plant::new(setup.plant, setup.mode, T_START).ok()?;
    let params = PidParams {
        kp: gains.kp,
        ki: gains.ki,
        kd: gains.kd,
        t_min: T_CMD_MIN,
        t_max: T_CMD_MAX,
        derivative_filter: 0.0,
        sample_period: DT,
    };
    let mut pid = Pid::new(params, 0.0, T_START).ok()?;
    let t_ff = ff.temperature_for(phi_ref_deg);
    let steps = (duration / DT).round() as usize;
    let (mut overshoot, mut t_cmd_max, mut last_outside) = (0.0_f64, f64::NEG_INFINITY, 0.0);
    for k in 0..steps {
        let t = k as f64 * DT;
        let phi = plant.outputs().phi_deg;
        overshoot = overshoot.max(phi_ref_deg - phi);
        if (phi - phi_ref_deg).abs() > band {
            last_outside = t;
        }
        let inputs = PidInputs {
            phi_ref_deg,
            phi_deg: phi,
            feedforward: t_ff,
        };
        let t_cmd = pid.advance(t, DT, inputs).ok()?;
        t_cmd_max = t_cmd_max.max(t_cmd);
        plant.advance(t_cmd, DT).ok()?;
    }
    let phi_end = plant.outputs().phi_deg;
    overshoot = overshoot.max(phi_ref_deg - phi_end);
    let settle_time = ((phi_end - phi_ref_deg).abs() <= band).then_some(last_outside + DT);
    Some(StepResponse {
        phi_ref: phi_ref_deg,
        phi_end,
        overshoot,
        settle_time,
        t_cmd_max,
    })
}
