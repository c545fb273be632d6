"""The analyses, each as its ``stickslip`` command runs it: the same library
calls with the same defaults (the library's: ss_analysis.h)."""

from __future__ import annotations

import os
import warnings
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._model import PARAMETERS, STATE, Model, _model, _state
from ._progress import ProgressArg, _Reporter
from ._results import (Attractor, Basins, Bifurcation, Continuation, FixedPoint, Lyapunov,
                       LyapunovSweep, Section, SpecialPoint, Trajectory)

SolverError = _core.SolverError

# The library's defaults (ss_analysis.h, ss_stepper.h), read once.
_CFG = _core.config_default()
_TRAJ = _core.integrator_default("trajectory")
_SEC = _core.integrator_default("section")
_BIF = _core.integrator_default("bifurcation")
_LYAP = _core.lyap_job_default()
_SECTION = _core.SECTION_DEFAULTS
_SWEEP = _core.SWEEP_DEFAULTS
_TRAJ_GRID = _core.TRAJECTORY_DEFAULTS
PAPER_H: float = _core.PAPER_H


def methods(tangent: bool = False) -> list:
    """The integrators the analyses take, from the library's registry.

    Parameters
    ----------
    tangent : bool, optional
        Also the ``NAME-dense`` variants `lyapunov` takes (a type whose
        tangent-system type is another, e.g. ``cvode-dense``: CVODE's dense
        solver on the tangent system instead of the block solver).

    Returns
    -------
    list of dict
        One per method: ``name``, ``summary``, ``cost`` (a step's), ``order``,
        ``tangent`` (the type that integrates its tangent system), ``flags``
        (``'adaptive'``, ``'stiff'``, ``'events'``, ...).
    """
    out = [m for m in _core.methods() if "tangent_only" not in m["flags"]]
    if tangent:
        for m in list(out):
            if m["tangent"] != m["name"]:
                out.append(dict(m, name=m["name"] + "-dense", tangent=m["name"],
                                summary=f"{m['name']} with its own dense solver on the "
                                        f"tangent system"))
    return out


def _int(name: str, value: Any, lo: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            value = int(value)
        else:
            raise TypeError(f"{name}: expected a whole number, got {value!r}")
    value = int(value)
    if lo is not None and value < lo:
        raise ValueError(f"{name}: expected a whole number >= {lo}, got {value}")
    return value


def _float(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name}: expected a real number, got {value!r}")
    return float(value)


def _choice(name: str, value: Any, choices: Sequence[str]) -> str:
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name}: expected {' or '.join(repr(c) for c in choices)}, got "
                         f"{value!r}")
    return value


def _integrator(analysis: Tuple[str, float, float], method: Optional[str], rtol: float,
                atol: float, h: Optional[float], jacobian: str, max_steps: int,
                paper_method: bool) -> Dict[str, Any]:
    """The integrator as the commands' common options resolve it
    (common_validate): the analysis' default method unless given, the
    paper's (rk4, h = 0.001 unless h is given) with paper_method."""
    if method is not None and not isinstance(method, str):
        raise TypeError(f"method: expected a method's name, got {method!r}")
    if paper_method and method is not None:
        raise ValueError("paper_method and method: the paper's method is rk4; give one of them")
    cfg = dict(_CFG)
    cfg.update(rtol=_float("rtol", rtol), atol=_float("atol", atol),
               jacobian=_choice("jacobian", jacobian, ("analytic", "fd")),
               max_steps=_int("max_steps", max_steps, 1))
    if h is not None:
        cfg["h"] = _float("h", h)
    if paper_method:
        method = "rk4"
        if h is None:
            cfg["h"] = PAPER_H
    cfg["method"] = analysis[0] if method is None else method
    cfg["paper_method"] = bool(paper_method)
    return cfg


_INTEGRATOR_DOC = """    method : str, optional
        The integrator (`methods` lists them), default {method!r}: {why}.
    rtol, atol : float, optional
        Tolerances of the adaptive methods (defaults {rtol:g}, {atol:g}, also
        for another `method`, as the command's).
    h : float, optional
        rk4's step, the first trial step of the adaptive ones (default
        0.001, the paper's).
    jacobian : {{'analytic', 'fd'}}, optional
        The Jacobian of the implicit methods (cvode, rodas4, arkode-esdirk).
    max_steps : int, optional
        Adaptive steps allowed per advance (default 1e7).
    paper_method : bool, optional
        The paper's own method instead of the default: rk4 with h = 0.001
        (an explicit `h` is kept; with `method`: ValueError).
    progress : None, True or callable, optional
        None (the default): nothing.  True: a bar on stderr (a terminal or a
        notebook).  A callable: called with a `Progress` at most 20 times a
        second, and once at the end; an exception it raises stops the run
        and propagates."""


def _doc(template: str, **kw: Any) -> str:
    return template.replace("{INTEGRATOR}", _INTEGRATOR_DOC.format(**kw))


def _section_warning(var: str, direction: str, max_time: float, skip: int, keep: int,
                     found: int, kept: int) -> None:
    warnings.warn(f"only {found} crossings of {var} = 0 ({direction}) by max_time {max_time:g}, "
                  f"fewer than skip + keep = {skip + keep} (a fixed point, or a motion that "
                  f"does not cross the section?); the result holds the {kept} kept, status = "
                  f"'short'", RuntimeWarning, stacklevel=3)


# ---- trajectory -------------------------------------------------------------

def trajectory(model: Optional[Model] = None, *, y0: Optional[Sequence[float]] = None,
               t_out_start: float = 0.0, t_end: float = _TRAJ_GRID["t_end"],
               dt_out: float = _TRAJ_GRID["dt_out"], method: Optional[str] = None,
               rtol: float = _TRAJ[1], atol: float = _TRAJ[2], h: Optional[float] = None,
               jacobian: str = "analytic", max_steps: int = _CFG["max_steps"],
               paper_method: bool = False, progress: ProgressArg = None) -> Trajectory:
    m = _model(model)
    y = _state(y0)
    cfg = _integrator(_TRAJ, method, rtol, atol, h, jacobian, max_steps, paper_method)
    grid = {"t0": 0.0, "t_out_start": _float("t_out_start", t_out_start),
            "t_end": _float("t_end", t_end), "dt_out": _float("dt_out", dt_out)}
    rep = _Reporter(progress, "trajectory", "tau", "integration")
    out = _core.trajectory(m.values, y, cfg["method"], cfg, grid["t0"], grid["t_out_start"],
                           grid["t_end"], grid["dt_out"], progress=rep.engine)
    rep.finish(grid["t_end"])
    settings = dict(cfg, **grid, y0=y)
    return Trajectory(t=out["t"], y=out["y"], normal_force=out["normal_force"],
                      friction=out["friction"], model=m, settings=settings, stats=out["stats"],
                      cpu_seconds=out["cpu_seconds"])


trajectory.__doc__ = _doc("""Integrate eq. (7) and sample the state on a uniform grid.

    From `y0` at tau = 0 the state is integrated silently to `t_out_start`,
    then sampled every `dt_out` up to `t_end` (included when on the grid):
    what ``stickslip trajectory`` computes, with the same defaults.

    Parameters
    ----------
    model : Model, optional
        The model (default: the paper's parameters, V0 = 0.015).
    y0 : array_like, shape (8,), optional
        The initial state (X1, Y1, phi, X2, V1, Z1, omega, V2); default zero,
        as the paper.
    t_out_start : float, optional
        The first output time, >= 0 (default 0).
    t_end : float, optional
        The last output time, > t_out_start (default 1000).
    dt_out : float, optional
        The output interval, > 0 (default 0.01).
{INTEGRATOR}

    Returns
    -------
    Trajectory
        ``t`` (n,), ``y`` (n, 8) with named columns (``traj['V1']``),
        ``normal_force``, ``friction``, the model and the settings.

    Raises
    ------
    ValueError
        A setting the library refuses, with its message (``"trajectory:
        dt_out = 0 must be a finite number > 0"``).
    SolverError
        The integrator failed; it carries the time and state of the last
        accepted step and the library's reason.
    KeyboardInterrupt
        Ctrl-C: the run stops within a fraction of a second, nothing is kept.

    See Also
    --------
    section, Model.rhs

    Notes
    -----
    The GIL is released during the integration.  The default method is the
    cheapest measured at least as accurate as the paper's RK4 h = 0.001 on
    both of the paper's trajectory scenes (docs/integrators.md).

    Examples
    --------
    >>> import stickslip
    >>> traj = stickslip.trajectory(stickslip.Model(v0=0.015), t_end=100)
    >>> traj.y.shape, traj.columns[4]
    ((10001, 8), 'V1')
    """, method=_TRAJ[0], rtol=_TRAJ[1], atol=_TRAJ[2],
    why="the cheapest measured at least as accurate as the paper's RK4 on a trajectory")


# ---- section ----------------------------------------------------------------

