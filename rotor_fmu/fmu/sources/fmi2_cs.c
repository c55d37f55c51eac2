/* FMI 2.0 co-simulation plumbing of AutorotatingRotorNative: the fmi2* functions around the model
 * (rotor_model.c). Every call answers with an FMI status; bad calls are logged, never a crash.
 * Written for this project after the structure of the Modelica Reference-FMUs (model in one file,
 * FMI plumbing in another); the FMI headers in fmi2/ are the standard's (2-clause BSD). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "rotor_model.h"

typedef enum { ST_INSTANTIATED, ST_INIT, ST_STEP, ST_TERMINATED, ST_ERROR } phase;

typedef struct {
    rf_model *model;
    fmi2CallbackFunctions cb;
    char *name;
    int logging_on;
    phase phase;
} instance;

typedef struct {
    size_t size;
    unsigned char data[];
} fmu_state;

/* ---------------------------------------------------------------- logging
 * Hosts treat the message as a printf format: '%' is written '%%' and no arguments follow. */
static void send(const fmi2CallbackFunctions *cb, void *env, const char *name, fmi2Status status,
                 const char *message) {
    if (!cb || !cb->logger) return;
    char buf[2 * RF_MESSAGE_SIZE];
    size_t j = 0;
    for (const char *p = message; *p && j + 2 < sizeof buf; p++) {
        if (*p == '%') buf[j++] = '%';
        buf[j++] = *p;
    }
    buf[j] = '\0';
    static const char *const categories[] = {"logStatusOK", "logStatusWarning", "logStatusDiscard",
                                             "logStatusError", "logStatusFatal"};
    cb->logger(env, name ? name : "", status, categories[status <= fmi2Fatal ? status : fmi2Fatal], buf);
}

static void model_log(void *ctx, int status, const char *message) {
    instance *c = ctx;
    /* warnings and worse always (they say why a call did not do what was asked); the rest when on */
    if (status == RF_OK && !c->logging_on) return;
    send(&c->cb, c->cb.componentEnvironment, c->name, (fmi2Status)status, message);
}

static fmi2Status fail(instance *c, const char *call, const char *why) {
    char buf[RF_MESSAGE_SIZE];
    snprintf(buf, sizeof buf, "%s: %s", call, why);
    send(&c->cb, c->cb.componentEnvironment, c->name, fmi2Error, buf);
    return fmi2Error;
}

static fmi2Status status_of(int rf_status) { return (fmi2Status)rf_status; }

/* ---------------------------------------------------------------- resources
 * fmuResourceLocation is a file URI (file:///path, file:/path, file://localhost/path) with %XX
 * escapes; a plain path is taken as it is. */
static char *resource_path(const char *uri) {
    if (!uri || !uri[0]) return NULL;
    const char *p = uri;
    if (strncmp(p, "file://localhost/", 17) == 0) p += 16;
    else if (strncmp(p, "file:///", 8) == 0) p += 7;
    else if (strncmp(p, "file:/", 6) == 0) p += 5;
    size_t n = strlen(p);
    char *out = malloc(n + 1);
    if (!out) return NULL;
    size_t j = 0;
    for (size_t i = 0; i < n; i++) {
        if (p[i] == '%' && i + 2 < n + 1 && p[i + 1] && p[i + 2]) {
            char hex[3] = {p[i + 1], p[i + 2], 0};
            char *end;
            long v = strtol(hex, &end, 16);
            if (*end == '\0') {
                out[j++] = (char)v;
                i += 2;
                continue;
            }
        }
        out[j++] = p[i];
    }
    while (j > 1 && out[j - 1] == '/') j--;
    out[j] = '\0';
#ifdef _WIN32
    /* file:///C:/dir -> C:/dir */
    if (out[0] == '/' && out[1] && out[2] == ':') memmove(out, out + 1, j);
#endif
    return out;
}

/* ---------------------------------------------------------------- inquiry, instantiation */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    (void)nCategories, (void)categories;
    if (!comp) return fmi2Error;
    ((instance *)comp)->logging_on = loggingOn != fmi2False;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    char msg[RF_MESSAGE_SIZE];
    if (!functions) return NULL;
    if (fmuType != fmi2CoSimulation) {
        send(functions, functions->componentEnvironment, instanceName, fmi2Error,
             "fmi2Instantiate: " RF_MODEL_NAME " is a co-simulation FMU (fmuType = fmi2CoSimulation)");
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, RF_GUID) != 0) {
        snprintf(msg, sizeof msg, "fmi2Instantiate: fmuGUID = %s: this binary is %s", fmuGUID ? fmuGUID : "NULL",
                 RF_GUID);
        send(functions, functions->componentEnvironment, instanceName, fmi2Error, msg);
        return NULL;
    }
    instance *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->cb = *functions;
    c->logging_on = loggingOn != fmi2False;
    c->name = malloc(strlen(instanceName ? instanceName : "") + 1);
    if (c->name) strcpy(c->name, instanceName ? instanceName : "");
    char *resources = resource_path(fmuResourceLocation);
    c->model = rf_new(resources, model_log, c, msg);
    free(resources);
    if (!c->model || !c->name) {
        char full[RF_MESSAGE_SIZE + 32];
        snprintf(full, sizeof full, "fmi2Instantiate: %s", c->model ? "out of memory" : msg);
        send(functions, functions->componentEnvironment, instanceName, fmi2Error, full);
        rf_free(c->model);
        free(c->name);
        free(c);
        return NULL;
    }
    c->phase = ST_INSTANTIATED;
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    instance *c = comp;
    if (!c) return;
    rf_free(c->model);
    free(c->name);
    free(c);
}

