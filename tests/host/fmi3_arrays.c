/* A small FMI 3.0 co-simulation FMU in C with array variables, for the tests of our
 * FMI 3.0 unit (tests/test_fmi3_units.py builds it with gcc): a discrete linear system
 *   x[k+1] = x[k] + h (A x[k] + u),   y = x,   s = A[1,1] + A[2,2] (a scalar output)
 * with A a 2 x 2 parameter matrix (row-major), u a 2-vector input, x0 a 2-vector
 * parameter, y a 2-vector output. Value references: 0 time, 1 A, 2 u, 3 x0, 4 y, 5 s.
 * Every other FMI 3.0 function exists (fmpy binds them all) and returns fmi3Error. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi3Instance;
typedef int fmi3Status; /* 0 OK, 3 error */
typedef unsigned int fmi3ValueReference;
typedef void (*fmi3LogMessageCallback)(void *, fmi3Status, const char *, const char *);

typedef struct {
    double time, A[4], u[2], x0[2], x[2];
    int initialized;
    void *env;
    fmi3LogMessageCallback log;
} Model;

static size_t size_of(fmi3ValueReference vr) {
    switch (vr) {
    case 0: case 5: return 1;
    case 1: return 4;
    case 2: case 3: case 4: return 2;
    default: return 0;
    }
}

static double *values_of(Model *m, fmi3ValueReference vr) {
    switch (vr) {
    case 0: return &m->time;
    case 1: return m->A;
    case 2: return m->u;
    case 3: return m->x0;
    case 4: return m->x;
    default: return NULL;
    }
}

const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Instance fmi3InstantiateCoSimulation(const char *name, const char *token, const char *resources, bool visible,
                                         bool loggingOn, bool eventModeUsed, bool earlyReturnAllowed,
                                         const fmi3ValueReference req[], size_t nreq, void *env,
                                         fmi3LogMessageCallback log, void *intermediateUpdate) {
    Model *m = calloc(1, sizeof(Model));
    if (!m) return NULL;
    m->A[0] = -1.0; m->A[1] = 0.5; m->A[2] = -0.25; m->A[3] = -2.0;
    m->x0[0] = 1.0; m->x0[1] = -1.0;
    m->env = env; m->log = log;
    return m;
}

void fmi3FreeInstance(fmi3Instance c) { free(c); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, bool tolDef, double tol, double start, bool stopDef,
                                       double stop) {
    Model *m = c;
    m->time = start;
    return 0;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
    Model *m = c;
    m->x[0] = m->x0[0]; m->x[1] = m->x0[1];
    m->initialized = 1;
    return 0;
}

fmi3Status fmi3Terminate(fmi3Instance c) { return 0; }

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, double v[], size_t nv) {
    Model *m = c;
    size_t k = 0;
    for (size_t i = 0; i < nvr; i++) {
        size_t n = size_of(vr[i]);
        if (n == 0 || k + n > nv) return 3;
        if (vr[i] == 5) {
            v[k] = m->A[0] + m->A[3];
        } else if (vr[i] == 4 && !m->initialized) { /* in initialization mode y = x0 */
            memcpy(v + k, m->x0, sizeof(double) * n);
        } else {
            memcpy(v + k, values_of(m, vr[i]), sizeof(double) * n);
        }
        k += n;
    }
    return k == nv ? 0 : 3;
}

fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const double v[], size_t nv) {
    Model *m = c;
    size_t k = 0;
    for (size_t i = 0; i < nvr; i++) {
        size_t n = size_of(vr[i]);
        if (n == 0 || vr[i] == 0 || vr[i] >= 4 || k + n > nv) return 3;
        memcpy(values_of(m, vr[i]), v + k, sizeof(double) * n);
        k += n;
    }
    return k == nv ? 0 : 3;
}

fmi3Status fmi3DoStep(fmi3Instance c, double t, double h, bool noSetPrior, bool *event, bool *terminate,
                      bool *early, double *last) {
    Model *m = c;
    double dx0 = m->A[0] * m->x[0] + m->A[1] * m->x[1] + m->u[0];
    double dx1 = m->A[2] * m->x[0] + m->A[3] * m->x[1] + m->u[1];
    m->x[0] += h * dx0;
    m->x[1] += h * dx1;
    m->time = t + h;
    *event = false; *terminate = false; *early = false; *last = m->time;
    return 0;
}

