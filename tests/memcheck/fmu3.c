/* See fmu3.h. */
#include "fmu3.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Elements of <ModelVariables> this driver has no getter for: loading fails on them rather
 * than leaving a variable unread. */
static const char *const UNREAD[] = {"<Float32", "<Int8",   "<UInt8",  "<Int16",
                                     "<UInt16",  "<UInt32", "<Int64",  "<UInt64",
                                     "<String",  "<Binary", "<Clock",  "<Enumeration",
                                     "<Dimension"};

static int starts(const char *p, const char *prefix) {
    size_t n = strlen(prefix);
    /* the name must end there: "<Int32" is not "<Int3" */
    return !strncmp(p, prefix, n) && (p[n] == ' ' || p[n] == '/' || p[n] == '>' || p[n] == '\n');
}

static void scan_variables(Fmu3 *fmu, const char *xml, const char *path) {
    const char *p = strstr(xml, "<ModelVariables>");
    const char *stop = p ? strstr(p, "</ModelVariables>") : NULL;
    if (!stop) die("no <ModelVariables> in %s", path);
    for (p = strchr(p + 1, '<'); p && p < stop; p = strchr(p + 1, '<')) {
        const char *end = xml_tag_end(p);
        if (!end || end > stop) die("unterminated variable element in %s", path);
        VarList *list = starts(p, "<Float64")   ? &fmu->floats
                        : starts(p, "<Int32")   ? &fmu->ints
                        : starts(p, "<Boolean") ? &fmu->bools
                                                : NULL;
        if (!list) {
            for (size_t k = 0; k < sizeof UNREAD / sizeof *UNREAD; k++)
                if (starts(p, UNREAD[k])) die("unsupported element %s in ModelVariables", UNREAD[k]);
            p = end;
            continue;
        }
        char vr[32], causality[32] = "local";
        if (!xml_attribute(p, end, "valueReference", vr, sizeof vr))
            die("no valueReference in %s", path);
        xml_attribute(p, end, "causality", causality, sizeof causality);
        var_add(list, (unsigned int)strtoul(vr, NULL, 10), strcmp(causality, "input") == 0);
        p = end;
    }
}

void fmu3_load(Fmu3 *fmu, const char *dir) {
    memset(fmu, 0, sizeof *fmu);
    char path[4096];
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    char *xml = read_file(path);
    const char *root = strstr(xml, "<fmiModelDescription");
    const char *root_end = root ? xml_tag_end(root) : NULL;
    if (!root_end ||
        !xml_attribute(root, root_end, "instantiationToken", fmu->token, sizeof fmu->token))
        die("no instantiationToken in %s", path);
    char id[256];
    const char *cs = strstr(xml, "<CoSimulation");
    const char *cs_end = cs ? xml_tag_end(cs) : NULL;
    if (!cs_end || !xml_attribute(cs, cs_end, "modelIdentifier", id, sizeof id))
        die("no CoSimulation modelIdentifier in %s", path);
    scan_variables(fmu, xml, path);
    free(xml);
    /* FMI 3.0 passes a directory path with a trailing separator, not a URI */
    snprintf(fmu->resources, sizeof fmu->resources, "%s/resources/", dir);
    snprintf(path, sizeof path, "%s/binaries/x86_64-linux/%s.so", dir, id);
    fmu->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!fmu->lib) die("dlopen failed: %s", dlerror());
    fmu->instantiate_co_simulation = load_symbol(fmu->lib, "fmi3InstantiateCoSimulation");
    fmu->free_instance = load_symbol(fmu->lib, "fmi3FreeInstance");
    fmu->enter_initialization_mode = load_symbol(fmu->lib, "fmi3EnterInitializationMode");
    fmu->exit_initialization_mode = load_symbol(fmu->lib, "fmi3ExitInitializationMode");
    fmu->terminate = load_symbol(fmu->lib, "fmi3Terminate");
    fmu->reset = load_symbol(fmu->lib, "fmi3Reset");
    fmu->get_float64 = load_symbol(fmu->lib, "fmi3GetFloat64");
    fmu->set_float64 = load_symbol(fmu->lib, "fmi3SetFloat64");
    fmu->get_int32 = load_symbol(fmu->lib, "fmi3GetInt32");
    fmu->get_boolean = load_symbol(fmu->lib, "fmi3GetBoolean");
    fmu->get_fmu_state = load_symbol(fmu->lib, "fmi3GetFMUState");
    fmu->set_fmu_state = load_symbol(fmu->lib, "fmi3SetFMUState");
    fmu->free_fmu_state = load_symbol(fmu->lib, "fmi3FreeFMUState");
    fmu->serialized_fmu_state_size = load_symbol(fmu->lib, "fmi3SerializedFMUStateSize");
    fmu->serialize_fmu_state = load_symbol(fmu->lib, "fmi3SerializeFMUState");
    fmu->deserialize_fmu_state = load_symbol(fmu->lib, "fmi3DeserializeFMUState");
    fmu->do_step = load_symbol(fmu->lib, "fmi3DoStep");
}

void fmu3_unload(Fmu3 *fmu) {
    dlclose(fmu->lib);
    fmu->lib = NULL;
}

void fmu3_log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                      fmi3String message) {
    log_count(env, status >= fmi3Error, NULL, status, category, message);
}
