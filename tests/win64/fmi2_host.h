/* What the test hosts share, the same source for both platforms: loading an FMU binary
 * (LoadLibrary/GetProcAddress built with mingw-w64, dlopen/dlsym natively), the few FMI 2.0
 * types and functions they call, a logger, and the study's swept sine with its inputs
 * written or read as the bits of the doubles (-w/-r FILE), so that two hosts whose libm's
 * sin and cos differ in the last bit can still give both binaries exactly the same inputs. */
#ifndef FMI2_HOST_H
#define FMI2_HOST_H

#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#define OPEN(path) ((void *)LoadLibraryA(path))
#define SYM(lib, name) ((void *)GetProcAddress((HMODULE)(lib), name))
#else
#include <dlfcn.h>
#define OPEN(path) dlopen(path, RTLD_NOW | RTLD_LOCAL)
#define SYM(lib, name) dlsym(lib, name)
#endif

/* The few FMI 2.0 types the hosts need (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status; /* 0 = OK, 1 = Warning, 2 = Discard, 3 = Error, 4 = Fatal */
typedef struct {
    void (*logger)(void *env, const char *instance, fmi2Status status, const char *category, const char *message, ...);
    void *(*allocateMemory)(size_t n, size_t size);
    void (*freeMemory)(void *p);
    void (*stepFinished)(void *env, fmi2Status status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void logger(void *env, const char *instance, fmi2Status status, const char *category, const char *message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%s] %s (status %d): ", instance, category, status);
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

/* The functions of one loaded binary. */
typedef struct {
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
    fmi2Status (*setup)(fmi2Component, int, double, double, int, double);
    fmi2Status (*enter_init)(fmi2Component);
    fmi2Status (*exit_init)(fmi2Component);
    fmi2Status (*set_integer)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
    fmi2Status (*set_string)(fmi2Component, const fmi2ValueReference *, size_t, const char *const *);
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, double *);
    fmi2Status (*set_derivatives)(fmi2Component, const fmi2ValueReference *, size_t, const int *, const double *);
    fmi2Status (*do_step)(fmi2Component, double, double, int);
    fmi2Status (*terminate)(fmi2Component);
    void (*free_instance)(fmi2Component);
} Fmi2;

static void *symbol(void *lib, const char *path, const char *name) {
    void *f = SYM(lib, name);
    if (!f) { fprintf(stderr, "host: %s does not export %s\n", path, name); exit(2); }
    return f;
}

static Fmi2 load(const char *path) {
    void *lib = OPEN(path);
    Fmi2 f;
    if (!lib) { fprintf(stderr, "host: cannot load %s\n", path); exit(2); }
    *(void **)&f.instantiate = symbol(lib, path, "fmi2Instantiate");
    *(void **)&f.setup = symbol(lib, path, "fmi2SetupExperiment");
    *(void **)&f.enter_init = symbol(lib, path, "fmi2EnterInitializationMode");
    *(void **)&f.exit_init = symbol(lib, path, "fmi2ExitInitializationMode");
    *(void **)&f.set_integer = symbol(lib, path, "fmi2SetInteger");
    *(void **)&f.set_real = symbol(lib, path, "fmi2SetReal");
    *(void **)&f.set_string = symbol(lib, path, "fmi2SetString");
    *(void **)&f.get_real = symbol(lib, path, "fmi2GetReal");
    *(void **)&f.set_derivatives = symbol(lib, path, "fmi2SetRealInputDerivatives");
    *(void **)&f.do_step = symbol(lib, path, "fmi2DoStep");
    *(void **)&f.terminate = symbol(lib, path, "fmi2Terminate");
    *(void **)&f.free_instance = symbol(lib, path, "fmi2FreeInstance");
    return f;
}

static void check(fmi2Status status, const char *call) {
    if (status != 0) { fprintf(stderr, "host: %s returned status %d\n", call, status); exit(3); }
}

/* The fmuResourceLocation the hosts instantiate with (a file: URI; "" for none, the default). */
static const char *resource_location = "";

/* An instance of `f` for the GUID, set up from 0 to `stop` and in Initialization Mode. */
static fmi2Component start(const Fmi2 *f, const char *name, const char *guid, double stop) {
    fmi2Component c = f->instantiate(name, 1 /* fmi2CoSimulation */, guid, resource_location, &callbacks, 0, 0);
    if (!c) { fprintf(stderr, "host: fmi2Instantiate of %s failed\n", name); exit(3); }
    check(f->setup(c, 0, 0.0, 0.0, 1, stop), "fmi2SetupExperiment");
    check(f->enter_init(c), "fmi2EnterInitializationMode");
    return c;
}

/* Sets the parameters of a file (-p FILE), in Initialization Mode, one a line:
 *   r VR BITS   a Real, the bits of the double in hex (no decimal conversion: msvcrt's and
 *               glibc's strtod need not round alike)
 *   i VR VALUE  an Integer
 *   s VR TEXT   a String (to the end of the line) */
static inline void set_parameters(const Fmi2 *f, fmi2Component c, const char *path) {
    char line[4096], kind, text[4096];
    unsigned vr;
    FILE *file = fopen(path, "r");
    if (!file) { fprintf(stderr, "host: cannot open %s\n", path); exit(1); }
    while (fgets(line, sizeof line, file)) {
        fmi2ValueReference ref;
        line[strcspn(line, "\r\n")] = 0;
        if (!line[0]) continue;
        if (sscanf(line, "%c %u %4095[^\n]", &kind, &vr, text) != 3) { fprintf(stderr, "host: bad line in %s: %s\n", path, line); exit(1); }
        ref = (fmi2ValueReference)vr;
        if (kind == 'r') {
            uint64_t bits = strtoull(text, NULL, 16);
            double value;
            memcpy(&value, &bits, 8);
            check(f->set_real(c, &ref, 1, &value), line);
        } else if (kind == 'i') {
            int value = atoi(text);
            check(f->set_integer(c, &ref, 1, &value), line);
        } else if (kind == 's') {
            const char *value = text;
            check(f->set_string(c, &ref, 1, &value), line);
        } else {
            fprintf(stderr, "host: bad kind in %s: %s\n", path, line);
            exit(1);
        }
    }
    fclose(file);
}

/* The -w FILE / -r FILE option at argv[at], if there: the inputs file, and whether it is read. */
static FILE *inputs_option(int argc, char **argv, int at, int *reading) {
    FILE *inputs;
    if (argc != at + 2 || (strcmp(argv[at], "-w") && strcmp(argv[at], "-r"))) return NULL;
    *reading = argv[at][1] == 'r';
    inputs = fopen(argv[at + 1], *reading ? "r" : "w");
    if (!inputs) { fprintf(stderr, "host: cannot open %s\n", argv[at + 1]); exit(1); }
    return inputs;
}

/* Swept sine: 25 deg amplitude, frequency 0.2 Hz to 2 Hz linearly over 10 s, 1 ms steps. */
static const double pi = 3.14159265358979323846, duration = 10.0, h = 1e-3;
static const int steps = 10000;

/* The steering-wheel angle and its rate at time t: computed (and written to `inputs` when
 * writing), or read from `inputs`. */
static void swept_sine(double t, FILE *inputs, int reading, double *delta, double *rate) {
    const double amplitude = 25.0 * pi / 180.0, f0 = 0.2, f1 = 2.0;
    double phase = 2.0 * pi * (f0 * t + 0.5 * (f1 - f0) * t * t / duration);
    uint64_t bits[2];
    *delta = amplitude * sin(phase);
    *rate = amplitude * cos(phase) * 2.0 * pi * (f0 + (f1 - f0) * t / duration);
    if (inputs && reading) {
        if (fscanf(inputs, "%" SCNx64 " %" SCNx64, &bits[0], &bits[1]) != 2) { fprintf(stderr, "host: short input file\n"); exit(1); }
        memcpy(delta, &bits[0], 8);
        memcpy(rate, &bits[1], 8);
    } else if (inputs) {
        memcpy(&bits[0], delta, 8);
        memcpy(&bits[1], rate, 8);
        fprintf(inputs, "%016" PRIx64 " %016" PRIx64 "\n", bits[0], bits[1]);
    }
}

#endif
