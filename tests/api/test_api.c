/* test_api.c -- the promises of the public API itself (docs/c-api.md):
 * status codes, versions, and the defaults of every config.
 *
 * 1. ss_status_name names each status by its own name, every code from the
 *    last error to SS_STOPPED distinctly, and never returns NULL.  Catches
 *    a code added without its name (it would print as SS_INFO or
 *    SS_EUNKNOWN in every message) or two codes sharing a number.
 * 2. The headers' version macros are the library's (ss_version,
 *    ss_version_number) and SS_VERSION_NUMBER is MAJOR * 1e6 + MINOR * 1e3
 *    + PATCH.  Catches a stale installed header or library.
 * 3. Each config's _INIT macro and its _default() function give the same
 *    values, field by field (the function's struct is filled with 0xff
 *    bytes first, so a field it leaves unset shows): SS_STEPPER_CONFIG_INIT,
 *    SS_LYAP_SPEC_INIT(n) for n = 3 and 8, SS_ORBIT_SPEC_INIT, SS_BASINS_SPEC_INIT,
 *    SS_FP_CONFIG_INIT, SS_CONT_CONFIG_INIT.  Catches a default edited in one place only (a
 *    program written with the macro and one with the function would then
 *    compute different things from "the defaults").  Each comparison names
 *    the fields, so a field appended to a struct without its line here
 *    fails to be checked: the sizes are pinned too (a new field changes
 *    the size; add it below and to the docs' growth rule, rule 3).
 */
#include <stddef.h>

#include "../common/check.h"

/* 1 */
static void
test_status_names(void)
{
	static const struct { int code; const char *name; } codes[] = {
		{ SS_SUCCESS, "SS_SUCCESS" }, { SS_EINVAL, "SS_EINVAL" },
		{ SS_ENOMEM, "SS_ENOMEM" }, { SS_ESOLVER, "SS_ESOLVER" },
		{ SS_ENONFINITE, "SS_ENONFINITE" }, { SS_EMAXSTEPS, "SS_EMAXSTEPS" },
		{ SS_ERHS, "SS_ERHS" }, { SS_EIO, "SS_EIO" },
		{ SS_EVENT, "SS_EVENT" }, { SS_SECTION_SHORT, "SS_SECTION_SHORT" },
		{ SS_STOPPED, "SS_STOPPED" },
	};
	for (size_t k = 0; k < sizeof codes / sizeof codes[0]; k++)
		CHECK(strcmp(ss_status_name(codes[k].code), codes[k].name) == 0,
		      "ss_status_name(%d) = %s, want %s", codes[k].code,
		      ss_status_name(codes[k].code), codes[k].name);
	/* Every code from the last error to the last information is named,
	 * none as unknown, all distinct. */
	for (int a = SS_EIO; a <= SS_STOPPED; a++) {
		CHECK(strcmp(ss_status_name(a), "SS_EUNKNOWN") != 0
		      && strcmp(ss_status_name(a), "SS_INFO") != 0, "code %d unnamed", a);
		for (int b = a + 1; b <= SS_STOPPED; b++)
			CHECK(strcmp(ss_status_name(a), ss_status_name(b)) != 0,
			      "codes %d and %d share the name %s", a, b, ss_status_name(a));
	}
	CHECK(ss_status_name(SS_EIO - 1) != NULL && ss_status_name(-1000) != NULL
	      && ss_status_name(1000) != NULL, "ss_status_name returned NULL");
}

/* 2 */
static void
test_versions(void)
{
	CHECK(ss_version_number() == SS_VERSION_NUMBER
	      && strcmp(ss_version(), SS_VERSION_STRING) == 0
	      && SS_VERSION_NUMBER == SS_VERSION_MAJOR * 1000000 + SS_VERSION_MINOR * 1000
				      + SS_VERSION_PATCH,
	      "version: library %s (%d), headers %s (%d)", ss_version(), ss_version_number(),
	      SS_VERSION_STRING, SS_VERSION_NUMBER);
}

/* 3 */
#define SAME(field) (a.field == b.field)

static void
test_stepper_config_init(void)
{
	ss_stepper_config a = SS_STEPPER_CONFIG_INIT, b;
	memset(&b, 0xff, sizeof b);
	ss_stepper_config_default(&b);
	CHECK(SAME(h) && SAME(rtol) && SAME(atol) && SAME(jac) && SAME(max_steps) && SAME(h_max)
	      && SAME(stop) && SAME(stop_data),
	      "SS_STEPPER_CONFIG_INIT and ss_stepper_config_default() differ");
	CHECK(a.stop == NULL && a.stop_data == NULL, "the default stepper config has a stop");
	CHECK(sizeof a == offsetof(ss_stepper_config, stop_data) + sizeof(void *),
	      "ss_stepper_config has a field this test does not compare");
}

static void
test_lyap_spec_init(size_t n)
{
	ss_lyap_spec a = SS_LYAP_SPEC_INIT(n), b;
	memset(&b, 0xff, sizeof b);
	ss_lyap_spec_default(&b, n);
	CHECK(SAME(t_transient) && SAME(t_total) && SAME(dt_ortho) && SAME(k) && SAME(ortho)
	      && SAME(last_from_trace) && SAME(single_precision) && SAME(n_blocks)
	      && SAME(n_running) && SAME(z) && SAME(target_stderr) && SAME(target_count)
	      && SAME(target_min_time),
	      "SS_LYAP_SPEC_INIT(%zu) and ss_lyap_spec_default(, %zu) differ", n, n);
	CHECK(a.k == n && ss_lyap_spec_vectors(&a) == n, "SS_LYAP_SPEC_INIT(%zu): k = %zu", n,
	      a.k);
	CHECK(a.target_stderr == 0, "SS_LYAP_SPEC_INIT(%zu) has a stopping rule", n);
	CHECK(sizeof a == offsetof(ss_lyap_spec, target_min_time) + sizeof(double),
	      "ss_lyap_spec has a field this test does not compare");
}

