/* bench_util.h -- the clocks and the median every benchmark here uses,
 * written once.
 *
 * CPU time of the process (all threads) and of the calling thread, and
 * wall time on the monotonic clock (immune to clock steps), in seconds;
 * the median of n timings (repeated runs: the median is robust to the one
 * run a loaded machine slowed down), which sorts v in place. */
#ifndef SS_BENCH_UTIL_H
#define SS_BENCH_UTIL_H

#include <stdlib.h>
#include <time.h>

static inline double
bench_clock(clockid_t id)
{
	struct timespec ts;
	clock_gettime(id, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline double
bench_cpu_now(void)
{
	return bench_clock(CLOCK_PROCESS_CPUTIME_ID);
}

static inline double
bench_thread_cpu(void)
{
	return bench_clock(CLOCK_THREAD_CPUTIME_ID);
}

static inline double
bench_wall_now(void)
{
	return bench_clock(CLOCK_MONOTONIC);
}

static int
bench_cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static inline double
bench_median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#endif