def section(model: Optional[Model] = None, *, y0: Optional[Sequence[float]] = None,
            var: str = _SECTION["var"], direction: str = _SECTION["direction"],
            skip: int = _SECTION["skip"], keep: int = _SECTION["keep"],
            max_time: float = _SECTION["max_time"], method: Optional[str] = None,
            rtol: float = _SEC[1], atol: float = _SEC[2], h: Optional[float] = None,
            jacobian: str = "analytic", max_steps: int = _CFG["max_steps"],
            paper_method: bool = False, progress: ProgressArg = None) -> Section:
    m = _model(model)
    y = _state(y0)
    cfg = _integrator(_SEC, method, rtol, atol, h, jacobian, max_steps, paper_method)
    sec = {"var": _choice("var", var, STATE),
           "direction": _choice("direction", direction, ("rising", "falling", "either")),
           "skip": _int("skip", skip), "keep": _int("keep", keep),
           "max_time": _float("max_time", max_time)}
    rep = _Reporter(progress, "section", "crossings", "crossings")
    out = _core.section(m.values, y, cfg["method"], cfg, sec["var"], sec["direction"],
                        sec["skip"], sec["keep"], sec["max_time"], progress=rep.engine)
    rep.finish(sec["skip"] + sec["keep"])
    if out["status"] == "short":
        _section_warning(sec["var"], sec["direction"], sec["max_time"], sec["skip"],
                         sec["keep"], out["found"], out["kept"])
    return Section(t=out["t"], y=out["y"], found=out["found"], kept=out["kept"],
                   t_reached=out["t_reached"], status=out["status"], y_end=out["y_end"],
                   model=m, settings=dict(cfg, **sec, y0=y), stats=out["stats"],
                   cpu_seconds=out["cpu_seconds"])


_SECTION_DOC = """    var : str, optional
        The state variable whose zero is the section (default 'V1', as the
        paper's Fig. 5).
    direction : {'rising', 'falling', 'either'}, optional
        The direction of the crossings (default 'rising').
    skip : int, optional
        Crossings dropped first, >= 0 (default 1000, the paper's).
    keep : int, optional
        Crossings kept, >= 1 (default 150, the paper's).
    max_time : float, optional
        Stop at this time if fewer crossings came, > 0 (default 1e5; the
        result then says ``status = 'short'``)."""

section.__doc__ = _doc("""A Poincare section of eq. (7): the crossings of `var` = 0.

    From `y0` at tau = 0 every crossing of ``var = 0`` in `direction` is
    located exactly (event location on the integrator's own solution); the
    first `skip` are dropped and the next `keep` returned, each with its
    time and full state: what ``stickslip section`` computes.

    Parameters
    ----------
    model : Model, optional
        The model (default: the paper's parameters, V0 = 0.015).
    y0 : array_like, shape (8,), optional
        The initial state; default zero, as the paper.
""" + _SECTION_DOC + """
{INTEGRATOR}

    Returns
    -------
    Section
        ``t`` (kept,), ``y`` (kept, 8) with named columns, ``found``,
        ``status``, the model and the settings.

    Raises
    ------
    ValueError
        A setting the library refuses, with its message.
    SolverError
        The integrator failed (time, state and reason attached).
    KeyboardInterrupt
        Ctrl-C: the run stops within a fraction of a second.

    Warns
    -----
    RuntimeWarning
        Fewer than skip + keep crossings by `max_time` (``status ==
        'short'``).

    See Also
    --------
    bifurcation : the same section over values of a parameter.

    Examples
    --------
    >>> import stickslip
    >>> sec = stickslip.section(stickslip.Model(v0=0.015), skip=100, keep=20)
    >>> sec.y.shape, sec.status
    ((20, 8), 'complete')
    """, method=_SEC[0], rtol=_SEC[1], atol=_SEC[2],
    why="the cheapest measured at least as accurate as the paper's RK4 on a section")


# ---- bifurcation ------------------------------------------------------------

def bifurcation(model: Optional[Model] = None, *, param: str = "v0",
                values: Optional[Sequence[float]] = None,
                span: Optional[Tuple[float, float]] = None, n: Optional[int] = None,
                start: str = "zero", threads: Optional[int] = None,
                y0: Optional[Sequence[float]] = None, var: str = _SECTION["var"],
                direction: str = _SECTION["direction"], skip: int = _SECTION["skip"],
                keep: int = _SECTION["keep"], max_time: float = _SECTION["max_time"],
                method: Optional[str] = None, rtol: float = _BIF[1], atol: float = _BIF[2],
                h: Optional[float] = None, jacobian: str = "analytic",
                max_steps: int = _CFG["max_steps"], paper_method: bool = False,
                progress: ProgressArg = None,
                journal: Optional[Union[str, os.PathLike]] = None,
                resume: bool = False) -> Bifurcation:
    m = _model(model)
    y = _state(y0)
    cfg = _integrator(_BIF, method, rtol, atol, h, jacobian, max_steps, paper_method)
    if not isinstance(param, str) or param not in PARAMETERS:
        raise ValueError(f"param: unknown parameter {param!r} (known: {' '.join(PARAMETERS)})")
    v, how, ends = _axis(param, values, span, n)
    sec = {"var": _choice("var", var, STATE),
           "direction": _choice("direction", direction, ("rising", "falling", "either")),
           "skip": _int("skip", skip), "keep": _int("keep", keep),
           "max_time": _float("max_time", max_time)}
    start = _choice("start", start, ("zero", "continue"))
    if start == "continue" and threads is not None and threads != 1:
        raise ValueError(f"start='continue' and threads={threads}: the chain is sequential, one "
                         "value after the other, on one thread; drop threads")
    nthreads = _core.default_threads() if threads is None else _int("threads", threads, 1)
    if nthreads > 1024:
        raise ValueError("threads: at most 1024 threads")
    if resume and journal is None:
        raise ValueError("resume: it needs journal=PATH (the journal to resume)")
    if journal is not None and not isinstance(journal, (str, bytes, os.PathLike)):
        raise TypeError(f"journal: expected a path, got {journal!r}")
    rep = _Reporter(progress, "bifurcation", "values", "values")
    # the journal header's ends: the range's, or the list's (as the CLI's axis)
    lo_hi = (min(ends), max(ends)) if ends is not None else (float(np.min(v)), float(np.max(v)))
    out = _core.bifurcation(m.values, param, v, cfg["method"], cfg, sec["var"], sec["direction"],
                            sec["skip"], sec["keep"], sec["max_time"], start, y, nthreads,
                            progress=rep.engine, journal=journal, resume=bool(resume),
                            ends=lo_hi)
    rep.finish(len(v))
    if out["failures"]:
        what = "; ".join(f"{param} = {val!r}: {msg}" for _, val, _, msg in out["failures"][:3])
        warnings.warn(f"bifurcation: the solver failed at {len(out['failures'])} of {len(v)} "
                      f"values ({what}{'; ...' if len(out['failures']) > 3 else ''}); their "
                      f"status is < 0", RuntimeWarning, stacklevel=2)
    settings = dict(cfg, **sec, param=param, span=ends, direction_of_values=how, start=start,
                    threads=out["threads"], ranks=1, cpu_seconds_this_run=out["cpu_this_run"],
                    y0=y)
    if journal is not None:
        settings["resumed"] = out["resumed"]
    return Bifurcation(param=param, values=out["values"], t=out["t"], y=out["y"],
                       found=out["found"], kept=out["kept"], status=out["status"],
                       t_reached=out["t_reached"], y_end=out["y_end"],
                       cpu_seconds=out["cpu_seconds"], model=m, settings=settings,
                       failures=out["failures"])


def _axis(param: str, values, span, n):
    """The values of a sweep as the commands' axis makes them (sweep_cli.c):
    a list as given, or n values over span (ss_sweep_values); with the
    order's name and the span (None for a list)."""
    if values is not None:
        if span is not None or n is not None:
            raise ValueError("values and span/n: give the values either as a list (values) or "
                             "as a range (span, n), not both")
        try:
            v = np.array(values, dtype=float).ravel()
        except (TypeError, ValueError):
            raise TypeError(f"values: expected real numbers, got {values!r}") from None
        if v.size == 0:
            raise ValueError("values: no values")
        for i, x in enumerate(v):
            try:
                _core.check_param(param, float(x))
            except (ValueError, KeyError) as e:
                raise ValueError(f"values[{i}]: {e.args[0]}") from None
        return v, "as listed", None
    if span is None:
        if param != "v0":
            raise ValueError(f"param {param!r}: give its range with span=(from, to) and n, or "
                             "values (the default range is V0's)")
        span = (_SWEEP["from"], _SWEEP["to"])
    try:
        a, b = (_float("span", s) for s in span)
    except (TypeError, ValueError):
        raise TypeError(f"span: expected (from, to), got {span!r}") from None
    count = _SWEEP["n"] if n is None else _int("n", n, 1)
    if count == 1 and a != b:
        raise ValueError(f"n: 1 value needs span[0] = span[1], got {span!r}")
    if count > 1 and a == b:
        raise ValueError(f"n: {count} values need span[0] != span[1] (both {a:g}); span[1] < "
                         "span[0] runs downwards")
    for end in (a, b):
        try:
            _core.check_param(param, end)
        except (ValueError, KeyError) as e:
            raise ValueError(f"span: {e.args[0]}") from None
    how = "single" if count == 1 else "descending" if b < a else "ascending"
    return _core.sweep_values(a, b, count), how, (a, b)


