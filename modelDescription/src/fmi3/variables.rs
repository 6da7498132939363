//! `<ModelVariables>` in FMI 3.0 form: `time` first, then one typed element per declared
//! variable in declaration order. FMI 2.0 `Real`/`Integer`/`Boolean` become `Float64`/
//! `Int32`/`Boolean`: the skin passes them as `fmi3Float64`, `fmi3Int32` and `fmi3Boolean`.

use ::fmi3::decl3::{TIME_DESCRIPTION, TIME_NAME, TIME_VR};
use fmi2::decl::{ModelDecl, VarType, Variable};

use crate::error::Error;
use crate::number::{boolean, real};
use crate::rules::{causality_name, initial_name, variability_name};
use crate::xml::{Attrs, Xml};

/// The FMI 3.0 element name of a declared type.
pub fn element_name(ty: &VarType) -> &'static str {
    match ty {
        VarType::Real { .. } => "Float64",
        VarType::Integer { .. } => "Int32",
        VarType::Boolean { .. } => "Boolean",
    }
}

pub fn write_model_variables(x: &mut Xml, decl: &ModelDecl) -> Result<(), Error> {
    x.start("ModelVariables", &Vec::new())?;
    x.empty(
        "Float64",
        &vec![
            ("name", TIME_NAME.into()),
            ("valueReference", TIME_VR.to_string()),
            ("description", TIME_DESCRIPTION.into()),
            ("causality", "independent".into()),
            ("variability", "continuous".into()),
        ],
    )?;
    for v in decl.variables {
        let mut a = common_attributes(v);
        a.extend(type_attributes(v)?);
        x.empty(element_name(&v.ty), &a)?;
    }
    x.end("ModelVariables")
}

/// fmi3AbstractVariable's attributes; causality and variability always written, as for 2.0.
fn common_attributes(v: &Variable) -> Attrs {
    let mut a: Attrs = vec![
        ("name", v.name.into()),
        ("valueReference", v.vr.to_string()),
    ];
    if !v.description.is_empty() {
        a.push(("description", v.description.into()));
    }
    a.push(("causality", causality_name(v.causality).into()));
    a.push(("variability", variability_name(v.variability).into()));
    if let Some(i) = v.initial {
        a.push(("initial", initial_name(i).into()));
    }
    a
}

/// The type's attributes, in the order of fmi3Variable.xsd (unit, min, max, start).
fn type_attributes(v: &Variable) -> Result<Attrs, Error> {
    let mut a = Attrs::new();
    match v.ty {
        VarType::Real {
            start,
            unit,
            min,
            max,
        } => {
            if let Some(u) = unit {
                a.push(("unit", u.into()));
            }
            for (key, value) in [("min", min), ("max", max), ("start", start)] {
                if let Some(x) = value {
                    a.push((key, real(x, || format!("{key} of {}", v.name))?));
                }
            }
        }
        VarType::Integer { start, min, max } => {
            for (key, value) in [("min", min), ("max", max), ("start", start)] {
                if let Some(n) = value {
                    a.push((key, n.to_string()));
                }
            }
        }
        VarType::Boolean { start } => {
            if let Some(b) = start {
                a.push(("start", boolean(b).into()));
            }
        }
    }
    Ok(a)
}
