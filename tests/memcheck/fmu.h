/* Loading an extracted FMU (binaries/linux64/<id>.so + modelDescription.xml) for the
 * native drivers: the functions they call, the GUID and the value references by type. */
#ifndef SMA_FMU_NATIVE_H
#define SMA_FMU_NATIVE_H

#include <stddef.h>

#include "common.h"

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status;
typedef int fmi2Boolean;

enum { fmi2OK = 0, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending };

typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef struct {
    void *lib;
    char guid[64];
    char resources[4200];
    VarList reals, integers, booleans;
    fmi2Component (*instantiate)(const char *, int, const char *, const char *,
                                 const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    void (*free_instance)(fmi2Component);
    fmi2Status (*setup_experiment)(fmi2Component, fmi2Boolean, double, double, fmi2Boolean,
                                   double);
    fmi2Status (*enter_initialization_mode)(fmi2Component);
    fmi2Status (*exit_initialization_mode)(fmi2Component);
    fmi2Status (*terminate)(fmi2Component);
    fmi2Status (*reset)(fmi2Component);
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, double *);
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
    fmi2Status (*get_integer)(fmi2Component, const fmi2ValueReference *, size_t, int *);
    fmi2Status (*get_boolean)(fmi2Component, const fmi2ValueReference *, size_t, int *);
    fmi2Status (*get_fmu_state)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*set_fmu_state)(fmi2Component, fmi2FMUstate);
    fmi2Status (*free_fmu_state)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*serialized_fmu_state_size)(fmi2Component, fmi2FMUstate, size_t *);
    fmi2Status (*serialize_fmu_state)(fmi2Component, fmi2FMUstate, char *, size_t);
    fmi2Status (*deserialize_fmu_state)(fmi2Component, const char *, size_t, fmi2FMUstate *);
    fmi2Status (*do_step)(fmi2Component, double, double, fmi2Boolean);
} Fmu;

/* Loads <dir>/binaries/linux64/<id>.so and reads <dir>/modelDescription.xml; exits with a
 * message on failure. */
void fmu_load(Fmu *fmu, const char *dir);
void fmu_unload(Fmu *fmu);

/* Callbacks whose logger formats each message and counts it in *log (common.h). */
fmi2CallbackFunctions fmu_callbacks(LogCount *log);

#endif