bifurcation.__doc__ = _doc("""A bifurcation diagram: a Poincare section per value of a parameter.

    For each value of `param` (V0 for the paper's Fig. 5) a section from
    `y0` (or, with ``start='continue'``, from the last state of the
    previous value): the first `skip` crossings dropped, the next `keep`
    kept.  Values are shared out to `threads` worker threads of the
    library's pool; the results do not depend on their number (each value
    is bitwise the same whichever thread computes it).  What ``stickslip
    bifurcation`` computes, with the same defaults.

    Parameters
    ----------
    model : Model, optional
        Every parameter but the swept one (default: the paper's).
    param : str, optional
        The swept parameter (default 'v0'); any of `PARAMETERS`.
    values : array_like, optional
        The values, in this order (instead of `span` and `n`).
    span : (float, float), optional
        The range (from, to), ends included; to < from runs downwards
        (default (0.001, 0.05) for v0: every V0 of the paper's Table 1;
        required for any other parameter).
    n : int, optional
        The number of values over `span` (default 400, the paper's).
    start : {'zero', 'continue'}, optional
        'zero' (default): every value from `y0`, as the paper; 'continue':
        each from the previous value's last state (sequential: hysteresis
        runs up and down `span`).
    threads : int, optional
        Worker threads (default: the CPUs this process may use).
    y0 : array_like, shape (8,), optional
        The initial state (default zero).
    journal : path, optional
        The sweep journal to append each finished value to (Notes).
    resume : bool, optional
        Read the values `journal` holds back instead of computing them.
""" + _SECTION_DOC + """
{INTEGRATOR}

    Returns
    -------
    Bifurcation
        ``values`` (n,), ``t`` (n, keep), ``y`` (n, keep, 8) (NaN where a
        value had fewer crossings), ``found``, ``kept``, ``status``,
        ``failures``, the model and the settings.

    Raises
    ------
    ValueError
        A setting or value the library refuses, with its message.
    KeyboardInterrupt
        Ctrl-C: every worker stops within its next poll; nothing is kept
        (but in the journal, with `journal`).
    OSError
        The journal cannot be created, read or appended to.

    Warns
    -----
    RuntimeWarning
        The solver failed at some values (their status < 0; `failures`).

    Notes
    -----
    ``journal=PATH`` appends each finished value to the sweep journal
    PATH (ss_journal.h: the file ``stickslip bifurcation -o OUT.h5``
    keeps as ``OUT.h5.partial``), removed when the sweep completes; with
    ``resume=True`` an existing journal's values are read back and only the
    others computed (a missing one is started).  Its header is the
    library's (ss_sweep_journal_header), so a journal of the command with
    the same settings resumes here and one of other settings is refused
    (ValueError naming the first line that differs), and the other way
    round.  ``settings['resumed']``: the values read back.

    Examples
    --------
    >>> import stickslip
    >>> b = stickslip.bifurcation(span=(0.01, 0.04), n=4, skip=100, keep=10)
    >>> b.y.shape
    (4, 10, 8)
    """, method=_BIF[0], rtol=_BIF[1], atol=_BIF[2],
    why="as `section`'s")


# ---- Lyapunov spectra and attractors ---------------------------------------

def _job(method, rtol, atol, h, jacobian, max_steps, paper_method, t_transient, t_total,
         dt_ortho, ortho, exponents, last, precision, blocks, running, z, tangent, attractor,
         orbit_rtol, max_period, quiet_time, window_given=("t_total", "t_transient")
         ) -> Dict[str, Any]:
    """The lyapunov command's job, resolved as cmd_lyapunov.c does: the
    library's defaults, the given settings, then the paper's method (which
    keeps the window's ends named in window_given)."""
    if method is not None and not isinstance(method, str):
        raise TypeError(f"method: expected a method's name, got {method!r}")
    if paper_method and (method is not None or attractor is not None):
        raise ValueError(f"paper_method and {'method' if method is not None else 'attractor'}: "
                         "the paper's method is rk4 with the time average; give one of them")
    job = dict(_LYAP)
    job.update(rtol=_float("rtol", rtol), atol=_float("atol", atol),
               jacobian=_choice("jacobian", jacobian, ("analytic", "fd")),
               max_steps=_int("max_steps", max_steps, 1), t_transient=_float("t_transient",
                                                                            t_transient),
               t_total=_float("t_total", t_total), ortho=_choice("ortho", ortho,
                                                                ("cgs", "mgs", "householder")),
               exponents=_int("exponents", exponents, 1),
               precision=_choice("precision", precision, ("double", "single")),
               running=_int("running", running, 1), z=_float("z", z),
               tangent=_choice("tangent", tangent, ("structured", "dense")),
               orbit_rtol=_float("orbit_rtol", orbit_rtol),
               max_period=_int("max_period", max_period, 1),
               quiet_time=_float("quiet_time", quiet_time))
    if job["exponents"] > len(STATE):
        raise ValueError(f"exponents: expected a whole number in 1..{len(STATE)}, got "
                         f"{job['exponents']}")
    if job["running"] > 1_000_000:
        raise ValueError(f"running: expected a whole number in 1..1e6, got {job['running']}")
    if method is not None:
        job["method"] = method
    if h is not None:
        job["h"] = _float("h", h)
    if dt_ortho is not None:
        job["dt_ortho"] = _float("dt_ortho", dt_ortho)
    if last is not None:
        job["last"] = _choice("last", last, ("trace", "qr"))
    if blocks is not None:
        job["blocks"] = _int("blocks", blocks, 2)
    if attractor is not None:
        job["attractor"] = _choice("attractor", attractor, ("auto", "off"))
    if paper_method:
        keep = [k for k, v in (("h", h), ("dt_ortho", dt_ortho), ("last", last)) if v is not None]
        # lyapunov's window defaults are the paper's (1e5 after 1e4): they
        # stand, given or not; a sweep's (5e3 after 5e3) only when given
        keep += list(window_given)
        job = _core.lyap_job_paper(job, keep)
        if h is None:
            job["h"] = PAPER_H
    if last is None and job["exponents"] != len(STATE):   # the default trace needs all 8
        job["last"] = "qr"
    job["paper_method"] = bool(paper_method)
    return job


def _attractor_result(o: Dict[str, Any], m: Model, settings: Dict[str, Any],
                      cpu: float) -> Attractor:
    mult = None
    if o["multipliers_re"] is not None:
        mult = o["multipliers_re"] + 1j * o["multipliers_im"]
    found = o["kind"] != "none"
    return Attractor(kind=o["kind"], exponents=o["exponents"] if found else None,
                     stderr=o["stderr"], zero_band=o["zero_band"], multipliers=mult,
                     period=o["period"], crossings=o["crossings"], orbit_point=o["orbit_point"],
                     classification=o["classification"],
                     kaplan_yorke_dimension=o["kaplan_yorke_dimension"],
                     n_positive=o["n_positive"], n_zero=o["n_zero"], n_negative=o["n_negative"],
                     mean_divergence=o["mean_divergence"], model=m, settings=settings,
                     t_found=o["t_found"], distance=o["distance"],
                     distance_later=o["distance_later"], residual=o["residual"],
                     iterations=o["iterations"], candidates=o["candidates"],
                     qr_repetitions=o["qr_repetitions"], last_from_trace=o["last_from_trace"],
                     unresolved=o["unresolved"], resolution=o["resolution"],
                     gave_up=o["gave_up"], t_end=o["t_end"], y_end=o["y_end"],
                     stats=o["stats"], cpu_seconds=cpu)


def lyapunov(model: Optional[Model] = None, *, y0: Optional[Sequence[float]] = None,
             t_transient: float = _LYAP["t_transient"], t_total: float = _LYAP["t_total"],
             dt_ortho: Optional[float] = None, ortho: str = _LYAP["ortho"],
             exponents: int = _LYAP["exponents"], last: Optional[str] = None,
             precision: str = "double", blocks: Optional[int] = None,
             running: int = _LYAP["running"], z: float = _LYAP["z"],
             tangent: str = "structured", attractor: Optional[str] = None,
             orbit_rtol: float = _LYAP["orbit_rtol"], max_period: int = _LYAP["max_period"],
             quiet_time: float = _LYAP["quiet_time"], method: Optional[str] = None,
             rtol: float = _LYAP["rtol"], atol: float = _LYAP["atol"],
             h: Optional[float] = None, jacobian: str = "analytic",
             max_steps: int = _LYAP["max_steps"], paper_method: bool = False,
             target_stderr: Optional[float] = None, target_exponents: Optional[int] = None,
             target_min_time: Optional[float] = None,
             progress: ProgressArg = None) -> Lyapunov:
    m = _model(model)
    y = _state(y0)
    job = _job(method, rtol, atol, h, jacobian, max_steps, paper_method, t_transient, t_total,
               dt_ortho, ortho, exponents, last, precision, blocks, running, z, tangent,
               attractor, orbit_rtol, max_period, quiet_time)
    _target(job, target_stderr, target_exponents, target_min_time)
    rep = _Reporter(progress, "lyapunov", "tau", "time average")
    out = _core.lyapunov(m.values, y, job, progress=rep.engine)
    rep.finish()
    settings = dict(job, blocks=out["blocks"], y0=y)
    cpu = out["cpu_search"] + out["cpu_average"]
    search = None
    if out["orbit"] is not None:
        search = _attractor_result(out["orbit"], m, settings, out["cpu_search"])
    if out["average"] is None:   # the shortcut answered
        a = search
        return Lyapunov(source="periodic orbit" if a.kind == "periodic" else "fixed point",
                        exponents=a.exponents, stderr=a.stderr, zero_band=a.zero_band,
                        classification=a.classification,
                        kaplan_yorke_dimension=a.kaplan_yorke_dimension,
                        n_positive=a.n_positive, n_zero=a.n_zero, n_negative=a.n_negative,
                        mean_divergence=a.mean_divergence, model=m, settings=settings,
                        sum_rule_residual=0.0, attractor=a, search=a,
                        last_from_trace=float("nan"), y_end=a.y_end, stats=a.stats,
                        cpu_seconds=cpu)
    r = out["average"]
    return Lyapunov(source="time average", exponents=r["exponents"], stderr=r["stderr"],
                    zero_band=r["zero_band"], classification=r["classification"],
                    kaplan_yorke_dimension=r["kaplan_yorke_dimension"],
                    n_positive=r["n_positive"], n_zero=r["n_zero"], n_negative=r["n_negative"],
                    mean_divergence=r["mean_divergence"], model=m, settings=settings,
                    sum_rule_residual=r["sum_rule_residual"], attractor=None, search=search,
                    running_t=r["running_t"], running=r["running"],
                    block_means=r["block_means"], block_edges=r["block_edges"],
                    second_half=r["second_half"],
                    mean_divergence_stderr=r["mean_divergence_stderr"],
                    last_from_trace=r["last_from_trace"],
                    last_from_trace_stderr=r["last_from_trace_stderr"],
                    max_log_spread=r["max_log_spread"], saturated=r["saturated"],
                    t_start=r["t_start"], t_end=r["t_end"], intervals=r["intervals"],
                    y_end=r["y_end"], stats=r["stats"], transient_stats=r["transient_stats"],
                    target_reached=r["target_reached"], cpu_seconds=cpu)