static void
test_orbit_spec_init(void)
{
	ss_orbit_spec a = SS_ORBIT_SPEC_INIT, b;
	memset(&b, 0xff, sizeof b);
	ss_orbit_spec_default(&b);
	CHECK(SAME(index) && SAME(direction) && SAME(max_period) && SAME(t_search)
	      && SAME(detect_tol) && SAME(basin_tol) && SAME(newton_tol) && SAME(max_newton)
	      && SAME(t_quiet) && SAME(t_quiet_after) && SAME(progress) && SAME(progress_data)
	      && SAME(resolution) && SAME(map_evals) && SAME(segments),
	      "SS_ORBIT_SPEC_INIT and ss_orbit_spec_default() differ");
	CHECK(a.map_evals == 0, "SS_ORBIT_SPEC_INIT bounds the maps");
	CHECK(a.segments == 1, "SS_ORBIT_SPEC_INIT is not single shooting");
	/* the last field is an int: its end rounded up to the alignment */
	const size_t al = _Alignof(ss_orbit_spec),
		     end = offsetof(ss_orbit_spec, segments) + sizeof(int);
	CHECK(sizeof a == (end + al - 1) / al * al,
	      "ss_orbit_spec has a field this test does not compare");
}

static void
test_fp_config_init(void)
{
	ss_fp_config a = SS_FP_CONFIG_INIT, b;
	memset(&b, 0xff, sizeof b);
	ss_fp_config_default(&b);
	CHECK(SAME(tol_f) && SAME(max_iter), "SS_FP_CONFIG_INIT and ss_fp_config_default() differ");
	CHECK(sizeof a == offsetof(ss_fp_config, max_iter) + sizeof(long),
	      "ss_fp_config has a field this test does not compare");
}

static void
test_basins_spec_init(void)
{
	ss_basins_spec a = SS_BASINS_SPEC_INIT, b;
	memset(&b, 0xff, sizeof b);
	ss_basins_spec_default(&b);
	CHECK(SAME(sys) && SAME(type) && SAME(cfg.h) && SAME(cfg.rtol) && SAME(cfg.atol)
	      && SAME(cfg.jac) && SAME(cfg.max_steps) && SAME(cfg.h_max) && SAME(cfg.stop)
	      && SAME(cfg.stop_data)
	      && SAME(base) && SAME(axis[0]) && SAME(axis[1]) && SAME(lo[0]) && SAME(lo[1])
	      && SAME(hi[0]) && SAME(hi[1]) && SAME(n[0]) && SAME(n[1]) && SAME(random)
	      && SAME(seed) && SAME(component) && SAME(direction) && SAME(t_max)
	      && SAME(max_period) && SAME(tol) && SAME(confirm) && SAME(match_tol)
	      && SAME(t_check) && SAME(threads) && SAME(progress) && SAME(stop)
	      && SAME(progress_data),
	      "SS_BASINS_SPEC_INIT and ss_basins_spec_default() differ");
	CHECK(sizeof a == offsetof(ss_basins_spec, progress_data) + sizeof(void *),
	      "ss_basins_spec has a field this test does not compare");
}

static void
test_cont_config_init(void)
{
	ss_cont_config a = SS_CONT_CONFIG_INIT, b;
	memset(&b, 0xff, sizeof b);
	ss_cont_config_default(&b);
	CHECK(SAME(set_param) && SAME(set_data) && SAME(p0) && SAME(p_min) && SAME(p_max)
	      && SAME(direction) && SAME(ds) && SAME(ds_min) && SAME(ds_max) && SAME(max_points)
	      && SAME(newton_tol) && SAME(max_newton) && SAME(locate_tol) && SAME(fd_step)
	      && SAME(max_period) && SAME(progress) && SAME(progress_data)
	      && SAME(stop_at_instability) && SAME(max_halvings) && SAME(segments),
	      "SS_CONT_CONFIG_INIT and ss_cont_config_default() differ");
	CHECK(a.segments == 1, "SS_CONT_CONFIG_INIT is not single shooting");
	CHECK(a.stop_at_instability == 0 && a.max_period == 0,
	      "SS_CONT_CONFIG_INIT ends a branch by stability or period (rule 3: off by default)");
	/* the last field is an int: the size is its end rounded up to the
	 * struct's alignment (the tail padding) */
	const size_t al = _Alignof(ss_cont_config),
		     end = offsetof(ss_cont_config, segments) + sizeof(int);
	CHECK(sizeof a == (end + al - 1) / al * al,
	      "ss_cont_config has a field this test does not compare");
}

int
main(void)
{
	test_status_names();
	test_versions();
	test_stepper_config_init();
	test_lyap_spec_init(3);
	test_lyap_spec_init(SS_MODEL_DIM);
	test_orbit_spec_init();
	test_fp_config_init();
	test_basins_spec_init();
	test_cont_config_init();
	return check_done("test_api");
}
