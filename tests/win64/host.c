/* A minimal FMI 2.0 Co-Simulation master of the steering FMU, the same source for both
 * platforms (fmi2_host.h): built with mingw-w64 it loads SteeringSystem.dll and runs under
 * wine; built natively it loads SteeringSystem.so. It runs the swept sine in angle mode with
 * the kingpin moments fed back and prints one line every 10th step:
 *
 *   t  steeringWheelAngle  its rate  wheel.angleLeft  wheel.angleRight   (%.17g)
 *
 * usage: host LIBRARY GUID VR_MODE VR_ANGLE VR_MOMENT_LEFT VR_MOMENT_RIGHT VR_WHEEL_LEFT VR_WHEEL_RIGHT
 *             [-u URI] [-p FILE] [-c VR,STEP] [-w|-r FILE]
 * (tests/win64/run.sh reads the GUID and the value references from modelDescription.xml).
 * -w FILE writes the angle and rate of every step as the bits of the doubles; -r FILE uses
 * those instead of computing them. -u URI is the fmuResourceLocation; -p FILE sets the
 * parameters it lists before initialisation ends (fmi2_host.h, set_parameters): the
 * featured instance, every feature on, its boost map relative to URI. -c VR,STEP sets the
 * Integer VR to 1 before step STEP (steer-by-wire's clutch closed mid-run). */
#include "fmi2_host.h"

int main(int argc, char **argv) {
    int reading = 0;
    FILE *inputs = NULL;
    const char *parameters = NULL;
    unsigned clutch = 0;
    int clutch_step = -1;
    int usage = argc < 9 || (argc - 9) % 2;
    for (int at = 9; at + 1 < argc && !usage; at += 2) {
        if (!strcmp(argv[at], "-u"))
            resource_location = argv[at + 1];
        else if (!strcmp(argv[at], "-p"))
            parameters = argv[at + 1];
        else if (!strcmp(argv[at], "-c"))
            usage = sscanf(argv[at + 1], "%u,%d", &clutch, &clutch_step) != 2;
        else if (!(inputs = inputs_option(at + 2, argv, at, &reading)))
            usage = 1;
    }
    if (usage) {
        fprintf(stderr, "usage: %s LIBRARY GUID VR_MODE VR_ANGLE VR_ML VR_MR VR_WL VR_WR [-u URI] [-p FILE] [-c VR,STEP] [-w|-r FILE]\n", argv[0]);
        return 1;
    }
    Fmi2 f = load(argv[1]);
    fmi2ValueReference mode = (fmi2ValueReference)atoi(argv[3]), angle = (fmi2ValueReference)atoi(argv[4]);
    fmi2ValueReference moments[2] = {(fmi2ValueReference)atoi(argv[5]), (fmi2ValueReference)atoi(argv[6])};
    fmi2ValueReference wheels[2] = {(fmi2ValueReference)atoi(argv[7]), (fmi2ValueReference)atoi(argv[8])};
    const double stiffness = -2250.0; /* N.m/rad */
    const int angle_mode = 1, first = 1, closed = 1;
    double wheel[2], moment[2], delta, rate;

    fmi2Component c = start(&f, "host", argv[2], duration);
    check(f.set_integer(c, &mode, 1, &angle_mode), "fmi2SetInteger");
    if (parameters) set_parameters(&f, c, parameters);
    check(f.exit_init(c), "fmi2ExitInitializationMode");
    check(f.get_real(c, wheels, 2, wheel), "fmi2GetReal");
    for (int k = 0; k <= steps; k++) {
        double t = k * h;
        swept_sine(t, inputs, reading, &delta, &rate);
        if (k % 10 == 0)
            printf("%.17g %.17g %.17g %.17g %.17g\n", t, delta, rate, wheel[0], wheel[1]);
        if (k == steps) break;
        if (k == clutch_step) {
            fmi2ValueReference vr = (fmi2ValueReference)clutch;
            check(f.set_integer(c, &vr, 1, &closed), "fmi2SetInteger (clutch)");
        }
        moment[0] = stiffness * wheel[0];
        moment[1] = stiffness * wheel[1];
        check(f.set_real(c, &angle, 1, &delta), "fmi2SetReal (angle)");
        check(f.set_derivatives(c, &angle, 1, &first, &rate), "fmi2SetRealInputDerivatives");
        check(f.set_real(c, moments, 2, moment), "fmi2SetReal (moments)");
        check(f.do_step(c, t, h, 1), "fmi2DoStep");
        check(f.get_real(c, wheels, 2, wheel), "fmi2GetReal");
    }
    check(f.terminate(c), "fmi2Terminate");
    f.free_instance(c);
    if (inputs) fclose(inputs);
    return 0;
}
