//! The 34 exported functions of one FMU as a table of C function pointers, so one generic
//! driver can call any of the three FMUs through its real C ABI.

use std::ffi::c_char;

use fmi2::abi::*;

type Vr = fmi2ValueReference;

/// One FMU's `fmi2*` functions, filled in by [`crate::api_table!`] at the root of a fuzz
/// binary that invoked `fmi2::export_fmu!`.
#[allow(clippy::type_complexity)]
pub struct Api {
    pub get_types_platform: extern "C" fn() -> *const c_char,
    pub get_version: extern "C" fn() -> *const c_char,
    pub set_debug_logging:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status,
    pub instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    pub free_instance: unsafe extern "C" fn(fmi2Component),
    pub setup_experiment: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    pub enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub reset: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub get_real:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *mut fmi2Real) -> fmi2Status,
    pub get_integer:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *mut fmi2Integer) -> fmi2Status,
    pub get_boolean:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *mut fmi2Boolean) -> fmi2Status,
    pub get_string:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *mut fmi2String) -> fmi2Status,
    pub set_real:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *const fmi2Real) -> fmi2Status,
    pub set_integer:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *const fmi2Integer) -> fmi2Status,
    pub set_boolean:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *const fmi2Boolean) -> fmi2Status,
    pub set_string:
        unsafe extern "C" fn(fmi2Component, *const Vr, usize, *const fmi2String) -> fmi2Status,
    pub get_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    pub set_fmu_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    pub free_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    pub serialized_fmu_state_size:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status,
    pub serialize_fmu_state:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status,
    pub deserialize_fmu_state: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2Byte,
        usize,
        *mut fmi2FMUstate,
    ) -> fmi2Status,
    pub get_directional_derivative: unsafe extern "C" fn(
        fmi2Component,
        *const Vr,
        usize,
        *const Vr,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2Status,
    pub set_real_input_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const Vr,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> fmi2Status,
    pub get_real_output_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const Vr,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> fmi2Status,
    pub do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    pub cancel_step: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    pub get_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status,
    pub get_real_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status,
    pub get_integer_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status,
    pub get_boolean_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status,
    pub get_string_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status,
}

/// The [`Api`] of the `fmi2*` functions defined at the root of the invoking crate.
#[macro_export]
macro_rules! api_table {
    () => {
        $crate::api::Api {
            get_types_platform: fmi2GetTypesPlatform,
            get_version: fmi2GetVersion,
            set_debug_logging: fmi2SetDebugLogging,
            instantiate: fmi2Instantiate,
            free_instance: fmi2FreeInstance,
            setup_experiment: fmi2SetupExperiment,
            enter_initialization_mode: fmi2EnterInitializationMode,
            exit_initialization_mode: fmi2ExitInitializationMode,
            terminate: fmi2Terminate,
            reset: fmi2Reset,
            get_real: fmi2GetReal,
            get_integer: fmi2GetInteger,
            get_boolean: fmi2GetBoolean,
            get_string: fmi2GetString,
            set_real: fmi2SetReal,
            set_integer: fmi2SetInteger,
            set_boolean: fmi2SetBoolean,
            set_string: fmi2SetString,
            get_fmu_state: fmi2GetFMUstate,
            set_fmu_state: fmi2SetFMUstate,
            free_fmu_state: fmi2FreeFMUstate,
            serialized_fmu_state_size: fmi2SerializedFMUstateSize,
            serialize_fmu_state: fmi2SerializeFMUstate,
            deserialize_fmu_state: fmi2DeSerializeFMUstate,
            get_directional_derivative: fmi2GetDirectionalDerivative,
            set_real_input_derivatives: fmi2SetRealInputDerivatives,
            get_real_output_derivatives: fmi2GetRealOutputDerivatives,
            do_step: fmi2DoStep,
            cancel_step: fmi2CancelStep,
            get_status: fmi2GetStatus,
            get_real_status: fmi2GetRealStatus,
            get_integer_status: fmi2GetIntegerStatus,
            get_boolean_status: fmi2GetBooleanStatus,
            get_string_status: fmi2GetStringStatus,
        }
    };
}

/// A fuzz binary running [`crate::calls::run`] on `$model`.
#[macro_export]
macro_rules! fuzz_calls {
    ($model:ty) => {
        fmi2::export_fmu!($model);
        static API: $crate::api::Api = $crate::api_table!();
        libfuzzer_sys::fuzz_target!(|data: &[u8]| {
            $crate::calls::run::<$model>(&API, data);
        });
    };
}

/// A fuzz binary running [`crate::deserialize::run`] on `$model`.
#[macro_export]
macro_rules! fuzz_deserialize {
    ($model:ty) => {
        fmi2::export_fmu!($model);
        static API: $crate::api::Api = $crate::api_table!();
        libfuzzer_sys::fuzz_target!(|data: &[u8]| {
            $crate::deserialize::run::<$model>(&API, data);
        });
    };
}