def _target(job: Dict[str, Any], target_stderr, target_exponents, target_min_time) -> None:
    """The stopping rule into job, as `lyapunov --target-stderr S
    --target-exponents J --target-min-time T` (ss_lyap_spec.target_*; the
    library checks the values against the window and the exponents)."""
    if target_stderr is None:
        for name, v in (("target_exponents", target_exponents),
                        ("target_min_time", target_min_time)):
            if v is not None:
                raise ValueError(f"{name}: it belongs to target_stderr, which is not given")
        return
    s = _float("target_stderr", target_stderr)
    if not (s > 0 and np.isfinite(s)):
        raise ValueError(f"target_stderr: expected a finite number > 0, got {s!r}")
    job["target_stderr"] = s
    if target_exponents is not None:
        job["target_exponents"] = _int("target_exponents", target_exponents, 1)
    if target_min_time is not None:
        job["target_min_time"] = _float("target_min_time", target_min_time)


lyapunov.__doc__ = _doc("""The Lyapunov spectrum of eq. (7), with error bars.

    As ``stickslip lyapunov`` computes it, with its defaults: first the
    attractor shortcut (``attractor='auto'``): a stable fixed point or
    periodic orbit reached from `y0` within ``t_transient + t_total``, whose
    exact exponents (the Jacobian's eigenvalues, the Floquet multipliers)
    are the answer, with error bars from a rerun 100x looser; where none is
    found (chaotic motion), the time average by re-orthonormalised tangent
    vectors (Benettin et al. 1980; the paper's Table 1) with batch-means
    standard errors, the sum rule, the Kaplan-Yorke dimension and a
    classification.

    Parameters
    ----------
    model : Model, optional
        The model (default: the paper's parameters, V0 = 0.015).
    y0 : array_like, shape (8,), optional
        The initial state (default zero, as the paper).
    t_transient : float, optional
        Time integrated before the tangent vectors start, >= 0 (default 1e4).
    t_total : float, optional
        The averaging time T, a whole multiple of `dt_ortho` (default 1e5).
    dt_ortho : float, optional
        The re-orthonormalisation interval (default 10; 0.5 with
        `paper_method`).
    ortho : {'cgs', 'mgs', 'householder'}, optional
        Classical Gram-Schmidt (default, the paper's), modified, Householder.
    exponents : int, optional
        The k leading exponents, 1..8 (default 8).
    last : {'trace', 'qr'}, optional
        lambda_8 from the sum rule with 7 vectors ('trace', the default with
        8 exponents) or from the 8th vector ('qr': the paper's; the default
        with fewer exponents and with `paper_method`).
    precision : {'double', 'single'}, optional
        'single' stores the tangent vectors in float at each
        re-orthonormalisation: an emulation of a single-precision program.
    blocks : int, optional
        Batches for the standard errors (default 32, or T / dt_ortho when
        fewer).
    running : int, optional
        Running estimates kept (the history), 1..1e6 (default 1000).
    z : float, optional
        The error-bar multiplier of the classification (default 3).
    tangent : {'structured', 'dense'}, optional
        The model's 15-term J v (default) or the generic dense product.
    attractor : {'auto', 'off'}, optional
        The attractor shortcut (default 'auto'; 'off' with `paper_method`).
    orbit_rtol : float, optional
        rtol of the orbit's maps (rk8pd), in [1e-14, 1e-6] (default 1e-11).
    max_period : int, optional
        The longest cycle sought, in crossings, 1..1000 (default 400).
    quiet_time : float, optional
        The search gives up when no near-return came for this long after
        the transient, >= 0, 0 = never (default 5000).
    target_stderr : float, optional
        The stopping rule (``lyapunov --target-stderr``): the time average
        ends at the first check at which the standard error of each of the
        `target_exponents` leading exponents is <= target_stderr (natural
        log per unit of tau) and `target_min_time` of the window is done,
        else at `t_total`; ``target_reached`` says which.  Default: none,
        the whole window.
    target_exponents : int, optional
        The exponents held to the target, lambda_1..lambda_J (default: all
        from the QR; only with `target_stderr`).
    target_min_time : float, optional
        No stop before this much of the window, >= 0 and below `t_total`
        (default 1e4; only with `target_stderr`).
{INTEGRATOR}

    Returns
    -------
    Lyapunov
        ``exponents`` and ``stderr`` (k,), ``zero_band``, ``classification``,
        ``kaplan_yorke_dimension``, ``mean_divergence`` and
        ``sum_rule_residual``, ``source`` ('time average', 'periodic orbit',
        'fixed point'), ``attractor`` (the `Attractor` when the shortcut
        answered), the history ``running_t``/``running`` (time average), the
        model and the settings.

    Raises
    ------
    ValueError
        A setting the library refuses, with its message (``"lyapunov:
        t_total = 15 must be a whole multiple of dt_ortho = 10 ..."``).
    SolverError
        An integrator failed (time, state and reason attached).
    KeyboardInterrupt
        Ctrl-C: the run stops within a fraction of a second.

    See Also
    --------
    attractor : the shortcut alone.
    fixed_point : an equilibrium and its eigenvalues.

    Notes
    -----
    Exponents are natural logarithms per unit of tau; the paper's Table 1
    prints them divided by ln 2 (`Lyapunov.exponents_log2`).  The time
    average's standard error is that of batch means (B = `blocks` batches
    of whole intervals); a non-chaotic orbit's O(1/T) bias is covered by
    the zero band (z standard errors + the change from the window's second
    half).

    References
    ----------
    .. [1] G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, Meccanica
       15 (1980) 9-20.
    .. [2] D. Grzelczyk, J. Awrejcewicz, G. Kudra, "Dynamics of mechanical
       sliding system with dry friction", Table 1.

    Examples
    --------
    >>> import stickslip
    >>> r = stickslip.lyapunov(stickslip.Model(v0=0.015))
    >>> r.source, r.classification
    ('periodic orbit', 'periodic')
    """, method=_LYAP["method"], rtol=_LYAP["rtol"], atol=_LYAP["atol"],
    why="CVODE (BDF) with a block linear solver on the tangent system; rk4 is the paper's")


def attractor(model: Optional[Model] = None, *, y0: Optional[Sequence[float]] = None,
              t_transient: float = _LYAP["t_transient"], t_total: float = _LYAP["t_total"],
              orbit_rtol: float = _LYAP["orbit_rtol"], max_period: int = _LYAP["max_period"],
              quiet_time: float = _LYAP["quiet_time"], z: float = _LYAP["z"],
              tangent: str = "structured", rtol: float = _LYAP["rtol"],
              atol: float = _LYAP["atol"], h: Optional[float] = None,
              max_steps: int = _LYAP["max_steps"], progress: ProgressArg = None) -> Attractor:
    m = _model(model)
    y = _state(y0)
    job = _job(None, rtol, atol, h, "analytic", max_steps, False, t_transient, t_total, None,
               "cgs", len(STATE), None, "double", None, _LYAP["running"], z, tangent, "auto",
               orbit_rtol, max_period, quiet_time)
    rep = _Reporter(progress, "attractor", "tau", "attractor search")
    out = _core.lyapunov(m.values, y, job, search_only=True, progress=rep.engine)
    rep.finish()
    settings = {k: job[k] for k in ("t_transient", "t_total", "orbit_rtol", "max_period",
                                    "quiet_time", "z", "tangent", "rtol", "atol", "h",
                                    "max_steps", "h_max", "jacobian")}
    settings.update(method="dopri5-exp", maps_method="rk8pd", blocks=out["blocks"], y0=y,
                    attractor="auto")
    return _attractor_result(out["orbit"], m, settings, out["cpu_search"])


