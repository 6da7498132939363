//! The finger's 24 physics parameters as FMU variables, shared by SmaFinger and SmaPid's
//! internal finger model (both declare them under the same names, so a master sets both FMUs
//! alike).

/// The parameter values of a variables struct in the order of `sma_physics::FIELDS`.
///
/// A macro rather than a function: `FingerVars` and `PidVars` are two generated structs with
/// these fields in common but no shared trait, and a trait with 24 getters would restate the
/// list twice more.
macro_rules! physics_param_array {
    ($v:expr) => {{
        let v = $v;
        [
            v.E_A,
            v.E_M,
            v.alpha_A,
            v.alpha_M,
            v.A_s,
            v.A_f,
            v.M_s,
            v.M_f,
            v.T_ref,
            v.finish_fraction,
            v.H_max,
            f64::from(v.n_wires),
            v.d_wire,
            v.L_wire,
            v.eps_horizontal,
            v.M,
            v.l,
            v.delta,
            v.g,
            v.zeta,
            v.load_torque,
            v.delay,
            v.phi0,
            v.T_phi0,
        ]
    }};
}
pub(crate) use physics_param_array;
