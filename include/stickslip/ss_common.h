/* ss_common.h -- status codes, version and export macro shared by every
 * stickslip header.
 *
 * Status convention (after SUNDIALS' CV_SUCCESS / CV_ROOT_RETURN / CV_*_FAIL):
 *   0          success
 *   positive   information (for example an event was found)
 *   negative   error; ss_status_name() names it.
 */
#ifndef STICKSLIP_SS_COMMON_H
#define STICKSLIP_SS_COMMON_H

#if defined(SS_BUILDING_LIBRARY) && defined(__GNUC__)
#define SS_API __attribute__((visibility("default")))
#else
#define SS_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

enum {
	SS_SUCCESS = 0,
	SS_EINVAL = -1,     /* an argument is out of its accepted range */
	SS_ENOMEM = -2,     /* allocation failed */
	SS_ESOLVER = -3,    /* the integrator failed (error test, convergence) */
	SS_ENONFINITE = -4, /* the state became NaN or infinite */
	SS_EMAXSTEPS = -5,  /* too much work before the requested time */
	SS_ERHS = -6,       /* the right-hand side or Jacobian reported an error */
	SS_EIO = -7         /* input/output error */
};

/* Name of a status code ("SS_SUCCESS", "SS_EINVAL", ...); never NULL. */
SS_API const char *ss_status_name(int status);

/* Library version, "MAJOR.MINOR.PATCH"; transfer none. */
SS_API const char *ss_version(void);

#ifdef __cplusplus
}
#endif
#endif