attractor.__doc__ = """The attractor found directly: a stable fixed point or periodic orbit.

    The shortcut of `lyapunov` alone (ss_orbit.h): from `y0` the state is
    integrated (dopri5-exp at `rtol`, `atol`) with the section V1 = 0 rising for
    at most ``t_transient + t_total``; near-returns are candidates, and a
    candidate is the answer when a stable fixed point lies at it, or when
    Newton's method on the return map (the maps by rk8pd at `orbit_rtol`)
    converges to a cycle whose multipliers but the trivial one are inside
    the unit circle and which the trajectory is converging on.  Its exact
    exponents (the Floquet exponents ln|mu_i| / T, or the eigenvalues' real
    parts) come with error bars from a rerun 100x looser.  What ``stickslip
    lyapunov`` reports when it finds one.

    Parameters
    ----------
    model : Model, optional
        The model (default: the paper's parameters, V0 = 0.015).
    y0 : array_like, shape (8,), optional
        The initial state (default zero).
    t_transient, t_total : float, optional
        The search runs for at most their sum (defaults 1e4, 1e5, as
        `lyapunov`'s); `quiet_time` counts from t_transient on.
    orbit_rtol : float, optional
        rtol of the return maps (rk8pd; atol 1e-2 of it), in [1e-14, 1e-6]
        (default 1e-11).
    max_period : int, optional
        The longest cycle sought, in crossings, 1..1000 (default 400).
    quiet_time : float, optional
        Give up when no near-return came for this long after the transient,
        >= 0, 0 = never (default 5000).
    z : float, optional
        The error-bar multiplier of the classification (default 3).
    tangent : {'structured', 'dense'}, optional
        The model's fused J v (default) or the dense product.
    rtol, atol, h, max_steps : optional
        The search trajectory's integrator settings (dopri5-exp; defaults as
        `lyapunov`'s: 1e-8, 1e-10, 0.001, 1e7).
    progress : None, True or callable, optional
        As `lyapunov`'s.

    Returns
    -------
    Attractor
        ``kind`` ('periodic', 'fixed point' or 'none'), ``exponents``,
        ``stderr``, ``multipliers`` (complex), ``period``, ``crossings``,
        ``orbit_point``, the classification, the search's record.

    Raises
    ------
    ValueError
        A setting the library refuses, with its message.
    SolverError
        An integrator failed (time, state and reason attached).
    KeyboardInterrupt
        Ctrl-C: the search stops within a fraction of a second.

    See Also
    --------
    lyapunov : the shortcut, else the time average.

    Examples
    --------
    >>> import stickslip
    >>> a = stickslip.attractor(stickslip.Model(v0=0.015))
    >>> a.kind, a.crossings
    ('periodic', 5)
    """


# ---- fixed points -----------------------------------------------------------

_FP = _core.fp_config_default()


def fixed_point(model: Optional[Model] = None, *, y0: Optional[Sequence[float]] = None,
                tol: float = _FP["tol"], max_iter: int = _FP["max_iter"],
                model_kind: str = "smooth") -> FixedPoint:
    """An equilibrium of eq. (7) and the Jacobian's eigenvalues there.

    Powell's hybrid method (GSL's hybridsj with the analytic Jacobian) from
    the guess `y0`, converged when sum_i |f_i(y)| < `tol`; then the
    eigenvalues of the Jacobian at the root, by decreasing real part: at a
    stable fixed point their real parts are the Lyapunov exponents.  What
    ``stickslip fixed-point`` computes; ``model_kind="nonsmooth"`` is its
    ``--model nonsmooth``: the equilibrium of the limit eps -> 0, the root of
    its slip mode's field (slip+ for V0 > 0; free when that root has no
    contact) and that mode's eigenvalues (docs/nonsmooth.md; `model`'s eps
    is not used).

    Parameters
    ----------
    model : Model, optional
        The model (default: the paper's parameters, V0 = 0.015).
    y0 : array_like, shape (8,), optional
        The starting guess (default zero).
    tol : float, optional
        The residual accepted, > 0 (default 1e-14).
    max_iter : int, optional
        Iterations allowed, >= 1 (default 1000).
    model_kind : {'smooth', 'nonsmooth'}, optional
        Eqs. (8)-(9) (default) or their limit eps -> 0 (``--model``).

    Returns
    -------
    FixedPoint
        ``y`` (8,) (by name: ``fp['X1']``), ``eigenvalues`` (complex, 8),
        ``residual``, ``iterations``, ``normal_force``, ``stable``; ``mode``
        the limit's mode (``'slip+'``, ``'slip-'``, ``'free'``; None for the
        smooth model).

    Raises
    ------
    ValueError
        A setting the library refuses.
    SolverError
        No root near the guess, or not within max_iter (the last iterate in
        ``y``).

    Examples
    --------
    >>> import stickslip
    >>> fp = stickslip.fixed_point(stickslip.Model(v0=0.05))
    >>> fp.stable
    True
    """
    m = _model(model)
    y = _state(y0)
    tol = _float("tol", tol)
    if not tol > 0:
        raise ValueError(f"tol: expected a number > 0, got {tol!r}")
    max_iter = _int("max_iter", max_iter, 1)
    if model_kind not in ("smooth", "nonsmooth"):
        raise ValueError(f"model_kind: expected 'smooth' or 'nonsmooth', got {model_kind!r}")
    ns = model_kind == "nonsmooth"
    out = (_core.fixed_point_nonsmooth if ns else _core.fixed_point)(m.values, y, tol, max_iter)
    settings = {"y0": y, "tol": tol, "max_iter": max_iter}
    if ns:
        settings["model_kind"] = "nonsmooth"
    return FixedPoint(y=out["y"], eigenvalues=out["eigenvalues_re"] + 1j * out["eigenvalues_im"],
                      residual=out["residual"], iterations=out["iterations"],
                      normal_force=out["normal_force"], model=m, settings=settings,
                      mode=out.get("mode"))


# ---- continuation -------------------------------------------------------------

_CONT_EQ = _core.cont_job_default("equilibria")
_CONT_PO = _core.cont_job_default("periodic")
_BRANCHES = {"equilibrium": "equilibria", "orbit": "periodic"}


def _branch_result(out: Dict[str, Any], m: Model, settings: Dict[str, Any]) -> Continuation:
    """The engine's continuation dict as a Continuation."""
    b = out["branch"]
    pts = b["points"]
    points = [SpecialPoint(type=pts["names"][i], value=float(pts["p"][i]), x=pts["x"][i],
                           period=float(pts["period"][i]),
                           eigenvalue=complex(pts["ev_re"][i], pts["ev_im"][i]),
                           after=int(pts["after"][i]), bracket=float(pts["bracket"][i]),
                           changes=int(pts["changes"][i])) for i in range(len(pts["p"]))]
    found = None
    if out.get("found") is not None:
        # the search ran at the branch's first value of the parameter
        found = _attractor_result(out["found"], m.replace(**{settings["param"]: settings["from"]}),
                                  {}, float("nan"))
    return Continuation(branch=b["kind"], param=settings["param"], values=b["p"], x=b["x"],
                        period=b["period"], eigenvalues=b["ev_re"] + 1j * b["ev_im"],
                        n_unstable=b["n_unstable"], iterations=b["iterations"], ds=b["ds"],
                        points=points, end=b["end"], model=m, settings=settings,
                        end_status=int(b["end_status_code"]), end_message=out["message"],
                        crossings=int(b["crossings"]), segments=int(b.get("segments", 1)),
                        found=found, stats=b["stats"],
                        cpu_seconds=out["cpu_seconds"])


def _cascade_config(cascade, max_crossings, max_branches, switch_pd, kind):
    """continuation()'s cascade arguments checked: the engine's dict, or None
    (no cascade)."""
    if isinstance(cascade, (bool, np.bool_)) or not isinstance(cascade, (int, np.integer)):
        raise ValueError(f"cascade: expected an int 0..16 (0: no cascade), got {cascade!r}")
    if not 0 <= int(cascade) <= 16:
        raise ValueError(f"cascade: expected 0..16 levels of doubling, got {cascade}")
    if int(cascade) == 0:
        return None
    if switch_pd:
        raise ValueError("switch_pd and cascade: give one (cascade=1 switches at every period "
                         "doubling of the branch, switch_pd at its first)")
    if kind != "periodic":
        raise ValueError("cascade: applies to branch='orbit' only (equilibria have no period "
                         "doubling)")
    return {"depth": int(cascade),
            "max_crossings": _int("cascade_max_crossings", max_crossings, 2),
            "max_branches": _int("cascade_max_branches", max_branches, 1)}


def _attach_cascade(r: Continuation, c: Dict[str, Any], m: Model,
                    settings: Dict[str, Any]) -> None:
    """The engine's cascade dict onto r: r.cascade_branches (Continuation
    each, with parent, parent_point, depth), r.cascade_switches,
    r.cascade_settings; r.doubled and r.doubled_from the first doubled
    branch (what --switch-pd files hold as /continuation_doubled)."""
    dbl = []
    for i, b in enumerate(c["branches"]):
        d = _branch_result({"branch": b, "message": c["messages"][i],
                            "cpu_seconds": float("nan")}, m, settings)
        d.parent, d.parent_point, d.depth = (int(c["parent"][i]), int(c["parent_point"][i]),
                                             int(c["depth"][i]))
        dbl.append(d)
        if d.end == "failure":
            warnings.warn(f"continuation: doubled branch {i + 1} ended in a failure after "
                          f"{len(d.values)} points, at {settings['param']} = "
                          f"{d.values[-1]:.10g}: {d.end_message}", RuntimeWarning,
                          stacklevel=3)
    for w in c["switches"]:
        if w["branch"] < 0 and not w["skipped"]:
            warnings.warn(f"continuation: cascade: the doubling at special point {w['point']} "
                          f"of branch {w['parent']}: {w['message']} ({w['status']})",
                          RuntimeWarning, stacklevel=3)
    r.cascade_branches = dbl
    r.cascade_switches = [dict(w) for w in c["switches"]]
    r.cascade_settings = dict(c["config"])
    if dbl:
        r.doubled, r.doubled_from = dbl[0], dbl[0].parent_point


