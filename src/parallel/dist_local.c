/* dist_local.c -- ss_dist.h without MPI: one process, its worker threads. */
#include <stdio.h>

#include "stickslip/ss_dist.h"

int
ss_dist_begin(const ss_dist_codes *codes, char *msg, size_t len)
{
	(void)codes;
	if (msg && len)
		msg[0] = '\0';
	return SS_SUCCESS;
}

int
ss_dist_end(int code)
{
	return code;
}

int
ss_dist_rank(void)
{
	return 0;
}

int
ss_dist_size(void)
{
	return 1;
}

int
ss_dist_mpi(void)
{
	return 0;
}

const char *
ss_dist_build(void)
{
	return "threads only (built without MPI; meson -Dmpi=enabled adds it)";
}

/* The pool's own ends as the caller's codes; the items' pass through. */
static int
local_run(const ss_pool_spec *f, const ss_dist_codes *codes, char *msg, size_t len)
{
	int r = ss_pool_run(f, msg, len);
	if (r == SS_POOL_STOPPED)
		return codes->interrupt;
	return r < 0 ? codes->failure : r;
}

int
ss_dist_run(const ss_pool_spec *f, const ss_dist_codes *codes, char *msg, size_t len)
{
	return local_run(f, codes, msg, len);
}
