# cython: boundscheck=False, wraparound=False, cdivision=True, initializedcheck=False
"""stickslip._core -- the engine: libstickslip's layers, linked in, called in-process.

The package's public API (python/stickslip) is built on these functions; they
take plain values (the 17 model parameters in the library's order, a stepper
configuration as a dict, ...) and return dicts of numpy arrays.  Every long
call releases the GIL; while it runs, the calling thread takes the GIL back at
most every POLL_SECONDS to run the Python signal handlers (a Ctrl-C becomes a
KeyboardInterrupt) and the progress callback, through the library's own stop
and progress hooks (ss_stepper_config.stop, polled every SS_STOP_POLL_STEPS
steps, and each analysis' progress function).  Worker threads of a sweep never
touch Python: they read the stop flag the calling thread sets.
"""

from libc.string cimport memcpy, memset, strlen
from libc.stdlib cimport malloc, calloc, free
from libc.math cimport NAN
from libc.errno cimport errno, EIO
from cpython.exc cimport PyErr_CheckSignals
from cpython.ref cimport PyObject

from libstickslip cimport *

import os as _os
import re as _re
import numpy as _np

cdef extern from *:
    """
    #include <pthread.h>
    #include <time.h>

    /* What a run's hooks share: the thread that called (the only one that
     * may take the GIL), the stop flag every thread reads, the time of the
     * next poll and the progress to report (the calling thread's alone). */
    typedef struct {
        pthread_t owner;
        int stop;
        double next_poll;
        double done, total;
        int phase;
        PyObject *runner;
    } ss_py_ctx;

    static inline double ss_py_monotonic(void)
    {
        struct timespec ts;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    }
    static inline double ss_py_thread_cpu(void)
    {
        struct timespec ts;
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    }
    static inline double ss_py_process_cpu(void)
    {
        struct timespec ts;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    }
    static inline void ss_py_ctx_init(ss_py_ctx *c, PyObject *runner)
    {
        c->owner = pthread_self();
        __atomic_store_n(&c->stop, 0, __ATOMIC_RELEASE);
        c->next_poll = 0;
        c->done = c->total = 0;
        c->phase = 0;
        c->runner = runner;
    }
    static inline int ss_py_is_owner(const ss_py_ctx *c)
    {
        return pthread_equal(pthread_self(), c->owner);
    }
    static inline int ss_py_stopped(ss_py_ctx *c)
    {
        return __atomic_load_n(&c->stop, __ATOMIC_ACQUIRE);
    }
    static inline void ss_py_set_stop(ss_py_ctx *c)
    {
        __atomic_store_n(&c->stop, 1, __ATOMIC_RELEASE);
    }
    """
    ctypedef struct ss_py_ctx:
        double next_poll
        double done
        double total
        int phase
        PyObject *runner
    double ss_py_monotonic() nogil
    double ss_py_thread_cpu() nogil
    double ss_py_process_cpu() nogil
    void ss_py_ctx_init(ss_py_ctx *c, PyObject *runner) nogil
    int ss_py_is_owner(const ss_py_ctx *c) nogil
    int ss_py_stopped(ss_py_ctx *c) nogil
    void ss_py_set_stop(ss_py_ctx *c) nogil

# How often the calling thread looks at Python during a run: a Ctrl-C is
# seen within this time (plus the wait for the GIL, at most the interpreter's
# switch interval, 5 ms, when another thread runs Python), and a progress
# callback runs at most this often.  Each look costs ~1 us: 20 a second are
# nothing against a run.
POLL_SECONDS = 0.05
cdef double _poll_seconds = POLL_SECONDS

# What the hooks return to the library to stop a run: any non-zero value;
# the run then returns SS_STOPPED (ss_common.h's hook contract), and why it
# stopped is the _Runner's (its exception).
cdef int STOP_CODE = 1

__version__ = SS_VERSION_STRING.decode()   # the build's (meson's project version)

cdef enum:
    MSGLEN = 4096   # a message buffer: the longest the library writes is ~2 KiB


def library_version():
    """The linked library's version at run time (ss_version())."""
    return ss_version().decode()


# ---- errors -------------------------------------------------------------

class SolverError(RuntimeError):
    """An integrator or solver of the library failed.

    The message is the library's.  Attributes: ``status`` (the library's
    status name, e.g. ``'SS_EMAXSTEPS'``), ``t`` and ``y`` (the time and state
    of the last accepted step: the failure contract of ss_stepper.h; None
    when the message names none), ``reason`` (the library's why).
    """

    def __init__(self, message, status=None, t=None, y=None, reason=None):
        super().__init__(message)
        self.status = status
        self.t = t
        self.y = y
        self.reason = reason


SolverError.__module__ = "stickslip"

_FAILED_AT = _re.compile(r"failed at t = ([^,]+), y = \[([^\]]*)\][^:]*: (.*)", _re.S)


cdef object _error(int st, const char *msg):
    """The exception of a library status st with its message."""
    text = msg.decode("utf-8", "replace") if msg != NULL else ""
    if st == SS_EINVAL:
        return ValueError(text)
    if st == SS_ENOMEM:
        return MemoryError(text)
    name = ss_status_name(st).decode()
    m = _FAILED_AT.search(text)
    t = y = None
    reason = text
    if m:
        try:
            t = float(m.group(1))
            y = _np.array([float(v) for v in m.group(2).split(",")])
        except ValueError:
            t = y = None
        reason = m.group(3)
    return SolverError(f"{text} ({name})" if text else name, status=name, t=t, y=y,
                       reason=reason)


# ---- the run context: Ctrl-C, progress, stop ------------------------------

cdef class _Runner:
    """One call's hooks: the progress callback, the exception that stopped it."""
    cdef ss_py_ctx ctx
    cdef object progress
    cdef object exc
    cdef list failures

    def __cinit__(self, progress=None):
        self.progress = progress
        self.exc = None
        self.failures = []
        ss_py_ctx_init(&self.ctx, <PyObject *>self)

    cdef int check(self) noexcept:
        """With the GIL, on the calling thread: signals, then progress."""
        try:
            PyErr_CheckSignals()
            if self.progress is not None:
                self.progress(self.ctx.done, self.ctx.total, self.ctx.phase)
        except BaseException as e:
            self.exc = e
            return 1
        return 0

    cdef raise_stop(self):
        if self.exc is not None:
            e, self.exc = self.exc, None
            raise e
        raise KeyboardInterrupt


cdef int _poll(ss_py_ctx *c, bint force) noexcept nogil:
    """STOP_CODE once the run is to stop, else 0; looks at Python on the
    calling thread at most every POLL_SECONDS (always when force)."""
    cdef int r
    cdef double now
    if ss_py_stopped(c):
        return STOP_CODE
    if not ss_py_is_owner(c):
        return 0
    now = ss_py_monotonic()
    if not force and now < c.next_poll:
        return 0
    c.next_poll = now + _poll_seconds
    with gil:
        r = (<_Runner>(<object>c.runner)).check()
    if r:
        ss_py_set_stop(c)
        return STOP_CODE
    return 0


cdef int _stop_hook(void *data) noexcept nogil:
    """ss_stepper_config.stop: every SS_STOP_POLL_STEPS steps of an advance."""
    return _poll(<ss_py_ctx *>data, 0)


# ---- the model ------------------------------------------------------------

def param_names():
    return tuple([ss_params_name(i).decode() for i in range(ss_params_count())])


def param_descriptions():
    return tuple([ss_params_describe(i).decode() for i in range(ss_params_count())])


def param_positive():
    return tuple([bool(ss_params_positive(i)) for i in range(ss_params_count())])


def param_defaults():
    cdef ss_params p
    ss_params_default(&p)
    return tuple([ss_params_get(&p, i) for i in range(ss_params_count())])


def state_names():
    cdef const char *const *names
    names = ss_model_state_names()
    return tuple([names[i].decode() for i in range(SS_MODEL_DIM)])


def check_param(str name, double value):
    """value for parameter name, as ss_params_set_msg checks it: ValueError
    (a bad value) or KeyError (an unknown name) with the library's message."""
    cdef ss_params p
    cdef char msg[512]
    ss_params_default(&p)
    b = name.encode()
    if ss_params_set_msg(&p, b, value, msg, sizeof(msg)) != SS_SUCCESS:
        text = msg.decode()
        if text.startswith("unknown parameter"):
            raise KeyError(text)
        raise ValueError(text)


cdef int _fill_params(ss_params *p, values) except -1:
    cdef char msg[512]
    cdef size_t n = ss_params_count()
    if len(values) != n:
        raise ValueError(f"expected {n} parameter values, got {len(values)}")
    ss_params_default(p)
    for i in range(n):
        if ss_params_set_msg(p, ss_params_name(i), float(values[i]), msg, sizeof(msg)) != SS_SUCCESS:
            raise ValueError(msg.decode())
    return 0


cdef int _fill_state(double *y, values, str what) except -1:
    if len(values) != SS_MODEL_DIM:
        raise ValueError(f"{what}: expected {SS_MODEL_DIM} values "
                         f"({', '.join(state_names())}), got {len(values)}")
    for i in range(SS_MODEL_DIM):
        y[i] = float(values[i])
    return 0


def rhs(params, y, double t=0.0):
    """f(t, y) of eq. (7) (ss_model_rhs)."""
    cdef ss_params p
    cdef double yy[8]
    cdef double f[8]
    _fill_params(&p, params)
    _fill_state(yy, y, "y")
    st = ss_model_rhs(t, yy, f, &p)
    if st != SS_SUCCESS:
        raise _error(st, b"the right-hand side failed")
    return _np.array([f[i] for i in range(SS_MODEL_DIM)])


def jacobian(params, y, double t=0.0):
    """df/dy of eq. (7) at (t, y), row-major (ss_model_jac)."""
    cdef ss_params p
    cdef double yy[8]
    out = _np.empty((SS_MODEL_DIM, SS_MODEL_DIM))
    cdef double[:, ::1] J = out
    _fill_params(&p, params)
    _fill_state(yy, y, "y")
    st = ss_model_jac(t, yy, &J[0, 0], NULL, &p)
    if st != SS_SUCCESS:
        raise _error(st, b"the Jacobian failed")
    return out


def normal_force_friction(params, y):
    """N and the friction term of eq. (7) at each row of y (n x 8)."""
    cdef ss_params p
    _fill_params(&p, params)
    arr = _np.ascontiguousarray(y, dtype=float).reshape(-1, SS_MODEL_DIM)
    cdef double[:, ::1] Y = arr
    cdef Py_ssize_t n = arr.shape[0]
    nf = _np.empty(n)
    fr = _np.empty(n)
    cdef double[::1] N = nf
    cdef double[::1] F = fr
    for i in range(n):
        N[i] = ss_model_normal_force(&p, &Y[i, 0])
        F[i] = ss_model_friction(&p, &Y[i, 0])
    return nf, fr


# ---- the integrators ------------------------------------------------------

_FLAGS = (
    ("fixed_step", SS_STEPPER_FIXED_STEP), ("adaptive", SS_STEPPER_ADAPTIVE),
    ("jacobian", SS_STEPPER_JACOBIAN), ("needs_jacobian", SS_STEPPER_NEEDS_JAC),
    ("stiff", SS_STEPPER_STIFF), ("events", SS_STEPPER_EVENTS),
    ("h_limit", SS_STEPPER_H_LIMIT), ("variable_order", SS_STEPPER_VARIABLE_ORDER),
    ("tangent_only", SS_STEPPER_TANGENT_ONLY),
)


def methods():
    """Every registered stepper type as a dict (the library's registry)."""
    out = []
    cdef const ss_stepper_type *t
    for i in range(ss_stepper_type_count()):
        t = ss_stepper_type_at(i)
        flags = ss_stepper_type_flags(t)
        out.append({
            "name": ss_stepper_type_name(t).decode(),
            "summary": ss_stepper_type_summary(t).decode(),
            "cost": ss_stepper_type_cost(t).decode(),
            "order": ss_stepper_type_order(t),
            "tangent": ss_stepper_type_name(ss_stepper_type_tangent(t)).decode(),
            "flags": tuple([n for n, f in _FLAGS if flags & f]),
        })
    return out


def config_default():
    """ss_stepper_config_default as a dict."""
    cdef ss_stepper_config c
    ss_stepper_config_default(&c)
    return {"h": c.h, "rtol": c.rtol, "atol": c.atol,
            "jacobian": "analytic" if c.jac == SS_JAC_ANALYTIC else "fd",
            "max_steps": c.max_steps, "h_max": c.h_max}


_ANALYSES = {"trajectory": SS_ANALYSIS_TRAJECTORY, "section": SS_ANALYSIS_SECTION,
             "bifurcation": SS_ANALYSIS_BIFURCATION, "lyapunov": SS_ANALYSIS_LYAPUNOV}


def integrator_default(str analysis):
    """The analysis' default integrator (ss_analysis_integrator): method, rtol, atol."""
    cdef ss_stepper_config c
    cdef const ss_stepper_type *t = NULL
    ss_stepper_config_default(&c)
    ss_analysis_integrator(_ANALYSES[analysis], &t, &c)
    return ss_stepper_type_name(t).decode(), c.rtol, c.atol


PAPER_H = SS_PAPER_H
SECTION_DEFAULTS = {
    "var": state_names()[SS_SECTION_DEFAULT_COMPONENT],
    "direction": {SS_EVENT_RISING: "rising", SS_EVENT_FALLING: "falling",
                  SS_EVENT_EITHER: "either"}[SS_SECTION_DEFAULT_DIRECTION],
    "skip": SS_SECTION_DEFAULT_SKIP, "keep": SS_SECTION_DEFAULT_KEEP,
    "max_time": SS_SECTION_DEFAULT_T_MAX,
}
SWEEP_DEFAULTS = {"from": SS_SWEEP_DEFAULT_FROM, "to": SS_SWEEP_DEFAULT_TO,
                  "n": SS_SWEEP_DEFAULT_N}