#define INSTANCE(call)                          \
    instance *c = comp;                         \
    if (!c) return fmi2Error;                   \
    if (c->phase == ST_ERROR)                   \
        return fail(c, call, "the instance is in the error state: reset or free it")

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    INSTANCE("fmi2SetupExperiment");
    if (c->phase != ST_INSTANTIATED) return fail(c, "fmi2SetupExperiment", "only after fmi2Instantiate");
    if (!isfinite(startTime)) return fail(c, "fmi2SetupExperiment", "startTime is not finite");
    rf_setup_experiment(c->model, startTime);
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    INSTANCE("fmi2EnterInitializationMode");
    if (c->phase != ST_INSTANTIATED) return fail(c, "fmi2EnterInitializationMode", "only after fmi2Instantiate");
    c->phase = ST_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    INSTANCE("fmi2ExitInitializationMode");
    if (c->phase != ST_INIT) return fail(c, "fmi2ExitInitializationMode", "only in initialization mode");
    int st = rf_initialize(c->model);
    if (st != RF_OK) {
        c->phase = ST_ERROR;
        return fmi2Error;
    }
    c->phase = ST_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    INSTANCE("fmi2Terminate");
    c->phase = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    instance *c = comp;
    if (!c) return fmi2Error;
    if (rf_reset(c->model) != RF_OK) {
        c->phase = ST_ERROR;
        return fail(c, "fmi2Reset", c->model->config_error);
    }
    c->phase = ST_INSTANTIATED;
    return fmi2OK;
}

/* ---------------------------------------------------------------- get and set */
#define CHECK_ARRAYS(call)                                                           \
    INSTANCE(call);                                                                  \
    if (nvr > 0 && (!vr || !value)) return fail(c, call, "NULL value reference or value array")
