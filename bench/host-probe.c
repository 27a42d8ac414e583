/* host-probe: how even are this machine's two virtual CPUs, and what does running on both at
 * once cost each? Three kernels, each for SECONDS on CPU 0 alone, on CPU 1 alone, then on both
 * together (threads pinned with sched_setaffinity):
 *   fma     12 independent AVX2 fused multiply-adds per iteration (core throughput; two
 *           hyperthreads of one core would halve each other's rate),
 *   chase   a dependent walk through a 16 MB random cycle (memory latency),
 *   stream  a sum over a 64 MB array (memory bandwidth).
 * Prints one line per kernel and round: the rates alone and together and together / alone.
 * Build and run: bench/host.sh (cc -O2 -mavx2 -mfma -pthread). Linux only. */
#define _GNU_SOURCE
#include <immintrin.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double seconds = 1.0;
static unsigned *cycle[2];
static double *array[2];
enum { CHASE_LEN = 4 * 1024 * 1024, STREAM_LEN = 8 * 1024 * 1024 };

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct job {
    int cpu;
    int kernel;
    double rate;
    double sink;
};

static void pin(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
        fprintf(stderr, "host-probe: cannot run on CPU %d (this machine needs two CPUs)\n", cpu);
        exit(1);
    }
}

/* iterations of 1000 x 12 FMAs per second, in thousands */
static double fma_rate(double *sink) {
    __m256d x[12];
    for (int i = 0; i < 12; i++) x[i] = _mm256_set1_pd(1.0 + i * 1e-3);
    const __m256d m = _mm256_set1_pd(0.9999999), b = _mm256_set1_pd(1e-7);
    long n = 0;
    double t = now();
    while (now() - t < seconds) {
        for (int k = 0; k < 1000; k++)
            for (int i = 0; i < 12; i++) x[i] = _mm256_fmadd_pd(x[i], m, b);
        n++;
    }
    double out[4], s = 0;
    for (int i = 0; i < 12; i++) {
        _mm256_storeu_pd(out, x[i]);
        s += out[0];
    }
    *sink = s;
    return n / (now() - t) / 1e3;
}

/* dependent loads per second, in millions */
static double chase_rate(const unsigned *next, double *sink) {
    unsigned p = 0;
    long n = 0;
    double t = now();
    while (now() - t < seconds) {
        for (int i = 0; i < 1000; i++) p = next[p];
        n++;
    }
    *sink = p;
    return n * 1000.0 / (now() - t) / 1e6;
}

/* GB/s read */
static double stream_rate(const double *x, double *sink) {
    double s = 0;
    long n = 0;
    double t = now();
    while (now() - t < seconds) {
        for (long i = 0; i < STREAM_LEN; i += 4) s += x[i] + x[i + 1] + x[i + 2] + x[i + 3];
        n++;
    }
    *sink = s;
    return n * (double)STREAM_LEN * 8 / (now() - t) / 1e9;
}

static void *work(void *arg) {
    struct job *j = arg;
    pin(j->cpu);
    switch (j->kernel) {
    case 0: j->rate = fma_rate(&j->sink); break;
    case 1: j->rate = chase_rate(cycle[j->cpu], &j->sink); break;
    default: j->rate = stream_rate(array[j->cpu], &j->sink); break;
    }
    return NULL;
}

static void one(struct job *j) {
    pthread_t t;
    pthread_create(&t, NULL, work, j);
    pthread_join(t, NULL);
}

int main(int argc, char **argv) {
    int rounds = argc > 1 ? atoi(argv[1]) : 5;
    if (argc > 2) seconds = atof(argv[2]);
    if (rounds < 1 || seconds <= 0) {
        fprintf(stderr, "usage: host-probe [ROUNDS >= 1] [SECONDS > 0]\n");
        return 2;
    }
    for (int c = 0; c < 2; c++) {
        /* one random cycle through all slots (Sattolo's shuffle) */
        cycle[c] = malloc(CHASE_LEN * sizeof(unsigned));
        array[c] = malloc(STREAM_LEN * sizeof(double));
        if (!cycle[c] || !array[c]) {
            fprintf(stderr, "host-probe: out of memory\n");
            return 1;
        }
        for (unsigned i = 0; i < CHASE_LEN; i++) cycle[c][i] = i;
        unsigned long long r = 88172645463325252ULL + c;
        for (unsigned i = CHASE_LEN - 1; i > 0; i--) {
            r ^= r << 13, r ^= r >> 7, r ^= r << 17;
            unsigned k = (unsigned)(r % i), t = cycle[c][i];
            cycle[c][i] = cycle[c][k];
            cycle[c][k] = t;
        }
        for (long i = 0; i < STREAM_LEN; i++) array[c][i] = 1e-9 * i;
    }
    static const char *names[] = {"fma (k-iter/s)", "chase (M loads/s)", "stream (GB/s)"};
    double sink = 0;
    printf("%-18s %5s %8s %8s %9s %9s %8s\n", "kernel", "round", "cpu0", "cpu1", "both:cpu0",
           "both:cpu1", "both/one");
    for (int r = 1; r <= rounds; r++) {
        for (int k = 0; k < 3; k++) {
            struct job a = {0, k, 0, 0}, b = {1, k, 0, 0};
            one(&a);
            one(&b);
            double alone0 = a.rate, alone1 = b.rate;
            pthread_t t0, t1;
            pthread_create(&t0, NULL, work, &a);
            pthread_create(&t1, NULL, work, &b);
            pthread_join(t0, NULL);
            pthread_join(t1, NULL);
            sink += a.sink + b.sink;
            printf("%-18s %5d %8.1f %8.1f %9.1f %9.1f %8.2f\n", names[k], r, alone0, alone1,
                   a.rate, b.rate, (a.rate + b.rate) / (alone0 + alone1));
        }
    }
    if (sink == 0.125) printf("\n");
    return 0;
}
