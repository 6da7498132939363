//! The `<CoSimulation>` capability flags of the FMI 3.0 FMUs, stated once, next to the skin
//! that implements them. The XML writer writes exactly these; change one only together with
//! the skin (a master trusts them: fmpy cuts the last step only with variable step sizes,
//! and calls FMU-state functions only when the flags say so).

/// `(attribute, value)` in the order of fmi3InterfaceType.xsd.
pub const CO_SIMULATION_FLAGS: [(&str, &str); 14] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    // The core's generation-counted handles and checksummed snapshots (`ffi::get_fmu_state`…).
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("maxOutputDerivativeOrder", "0"),
    ("providesIntermediateUpdate", "false"),
    ("mightReturnEarlyFromDoStep", "false"),
    ("canReturnEarlyAfterIntermediateUpdate", "false"),
    ("hasEventMode", "false"),
    ("providesEvaluateDiscreteStates", "false"),
];
