/* dist_local.c -- dist.h without MPI: one process, its worker threads. */
#include "stickslip/ss_dist.h"
#include "opts.h"

int
dist_begin(const char *command)
{
	(void)command;
	return EXIT_OK;
}

int
dist_end(int code)
{
	return code;
}

int
dist_rank(void)
{
	return 0;
}

int
dist_size(void)
{
	return 1;
}

int
dist_mpi(void)
{
	return 0;
}

const char *
dist_build(void)
{
	return "threads only (built without MPI; meson -Dmpi=enabled adds it)";
}

int
dist_run(const ss_pool_spec *f)
{
	return farm_run(f);
}
