# libstickslip.pxd -- the public C API (include/stickslip) as the engine
# module uses it: declarations only, each as its header has it.  Every
# function here is thread-safe on distinct objects and may run without the GIL.

cdef extern from "stickslip/stickslip.h" nogil:
    # ss_common.h
    enum:
        SS_SUCCESS
        SS_EVENT
        SS_SECTION_SHORT
        SS_STOPPED
        SS_EINVAL
        SS_ENOMEM
        SS_ESOLVER
        SS_ENONFINITE
        SS_EMAXSTEPS
        SS_ERHS
        SS_EIO
    const char *ss_status_name(int status)
    const char *ss_version()
    int ss_version_number()
    const char *SS_VERSION_STRING
    int SS_VERSION_NUMBER

    # ss_system.h
    ctypedef int (*ss_rhs_fn)(double t, const double *y, double *dydt, void *params)
    ctypedef int (*ss_jac_fn)(double t, const double *y, double *dfdy, double *dfdt,
                              void *params)
    ctypedef double (*ss_h_limit_fn)(double t, const double *y, void *params)
    ctypedef struct ss_system:
        ss_rhs_fn rhs
        ss_jac_fn jac
        size_t dim
        void *params
        ss_h_limit_fn h_limit

    # ss_model.h
    enum:
        SS_MODEL_DIM
        SS_V1
    ctypedef struct ss_params:
        double v0
        double eps
    void ss_params_default(ss_params *p)
    size_t ss_params_count()
    const char *ss_params_name(size_t i)
    const char *ss_params_describe(size_t i)
    double ss_params_get(const ss_params *p, size_t i)
    int ss_params_positive(size_t i)
    int ss_params_set(ss_params *p, const char *name, double value)
    int ss_params_set_msg(ss_params *p, const char *name, double value, char *msg, size_t len)
    int ss_params_check(const ss_params *p, const char **bad_name)
    const char *const *ss_model_state_names()
    ss_system ss_model_system(ss_params *p)
    int ss_model_rhs(double t, const double *y, double *dydt, void *params)
    int ss_model_jac(double t, const double *y, double *dfdy, double *dfdt, void *params)
    double ss_model_normal_force(const ss_params *p, const double *y)
    double ss_model_friction(const ss_params *p, const double *y)

    # ss_nonsmooth.h
    double ss_nonsmooth_friction(const ss_params *p, const double *y)

    # ss_stepper.h
    enum:
        SS_JAC_ANALYTIC
        SS_JAC_FD
        SS_EVENT_RISING
        SS_EVENT_FALLING
        SS_EVENT_EITHER
        SS_STOP_POLL_STEPS
        SS_STEPPER_FIXED_STEP
        SS_STEPPER_ADAPTIVE
        SS_STEPPER_JACOBIAN
        SS_STEPPER_NEEDS_JAC
        SS_STEPPER_STIFF
        SS_STEPPER_EVENTS
        SS_STEPPER_H_LIMIT
        SS_STEPPER_VARIABLE_ORDER
        SS_STEPPER_TANGENT_ONLY
        SS_STEPPER_NONSMOOTH
    ctypedef struct ss_stepper_config:
        double h
        double rtol
        double atol
        int jac
        long max_steps
        double h_max
        int (*stop)(void *data)
        void *stop_data
    ctypedef struct ss_stepper_stats:
        long steps
        long rhs_evals
        long jac_evals
        long lin_setups
        long err_test_fails
        long conv_fails
        double last_h
    ctypedef struct ss_stepper:
        pass
    ctypedef struct ss_stepper_type:
        pass
    ctypedef double (*ss_event_fn)(double t, const double *y, void *data)
    const ss_stepper_type *ss_stepper_rk4
    const ss_stepper_type *ss_stepper_rkck
    const ss_stepper_type *ss_stepper_rk8pd
    size_t ss_stepper_type_count()
    const ss_stepper_type *ss_stepper_type_at(size_t i)
    const ss_stepper_type *ss_stepper_type_by_name(const char *name)
    const ss_stepper_type *ss_stepper_nonsmooth
    ss_system ss_model_system_for(const ss_stepper_type *type, ss_params *p)
    const char *ss_stepper_type_name(const ss_stepper_type *t)
    const char *ss_stepper_type_summary(const ss_stepper_type *t)
    const char *ss_stepper_type_cost(const ss_stepper_type *t)
    unsigned ss_stepper_type_flags(const ss_stepper_type *t)
    int ss_stepper_type_has(const ss_stepper_type *t, unsigned flags)
    int ss_stepper_type_order(const ss_stepper_type *t)
    const ss_stepper_type *ss_stepper_type_tangent(const ss_stepper_type *t)
    int ss_stepper_type_check(const ss_stepper_type *t, const ss_stepper_config *cfg,
                              char *msg, size_t len)
    void ss_stepper_config_default(ss_stepper_config *cfg)
    ss_stepper *ss_stepper_alloc(const ss_stepper_type *t, const ss_system *sys,
                                 const ss_stepper_config *cfg, char *msg, size_t len)
    void ss_stepper_free(ss_stepper *s)
    void ss_stepper_get_stats(const ss_stepper *s, ss_stepper_stats *st)
    const char *ss_stepper_error(const ss_stepper *s)

    # ss_trajectory.h
    ctypedef int (*ss_sample_fn)(double t, const double *y, void *data)
    ctypedef struct ss_trajectory_spec:
        double t0
        double t_out_start
        double t_end
        double dt_out
    long ss_trajectory_count(const ss_trajectory_spec *spec)
    int ss_trajectory_check(const ss_trajectory_spec *spec, char *msg, size_t len)
    int ss_trajectory_run(ss_stepper *s, const ss_trajectory_spec *spec, const double *y0,
                          ss_sample_fn sink, void *data)

    # ss_section.h
    double ss_event_component(double t, const double *y, void *data)
    ctypedef int (*ss_crossing_fn)(long k, double t, const double *y, void *data)
    ctypedef int (*ss_section_progress_fn)(double t, long found, void *data)
    ctypedef struct ss_section_spec:
        ss_event_fn g
        int direction
        void *g_data
        long skip
        long keep
        double t_max
        double chunk
        ss_section_progress_fn progress
        void *progress_data
    ctypedef struct ss_section_result:
        long found
        long kept
        double t_reached
    int ss_section_check(const ss_section_spec *spec, double t0, char *msg, size_t len)
    int ss_section_run(ss_stepper *s, double t0, const double *y0, const ss_section_spec *spec,
                       ss_crossing_fn sink, void *data, ss_section_result *res, double *y_end)

    # ss_sweep.h
    enum:
        SS_START_ZERO
        SS_START_CONTINUE
    ctypedef struct ss_sweep_spec:
        const ss_stepper_type *type
        ss_stepper_config cfg
        ss_params base
        size_t param
        const double *values
        size_t n
        size_t component
        int direction
        long skip
        long keep
        double t_max
        int start
        double y0[8]
        int threads
    ctypedef struct ss_sweep_result:
        size_t index
        double value
        int status
        long found
        long kept
        double t_reached
        double y_end[8]
        const double *t
        const double *y
        const char *message
        double cpu_seconds
    ctypedef int (*ss_sweep_done_fn)(const ss_sweep_result *r, void *data)
    ctypedef int (*ss_sweep_stop_fn)(void *data)
    void ss_sweep_values(double frm, double to, size_t n, double *v)
    int ss_sweep_check(const ss_sweep_spec *spec, char *msg, size_t len)
    int ss_sweep_run(const ss_sweep_spec *spec, const unsigned char *todo, ss_sweep_done_fn done,
                     ss_sweep_stop_fn stop, void *data)

    # ss_journal.h (the bifurcation sweep's journal)
    ctypedef struct ss_journal:
        pass
    ss_journal *ss_journal_open(const char *path, const char *header, size_t n, long keep,
                                int resume, void (*load)(const ss_sweep_result *r, void *data),
                                void *data, char *err, size_t len)
    int ss_journal_append(ss_journal *j, const ss_sweep_result *r)
    size_t ss_journal_loaded(const ss_journal *j)
    size_t ss_journal_damaged(const ss_journal *j)
    void ss_journal_close(ss_journal *j, int remove_file)
    char *ss_sweep_journal_header(const ss_sweep_spec *sp, double vmin, double vmax)
    ss_journal *ss_journal_open_records(const char *path, const char *header, size_t n,
                                        size_t rec_len, int resume,
                                        void (*load)(const double *rec, void *data), void *data,
                                        char *err, size_t len)
    int ss_journal_append_record(ss_journal *j, const double *rec)

    # ss_pool.h
    int ss_pool_default_threads()

    # ss_lyapunov.h
    enum:
        SS_ORTHO_CGS
        SS_ORTHO_MGS
        SS_ORTHO_HOUSEHOLDER
    const char *ss_ortho_name(int method)
    int ss_ortho_by_name(const char *name)
    const char *ss_lyap_kind_name(int kind)
    ctypedef struct ss_lyap_spec:
        double t_transient
        double t_total
        double dt_ortho
        size_t k
        int ortho
        int last_from_trace
        int single_precision
        size_t n_blocks
        size_t n_running
        double z
        double target_stderr
        size_t target_count
        double target_min_time
    ctypedef struct ss_lyap_result:
        size_t n, k, n_blocks, n_running
        double t_start, t_end
        long intervals
        double *exponents
        double *se
        double *second_half
        double *tolerance
        double *block_means
        double *block_edges
        double *running_t
        double *running
        double mean_div, mean_div_se
        double sum_residual
        double last_from_trace
        double last_from_trace_se
        double max_log_spread
        int saturated
        double ky_dim
        int n_positive, n_zero, n_negative
        int kind
        double *y_end
        int target_reached
        ss_stepper_stats transient_stats
        ss_stepper_stats stats
    ctypedef int (*ss_lyap_progress_fn)(double t_done, double t_total, const double *running,
                                        size_t k, void *data)
    void ss_lyap_result_free(ss_lyap_result *r)
    double ss_kaplan_yorke(const double *lam, size_t k)

    # ss_orbit.h
    enum:
        SS_ORBIT_NONE
        SS_ORBIT_FIXED_POINT
        SS_ORBIT_PERIODIC
    const char *ss_orbit_kind_name(int kind)
    ctypedef struct ss_orbit_result:
        int kind
        size_t n
        long crossings
        double period
        double t_found
        double distance
        double distance_later
        double residual
        int iterations
        long candidates
        int gave_up
        double *x
        double *mult_re
        double *mult_im
        double *exponents
        int last_from_trace
        int unresolved
        double resolution
        long qr_repetitions
        double mean_div
        double t_end
        double *y_end
        ss_stepper_stats stats
        double *error
        double *tolerance
        int lyap_kind
        int n_positive, n_zero, n_negative
        double ky_dim
    void ss_orbit_result_free(ss_orbit_result *r)

    # ss_fixedpoint.h
    ctypedef struct ss_fp_config:
        double tol_f
        long max_iter
    void ss_fp_config_default(ss_fp_config *cfg)
    int ss_fixed_point_solve(const ss_system *sys, double t, double *y, const ss_fp_config *cfg,
                             double *residual, long *iterations, char *msg, size_t len)
    int ss_jacobian_eigenvalues(const ss_system *sys, double t, const double *y, double *re,
                                double *im, char *msg, size_t len)
    # ss_nonsmooth.h: the limit's equilibrium
    enum:
        SS_NS_MODES
    const char *ss_nonsmooth_mode_name(int mode)
    int ss_nonsmooth_fixed_point(const ss_params *p, double *y, const ss_fp_config *cfg,
                                 int *mode, double *residual, long *iterations, double *re,
                                 double *im, char *msg, size_t len)

    # ss_analysis.h
    enum:
        SS_ANALYSIS_TRAJECTORY
        SS_ANALYSIS_SECTION
        SS_ANALYSIS_BIFURCATION
        SS_ANALYSIS_LYAPUNOV
        SS_LYAP_KEEP_H
        SS_LYAP_KEEP_DT_ORTHO
        SS_LYAP_KEEP_LAST
        SS_LYAP_KEEP_T_TOTAL
        SS_LYAP_KEEP_T_TRANSIENT
    double SS_PAPER_H
    long SS_SECTION_DEFAULT_COMPONENT
    int SS_SECTION_DEFAULT_DIRECTION
    long SS_SECTION_DEFAULT_SKIP
    long SS_SECTION_DEFAULT_KEEP
    double SS_SECTION_DEFAULT_T_MAX
    double SS_SWEEP_DEFAULT_FROM
    double SS_SWEEP_DEFAULT_TO
    long SS_SWEEP_DEFAULT_N
    double SS_TRAJECTORY_DEFAULT_T_END
    double SS_TRAJECTORY_DEFAULT_DT_OUT
    int ss_analysis_integrator(int analysis, const ss_stepper_type **t, ss_stepper_config *cfg)
    ctypedef struct ss_lyap_job:
        const ss_stepper_type *type
        const ss_stepper_type *tangent_type
        ss_stepper_config cfg
        ss_lyap_spec spec
        int dense_tangent
        int attractor
        double orbit_rtol
        long max_period
        double quiet_time
        ss_lyap_progress_fn progress
        int (*search_progress)(double t, double t_end, long candidates, void *data)
        void *progress_data
    void ss_lyap_job_default(ss_lyap_job *job)
    void ss_lyap_job_paper(ss_lyap_job *job, unsigned keep)
    int ss_lyap_method(const char *name, const ss_stepper_type **t,
                       const ss_stepper_type **tangent_type)
    void ss_lyap_method_name(const ss_stepper_type *t, const ss_stepper_type *tangent_type,
                             char *buf, size_t len)
    int ss_lyap_job_check(ss_lyap_job *job, char *msg, size_t len)
    int ss_lyap_job_search(const ss_lyap_job *job, ss_params *p, const double *y0,
                           ss_orbit_result **out, char *msg, size_t len)
    int ss_lyap_job_average(const ss_lyap_job *job, ss_params *p, const double *y0,
                            ss_lyap_result **out, char *msg, size_t len)
    int ss_lyap_job_run(ss_lyap_job *job, ss_params *p, const double *y0,
                        ss_orbit_result **orbit, ss_lyap_result **average, int *phase,
                        char *msg, size_t len)

    # ss_continue.h
    enum:
        SS_CONT_EQUILIBRIA
        SS_CONT_PERIODIC
        SS_CONT_FOLD
        SS_CONT_HOPF
        SS_CONT_PERIOD_DOUBLING
        SS_CONT_NEIMARK_SACKER
        SS_CONT_BRANCH_POINT
        SS_CONT_END_BOUND
        SS_CONT_END_MAX_POINTS
        SS_CONT_END_FAILURE
        SS_CONT_END_STOPPED
        SS_CONT_END_MAX_PERIOD
        SS_CONT_END_UNSTABLE
        SS_CONT_END_LEFT_MODE
    const char *ss_cont_point_name(int type)
    const char *ss_cont_end_name(int end)
    ctypedef int (*ss_cont_param_fn)(void *params, double value, void *data)
    ctypedef struct ss_cont_config:
        ss_cont_param_fn set_param
        void *set_data
        double p0
        double p_min
        double p_max
        int direction
        double ds
        double ds_min
        double ds_max
        long max_points
        double newton_tol
        int max_newton
        double locate_tol
        double fd_step
        double max_period
        int (*progress)(long point, double p, void *data)
        void *progress_data
        int stop_at_instability
        int max_halvings
        int segments
    ctypedef struct ss_cont_point:
        int type
        size_t after
        double p
        double *x
        double period
        double ev_re
        double ev_im
        double bracket
        int changes
    ctypedef struct ss_cont_branch:
        int kind
        size_t n
        size_t m
        long crossings
        size_t count
        double *p
        double *x
        double *period
        double *ev_re
        double *ev_im
        int *n_unstable
        int *iterations
        double *ds
        size_t n_points
        ss_cont_point *points
        int end
        int end_status
        ss_stepper_stats stats
        long segments
        void *priv_
    void ss_cont_branch_free(ss_cont_branch *b)
    ctypedef struct ss_cont_cascade_config:
        int depth
        long max_crossings
        size_t max_branches
    ctypedef struct ss_cont_switch:
        size_t parent
        size_t point
        long branch
        int status
        int skipped
        char msg[320]
    ctypedef struct ss_cont_cascade:
        size_t count
        ss_cont_branch **branch
        long *parent
        size_t *parent_point
        int *depth
        size_t *from_switch
        size_t n_switches
        ss_cont_switch *switches
    int ss_cont_cascade_config_check(const ss_cont_cascade_config *cc, char *msg, size_t len)
    void ss_cont_cascade_free(ss_cont_cascade *c)

    # ss_analysis.h: continuation
    enum:
        SS_CONT_START_SEARCH
        SS_CONT_START_Y0
    ctypedef struct ss_cont_job:
        int kind
        int start
        const char *param
        double to
        double from_ "from"
        long crossings
        double search_time
        long search_crossings
        double orbit_rtol
        ss_stepper_config search
        ss_cont_config cont
        int (*search_progress)(double t, double t_end, long candidates, void *data)
        void *search_progress_data
        int nonsmooth
    void ss_cont_job_default(ss_cont_job *job, int kind)
    int ss_cont_job_check(ss_cont_job *job, char *msg, size_t len)
    void ss_cont_job_maps(const ss_cont_job *job, ss_stepper_config *maps)
    int ss_cont_job_run(ss_cont_job *job, ss_params *p, const double *y0,
                        ss_cont_branch **out, ss_orbit_result **found, char *msg, size_t len)
    int ss_cont_job_run_pd(ss_cont_job *job, ss_params *p, const double *y0,
                           ss_cont_branch **out, ss_orbit_result **found, char *msg,
                           size_t len, ss_cont_branch **doubled, size_t *pd_point,
                           int *doubled_status, char *msg2, size_t len2)
    int ss_cont_job_run_cascade(ss_cont_job *job, ss_params *p, const double *y0,
                                const ss_cont_cascade_config *cc, ss_cont_branch **out,
                                ss_orbit_result **found, ss_cont_cascade **cascade,
                                char *msg, size_t len)

    # ss_io.h
    enum:
        SS_H5OUT_BAD_NAME
        SS_H5OUT_CANNOT_WRITE
    ctypedef struct ss_h5out:
        pass
    int ss_h5out_check_path(const char *path, char *err, size_t len)
    ss_h5out *ss_h5out_create(const char *path, char *err, size_t len)
    int ss_h5out_commit(ss_h5out *h, char *err, size_t len)
    void ss_h5out_abort(ss_h5out *h)
    const char *ss_h5out_error(const ss_h5out *h)

    # ss_files.h
    ctypedef struct ss_file_run:
        const ss_params *params
        const ss_stepper_type *type
        const ss_stepper_config *cfg
        const char *command_line
        const ss_stepper_stats *stats
        double cpu_seconds
    ctypedef struct ss_file_trajectory:
        pass
    int ss_file_trajectory_open(ss_h5out *h, const ss_params *p, size_t rows,
                                ss_file_trajectory *w)
    int ss_file_trajectory_row(ss_file_trajectory *w, double t, const double *y)
    int ss_file_trajectory_model(ss_file_trajectory *w, const ss_stepper_type *type)
    int ss_file_trajectory_close(ss_h5out *h, const ss_file_run *run,
                                 const ss_trajectory_spec *spec, const double *y0)
    ctypedef struct ss_file_section:
        pass
    int ss_file_section_open(ss_h5out *h, size_t rows, ss_file_section *w)
    int ss_file_section_crossing(ss_file_section *w, double t, const double *y)
    ctypedef struct ss_file_section_info:
        size_t component
        int direction
        long skip, keep
        double t_max
        ss_section_result res
        int status
    int ss_file_section_close(ss_h5out *h, const ss_file_run *run,
                              const ss_file_section_info *info, const double *y0)
    ctypedef struct ss_file_bifurcation:
        const char *param
        const double *values
        size_t n
        double lo, hi
        const char *order
        int start
        const double *y0
        long threads, ranks
        double cpu_this_run
        size_t component
        int direction
        long skip, keep
        double t_max
        const char *failures
        const double *t
        const double *y
        const double *t_reached
        const double *y_end
        const double *cpu
        const long *found
        const long *kept
        const long *status
    int ss_file_bifurcation_write(ss_h5out *h, const ss_file_run *run,
                                  const ss_file_bifurcation *b)
    int ss_file_lyapunov_write(ss_h5out *h, const char *command_line, const ss_lyap_job *job,
                               const ss_params *p, const double *y0,
                               const ss_lyap_result *average, const ss_orbit_result *orbit,
                               double cpu_seconds)
    int ss_file_continuation_write(ss_h5out *h, const char *command_line,
                                   const ss_cont_job *job, const ss_params *p,
                                   const double *y0, const ss_cont_branch *b,
                                   const char *end_message, double cpu_seconds)
    int ss_file_continuation_doubled_write(ss_h5out *h, const ss_cont_job *job,
                                           const ss_cont_branch *frm, size_t from_point,
                                           const ss_cont_branch *d, const char *end_message)
    int ss_file_continuation_cascade_write(ss_h5out *h, const ss_cont_job *job,
                                           const ss_cont_cascade_config *cc,
                                           const ss_cont_cascade *c)
    int ss_file_fixed_point_write(ss_h5out *h, const char *command_line, const ss_params *p,
                                  const double *y, const double *re, const double *im,
                                  double residual, long iterations, const double *y0_guess,
                                  double tol)
    int ss_file_nonsmooth_fixed_point_write(ss_h5out *h, const char *command_line,
                                            const ss_params *p, const double *y,
                                            const double *re, const double *im,
                                            double residual, long iterations,
                                            const double *y0_guess, double tol, int mode)

    # ss_analysis.h: Lyapunov sweeps
    ctypedef int (*ss_pool_poll_fn)(void *poll_data)
    ctypedef int (*ss_pool_done_fn)(const double *rec, const char *msg, void *data)
    enum:
        SS_POOL_MSG
        SS_POOL_STOPPED
        SS_LSW_INDEX
        SS_LSW_STATUS
        SS_LSW_CPU
        SS_LSW_KIND
        SS_LSW_NPOS
        SS_LSW_NZERO
        SS_LSW_NNEG
        SS_LSW_KY
        SS_LSW_DIV
        SS_LSW_DIV_SE
        SS_LSW_SUMRES
        SS_LSW_SPREAD
        SS_LSW_SAT
        SS_LSW_STEPS
        SS_LSW_RHS
        SS_LSW_HOW
        SS_LSW_TAVG
        SS_LSW_STOP
        SS_LSW_YEND
        SS_LSW_EXP
    size_t SS_LYAP_SWEEP_RECORD_LEN(size_t k)
    ctypedef struct ss_lyap_sweep_spec:
        ss_lyap_job job
        ss_params base
        size_t param[2]
        const double *values[2]
        size_t n[2]
        int two
        double y0[8]
        int threads
    size_t ss_lyap_sweep_points(const ss_lyap_sweep_spec *sp)
    int ss_lyap_sweep_check(ss_lyap_sweep_spec *sp, char *msg, size_t len)
    char *ss_lyap_sweep_journal_header(const ss_lyap_sweep_spec *sp, const double *frm,
                                       const double *to, const int *listed)
    int ss_lyap_sweep_run(const ss_lyap_sweep_spec *sp, const unsigned char *todo,
                          ss_pool_done_fn done, int (*stop)(void *data), void *data,
                          char *msg, size_t len)
    ctypedef struct ss_lyap_sweep_fields:
        double *lambda_max
        double *lambda_max_stderr
        double *ky_dim
        double *mean_divergence
        double *mean_divergence_stderr
        double *sum_rule_residual
        double *max_log_spread
        double *cpu_seconds
        long *n_positive
        long *n_zero
        long *n_negative
        long *kind
        long *status
        long *saturated
        long *steps
        long *attractor
        double *exponents
        double *std_error
        double *zero_band
        double *y_end
        double *t_averaged
        long *stopped_by_target
    void ss_lyap_sweep_decode(size_t k, size_t npts, const double *records,
                              const ss_lyap_sweep_fields *f)
    int ss_file_lyapunov_sweep_write(ss_h5out *h, const char *command_line,
                                     const ss_lyap_sweep_spec *sp, const double *frm,
                                     const double *to, const double *records,
                                     const char *failures, long threads, long ranks)

    # ss_basins.h
    enum:
        SS_BASIN_UNSETTLED
        SS_BASIN_FAILED
        SS_BR_INDEX
        SS_BR_STATUS
        SS_BR_KIND
        SS_BR_K
        SS_BR_T_SETTLE
        SS_BR_T_END
        SS_BR_CROSSINGS
        SS_BR_PERIOD
        SS_BR_CPU
        SS_BR_X
        SS_BR_Y
        SS_BR_STEPS
        SS_BR_FP
    size_t SS_BASINS_RECORD_LEN(size_t dim)
    ctypedef struct ss_basins_spec:
        const ss_system *sys
        const ss_stepper_type *type
        ss_stepper_config cfg
        const double *base
        size_t axis[2]
        double lo[2]
        double hi[2]
        size_t n[2]
        size_t random
        unsigned long long seed
        size_t component
        int direction
        double t_max
        long max_period
        double tol
        long confirm
        double match_tol
        double t_check
        int threads
        int (*progress)(size_t done, size_t total, void *data)
        int (*stop)(void *data)
        void *progress_data
    ctypedef struct ss_basin_attractor:
        int kind
        long k
        double period
        double *min
        double *max
        double *mean
        double *point
        size_t first
        size_t count
    ctypedef struct ss_basins_result:
        size_t n_starts
        size_t dim
        size_t n[2]
        double *x
        double *y
        int *label
        int *kind
        int *status
        long *k
        long *crossings
        long *steps
        double *t_settle
        double *t_end
        double *period
        double *cpu
        double *y_end
        size_t n_attractors
        ss_basin_attractor *attractors
        size_t n_unsettled
        size_t n_failed
    ctypedef struct ss_transient_stats:
        size_t n, n_settled, n_censored
        double t_censor, t_fit
        double mean, mean_se
        double rate, rate_se, mle_mean, mle_mean_se
        size_t n_tail, n_events
        double ks, ks_n
        double median
    const char *ss_settle_kind_name(int kind)
    void ss_basins_spec_default(ss_basins_spec *sp)
    int ss_basins_check(const ss_basins_spec *sp, char *msg, size_t len)
    size_t ss_basins_starts(const ss_basins_spec *sp)
    int ss_basins_compute(const ss_basins_spec *sp, double *records, char *msg, size_t len)
    int ss_basins_classify(const ss_basins_spec *sp, const double *records,
                           ss_basins_result **out, char *msg, size_t len)
    void ss_basins_result_free(ss_basins_result *r)
    int ss_basins_transients(const ss_basins_spec *sp, const ss_basins_result *r, double t_fit,
                             ss_transient_stats *st, double *surv_t, double *surv_s,
                             size_t *n_used)
    int ss_file_basins_write(ss_h5out *h, const char *command_line, const ss_params *p,
                             const ss_basins_spec *sp, const ss_basins_result *r, double t_fit,
                             const char *failures, long threads, long ranks)
