//! The FMI 3.0 root element and `<CoSimulation>`.

use fmi2::decl::ModelDecl;

use crate::error::Error;
use crate::generation::Generation;
use crate::xml::{Attrs, Xml};

/// Root attributes in the order of fmi3ModelDescription.xsd.
pub fn root_attributes(decl: &ModelDecl, token: &str, generation: &Generation) -> Attrs {
    let mut a: Attrs = vec![
        ("fmiVersion", "3.0".into()),
        ("modelName", decl.model_name.into()),
        ("instantiationToken", token.into()),
    ];
    if !decl.description.is_empty() {
        a.push(("description", decl.description.into()));
    }
    if !decl.version.is_empty() {
        a.push(("version", decl.version.into()));
    }
    a.push(("generationTool", generation.tool.clone()));
    a.push(("generationDateAndTime", generation.date_and_time()));
    a.push(("variableNamingConvention", "flat".into()));
    a
}

/// The flags are the skin's own ([`::fmi3::capabilities::CO_SIMULATION_FLAGS`]).
pub fn write_co_simulation(x: &mut Xml, decl: &ModelDecl) -> Result<(), Error> {
    let mut a: Attrs = vec![("modelIdentifier", decl.model_identifier.into())];
    a.extend(
        ::fmi3::capabilities::CO_SIMULATION_FLAGS
            .iter()
            .map(|(k, v)| (*k, v.to_string())),
    );
    x.empty("CoSimulation", &a)
}
