/* Throughput of the divide/square-root unit on this machine, scalar (sqrtsd, divsd) and
 * packed two to an instruction (sqrtpd, divpd: SSE2, which every x86-64 CPU has and the
 * generic Rust build may use). Each figure is the time per result with 8 independent
 * dependency chains, i.e. the unit's throughput, not its latency. Built and run by
 * tools/bench/divider, which turns it into a floor on the contact kernel's time. */
#include <emmintrin.h>
#include <stdio.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

#define CHAINS 8
#define N 50000000L

int main(void) {
    double s[CHAINS], d[CHAINS], best[4] = {1e9, 1e9, 1e9, 1e9};
    __m128d ps[CHAINS], pd[CHAINS];
    const __m128d one = _mm_set1_pd(1.0);
    double sink = 0.0;
    for (int rep = 0; rep < 3; rep++) {
        for (int k = 0; k < CHAINS; k++) {
            s[k] = d[k] = 1.0 + 0.1 * k;
            ps[k] = pd[k] = _mm_set1_pd(1.0 + 0.1 * k);
        }
        double t0 = now();
        for (long i = 0; i < N; i++)
            for (int k = 0; k < CHAINS; k++)
                __asm__("sqrtsd %1, %0" : "=x"(s[k]) : "x"(s[k] + 1.0));
        double t1 = now();
        for (long i = 0; i < N; i++)
            for (int k = 0; k < CHAINS; k++)
                __asm__("divsd %1, %0" : "+x"(d[k]) : "x"(d[k] + 0.5));
        double t2 = now();
        for (long i = 0; i < N; i++)
            for (int k = 0; k < CHAINS; k++)
                ps[k] = _mm_sqrt_pd(_mm_add_pd(ps[k], one));
        double t3 = now();
        for (long i = 0; i < N; i++)
            for (int k = 0; k < CHAINS; k++)
                pd[k] = _mm_div_pd(one, _mm_add_pd(pd[k], one));
        double t4 = now();
        double per[4] = {(t1 - t0) / (N * CHAINS), (t2 - t1) / (N * CHAINS),
                         (t3 - t2) / (2.0 * N * CHAINS), (t4 - t3) / (2.0 * N * CHAINS)};
        for (int q = 0; q < 4; q++)
            if (per[q] < best[q]) best[q] = per[q];
        for (int k = 0; k < CHAINS; k++) {
            double o[2];
            _mm_storeu_pd(o, _mm_add_pd(ps[k], pd[k]));
            sink += s[k] + d[k] + o[0];
        }
    }
    /* ns per result, best of 3: sqrt scalar, div scalar, sqrt packed, div packed */
    printf("%.4f %.4f %.4f %.4f\n", 1e9 * best[0], 1e9 * best[1], 1e9 * best[2], 1e9 * best[3]);
    fprintf(stderr, "(checksum %g)\n", sink);
    return 0;
}
