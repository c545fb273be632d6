/* farm.c -- ss_pool_run's outcome as the program's exit code; see farm.h. */
#include "farm.h"
#include "opts.h"

int
farm_run(const ss_pool_spec *f)
{
	char msg[SS_POOL_MSG];
	int r = ss_pool_run(f, msg, sizeof msg);
	if (r == SS_POOL_STOPPED)
		return EXIT_INTERRUPT;
	if (r < 0) {   /* the pool's own failure: no threads, no memory */
		opts_error("%s", msg);
		return EXIT_SOLVER;
	}
	if (r != EXIT_OK && msg[0])   /* compute's exit code and message */
		opts_error("%s", msg);
	return r;
}
