/* cmd_fixed_point.c -- `stickslip fixed-point`: an equilibrium of eq. (7)
 * by GSL's hybridsj root finder and the eigenvalues of the Jacobian there
 * (ss_fixedpoint.h).  At a stable fixed point the Lyapunov exponents are
 * the real parts of these eigenvalues; the table shows them also divided
 * by ln 2, the units of the paper's Table 1 (README, "Lyapunov spectra").
 *
 * At an equilibrium of eq. (7) the velocities vanish, so V2 = 0 and the
 * belt slides under body 2 at u = V0: for |V0| >> eps the friction there is
 * fk(V0) N fn(N), smooth, and the root is regular.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmds.h"
#include "common.h"
#include "stickslip/ss_io.h"
#include "opts.h"
#include "run.h"

static const char usage[] =
"Usage: stickslip fixed-point [OPTIONS] [-o FILE.h5]\n"
"\n"
"An equilibrium of eq. (7) (f(y*) = 0, GSL's hybridsj from the guess --y0)\n"
"and the eigenvalues of the Jacobian there, sorted by decreasing real part:\n"
"at a stable fixed point these real parts are the Lyapunov exponents.  With\n"
"--model nonsmooth: the limit's equilibrium, the root of its slip mode's field\n"
"(slip+ for V0 > 0; free when that root has no contact) and the eigenvalues of\n"
"that mode's Jacobian (docs/nonsmooth.md).\n"
"\n"
COMMON_USAGE_MODEL
"  (--y0 is the starting guess of the root finder here)\n"
"  --paper-method    accepted, as by every command, and changes nothing here:\n"
"                    the root finder integrates nothing\n"
"Root finder:\n"
"  --tol T           accepted residual sum_i |f_i(y)|, > 0 (default 1e-14)\n"
"  --max-iter N      iterations allowed, >= 1 (default 1000)\n"
"Output:\n"
"  -o, --output F    an HDF5 file with /fixed_point/y, eigenvalues_re, _im\n"
"  -q, --quiet       no table on stdout (the result only in -o; errors still\n"
"                    on stderr)\n"
"  -h, --help        this text\n"
"\n"
"Exit status: 0 success, 2 bad usage or input, 3 no root found or the\n"
"eigenvalue iteration failed, 4 output error.\n";

enum { O_TOL = O_COMMON_END, O_MAXITER };

static const struct option longopts[] = {
	COMMON_LONGOPTS,
	{ "tol", required_argument, NULL, O_TOL },
	{ "max-iter", required_argument, NULL, O_MAXITER },
	{ "output", required_argument, NULL, 'o' },
	{ "quiet", no_argument, NULL, 'q' },
	{ "help", no_argument, NULL, 'h' },
	{ NULL, 0, NULL, 0 },
};

int
cmd_fixed_point(int argc, char **argv, const char *command_line)
{
	common_settings cs;
	common_defaults(&cs);
	ss_fp_config fc;
	ss_fp_config_default(&fc);
	const char *out = NULL;
	int c, bad = 0, quiet = 0;
	opts_set_command("fixed-point");
	optind = 1;
	while (!bad && (c = getopt_long(argc, argv, "o:qh", longopts, NULL)) != -1) {
		if (c >= O_METHOD && c <= O_MAXSTEPS) {
			opts_error("--method, --h, --rtol, --atol, --jacobian and --max-steps do "
				   "not apply: fixed-point integrates nothing");
			bad = 1;
			continue;
		}
		int r = common_option(c, optarg, &cs);
		if (r) {
			bad = r < 0;
			continue;
		}
		switch (c) {
		case O_TOL: bad = opts_double_gt("--tol", optarg, 0, &fc.tol_f); break;
		case O_MAXITER: bad = opts_long_ge("--max-iter", optarg, 1, &fc.max_iter); break;
		case 'o': out = optarg; break;
		case 'q': quiet = 1; break;
		case 'h': common_usage(stdout, usage); return EXIT_OK;
		default: bad = 1; break;
		}
	}
	if (opts_end(bad, argc, argv))
		return EXIT_USAGE;
	if (cs.nonsmooth && common_param_given(&cs, "eps")) {   /* as common_validate */
		opts_error("%s: the nonsmooth model has no smoothing (the limit eps -> 0); "
			   "drop it", common_param_given(&cs, "eps"));
		return EXIT_USAGE;
	}
	int oc = out ? run_check_output("-o", out) : EXIT_OK;
	if (oc != EXIT_OK)
		return oc;
	char msg[1024];
	ss_h5out *h = NULL;
	if (out && !(h = ss_h5out_create(out, msg, sizeof msg))) {
		opts_error("-o %s: %s", out, msg);
		return EXIT_OUTPUT;
	}
	ss_system sys = ss_model_system(&cs.params);
	double y[SS_MODEL_DIM], re[SS_MODEL_DIM], im[SS_MODEL_DIM], res = NAN;
	long iters = 0;
	int mode = -1, st;
	memcpy(y, cs.y0, sizeof y);
	if (cs.nonsmooth) {   /* the limit: the root of its slip (or free) mode's field */
		st = ss_nonsmooth_fixed_point(&cs.params, y, &fc, &mode, &res, &iters, re, im, msg,
					      sizeof msg);
	} else {
		st = ss_fixed_point_solve(&sys, 0.0, y, &fc, &res, &iters, msg, sizeof msg);
		if (st == SS_SUCCESS)
			st = ss_jacobian_eigenvalues(&sys, 0.0, y, re, im, msg, sizeof msg);
	}
	if (st != SS_SUCCESS) {
		opts_error("V0 = %g: %s (%s)", cs.params.v0, msg, ss_status_name(st));
		ss_h5out_abort(h);
		return st == SS_EINVAL ? EXIT_USAGE : EXIT_SOLVER;
	}
	double n = ss_model_normal_force(&cs.params, y);
	if (!quiet) {
		if (cs.nonsmooth)
			printf("Fixed point of the limit eps -> 0 of eq. (7) (--model nonsmooth), "
			       "mode %s,\nV0 = %g: %ld iterations, residual sum|f| = %.3g\n\n",
			       ss_nonsmooth_mode_name(mode), cs.params.v0, iters, res);
		else
			printf("Fixed point of eq. (7), V0 = %g: %ld iterations, residual sum|f| = "
			       "%.3g\n\n", cs.params.v0, iters, res);
		for (size_t i = 0; i < SS_MODEL_DIM; i++)
			printf("  %-6s = %+.17g\n", ss_model_state_names()[i], y[i]);
		printf("  N      = %+.17g (normal force; %s)\n\n", n,
		       n > 0 ? "in contact" : "contact lost");
		printf("   i   Re(mu_i)          Im(mu_i)          Re(mu_i)/ln2\n");
		for (size_t i = 0; i < SS_MODEL_DIM; i++)
			printf("  %2zu  %+.10e  %+.10e  %+.6f\n", i + 1, re[i], im[i], re[i] / M_LN2);
		double tr = 0;
		for (size_t i = 0; i < SS_MODEL_DIM; i++)
			tr += re[i];
		printf("\n  trace (sum of Re) = %+.10e\n  %s: the largest real part is %+.3e\n", tr,
		       re[0] < 0 ? "stable" : "unstable", re[0]);
	}
	if (h) {
		int e = cs.nonsmooth
			? ss_file_nonsmooth_fixed_point_write(h, command_line, &cs.params, y, re, im,
							      res, iters, cs.y0, fc.tol_f, mode)
			: ss_file_fixed_point_write(h, command_line, &cs.params, y, re, im, res,
						    iters, cs.y0, fc.tol_f);
		return run_commit(h, e, "-o", out);
	}
	return EXIT_OK;
}
