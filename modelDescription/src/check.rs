//! Rejects declarations that are not valid FMI 2.0, including what fmpy does not catch
//! (duplicate value references, `initial` on inputs) and what breaks FMIL-based masters.

use std::collections::{HashMap, HashSet};

use fmi2::decl::{Causality, Dependencies, ModelDecl, VarType, Variability, Variable};

use crate::error::Error;
use crate::rules::{
    allowed_initials, causality_name, has_start, initial_name, start_forbidden, start_required,
    type_name, variability_name,
};

/// Every FMI 2.0 rule the declaration breaks, or `Ok` if none.
pub fn check(decl: &ModelDecl) -> Result<(), Error> {
    let mut p = Vec::new();
    check_identity(decl, &mut p);
    check_units(decl, &mut p);
    check_log_categories(decl, &mut p);
    check_default_experiment(decl, &mut p);
    check_names(decl, &mut p);
    check_value_references(decl, &mut p);
    check_independent(decl, &mut p);
    for var in decl.variables {
        check_combination(var, &mut p);
        check_start(var, &mut p);
        check_values(var, decl, &mut p);
    }
    check_dependencies(decl, &mut p);
    if p.is_empty() {
        Ok(())
    } else {
        Err(Error::InvalidDeclaration {
            model: decl.model_identifier.to_string(),
            problems: p,
        })
    }
}

/// `modelIdentifier` names the .so and prefixes C symbols, so it must be a C identifier.
fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn check_identity(decl: &ModelDecl, p: &mut Vec<String>) {
    if !is_c_identifier(decl.model_identifier) {
        p.push(format!(
            "modelIdentifier {:?} is not a C identifier",
            decl.model_identifier
        ));
    }
    if decl.model_name.trim().is_empty() {
        p.push("modelName is empty".into());
    }
    if decl.variables.is_empty() {
        p.push("there are no variables (ModelVariables needs at least one)".into());
    }
}

fn check_units(decl: &ModelDecl, p: &mut Vec<String>) {
    let mut seen = HashSet::new();
    for u in decl.units {
        if u.name.is_empty() {
            p.push("a unit has an empty name".into());
        }
        if !seen.insert(u.name) {
            p.push(format!("unit {:?} is declared twice", u.name));
        }
        if !u.factor.is_finite() || u.factor == 0.0 || !u.offset.is_finite() {
            p.push(format!(
                "unit {:?}: factor {} and offset {} must be finite, factor non-zero",
                u.name, u.factor, u.offset
            ));
        }
    }
}

fn check_log_categories(decl: &ModelDecl, p: &mut Vec<String>) {
    let mut seen = HashSet::new();
    for (name, _) in decl.log_categories {
        if name.is_empty() {
            p.push("a log category has an empty name".into());
        }
        if !seen.insert(*name) {
            p.push(format!("log category {name:?} is declared twice"));
        }
    }
}

fn check_default_experiment(decl: &ModelDecl, p: &mut Vec<String>) {
    let e = &decl.default_experiment;
    let finite = e.start_time.is_finite() && e.stop_time.is_finite() && e.step_size.is_finite();
    if !finite || e.start_time >= e.stop_time || e.step_size <= 0.0 {
        p.push(format!(
            "DefaultExperiment needs finite startTime < stopTime and stepSize > 0, got {} / {} / {}",
            e.start_time, e.stop_time, e.step_size
        ));
    }
}

fn check_names(decl: &ModelDecl, p: &mut Vec<String>) {
    let mut seen = HashSet::new();
    for v in decl.variables {
        if v.name.is_empty() {
            p.push(format!("variable with valueReference {} has no name", v.vr));
        }
        // variableNamingConvention="flat" forbids these three (spec 2.2.9).
        if v.name.contains(['\r', '\n', '\t']) {
            p.push(format!("variable name {:?} contains CR, LF or TAB", v.name));
        }
        if !seen.insert(v.name) {
            p.push(format!("variable name {:?} is used twice", v.name));
        }
    }
}

/// The spec asks for unique VRs per base type; we ask for globally unique ones, so that a
/// VR alone identifies a variable (FMIL drops both variables of a same-type clash, and the
/// export layer looks variables up by VR).
fn check_value_references(decl: &ModelDecl, p: &mut Vec<String>) {
    let mut owner: HashMap<u32, &Variable> = HashMap::new();
    for v in decl.variables {
        match owner.get(&v.vr) {
            Some(first) if type_name(&first.ty) == type_name(&v.ty) => p.push(format!(
                "valueReference {} is used by {:?} and {:?}, both {} (duplicate per base type)",
                v.vr,
                first.name,
                v.name,
                type_name(&v.ty)
            )),
            Some(first) => p.push(format!(
                "valueReference {} is used by {:?} ({}) and {:?} ({}); keep VRs globally unique",
                v.vr,
                first.name,
                type_name(&first.ty),
                v.name,
                type_name(&v.ty)
            )),
            None => {
                owner.insert(v.vr, v);
            }
        }
    }
}