TRAJECTORY_DEFAULTS = {"t_end": SS_TRAJECTORY_DEFAULT_T_END,
                       "dt_out": SS_TRAJECTORY_DEFAULT_DT_OUT}
DIRECTIONS = {"rising": SS_EVENT_RISING, "falling": SS_EVENT_FALLING,
              "either": SS_EVENT_EITHER}


def method_names(bint tangent=False):
    """The names `method` takes: every type but the tangent-only ones (with
    tangent, also NAME-dense for a type whose tangent type is another)."""
    out = []
    cdef const ss_stepper_type *t
    for i in range(ss_stepper_type_count()):
        t = ss_stepper_type_at(i)
        if ss_stepper_type_has(t, SS_STEPPER_TANGENT_ONLY):
            continue
        out.append(ss_stepper_type_name(t).decode())
        if tangent and ss_stepper_type_tangent(t) != t:
            out.append(ss_stepper_type_name(t).decode() + "-dense")
    return out


cdef const ss_stepper_type *_method(str name) except NULL:
    # the nonsmooth limit's integrator is not in the registry (it integrates
    # that model only): by its name here, for trajectory, section, bifurcation
    if name == "nonsmooth-dopri5":
        return ss_stepper_nonsmooth
    cdef const ss_stepper_type *t = ss_stepper_type_by_name(name.encode())
    if t == NULL or ss_stepper_type_has(t, SS_STEPPER_TANGENT_ONLY):
        raise ValueError(f"method: unknown method {name!r} (known: {', '.join(method_names())})")
    return t


cdef int _fill_config(ss_stepper_config *c, dict cfg) except -1:
    ss_stepper_config_default(c)
    c.h = float(cfg["h"])
    c.rtol = float(cfg["rtol"])
    c.atol = float(cfg["atol"])
    jac = cfg["jacobian"]
    if jac == "analytic":
        c.jac = SS_JAC_ANALYTIC
    elif jac == "fd":
        c.jac = SS_JAC_FD
    else:
        raise ValueError(f"jacobian: expected 'analytic' or 'fd', got {jac!r}")
    c.max_steps = int(cfg["max_steps"])
    c.h_max = float(cfg["h_max"])
    return 0