/* getters also in the error state (what the instance last had, for the host's diagnosis) */
#define CHECK_GET_ARRAYS(call)                                                       \
    instance *c = comp;                                                              \
    if (!c) return fmi2Error;                                                        \
    if (nvr > 0 && (!vr || !value)) return fail(c, call, "NULL value reference or value array")

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    CHECK_GET_ARRAYS("fmi2GetReal");
    for (size_t i = 0; i < nvr; i++)
        if (rf_get_real(c->model, vr[i], &value[i]) != RF_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    CHECK_GET_ARRAYS("fmi2GetInteger");
    for (size_t i = 0; i < nvr; i++)
        if (rf_get_integer(c->model, vr[i], &value[i], 0) != RF_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    CHECK_GET_ARRAYS("fmi2GetBoolean");
    for (size_t i = 0; i < nvr; i++) {
        int v;
        if (rf_get_integer(c->model, vr[i], &v, 1) != RF_OK) return fmi2Error;
        value[i] = v ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    CHECK_GET_ARRAYS("fmi2GetString");
    for (size_t i = 0; i < nvr; i++)
        if (rf_get_string(c->model, vr[i], &value[i]) != RF_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    CHECK_ARRAYS("fmi2SetReal");
    for (size_t i = 0; i < nvr; i++)
        if (rf_set_real(c->model, vr[i], value[i]) != RF_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    CHECK_ARRAYS("fmi2SetInteger");
    for (size_t i = 0; i < nvr; i++)
        if (rf_set_integer(c->model, vr[i], value[i], 0) != RF_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    CHECK_ARRAYS("fmi2SetBoolean");
    for (size_t i = 0; i < nvr; i++)
        if (rf_set_integer(c->model, vr[i], value[i] != fmi2False, 1) != RF_OK) return fmi2Error;
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    CHECK_ARRAYS("fmi2SetString");
    for (size_t i = 0; i < nvr; i++)
        if (rf_set_string(c->model, vr[i], value[i]) != RF_OK) return fmi2Error;
    return fmi2OK;
}

/* ---------------------------------------------------------------- FMU state */
fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate) {
    INSTANCE("fmi2GetFMUstate");
    if (!FMUstate) return fail(c, "fmi2GetFMUstate", "FMUstate is NULL");
    size_t n = rf_state_size(c->model);
    fmu_state *s = *FMUstate;
    if (!s || s->size != n) {
        fmu_state *fresh = malloc(sizeof *fresh + n);
        if (!fresh) return fail(c, "fmi2GetFMUstate", "out of memory");
        free(s);
        s = fresh;
        s->size = n;
    }
    rf_state_write(c->model, s->data);
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate FMUstate) {
    INSTANCE("fmi2SetFMUstate");
    fmu_state *s = FMUstate;
    if (!s) return fail(c, "fmi2SetFMUstate", "FMUstate is NULL");
    if (rf_state_read(c->model, s->data, s->size) != RF_OK) return fmi2Error;
    if (c->phase == ST_TERMINATED || c->phase == ST_INSTANTIATED || c->phase == ST_INIT)
        c->phase = c->model->d.engine ? ST_STEP : c->phase;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *FMUstate) {
    (void)comp;
    if (FMUstate) {
        free(*FMUstate);
        *FMUstate = NULL;
    }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate FMUstate, size_t *size) {
    INSTANCE("fmi2SerializedFMUstateSize");
    if (!FMUstate || !size) return fail(c, "fmi2SerializedFMUstateSize", "NULL argument");
    *size = ((fmu_state *)FMUstate)->size;
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
    INSTANCE("fmi2SerializeFMUstate");
    fmu_state *s = FMUstate;
    if (!s || !serializedState) return fail(c, "fmi2SerializeFMUstate", "NULL argument");
    if (size < s->size) return fail(c, "fmi2SerializeFMUstate", "the buffer is smaller than the state");
    memcpy(serializedState, s->data, s->size);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    INSTANCE("fmi2DeSerializeFMUstate");
    if (!serializedState || !FMUstate) return fail(c, "fmi2DeSerializeFMUstate", "NULL argument");
    /* check it by loading it into a scratch model? The layout is checked when it is set; here the
     * header must at least be ours */
    fmu_state *s = malloc(sizeof *s + size);
    if (!s) return fail(c, "fmi2DeSerializeFMUstate", "out of memory");
    s->size = size;
    memcpy(s->data, serializedState, size);
    unsigned magic = 0, total = 0;
    if (size >= 2 * sizeof(unsigned)) {
        memcpy(&magic, s->data, sizeof magic);
        memcpy(&total, s->data + sizeof magic, sizeof total);
    }
    if (magic != 0x31534652u || total != size) {
        free(s);
        return fail(c, "fmi2DeSerializeFMUstate", "not a serialized state of " RF_MODEL_NAME);
    }
    free(*FMUstate);
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    INSTANCE("fmi2GetDirectionalDerivative");
    return fail(c, "fmi2GetDirectionalDerivative", "not provided (providesDirectionalDerivative = false)");
}

/* ---------------------------------------------------------------- co-simulation */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    INSTANCE("fmi2SetRealInputDerivatives");
    return fail(c, "fmi2SetRealInputDerivatives", "not provided (canInterpolateInputs = false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    INSTANCE("fmi2GetRealOutputDerivatives");
    return fail(c, "fmi2GetRealOutputDerivatives", "not provided (maxOutputDerivativeOrder = 0)");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    INSTANCE("fmi2DoStep");
    if (c->phase != ST_STEP) return fail(c, "fmi2DoStep", "only after fmi2ExitInitializationMode");
    return status_of(rf_do_step(c->model, currentCommunicationPoint, communicationStepSize));
}

fmi2Status fmi2CancelStep(fmi2Component comp) {
    INSTANCE("fmi2CancelStep");
    return fail(c, "fmi2CancelStep", "fmi2DoStep never returns fmi2Pending");
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value) {
    (void)s, (void)value;
    INSTANCE("fmi2GetStatus");
    return fail(c, "fmi2GetStatus", "no asynchronous steps");
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
    INSTANCE("fmi2GetRealStatus");
    if (s == fmi2LastSuccessfulTime && value) {
        *value = c->model->d.t0 + c->model->d.s[TSM_S_T];
        return fmi2OK;
    }
    return fail(c, "fmi2GetRealStatus", "only fmi2LastSuccessfulTime");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s, (void)value;
    INSTANCE("fmi2GetIntegerStatus");
    return fail(c, "fmi2GetIntegerStatus", "no integer status");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value) {
    INSTANCE("fmi2GetBooleanStatus");
    if (s == fmi2Terminated && value) {
        *value = fmi2False;
        return fmi2OK;
    }
    return fail(c, "fmi2GetBooleanStatus", "only fmi2Terminated");
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value) {
    (void)s, (void)value;
    INSTANCE("fmi2GetStringStatus");
    return fail(c, "fmi2GetStringStatus", "no string status");
}
