/* Loading an extracted FMI 3.0 FMU (binaries/x86_64-linux/<id>.so + modelDescription.xml)
 * for the native drivers: the functions they call, the instantiationToken and the value
 * references by type. The C types are those of fmi3PlatformTypes.h and fmi3FunctionTypes.h
 * as fmu-src/fmi3/src/abi.rs transcribes them, declared here by hand. */
#ifndef SMA_FMU_NATIVE3_H
#define SMA_FMU_NATIVE3_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common.h"

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef int32_t fmi3Int32;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char *fmi3String;
typedef uint8_t fmi3Byte;

typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;

/* VarList holds unsigned ints; they are passed as fmi3ValueReference arrays. */
_Static_assert(sizeof(unsigned int) == sizeof(fmi3ValueReference), "VarList.vr is not uint32");

/* The independent variable `time` (fmu-src/fmi3/src/decl3.rs): read, never set. */
#define FMI3_TIME_VR 1000000000u

/* Not variadic, unlike FMI 2.0's logger. */
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment instanceEnvironment,
                                       fmi3Status status, fmi3String category,
                                       fmi3String message);
typedef void (*fmi3IntermediateUpdateCallback)(
    fmi3InstanceEnvironment instanceEnvironment, fmi3Float64 intermediateUpdateTime,
    fmi3Boolean intermediateVariableSetRequested, fmi3Boolean intermediateVariableGetAllowed,
    fmi3Boolean intermediateStepFinished, fmi3Boolean canReturnEarly,
    fmi3Boolean *earlyReturnRequested, fmi3Float64 *earlyReturnTime);

typedef struct {
    void *lib;
    char token[128];
    char resources[4200];
    VarList floats, ints, bools; /* Float64 (with time), Int32, Boolean */
    fmi3Instance (*instantiate_co_simulation)(
        fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
        fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
        fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
        size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
        fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate);
    void (*free_instance)(fmi3Instance);
    fmi3Status (*enter_initialization_mode)(fmi3Instance, fmi3Boolean toleranceDefined,
                                            fmi3Float64 tolerance, fmi3Float64 startTime,
                                            fmi3Boolean stopTimeDefined, fmi3Float64 stopTime);
    fmi3Status (*exit_initialization_mode)(fmi3Instance);
    fmi3Status (*terminate)(fmi3Instance);
    fmi3Status (*reset)(fmi3Instance);
    fmi3Status (*get_float64)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Float64[],
                              size_t nValues);
    fmi3Status (*set_float64)(fmi3Instance, const fmi3ValueReference[], size_t,
                              const fmi3Float64[], size_t nValues);
    fmi3Status (*get_int32)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Int32[],
                            size_t nValues);
    fmi3Status (*get_boolean)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Boolean[],
                              size_t nValues);
    fmi3Status (*get_fmu_state)(fmi3Instance, fmi3FMUState *);
    fmi3Status (*set_fmu_state)(fmi3Instance, fmi3FMUState);
    fmi3Status (*free_fmu_state)(fmi3Instance, fmi3FMUState *);
    fmi3Status (*serialized_fmu_state_size)(fmi3Instance, fmi3FMUState, size_t *);
    fmi3Status (*serialize_fmu_state)(fmi3Instance, fmi3FMUState, fmi3Byte[], size_t);
    fmi3Status (*deserialize_fmu_state)(fmi3Instance, const fmi3Byte[], size_t,
                                        fmi3FMUState *);
    fmi3Status (*do_step)(fmi3Instance, fmi3Float64 currentCommunicationPoint,
                          fmi3Float64 communicationStepSize,
                          fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                          fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                          fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime);
} Fmu3;

/* Loads <dir>/binaries/x86_64-linux/<id>.so and reads <dir>/modelDescription.xml; exits
 * with a message on failure, also on a variable type or array the driver cannot read. */
void fmu3_load(Fmu3 *fmu, const char *dir);
void fmu3_unload(Fmu3 *fmu);

/* The logMessage callback: counts each message in the LogCount the instance environment
 * points to (fmi3Error and fmi3Fatal as errors). */
void fmu3_log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                      fmi3String message);

#endif
