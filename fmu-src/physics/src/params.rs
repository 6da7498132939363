//! Parameter sets, their validation and the quantities derived from them.
//!
//! Two presets exist: [`Params::paper`] takes Table II of the paper literally and
//! [`Params::calibrated`] (the default) uses transformation temperatures fitted to
//! Table I. Everything the paper leaves out (wire count, diameter, length, damping,
//! pre-strain) is filled the same way in both; docs/model.md gives the reasons.

use std::f64::consts::PI;
use std::fmt;

/// SMA material constants (paper eqs. 1–5, Table II).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmaParams {
    /// Young's modulus of pure austenite E_A, Pa
    pub e_a: f64,
    /// Young's modulus of pure martensite E_M, Pa
    pub e_m: f64,
    /// thermal expansion coefficient of austenite α_A, 1/°C
    pub alpha_a: f64,
    /// thermal expansion coefficient of martensite α_M, 1/°C
    pub alpha_m: f64,
    /// austenite start temperature A_s, °C
    pub a_s: f64,
    /// austenite finish temperature A_f, °C
    pub a_f: f64,
    /// martensite start temperature M_s, °C
    pub m_s: f64,
    /// martensite finish temperature M_f, °C
    pub m_f: f64,
    /// reference temperature of zero thermal strain T_r, °C
    pub t_ref: f64,
    /// fraction still untransformed at the finish temperatures (the 0.01 in eqs. 4–5), dimensionless
    pub finish_fraction: f64,
    /// maximum transformation strain H of Table II, dimensionless; upper bound of the
    /// wire's detwinned pre-strain (see [`Params::prestrain`])
    pub h_max: f64,
}

/// The SMA tendons (the paper gives none of these; docs/model.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WireParams {
    /// number of tendons acting in parallel, dimensionless (a whole number ≥ 1)
    pub count: f64,
    /// wire diameter, m
    pub diameter: f64,
    /// wire length (stress-free austenite at `sma.t_ref`), m
    pub length: f64,
    /// tendon strain when the link is horizontal (φ = 0), relative to `length`, dimensionless
    pub strain_horizontal: f64,
}

/// The one-DOF link (paper eqs. 6–7, Table II) and its joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FingerParams {
    /// link mass M, kg
    pub mass: f64,
    /// link length l (uniform rod, pivot at one end), m
    pub length: f64,
    /// tendon moment arm δ about the pivot, m
    pub delta: f64,
    /// gravitational acceleration g, m/s²
    pub g: f64,
    /// joint damping ratio ζ relative to the martensite wire mode, dimensionless (tunable)
    pub damping_ratio: f64,
    /// external torque on the joint, positive pulling the link down, N·m (tunable)
    pub load_torque: f64,
}

/// Complete plant parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// SMA material
    pub sma: SmaParams,
    /// tendons
    pub wire: WireParams,
    /// link and joint
    pub finger: FingerParams,
    /// transport delay on the wire-temperature input, s
    pub delay: f64,
    /// cold equilibrium angle (ξ = 1, no load torque) at `t_phi0`, deg below the horizontal;
    /// it sets the wire's detwinned pre-strain (see [`Params::prestrain`])
    pub phi0: f64,
    /// wire temperature at which the cold equilibrium angle is exactly `phi0`, °C (below A_s)
    pub t_phi0: f64,
}

/// Detwinned pre-strain that reproduces the four end points of Table I (H_eff), dimensionless.
pub const H_TABLE1: f64 = 5.68e-3;
/// Hot calibration anchor of the presets: angle on the heating branch at [`T_HOT`], deg.
pub const PHI_HOT_DEG: f64 = 5.0;
/// Hot calibration anchor temperature (last Table I heating point), °C.
pub const T_HOT: f64 = 91.5;

/// Largest accepted mechanical rate c/I + √(k_max/I), 1/s. The link is integrated with an
/// explicit method whose substep shrinks as 1/rate; the default set has ≈160 1/s, and the
/// bound keeps the substep ≥ 25 µs so a step can never take unbounded time.
pub const RATE_MAX: f64 = 1.0e4;

/// Largest accepted |load torque| as a multiple of the link's weight torque M·g·l/2.
pub const LOAD_MAX: f64 = 100.0;

/// Name, unit and tunability of one parameter field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FieldInfo {
    /// dotted path, e.g. `"sma.e_a"`
    pub name: &'static str,
    /// SI unit (or °C / deg / "1" for dimensionless)
    pub unit: &'static str,
    /// may change during a run through [`crate::Plant::set_params`]
    pub tunable: bool,
}