def continuation(model: Optional[Model] = None, *, branch: str = "equilibrium",
                 param: str = "v0", span: Optional[Tuple[float, float]] = None,
                 start: Any = None, y0: Optional[Sequence[float]] = None,
                 crossings: Optional[int] = None,
                 search_time: float = _CONT_PO["search_time"],
                 search_crossings: int = _CONT_PO["search_crossings"],
                 ds: Optional[float] = None, ds_min: float = _CONT_EQ["ds_min"],
                 ds_max: Optional[float] = None, max_points: int = _CONT_EQ["max_points"],
                 newton_tol: Optional[float] = None, max_newton: int = _CONT_EQ["max_newton"],
                 locate_tol: float = _CONT_EQ["locate_tol"],
                 fd_step: float = _CONT_EQ["fd_step"],
                 max_period_time: Optional[float] = None,
                 stop_at_instability: bool = False,
                 max_halvings: int = _CONT_EQ["max_halvings"],
                 segments: int = 1,
                 switch_pd: bool = False, cascade: int = 0,
                 cascade_max_crossings: int = 1024, cascade_max_branches: int = 64,
                 orbit_rtol: float = _CONT_PO["orbit_rtol"], rtol: float = _CONT_PO["rtol"],
                 atol: float = _CONT_PO["atol"], max_steps: int = _CONT_PO["max_steps"],
                 method: Optional[str] = None,
                 progress: ProgressArg = None) -> Continuation:
    kind = _BRANCHES.get(branch) if isinstance(branch, str) else None
    if kind is None:
        raise ValueError(f"branch: expected 'equilibrium' or 'orbit', got {branch!r}")
    if not isinstance(param, str) or param not in PARAMETERS:
        raise ValueError(f"param: unknown parameter {param!r} (known: {' '.join(PARAMETERS)})")
    # the start: a word, or a result whose point (and model) it takes
    start_result = None
    if isinstance(start, (FixedPoint, Attractor)):
        start_result = start
        if model is None:
            model = start.model
        if y0 is not None:
            raise ValueError("y0: the start is a result, whose point is the start; give one")
        if isinstance(start, FixedPoint):
            if kind != "equilibria":
                raise ValueError("start: a FixedPoint starts an equilibrium branch, not "
                                 "branch='orbit'")
            y0 = start.y
        else:
            if not start.found:
                raise ValueError("start: the Attractor found nothing (kind 'none')")
            want = "periodic" if kind == "periodic" else "fixed point"
            if start.kind != want:
                raise ValueError(f"start: the Attractor is a {start.kind}, not "
                                 f"{'a periodic orbit' if kind == 'periodic' else 'a fixed point'}"
                                 f": try branch={'equilibrium' if kind == 'periodic' else 'orbit'!r}")
            y0 = start.orbit_point
            if kind == "periodic":
                if crossings is not None and crossings != start.crossings:
                    raise ValueError(f"crossings: the Attractor's orbit has {start.crossings}")
                crossings = start.crossings
        how = "y0"
    elif start is None:
        how = "search" if kind == "periodic" else "y0"
    elif start in ("search", "y0"):
        how = start
    else:
        raise ValueError(f"start: expected 'search', 'y0', a FixedPoint or an Attractor, got "
                         f"{start!r}")
    # the model: the smooth one (method None), or the limit eps -> 0 by its own
    # integrator, as lyapunov/bifurcation name it; a start result of the limit
    # (method nonsmooth-dopri5, or a file with model_kind nonsmooth) implies it
    if method is None and start_result is not None and (
            start_result.settings.get("method") == "nonsmooth-dopri5"
            or (getattr(start_result, "attrs", None) or {}).get("model_kind") == "nonsmooth"):
        method = "nonsmooth-dopri5"
    if method not in (None, "nonsmooth-dopri5"):
        raise ValueError(f"method: expected None (the smooth model: the return maps are rk8pd) "
                         f"or 'nonsmooth-dopri5' (the limit eps -> 0), got {method!r}")
    limit = method == "nonsmooth-dopri5"
    m = _model(model)
    y = _state(y0)
    job = dict(_CONT_PO if kind == "periodic" else _CONT_EQ)
    job["model"] = "nonsmooth" if limit else "smooth"
    if span is None:
        if start_result is not None:
            frm = float(getattr(m, param))
            if param != "v0":
                raise ValueError(f"span: give (from, to) for param {param!r} (only v0 has a "
                                 "default end)")
            span = (frm, job["to"])
        elif param == "v0":
            span = (job["from"], job["to"])
        else:
            raise ValueError(f"span: give (from, to) for param {param!r} (only v0 has a "
                             "default range)")
    if not isinstance(span, (tuple, list)) or len(span) != 2:
        raise ValueError(f"span: expected (from, to), got {span!r}")
    frm, to = _float("span[0]", span[0]), _float("span[1]", span[1])
    if start_result is not None and frm != float(getattr(m, param)):
        raise ValueError(f"span: the start is a result at {param} = "
                         f"{float(getattr(m, param))!r}: span[0] must be that value, got {frm!r}")
    if crossings is not None and not (kind == "periodic" and (how == "y0")):
        raise ValueError("crossings: applies to branch='orbit' with start='y0' only")
    job.update(param=param, start=how, **{"from": frm, "to": to},
               search_time=_float("search_time", search_time),
               search_crossings=_int("search_crossings", search_crossings, 1),
               ds_min=_float("ds_min", ds_min), max_points=_int("max_points", max_points, 2),
               max_newton=_int("max_newton", max_newton, 1),
               max_halvings=_int("max_halvings", max_halvings, 0),
               segments=_int("segments", segments, 1),
               locate_tol=_float("locate_tol", locate_tol), fd_step=_float("fd_step", fd_step),
               orbit_rtol=_float("orbit_rtol", orbit_rtol), rtol=_float("rtol", rtol),
               atol=_float("atol", atol), max_steps=_int("max_steps", max_steps, 1))
    if crossings is not None:
        job["crossings"] = _int("crossings", crossings, 1)
    if ds is not None:
        job["ds"] = _float("ds", ds)
    if ds_max is not None:
        job["ds_max"] = _float("ds_max", ds_max)
    # the corrector's default for orbits follows the maps' noise (1e3 orbit_rtol)
    job["newton_tol"] = _float("newton_tol", newton_tol) if newton_tol is not None else \
        (1e3 * job["orbit_rtol"] if kind == "periodic" else _CONT_EQ["newton_tol"])
    if max_period_time is not None:
        job["max_period_time"] = _float("max_period_time", max_period_time)
    if not isinstance(stop_at_instability, (bool, np.bool_)):
        raise ValueError(f"stop_at_instability: expected True or False, got "
                         f"{stop_at_instability!r}")
    job["stop_at_instability"] = bool(stop_at_instability)
    if not isinstance(switch_pd, (bool, np.bool_)):
        raise ValueError(f"switch_pd: expected True or False, got {switch_pd!r}")
    if switch_pd and kind != "periodic":
        raise ValueError("switch_pd: applies to branch='orbit' only (equilibria have no period "
                         "doubling)")
    cc = _cascade_config(cascade, cascade_max_crossings, cascade_max_branches, switch_pd, kind)
    rep = _Reporter(progress, "continuation", "points", "points")
    if cc is not None:
        out = _core.continuation_cascade(m.values, y, job, cc, progress=rep.engine)
    else:
        out = _core.continuation(m.values, y, job, progress=rep.engine,
                                 switch_pd=bool(switch_pd))
    rep.finish(float(len(out["branch"]["p"])))
    settings = dict(out["job"], y0=y)
    r = _branch_result(out, m, settings)
    if r.end == "failure":
        warnings.warn(f"continuation: the branch ended in a failure after {len(r.values)} "
                      f"points, at {param} = {r.values[-1]:.10g}: {r.end_message}",
                      RuntimeWarning, stacklevel=2)
    if cc is not None:
        _attach_cascade(r, out["cascade"], m, settings)
        return r
    if switch_pd:
        if out["doubled"] is not None:
            d = _branch_result({"branch": out["doubled"], "message": out["doubled_message"]
                                if out["doubled"]["end"] == "failure" else "",
                                "cpu_seconds": float("nan")}, m, settings)
            r.doubled, r.doubled_from = d, int(out["pd_point"])
            if d.end == "failure":
                warnings.warn(f"continuation: the doubled branch ended in a failure after "
                              f"{len(d.values)} points, at {param} = {d.values[-1]:.10g}: "
                              f"{d.end_message}", RuntimeWarning, stacklevel=2)
        elif out["doubled_status"] is not None:
            warnings.warn(f"continuation: switch_pd: {out['doubled_message']} "
                          f"({out['doubled_status']})", RuntimeWarning, stacklevel=2)
    return r


