//! The internal copy of the finger: fed with the controller's own commands, once without the
//! transport delay (`now`: what the wire does now) and once with it (`seen`: what the sensor
//! shows now). Quasi-static: the link sits at its static equilibrium, which the plant reaches
//! within ≈0.1 s of a temperature change (critically damped hot mode); the observer waits for
//! that before it compares.
//!
//! Commands change only at samples, so the delayed copy needs the last ⌈D/Ts⌉ + 1 commands:
//! a ring of [`MAX_PENDING`] entries, allocated once.
//!
//! Optionally a heat path sits between the command and the wire ([`HeatPath`], off by
//! default): the law of SmaWireThermal's driver, first order towards the command with
//! τ_drive, cooling no faster than the wire's passive τ towards ambient.

use super::kinetics::Kinetics;

/// A change of the delayed copy's ξ beyond this restarts the observer's quiet time.
const TRANSFORM_EVENT: f64 = 1e-4;

/// Most commands in flight (delay / sample period + 2 must not exceed it).
pub const MAX_PENDING: usize = 4096;

/// The heat path from the command to the wire (SmaWireThermal in driver mode): the wire
/// follows the command with time constant `tau_drive`, and cools no faster than passively
/// towards `t_ambient` with `tau_passive`. `tau_drive` = 0: none, the wire is at the command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeatPath {
    /// driver time constant, s (0: no heat path)
    pub tau_drive: f64,
    /// passive cooling time constant of the wire, ρ c d / (4 h), s (0: not limited)
    pub tau_passive: f64,
    /// ambient temperature, °C
    pub t_ambient: f64,
}

impl HeatPath {
    /// No heat path: the wire is at the command.
    pub const NONE: HeatPath = HeatPath {
        tau_drive: 0.0,
        tau_passive: 0.0,
        t_ambient: 23.0,
    };

    /// Whether there is a heat path.
    pub fn is_on(&self) -> bool {
        self.tau_drive > 0.0
    }

    /// Wire temperature after `dt` s at command `u`, from `w` (°C).
    pub fn step(&self, w: f64, u: f64, dt: f64) -> f64 {
        if !self.is_on() {
            return u;
        }
        let driven = u + (w - u) * (-dt / self.tau_drive).exp();
        if u >= w || self.tau_passive <= 0.0 {
            return driven;
        }
        let passive = self.t_ambient + (w - self.t_ambient) * (-dt / self.tau_passive).exp();
        driven.max(passive)
    }

    /// The command that brings the wire from `w` to `target` (°C) in one sample of `dt` s if
    /// the limits allow (dead-beat on the driver's first order).
    pub fn command_for(&self, w: f64, target: f64, dt: f64, t_min: f64, t_max: f64) -> f64 {
        if !self.is_on() {
            return target.clamp(t_min, t_max);
        }
        let e = (-dt / self.tau_drive).exp();
        (w + (target - w) / (1.0 - e)).clamp(t_min, t_max)
    }
}

/// Memory of the internal model (plain data, all of it in the FMU state).
#[derive(Clone, Debug, PartialEq)]
pub struct InternalModel {
    /// kinetics with the learnt branch offsets
    pub kin: Kinetics,
    /// heat path between command and wire
    pub path: HeatPath,
    /// sample period, s
    pub dt: f64,
    /// delay in sample periods, D / Ts
    pub delay_samples: f64,
    /// commands issued so far (the next one gets this index)
    pub issued: u64,
    /// commands the delayed copy has applied
    pub applied: u64,
    /// the last `MAX_PENDING` commands, command j at j mod MAX_PENDING, °C
    pub ring: Vec<f64>,
    /// fraction of the undelayed copy (all commands applied)
    pub xi_now: f64,
    /// wire temperature of the undelayed copy, °C
    pub t_now: f64,
    /// last command, °C
    pub u_now: f64,
    /// fraction of the delayed copy
    pub xi_seen: f64,
    /// wire temperature of the delayed copy, °C
    pub t_seen: f64,
    /// delayed command in force, °C
    pub u_seen: f64,
}

/// What applying the due commands did to the delayed copy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeenChange {
    /// ξ of the delayed copy changed
    pub transformed: bool,
    /// largest temperature jump among the applied commands, °C
    pub max_jump: f64,
    /// hottest and coldest applied temperature, °C
    pub t_hot: f64,
    pub t_cold: f64,
}

impl InternalModel {
    /// At rest with the wire at `t_wire0` (°C) for all past times, ξ on the heating branch
    /// from fully martensitic (as sma-physics' `Plant::new`).
    pub fn new(
        kin: Kinetics,
        path: HeatPath,
        dt: f64,
        delay_samples: f64,
        t_wire0: f64,
    ) -> InternalModel {
        let xi = kin.update(1.0, t_wire0);
        InternalModel {
            kin,
            path,
            dt,
            delay_samples,
            issued: 0,
            applied: 0,
            ring: vec![t_wire0; MAX_PENDING],
            xi_now: xi,
            t_now: t_wire0,
            u_now: t_wire0,
            xi_seen: xi,
            t_seen: t_wire0,
            u_seen: t_wire0,
        }
    }

