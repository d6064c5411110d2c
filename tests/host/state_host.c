/* A C host that hands an FMU state buffers (fmi2DeSerializeFMUstate, fmi2SetFMUstate) and
 * prints the status of each call: what a native tool sees when a buffer is refused.
 *
 * usage: state_host LIBPYTHON FMU_SO RESOURCES_URI GUID H FILE...
 * Instantiates and initialises the FMU, steps once, serialises its state; then for each
 * FILE prints "deserialize FILE <status>" and "set FILE <status>" (fmi2SetFMUstate of what
 * deserialising gave, NULL when it was refused: a host that did not check the status);
 * then "restore <status of deserialising and setting its own state>" and "step <status>". */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef int fmi2Status;
typedef void (*fmi2Logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
typedef struct {
    fmi2Logger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void *stepFinished;
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void logger(void *env, const char *name, fmi2Status status, const char *cat, const char *msg, ...) {
    (void)env; (void)cat;
    fprintf(stderr, "[%s status %d] %s\n", name, status, msg);
}

static void *sym(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) { fprintf(stderr, "missing %s: %s\n", name, dlerror()); exit(3); }
    return f;
}

static char *slurp(const char *path, size_t *n) {
    FILE *f = fopen(path, "rb");
    if (!f) { perror(path); exit(3); }
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc(size ? (size_t)size : 1);
    *n = fread(buf, 1, (size_t)size, f);
    fclose(f);
    return buf;
}

int main(int argc, char **argv) {
    if (argc < 6) { fprintf(stderr, "usage: see the source\n"); return 2; }
    if (!dlopen(argv[1], RTLD_NOW | RTLD_GLOBAL)) { fprintf(stderr, "libpython: %s\n", dlerror()); return 3; }
    void *lib = dlopen(argv[2], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "FMU: %s\n", dlerror()); return 3; }
    double H = atof(argv[5]);
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *,
                                 fmi2Boolean, fmi2Boolean) = sym(lib, "fmi2Instantiate");
    fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) =
        sym(lib, "fmi2SetupExperiment");
    fmi2Status (*enter)(fmi2Component) = sym(lib, "fmi2EnterInitializationMode");
    fmi2Status (*leave)(fmi2Component) = sym(lib, "fmi2ExitInitializationMode");
    fmi2Status (*step)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) = sym(lib, "fmi2DoStep");
    fmi2Status (*getState)(fmi2Component, fmi2FMUstate *) = sym(lib, "fmi2GetFMUstate");
    fmi2Status (*setState)(fmi2Component, fmi2FMUstate) = sym(lib, "fmi2SetFMUstate");
    fmi2Status (*freeState)(fmi2Component, fmi2FMUstate *) = sym(lib, "fmi2FreeFMUstate");
    fmi2Status (*sizeOf)(fmi2Component, fmi2FMUstate, size_t *) = sym(lib, "fmi2SerializedFMUstateSize");
    fmi2Status (*serialize)(fmi2Component, fmi2FMUstate, char *, size_t) = sym(lib, "fmi2SerializeFMUstate");
    fmi2Status (*deserialize)(fmi2Component, const char *, size_t, fmi2FMUstate *) =
        sym(lib, "fmi2DeSerializeFMUstate");
    void (*freeInstance)(fmi2Component) = sym(lib, "fmi2FreeInstance");
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("host", 1, argv[4], argv[3], &cb, 0, 1 /* loggingOn */);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 4; }
    if (setup(c, 0, 0.0, 0.0, 0, 0.0) > 1 || enter(c) > 1 || leave(c) > 1) return 5;
    if (step(c, 0.0, H, 1) != 0) return 6;
    fmi2FMUstate own = NULL;
    size_t n = 0;
    if (getState(c, &own) != 0 || sizeOf(c, own, &n) != 0) return 7;
    char *blob = malloc(n);
    if (serialize(c, own, blob, n) != 0) return 7;
    freeState(c, &own);
    for (int i = 6; i < argc; ++i) {
        size_t m;
        char *buf = slurp(argv[i], &m);
        fmi2FMUstate s = NULL;
        fmi2Status st = deserialize(c, buf, m, &s);
        printf("deserialize %s %d\n", argv[i], st);
        printf("set %s %d\n", argv[i], setState(c, s));
        if (st == 0) freeState(c, &s);
        free(buf);
    }
    fmi2FMUstate s = NULL;
    fmi2Status st = deserialize(c, blob, n, &s);
    printf("restore %d\n", st ? st : setState(c, s));
    if (!st) freeState(c, &s);
    printf("step %d\n", step(c, H, H, 1));
    fflush(stdout);
    freeInstance(c);
    return 0;
}