cdef int _check_config(const ss_stepper_type *t, const ss_stepper_config *c) except -1:
    cdef char msg[MSGLEN]
    if ss_stepper_type_check(t, c, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    return 0


cdef dict _stats(const ss_stepper_stats *s):
    return {"steps": s.steps, "rhs_evals": s.rhs_evals, "jac_evals": s.jac_evals,
            "lin_setups": s.lin_setups, "err_test_fails": s.err_test_fails,
            "conv_fails": s.conv_fails, "last_h": s.last_h}


cdef object _vec(const double *v, Py_ssize_t n):
    out = _np.empty(n)
    cdef double[::1] o = out
    if n > 0:
        memcpy(&o[0], v, n * sizeof(double))
    return out


cdef object _mat(const double *v, Py_ssize_t r, Py_ssize_t c):
    out = _np.empty((r, c))
    cdef double[:, ::1] o = out
    if r > 0 and c > 0:
        memcpy(&o[0, 0], v, r * c * sizeof(double))
    return out


def status_name(int st):
    return ss_status_name(st).decode()


# ---- trajectory -----------------------------------------------------------

cdef struct _traj_sink:
    ss_py_ctx *ctx
    const ss_params *p
    int nonsmooth
    double *t
    double *y
    double *nf
    double *fr
    long k


cdef int _traj_sample(double t, const double *y, void *data) noexcept nogil:
    cdef _traj_sink *s = <_traj_sink *>data
    s.t[s.k] = t
    memcpy(s.y + SS_MODEL_DIM * s.k, y, SS_MODEL_DIM * sizeof(double))
    s.nf[s.k] = ss_model_normal_force(s.p, y)
    s.fr[s.k] = ss_nonsmooth_friction(s.p, y) if s.nonsmooth else ss_model_friction(s.p, y)
    s.k += 1
    s.ctx.done = t
    return _poll(s.ctx, 0)


def trajectory(params, y0, str method, dict cfg, double t0, double t_out_start, double t_end,
               double dt_out, progress=None):
    """ss_trajectory_run with the CLI's sink: t, y, normal force, friction."""
    cdef ss_params p
    cdef double y0c[8]
    cdef ss_stepper_config c
    cdef ss_trajectory_spec sp
    cdef char msg[MSGLEN]
    cdef const ss_stepper_type *t = _method(method)
    _fill_params(&p, params)
    _fill_state(y0c, y0, "y0")
    _fill_config(&c, cfg)
    _check_config(t, &c)
    sp.t0 = t0
    sp.t_out_start = t_out_start
    sp.t_end = t_end
    sp.dt_out = dt_out
    if ss_trajectory_check(&sp, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    cdef long n = ss_trajectory_count(&sp)
    tt = _np.empty(n)
    yy = _np.empty((n, SS_MODEL_DIM))
    nf = _np.empty(n)
    fr = _np.empty(n)
    cdef double[::1] tv = tt
    cdef double[:, ::1] yv = yy
    cdef double[::1] nv = nf
    cdef double[::1] fv = fr
    cdef _Runner run = _Runner(progress)
    run.ctx.total = t_end
    run.ctx.done = t0
    cdef _traj_sink sink
    sink.ctx = &run.ctx
    sink.p = &p
    sink.t = &tv[0]
    sink.y = &yv[0, 0]
    sink.nf = &nv[0]
    sink.fr = &fv[0]
    sink.nonsmooth = ss_stepper_type_has(t, SS_STEPPER_NONSMOOTH)
    sink.k = 0
    c.stop = _stop_hook
    c.stop_data = &run.ctx
    cdef ss_system sys = ss_model_system_for(t, &p)   # the limit's for nonsmooth-dopri5
    cdef ss_stepper *s = ss_stepper_alloc(t, &sys, &c, msg, sizeof(msg))
    if s == NULL:
        raise ValueError(msg.decode())
    cdef int st
    cdef double cpu0, cpu
    cdef ss_stepper_stats stats
    with nogil:
        cpu0 = ss_py_thread_cpu()
        st = ss_trajectory_run(s, &sp, y0c, _traj_sample, &sink)
        cpu = ss_py_thread_cpu() - cpu0
        ss_stepper_get_stats(s, &stats)
    if run.exc is not None or st == SS_STOPPED:
        ss_stepper_free(s)
        run.raise_stop()
    if st != SS_SUCCESS:
        err = _error(st, ss_stepper_error(s))
        ss_stepper_free(s)
        raise err
    ss_stepper_free(s)
    return {"t": tt, "y": yy, "normal_force": nf, "friction": fr, "stats": _stats(&stats),
            "cpu_seconds": cpu}


# ---- section --------------------------------------------------------------

cdef struct _sec_sink:
    ss_py_ctx *ctx
    double *t
    double *y
    long need


cdef int _sec_crossing(long k, double t, const double *y, void *data) noexcept nogil:
    cdef _sec_sink *s = <_sec_sink *>data
    s.t[k] = t
    memcpy(s.y + SS_MODEL_DIM * k, y, SS_MODEL_DIM * sizeof(double))
    return _poll(s.ctx, 0)


cdef int _sec_progress(double t, long found, void *data) noexcept nogil:
    cdef _sec_sink *s = <_sec_sink *>data
    s.ctx.done = found
    return _poll(s.ctx, 0)


cdef size_t _component(str var) except? 9999:
    names = state_names()
    if var not in names:
        raise ValueError(f"var: expected one of {' '.join(names)}, got {var!r}")
    return names.index(var)


cdef int _direction(str d) except? 9:
    if d not in DIRECTIONS:
        raise ValueError(f"direction: expected rising, falling or either, got {d!r}")
    return DIRECTIONS[d]


def section(params, y0, str method, dict cfg, str var, str direction, long skip, long keep,
            double max_time, progress=None):
    """ss_section_run from t0 = 0 with the CLI's settings."""
    cdef ss_params p
    cdef double y0c[8]
    cdef double y_end[8]
    cdef ss_stepper_config c
    cdef char msg[MSGLEN]
    cdef const ss_stepper_type *t = _method(method)
    cdef size_t comp = _component(var)
    _fill_params(&p, params)
    _fill_state(y0c, y0, "y0")
    _fill_config(&c, cfg)
    _check_config(t, &c)
    cdef _Runner run = _Runner(progress)
    cdef _sec_sink sink
    cdef ss_section_spec spec
    memset(&spec, 0, sizeof(spec))
    spec.g = ss_event_component
    spec.direction = _direction(direction)
    spec.g_data = &comp
    spec.skip = skip
    spec.keep = keep
    spec.t_max = max_time
    spec.progress = _sec_progress
    spec.progress_data = &sink
    if ss_section_check(&spec, 0.0, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    tt = _np.empty(keep)
    yy = _np.empty((keep, SS_MODEL_DIM))
    cdef double[::1] tv = tt
    cdef double[:, ::1] yv = yy
    sink.ctx = &run.ctx
    sink.t = &tv[0]
    sink.y = &yv[0, 0]
    sink.need = skip + keep
    run.ctx.total = skip + keep
    c.stop = _stop_hook
    c.stop_data = &run.ctx
    cdef ss_system sys = ss_model_system_for(t, &p)   # the limit's for nonsmooth-dopri5
    cdef ss_stepper *s = ss_stepper_alloc(t, &sys, &c, msg, sizeof(msg))
    if s == NULL:
        raise ValueError(msg.decode())
    cdef int st
    cdef double cpu0, cpu
    cdef ss_section_result res
    cdef ss_stepper_stats stats
    memset(&res, 0, sizeof(res))
    with nogil:
        cpu0 = ss_py_thread_cpu()
        st = ss_section_run(s, 0.0, y0c, &spec, _sec_crossing, &sink, &res, y_end)
        cpu = ss_py_thread_cpu() - cpu0
        ss_stepper_get_stats(s, &stats)
    if run.exc is not None or st == SS_STOPPED:
        ss_stepper_free(s)
        run.raise_stop()
    if st < 0:
        err = _error(st, ss_stepper_error(s))
        ss_stepper_free(s)
        raise err
    ss_stepper_free(s)
    return {"t": tt[:res.kept].copy() if res.kept < keep else tt,
            "y": yy[:res.kept].copy() if res.kept < keep else yy,
            "found": res.found, "kept": res.kept, "t_reached": res.t_reached,
            "status": "short" if st == SS_SECTION_SHORT else "complete",
            "y_end": _vec(y_end, SS_MODEL_DIM), "stats": _stats(&stats), "cpu_seconds": cpu}


# ---- bifurcation sweeps ---------------------------------------------------

cdef struct _sweep_out:
    ss_py_ctx *ctx
    ss_journal *journal    # NULL: none
    int append_failed      # errno of a failed append (the sweep then stops)
    unsigned char *todo    # the values not in the journal
    long keep
    double *t
    double *y
    double *t_reached
    double *y_end
    double *cpu
    long *found
    long *kept
    long *status


cdef void _sweep_fill(_sweep_out *o, const ss_sweep_result *r) noexcept nogil:
    """A value's result into the arrays as the CLI's store() puts it into
    its file (NaN past kept)."""
    cdef size_t i = r.index
    cdef long keep = o.keep, k
    cdef int d
    for k in range(keep):
        o.t[i * keep + k] = r.t[k] if k < r.kept else NAN
        for d in range(SS_MODEL_DIM):
            o.y[(i * keep + k) * SS_MODEL_DIM + d] = r.y[k * SS_MODEL_DIM + d] if k < r.kept else NAN
    memcpy(o.y_end + i * SS_MODEL_DIM, r.y_end, SS_MODEL_DIM * sizeof(double))
    o.t_reached[i] = r.t_reached
    o.cpu[i] = r.cpu_seconds
    o.found[i] = r.found
    o.kept[i] = r.kept
    o.status[i] = r.status
    if r.status < 0:
        with gil:
            (<_Runner>(<object>o.ctx.runner)).failures.append(
                (int(i), r.value, ss_status_name(r.status).decode(),
                 r.message.decode("utf-8", "replace")))
    o.ctx.done += 1


cdef void _sweep_load(const ss_sweep_result *r, void *data) noexcept nogil:
    """A value read back from the journal (ss_journal_open's load)."""
    cdef _sweep_out *o = <_sweep_out *>data
    _sweep_fill(o, r)
    o.todo[r.index] = 0


cdef int _sweep_done(const ss_sweep_result *r, void *data) noexcept nogil:
    """Each finished value, on the calling thread (ss_sweep.h): into the
    arrays, and into the journal when there is one (a failed append stops
    the sweep: the journal is then cut back to its last whole record)."""
    cdef _sweep_out *o = <_sweep_out *>data
    if o.journal != NULL and ss_journal_append(o.journal, r) != 0:
        o.append_failed = errno if errno else EIO
        return 1
    _sweep_fill(o, r)
    return _poll(o.ctx, 0)


cdef int _sweep_stop(void *data) noexcept nogil:
    """The sweep's stop: called by the workers (the flag alone) and by the
    calling thread while it waits (then Python is looked at)."""
    return _poll((<_sweep_out *>data).ctx, 0) != 0


def bifurcation(params, str param, values, str method, dict cfg, str var, str direction,
                long skip, long keep, double max_time, str start, y0, int threads,
                progress=None, journal=None, bint resume=False, ends=None):
    """ss_sweep_run: one section per value of parameter `param`; with
    journal (a path), each finished value appended to that sweep journal
    (ss_journal.h, the CLI's FILE.h5.partial) and, with resume, the values
    it holds read back and not computed again; the journal's header is
    ss_sweep_journal_header over `ends` (min, max: the range's or the
    list's, as the CLI's)."""
    cdef ss_sweep_spec sp
    cdef char msg[MSGLEN]
    memset(&sp, 0, sizeof(sp))
    sp.type = _method(method)
    _fill_config(&sp.cfg, cfg)
    _fill_params(&sp.base, params)
    names = param_names()
    if param not in names:
        raise ValueError(f"param: unknown parameter {param!r} (known: {' '.join(names)})")
    sp.param = names.index(param)
    v = _np.ascontiguousarray(values, dtype=float).ravel()
    cdef double[::1] vv = v
    cdef size_t n = v.shape[0]
    if n == 0:
        raise ValueError("values: no values")
    sp.values = &vv[0]
    sp.n = n
    sp.component = _component(var)
    sp.direction = _direction(direction)
    sp.skip = skip
    sp.keep = keep
    sp.t_max = max_time
    if start == "zero":
        sp.start = SS_START_ZERO
    elif start == "continue":
        sp.start = SS_START_CONTINUE
    else:
        raise ValueError(f"start: expected 'zero' or 'continue', got {start!r}")
    _fill_state(sp.y0, y0, "y0")
    sp.threads = 1 if sp.start == SS_START_CONTINUE else threads
    if ss_sweep_check(&sp, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    tt = _np.full((n, keep), _np.nan)
    yy = _np.full((n, keep, SS_MODEL_DIM), _np.nan)
    t_reached = _np.zeros(n)
    y_end = _np.zeros((n, SS_MODEL_DIM))
    cpu = _np.zeros(n)
    found = _np.zeros(n, dtype=_np.int64)
    kept = _np.zeros(n, dtype=_np.int64)
    status = _np.zeros(n, dtype=_np.int64)
    cdef double[:, ::1] tv = tt
    cdef double[:, :, ::1] yv = yy
    cdef double[::1] trv = t_reached
    cdef double[:, ::1] yev = y_end
    cdef double[::1] cv = cpu
    cdef long[::1] fv = found
    cdef long[::1] kv = kept
    cdef long[::1] sv = status
    cdef _Runner run = _Runner(progress)
    run.ctx.total = n
    cdef _sweep_out o
    o.ctx = &run.ctx
    o.journal = NULL
    o.append_failed = 0
    todo = bytearray(b"\x01" * n)
    cdef unsigned char[::1] todov = todo
    o.todo = &todov[0]
    o.keep = keep
    o.t = &tv[0, 0]
    o.y = &yv[0, 0, 0]
    o.t_reached = &trv[0]
    o.y_end = &yev[0, 0]
    o.cpu = &cv[0]
    o.found = &fv[0]
    o.kept = &kv[0]
    o.status = &sv[0]
    cdef int st
    cdef double cpu0, cpu_run
    cdef char *header = NULL
    cdef size_t loaded = 0, damaged = 0
    cdef bytes jpath
    if journal is not None:
        lo, hi = ends if ends is not None else (float(v.min()), float(v.max()))
        header = ss_sweep_journal_header(&sp, lo, hi)
        if header == NULL:
            raise MemoryError("journal: out of memory for its header")
        jpath = _os.fsencode(journal)
        o.journal = ss_journal_open(jpath, header, n, keep, resume, _sweep_load, &o, msg,
                                    sizeof(msg))
        free(header)
        if o.journal == NULL:
            text = msg.decode("utf-8", "replace")
            raise (OSError if text.startswith("cannot ") else ValueError)(f"journal: {text}")
        loaded = ss_journal_loaded(o.journal)
        damaged = ss_journal_damaged(o.journal)
    try:
        with nogil:
            cpu0 = ss_py_process_cpu()
            st = ss_sweep_run(&sp, o.todo, _sweep_done, _sweep_stop, &o)
            cpu_run = ss_py_process_cpu() - cpu0
    except BaseException:
        ss_journal_close(o.journal, 0)
        raise
    # the journal stays unless the sweep completed (its values are then
    # all in the result)
    ss_journal_close(o.journal, st == SS_SUCCESS and run.exc is None)
    if o.append_failed:
        raise OSError(o.append_failed, f"journal: cannot append to {journal}")
    if run.exc is not None or st == SS_STOPPED:
        run.raise_stop()
    if st != SS_SUCCESS:
        raise _error(st, b"the sweep failed")
    return {"values": v, "t": tt, "y": yy, "found": found, "kept": kept, "status": status,
            "t_reached": t_reached, "y_end": y_end, "cpu_seconds": cpu,
            "threads": sp.threads, "failures": run.failures, "cpu_this_run": cpu_run,
            "resumed": loaded, "damaged": damaged}


def default_threads():
    """ss_pool_default_threads(): the CPUs this process may run on."""
    return ss_pool_default_threads()


def sweep_values(double frm, double to, size_t n):
    """ss_sweep_values: n values from frm to to (v[0] = frm exactly, ss_sweep.h)."""
    out = _np.empty(n)
    cdef double[::1] o = out
    if n > 0:
        ss_sweep_values(frm, to, n, &o[0])
    return out


# ---- Lyapunov spectra and attractors -------------------------------------

def lyap_job_default():
    """ss_lyap_job_default as a dict (the lyapunov command's defaults)."""
    cdef ss_lyap_job j
    ss_lyap_job_default(&j)
    return _job_dict(&j)


cdef dict _job_dict(ss_lyap_job *j):
    cdef char name[64]
    ss_lyap_method_name(j.type, j.tangent_type, name, sizeof(name))
    return {
        "method": name.decode(), "h": j.cfg.h, "rtol": j.cfg.rtol, "atol": j.cfg.atol,
        "jacobian": "analytic" if j.cfg.jac == SS_JAC_ANALYTIC else "fd",
        "max_steps": j.cfg.max_steps, "h_max": j.cfg.h_max,
        "t_transient": j.spec.t_transient, "t_total": j.spec.t_total,
        "dt_ortho": j.spec.dt_ortho, "exponents": j.spec.k,
        "ortho": ss_ortho_name(j.spec.ortho).decode(),
        "last": "trace" if j.spec.last_from_trace else "qr",
        "precision": "single" if j.spec.single_precision else "double",
        "blocks": j.spec.n_blocks if j.spec.n_blocks else None,
        "running": j.spec.n_running, "z": j.spec.z,
        "tangent": "dense" if j.dense_tangent else "structured",
        "attractor": "auto" if j.attractor else "off",
        "orbit_rtol": j.orbit_rtol, "max_period": j.max_period, "quiet_time": j.quiet_time,
        "target_stderr": j.spec.target_stderr, "target_exponents": j.spec.target_count,
        "target_min_time": j.spec.target_min_time,
    }


cdef int _fill_job(ss_lyap_job *j, dict d) except -1:
    ss_lyap_job_default(j)
    if d["method"] == "nonsmooth-dopri5":
        # the limit's own time average and search (ss_nonsmooth_lyapunov,
        # ss_nonsmooth_orbit_find: the library dispatches on the type)
        j.type = j.tangent_type = ss_stepper_nonsmooth
    elif ss_lyap_method(d["method"].encode(), &j.type, &j.tangent_type) != SS_SUCCESS:
        raise ValueError(f"method: unknown method {d['method']!r} (known: "
                         f"{', '.join(method_names(True))})")
    _fill_config(&j.cfg, d)
    j.spec.t_transient = float(d["t_transient"])
    j.spec.t_total = float(d["t_total"])
    j.spec.dt_ortho = float(d["dt_ortho"])
    k = int(d["exponents"])
    if not 1 <= k <= SS_MODEL_DIM:
        raise ValueError(f"exponents: expected a whole number in 1..{SS_MODEL_DIM}, got {k}")
    j.spec.k = k
    o = ss_ortho_by_name(d["ortho"].encode())
    if o < 0:
        raise ValueError(f"ortho: expected cgs, mgs or householder, got {d['ortho']!r}")
    j.spec.ortho = o
    if d["last"] not in ("trace", "qr"):
        raise ValueError(f"last: expected 'trace' or 'qr', got {d['last']!r}")
    j.spec.last_from_trace = d["last"] == "trace"
    if d["precision"] not in ("double", "single"):
        raise ValueError(f"precision: expected 'double' or 'single', got {d['precision']!r}")
    j.spec.single_precision = d["precision"] == "single"
    blocks = d["blocks"]
    if blocks is not None and int(blocks) < 1:
        raise ValueError(f"blocks: expected a whole number >= 2, got {blocks}")
    j.spec.n_blocks = 0 if blocks is None else int(blocks)
    j.spec.n_running = int(d["running"])
    j.spec.z = float(d["z"])
    if d["tangent"] not in ("structured", "dense"):
        raise ValueError(f"tangent: expected 'structured' or 'dense', got {d['tangent']!r}")
    j.dense_tangent = d["tangent"] == "dense"
    if d["attractor"] not in ("auto", "off"):
        raise ValueError(f"attractor: expected 'auto' or 'off', got {d['attractor']!r}")
    j.attractor = d["attractor"] == "auto"
    j.orbit_rtol = float(d["orbit_rtol"])
    j.max_period = int(d["max_period"])
    j.quiet_time = float(d["quiet_time"])
    # the stopping rule (ss_lyap_spec.target_*; the library checks them):
    # absent in a job dict of an older caller, the defaults stand
    if "target_stderr" in d:
        j.spec.target_stderr = float(d["target_stderr"])
    if "target_exponents" in d:
        te = int(d["target_exponents"])
        if te < 0:
            raise ValueError(f"target_exponents: expected a whole number >= 0 (0: all), got {te}")
        j.spec.target_count = te
    if "target_min_time" in d:
        j.spec.target_min_time = float(d["target_min_time"])
    return 0


def lyap_job_paper(dict d, keep=()):
    """ss_lyap_job_paper on the job d: the paper's method but for the
    settings named in keep (h, dt_ortho, last, t_total, t_transient)."""
    cdef ss_lyap_job j
    _fill_job(&j, d)
    cdef unsigned flags = 0
    bits = {"h": SS_LYAP_KEEP_H, "dt_ortho": SS_LYAP_KEEP_DT_ORTHO, "last": SS_LYAP_KEEP_LAST,
            "t_total": SS_LYAP_KEEP_T_TOTAL, "t_transient": SS_LYAP_KEEP_T_TRANSIENT}
    for k in keep:
        flags |= bits[k]
    ss_lyap_job_paper(&j, flags)
    out = _job_dict(&j)
    out["blocks"] = d["blocks"]
    return out


def lyap_job_check(dict d):
    """ss_lyap_job_check: ValueError with the library's message, else the
    job with its defaults filled in (blocks)."""
    cdef ss_lyap_job j
    cdef char msg[MSGLEN]
    _fill_job(&j, d)
    if ss_lyap_job_check(&j, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    out = dict(d)
    out["blocks"] = j.spec.n_blocks
    return out


cdef dict _lyap_dict(const ss_lyap_result *r):
    return {
        "n": r.n, "k": r.k, "t_start": r.t_start, "t_end": r.t_end, "intervals": r.intervals,
        "exponents": _vec(r.exponents, r.k), "stderr": _vec(r.se, r.k),
        "second_half": _vec(r.second_half, r.k), "zero_band": _vec(r.tolerance, r.k),
        "block_means": _mat(r.block_means, r.n_blocks, r.k),
        "block_edges": _vec(r.block_edges, r.n_blocks + 1),
        "running_t": _vec(r.running_t, r.n_running),
        "running": _mat(r.running, r.n_running, r.k),
        "mean_divergence": r.mean_div, "mean_divergence_stderr": r.mean_div_se,
        "sum_rule_residual": r.sum_residual, "last_from_trace": r.last_from_trace,
        "last_from_trace_stderr": r.last_from_trace_se, "max_log_spread": r.max_log_spread,
        "saturated": bool(r.saturated), "kaplan_yorke_dimension": r.ky_dim,
        "n_positive": r.n_positive, "n_zero": r.n_zero, "n_negative": r.n_negative,
        "classification": ss_lyap_kind_name(r.kind).decode(), "y_end": _vec(r.y_end, r.n),
        "stats": _stats(&r.stats), "transient_stats": _stats(&r.transient_stats),
        "target_reached": bool(r.target_reached),
    }


cdef dict _orbit_dict(const ss_orbit_result *r):
    cdef size_t n = r.n
    cdef bint bars = r.error != NULL
    return {
        "kind": ss_orbit_kind_name(r.kind).decode(), "n": n, "crossings": r.crossings,
        "period": r.period, "t_found": r.t_found, "distance": r.distance,
        "distance_later": r.distance_later, "residual": r.residual,
        "iterations": r.iterations, "candidates": r.candidates, "gave_up": bool(r.gave_up),
        "orbit_point": _vec(r.x, n) if r.x != NULL else None,
        "multipliers_re": _vec(r.mult_re, n) if r.mult_re != NULL else None,
        "multipliers_im": _vec(r.mult_im, n) if r.mult_im != NULL else None,
        "exponents": _vec(r.exponents, n) if r.exponents != NULL else None,
        "last_from_trace": bool(r.last_from_trace), "unresolved": r.unresolved,
        "resolution": r.resolution, "qr_repetitions": r.qr_repetitions,
        "mean_divergence": r.mean_div, "t_end": r.t_end,
        "y_end": _vec(r.y_end, n) if r.y_end != NULL else None, "stats": _stats(&r.stats),
        "stderr": _vec(r.error, n) if bars else None,
        "zero_band": _vec(r.tolerance, n) if r.tolerance != NULL else None,
        "classification": ss_lyap_kind_name(r.lyap_kind).decode() if bars else None,
        "n_positive": r.n_positive, "n_zero": r.n_zero, "n_negative": r.n_negative,
        "kaplan_yorke_dimension": r.ky_dim,
    }


# phases of a Lyapunov run, as the progress callback gets them
cdef enum:
    _PHASE_SEARCH = 0
    _PHASE_TRANSIENT = 1
    _PHASE_AVERAGE = 2
PHASE_SEARCH, PHASE_TRANSIENT, PHASE_AVERAGE = _PHASE_SEARCH, _PHASE_TRANSIENT, _PHASE_AVERAGE


cdef int _lyap_progress(double t_done, double t_total, const double *running, size_t k,
                        void *data) noexcept nogil:
    cdef ss_py_ctx *c = <ss_py_ctx *>data
    c.phase = _PHASE_TRANSIENT if running == NULL else _PHASE_AVERAGE
    # the transient's t_done is minus the transient time left
    c.done = c.total - t_total + t_done if running != NULL else t_done
    return _poll(c, 0)


cdef int _search_progress(double t, double t_end, long candidates, void *data) noexcept nogil:
    cdef ss_py_ctx *c = <ss_py_ctx *>data
    c.phase = _PHASE_SEARCH
    c.done = t
    return _poll(c, 0)


def lyapunov(params, y0, dict job, bint search_only=False, progress=None):
    """ss_lyap_job_run (or, search_only, ss_lyap_job_search after the
    checks): {'orbit': dict or None, 'average': dict or None, 'blocks',
    'cpu_seconds', 'cpu_search', 'cpu_average'}."""
    cdef ss_params p
    cdef double y0c[8]
    cdef ss_lyap_job j
    cdef char msg[MSGLEN]
    _fill_params(&p, params)
    _fill_state(y0c, y0, "y0")
    _fill_job(&j, job)
    if search_only:
        j.attractor = 1
    if ss_lyap_job_check(&j, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    cdef _Runner run = _Runner(progress)
    run.ctx.total = j.spec.t_transient + j.spec.t_total
    j.cfg.stop = _stop_hook
    j.cfg.stop_data = &run.ctx
    j.progress = _lyap_progress
    j.search_progress = _search_progress
    j.progress_data = &run.ctx
    cdef ss_orbit_result *orb = NULL
    cdef ss_lyap_result *avg = NULL
    cdef int st, phase = 0
    cdef double cpu0, cpu_search = 0, cpu_average = 0
    msg[0] = 0
    with nogil:
        cpu0 = ss_py_thread_cpu()
        if search_only:
            phase = 1
            st = ss_lyap_job_search(&j, &p, y0c, &orb, msg, sizeof(msg))
            cpu_search = ss_py_thread_cpu() - cpu0
        else:
            st = ss_lyap_job_run(&j, &p, y0c, &orb, &avg, &phase, msg, sizeof(msg))
            if phase == 2:
                cpu_average = ss_py_thread_cpu() - cpu0
            else:
                cpu_search = ss_py_thread_cpu() - cpu0
    try:
        if run.exc is not None or st == SS_STOPPED:
            run.raise_stop()
        if st != SS_SUCCESS:
            text = msg.decode("utf-8", "replace")
            if text.startswith("lyapunov: "):   # the CLI's messages drop it too
                text = text[len("lyapunov: "):]
            if phase == 1 and st != SS_EINVAL:
                text = "attractor search: " + text
            raise _error(st, text.encode())
        return {"orbit": _orbit_dict(orb) if orb != NULL else None,
                "average": _lyap_dict(avg) if avg != NULL else None,
                "blocks": j.spec.n_blocks, "cpu_search": cpu_search,
                "cpu_average": cpu_average}
    finally:
        ss_orbit_result_free(orb)
        ss_lyap_result_free(avg)


# ---- fixed points ---------------------------------------------------------

def fp_config_default():
    """ss_fp_config_default as a dict: tol, max_iter."""
    cdef ss_fp_config fc
    ss_fp_config_default(&fc)
    return {"tol": fc.tol_f, "max_iter": fc.max_iter}


def fixed_point(params, y0, double tol, long max_iter):
    """ss_fixed_point_solve from the guess y0, then ss_jacobian_eigenvalues."""
    cdef ss_params p
    cdef double y[8]
    cdef double re[8]
    cdef double im[8]
    cdef double res = NAN
    cdef long iters = 0
    cdef ss_fp_config fc
    cdef char msg[MSGLEN]
    _fill_params(&p, params)
    _fill_state(y, y0, "y0")
    ss_fp_config_default(&fc)
    fc.tol_f = tol
    fc.max_iter = max_iter
    cdef ss_system sys = ss_model_system(&p)
    cdef int st
    with nogil:
        st = ss_fixed_point_solve(&sys, 0.0, y, &fc, &res, &iters, msg, sizeof(msg))
        if st == SS_SUCCESS:
            st = ss_jacobian_eigenvalues(&sys, 0.0, y, re, im, msg, sizeof(msg))
    if st != SS_SUCCESS:
        e = _error(st, msg)
        if isinstance(e, SolverError):
            e.y = _vec(y, SS_MODEL_DIM)
        raise e
    return {"y": _vec(y, SS_MODEL_DIM), "eigenvalues_re": _vec(re, SS_MODEL_DIM),
            "eigenvalues_im": _vec(im, SS_MODEL_DIM), "residual": res, "iterations": iters,
            "normal_force": ss_model_normal_force(&p, y)}


def fixed_point_nonsmooth(params, y0, double tol, long max_iter):
    """ss_nonsmooth_fixed_point from the guess y0: the limit's equilibrium, its
    mode's name and that mode's eigenvalues (`fixed-point --model nonsmooth`)."""
    cdef ss_params p
    cdef double y[8]
    cdef double re[8]
    cdef double im[8]
    cdef double res = NAN
    cdef long iters = 0
    cdef int mode = -1
    cdef ss_fp_config fc
    cdef char msg[MSGLEN]
    _fill_params(&p, params)
    _fill_state(y, y0, "y0")
    ss_fp_config_default(&fc)
    fc.tol_f = tol
    fc.max_iter = max_iter
    cdef int st
    with nogil:
        st = ss_nonsmooth_fixed_point(&p, y, &fc, &mode, &res, &iters, re, im, msg, sizeof(msg))
    if st != SS_SUCCESS:
        e = _error(st, msg)
        if isinstance(e, SolverError):
            e.y = _vec(y, SS_MODEL_DIM)
        raise e
    return {"y": _vec(y, SS_MODEL_DIM), "eigenvalues_re": _vec(re, SS_MODEL_DIM),
            "eigenvalues_im": _vec(im, SS_MODEL_DIM), "residual": res, "iterations": iters,
            "normal_force": ss_model_normal_force(&p, y),
            "mode": ss_nonsmooth_mode_name(mode).decode()}


_NS_MODES = {ss_nonsmooth_mode_name(m).decode(): m for m in range(SS_NS_MODES)}


# ---- continuation (ss_continue.h, ss_analysis.h's job) --------------------

_CONT_KINDS = {"equilibria": SS_CONT_EQUILIBRIA, "periodic": SS_CONT_PERIODIC}
_CONT_STARTS = {"search": SS_CONT_START_SEARCH, "y0": SS_CONT_START_Y0}
CONT_POINT_TYPES = {ss_cont_point_name(t).decode(): t
                    for t in (SS_CONT_FOLD, SS_CONT_HOPF, SS_CONT_PERIOD_DOUBLING,
                              SS_CONT_NEIMARK_SACKER, SS_CONT_BRANCH_POINT)}
CONT_ENDS = {ss_cont_end_name(e).decode(): e
             for e in (SS_CONT_END_BOUND, SS_CONT_END_MAX_POINTS, SS_CONT_END_FAILURE,
                       SS_CONT_END_STOPPED, SS_CONT_END_MAX_PERIOD, SS_CONT_END_UNSTABLE,
                       SS_CONT_END_LEFT_MODE)}
# the phase of a continuation's progress calls after the search's (_PHASE_SEARCH)
cdef enum:
    _PHASE_POINTS = 3
PHASE_POINTS = _PHASE_POINTS


cdef dict _cont_job_dict(const ss_cont_job *j):
    return {
        "kind": "periodic" if j.kind == SS_CONT_PERIODIC else "equilibria",
        "start": "search" if j.start == SS_CONT_START_SEARCH else "y0",
        "param": j.param.decode() if j.param != NULL else None,
        "from": j.from_, "to": j.to, "crossings": j.crossings,
        "search_time": j.search_time, "search_crossings": j.search_crossings,
        "orbit_rtol": j.orbit_rtol, "rtol": j.search.rtol, "atol": j.search.atol,
        "max_steps": j.search.max_steps,
        "ds": j.cont.ds, "ds_min": j.cont.ds_min, "ds_max": j.cont.ds_max,
        "max_points": j.cont.max_points, "newton_tol": j.cont.newton_tol,
        "max_newton": j.cont.max_newton, "locate_tol": j.cont.locate_tol,
        "fd_step": j.cont.fd_step, "max_period_time": j.cont.max_period,
        "stop_at_instability": bool(j.cont.stop_at_instability),
        "max_halvings": j.cont.max_halvings,
        "model": "nonsmooth" if j.nonsmooth else "smooth",
        "segments": j.cont.segments,
    }


def cont_job_default(str kind):
    """ss_cont_job_default of the kind ('equilibria' or 'periodic') as a dict."""
    cdef ss_cont_job j
    ss_cont_job_default(&j, _CONT_KINDS[kind])
    return _cont_job_dict(&j)


cdef int _fill_cont_job(ss_cont_job *j, dict d, bytes param) except -1:
    """The job of the dict d (every key of _cont_job_dict); param is d's
    parameter, encoded, kept alive by the caller."""
    if d["kind"] not in _CONT_KINDS:
        raise ValueError(f"kind: expected 'equilibria' or 'periodic', got {d['kind']!r}")
    if d["start"] not in _CONT_STARTS:
        raise ValueError(f"start: expected 'search' or 'y0', got {d['start']!r}")
    ss_cont_job_default(j, _CONT_KINDS[d["kind"]])
    j.start = _CONT_STARTS[d["start"]]
    j.param = param
    j.from_, j.to = d["from"], d["to"]
    j.crossings, j.search_time = d["crossings"], d["search_time"]
    j.search_crossings, j.orbit_rtol = d["search_crossings"], d["orbit_rtol"]
    j.search.rtol, j.search.atol, j.search.max_steps = d["rtol"], d["atol"], d["max_steps"]
    j.cont.ds, j.cont.ds_min, j.cont.ds_max = d["ds"], d["ds_min"], d["ds_max"]
    j.cont.max_points, j.cont.newton_tol = d["max_points"], d["newton_tol"]
    j.cont.max_newton, j.cont.locate_tol = d["max_newton"], d["locate_tol"]
    j.cont.fd_step, j.cont.max_period = d["fd_step"], d["max_period_time"]
    j.cont.stop_at_instability = 1 if d["stop_at_instability"] else 0
    j.cont.max_halvings = d["max_halvings"]
    model = d.get("model", "smooth")   # the limit eps -> 0: ss_cont_job.nonsmooth
    if model not in ("smooth", "nonsmooth"):
        raise ValueError(f"model: expected 'smooth' or 'nonsmooth', got {model!r}")
    j.nonsmooth = 1 if model == "nonsmooth" else 0
    j.cont.segments = d.get("segments", 1)
    return 0


def cont_job_check(dict d):
    """ss_cont_job_check: None, or ValueError with the library's message."""
    cdef ss_cont_job j
    cdef char msg[MSGLEN]
    param = str(d["param"]).encode()
    _fill_cont_job(&j, d, param)
    if ss_cont_job_check(&j, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())


cdef object _ints(const int *v, Py_ssize_t n):
    out = _np.empty(n, dtype=_np.int64)
    cdef long long[::1] o = out
    cdef Py_ssize_t i
    for i in range(n):
        o[i] = v[i]
    return out


cdef dict _branch_dict(const ss_cont_branch *b):
    cdef size_t c = b.count, n = b.n, m = b.m, npt = b.n_points, i
    px = _np.empty((npt, n))
    cdef double[:, ::1] pxv = px
    for i in range(npt):
        if n > 0:
            memcpy(&pxv[i, 0], b.points[i].x, n * sizeof(double))
    pts = {
        "type": _np.array([b.points[i].type for i in range(npt)], dtype=_np.int64),
        "names": [ss_cont_point_name(b.points[i].type).decode() for i in range(npt)],
        "p": _np.array([b.points[i].p for i in range(npt)], dtype=float),
        "x": px,
        "period": _np.array([b.points[i].period for i in range(npt)], dtype=float),
        "ev_re": _np.array([b.points[i].ev_re for i in range(npt)], dtype=float),
        "ev_im": _np.array([b.points[i].ev_im for i in range(npt)], dtype=float),
        "bracket": _np.array([b.points[i].bracket for i in range(npt)], dtype=float),
        "after": _np.array([b.points[i].after for i in range(npt)], dtype=_np.int64),
        "changes": _np.array([b.points[i].changes for i in range(npt)], dtype=_np.int64),
    }
    return {
        "kind": "periodic" if b.kind == SS_CONT_PERIODIC else "equilibria",
        "n": n, "m": m, "crossings": b.crossings, "p": _vec(b.p, c), "x": _mat(b.x, c, n),
        "period": _vec(b.period, c), "ev_re": _mat(b.ev_re, c, m), "ev_im": _mat(b.ev_im, c, m),
        "n_unstable": _ints(b.n_unstable, c), "iterations": _ints(b.iterations, c),
        "ds": _vec(b.ds, c), "points": pts, "end": ss_cont_end_name(b.end).decode(),
        "end_status": ss_status_name(b.end_status).decode() if b.end_status else None,
        "end_status_code": b.end_status, "stats": _stats(&b.stats),
        "segments": b.segments,
    }


cdef struct _cont_prog:
    ss_py_ctx *ctx
    long max_points


cdef int _cont_progress(long point, double p, void *data) noexcept nogil:
    cdef _cont_prog *cp = <_cont_prog *>data
    cp.ctx.phase = _PHASE_POINTS
    cp.ctx.done = point + 1
    cp.ctx.total = cp.max_points
    return _poll(cp.ctx, 0)


cdef int _cont_search_progress(double t, double t_end, long candidates,
                               void *data) noexcept nogil:
    cdef ss_py_ctx *c = <ss_py_ctx *>data
    c.phase = _PHASE_SEARCH
    c.done = t
    c.total = t_end
    return _poll(c, 0)


def continuation(params, y0, dict job, progress=None, switch_pd=False):
    """ss_cont_job_run: {'branch': _branch_dict, 'found': _orbit_dict or
    None (the search's), 'message' (the failure's where and why, else ''),
    'job' (as run: the dict of _cont_job_dict), 'cpu_seconds'}; with
    switch_pd, ss_cont_job_run_pd, and also 'doubled' (_branch_dict or
    None), 'doubled_message', 'doubled_status' (a status name or None) and
    'pd_point'."""
    cdef ss_params p
    cdef double y0c[8]
    cdef ss_cont_job j
    cdef char msg[MSGLEN]
    _fill_params(&p, params)
    _fill_state(y0c, y0, "y0")
    param = str(job["param"]).encode()
    _fill_cont_job(&j, job, param)
    if ss_cont_job_check(&j, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    cdef _Runner run = _Runner(progress)
    cdef _cont_prog cp
    cp.ctx = &run.ctx
    cp.max_points = j.cont.max_points
    run.ctx.total = j.cont.max_points
    j.search.stop = _stop_hook
    j.search.stop_data = &run.ctx
    j.cont.progress = _cont_progress
    j.cont.progress_data = &cp
    j.search_progress = _cont_search_progress
    j.search_progress_data = &run.ctx
    cdef ss_cont_branch *b = NULL
    cdef ss_cont_branch *b2 = NULL
    cdef ss_orbit_result *found = NULL
    cdef int st, st2 = SS_SUCCESS
    cdef size_t pd_point = 0
    cdef char msg2[MSGLEN]
    cdef bint sw = bool(switch_pd)
    cdef double cpu0, cpu
    msg[0] = 0
    msg2[0] = 0
    with nogil:
        cpu0 = ss_py_thread_cpu()
        st = ss_cont_job_run_pd(&j, &p, y0c, &b, &found, msg, sizeof(msg),
                                &b2 if sw else NULL, &pd_point, &st2, msg2, sizeof(msg2))
        cpu = ss_py_thread_cpu() - cpu0
    try:
        if run.exc is not None or st == SS_STOPPED or st2 == SS_STOPPED \
                or ss_py_stopped(&run.ctx):
            run.raise_stop()
        where = f"{job['param']} = {j.from_:g}: "
        if st == SS_ESOLVER and found != NULL and found.kind != (
                SS_ORBIT_PERIODIC if j.kind == SS_CONT_PERIODIC else SS_ORBIT_FIXED_POINT):
            text = where + msg.decode("utf-8", "replace")
            if found.kind != SS_ORBIT_NONE:
                text += (": try branch='equilibrium'" if j.kind == SS_CONT_PERIODIC
                         else ": try branch='orbit'")
            raise SolverError(text, status=ss_status_name(st).decode(), reason=text)
        if st != SS_SUCCESS:
            raise _error(st, (where + msg.decode("utf-8", "replace")).encode())
        out = {"branch": _branch_dict(b), "found": _orbit_dict(found) if found != NULL else None,
               "message": msg.decode("utf-8", "replace")
               if b.end == SS_CONT_END_FAILURE or b.end == SS_CONT_END_LEFT_MODE else "",
               "job": _cont_job_dict(&j), "cpu_seconds": cpu}
        if sw:
            out.update(doubled=_branch_dict(b2) if b2 != NULL else None,
                       doubled_message=msg2.decode("utf-8", "replace"),
                       doubled_status=ss_status_name(st2).decode() if st2 != SS_SUCCESS
                       else None, pd_point=pd_point)
        return out
    finally:
        ss_cont_branch_free(b)
        ss_cont_branch_free(b2)
        ss_orbit_result_free(found)


cdef int _fill_cascade_config(ss_cont_cascade_config *cc, dict d) except -1:
    cc.depth = int(d.get("depth", 1))
    cc.max_crossings = int(d.get("max_crossings", 1024))
    cc.max_branches = int(d.get("max_branches", 64))
    cdef char msg[MSGLEN]
    if ss_cont_cascade_config_check(cc, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    return 0


# the library's status names back to their codes (ss_status_name of -7..3)
_STATUS_CODES = {ss_status_name(_i).decode(): _i for _i in range(-7, 4)}


def continuation_cascade(params, y0, dict job, dict cascade, progress=None):
    """ss_cont_job_run_cascade: continuation()'s dict, and 'cascade': {
    'branches' (the doubled ones, _branch_dict each, in the cascade's
    order: index i + 1), 'parent', 'parent_point', 'depth', 'messages' (per
    doubled branch: its failure's, else ''), 'switches' (a dict per period
    doubling met: parent, point, branch (-1: none), status (a name or
    None), skipped, message), 'config' (depth, max_crossings,
    max_branches)}."""
    cdef ss_params p
    cdef double y0c[8]
    cdef ss_cont_job j
    cdef ss_cont_cascade_config cc
    cdef char msg[MSGLEN]
    _fill_params(&p, params)
    _fill_state(y0c, y0, "y0")
    _fill_cascade_config(&cc, cascade)
    param = str(job["param"]).encode()
    _fill_cont_job(&j, job, param)
    if ss_cont_job_check(&j, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    cdef _Runner run = _Runner(progress)
    cdef _cont_prog cp
    cp.ctx = &run.ctx
    cp.max_points = j.cont.max_points
    run.ctx.total = j.cont.max_points
    j.search.stop = _stop_hook
    j.search.stop_data = &run.ctx
    j.cont.progress = _cont_progress
    j.cont.progress_data = &cp
    j.search_progress = _cont_search_progress
    j.search_progress_data = &run.ctx
    cdef ss_cont_branch *b = NULL
    cdef ss_cont_cascade *c = NULL
    cdef ss_orbit_result *found = NULL
    cdef int st
    cdef double cpu0, cpu
    cdef size_t i
    msg[0] = 0
    with nogil:
        cpu0 = ss_py_thread_cpu()
        st = ss_cont_job_run_cascade(&j, &p, y0c, &cc, &b, &found, &c, msg, sizeof(msg))
        cpu = ss_py_thread_cpu() - cpu0
    try:
        if run.exc is not None or st == SS_STOPPED or ss_py_stopped(&run.ctx):
            run.raise_stop()
        where = f"{job['param']} = {j.from_:g}: "
        if st == SS_ESOLVER and found != NULL and found.kind != SS_ORBIT_PERIODIC:
            text = where + msg.decode("utf-8", "replace")
            if found.kind != SS_ORBIT_NONE:
                text += ": try branch='equilibrium'"
            raise SolverError(text, status=ss_status_name(st).decode(), reason=text)
        if st != SS_SUCCESS or c == NULL:
            raise _error(st if st != SS_SUCCESS else SS_ESOLVER,
                         (where + msg.decode("utf-8", "replace")).encode())
        out = {"branch": _branch_dict(b), "found": _orbit_dict(found) if found != NULL else None,
               "message": msg.decode("utf-8", "replace") if b.end == SS_CONT_END_FAILURE else "",
               "job": _cont_job_dict(&j), "cpu_seconds": cpu}
        sws = []
        for i in range(c.n_switches):
            sws.append({"parent": int(c.switches[i].parent), "point": int(c.switches[i].point),
                        "branch": int(c.switches[i].branch),
                        "status": ss_status_name(c.switches[i].status).decode()
                        if c.switches[i].status != SS_SUCCESS else None,
                        "skipped": bool(c.switches[i].skipped),
                        "message": c.switches[i].msg.decode("utf-8", "replace")})
        dbl = [_branch_dict(c.branch[i]) for i in range(1, c.count)]
        out["cascade"] = {
            "branches": dbl,
            "parent": [int(c.parent[i]) for i in range(1, c.count)],
            "parent_point": [int(c.parent_point[i]) for i in range(1, c.count)],
            "depth": [int(c.depth[i]) for i in range(1, c.count)],
            "messages": [sws[c.from_switch[i]]["message"]
                         if c.branch[i].end == SS_CONT_END_FAILURE else ""
                         for i in range(1, c.count)],
            "switches": sws,
            "config": {"depth": cc.depth, "max_crossings": cc.max_crossings,
                       "max_branches": cc.max_branches}}
        return out
    finally:
        ss_cont_cascade_free(c)
        ss_cont_branch_free(b)
        ss_orbit_result_free(found)


# ---- files: the library's writer (ss_files.h) -----------------------------
# Every call here keeps the GIL: the serial HDF5 library is not thread-safe,
# and the GIL keeps two threads' saves apart (the analyses above touch no
# HDF5 and release it).

cdef class _Out:
    """An ss_h5out for one save(): committed by commit(), else aborted
    (nothing left behind)."""
    cdef ss_h5out *h
    cdef bytes path

    def __cinit__(self, path):
        cdef char err[MSGLEN]
        self.h = NULL
        self.path = str(path).encode()
        r = ss_h5out_check_path(self.path, err, sizeof(err))
        if r == SS_H5OUT_BAD_NAME:
            raise ValueError(f"{path}: {err.decode()}")
        if r != 0:
            raise OSError(f"{path}: {err.decode()}")
        self.h = ss_h5out_create(self.path, err, sizeof(err))
        if self.h == NULL:
            raise OSError(f"{path}: {err.decode()}")

    cdef int check(self, int r) except -1:
        if r != 0:
            msg = ss_h5out_error(self.h).decode("utf-8", "replace")
            ss_h5out_abort(self.h)
            self.h = NULL
            raise OSError(f"{self.path.decode()}: {msg}")
        return 0

    def commit(self):
        cdef char err[MSGLEN]
        cdef ss_h5out *h = self.h
        self.h = NULL
        if ss_h5out_commit(h, err, sizeof(err)) != 0:
            raise OSError(f"{self.path.decode()}: {err.decode()}")

    def __dealloc__(self):
        if self.h != NULL:
            ss_h5out_abort(self.h)


cdef int _fill_stats(ss_stepper_stats *s, stats) except -1:
    memset(s, 0, sizeof(ss_stepper_stats))
    if stats:
        s.steps = stats.get("steps", 0)
        s.rhs_evals = stats.get("rhs_evals", 0)
        s.jac_evals = stats.get("jac_evals", 0)
        s.lin_setups = stats.get("lin_setups", 0)
        s.err_test_fails = stats.get("err_test_fails", 0)
        s.conv_fails = stats.get("conv_fails", 0)
        s.last_h = stats.get("last_h", 0.0)
    return 0


cdef object _c_doubles(values, Py_ssize_t n, str what):
    """values as a C-contiguous float64 array of n elements (a copy kept alive
    by the caller)."""
    a = _np.ascontiguousarray(values, dtype=float).ravel()
    if a.shape[0] != n:
        raise ValueError(f"{what}: expected {n} values, got {a.shape[0]}")
    return a


cdef const double *_ptr(double[::1] v):
    return &v[0] if v.shape[0] > 0 else NULL


cdef void _set_run(ss_file_run *run, ss_params *p, const ss_stepper_type *ty,
                   ss_stepper_config *c, const char *cmd, ss_stepper_stats *st,
                   double cpu) noexcept:
    """The run every file's provenance names; st NULL: no counters."""
    memset(run, 0, sizeof(ss_file_run))
    run.params, run.type, run.cfg, run.command_line = p, ty, c, cmd
    run.stats, run.cpu_seconds = st, cpu


def save_trajectory(path, params, str method, dict cfg, str command_line, stats,
                    double cpu, double t0, double t_out_start, double t_end, double dt_out, y0,
                    t, y):
    cdef ss_params p
    cdef ss_stepper_config c
    cdef ss_stepper_stats st
    cdef ss_trajectory_spec sp
    cdef double y0c[8]
    cdef const ss_stepper_type *ty = _method(method)
    _fill_params(&p, params)
    _fill_config(&c, cfg)
    _fill_stats(&st, stats)
    _fill_state(y0c, y0, "y0")
    sp.t0, sp.t_out_start, sp.t_end, sp.dt_out = t0, t_out_start, t_end, dt_out
    tt = _np.ascontiguousarray(t, dtype=float).ravel()
    cdef Py_ssize_t n = tt.shape[0]
    yy = _c_doubles(y, n * SS_MODEL_DIM, "y")
    cdef double[::1] tv = tt
    cdef double[::1] yv = yy
    cmd = command_line.encode()
    cdef ss_file_run run
    _set_run(&run, &p, ty, &c, cmd, &st, cpu)
    cdef ss_file_trajectory w
    out = _Out(path)
    out.check(ss_file_trajectory_open(out.h, &p, n, &w))
    out.check(ss_file_trajectory_model(&w, ty))
    cdef int r = 0
    cdef Py_ssize_t i
    # with the GIL: the HDF5 library (serial) is not thread-safe, and the
    # GIL is what keeps two threads' saves apart
    for i in range(n):
        r = ss_file_trajectory_row(&w, tv[i], &yv[i * SS_MODEL_DIM])
        if r:
            break
    out.check(r)
    out.check(ss_file_trajectory_close(out.h, &run, &sp, y0c))
    out.commit()


def save_section(path, params, str method, dict cfg, str command_line, stats, double cpu,
                 str var, str direction, long skip, long keep, double max_time, long found,
                 long kept, double t_reached, str status, y0, t, y):
    cdef ss_params p
    cdef ss_stepper_config c
    cdef ss_stepper_stats st
    cdef double y0c[8]
    cdef const ss_stepper_type *ty = _method(method)
    _fill_params(&p, params)
    _fill_config(&c, cfg)
    _fill_stats(&st, stats)
    _fill_state(y0c, y0, "y0")
    tt = _np.ascontiguousarray(t, dtype=float).ravel()
    cdef Py_ssize_t n = tt.shape[0]
    yy = _c_doubles(y, n * SS_MODEL_DIM, "y")
    cdef double[::1] tv = tt
    cdef double[::1] yv = yy
    cmd = command_line.encode()
    cdef ss_file_run run
    _set_run(&run, &p, ty, &c, cmd, &st, cpu)
    cdef ss_file_section_info info
    info.component = _component(var)
    info.direction = _direction(direction)
    info.skip, info.keep, info.t_max = skip, keep, max_time
    info.res.found, info.res.kept, info.res.t_reached = found, kept, t_reached
    info.status = SS_SECTION_SHORT if status == "short" else SS_SUCCESS
    cdef ss_file_section w
    out = _Out(path)
    out.check(ss_file_section_open(out.h, keep, &w))
    for i in range(n):
        out.check(ss_file_section_crossing(&w, tv[i], &yv[i * SS_MODEL_DIM]))
    out.check(ss_file_section_close(out.h, &run, &info, y0c))
    out.commit()


def save_bifurcation(path, params, str method, dict cfg, str command_line, str param, values,
                     double lo, double hi, str order, str start, y0, long threads, long ranks,
                     double cpu_this_run, str var, str direction, long skip, long keep,
                     double max_time, str failures, t, y, t_reached, y_end, cpu, found, kept,
                     status):
    cdef ss_params p
    cdef ss_stepper_config c
    cdef double y0c[8]
    cdef const ss_stepper_type *ty = _method(method)
    _fill_params(&p, params)
    _fill_config(&c, cfg)
    _fill_state(y0c, y0, "y0")
    v = _np.ascontiguousarray(values, dtype=float).ravel()
    cdef Py_ssize_t n = v.shape[0]
    if n == 0:
        raise ValueError("values: no values")
    arrays = [v, _c_doubles(t, n * keep, "t"), _c_doubles(y, n * keep * SS_MODEL_DIM, "y"),
              _c_doubles(t_reached, n, "t_reached"), _c_doubles(y_end, n * SS_MODEL_DIM, "y_end"),
              _c_doubles(cpu, n, "cpu_seconds")]
    longs = [_np.ascontiguousarray(a, dtype=_np.int64).ravel() for a in (found, kept, status)]
    for a, name in zip(longs, ("found", "kept", "status")):
        if a.shape[0] != n:
            raise ValueError(f"{name}: expected {n} values, got {a.shape[0]}")
    cdef double[::1] a0 = arrays[0]
    cdef double[::1] a1 = arrays[1]
    cdef double[::1] a2 = arrays[2]
    cdef double[::1] a3 = arrays[3]
    cdef double[::1] a4 = arrays[4]
    cdef double[::1] a5 = arrays[5]
    cdef long[::1] l0 = longs[0]
    cdef long[::1] l1 = longs[1]
    cdef long[::1] l2 = longs[2]
    bparam, border, bfail, cmd = param.encode(), order.encode(), failures.encode(), command_line.encode()
    cdef ss_file_run run
    _set_run(&run, &p, ty, &c, cmd, NULL, 0.0)
    cdef ss_file_bifurcation b
    b.param, b.values, b.n, b.lo, b.hi, b.order = bparam, &a0[0], n, lo, hi, border
    b.start = SS_START_CONTINUE if start == "continue" else SS_START_ZERO
    b.y0, b.threads, b.ranks, b.cpu_this_run = y0c, threads, ranks, cpu_this_run
    b.component, b.direction = _component(var), _direction(direction)
    b.skip, b.keep, b.t_max, b.failures = skip, keep, max_time, bfail
    b.t, b.y, b.t_reached, b.y_end, b.cpu = _ptr(a1), _ptr(a2), &a3[0], &a4[0], &a5[0]
    b.found, b.kept, b.status = &l0[0], &l1[0], &l2[0]
    out = _Out(path)
    out.check(ss_file_bifurcation_write(out.h, &run, &b))
    out.commit()


cdef int _lyap_kind(name) except -1:
    for k in range(5):
        if ss_lyap_kind_name(k).decode() == name:
            return k
    raise ValueError(f"classification: unknown {name!r}")


def save_lyapunov(path, params, y0, dict job, str command_line, average, orbit, double cpu):
    """ss_file_lyapunov_write of a time average (the dict of _lyap_dict) or
    an attractor (_orbit_dict's), exactly one of them."""
    cdef ss_params p
    cdef double y0c[8]
    cdef ss_lyap_job j
    cdef ss_lyap_result r
    cdef ss_orbit_result o
    _fill_params(&p, params)
    _fill_state(y0c, y0, "y0")
    _fill_job(&j, job)
    if job.get("blocks"):
        j.spec.n_blocks = int(job["blocks"])
    if (average is None) == (orbit is None):
        raise ValueError("save_lyapunov: exactly one of average and orbit")
    keep = []   # the arrays whose buffers the structs point into
    cdef double[::1] mv
    cmd = command_line.encode()
    out = _Out(path)
    memset(&r, 0, sizeof(r))
    memset(&o, 0, sizeof(o))
    if average is not None:
        a = average
        k = len(a["exponents"])
        nb = len(a["block_edges"]) - 1
        nr = len(a["running_t"])
        r.n, r.k, r.n_blocks, r.n_running = SS_MODEL_DIM, k, nb, nr
        r.t_start, r.t_end, r.intervals = a["t_start"], a["t_end"], a["intervals"]
        ptrs = []
        for name, count in (("exponents", k), ("stderr", k), ("second_half", k),
                            ("zero_band", k), ("block_means", nb * k), ("block_edges", nb + 1),
                            ("running_t", nr), ("running", nr * k), ("y_end", SS_MODEL_DIM)):
            arr = _c_doubles(a[name], count, name)
            keep.append(arr)
        mv = keep[0]; r.exponents = <double *>_ptr(mv)
        mv = keep[1]; r.se = <double *>_ptr(mv)
        mv = keep[2]; r.second_half = <double *>_ptr(mv)
        mv = keep[3]; r.tolerance = <double *>_ptr(mv)
        mv = keep[4]; r.block_means = <double *>_ptr(mv)
        mv = keep[5]; r.block_edges = <double *>_ptr(mv)
        mv = keep[6]; r.running_t = <double *>_ptr(mv)
        mv = keep[7]; r.running = <double *>_ptr(mv)
        mv = keep[8]; r.y_end = <double *>_ptr(mv)
        r.mean_div, r.mean_div_se = a["mean_divergence"], a["mean_divergence_stderr"]
        r.sum_residual = a["sum_rule_residual"]
        r.last_from_trace, r.last_from_trace_se = a["last_from_trace"], a["last_from_trace_stderr"]
        r.max_log_spread, r.saturated = a["max_log_spread"], a["saturated"]
        r.target_reached = bool(a.get("target_reached", False))
        r.ky_dim = a["kaplan_yorke_dimension"]
        r.n_positive, r.n_zero, r.n_negative = a["n_positive"], a["n_zero"], a["n_negative"]
        r.kind = _lyap_kind(a["classification"])
        _fill_stats(&r.stats, a.get("stats"))
        _fill_stats(&r.transient_stats, a.get("transient_stats"))
        out.check(ss_file_lyapunov_write(out.h, cmd, &j, &p, y0c, &r, NULL, cpu))
    else:
        b = orbit
        kinds = {ss_orbit_kind_name(kk).decode(): kk for kk in range(3)}
        if b["kind"] not in kinds or b["kind"] == "none":
            raise ValueError("save: nothing was found (kind 'none'): no lyapunov file to write")
        o.kind = kinds[b["kind"]]
        o.n = SS_MODEL_DIM
        o.crossings, o.period, o.t_found = b["crossings"], b["period"], b["t_found"]
        o.distance, o.distance_later, o.residual = b["distance"], b["distance_later"], b["residual"]
        o.iterations, o.candidates, o.qr_repetitions = b["iterations"], b["candidates"], b["qr_repetitions"]
        o.last_from_trace, o.mean_div, o.ky_dim = b["last_from_trace"], b["mean_divergence"], b["kaplan_yorke_dimension"]
        o.lyap_kind = _lyap_kind(b["classification"])
        o.n_positive, o.n_zero, o.n_negative = b["n_positive"], b["n_zero"], b["n_negative"]
        for name in ("exponents", "stderr", "zero_band", "multipliers_re", "multipliers_im",
                     "orbit_point", "y_end"):
            keep.append(_c_doubles(b[name], SS_MODEL_DIM, name))
        mv = keep[0]; o.exponents = <double *>_ptr(mv)
        mv = keep[1]; o.error = <double *>_ptr(mv)
        mv = keep[2]; o.tolerance = <double *>_ptr(mv)
        mv = keep[3]; o.mult_re = <double *>_ptr(mv)
        mv = keep[4]; o.mult_im = <double *>_ptr(mv)
        mv = keep[5]; o.x = <double *>_ptr(mv)
        mv = keep[6]; o.y_end = <double *>_ptr(mv)
        _fill_stats(&o.stats, b.get("stats"))
        out.check(ss_file_lyapunov_write(out.h, cmd, &j, &p, y0c, NULL, &o, cpu))
    out.commit()


def save_fixed_point(path, params, str command_line, y, re, im, double residual, long iterations,
                     y0_guess, double tol):
    cdef ss_params p
    cdef double yc[8]
    cdef double rc[8]
    cdef double ic[8]
    cdef double gc[8]
    _fill_params(&p, params)
    _fill_state(yc, y, "y")
    _fill_state(rc, re, "eigenvalues_re")
    _fill_state(ic, im, "eigenvalues_im")
    _fill_state(gc, y0_guess, "y0")
    cmd = command_line.encode()
    out = _Out(path)
    out.check(ss_file_fixed_point_write(out.h, cmd, &p, yc, rc, ic, residual, iterations, gc, tol))
    out.commit()


def save_nonsmooth_fixed_point(path, params, str command_line, y, re, im, double residual,
                               long iterations, y0_guess, double tol, str mode):
    """ss_file_nonsmooth_fixed_point_write: `fixed-point --model nonsmooth`'s file."""
    cdef ss_params p
    cdef double yc[8]
    cdef double rc[8]
    cdef double ic[8]
    cdef double gc[8]
    if mode not in _NS_MODES:
        raise ValueError(f"mode: expected one of {sorted(_NS_MODES)}, got {mode!r}")
    _fill_params(&p, params)
    _fill_state(yc, y, "y")
    _fill_state(rc, re, "eigenvalues_re")
    _fill_state(ic, im, "eigenvalues_im")
    _fill_state(gc, y0_guess, "y0")
    cmd = command_line.encode()
    out = _Out(path)
    out.check(ss_file_nonsmooth_fixed_point_write(out.h, cmd, &p, yc, rc, ic, residual,
                                                  iterations, gc, tol, _NS_MODES[mode]))
    out.commit()


cdef int _fill_cont_branch(ss_cont_branch *b, dict branch, list keep) except -1:
    """b's fields from the dict of _branch_dict; the arrays it points into
    are appended to keep (alive while b is used); b.points malloc'd (the
    caller frees it; NULL on error)."""
    memset(b, 0, sizeof(b[0]))
    if branch["kind"] not in _CONT_KINDS or branch["end"] not in CONT_ENDS:
        raise ValueError(f"save: kind {branch['kind']!r} or end {branch['end']!r} unknown")
    cdef Py_ssize_t c = len(branch["p"]), n = int(branch["n"]), m = int(branch["m"])
    cdef Py_ssize_t npt = len(branch["points"]["p"]), i
    pts = branch["points"]
    arrs = [_c_doubles(branch[k], c * w, k) for k, w in
            (("p", 1), ("x", n), ("period", 1), ("ev_re", m), ("ev_im", m), ("ds", 1))]
    ints = [_np.ascontiguousarray(branch[k], dtype=_np.intc).ravel()
            for k in ("n_unstable", "iterations")]
    for a in ints:
        if a.shape[0] != c:
            raise ValueError(f"save: expected {c} values of n_unstable and iterations")
    px = _c_doubles(pts["x"], npt * n, "points x")
    keep.extend(arrs)
    keep.extend(ints)
    keep.append(px)
    cdef double[::1] mv
    cdef int[::1] iv
    b.kind = _CONT_KINDS[branch["kind"]]
    b.n, b.m, b.crossings, b.count = n, m, int(branch["crossings"]), c
    b.segments = int(branch.get("segments", 1))
    mv = arrs[0]; b.p = <double *>_ptr(mv)
    mv = arrs[1]; b.x = <double *>_ptr(mv)
    mv = arrs[2]; b.period = <double *>_ptr(mv)
    mv = arrs[3]; b.ev_re = <double *>_ptr(mv)
    mv = arrs[4]; b.ev_im = <double *>_ptr(mv)
    mv = arrs[5]; b.ds = <double *>_ptr(mv)
    iv = ints[0]; b.n_unstable = &iv[0] if c > 0 else NULL
    iv = ints[1]; b.iterations = &iv[0] if c > 0 else NULL
    b.end = CONT_ENDS[branch["end"]]
    b.end_status = int(branch.get("end_status_code") or 0)
    _fill_stats(&b.stats, branch.get("stats"))
    b.n_points = npt
    b.points = <ss_cont_point *>malloc((npt if npt > 0 else 1) * sizeof(ss_cont_point))
    if b.points == NULL:
        raise MemoryError()
    mv = px
    for i in range(npt):
        b.points[i].type = int(pts["type"][i])
        b.points[i].after = int(pts["after"][i])
        b.points[i].p = float(pts["p"][i])
        b.points[i].x = &mv[i * n] if n > 0 else NULL
        b.points[i].period = float(pts["period"][i])
        b.points[i].ev_re = float(pts["ev_re"][i])
        b.points[i].ev_im = float(pts["ev_im"][i])
        b.points[i].bracket = float(pts["bracket"][i])
        b.points[i].changes = int(pts["changes"][i])
    return 0


def save_continuation(path, params, y0, dict job, str command_line, dict branch, str message,
                      double cpu, dict doubled=None, long pd_point=0, str doubled_message=""):
    """ss_file_continuation_write of a branch (the dict of _branch_dict) that
    the job (_cont_job_dict's) computed; with doubled (the same kind of
    dict), also ss_file_continuation_doubled_write of it, from special
    point pd_point."""
    cdef ss_params p
    cdef double y0c[8]
    cdef ss_cont_job j
    cdef ss_cont_branch b
    cdef ss_cont_branch b2
    cdef char msg[MSGLEN]
    _fill_params(&p, params)
    _fill_state(y0c, y0, "y0")
    pname = str(job["param"]).encode()
    _fill_cont_job(&j, job, pname)
    if ss_cont_job_check(&j, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    keep = []
    b.points = NULL
    b2.points = NULL
    cmd = command_line.encode()
    emsg = message.encode()
    dmsg = doubled_message.encode()
    try:
        _fill_cont_branch(&b, branch, keep)
        if doubled is not None:
            _fill_cont_branch(&b2, doubled, keep)
            if not (0 <= pd_point < <long>b.n_points):
                raise ValueError(f"save: pd_point {pd_point} is not a special point")
        out = _Out(path)
        out.check(ss_file_continuation_write(out.h, cmd, &j, &p, y0c, &b, emsg, cpu))
        if doubled is not None:
            out.check(ss_file_continuation_doubled_write(out.h, &j, &b, pd_point, &b2, dmsg))
        out.commit()
    finally:
        free(b.points)
        free(b2.points)


def save_continuation_cascade(path, params, y0, dict job, str command_line, dict branch,
                              str message, double cpu, dict cascade):
    """ss_file_continuation_write of the branch, then
    ss_file_continuation_cascade_write of the cascade (the dict of
    continuation_cascade's 'cascade')."""
    cdef ss_params p
    cdef double y0c[8]
    cdef ss_cont_job j
    cdef ss_cont_branch b
    cdef ss_cont_cascade_config cc
    cdef ss_cont_cascade c
    cdef char msg[MSGLEN]
    cdef Py_ssize_t nd, ns, i
    _fill_params(&p, params)
    _fill_state(y0c, y0, "y0")
    _fill_cascade_config(&cc, cascade["config"])
    pname = str(job["param"]).encode()
    _fill_cont_job(&j, job, pname)
    if ss_cont_job_check(&j, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    dbl = cascade["branches"]
    sws = cascade["switches"]
    nd, ns = len(dbl), len(sws)
    keep = []
    memset(&c, 0, sizeof(c))
    b.points = NULL
    cmd = command_line.encode()
    emsg = message.encode()
    cdef ss_cont_branch *bs = <ss_cont_branch *>calloc(nd + 1, sizeof(ss_cont_branch))
    c.branch = <ss_cont_branch **>calloc(nd + 1, sizeof(ss_cont_branch *))
    c.parent = <long *>calloc(nd + 1, sizeof(long))
    c.parent_point = <size_t *>calloc(nd + 1, sizeof(size_t))
    c.depth = <int *>calloc(nd + 1, sizeof(int))
    c.from_switch = <size_t *>calloc(nd + 1, sizeof(size_t))
    c.switches = <ss_cont_switch *>calloc(ns + 1, sizeof(ss_cont_switch))
    try:
        if (bs == NULL or c.branch == NULL or c.parent == NULL or c.parent_point == NULL
                or c.depth == NULL or c.from_switch == NULL or c.switches == NULL):
            raise MemoryError()
        _fill_cont_branch(&b, branch, keep)
        c.count = nd + 1
        c.branch[0] = &b
        c.parent[0] = -1
        for i in range(nd):
            _fill_cont_branch(&bs[i + 1], dbl[i], keep)
            c.branch[i + 1] = &bs[i + 1]
            c.parent[i + 1] = int(cascade["parent"][i])
            c.parent_point[i + 1] = int(cascade["parent_point"][i])
            c.depth[i + 1] = int(cascade["depth"][i])
        c.n_switches = ns
        for i in range(ns):
            w = sws[i]
            c.switches[i].parent = int(w["parent"])
            c.switches[i].point = int(w["point"])
            c.switches[i].branch = int(w["branch"])
            c.switches[i].status = _STATUS_CODES.get(w["status"], SS_SUCCESS) \
                if w["status"] else SS_SUCCESS
            c.switches[i].skipped = 1 if w["skipped"] else 0
            t = str(w["message"]).encode()[:319]
            memcpy(c.switches[i].msg, <const char *>t, len(t))
            c.switches[i].msg[len(t)] = 0
            if not (0 <= w["parent"] <= nd) or not (
                    0 <= w["point"] < <long>c.branch[w["parent"]].n_points):
                raise ValueError(f"save: switch {i}: parent {w['parent']} point {w['point']} "
                                 "is not a special point of the cascade")
            if w["branch"] >= 1:
                if w["branch"] > nd:
                    raise ValueError(f"save: switch {i}: branch {w['branch']} unknown")
                c.from_switch[w["branch"]] = i
        for i in range(1, nd + 1):
            if not (0 <= c.parent[i] < i) or c.parent_point[i] >= c.branch[c.parent[i]].n_points:
                raise ValueError(f"save: doubled branch {i}: parent {c.parent[i]} point "
                                 f"{c.parent_point[i]} is not an earlier branch's point")
        out = _Out(path)
        out.check(ss_file_continuation_write(out.h, cmd, &j, &p, y0c, &b, emsg, cpu))
        out.check(ss_file_continuation_cascade_write(out.h, &j, &cc, &c))
        out.commit()
    finally:
        free(b.points)
        if bs != NULL:
            for i in range(1, nd + 1):
                free(bs[i].points)
        free(bs)
        free(c.branch)
        free(c.parent)
        free(c.parent_point)
        free(c.depth)
        free(c.from_switch)
        free(c.switches)


# ---- Lyapunov sweeps (ss_analysis.h) --------------------------------------

# the record's fields (for a file's arrays back into records: save())
LSW_FIELDS = {"index": SS_LSW_INDEX, "status": SS_LSW_STATUS, "cpu": SS_LSW_CPU,
              "kind": SS_LSW_KIND, "n_positive": SS_LSW_NPOS, "n_zero": SS_LSW_NZERO,
              "n_negative": SS_LSW_NNEG, "ky_dim": SS_LSW_KY, "mean_divergence": SS_LSW_DIV,
              "mean_divergence_stderr": SS_LSW_DIV_SE, "sum_rule_residual": SS_LSW_SUMRES,
              "max_log_spread": SS_LSW_SPREAD, "saturated": SS_LSW_SAT, "steps": SS_LSW_STEPS,
              "rhs_evals": SS_LSW_RHS, "attractor": SS_LSW_HOW, "t_averaged": SS_LSW_TAVG,
              "stopped_by_target": SS_LSW_STOP, "y_end": SS_LSW_YEND,
              "exponents": SS_LSW_EXP}


def lsw_record_len(size_t k):
    return SS_LYAP_SWEEP_RECORD_LEN(k)


cdef struct _lsw_out:
    ss_py_ctx *ctx
    double *records
    size_t rec_len
    ss_journal *journal    # NULL: none
    int append_failed      # errno of a failed append (the sweep then stops)
    unsigned char *todo    # the points not in the journal


cdef void _lsw_load(const double *rec, void *data) noexcept nogil:
    """A point read back from the journal (ss_journal_open_records' load)."""
    cdef _lsw_out *o = <_lsw_out *>data
    cdef size_t p = <size_t>rec[SS_LSW_INDEX]
    memcpy(o.records + p * o.rec_len, rec, o.rec_len * sizeof(double))
    o.todo[p] = 0
    o.ctx.done += 1


cdef int _lsw_done(const double *rec, const char *msg, void *data) noexcept nogil:
    """Each finished point, on the calling thread: its record by index (and
    into the journal when there is one)."""
    cdef _lsw_out *o = <_lsw_out *>data
    cdef size_t p = <size_t>rec[SS_LSW_INDEX]
    if o.journal != NULL and ss_journal_append_record(o.journal, rec) != 0:
        o.append_failed = errno if errno else EIO
        return 1
    memcpy(o.records + p * o.rec_len, rec, o.rec_len * sizeof(double))
    if rec[SS_LSW_STATUS] < 0:
        with gil:
            (<_Runner>(<object>o.ctx.runner)).failures.append(
                (int(p), ss_status_name(<int>rec[SS_LSW_STATUS]).decode(),
                 msg.decode("utf-8", "replace")))
    o.ctx.done += 1
    return _poll(o.ctx, 0)


cdef int _lsw_stop(void *data) noexcept nogil:
    return _poll((<_lsw_out *>data).ctx, 0) != 0


cdef int _fill_lsw(ss_lyap_sweep_spec *sp, params, dict job, str param1, values1, param2,
                   values2, y0, int threads, list keep) except -1:
    memset(sp, 0, sizeof(ss_lyap_sweep_spec))
    _fill_job(&sp.job, job)
    sp.job.spec.n_running = 1   # a map keeps no running estimates (as the command)
    _fill_params(&sp.base, params)
    names = param_names()
    cdef double[::1] mv
    for a, (name, vals) in enumerate(((param1, values1), (param2, values2))):
        if a == 1 and name is None:
            break
        if name not in names:
            raise ValueError(f"param{'' if a == 0 else '2'}: unknown parameter {name!r} "
                             f"(known: {' '.join(names)})")
        sp.param[a] = names.index(name)
        v = _np.ascontiguousarray(vals, dtype=float).ravel()
        if v.shape[0] == 0:
            raise ValueError(f"values{'' if a == 0 else '2'}: no values")
        keep.append(v)
        mv = v
        sp.values[a] = &mv[0]
        sp.n[a] = v.shape[0]
    sp.two = param2 is not None
    if not sp.two:
        sp.n[1] = 1
    _fill_state(sp.y0, y0, "y0")
    sp.threads = threads
    return 0


def lyapunov_sweep(params, dict job, str param1, values1, param2, values2, y0, int threads,
                   progress=None, journal=None, bint resume=False, ends=None):
    """ss_lyap_sweep_run: the job at every point; the records (by index),
    the file's arrays of them (ss_lyap_sweep_decode), the failures.  With
    journal (a path), each finished point appended to that sweep journal
    (ss_journal.h) and, with resume, the points it holds read back; its
    header is ss_lyap_sweep_journal_header over ends = (from, to, listed)
    per axis."""
    cdef ss_lyap_sweep_spec sp
    cdef char msg[MSGLEN]
    keep = []
    _fill_lsw(&sp, params, job, param1, values1, param2, values2, y0, threads, keep)
    if ss_lyap_sweep_check(&sp, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    cdef size_t k = sp.job.spec.k, npts = ss_lyap_sweep_points(&sp)
    cdef size_t rl = SS_LYAP_SWEEP_RECORD_LEN(k)
    records = _np.full((npts, rl), _np.nan)
    cdef double[:, ::1] rv = records
    cdef _Runner run = _Runner(progress)
    run.ctx.total = npts
    cdef _lsw_out o
    o.ctx = &run.ctx
    o.records = &rv[0, 0]
    o.rec_len = rl
    o.journal = NULL
    o.append_failed = 0
    todo = bytearray(b"\x01" * npts)
    cdef unsigned char[::1] todov = todo
    o.todo = &todov[0]
    cdef int st
    cdef double cpu0, cpu_run
    cdef char *header = NULL
    cdef double frm[2]
    cdef double to[2]
    cdef int listed[2]
    cdef size_t loaded = 0
    cdef bytes jpath
    if journal is not None:
        f_, t_, l_ = ends
        for a in range(2):
            frm[a] = f_[a] if a < len(f_) else NAN
            to[a] = t_[a] if a < len(t_) else NAN
            listed[a] = bool(l_[a]) if a < len(l_) else 0
        header = ss_lyap_sweep_journal_header(&sp, frm, to, listed)
        if header == NULL:
            raise MemoryError("journal: out of memory for its header")
        jpath = _os.fsencode(journal)
        o.journal = ss_journal_open_records(jpath, header, npts, rl, resume, _lsw_load, &o,
                                            msg, sizeof(msg))
        free(header)
        if o.journal == NULL:
            text = msg.decode("utf-8", "replace")
            raise (OSError if text.startswith("cannot ") else ValueError)(f"journal: {text}")
        loaded = ss_journal_loaded(o.journal)
    msg[0] = 0
    try:
        with nogil:
            cpu0 = ss_py_process_cpu()
            st = ss_lyap_sweep_run(&sp, o.todo, _lsw_done, _lsw_stop, &o, msg, sizeof(msg))
            cpu_run = ss_py_process_cpu() - cpu0
    except BaseException:
        ss_journal_close(o.journal, 0)
        raise
    ss_journal_close(o.journal, st == SS_SUCCESS and run.exc is None)
    if o.append_failed:
        raise OSError(o.append_failed, f"journal: cannot append to {journal}")
    if run.exc is not None or st == SS_STOPPED:
        run.raise_stop()
    if st != SS_SUCCESS:
        raise _error(st, msg)
    # failures of points read back from the journal (their messages are not kept)
    for p in range(npts):
        if not todo[p] and records[p, SS_LSW_STATUS] < 0:
            run.failures.append((p, ss_status_name(<int>records[p, SS_LSW_STATUS]).decode(),
                                 "(read back from the journal)"))
    out = _lsw_arrays(&sp, records)
    return {"records": records, "data": out, "failures": run.failures,
            "blocks": sp.job.spec.n_blocks, "cpu_this_run": cpu_run, "resumed": loaded}


cdef dict _lsw_arrays(const ss_lyap_sweep_spec *sp, records):
    """The file's datasets of the records, shaped (n1[, n2][, k or 8])."""
    cdef size_t k = sp.job.spec.k, npts = ss_lyap_sweep_points(sp)
    shape = (int(sp.n[0]),)
    if sp.two:
        shape = (int(sp.n[0]), int(sp.n[1]))
    d = {name: _np.empty(npts) for name in (
        "lambda_max", "lambda_max_stderr", "ky_dim", "mean_divergence",
        "mean_divergence_stderr", "sum_rule_residual", "max_log_spread", "cpu_seconds",
        "t_averaged")}
    for name in ("n_positive", "n_zero", "n_negative", "kind", "status", "saturated", "steps",
                 "attractor", "stopped_by_target"):
        d[name] = _np.empty(npts, dtype=_np.int64)
    for name in ("exponents", "stderr", "zero_band"):
        d[name] = _np.empty((npts, k))
    d["y_end"] = _np.empty((npts, SS_MODEL_DIM))
    rec = _np.ascontiguousarray(records, dtype=float)
    cdef double[:, ::1] rv = rec
    cdef ss_lyap_sweep_fields f
    memset(&f, 0, sizeof(f))   # a field this code does not know stays NULL: not wanted
    cdef double[::1] a0 = d["lambda_max"]
    cdef double[::1] a1 = d["lambda_max_stderr"]
    cdef double[::1] a2 = d["ky_dim"]
    cdef double[::1] a3 = d["mean_divergence"]
    cdef double[::1] a4 = d["mean_divergence_stderr"]
    cdef double[::1] a5 = d["sum_rule_residual"]
    cdef double[::1] a6 = d["max_log_spread"]
    cdef double[::1] a7 = d["cpu_seconds"]
    cdef double[::1] a8 = d["t_averaged"]
    cdef long[::1] l0 = d["n_positive"]
    cdef long[::1] l1 = d["n_zero"]
    cdef long[::1] l2 = d["n_negative"]
    cdef long[::1] l3 = d["kind"]
    cdef long[::1] l4 = d["status"]
    cdef long[::1] l5 = d["saturated"]
    cdef long[::1] l6 = d["steps"]
    cdef long[::1] l7 = d["attractor"]
    cdef long[::1] l8 = d["stopped_by_target"]
    cdef double[:, ::1] e0 = d["exponents"]
    cdef double[:, ::1] e1 = d["stderr"]
    cdef double[:, ::1] e2 = d["zero_band"]
    cdef double[:, ::1] ye = d["y_end"]
    f.lambda_max, f.lambda_max_stderr, f.ky_dim = &a0[0], &a1[0], &a2[0]
    f.mean_divergence, f.mean_divergence_stderr = &a3[0], &a4[0]
    f.sum_rule_residual, f.max_log_spread, f.cpu_seconds = &a5[0], &a6[0], &a7[0]
    f.n_positive, f.n_zero, f.n_negative, f.kind = &l0[0], &l1[0], &l2[0], &l3[0]
    f.status, f.saturated, f.steps, f.attractor = &l4[0], &l5[0], &l6[0], &l7[0]
    f.t_averaged, f.stopped_by_target = &a8[0], &l8[0]
    f.exponents, f.std_error, f.zero_band, f.y_end = &e0[0, 0], &e1[0, 0], &e2[0, 0], &ye[0, 0]
    ss_lyap_sweep_decode(k, npts, &rv[0, 0], &f)
    for name in list(d):
        tail = d[name].shape[1:]
        d[name] = d[name].reshape(shape + tail)
    return d


def save_lyapunov_sweep(path, params, dict job, str param1, values1, param2, values2, y0,
                        int threads, frm, to, records, str failures, str command_line):
    cdef ss_lyap_sweep_spec sp
    cdef char msg[MSGLEN]
    keep = []
    _fill_lsw(&sp, params, job, param1, values1, param2, values2, y0, threads, keep)
    if ss_lyap_sweep_check(&sp, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    cdef size_t k = sp.job.spec.k, npts = ss_lyap_sweep_points(&sp)
    rec = _c_doubles(records, npts * SS_LYAP_SWEEP_RECORD_LEN(k), "records")
    cdef double[::1] rv = rec
    cdef double f2[2]
    cdef double t2[2]
    f2[0], t2[0] = frm[0], to[0]
    f2[1] = t2[1] = NAN
    if sp.two:
        f2[1], t2[1] = frm[1], to[1]
    cmd, bfail = command_line.encode(), failures.encode()
    out = _Out(path)
    out.check(ss_file_lyapunov_sweep_write(out.h, cmd, &sp, f2, t2, &rv[0], bfail, threads, 1))
    out.commit()


# ---- basins of attraction (ss_basins.h) ------------------------------------

def basins_record_len():
    return SS_BASINS_RECORD_LEN(SS_MODEL_DIM)


# a start's record's fields (ss_basins.h, SS_BR_*): "fp" is the first of the
# fingerprint's min, max, mean and then y_end, dim each
BAS_FIELDS = {"index": SS_BR_INDEX, "status": SS_BR_STATUS, "kind": SS_BR_KIND, "k": SS_BR_K,
              "t_settle": SS_BR_T_SETTLE, "t_end": SS_BR_T_END, "crossings": SS_BR_CROSSINGS,
              "period": SS_BR_PERIOD, "cpu": SS_BR_CPU, "x": SS_BR_X, "y": SS_BR_Y,
              "steps": SS_BR_STEPS, "fp": SS_BR_FP}


def basins_spec_default():
    """SS_BASINS_SPEC_INIT's settings."""
    cdef ss_basins_spec sp
    ss_basins_spec_default(&sp)
    return {"t_max": sp.t_max, "max_period": sp.max_period, "tol": sp.tol,
            "confirm": sp.confirm, "match_tol": sp.match_tol, "t_check": sp.t_check,
            "seed": sp.seed}


cdef int _bas_progress(size_t done, size_t total, void *data) noexcept nogil:
    """Each finished start, on the calling thread."""
    cdef ss_py_ctx *c = <ss_py_ctx *>data
    c.done = done
    return _poll(c, 0)


cdef int _bas_stop(void *data) noexcept nogil:
    return _poll(<ss_py_ctx *>data, 0) != 0


cdef int _fill_basins(ss_basins_spec *sp, ss_params *p, ss_system *sys, double *base,
                      dict s) except -1:
    """The library's spec from the package's settings (its checks are
    ss_basins_check's); sys and base are the caller's, alive as long as sp."""
    ss_basins_spec_default(sp)
    _fill_params(p, s["params"])
    sp.type = _method(s["method"])
    sys[0] = ss_model_system_for(sp.type, p)   # the limit's for nonsmooth-dopri5
    sp.sys = sys
    _fill_config(&sp.cfg, s["cfg"])
    _fill_state(base, s["y0"], "y0")
    sp.base = base
    sp.axis[0] = _component(s["x"])
    sp.axis[1] = _component(s["y"])
    sp.lo[0], sp.hi[0] = s["x_range"]
    sp.lo[1], sp.hi[1] = s["y_range"]
    sp.n[0], sp.n[1] = s["nx"], s["ny"]
    sp.random = s["random"]
    sp.seed = s["seed"]
    sp.component = _component(s["var"])
    sp.direction = _direction(s["direction"])
    sp.t_max = s["max_time"]
    sp.max_period = s["max_period"]
    sp.tol = s["tol"]
    sp.confirm = s["confirm"]
    sp.match_tol = s["match_tol"]
    sp.t_check = s["check_time"]
    sp.threads = s["threads"]
    return 0


def basins(dict s, progress=None):
    """ss_basins_compute then ss_basins_classify: every start's record (by
    index) and the result's arrays."""
    cdef ss_basins_spec sp
    cdef ss_params p
    cdef ss_system sys
    cdef double base[8]
    cdef char msg[MSGLEN]
    _fill_basins(&sp, &p, &sys, base, s)
    if ss_basins_check(&sp, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    cdef size_t N = ss_basins_starts(&sp), rl = SS_BASINS_RECORD_LEN(SS_MODEL_DIM)
    records = _np.full((N, rl), _np.nan)
    cdef double[:, ::1] rv = records
    cdef _Runner run = _Runner(progress)
    run.ctx.total = N
    sp.progress = _bas_progress
    sp.stop = _bas_stop
    sp.progress_data = &run.ctx
    cdef int st
    cdef double cpu0, cpu_run
    msg[0] = 0
    with nogil:
        cpu0 = ss_py_process_cpu()
        st = ss_basins_compute(&sp, &rv[0, 0], msg, sizeof(msg))
        cpu_run = ss_py_process_cpu() - cpu0
    if run.exc is not None or st == SS_STOPPED:
        run.raise_stop()
    if st != SS_SUCCESS:
        raise _error(st, msg)
    out = _bas_arrays(&sp, records, s["fit_from"])
    out["records"] = records
    out["cpu_this_run"] = cpu_run
    return out


cdef dict _bas_arrays(const ss_basins_spec *sp, records, double t_fit):
    """The result of the records (ss_basins_classify) as numpy arrays shaped
    (nx, ny) (random: (n, 1)), the attractors and the transient statistics."""
    cdef char msg[MSGLEN]
    cdef ss_basins_result *r = NULL
    rec = _np.ascontiguousarray(records, dtype=float)
    cdef double[:, ::1] rv = rec
    cdef int st = ss_basins_classify(sp, &rv[0, 0], &r, msg, sizeof(msg))
    if st != SS_SUCCESS:
        raise _error(st, msg)
    cdef size_t N = r.n_starts, i, a, n = r.dim
    cdef ss_transient_stats ts
    cdef size_t used = 0
    cdef ss_basin_attractor *at
    surv_t, surv_s = _np.empty(max(N, 1)), _np.empty(max(N, 1))
    cdef double[::1] tvm = surv_t
    cdef double[::1] svm = surv_s
    try:
        shape = (int(r.n[0]), int(r.n[1]))
        d = {}
        for name in ("x", "y", "t_settle", "t_end", "period", "cpu_seconds"):
            d[name] = _np.empty(N)
        for name in ("label", "kind", "status", "crossings_per_period", "crossings", "steps"):
            d[name] = _np.empty(N, dtype=_np.int64)
        for i in range(N):
            d["x"][i], d["y"][i] = r.x[i], r.y[i]
            d["t_settle"][i], d["t_end"][i] = r.t_settle[i], r.t_end[i]
            d["period"][i], d["cpu_seconds"][i] = r.period[i], r.cpu[i]
            d["label"][i], d["kind"][i], d["status"][i] = r.label[i], r.kind[i], r.status[i]
            d["crossings_per_period"][i], d["crossings"][i] = r.k[i], r.crossings[i]
            d["steps"][i] = r.steps[i]
        d["y_end"] = _mat(r.y_end, N, n).reshape(shape + (int(n),))
        for name in list(d):
            if name != "y_end":
                d[name] = d[name].reshape(shape)
        attractors = []
        for a in range(r.n_attractors):
            at = &r.attractors[a]
            attractors.append({
                "label": int(a), "kind": ss_settle_kind_name(at.kind).decode(),
                "crossings_per_period": at.k, "period": at.period,
                "point": _vec(at.point, n), "min": _vec(at.min, n), "max": _vec(at.max, n),
                "mean": _vec(at.mean, n), "first": int(at.first), "count": int(at.count)})
        trans = None
        if ss_basins_transients(sp, r, t_fit, &ts, &tvm[0], &svm[0], &used) == SS_SUCCESS:
            trans = {"n": ts.n, "n_settled": ts.n_settled, "n_censored": ts.n_censored,
                     "t_censor": ts.t_censor, "t_fit": ts.t_fit, "mean": ts.mean,
                     "mean_stderr": ts.mean_se, "median": ts.median, "rate": ts.rate,
                     "rate_stderr": ts.rate_se, "mle_mean": ts.mle_mean,
                     "mle_mean_stderr": ts.mle_mean_se, "n_tail": ts.n_tail,
                     "n_events": ts.n_events, "ks": ts.ks, "ks_sqrt_n": ts.ks_n,
                     "lengths": surv_t[:used].copy(), "survival": surv_s[:used].copy()}
        return {"data": d, "attractors": attractors, "transients": trans,
                "n_unsettled": r.n_unsettled, "n_failed": r.n_failed}
    finally:
        ss_basins_result_free(r)


def save_basins(path, dict s, records, str failures, str command_line):
    cdef ss_basins_spec sp
    cdef ss_params p
    cdef ss_system sys
    cdef double base[8]
    cdef char msg[MSGLEN]
    cdef ss_basins_result *r = NULL
    _fill_basins(&sp, &p, &sys, base, s)
    if ss_basins_check(&sp, msg, sizeof(msg)) != SS_SUCCESS:
        raise ValueError(msg.decode())
    cdef size_t N = ss_basins_starts(&sp)
    rec = _c_doubles(records, N * SS_BASINS_RECORD_LEN(SS_MODEL_DIM), "records")
    cdef double[::1] rv = rec
    cdef int st = ss_basins_classify(&sp, &rv[0], &r, msg, sizeof(msg))
    if st != SS_SUCCESS:
        raise _error(st, msg)
    cmd, bfail = command_line.encode(), failures.encode()
    try:
        out = _Out(path)
        out.check(ss_file_basins_write(out.h, cmd, &p, &sp, r, s["fit_from"], bfail,
                                       s["threads"], s.get("ranks", 1)))
        out.commit()
    finally:
        ss_basins_result_free(r)
