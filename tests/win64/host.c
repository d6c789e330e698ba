/* A minimal FMI 2.0 Co-Simulation master, the same source for both platforms: built with
 * mingw-w64 it loads SteeringSystem.dll (LoadLibrary/GetProcAddress) and runs under wine;
 * built natively it loads SteeringSystem.so (dlopen/dlsym). It runs the swept sine in
 * angle mode with the kingpin moments fed back and prints one line every 10th step:
 *
 *   t  steeringWheelAngle  its rate  wheel.angleLeft  wheel.angleRight   (%.17g)
 *
 * usage: host LIBRARY GUID VR_MODE VR_ANGLE VR_MOMENT_LEFT VR_MOMENT_RIGHT VR_WHEEL_LEFT VR_WHEEL_RIGHT [-w|-r FILE]
 * (tests/win64/run.sh reads the GUID and the value references from modelDescription.xml).
 * -w FILE writes the angle and rate of every step as the bits of the doubles; -r FILE uses
 * those instead of computing them, so two hosts whose libm's sin and cos differ in the
 * last bit can still give both binaries exactly the same inputs. */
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

/* The few FMI 2.0 types this host needs (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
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

static void *lib;
static void *get(const char *name) {
    void *f = SYM(lib, name);
    if (!f) { fprintf(stderr, "host: %s is not exported\n", name); exit(2); }
    return f;
}

static void check(fmi2Status status, const char *call) {
    if (status != 0) { fprintf(stderr, "host: %s returned status %d\n", call, status); exit(3); }
}

int main(int argc, char **argv) {
    FILE *inputs = NULL;
    int reading = 0;
    if (argc == 11 && (!strcmp(argv[9], "-w") || !strcmp(argv[9], "-r"))) {
        reading = argv[9][1] == 'r';
        inputs = fopen(argv[10], reading ? "r" : "w");
        if (!inputs) { fprintf(stderr, "host: cannot open %s\n", argv[10]); return 1; }
    } else if (argc != 9) {
        fprintf(stderr, "usage: %s LIBRARY GUID VR_MODE VR_ANGLE VR_ML VR_MR VR_WL VR_WR [-w|-r FILE]\n", argv[0]);
        return 1;
    }
    lib = OPEN(argv[1]);
    if (!lib) { fprintf(stderr, "host: cannot load %s\n", argv[1]); return 2; }
    fmi2ValueReference mode = (fmi2ValueReference)atoi(argv[3]), angle = (fmi2ValueReference)atoi(argv[4]);
    fmi2ValueReference moments[2] = {(fmi2ValueReference)atoi(argv[5]), (fmi2ValueReference)atoi(argv[6])};
    fmi2ValueReference wheels[2] = {(fmi2ValueReference)atoi(argv[7]), (fmi2ValueReference)atoi(argv[8])};

    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int) = get("fmi2Instantiate");
    fmi2Status (*setup)(fmi2Component, int, double, double, int, double) = get("fmi2SetupExperiment");
    fmi2Status (*enter_init)(fmi2Component) = get("fmi2EnterInitializationMode");
    fmi2Status (*exit_init)(fmi2Component) = get("fmi2ExitInitializationMode");
    fmi2Status (*set_integer)(fmi2Component, const fmi2ValueReference *, size_t, const int *) = get("fmi2SetInteger");
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const double *) = get("fmi2SetReal");
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, double *) = get("fmi2GetReal");
    fmi2Status (*set_derivatives)(fmi2Component, const fmi2ValueReference *, size_t, const int *, const double *) = get("fmi2SetRealInputDerivatives");
    fmi2Status (*do_step)(fmi2Component, double, double, int) = get("fmi2DoStep");
    fmi2Status (*terminate)(fmi2Component) = get("fmi2Terminate");
    void (*free_instance)(fmi2Component) = get("fmi2FreeInstance");

    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("host", 1 /* fmi2CoSimulation */, argv[2], "", &callbacks, 0, 0);
    if (!c) { fprintf(stderr, "host: fmi2Instantiate failed\n"); return 3; }

    /* Swept sine: 25 deg amplitude, frequency 0.2 Hz to 2 Hz linearly over 10 s, 1 ms steps. */
    const double pi = 3.14159265358979323846, amplitude = 25.0 * pi / 180.0;
    const double f0 = 0.2, f1 = 2.0, duration = 10.0, h = 1e-3, stiffness = -2250.0; /* N.m/rad */
    const int steps = 10000, angle_mode = 1, first = 1;
    double wheel[2], moment[2];

    check(setup(c, 0, 0.0, 0.0, 1, duration), "fmi2SetupExperiment");
    check(enter_init(c), "fmi2EnterInitializationMode");
    check(set_integer(c, &mode, 1, &angle_mode), "fmi2SetInteger");
    check(exit_init(c), "fmi2ExitInitializationMode");
    check(get_real(c, wheels, 2, wheel), "fmi2GetReal");
    for (int k = 0; k <= steps; k++) {
        double t = k * h;
        double phase = 2.0 * pi * (f0 * t + 0.5 * (f1 - f0) * t * t / duration);
        double delta = amplitude * sin(phase);
        double rate = amplitude * cos(phase) * 2.0 * pi * (f0 + (f1 - f0) * t / duration);
        uint64_t bits[2];
        if (inputs && reading) {
            if (fscanf(inputs, "%" SCNx64 " %" SCNx64, &bits[0], &bits[1]) != 2) { fprintf(stderr, "host: short input file\n"); return 1; }
            memcpy(&delta, &bits[0], 8);
            memcpy(&rate, &bits[1], 8);
        } else if (inputs) {
            memcpy(&bits[0], &delta, 8);
            memcpy(&bits[1], &rate, 8);
            fprintf(inputs, "%016" PRIx64 " %016" PRIx64 "\n", bits[0], bits[1]);
        }
        if (k % 10 == 0)
            printf("%.17g %.17g %.17g %.17g %.17g\n", t, delta, rate, wheel[0], wheel[1]);
        if (k == steps) break;
        moment[0] = stiffness * wheel[0];
        moment[1] = stiffness * wheel[1];
        check(set_real(c, &angle, 1, &delta), "fmi2SetReal (angle)");
        check(set_derivatives(c, &angle, 1, &first, &rate), "fmi2SetRealInputDerivatives");
        check(set_real(c, moments, 2, moment), "fmi2SetReal (moments)");
        check(do_step(c, t, h, 1), "fmi2DoStep");
        check(get_real(c, wheels, 2, wheel), "fmi2GetReal");
    }
    check(terminate(c), "fmi2Terminate");
    free_instance(c);
    if (inputs) fclose(inputs);
    return 0;
}