continuation.__doc__ = """A branch of equilibria or periodic orbits followed through a parameter.

    Pseudo-arclength continuation (ss_continue.h; Keller 1977, the scheme of
    AUTO and MatCont) of the equilibria (``branch='equilibrium'``) or of the
    periodic orbits (``'orbit'``: fixed points of the k-th return map to the
    section V1 = 0 rising) of eq. (7) in `param`, from ``span[0]`` towards
    ``span[1]``; at every point the Jacobian's eigenvalues or the Floquet
    multipliers (without the trivial one) and the number that are unstable;
    where that number changes, the special point is located on the branch
    and named (fold, Hopf, period doubling, Neimark-Sacker, branch point).
    What ``stickslip continue`` computes, by the same library call
    (ss_cont_job_run) with the same defaults: the same numbers.

    Parameters
    ----------
    model : Model, optional
        Every parameter but the continued one (default: the paper's, or the
        start result's model); the model's own value of `param` is not used.
    branch : {'equilibrium', 'orbit'}, optional
        What is continued (default 'equilibrium').
    param : str, optional
        The continued parameter (default 'v0').
    span : (float, float), optional
        (from, to): the first point's value and the branch's end (default
        (0.05, 0.001) for v0; with a result as `start`, its model's value
        to 0.001; required for another parameter).
    start : {'search', 'y0'}, FixedPoint or Attractor, optional
        The first point: the attractor reached from `y0` (a stable
        equilibrium or periodic orbit: 'search', the default for orbits),
        `y0` itself (the root finder's guess, or Newton's start on the
        return map with `crossings`: the default for equilibria), or a
        result's point (a `fixed_point`'s, an `attractor`'s with its
        crossings).
    y0 : array_like, shape (8,), optional
        The search's start or the guess (default zero).
    crossings : int, optional
        Orbits from ``start='y0'``: crossings a period, 1..1000 (default 1).
    search_time, search_crossings : optional
        The search's time (default 1e5) and longest cycle sought (400).
    ds, ds_min, ds_max : float, optional
        The first, smallest and largest arclength step in state and
        parameter together (defaults 1e-3, 1e-9, 1e-2; orbits 1e-4, 1e-9,
        1e-3).
    max_points : int, optional
        Points of the branch, >= 2 (default 1000).
    newton_tol, max_newton : optional
        The corrector's accepted step (default 1e-9; orbits 1e3 orbit_rtol,
        the maps' noise) and iterations (8).
    locate_tol : float, optional
        The arclength bracket of a located special point (default 1e-7):
        its parameter is within ``locate_tol + newton_tol`` of the
        crossing (plus, for orbits, the multipliers' integration error).
    fd_step : float, optional
        The central differences' step in the parameter (default 1e-6).
    max_period_time : float, optional
        Orbits: the branch ends when the period exceeds this time (tau;
        default never).
    switch_pd : bool, optional
        Orbits: at the branch's first period doubling, also continue the
        doubled branch (2k crossings, from the point along the critical
        eigenvector, the same settings): ``doubled``, ``doubled_from``
        (None when the branch has no period doubling; a RuntimeWarning when
        the doubled branch cannot start or ends in a failure).  Default
        False.
    segments : int, optional
        Orbits: multiple shooting on min(segments, k) segments of the k
        crossings, 1..1000 (default 1: single shooting on P^k; the CLI's
        ``--segments``).  For long or strongly unstable orbits.
    cascade : int, optional
        Orbits: 0 (default) no cascade; N (1..16): switch at every period
        doubling of the branch and, recursively, of the doubled branches,
        N levels deep (ss_cont_job_run_cascade, ``stickslip continue
        --cascade N``): ``branches`` lists them all (this one first; each
        doubled one has ``parent``, its index there, ``parent_point`` and
        ``depth``), ``cascade_switches`` every period doubling met (parent,
        point, branch or -1, status, skipped, message); ``doubled`` is the
        first doubled branch.  Not with `switch_pd`.
    cascade_max_crossings, cascade_max_branches : int, optional
        The cascade's bounds: no switch to a branch of more than this many
        crossings (default 1024); doubled branches at most (64).
        `max_period_time` bounds the doubled periods too.
    max_halvings : int, optional
        The branch ends in a failure when a failed try halves the step for
        the (max_halvings + 1)-th time since a step last converged at its
        first length, 0..1000; 0: no cap, `ds_min` alone (default 4).
    stop_at_instability : bool, optional
        End the branch at its first loss of stability (``end`` 'lost
        stability'): the special point is located and the first unstable
        point is the last; a branch that starts unstable runs on until it
        has been stable (default False: on past it, to the other ends).
    orbit_rtol : float, optional
        rtol of the return maps (rk8pd, atol 1e-2 of it), in [1e-14, 1e-6]
        (default 1e-11).
    rtol, atol, max_steps : optional
        The search's trajectory (rkck; defaults 1e-9, 1e-11, 1e7).
    method : {None, 'nonsmooth-dopri5'}, optional
        None (default): the smooth model of eqs. (8)-(9) at the model's eps.
        'nonsmooth-dopri5': the limit eps -> 0 (``continue --model
        nonsmooth``; docs/nonsmooth.md), as `lyapunov` and `bifurcation` name
        it: the search and the maps' state by the event-driven
        nonsmooth-dopri5, the maps' derivative through the saltation matrices
        (each mode's variational equations by rk8pd at `orbit_rtol`); a stick
        phase gives a multiplier 0; equilibria on the slip mode's field (a
        branch that leaves it ends, ``end`` 'left its mode').  A start result
        of the limit (an Attractor of ``lyapunov(method='nonsmooth-dopri5')``,
        a FixedPoint loaded from ``fixed-point --model nonsmooth``) implies it.
    progress : None, True or callable, optional
        Progress: the search ('attractor search', tau), then the points.

    Returns
    -------
    Continuation
        ``values``, ``x`` (8 columns, by name ``c['X1']``), ``period``,
        ``eigenvalues`` (complex; the multipliers of orbits), ``n_unstable``,
        ``stable``, ``points`` (the special points: ``type``, ``value``,
        ``eigenvalue``, ...), ``end`` and ``end_message``; ``save(path)``
        writes the command's file.

    Raises
    ------
    ValueError
        A setting the library refuses, with its message.
    SolverError
        No first point: the search found no attractor of the branch's kind,
        the root finder or Newton failed.
    KeyboardInterrupt
        Ctrl-C: the run stops within a fraction of a second; nothing is kept.

    Warns
    -----
    RuntimeWarning
        The corrector failed along the branch: the branch so far is
        returned, ``end`` is 'failure' and ``end_message`` says where and why
        (the command exits 3).

    Examples
    --------
    >>> import stickslip
    >>> c = stickslip.continuation(span=(0.05, 0.02))
    >>> [(p.type, round(p.value, 9)) for p in c.points]
    [('Hopf', 0.034959054)]
    """


# ---- Lyapunov sweeps ---------------------------------------------------------

_LSW_T = 5e3   # lyapunov-sweep's window: T = 5e3 after a transient of 5e3 (cmd_lyapunov_sweep.c)
_LSW_N, _LSW_N2 = 50, 10


def lyapunov_sweep(model: Optional[Model] = None, *, param: str = "v0",
                   values: Optional[Sequence[float]] = None,
                   span: Optional[Tuple[float, float]] = None, n: Optional[int] = None,
                   param2: Optional[str] = None, values2: Optional[Sequence[float]] = None,
                   span2: Optional[Tuple[float, float]] = None, n2: Optional[int] = None,
                   threads: Optional[int] = None, y0: Optional[Sequence[float]] = None,
                   t_transient: Optional[float] = None, t_total: Optional[float] = None,
                   dt_ortho: Optional[float] = None, ortho: str = _LYAP["ortho"],
                   exponents: int = _LYAP["exponents"], last: Optional[str] = None,
                   blocks: Optional[int] = None, z: float = _LYAP["z"],
                   tangent: str = "structured", attractor: Optional[str] = None,
                   orbit_rtol: float = _LYAP["orbit_rtol"],
                   max_period: int = _LYAP["max_period"],
                   quiet_time: float = _LYAP["quiet_time"], method: Optional[str] = None,
                   rtol: float = _LYAP["rtol"], atol: float = _LYAP["atol"],
                   h: Optional[float] = None, jacobian: str = "analytic",
                   max_steps: int = _LYAP["max_steps"], paper_method: bool = False,
                   progress: ProgressArg = None,
                   journal: Optional[Union[str, os.PathLike]] = None,
                   resume: bool = False) -> LyapunovSweep:
    m = _model(model)
    y = _state(y0)
    given = [w for w, v in (("t_transient", t_transient), ("t_total", t_total)) if v is not None]
    job = _job(method, rtol, atol, h, jacobian, max_steps, paper_method,
               _LSW_T if t_transient is None else t_transient,
               _LSW_T if t_total is None else t_total, dt_ortho, ortho, exponents, last,
               "double", blocks, 1, z, tangent, attractor, orbit_rtol, max_period, quiet_time,
               window_given=given)
    for name, p in (("param", param), ("param2", param2)):
        if p is not None and (not isinstance(p, str) or p not in PARAMETERS):
            raise ValueError(f"{name}: unknown parameter {p!r} (known: {' '.join(PARAMETERS)})")
    if param2 is None and (values2 is not None or span2 is not None or n2 is not None):
        raise ValueError("values2/span2/n2: they belong to param2, which is not given")
    if param2 is not None and param2 == param:
        raise ValueError(f"param2: expected another parameter than param, got {param2!r} twice")
    v1, how1, ends1 = _axis(param, values, span, _LSW_N if n is None and values is None
                            and span is None else n)
    axes = [(param, v1, ends1)]
    if param2 is not None:
        if values2 is None and span2 is None:
            raise ValueError(f"param2 {param2!r}: give its range with span2=(from, to) and n2, "
                             "or values2")
        v2, how2, ends2 = _axis(param2, values2, span2, _LSW_N2 if n2 is None and
                                values2 is None else n2)
        axes.append((param2, v2, ends2))
    nthreads = _core.default_threads() if threads is None else _int("threads", threads, 1)
    if nthreads > 1024:
        raise ValueError("threads: at most 1024")
    npts = len(v1) * (len(axes[1][1]) if len(axes) > 1 else 1)
    if resume and journal is None:
        raise ValueError("resume: it needs journal=PATH (the journal to resume)")
    if journal is not None and not isinstance(journal, (str, bytes, os.PathLike)):
        raise TypeError(f"journal: expected a path, got {journal!r}")
    # the ends as given: a range's (from, to), a list's first and last
    frm = tuple(e[0] if e is not None else float(v[0]) for _, v, e in axes)
    to = tuple(e[1] if e is not None else float(v[-1]) for _, v, e in axes)
    listed = tuple(e is None for _, _, e in axes)
    rep = _Reporter(progress, "lyapunov_sweep", "points", "points")
    out = _core.lyapunov_sweep(m.values, job, param, v1, param2,
                               axes[1][1] if len(axes) > 1 else None, y, nthreads,
                               progress=rep.engine, journal=journal, resume=bool(resume),
                               ends=(frm, to, listed))
    rep.finish(npts)
    if out["failures"]:
        what = "; ".join(msg for _, _, msg in out["failures"][:3])
        warnings.warn(f"lyapunov_sweep: {len(out['failures'])} of {npts} points failed ({what}"
                      f"{'; ...' if len(out['failures']) > 3 else ''}); their status is < 0",
                      RuntimeWarning, stacklevel=2)
    settings = dict(job, blocks=out["blocks"], y0=y, threads=nthreads, params=tuple(
        a[0] for a in axes), from_=frm, to=to, cpu_seconds_this_run=out["cpu_this_run"])
    if journal is not None:
        settings["resumed"] = out["resumed"]
    return LyapunovSweep(params=tuple(a[0] for a in axes), values=tuple(a[1] for a in axes),
                         data=out["data"], model=m, settings=settings,
                         failures=out["failures"], records=out["records"])


