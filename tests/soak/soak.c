/* Soak: one SmaFinger instance stepped N times (h = 1 ms) with the wire temperature swept
 * 23–100 degC (period 20 s, so every step changes the input and the delay line and the
 * hysteresis keep working), sampling the process's resident memory as it goes.
 * Prints the figures as a markdown table; exits 1 if RSS grew by more than 1 MiB after the
 * first sample taken past warm-up.
 *
 *     soak <extracted SmaFinger dir> <steps>
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../memcheck/fmu.h"

#define H 1e-3
#define SAMPLES 10
#define TWO_PI 6.283185307179586

static long rss_kib(void) {
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, resident = 0;
    if (!f || fscanf(f, "%ld %ld", &pages, &resident) != 2) {
        fprintf(stderr, "cannot read /proc/self/statm\n");
        exit(2);
    }
    fclose(f);
    return resident * sysconf(_SC_PAGESIZE) / 1024;
}

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s <extracted SmaFinger dir> <steps>\n", argv[0]);
        return 2;
    }
    Fmu f;
    fmu_load(&f, argv[1]);
    long steps = strtol(argv[2], NULL, 10);
    fmi2ValueReference t_wire = 0, phi = 10; /* SmaFinger: T_wire input, phi output */
    LogCount log = {0, 0, 1};
    fmi2CallbackFunctions cb = fmu_callbacks(&log);
    fmi2Component c = f.instantiate("soak", 1, f.guid, f.resources, &cb, 0, 0);
    if (!c) return 1;
    expect_status("fmi2SetupExperiment", f.setup_experiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    expect_status("fmi2EnterInitializationMode", f.enter_initialization_mode(c), fmi2OK);
    expect_status("fmi2ExitInitializationMode", f.exit_initialization_mode(c), fmi2OK);
    long rss_init = rss_kib(), rss_warm = 0, rss_max = 0;
    double phi_min = 1e300, phi_max = -1e300, t0 = now();
    long warm = steps / SAMPLES > 0 ? steps / SAMPLES : 1;
    for (long n = 0; n < steps; n++) {
        double t = (double)n * H;
        double temp = 23.0 + 38.5 * (1.0 - cos(TWO_PI * t / 20.0));
        expect_status("fmi2SetReal", f.set_real(c, &t_wire, 1, &temp), fmi2OK);
        fmi2Status s = f.do_step(c, t, H, 1);
        if (s != fmi2OK) {
            fprintf(stderr, "fmi2DoStep returned %d at step %ld\n", s, n);
            return 1;
        }
        double p;
        expect_status("fmi2GetReal", f.get_real(c, &phi, 1, &p), fmi2OK);
        if (p < phi_min) phi_min = p;
        if (p > phi_max) phi_max = p;
        if ((n + 1) % warm == 0) {
            long r = rss_kib();
            if (n + 1 == warm) rss_warm = r;
            if (r > rss_max) rss_max = r;
        }
    }
    double secs = now() - t0;
    long rss_end = rss_kib();
    f.free_instance(c);
    fmu_unload(&f);
    printf("| steps | simulated | wall time | steps/s | RSS after init | RSS after %ld steps | "
           "RSS at end | max RSS | phi range |\n",
           warm);
    printf("|---|---|---|---|---|---|---|---|---|\n");
    printf("| %ld | %.0f s | %.2f s | %.3g | %ld KiB | %ld KiB | %ld KiB | %ld KiB | "
           "%.2f–%.2f° |\n",
           steps, (double)steps * H, secs, (double)steps / secs, rss_init, rss_warm,
           rss_end, rss_max, phi_min, phi_max);
    if (rss_max - rss_warm > 1024) {
        fprintf(stderr, "RSS grew by %ld KiB after warm-up\n", rss_max - rss_warm);
        return 1;
    }
    return 0;
}