fn check_independent(decl: &ModelDecl, p: &mut Vec<String>) {
    let independents: Vec<&Variable> = decl
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Independent)
        .collect();
    if independents.len() > 1 {
        p.push(format!(
            "{} variables are independent; at most one may be",
            independents.len()
        ));
    }
    for v in independents {
        if !matches!(v.ty, VarType::Real { .. }) {
            p.push(format!("independent variable {:?} must be Real", v.name));
        }
    }
}

fn check_combination(v: &Variable, p: &mut Vec<String>) {
    if v.variability == Variability::Continuous && !matches!(v.ty, VarType::Real { .. }) {
        p.push(format!(
            "{:?} is {} and cannot be continuous",
            v.name,
            type_name(&v.ty)
        ));
    }
    let Some(allowed) = allowed_initials(v.causality, v.variability) else {
        p.push(format!(
            "{:?}: causality={} with variability={} is not allowed",
            v.name,
            causality_name(v.causality),
            variability_name(v.variability)
        ));
        return;
    };
    match v.initial {
        Some(i) if allowed.is_empty() => p.push(format!(
            "{:?}: initial={} must be omitted for causality={}",
            v.name,
            initial_name(i),
            causality_name(v.causality)
        )),
        Some(i) if !allowed.contains(&i) => p.push(format!(
            "{:?}: initial={} is not allowed with causality={} and variability={}",
            v.name,
            initial_name(i),
            causality_name(v.causality),
            variability_name(v.variability)
        )),
        _ => {}
    }
}

fn check_start(v: &Variable, p: &mut Vec<String>) {
    let has = has_start(&v.ty);
    if has && start_forbidden(v) {
        p.push(format!(
            "{:?} must not have a start value (initial=calculated or independent)",
            v.name
        ));
    } else if !has && start_required(v) {
        p.push(format!(
            "{:?} needs a start value (input, or initial exact/approx)",
            v.name
        ));
    }
}

fn check_values(v: &Variable, decl: &ModelDecl, p: &mut Vec<String>) {
    match v.ty {
        VarType::Real {
            start,
            unit,
            min,
            max,
        } => {
            for (what, x) in [("start", start), ("min", min), ("max", max)] {
                if let Some(x) = x.filter(|x| !x.is_finite()) {
                    p.push(format!("{:?}: {what} is {x}, not a finite number", v.name));
                }
            }
            check_range(v.name, start, min, max, p);
            if let Some(u) = unit.filter(|u| decl.units.iter().all(|d| d.name != *u)) {
                p.push(format!(
                    "{:?} uses unit {u:?}, which is not in the declaration's units",
                    v.name
                ));
            }
        }
        VarType::Integer { start, min, max } => check_range(v.name, start, min, max, p),
        VarType::Boolean { .. } => {}
    }
}

fn check_range<T: PartialOrd + std::fmt::Display + Copy>(
    name: &str,
    start: Option<T>,
    min: Option<T>,
    max: Option<T>,
    p: &mut Vec<String>,
) {
    if let (Some(lo), Some(hi)) = (min, max)
        && lo > hi
    {
        p.push(format!("{name:?}: min {lo} is above max {hi}"));
    }
    if let Some(s) = start
        && (min.is_some_and(|lo| s < lo) || max.is_some_and(|hi| s > hi))
    {
        p.push(format!("{name:?}: start {s} is outside [min, max]"));
    }
}

/// Output dependencies name variables by VR; at a communication point an output may depend
/// only on inputs and the independent variable (spec 2.2.8, "knowns" of `<Outputs>`).
fn check_dependencies(decl: &ModelDecl, p: &mut Vec<String>) {
    for v in decl
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
    {
        let Dependencies::On(vrs) = v.dependencies else {
            continue;
        };
        let mut seen = HashSet::new();
        for vr in vrs {
            if !seen.insert(vr) {
                p.push(format!(
                    "output {:?} lists dependency VR {vr} twice",
                    v.name
                ));
            }
            match decl.variables.iter().find(|d| d.vr == *vr) {
                None => p.push(format!(
                    "output {:?} depends on VR {vr}, which no variable has",
                    v.name
                )),
                Some(d) if !matches!(d.causality, Causality::Input | Causality::Independent) => {
                    p.push(format!(
                        "output {:?} depends on {:?}, which is {} (only inputs and the independent variable may be listed)",
                        v.name,
                        d.name,
                        causality_name(d.causality)
                    ))
                }
                Some(_) => {}
            }
        }
    }
}