#define UNSUPPORTED(name) fmi3Status name(void) { return 3; }
UNSUPPORTED(fmi3ActivateModelPartition) UNSUPPORTED(fmi3CompletedIntegratorStep)
UNSUPPORTED(fmi3DeserializeFMUState) UNSUPPORTED(fmi3EnterConfigurationMode)
UNSUPPORTED(fmi3EnterContinuousTimeMode) UNSUPPORTED(fmi3EnterEventMode) UNSUPPORTED(fmi3EnterStepMode)
UNSUPPORTED(fmi3EvaluateDiscreteStates) UNSUPPORTED(fmi3ExitConfigurationMode) UNSUPPORTED(fmi3FreeFMUState)
UNSUPPORTED(fmi3GetAdjointDerivative) UNSUPPORTED(fmi3GetBinary) UNSUPPORTED(fmi3GetBoolean)
UNSUPPORTED(fmi3GetClock) UNSUPPORTED(fmi3GetContinuousStateDerivatives) UNSUPPORTED(fmi3GetContinuousStates)
UNSUPPORTED(fmi3GetDirectionalDerivative) UNSUPPORTED(fmi3GetEventIndicators) UNSUPPORTED(fmi3GetFMUState)
UNSUPPORTED(fmi3GetFloat32) UNSUPPORTED(fmi3GetInt16) UNSUPPORTED(fmi3GetInt32) UNSUPPORTED(fmi3GetInt64)
UNSUPPORTED(fmi3GetInt8) UNSUPPORTED(fmi3GetIntervalDecimal) UNSUPPORTED(fmi3GetIntervalFraction)
UNSUPPORTED(fmi3GetNominalsOfContinuousStates) UNSUPPORTED(fmi3GetNumberOfContinuousStates)
UNSUPPORTED(fmi3GetNumberOfEventIndicators) UNSUPPORTED(fmi3GetNumberOfVariableDependencies)
UNSUPPORTED(fmi3GetOutputDerivatives) UNSUPPORTED(fmi3GetShiftDecimal) UNSUPPORTED(fmi3GetShiftFraction)
UNSUPPORTED(fmi3GetString) UNSUPPORTED(fmi3GetUInt16) UNSUPPORTED(fmi3GetUInt32) UNSUPPORTED(fmi3GetUInt64)
UNSUPPORTED(fmi3GetUInt8) UNSUPPORTED(fmi3GetVariableDependencies) UNSUPPORTED(fmi3InstantiateModelExchange)
UNSUPPORTED(fmi3InstantiateScheduledExecution) UNSUPPORTED(fmi3Reset) UNSUPPORTED(fmi3SerializeFMUState)
UNSUPPORTED(fmi3SerializedFMUStateSize) UNSUPPORTED(fmi3SetBinary) UNSUPPORTED(fmi3SetBoolean)
UNSUPPORTED(fmi3SetClock) UNSUPPORTED(fmi3SetContinuousStates) UNSUPPORTED(fmi3SetDebugLogging)
UNSUPPORTED(fmi3SetFMUState) UNSUPPORTED(fmi3SetFloat32) UNSUPPORTED(fmi3SetInt16) UNSUPPORTED(fmi3SetInt32)
UNSUPPORTED(fmi3SetInt64) UNSUPPORTED(fmi3SetInt8) UNSUPPORTED(fmi3SetIntervalDecimal)
UNSUPPORTED(fmi3SetIntervalFraction) UNSUPPORTED(fmi3SetShiftDecimal) UNSUPPORTED(fmi3SetShiftFraction)
UNSUPPORTED(fmi3SetString) UNSUPPORTED(fmi3SetTime) UNSUPPORTED(fmi3SetUInt16) UNSUPPORTED(fmi3SetUInt32)
UNSUPPORTED(fmi3SetUInt64) UNSUPPORTED(fmi3SetUInt8) UNSUPPORTED(fmi3UpdateDiscreteStates)