lyapunov_sweep.__doc__ = _doc("""Lyapunov spectra over a line or a grid of one or two parameters.

    At every point (values of `param`, and of `param2` for a 2-D map) the
    spectrum as `lyapunov` computes it from `y0` -- the attractor shortcut,
    else the time average -- over a map's shorter window (T = 5e3 after
    5e3, the command's); the points go to `threads` workers of the
    library's pool and the result does not depend on their number.  What
    ``stickslip lyapunov-sweep`` computes, with its defaults.

    Parameters
    ----------
    model : Model, optional
        Every parameter but the swept ones (default: the paper's).
    param : str, optional
        The first swept parameter (default 'v0').
    values, span, n : optional
        Its values: a list, or n values over span = (from, to) (default
        (0.001, 0.05) and 50 for v0; a range is required for another).
    param2 : str, optional
        A second parameter for a 2-D map (point (i, j) is (values[i],
        values2[j])).
    values2, span2, n2 : optional
        Its values (a list, or span2 with n2, default 10; required with
        param2).
    threads : int, optional
        Worker threads (default: the CPUs the process may use).
    y0 : array_like, shape (8,), optional
        Every point's initial state (default zero).
    t_transient, t_total : float, optional
        The window (defaults 5e3 and 5e3; 1e4 and 1e5 with `paper_method`).
    dt_ortho, ortho, exponents, last, blocks, z, tangent, attractor,
    orbit_rtol, max_period, quiet_time : optional
        As `lyapunov`'s (the command has no precision or running options).
    journal : path, optional
        The sweep journal to append each finished point to (Notes).
    resume : bool, optional
        Read the points `journal` holds back instead of computing them.
{INTEGRATOR}

    Returns
    -------
    LyapunovSweep
        ``params``, ``values``, and ``data``: the file's datasets by name
        (``lambda_max``, ``exponents``, ``kind``, ``status``, ``attractor``,
        ...), shape (n1[, n2][, k]); ``failures``, the model and the
        settings.

    Raises
    ------
    ValueError
        A setting or value the library refuses, with its message.
    KeyboardInterrupt
        Ctrl-C: every worker stops within its next poll; nothing is kept
        (but in the journal, with `journal`).
    OSError
        The journal cannot be created, read or appended to.

    Warns
    -----
    RuntimeWarning
        The solver failed at some points (their status < 0; `failures`).

    Notes
    -----
    ``journal=PATH``, ``resume=True``: as `bifurcation`'s, the command's
    journal (``OUT.h5.partial``, header ss_lyap_sweep_journal_header).

    Examples
    --------
    >>> import stickslip
    >>> s = stickslip.lyapunov_sweep(span=(0.01, 0.05), n=2, t_transient=100,
    ...                              t_total=200, dt_ortho=2)
    >>> s["lambda_max"].shape, s["exponents"].shape
    ((2,), (2, 8))
    """, method=_LYAP["method"], rtol=_LYAP["rtol"], atol=_LYAP["atol"],
    why="as `lyapunov`'s")


_BAS = _core.basins_spec_default()


def basins(model: Optional[Model] = None, *, x: str = "X1",
           x_range: Tuple[float, float] = (-0.05, 0.05), nx: int = 20, y: str = "X2",
           y_range: Tuple[float, float] = (-0.05, 0.05), ny: int = 20,
           random: Optional[int] = None, seed: int = 1, y0: Optional[Sequence[float]] = None,
           var: str = _SECTION["var"], direction: str = _SECTION["direction"],
           max_time: float = _BAS["t_max"], max_period: int = _BAS["max_period"],
           tol: float = _BAS["tol"], confirm: int = _BAS["confirm"],
           match_tol: float = _BAS["match_tol"], check_time: float = _BAS["t_check"],
           fit_from: Optional[float] = None, threads: Optional[int] = None,
           method: Optional[str] = None, rtol: float = _BIF[1], atol: float = _BIF[2],
           h: Optional[float] = None, jacobian: str = "analytic",
           max_steps: int = _CFG["max_steps"], paper_method: bool = False,
           progress: ProgressArg = None) -> Basins:
    m = _model(model)
    yb = _state(y0)
    cfg = _integrator(_BIF, method, rtol, atol, h, jacobian, max_steps, paper_method)
    xv, yv = _choice("x", x, STATE), _choice("y", y, STATE)
    if xv == yv:
        raise ValueError(f"y: expected another variable than x, got {xv!r} twice")
    ranges = []
    for name, r in (("x_range", x_range), ("y_range", y_range)):
        try:
            lo, hi = (float(v) for v in r)
        except (TypeError, ValueError):
            raise ValueError(f"{name}: expected (lo, hi), got {r!r}") from None
        if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi):
            raise ValueError(f"{name}: expected finite (lo, hi) with lo <= hi, got {r!r}")
        ranges.append((lo, hi))
    nrand = 0 if random is None else _int("random", random, 1)
    nthreads = _core.default_threads() if threads is None else _int("threads", threads, 1)
    if nthreads > 1024:
        raise ValueError("threads: at most 1024 threads")
    s = {"params": m.values, "method": cfg["method"], "cfg": cfg, "y0": yb, "x": xv, "y": yv,
         "x_range": ranges[0], "y_range": ranges[1], "nx": _int("nx", nx, 1),
         "ny": _int("ny", ny, 1), "random": nrand, "seed": _int("seed", seed, 0),
         "var": _choice("var", var, STATE),
         "direction": _choice("direction", direction, ("rising", "falling", "either")),
         "max_time": _float("max_time", max_time), "max_period": _int("max_period", max_period),
         "tol": _float("tol", tol), "confirm": _int("confirm", confirm),
         "match_tol": _float("match_tol", match_tol),
         "check_time": _float("check_time", check_time),
         "fit_from": -1.0 if fit_from is None else _float("fit_from", fit_from),
         "threads": nthreads}
    if random is not None:
        s["nx"], s["ny"] = nrand, 1
    total = nrand if nrand else s["nx"] * s["ny"]
    rep = _Reporter(progress, "basins", "starts", "starts")
    out = _core.basins(s, progress=rep.engine)
    rep.finish(total)
    if out["n_failed"]:
        warnings.warn(f"basins: the integrator failed at {out['n_failed']} of {total} starts "
                      "(label -2)", RuntimeWarning, stacklevel=2)
    settings = dict(cfg, **{k: v for k, v in s.items() if k not in ("params", "cfg")},
                    cpu_seconds_this_run=out["cpu_this_run"])
    return Basins(x=xv, y=yv, data=out["data"], attractors=out["attractors"],
                  transients=out["transients"], model=m, settings=settings,
                  records=out["records"])


basins.__doc__ = _doc("""Basins of attraction over a 2-D slice of initial conditions.

    Two state variables `x`, `y` over a grid (`nx` x `ny` points, ends
    included) or `random` seeded starts in the box, the others at `y0`;
    each start integrated with the Poincare section until its section
    points repeat (a cycle: `confirm` crossings in a row each within `tol`
    of the one k crossings before, and converging) or its motion stops (an
    equilibrium), or until `max_time`.  The attractors are told apart by
    their section fingerprints and labelled in start order, so the result
    does not depend on `threads`.  What ``stickslip basins`` computes, with
    its defaults.

    Parameters
    ----------
    model : Model, optional
        The parameters (default: the paper's, V0 = 0.015).
    x, y : str, optional
        The varied state variables (default 'X1', 'X2').
    x_range, y_range : (float, float), optional
        Their ranges, lo <= hi (default (-0.05, 0.05)).
    nx, ny : int, optional
        The grid (default 20 x 20).
    random : int, optional
        That many random starts uniform in the box instead of the grid
        (the transient statistics); `seed` makes them (default 1).
    y0 : sequence of 8 floats, optional
        The components not varied (default zero).
    var, direction : str, optional
        The section (default V1 = 0 rising).
    max_time : float, optional
        Give up on a start at this time (default 1e5).
    max_period, tol, confirm, match_tol, check_time : optional
        The settling test (defaults 64 crossings, 1e-6, 64, 1e-3, 100:
        ss_basins.h).
    fit_from : float, optional
        The transients' exponential fit from this length (default: the
        shortest).
    threads : int, optional
        Worker threads (default: all cores).
{INTEGRATOR}

    Returns
    -------
    Basins

    Raises
    ------
    ValueError
        A bad setting, with the library's reason.
    KeyboardInterrupt
        Ctrl-C (or the progress callback's exception).

    >>> import stickslip
    >>> b = stickslip.basins(stickslip.Model(v0=0.05), nx=2, ny=2, x_range=(0.04, 0.06),
    ...                      y_range=(0.1, 0.12))
    >>> [a["kind"] for a in b.attractors], b.label.shape
    (['cycle'], (2, 2))
    """, method=_BIF[0], rtol=_BIF[1], atol=_BIF[2],
    why="dopri5-exp at rtol 1e-9, the sections'")
