/* See fmu.h. */
#include "fmu.h"

#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void die(const char *fmt, const char *arg) {
    fprintf(stderr, fmt, arg);
    fputc('\n', stderr);
    exit(2);
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) die("cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n) die("cannot read %s", path);
    buf[n] = 0;
    fclose(f);
    return buf;
}

/* The value of attribute `name` in [start, end), copied to out (NUL-terminated). */
static int attribute(const char *start, const char *end, const char *name, char *out,
                     size_t cap) {
    char key[64];
    snprintf(key, sizeof key, " %s=\"", name);
    const char *p = strstr(start, key);
    if (!p || p >= end) return 0;
    p += strlen(key);
    const char *q = strchr(p, '"');
    if (!q || q >= end || (size_t)(q - p) >= cap) return 0;
    memcpy(out, p, (size_t)(q - p));
    out[q - p] = 0;
    return 1;
}

static void add(VarList *list, unsigned vr, int input) {
    if (list->n == MAX_VARS) die("more than MAX_VARS variables of one type%s", "");
    list->vr[list->n] = vr;
    list->input[list->n] = input;
    list->n++;
}

static void *sym(void *lib, const char *name) {
    void *p = dlsym(lib, name);
    if (!p) die("missing symbol %s", name);
    return p;
}

void fmu_load(Fmu *fmu, const char *dir) {
    memset(fmu, 0, sizeof *fmu);
    char path[4096];
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    char *xml = read_file(path);
    const char *root = strstr(xml, "<fmiModelDescription");
    if (!root || !attribute(root, root + strlen(root), "guid", fmu->guid, sizeof fmu->guid))
        die("no guid in %s", path);
    char id[256];
    const char *cs = strstr(xml, "<CoSimulation");
    if (!cs || !attribute(cs, cs + strlen(cs), "modelIdentifier", id, sizeof id))
        die("no CoSimulation modelIdentifier in %s", path);
    for (const char *p = strstr(xml, "<ScalarVariable"); p; p = strstr(p + 1, "<ScalarVariable")) {
        const char *end = strstr(p, "</ScalarVariable>");
        if (!end) die("unterminated ScalarVariable in %s", path);
        char vr[32], causality[32] = "local";
        if (!attribute(p, end, "valueReference", vr, sizeof vr)) die("no valueReference in %s", path);
        attribute(p, end, "causality", causality, sizeof causality);
        int input = strcmp(causality, "input") == 0;
        unsigned v = (unsigned)strtoul(vr, NULL, 10);
        const char *child = strchr(p + 1, '<');
        if (!strncmp(child, "<Real", 5)) add(&fmu->reals, v, input);
        else if (!strncmp(child, "<Integer", 8)) add(&fmu->integers, v, input);
        else if (!strncmp(child, "<Boolean", 8)) add(&fmu->booleans, v, input);
    }
    free(xml);
    snprintf(fmu->resources, sizeof fmu->resources, "file://%s/resources/", dir);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    fmu->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!fmu->lib) die("dlopen failed: %s", dlerror());
    fmu->instantiate = sym(fmu->lib, "fmi2Instantiate");
    fmu->free_instance = sym(fmu->lib, "fmi2FreeInstance");
    fmu->setup_experiment = sym(fmu->lib, "fmi2SetupExperiment");
    fmu->enter_initialization_mode = sym(fmu->lib, "fmi2EnterInitializationMode");
    fmu->exit_initialization_mode = sym(fmu->lib, "fmi2ExitInitializationMode");
    fmu->terminate = sym(fmu->lib, "fmi2Terminate");
    fmu->reset = sym(fmu->lib, "fmi2Reset");
    fmu->get_real = sym(fmu->lib, "fmi2GetReal");
    fmu->set_real = sym(fmu->lib, "fmi2SetReal");
    fmu->get_integer = sym(fmu->lib, "fmi2GetInteger");
    fmu->get_boolean = sym(fmu->lib, "fmi2GetBoolean");
    fmu->get_fmu_state = sym(fmu->lib, "fmi2GetFMUstate");
    fmu->set_fmu_state = sym(fmu->lib, "fmi2SetFMUstate");
    fmu->free_fmu_state = sym(fmu->lib, "fmi2FreeFMUstate");
    fmu->serialized_fmu_state_size = sym(fmu->lib, "fmi2SerializedFMUstateSize");
    fmu->serialize_fmu_state = sym(fmu->lib, "fmi2SerializeFMUstate");
    fmu->deserialize_fmu_state = sym(fmu->lib, "fmi2DeSerializeFMUstate");
    fmu->do_step = sym(fmu->lib, "fmi2DoStep");
}

void fmu_unload(Fmu *fmu) {
    dlclose(fmu->lib);
    fmu->lib = NULL;
}

static void logger(void *env, const char *instance, fmi2Status status, const char *category,
                   const char *message, ...) {
    LogCount *log = env;
    char text[2048];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    log->count++;
    if (status >= fmi2Error) log->errors++;
    if (log->verbose) printf("[%s] %d %s: %s\n", instance ? instance : "?", status, category, text);
}

fmi2CallbackFunctions fmu_callbacks(LogCount *log) {
    fmi2CallbackFunctions f = {logger, NULL, NULL, NULL, log};
    return f;
}

void expect_status(const char *what, fmi2Status s, fmi2Status expected) {
    if (s != expected) {
        fprintf(stderr, "%s returned %d, expected %d\n", what, s, expected);
        exit(1);
    }
}
