//! Parameters of one wire, their defaults (the project's wire) and their validation.
//!
//! Defaults, and where they come from (docs/model.md, "Wire heat transfer"):
//! - d = 0.1 mm, L = 0.27627 m: the finger's wire (two such wires share the load).
//! - ρ = 6450 kg/m³, c = 837 J/(kg K), L_h = 24.2 kJ/kg: Flexinol technical data.
//! - ρ_e = 1.0e-6 Ω m: the austenite value, because the wire is hot whenever the heat
//!   balance matters; the martensite value is 0.8e-6 and the vendor's per-size table
//!   averages 0.9e-6.
//! - h = 137 W/(m² K): Morgan's natural-convection correlation for a 0.1 mm horizontal
//!   cylinder at 80 °C in still air (Ra = 3.7e-3, Nu = 0.488); gives τ = 0.985 s.
//! - A_s, A_f, M_s, M_f = 65.5, 90.5, 50, 25 °C and p = 0.01: the finger's CALIBRATED
//!   transformation temperatures, so latent heat is released where the finger transforms.

use crate::ThermalError;
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalParams {
    /// wire diameter, m
    pub diameter: f64,
    /// wire length, m (scales R, power and heat capacity alike, so not T or τ)
    pub length: f64,
    /// electrical resistivity, Ω·m (taken constant over temperature and phase)
    pub resistivity: f64,
    /// mass density, kg/m³
    pub density: f64,
    /// specific heat capacity, J/(kg·K)
    pub heat_capacity: f64,
    /// convection coefficient to the surrounding air, W/(m²·K)
    pub convection: f64,
    /// ambient (air) temperature, degC
    pub t_ambient: f64,
    /// account for the latent heat of transformation (c_eff = c + L_h |dξ/dT|)
    pub latent_heat_enabled: bool,
    /// latent heat of the martensite–austenite transformation, J/kg
    pub latent_heat: f64,
    /// austenite start temperature, degC
    pub a_s: f64,
    /// austenite finish temperature, degC
    pub a_f: f64,
    /// martensite start temperature, degC
    pub m_s: f64,
    /// martensite finish temperature, degC
    pub m_f: f64,
    /// fraction left untransformed at A_f (heating) and M_f (cooling), dimensionless
    pub finish_fraction: f64,
    /// driver mode: largest current the source delivers, A
    pub i_max: f64,
    /// driver mode: time constant of the unsaturated approach to the command, s
    pub tau_drive: f64,
}

impl Default for ThermalParams {
    fn default() -> Self {
        ThermalParams {
            diameter: 0.1e-3,
            length: 0.27627,
            resistivity: 1.0e-6,
            density: 6450.0,
            heat_capacity: 837.0,
            convection: 137.0,
            t_ambient: 23.0,
            latent_heat_enabled: false,
            latent_heat: 24.2e3,
            a_s: 65.5,
            a_f: 90.5,
            m_s: 50.0,
            m_f: 25.0,
            finish_fraction: 0.01,
            i_max: 0.5,
            // The paper lumps the heat transfer into a 0.4 s delay; the driver's lag uses
            // the same time scale so that swapping one for the other keeps the loop's pace.
            tau_drive: 0.4,
        }
    }
}

impl ThermalParams {
    /// Checks every field; the error names the first offending one.
    pub fn validate(&self) -> Result<(), ThermalError> {
        let all = [
            ("diameter", self.diameter),
            ("length", self.length),
            ("resistivity", self.resistivity),
            ("density", self.density),
            ("heat capacity", self.heat_capacity),
            ("convection coefficient", self.convection),
            ("ambient temperature", self.t_ambient),
            ("latent heat", self.latent_heat),
            ("A_s", self.a_s),
            ("A_f", self.a_f),
            ("M_s", self.m_s),
            ("M_f", self.m_f),
            ("finish fraction", self.finish_fraction),
            ("i_max", self.i_max),
            ("tau_drive", self.tau_drive),
        ];
        if let Some(&(name, value)) = all.iter().find(|(_, v)| !v.is_finite()) {
            return Err(ThermalError::NotFinite { name, value });
        }
        let positive = [
            ("diameter", self.diameter, "m"),
            ("length", self.length, "m"),
            ("resistivity", self.resistivity, "Ohm m"),
            ("density", self.density, "kg/m3"),
            ("heat capacity", self.heat_capacity, "J/(kg K)"),
            ("convection coefficient", self.convection, "W/(m2 K)"),
            ("i_max", self.i_max, "A"),
            ("tau_drive", self.tau_drive, "s"),
        ];
        if let Some(&(name, value, unit)) = positive.iter().find(|(_, v, _)| *v <= 0.0) {
            return Err(ThermalError::NotPositive { name, value, unit });
        }
        if self.latent_heat < 0.0 {
            return Err(ThermalError::NegativeLatentHeat(self.latent_heat));
        }
        if !(self.finish_fraction > 0.0 && self.finish_fraction < 1.0) {
            return Err(ThermalError::FinishFraction(self.finish_fraction));
        }
        // M_s < A_s keeps the heating and cooling bounds of the play-type update apart.
        let order = [
            ("M_f", self.m_f, "M_s", self.m_s),
            ("M_s", self.m_s, "A_s", self.a_s),
            ("A_s", self.a_s, "A_f", self.a_f),
        ];
        for (lower, lower_value, upper, upper_value) in order {
            if lower_value >= upper_value {
                return Err(ThermalError::Unordered {
                    lower,
                    lower_value,
                    upper,
                    upper_value,
                });
            }
        }
        Ok(())
    }

    /// Cross-section, m².
    pub fn area(&self) -> f64 {
        PI * self.diameter * self.diameter / 4.0
    }

    /// Electrical resistance of the whole wire, Ω.
    pub fn resistance(&self) -> f64 {
        self.resistivity * self.length / self.area()
    }

    /// Sensible heat capacity of the whole wire, J/K.
    pub fn thermal_mass(&self) -> f64 {
        self.density * self.area() * self.length * self.heat_capacity
    }

    /// Convective conductance to the air, h·π·d·L, W/K.
    pub fn conductance(&self) -> f64 {
        self.convection * PI * self.diameter * self.length
    }

    /// Time constant without latent heat, ρ c d / (4 h), s.
    pub fn time_constant(&self) -> f64 {
        self.thermal_mass() / self.conductance()
    }

    /// Steady temperature for a constant current `current` (A), degC.
    pub fn steady_temperature(&self, current: f64) -> f64 {
        self.t_ambient + current * current * self.resistance() / self.conductance()
    }

    /// Current that holds the wire at `t_wire` (degC), A; 0 at or below ambient.
    pub fn steady_current(&self, t_wire: f64) -> f64 {
        let loss = self.conductance() * (t_wire - self.t_ambient);
        (loss.max(0.0) / self.resistance()).sqrt()
    }
}
