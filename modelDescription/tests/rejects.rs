//! Declarations that are not valid FMI 2.0 are refused, with the reason.

mod common;

use common::with_variables;
use fmi2::decl::{Causality, Dependencies, Initial, ModelDecl, VarType, Variability, Variable};
use model_description::sample::FINGER_LIKE;
use model_description::{Error, Generation, check, model_description_xml};

/// The finger sample with `change` applied to a copy of its variables.
fn finger_with(change: impl FnOnce(&mut Vec<Variable>)) -> ModelDecl {
    let mut vars = FINGER_LIKE.variables.to_vec();
    change(&mut vars);
    with_variables(&FINGER_LIKE, vars)
}

fn var<'a>(vars: &'a mut [Variable], name: &str) -> &'a mut Variable {
    vars.iter_mut()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

/// The problems `check` reports; panics if it accepts the declaration.
fn problems(decl: &ModelDecl) -> Vec<String> {
    match check(decl) {
        Err(Error::InvalidDeclaration { problems, .. }) => problems,
        other => panic!("expected a rejection, got {other:?}"),
    }
}

fn rejected_for(decl: &ModelDecl, needle: &str) {
    let p = problems(decl);
    assert!(
        p.iter().any(|m| m.contains(needle)),
        "no problem mentions {needle:?}: {p:?}"
    );
    // and the writer refuses it too
    assert!(model_description_xml(decl, "{x}", &Generation::at(0).expect("epoch")).is_err());
}

#[test]
fn the_samples_pass() {
    for decl in [
        &FINGER_LIKE,
        &model_description::sample::PID_LIKE,
        &model_description::sample::THERMAL_LIKE,
    ] {
        check(decl).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn duplicate_value_reference_of_one_base_type() {
    let decl = finger_with(|v| var(v, "xi").vr = var(v, "phi").vr);
    rejected_for(&decl, "duplicate per base type");
}

#[test]
fn duplicate_value_reference_across_base_types() {
    // substeps is Integer, phi0 Real: legal per the spec, refused by our stricter rule.
    let decl = finger_with(|v| var(v, "substeps").vr = var(v, "phi0").vr);
    rejected_for(&decl, "globally unique");
}

#[test]
fn input_with_initial() {
    let decl = finger_with(|v| var(v, "T_wire").initial = Some(Initial::Exact));
    rejected_for(&decl, "must be omitted for causality=input");
}

#[test]
fn missing_start_on_input_and_parameter() {
    let decl = finger_with(|v| {
        var(v, "T_wire").ty = VarType::Real {
            start: None,
            unit: Some("degC"),
            min: None,
            max: None,
        };
        var(v, "clamp_at_stops").ty = VarType::Boolean { start: None };
    });
    let p = problems(&decl);
    assert!(
        p.iter().any(|m| m.contains("\"T_wire\" needs a start")),
        "{p:?}"
    );
    assert!(
        p.iter()
            .any(|m| m.contains("\"clamp_at_stops\" needs a start")),
        "{p:?}"
    );
}

#[test]
fn start_on_calculated() {
    let decl = finger_with(|v| {
        var(v, "phi").ty = VarType::Real {
            start: Some(0.0),
            unit: Some("deg"),
            min: None,
            max: None,
        }
    });
    rejected_for(&decl, "\"phi\" must not have a start");
}

#[test]
fn illegal_causality_variability_and_initial() {
    let decl = finger_with(|v| var(v, "delay").variability = Variability::Continuous);
    rejected_for(&decl, "causality=parameter with variability=continuous");
    let decl = finger_with(|v| var(v, "delay").initial = Some(Initial::Calculated));
    rejected_for(&decl, "initial=calculated is not allowed");
    let decl = finger_with(|v| var(v, "T_wire").variability = Variability::Fixed);
    rejected_for(&decl, "causality=input with variability=fixed");
    let decl = finger_with(|v| var(v, "substeps").variability = Variability::Continuous);
    rejected_for(&decl, "cannot be continuous");
}

#[test]
fn undeclared_unit() {
    let decl = ModelDecl {
        units: &FINGER_LIKE.units[..2],
        ..FINGER_LIKE
    };
    rejected_for(&decl, "unit \"Pa\"");
}

#[test]
fn non_finite_numbers() {
    let decl = finger_with(|v| {
        var(v, "delay").ty = VarType::Real {
            start: Some(f64::NAN),
            unit: Some("s"),
            min: None,
            max: None,
        }
    });
    rejected_for(&decl, "not a finite number");
}

#[test]
fn start_outside_range() {
    let decl = finger_with(|v| {
        var(v, "substeps").ty = VarType::Integer {
            start: Some(0),
            min: Some(1),
            max: Some(10),
        }
    });
    rejected_for(&decl, "outside [min, max]");
}

#[test]
fn output_dependency_on_a_non_input() {
    let decl = finger_with(|v| var(v, "phi").dependencies = Dependencies::On(&[5]));
    rejected_for(&decl, "only inputs and the independent variable");
    let decl = finger_with(|v| var(v, "phi").dependencies = Dependencies::On(&[99]));
    rejected_for(&decl, "which no variable has");
}

#[test]
fn duplicate_name_and_bad_identifier() {
    let decl = finger_with(|v| var(v, "xi").name = "phi");
    rejected_for(&decl, "used twice");
    let decl = ModelDecl {
        model_identifier: "Sma Finger",
        ..FINGER_LIKE
    };
    rejected_for(&decl, "not a C identifier");
}

#[test]
fn independent_with_start() {
    let decl = finger_with(|v| {
        v.push(Variable {
            name: "time",
            vr: 100,
            description: "",
            causality: Causality::Independent,
            variability: Variability::Continuous,
            initial: None,
            ty: VarType::Real {
                start: Some(0.0),
                unit: Some("s"),
                min: None,
                max: None,
            },
            dependencies: Dependencies::All,
        })
    });
    rejected_for(&decl, "\"time\" must not have a start");
}

#[test]
fn empty_guid() {
    let err = model_description_xml(&FINGER_LIKE, "", &Generation::at(0).expect("epoch"));
    assert!(
        matches!(err, Err(Error::InvalidDeclaration { .. })),
        "{err:?}"
    );
}