/// Generates the field table and the flat-array conversions from one list, so the
/// snapshot encoding, the FMU layer and `fixed_fields_equal` can never disagree.
macro_rules! field_table {
    ($( ($($path:ident).+) $unit:literal $tunable:literal ),* $(,)?) => {
        /// Every parameter field in a fixed order (the order of [`Params::to_array`]).
        pub const FIELDS: [FieldInfo; N_FIELDS] = [
            $( FieldInfo { name: stringify!($($path).+), unit: $unit, tunable: $tunable } ),*
        ];
        /// Number of parameter fields.
        pub const N_FIELDS: usize = [$( stringify!($($path).+) ),*].len();

        impl Params {
            /// All fields as a flat array, in the order of [`FIELDS`].
            pub fn to_array(&self) -> [f64; N_FIELDS] {
                [ $( self.$($path).+ ),* ]
            }

            /// Inverse of [`Params::to_array`] (not validated).
            pub fn from_array(a: &[f64; N_FIELDS]) -> Params {
                let mut p = Params::calibrated();
                let mut it = a.iter().copied();
                $( p.$($path).+ = it.next().unwrap_or(f64::NAN); )*
                p
            }
        }
    };
}

field_table! {
    (sma.e_a) "Pa" false,
    (sma.e_m) "Pa" false,
    (sma.alpha_a) "1/degC" false,
    (sma.alpha_m) "1/degC" false,
    (sma.a_s) "degC" false,
    (sma.a_f) "degC" false,
    (sma.m_s) "degC" false,
    (sma.m_f) "degC" false,
    (sma.t_ref) "degC" false,
    (sma.finish_fraction) "1" false,
    (sma.h_max) "1" false,
    (wire.count) "1" false,
    (wire.diameter) "m" false,
    (wire.length) "m" false,
    (wire.strain_horizontal) "1" false,
    (finger.mass) "kg" false,
    (finger.length) "m" false,
    (finger.delta) "m" false,
    (finger.g) "m/s2" false,
    (finger.damping_ratio) "1" true,
    (finger.load_torque) "N.m" true,
    (delay) "s" false,
    (phi0) "deg" false,
    (t_phi0) "degC" false,
}

/// A parameter that fails validation: which field, its value and the rule it breaks.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// dotted field name (as in [`FIELDS`]) or a derived quantity's name
    pub field: &'static str,
    /// offending value
    pub value: f64,
    /// the rule that is broken
    pub reason: &'static str,
    /// the other field of a relational rule, with its value
    pub other: Option<(&'static str, f64)>,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid parameter {} = {}: {}",
            self.field, self.value, self.reason
        )?;
        if let Some((name, v)) = self.other {
            write!(f, " ({name} = {v})")?;
        }
        Ok(())
    }
}

impl std::error::Error for ParamError {}

fn err(field: &'static str, value: f64, reason: &'static str) -> ParamError {
    ParamError {
        field,
        value,
        reason,
        other: None,
    }
}

fn rel(
    field: &'static str,
    value: f64,
    reason: &'static str,
    other: &'static str,
    ov: f64,
) -> ParamError {
    ParamError {
        field,
        value,
        reason,
        other: Some((other, ov)),
    }
}

impl Default for Params {
    fn default() -> Self {
        Params::calibrated()
    }
}

impl Params {
    /// Table II, SMA part, taken literally.
    fn table2_sma() -> SmaParams {
        SmaParams {
            e_a: 69e9,
            e_m: 30e9,
            alpha_a: 11e-6,
            alpha_m: 6.6e-6,
            a_s: 66.0,
            a_f: 83.0,
            m_s: 49.0,
            m_f: 33.0,
            t_ref: 23.0,
            finish_fraction: 0.01,
            h_max: 0.035,
        }
    }

    /// Shared values of both presets; geometry still to be fitted.
    fn base(sma: SmaParams) -> Params {
        Params {
            sma,
            wire: WireParams {
                count: 2.0,
                diameter: 0.1e-3,
                // replaced by `fit_geometry`
                length: 0.27,
                strain_horizontal: 0.0,
            },
            finger: FingerParams {
                mass: 0.03,
                length: 0.05,
                delta: 6.5e-3,
                g: 9.81,
                // Critically damped on the hot (austenite) wire mode: see docs/model.md.
                damping_ratio: 1.5,
                load_torque: 0.0,
            },
            delay: 0.4,
            phi0: 20.0,
            t_phi0: 33.0,
        }
    }

