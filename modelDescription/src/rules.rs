//! The FMI 2.0 attribute vocabulary and the causality × variability × initial table
//! (spec 2.2.7, the table after the definition of `initial`).

use fmi2::decl::{Causality, Initial, VarType, Variability, Variable};

pub fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

pub fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// Base type name, which is also the type element's name.
pub fn type_name(ty: &VarType) -> &'static str {
    match ty {
        VarType::Real { .. } => "Real",
        VarType::Integer { .. } => "Integer",
        VarType::Boolean { .. } => "Boolean",
    }
}

/// The `initial` values allowed for a causality/variability pair, the default first.
/// `None`: the pair itself is illegal. An empty slice: legal, but `initial` must be omitted
/// (inputs and the independent variable).
pub fn allowed_initials(c: Causality, v: Variability) -> Option<&'static [Initial]> {
    use Causality as C;
    use Initial::{Approx, Calculated, Exact};
    use Variability as V;
    match (c, v) {
        (C::Parameter, V::Fixed | V::Tunable) => Some(&[Exact]),
        (C::CalculatedParameter, V::Fixed | V::Tunable) => Some(&[Calculated, Approx]),
        (C::Input, V::Discrete | V::Continuous) => Some(&[]),
        (C::Output | C::Local, V::Constant) => Some(&[Exact]),
        (C::Output | C::Local, V::Discrete | V::Continuous) => Some(&[Calculated, Exact, Approx]),
        (C::Local, V::Fixed | V::Tunable) => Some(&[Calculated, Approx]),
        (C::Independent, V::Continuous) => Some(&[]),
        _ => None,
    }
}

/// `initial` as an importer reads it: the declared value, else the table's default.
pub fn effective_initial(var: &Variable) -> Option<Initial> {
    var.initial.or_else(|| {
        allowed_initials(var.causality, var.variability).and_then(|a| a.first().copied())
    })
}

/// Whether `var` must carry a start value (spec 2.2.7, `start`).
pub fn start_required(var: &Variable) -> bool {
    var.causality == Causality::Input
        || matches!(
            effective_initial(var),
            Some(Initial::Exact | Initial::Approx)
        )
}

/// Whether `var` must not carry a start value.
pub fn start_forbidden(var: &Variable) -> bool {
    var.causality == Causality::Independent || effective_initial(var) == Some(Initial::Calculated)
}

/// Whether `var` is one of `<InitialUnknowns>` (spec 2.2.8; no `<Derivatives>` here, so no
/// states): outputs with initial approx/calculated, and every calculated parameter.
pub fn is_initial_unknown(var: &Variable) -> bool {
    match var.causality {
        Causality::Output => matches!(
            effective_initial(var),
            Some(Initial::Approx | Initial::Calculated)
        ),
        Causality::CalculatedParameter => true,
        _ => false,
    }
}

pub fn has_start(ty: &VarType) -> bool {
    match ty {
        VarType::Real { start, .. } => start.is_some(),
        VarType::Integer { start, .. } => start.is_some(),
        VarType::Boolean { start } => start.is_some(),
    }
}
