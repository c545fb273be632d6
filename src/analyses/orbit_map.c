/* orbit_map.c -- the return map of a section and its derivative, for the
 * orbit analysis (orbit_impl.h): P^k(x) by the base stepper with the
 * section as its event (the integrator's own located crossings), the
 * monodromy matrix by the tangent system over exactly [0, T], and the
 * same cut into pieces for the periodic QR.  Every integration restarts
 * the steppers at t = 0 from the point on the section, so the map does not
 * depend on the search's history. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "orbit_impl.h"

/* P^k(x): *T and p[n].  The event must be installed on base. */
int
ss_orbit_return_map(ss_stepper *base, const ss_orbit_spec *sp, const double *x, long k, double t_first,
	   double *T, double *p, double *times, ss_orbit_result *r, char *msg, size_t len)
{
	const ss_system *sys = ss_stepper_system(base);
	ss_stepper_stats before;
	ss_stepper_get_stats(base, &before);
	int st = ss_stepper_reset(base, 0.0, x);
	double t = 0, t_max = MAP_TIME_FACTOR * t_first;
	memcpy(p, x, sys->dim * sizeof(double));
	long found = 0;
	while (st == SS_SUCCESS && found < k) {
		int a = ss_stepper_advance(base, t_max, &t, p);
		if (a == SS_EVENT) {
			if (times)
				times[found] = t;
			found++;
		}
		else if (a != SS_SUCCESS)
			st = ss_orbit_stepper_fail(base, a, msg, len);
		else {
			ss_msg(msg, len, "orbit: %ld of %ld crossings within %g of the section's "
			       "point: the map left the cycle", found, k, t_max);
			st = SS_ESOLVER;
		}
	}
	ss_orbit_add_stats(&r->stats, base, &before);
	*T = t;
	return st;
}

/* z(T) of the tangent system from (x, I, 0): M (row-major n x n) and the
 * integral of tr J. */
int
ss_orbit_monodromy(ss_stepper *ext, const double *x, double T, double *z, double *M, double *trint,
	  ss_orbit_result *r, char *msg, size_t len)
{
	size_t n = r->n;
	memset(z, 0, (n * (n + 1) + 1) * sizeof(double));
	memcpy(z, x, n * sizeof(double));
	for (size_t c = 0; c < n; c++)
		z[n + c * n + c] = 1.0;
	ss_stepper_stats before;
	ss_stepper_get_stats(ext, &before);
	double t = 0;
	int st = ss_stepper_reset(ext, 0.0, z);
	if (st == SS_SUCCESS)
		st = ss_stepper_advance(ext, T, &t, z);
	ss_orbit_add_stats(&r->stats, ext, &before);
	if (st != SS_SUCCESS)
		return ss_orbit_stepper_fail(ext, st, msg, len);
	for (size_t i = 0; i < n; i++)
		for (size_t c = 0; c < n; c++)
			M[i * n + c] = z[n + c * n + i];   /* column c is tangent vector c */
	*trint = z[n * (n + 1)];
	return SS_SUCCESS;
}


/* The maps Phi_s (row-major n x n), s = 0 .. PIECES k - 1, over the
 * pieces of the returns [times[c-1], times[c]] (times[-1] = 0) of the
 * tangent system from x, the tangent vectors reset to I at each piece's
 * start, their product into M and the trace integral. */
int
ss_orbit_segments(ss_stepper *ext, const double *x, const double *times, long k, double *z,
	 double *phis, double *M, double *trint, ss_orbit_result *r, char *msg, size_t len)
{
	size_t n = r->n;
	double *tmp = malloc(n * n * sizeof(double));
	if (!tmp)
		return SS_ENOMEM;
	memset(z, 0, (n * (n + 1) + 1) * sizeof(double));
	memcpy(z, x, n * sizeof(double));
	memset(M, 0, n * n * sizeof(double));
	for (size_t i = 0; i < n; i++)
		M[i * n + i] = 1.0;
	*trint = 0;
	ss_stepper_stats before;
	ss_stepper_get_stats(ext, &before);
	double t = 0;
	int st = SS_SUCCESS;
	for (long sg = 0; sg < PIECES * k && st == SS_SUCCESS; sg++) {
		memset(z + n, 0, (n * n + 1) * sizeof(double));
		for (size_t c = 0; c < n; c++)
			z[n + c * n + c] = 1.0;
		long cr = sg / PIECES, pc = sg % PIECES;
		double ta = cr == 0 ? 0.0 : times[cr - 1], tb = times[cr];
		double t_to = pc == PIECES - 1 ? tb : ta + (tb - ta) * (double)(pc + 1) / PIECES;
		st = ss_stepper_reset(ext, t, z);
		if (st == SS_SUCCESS)
			st = ss_stepper_advance(ext, t_to, &t, z);
		if (st != SS_SUCCESS)
			break;
		double *P = phis + (size_t)sg * n * n;
		for (size_t i = 0; i < n; i++)
			for (size_t c = 0; c < n; c++)
				P[i * n + c] = z[n + c * n + i];
		*trint += z[n * (n + 1)];
		for (size_t i = 0; i < n; i++)   /* M <- P M */
			for (size_t c = 0; c < n; c++) {
				double a = 0;
				for (size_t j = 0; j < n; j++)
					a += P[i * n + j] * M[j * n + c];
				tmp[i * n + c] = a;
			}
		memcpy(M, tmp, n * n * sizeof(double));
	}
	ss_orbit_add_stats(&r->stats, ext, &before);
	free(tmp);
	if (st != SS_SUCCESS)
		return ss_orbit_stepper_fail(ext, st, msg, len);
	return SS_SUCCESS;
}

void
ss_orbit_section_dp(size_t n, size_t ix, const double *M, const double *f, double *D, size_t ld)
{
	for (size_t i = 0, ii = 0; i < n; i++) {
		if (i == ix)
			continue;
		for (size_t j = 0, jj = 0; j < n; j++) {
			if (j == ix)
				continue;
			D[ii * ld + jj] = M[i * n + j] - f[i] * M[ix * n + j] / f[ix];
			jj++;
		}
		ii++;
	}
}