    fn preset(sma: SmaParams) -> Params {
        let mut p = Params::base(sma);
        // The anchors are consistent for both material sets, so this cannot fail; if it
        // ever did, the unfitted geometry would be caught by the preset tests.
        let _ = p.fit_geometry(H_TABLE1, PHI_HOT_DEG, T_HOT);
        p
    }

    /// Default set: Table II except the transformation temperatures, which are fitted to
    /// Table I (A_s 65.5, A_f 90.5, M_s 50, M_f 25 °C). Same as `Default`.
    pub fn calibrated() -> Params {
        Params::preset(SmaParams {
            a_s: 65.5,
            a_f: 90.5,
            m_s: 50.0,
            m_f: 25.0,
            ..Params::table2_sma()
        })
    }

    /// Table II taken literally (A_s 66, A_f 83, M_s 49, M_f 33 °C; H = 3.5 % as the
    /// maximum transformation strain), gaps filled as in the default set.
    pub fn paper() -> Params {
        Params::preset(Params::table2_sma())
    }

    /// Fits the tendon geometry (`wire.length`, `wire.strain_horizontal`) so that a wire with
    /// pre-strain `h` rests at `phi0` at `t_phi0` (ξ = 1) and at `phi_hot_deg` at `t_hot` on
    /// the major heating branch. Closed form: both anchors fix the strain, the difference of
    /// the angles fixes δ/L_w. With `h` = [`H_TABLE1`], [`Params::prestrain`] returns `h` again.
    pub fn fit_geometry(&mut self, h: f64, phi_hot_deg: f64, t_hot: f64) -> Result<(), ParamError> {
        let s = &self.sma;
        let kappa = self.tendon_gain();
        let tau_g = self.gravity_torque_max();
        let phi_c = self.phi0.to_radians();
        let phi_h = phi_hot_deg.to_radians();
        let eps_cold =
            tau_g * phi_c.cos() / kappa / s.e_m + h + s.alpha_m * (self.t_phi0 - s.t_ref);
        let kin = crate::kinetics::Kinetics::new(s);
        let xi = kin.branch_xi(t_hot, crate::kinetics::Branch::Heating);
        let e = s.e_a + xi * (s.e_m - s.e_a);
        let alpha = s.alpha_a + xi * (s.alpha_m - s.alpha_a);
        let eps_hot = tau_g * phi_h.cos() / kappa / e + h * xi + alpha * (t_hot - s.t_ref);
        let length = self.finger.delta * (phi_h - phi_c) / (eps_hot - eps_cold);
        if !(length.is_finite() && length > 0.0) {
            return Err(err(
                "wire.length",
                length,
                "geometry fit failed: the hot anchor must lie above the cold one",
            ));
        }
        self.wire.length = length;
        self.wire.strain_horizontal = eps_cold - self.finger.delta * phi_c / length;
        Ok(())
    }

    /// Cross-section of one wire, m².
    pub fn wire_area(&self) -> f64 {
        PI * self.wire.diameter * self.wire.diameter / 4.0
    }

    /// Tendon gain κ = n·A·δ: joint torque per unit wire stress, m³ (N·m per Pa).
    pub fn tendon_gain(&self) -> f64 {
        self.wire.count * self.wire_area() * self.finger.delta
    }

    /// Link inertia about the pivot I = M l²/3, kg·m².
    pub fn inertia(&self) -> f64 {
        self.finger.mass * self.finger.length * self.finger.length / 3.0
    }

    /// Gravity torque amplitude τ_g = M g l / 2 (torque at the horizontal), N·m.
    pub fn gravity_torque_max(&self) -> f64 {
        self.finger.mass * self.finger.g * self.finger.length / 2.0
    }

    /// Tendon strain per radian of link angle, δ/L_w, 1/rad.
    pub fn strain_per_rad(&self) -> f64 {
        self.finger.delta / self.wire.length
    }

    /// Martensite wire stiffness at the joint k_w = κ·E_M·δ/L_w, N·m/rad.
    pub fn wire_stiffness_martensite(&self) -> f64 {
        self.tendon_gain() * self.sma.e_m * self.strain_per_rad()
    }

