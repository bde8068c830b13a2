/* `make bench`: runs every bench_* function and prints one table.
 * SPDX-License-Identifier: MIT
 */
#if defined(__linux__) && !defined(_GNU_SOURCE)
#define _GNU_SOURCE /* sched_setaffinity: the benchmarks run on one core */
#endif
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "bench.h"
#ifdef __linux__
#include <sched.h>
#include <sys/mman.h>
#endif

static const struct {
    const char *name;
    void (*fn)(ustb *);
} benches[] = {
#define X(n) {#n, bench_##n},
    USTB_LIST(X)
#undef X
};

double ustb_now(void)
{
    struct timespec ts;
    /* CPU time of this thread, not wall time: on a shared machine another job taking the
     * core does not count against the benchmark (cache sharing still does). */
#ifdef CLOCK_THREAD_CPUTIME_ID
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
#else
    clock_gettime(CLOCK_MONOTONIC, &ts);
#endif
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

void ustb_printf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    fflush(stdout);
}

void ustb_row(const char *stage, const char *name, double vertices, double seconds,
              size_t peak_bytes, const char *note)
{
    printf("| %-12s | %-22s | %10.0f | %10.3f | %9.1f | %9.2f | %8.1f | %s |\n", stage, name,
           vertices, seconds * 1e3, seconds * 1e9 / vertices, vertices / seconds / 1e6,
           (double)peak_bytes / vertices, note != NULL ? note : "");
    fflush(stdout);
}

double ustb_time(void (*fn)(void *ctx), void *ctx, double min_seconds)
{
    double best = 1e300, start = ustb_now();
    int runs = 0;
    do {
        double t0 = ustb_now(), dt;
        fn(ctx);
        dt = ustb_now() - t0;
        if (dt < best) {
            best = dt;
        }
        runs++;
    } while (ustb_now() - start < min_seconds || runs < 1);
    return best;
}

static void print_machine(void)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    char line[256];
    const char *cpu = "unknown CPU";
    static char model[256];
    if (f != NULL) {
        while (fgets(line, sizeof line, f) != NULL) {
            if (strncmp(line, "model name", 10) == 0) {
                char *c = strchr(line, ':');
                if (c != NULL) {
                    snprintf(model, sizeof model, "%s", c + 2);
                    model[strcspn(model, "\n")] = '\0';
                    cpu = model;
                }
                break;
            }
        }
        fclose(f);
    }
#if defined(__clang__)
    printf("compiler: clang %s\n", __clang_version__);
#elif defined(__GNUC__)
    printf("compiler: gcc %s\n", __VERSION__);
#else
    printf("compiler: unknown C99 compiler\n");
#endif
    printf("flags:    %s\n", USTB_FLAGS);
    {
        const char *pinned = "not pinned";
        double load = -1;
#ifdef __linux__
        /* The highest-numbered CPU allowed (or USTB_CPU): CPU 0 takes most interrupts, and
         * on the development VM it measured 30% slower than CPU 1 for the same work. */
        static char pin_text[48];
        cpu_set_t set;
        const char *want = getenv("USTB_CPU");
        int core = -1, k;
        if (sched_getaffinity(0, sizeof set, &set) == 0) {
            for (k = CPU_SETSIZE - 1; k >= 0 && core < 0; k--) {
                if (CPU_ISSET(k, &set)) {
                    core = k;
                }
            }
        }
        if (want != NULL) {
            core = atoi(want);
        }
        if (core >= 0 && core < CPU_SETSIZE) {
            CPU_ZERO(&set);
            CPU_SET(core, &set);
            if (sched_setaffinity(0, sizeof set, &set) == 0) {
                snprintf(pin_text, sizeof pin_text, "pinned to CPU %d", core);
                pinned = pin_text;
            }
        }
#endif
        f = fopen("/proc/loadavg", "r");
        if (f != NULL) {
            if (fscanf(f, "%lf", &load) != 1) {
                load = -1;
            }
            fclose(f);
        }
        printf("cpu:      %s (single-threaded, %s; times are thread CPU time)\n", cpu, pinned);
        if (load >= 0) {
            printf("load:     %.2f (1-minute average at start; above 0.5 means other work "
                   "shared the machine)\n", load);
        }
        printf("\n");
    }
}

int main(int argc, char **argv)
{
    size_t out_bytes = (size_t)2 << 30, scratch_bytes = (size_t)1 << 30;
    unsigned char *mem = NULL;
#ifdef __linux__
    void *aligned = NULL;
    /* 2 MiB aligned, so that huge pages can back the whole arena (see below). */
    if (posix_memalign(&aligned, (size_t)2 << 20, out_bytes + scratch_bytes) == 0) {
        mem = (unsigned char *)aligned;
    }
#else
    mem = (unsigned char *)malloc(out_bytes + scratch_bytes);
#endif
    size_t i;
    int pass;
    if (mem == NULL) {
        fprintf(stderr, "bench: cannot reserve arenas\n");
        return 1;
    }
#ifdef MADV_HUGEPAGE
    /* Huge pages where the kernel has them, for all of the arena or none: with a mix,
     * the same stage measured 170 or 600 ns/vertex from run to run (TLB misses). */
    (void)madvise(mem, out_bytes + scratch_bytes, MADV_HUGEPAGE);
#endif
    /* Touch every page once: otherwise the first run over fresh memory pays the kernel's
     * page faults, which a long-lived arena, the way the library is meant to be used,
     * never does. */
    memset(mem, 0, out_bytes + scratch_bytes);
    print_machine();
    /* The combined table first (issue 9), then each module's own rows. */
    for (pass = 0; pass < 2; pass++) {
        int headed = 0;
        for (i = 0; i < sizeof benches / sizeof benches[0]; i++) {
            ustb b;
            int is_table = strcmp(benches[i].name, "table") == 0;
            if (is_table != (pass == 0) ||
                (argc > 1 && strstr(benches[i].name, argv[1]) == NULL)) {
                continue;
            }
            if (pass == 1 && !headed) {
                printf("\nModule details:\n\n");
                printf("| %-12s | %-22s | %10s | %10s | %9s | %9s | %8s | %s |\n", "stage",
                       "case", "vertices", "ms", "ns/vert", "Mvert/s", "B/vert", "note");
                printf("|--------------|------------------------|------------|------------|"
                       "-----------|-----------|----------|------|\n");
                headed = 1;
            }
            ust_arena_init(&b.out, mem, out_bytes);
            ust_arena_init(&b.scratch, mem + out_bytes, scratch_bytes);
            benches[i].fn(&b);
        }
    }
    free(mem);
    return 0;
}