    /// Applies to the delayed copy every command due at sample `k` (issued at a sample j with
    /// j + D/Ts ≤ k).
    pub fn catch_up(&mut self, k: u64) -> SeenChange {
        let mut change = SeenChange {
            transformed: false,
            max_jump: 0.0,
            t_hot: self.t_seen,
            t_cold: self.t_seen,
        };
        if self.path.is_on() {
            // both wires moved over the last sample under the commands in force
            self.t_now = self.path.step(self.t_now, self.u_now, self.dt);
            self.xi_now = self.kin.update(self.xi_now, self.t_now);
            let w = self.path.step(self.t_seen, self.u_seen, self.dt);
            self.apply_seen(w, &mut change);
        }
        let due = k as f64 - self.delay_samples + 1e-9;
        while self.applied < self.issued && (self.applied as f64) <= due {
            let u = self.ring[(self.applied % MAX_PENDING as u64) as usize];
            self.u_seen = u;
            self.applied += 1;
            if !self.path.is_on() {
                self.apply_seen(u, &mut change);
            }
        }
        change
    }

    /// The delayed copy's wire reaches `t` (°C).
    fn apply_seen(&mut self, t: f64, change: &mut SeenChange) {
        change.max_jump = change.max_jump.max((t - self.t_seen).abs());
        change.t_hot = change.t_hot.max(t);
        change.t_cold = change.t_cold.min(t);
        let xi = self.kin.update(self.xi_seen, t);
        // a transformation worth waiting for (not the round-off after a correction)
        change.transformed |= (xi - self.xi_seen).abs() > TRANSFORM_EVENT;
        self.xi_seen = xi;
        self.t_seen = t;
    }

    /// Issues command `t` (°C): the undelayed copy follows at once.
    pub fn issue(&mut self, t: f64) {
        self.ring[(self.issued % MAX_PENDING as u64) as usize] = t;
        self.issued += 1;
        self.u_now = t;
        if !self.path.is_on() {
            self.xi_now = self.kin.update(self.xi_now, t);
            self.t_now = t;
        }
    }

    /// Sets the delayed copy's fraction to what the plant shows (`xi_plant`) and moves the
    /// undelayed copy by the same amount, then lets the play rule act at the last command.
    pub fn correct(&mut self, xi_plant: f64) {
        let delta = xi_plant - self.xi_seen;
        self.xi_seen = xi_plant;
        self.xi_now = self
            .kin
            .update((self.xi_now + delta).clamp(0.0, 1.0), self.t_now);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sma_physics::Params;

    #[test]
    fn the_delayed_copy_sees_each_command_after_the_delay() {
        let kin = Kinetics::new(&Params::calibrated().sma);
        let mut m = InternalModel::new(kin, HeatPath::NONE, 0.01, 40.0, 23.0);
        for k in 0..100u64 {
            m.catch_up(k);
            if k == 40 {
                // command 0 (issued at sample 0) is due at sample 40
                assert_eq!(m.t_seen, 80.0);
            } else if k < 40 {
                assert_eq!(m.t_seen, 23.0);
            }
            m.issue(if k == 0 { 80.0 } else { 60.0 });
        }
        assert_eq!(m.t_now, 60.0);
        assert_eq!(m.t_seen, 60.0);
        assert_eq!(m.xi_now, m.xi_seen);
        assert!(
            m.xi_now < 0.2,
            "80 °C transformed most of the wire: {}",
            m.xi_now
        );
    }
}

#[cfg(test)]
mod heat_path_tests {
    use super::*;

    #[test]
    fn the_wire_follows_first_order_and_dead_beat_reaches_the_target() {
        let p = HeatPath {
            tau_drive: 0.4,
            tau_passive: 1.0,
            t_ambient: 23.0,
        };
        let w = p.step(23.0, 63.0, 0.4);
        assert!((w - (63.0 - 40.0 * (-1.0f64).exp())).abs() < 1e-12);
        let u = p.command_for(40.0, 40.5, 0.01, 23.0, 120.0);
        assert!((p.step(40.0, u, 0.01) - 40.5).abs() < 1e-9);
        // limited by T_max, it gets there as fast as the limit allows
        assert_eq!(p.command_for(40.0, 45.0, 0.01, 23.0, 120.0), 120.0);
        // cooling is no faster than passive towards ambient
        let down = p.step(80.0, 23.0, 0.01);
        assert!((down - (23.0 + 57.0 * (-0.01f64).exp())).abs() < 1e-12);
        assert_eq!(HeatPath::NONE.step(40.0, 55.0, 0.01), 55.0);
    }
}