    /// Joint damping coefficient c = 2ζ·√(k_w·I), N·m·s/rad.
    pub fn damping_coefficient(&self) -> f64 {
        2.0 * self.finger.damping_ratio * (self.wire_stiffness_martensite() * self.inertia()).sqrt()
    }

    /// Bound on the eigenvalues of the linearised link, c/I + √(k_max/I), 1/s, with
    /// k_max = κ·max(E)·δ/L_w + τ_g the stiffest the joint can be.
    pub fn mechanical_rate(&self) -> f64 {
        let i = self.inertia();
        let k_max = self.tendon_gain() * self.sma.e_a.max(self.sma.e_m) * self.strain_per_rad()
            + self.gravity_torque_max();
        self.damping_coefficient() / i + (k_max / i).sqrt()
    }

    /// Detwinned pre-strain H0 of the wire (the H of ε^t = H·ξ), dimensionless.
    ///
    /// Derived so that the cold (ξ = 1), unloaded equilibrium at `t_phi0` is `phi0`:
    /// H0 = ε(φ0) − τ_g cos φ0 /(κ E_M) − α_M (t_phi0 − T_r). The geometry stays fixed, so a
    /// larger `phi0` means a further detwinned wire (the paper's 32° closed-loop start).
    pub fn prestrain(&self) -> f64 {
        let phi = self.phi0.to_radians();
        let eps = self.wire.strain_horizontal + self.strain_per_rad() * phi;
        let sigma = self.gravity_torque_max() * phi.cos() / self.tendon_gain();
        eps - sigma / self.sma.e_m - self.sma.alpha_m * (self.t_phi0 - self.sma.t_ref)
    }

    /// `true` when every field that must not change during a run is equal (all but the
    /// tunable ones: `finger.damping_ratio`, `finger.load_torque`).
    pub fn fixed_fields_equal(&self, other: &Params) -> bool {
        self.first_fixed_difference(other).is_none()
    }

    /// Index into [`FIELDS`] of the first fixed field that differs, if any.
    pub fn first_fixed_difference(&self, other: &Params) -> Option<usize> {
        let (a, b) = (self.to_array(), other.to_array());
        (0..N_FIELDS)
            .find(|&i| !FIELDS[i].tunable && a[i].to_bits() != b[i].to_bits() && a[i] != b[i])
    }

