/* See fmu.h. */
#include "fmu.h"

#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fmu_load(Fmu *fmu, const char *dir) {
    memset(fmu, 0, sizeof *fmu);
    char path[4096];
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    char *xml = read_file(path);
    const char *root = strstr(xml, "<fmiModelDescription");
    if (!root || !xml_attribute(root, root + strlen(root), "guid", fmu->guid, sizeof fmu->guid))
        die("no guid in %s", path);
    char id[256];
    const char *cs = strstr(xml, "<CoSimulation");
    if (!cs || !xml_attribute(cs, cs + strlen(cs), "modelIdentifier", id, sizeof id))
        die("no CoSimulation modelIdentifier in %s", path);
    for (const char *p = strstr(xml, "<ScalarVariable"); p; p = strstr(p + 1, "<ScalarVariable")) {
        const char *end = strstr(p, "</ScalarVariable>");
        if (!end) die("unterminated ScalarVariable in %s", path);
        char vr[32], causality[32] = "local";
        if (!xml_attribute(p, end, "valueReference", vr, sizeof vr))
            die("no valueReference in %s", path);
        xml_attribute(p, end, "causality", causality, sizeof causality);
        int input = strcmp(causality, "input") == 0;
        unsigned v = (unsigned)strtoul(vr, NULL, 10);
        const char *child = strchr(p + 1, '<');
        if (!strncmp(child, "<Real", 5)) var_add(&fmu->reals, v, input);
        else if (!strncmp(child, "<Integer", 8)) var_add(&fmu->integers, v, input);
        else if (!strncmp(child, "<Boolean", 8)) var_add(&fmu->booleans, v, input);
    }
    free(xml);
    snprintf(fmu->resources, sizeof fmu->resources, "file://%s/resources/", dir);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    fmu->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!fmu->lib) die("dlopen failed: %s", dlerror());
    fmu->instantiate = load_symbol(fmu->lib, "fmi2Instantiate");
    fmu->free_instance = load_symbol(fmu->lib, "fmi2FreeInstance");
    fmu->setup_experiment = load_symbol(fmu->lib, "fmi2SetupExperiment");
    fmu->enter_initialization_mode = load_symbol(fmu->lib, "fmi2EnterInitializationMode");
    fmu->exit_initialization_mode = load_symbol(fmu->lib, "fmi2ExitInitializationMode");
    fmu->terminate = load_symbol(fmu->lib, "fmi2Terminate");
    fmu->reset = load_symbol(fmu->lib, "fmi2Reset");
    fmu->get_real = load_symbol(fmu->lib, "fmi2GetReal");
    fmu->set_real = load_symbol(fmu->lib, "fmi2SetReal");
    fmu->get_integer = load_symbol(fmu->lib, "fmi2GetInteger");
    fmu->get_boolean = load_symbol(fmu->lib, "fmi2GetBoolean");
    fmu->get_fmu_state = load_symbol(fmu->lib, "fmi2GetFMUstate");
    fmu->set_fmu_state = load_symbol(fmu->lib, "fmi2SetFMUstate");
    fmu->free_fmu_state = load_symbol(fmu->lib, "fmi2FreeFMUstate");
    fmu->serialized_fmu_state_size = load_symbol(fmu->lib, "fmi2SerializedFMUstateSize");
    fmu->serialize_fmu_state = load_symbol(fmu->lib, "fmi2SerializeFMUstate");
    fmu->deserialize_fmu_state = load_symbol(fmu->lib, "fmi2DeSerializeFMUstate");
    fmu->do_step = load_symbol(fmu->lib, "fmi2DoStep");
}

void fmu_unload(Fmu *fmu) {
    dlclose(fmu->lib);
    fmu->lib = NULL;
}

static void logger(void *env, const char *instance, fmi2Status status, const char *category,
                   const char *message, ...) {
    char text[2048];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    log_count(env, status >= fmi2Error, instance, status, category, text);
}

fmi2CallbackFunctions fmu_callbacks(LogCount *log) {
    fmi2CallbackFunctions f = {logger, NULL, NULL, NULL, log};
    return f;
}