    /// Checks every field and the derived constraints; the error names the first failure.
    pub fn validate(&self) -> Result<(), ParamError> {
        let values = self.to_array();
        for (info, &v) in FIELDS.iter().zip(values.iter()) {
            if !v.is_finite() {
                return Err(err(info.name, v, "must be finite"));
            }
        }
        let s = &self.sma;
        positive("sma.e_a", s.e_a)?;
        positive("sma.e_m", s.e_m)?;
        if s.a_f <= s.a_s {
            return Err(rel(
                "sma.a_f",
                s.a_f,
                "must exceed sma.a_s (A_f ≤ A_s)",
                "sma.a_s",
                s.a_s,
            ));
        }
        if s.m_f >= s.m_s {
            return Err(rel(
                "sma.m_f",
                s.m_f,
                "must be below sma.m_s (M_f ≥ M_s)",
                "sma.m_s",
                s.m_s,
            ));
        }
        if s.m_s > s.a_s {
            return Err(rel(
                "sma.m_s",
                s.m_s,
                "must not exceed sma.a_s, else the heating and cooling branches cross",
                "sma.a_s",
                s.a_s,
            ));
        }
        if !(s.finish_fraction > 0.0 && s.finish_fraction < 1.0) {
            return Err(err(
                "sma.finish_fraction",
                s.finish_fraction,
                "must lie in (0, 1)",
            ));
        }
        if !(s.h_max > 0.0 && s.h_max <= 0.2) {
            return Err(err("sma.h_max", s.h_max, "must lie in (0, 0.2]"));
        }
        let w = &self.wire;
        if !(w.count >= 1.0 && w.count <= 1000.0 && w.count.fract() == 0.0) {
            return Err(err(
                "wire.count",
                w.count,
                "must be a whole number in [1, 1000]",
            ));
        }
        positive("wire.diameter", w.diameter)?;
        positive("wire.length", w.length)?;
        let f = &self.finger;
        positive("finger.mass", f.mass)?;
        positive("finger.length", f.length)?;
        positive("finger.delta", f.delta)?;
        positive("finger.g", f.g)?;
        if f.damping_ratio < 0.0 {
            return Err(err("finger.damping_ratio", f.damping_ratio, "must be ≥ 0"));
        }
        let tau_g = self.gravity_torque_max();
        if f.load_torque.abs() > LOAD_MAX * tau_g {
            return Err(rel(
                "finger.load_torque",
                f.load_torque,
                "magnitude must not exceed 100 × M·g·l/2",
                "M·g·l/2",
                tau_g,
            ));
        }
        if self.delay < 0.0 {
            return Err(err("delay", self.delay, "must be ≥ 0"));
        }
        if !(self.phi0 > -90.0 && self.phi0 < 90.0) {
            return Err(err("phi0", self.phi0, "must lie in (-90, 90) deg"));
        }
        if self.t_phi0 >= s.a_s {
            return Err(rel(
                "t_phi0",
                self.t_phi0,
                "must be below sma.a_s (wire fully martensitic)",
                "sma.a_s",
                s.a_s,
            ));
        }
        // A unique quasi-static equilibrium needs the taut wire to be stiffer than the
        // largest negative stiffness of gravity (τ_g at the horizontal).
        let k_min = self.tendon_gain() * s.e_a.min(s.e_m) * self.strain_per_rad();
        if k_min.is_nan() || k_min <= tau_g {
            return Err(rel(
                "wire stiffness n·A·δ²·min(E)/L_w",
                k_min,
                "must exceed the gravity torque M·g·l/2 (unique equilibrium)",
                "M·g·l/2",
                tau_g,
            ));
        }
        // The derived quantities only make sense once the inputs above are sane.
        let h0 = self.prestrain();
        if !(h0.is_finite() && h0 > 0.0) {
            return Err(err(
                "prestrain (from phi0)",
                h0,
                "must be > 0: phi0 too small for this geometry",
            ));
        }
        if h0 > s.h_max {
            return Err(rel(
                "prestrain (from phi0)",
                h0,
                "exceeds sma.h_max: phi0 too large",
                "sma.h_max",
                s.h_max,
            ));
        }
        let rate = self.mechanical_rate();
        if rate.is_nan() || rate > RATE_MAX {
            return Err(rel(
                "mechanical rate c/I + √(k/I)",
                rate,
                "too stiff or too damped for the link integrator (1/s)",
                "limit",
                RATE_MAX,
            ));
        }
        Ok(())
    }
}

fn positive(field: &'static str, v: f64) -> Result<(), ParamError> {
    if v > 0.0 {
        Ok(())
    } else {
        Err(err(field, v, "must be > 0"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_table_round_trips_and_names_are_unique() {
        let p = Params::paper();
        assert_eq!(Params::from_array(&p.to_array()), p);
        for (i, a) in FIELDS.iter().enumerate() {
            for b in &FIELDS[i + 1..] {
                assert_ne!(a.name, b.name);
            }
        }
        let tunable: Vec<_> = FIELDS
            .iter()
            .filter(|f| f.tunable)
            .map(|f| f.name)
            .collect();
        assert_eq!(tunable, ["finger.damping_ratio", "finger.load_torque"]);
    }

    #[test]
    fn presets_reproduce_h_table1_and_the_note_geometry() {
        for p in [Params::calibrated(), Params::paper()] {
            p.validate().unwrap();
            assert!(
                (p.prestrain() - H_TABLE1).abs() < 1e-15,
                "{}",
                p.prestrain()
            );
        }
        let c = Params::calibrated();
        assert!((c.wire.length - 0.276266).abs() < 1e-6, "{}", c.wire.length);
        assert!((Params::paper().wire.length - 0.274321).abs() < 1e-6);
        // The note's c is for its ζ = 0.7; c scales linearly with ζ.
        let note = Params {
            finger: FingerParams {
                damping_ratio: 0.7,
                ..c.finger
            },
            ..c
        };
        assert!((note.damping_coefficient() - 1.8792e-3).abs() < 1e-7);
        assert!((c.damping_coefficient() - 1.8792e-3 * 1.5 / 0.7).abs() < 1e-7);
    }

    #[test]
    fn prestrain_for_the_32_degree_start() {
        let mut p = Params::calibrated();
        p.phi0 = 32.0;
        assert!(
            (p.prestrain() - 1.08278e-2).abs() < 1e-7,
            "{}",
            p.prestrain()
        );
        p.t_phi0 = 23.0;
        assert!(
            (p.prestrain() - 1.08938e-2).abs() < 1e-7,
            "{}",
            p.prestrain()
        );
        p.validate().unwrap();
    }
}
