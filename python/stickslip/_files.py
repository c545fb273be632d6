"""Files: load() reads what the stickslip program writes into the result
objects; save() writes them through the library's writer (ss_files.h), the
one that writes the program's files."""

from __future__ import annotations

import math
import os
from typing import Any, Dict, Union

import numpy as np

from . import _core
from ._model import PARAMETERS, STATE, Model
from ._results import (Attractor, Basins, Bifurcation, Continuation, FixedPoint, Lyapunov,
                       LyapunovSweep, Section, SpecialPoint, Table1, Trajectory, _Result)

AnyResult = Union[Trajectory, Section, Bifurcation, Lyapunov, Attractor, FixedPoint,
                  LyapunovSweep, Continuation, Basins, Table1]

_CFG = _core.config_default()
_LYAP = _core.lyap_job_default()


def _text(v: Any) -> Any:
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray):
        if v.dtype.kind in "SO":
            return [_text(x) for x in v.tolist()]
        return v
    if isinstance(v, np.generic):
        return v.item()
    return v


def _attrs(obj) -> Dict[str, Any]:
    return {k: _text(obj.attrs[k]) for k in obj.attrs}


def _model_of(attrs: Dict[str, Any]) -> Model:
    """The file's model: every parameter it records (a swept one is NaN
    there: the Model keeps its default for it)."""
    given = {}
    for name in PARAMETERS:
        v = attrs.get(name)
        if isinstance(v, (int, float)) and math.isfinite(v):
            given[name] = float(v)
    return Model(**given)


def _integrator(attrs: Dict[str, Any]) -> Dict[str, Any]:
    """The integrator settings as the provenance records them (the config's
    defaults for those it leaves out: a fixed-step method's tolerances)."""
    cfg = dict(_CFG)
    for k in ("h", "rtol", "atol", "h_max"):
        if k in attrs:
            cfg[k] = float(attrs[k])
    if "max_steps" in attrs:
        cfg["max_steps"] = int(attrs["max_steps"])
    if "jacobian" in attrs:
        cfg["jacobian"] = "fd" if str(attrs["jacobian"]).startswith("fd") else "analytic"
    cfg["method"] = attrs.get("method", "rk4")
    return cfg


def _stats(attrs: Dict[str, Any], prefix: str = "stats_") -> Dict[str, Any]:
    out = {}
    for k in ("steps", "rhs_evals", "jac_evals", "lin_setups", "err_test_fails", "conv_fails",
              "last_h"):
        if prefix + k in attrs:
            out[k] = attrs[prefix + k]
    return out


def load(path: "str | os.PathLike[str]") -> AnyResult:
    """Read a file the ``stickslip`` program (or `save`) wrote.

    Parameters
    ----------
    path : str or os.PathLike
        A ``trajectory``, ``section``, ``bifurcation``, ``lyapunov``,
        ``fixed-point``, ``lyapunov-sweep``, ``continue`` or ``basins`` file
        (a grid's or ``--random``'s, the transients), or ``reproduce``'s
        ``table1.h5`` (its scenes' other files are trajectory and bifurcation
        files).

    Returns
    -------
    Trajectory, Section, Bifurcation, Lyapunov, FixedPoint, LyapunovSweep, Continuation, Basins or Table1
        The result object the analysis of that kind returns, with the model
        and settings the file records (`settings`), its root attributes
        (`attrs`) and its arrays, strings decoded.  A Basins read from a file
        has its `records` rebuilt from the file (each settled start with its
        attractor's fingerprint: the file keeps only those), so that its
        `save` writes the file again.

    Raises
    ------
    OSError
        The file cannot be read (missing, damaged: HDF5's message).
    ValueError
        Not a stickslip file (no known ``kind`` attribute).

    Examples
    --------
    >>> import stickslip
    >>> sec = stickslip.section(skip=10, keep=5)
    >>> sec.save("s.h5")
    >>> stickslip.load("s.h5").y.shape
    (5, 8)
    """
    import h5py
    with h5py.File(os.fspath(path), "r") as f:
        attrs = _attrs(f)
        kind = attrs.get("kind")
        reader = _READERS.get(kind)
        if reader is None:
            raise ValueError(f"{os.fspath(path)}: not a stickslip file (kind = {kind!r}; known: "
                             f"{', '.join(sorted(_READERS))})")
        return reader(f, attrs)


def _read_trajectory(f, attrs):
    g = f["trajectory"]
    cfg = _integrator(attrs)
    settings = dict(cfg, t0=attrs.get("t0", 0.0), t_out_start=attrs.get("t_out_start", 0.0),
                    t_end=attrs.get("t_end"), dt_out=attrs.get("dt_out"),
                    y0=np.asarray(attrs.get("y0", np.zeros(len(STATE))), dtype=float))
    return Trajectory(t=g["t"][:], y=g["y"][:], normal_force=g["normal_force"][:],
                      friction=g["friction"][:], model=_model_of(attrs), settings=settings,
                      stats=_stats(attrs), cpu_seconds=attrs.get("cpu_seconds", float("nan")),
                      attrs=attrs)


def _read_section(f, attrs):
    g = f["section"]
    a = _attrs(g)
    cfg = _integrator(attrs)
    settings = dict(cfg, var=a["variable"], direction=a["direction"], skip=int(a["skip"]),
                    keep=int(a["keep"]), max_time=float(a["max_time"]),
                    y0=np.asarray(attrs.get("y0", np.zeros(len(STATE))), dtype=float))
    return Section(t=g["t"][:], y=g["y"][:], found=int(a["found"]), kept=int(a["kept"]),
                   t_reached=float(a["t_reached"]), status=a["status"], y_end=None,
                   model=_model_of(attrs), settings=settings, stats=_stats(attrs),
                   cpu_seconds=attrs.get("cpu_seconds", float("nan")), attrs=attrs)


def _read_bifurcation(f, attrs):
    g = f["bifurcation"]
    a = _attrs(g)
    p = attrs.get("swept_parameter", "v0")
    cfg = _integrator(attrs)
    settings = dict(cfg, var=a["variable"], direction=a["direction"], skip=int(a["skip"]),
                    keep=int(a["keep"]), max_time=float(a["max_time"]), param=p,
                    direction_of_values=attrs.get("sweep_direction"),
                    start=attrs.get("start", "zero"), threads=attrs.get("threads"),
                    ranks=attrs.get("ranks", 1),
                    span=None if attrs.get("sweep_direction") == "as listed" else _span(attrs, p),
                    y0=np.asarray(attrs.get("y0", np.zeros(len(STATE))), dtype=float),
                    cpu_seconds_this_run=attrs.get("cpu_seconds_this_run"),
                    failures_text=a.get("failures", ""))
    return Bifurcation(param=p, values=g[p][:], t=g["t"][:], y=g["y"][:], found=g["found"][:],
                       kept=g["kept"][:], status=g["status"][:], t_reached=g["t_reached"][:],
                       y_end=g["y_end"][:], cpu_seconds=g["cpu_seconds"][:],
                       model=_model_of(attrs), settings=settings, failures=[], attrs=attrs)


def _span(attrs, p):
    """(from, to) of a range: min and max in the order of the values."""
    lo, hi = attrs.get(f"{p}_min"), attrs.get(f"{p}_max")
    return (hi, lo) if attrs.get("sweep_direction") == "descending" else (lo, hi)


def _job_of(attrs, a) -> Dict[str, Any]:
    job = dict(_LYAP)
    job.update({k: v for k, v in _integrator(attrs).items() if k != "method"})
    job["method"] = a.get("method", job["method"])
    for k in ("t_transient", "t_total", "dt_ortho", "z", "orbit_rtol", "quiet_time"):
        if k in a:
            job[k] = float(a[k])
    for k in ("max_period", "target_exponents"):
        if k in a:
            job[k] = int(a[k])
    for k in ("target_stderr", "target_min_time"):   # a run with a target
        if k in a:
            job[k] = float(a[k])
    for k in ("ortho", "last", "precision", "tangent"):
        if k in a:
            job[k] = a[k]
    if "n_blocks" in a:
        job["blocks"] = int(a["n_blocks"])
    job["attractor"] = "auto" if str(a.get("attractor_search", "off")).startswith("auto") else "off"
    return job


def _read_lyapunov(f, attrs):
    g = f["lyapunov"]
    a = _attrs(g)
    job = _job_of(attrs, a)
    y0 = np.asarray(a.get("y0", np.zeros(len(STATE))), dtype=float)
    m = _model_of(attrs)
    cpu = attrs.get("cpu_seconds", float("nan"))
    if "multipliers_re" in g:   # the attractor shortcut's answer
        periodic = str(a["attractor_search"]).startswith("auto: periodic")
        ex = g["exponents"][:]
        job["exponents"] = len(ex)
        settings = dict(job, y0=y0)
        att = Attractor(kind="periodic" if periodic else "fixed point", exponents=ex,
                        stderr=g["stderr"][:], zero_band=g["zero_band"][:],
                        multipliers=g["multipliers_re"][:] + 1j * g["multipliers_im"][:],
                        period=float(a["period"]), crossings=int(a["crossings"]),
                        orbit_point=g["orbit_point"][:], classification=a["classification"],
                        kaplan_yorke_dimension=float(a["kaplan_yorke_dimension"]),
                        n_positive=int(a["n_positive"]), n_zero=int(a["n_zero"]),
                        n_negative=int(a["n_negative"]),
                        mean_divergence=float(a["mean_divergence"]), model=m, settings=settings,
                        t_found=float(a["t_found"]), distance=float(a["distance"]),
                        distance_later=float(a["distance_later"]),
                        residual=float(a["residual"]), iterations=int(a["iterations"]),
                        candidates=int(a["candidates"]),
                        qr_repetitions=int(a["qr_repetitions"]),
                        last_from_trace=bool(a["last_from_trace"]), y_end=g["y_end"][:],
                        stats=_stats(attrs), cpu_seconds=cpu, attrs=attrs)
        return Lyapunov(source="periodic orbit" if periodic else "fixed point",
                        exponents=att.exponents, stderr=att.stderr, zero_band=att.zero_band,
                        classification=att.classification,
                        kaplan_yorke_dimension=att.kaplan_yorke_dimension,
                        n_positive=att.n_positive, n_zero=att.n_zero,
                        n_negative=att.n_negative, mean_divergence=att.mean_divergence,
                        model=m, settings=settings, sum_rule_residual=0.0, attractor=att,
                        search=att, y_end=att.y_end, stats=att.stats, cpu_seconds=cpu,
                        attrs=attrs)
    ex = g["exponents"][:]
    job["exponents"] = len(ex)
    settings = dict(job, y0=y0)
    if "replicas" in g:   # `lyapunov --replicas`: the replicas' pooled values
        rg = g["replicas"]
        reps = {name: rg[name][:] for name in rg}
        reps.update(stderr_batch_means=g["stderr_batch_means"][:],
                    stderr_ratio=g["stderr_ratio"][:], t95=float(a["t95"]),
                    replicas=int(a["replicas"]),
                    mean_divergence_stderr_batch_means=float(
                        a["mean_divergence_stderr_batch_means"]),
                    mean_divergence_stderr_ratio=float(a["mean_divergence_stderr_ratio"]))
        settings["replicas"] = int(a["replicas"])
        return Lyapunov(source="replicas", exponents=ex, stderr=g["stderr"][:],
                        zero_band=g["zero_band"][:], classification=a["classification"],
                        kaplan_yorke_dimension=float(a["kaplan_yorke_dimension"]),
                        n_positive=int(a["n_positive"]), n_zero=int(a["n_zero"]),
                        n_negative=int(a["n_negative"]),
                        mean_divergence=float(a["mean_divergence"]), model=m, settings=settings,
                        sum_rule_residual=float(a["sum_rule_residual"]),
                        second_half=g["second_half"][:],
                        mean_divergence_stderr=float(a["mean_divergence_stderr"]),
                        max_log_spread=float(a["max_log_spread"]),
                        saturated=bool(a["saturated"]), t_start=float(a["t_start"]),
                        t_end=float(a["t_end"]), intervals=int(a["intervals"]),
                        stats=_stats(attrs), cpu_seconds=cpu, attrs=attrs, replicas=reps)
    # the tangent stepper's counters are the group's; the root's are theirs
    # plus the transient's (ss_file_lyapunov_write): the transient's
    # right-hand sides are the difference
    root = _stats(attrs)
    stats = dict(root, **_stats(a))
    transient = {"steps": a.get("transient_steps", 0),
                 "rhs_evals": root.get("rhs_evals", 0) - stats.get("rhs_evals", 0)}
    return Lyapunov(source="time average", exponents=ex, stderr=g["stderr"][:],
                    zero_band=g["zero_band"][:], classification=a["classification"],
                    kaplan_yorke_dimension=float(a["kaplan_yorke_dimension"]),
                    n_positive=int(a["n_positive"]), n_zero=int(a["n_zero"]),
                    n_negative=int(a["n_negative"]), mean_divergence=float(a["mean_divergence"]),
                    model=m, settings=settings, sum_rule_residual=float(a["sum_rule_residual"]),
                    running_t=g["running_t"][:], running=g["running"][:],
                    block_means=g["block_means"][:], block_edges=g["block_edges"][:],
                    second_half=g["second_half"][:],
                    mean_divergence_stderr=float(a["mean_divergence_stderr"]),
                    last_from_trace=float(a["last_from_trace"]),
                    last_from_trace_stderr=float(a["last_from_trace_stderr"]),
                    max_log_spread=float(a["max_log_spread"]), saturated=bool(a["saturated"]),
                    t_start=float(a["t_start"]), t_end=float(a["t_end"]),
                    intervals=int(a["intervals"]), y_end=g["y_end"][:], stats=stats,
                    transient_stats=transient, cpu_seconds=cpu,
                    target_reached=a.get("stopped_by") == "target_stderr", attrs=attrs)


def _read_fixed_point(f, attrs):
    g = f["fixed_point"]
    a = _attrs(g)
    settings = {"y0": np.asarray(a["y0_guess"], dtype=float), "tol": float(a["tol"])}
    if attrs.get("model_kind") == "nonsmooth":   # fixed-point --model nonsmooth
        settings["model_kind"] = "nonsmooth"
    return FixedPoint(y=g["y"][:], eigenvalues=g["eigenvalues_re"][:] + 1j * g["eigenvalues_im"][:],
                      residual=float(a["residual"]), iterations=int(a["iterations"]),
                      normal_force=float(a["normal_force"]), model=_model_of(attrs),
                      settings=settings, attrs=attrs, mode=a.get("mode"))


def _read_lyapunov_sweep(f, attrs):
    g = f["lyapunov_sweep"]
    a = _attrs(g)
    params = [a["p1_name"]] + ([a["p2_name"]] if "p2_name" in a else [])
    values = tuple(g[f"p{i + 1}"][:] for i in range(len(params)))
    data = {k: g[k][:] for k in g if k not in ("p1", "p2")}
    job = _job_of(attrs, a)
    job["exponents"] = int(a["exponents"])
    job["running"] = 1
    settings = dict(job, y0=np.asarray(attrs.get("y0", np.zeros(len(STATE))), dtype=float),
                    threads=attrs.get("threads", 1), params=tuple(params),
                    from_=tuple(a[f"p{i + 1}_from"] for i in range(len(params))),
                    to=tuple(a[f"p{i + 1}_to"] for i in range(len(params))),
                    failures_text=a.get("failures", ""))
    return LyapunovSweep(params=tuple(params), values=values, data=data, model=_model_of(attrs),
                         settings=settings, records=_sweep_records(data, job["exponents"]),
                         attrs=attrs)


def _sweep_records(data: Dict[str, np.ndarray], k: int) -> np.ndarray:
    """A sweep file's datasets back into the points' records (ss_analysis.h's
    layout; the right-hand-side count, which no dataset keeps and no writer
    reads, NaN)."""
    F = _core.LSW_FIELDS
    npts = data["status"].size
    rec = np.full((npts, _core.lsw_record_len(k)), np.nan)
    rec[:, F["index"]] = np.arange(npts)
    for name, slot in (("status", "status"), ("cpu_seconds", "cpu"), ("kind", "kind"),
                       ("n_positive", "n_positive"), ("n_zero", "n_zero"),
                       ("n_negative", "n_negative"), ("ky_dim", "ky_dim"),
                       ("mean_divergence", "mean_divergence"),
                       ("mean_divergence_stderr", "mean_divergence_stderr"),
                       ("sum_rule_residual", "sum_rule_residual"),
                       ("max_log_spread", "max_log_spread"), ("saturated", "saturated"),
                       ("steps", "steps"), ("attractor", "attractor")):
        rec[:, F[slot]] = data[name].reshape(npts)
    e = F["exponents"]
    rec[:, F["y_end"]:F["y_end"] + len(STATE)] = data["y_end"].reshape(npts, len(STATE))
    rec[:, e:e + k] = data["exponents"].reshape(npts, k)
    rec[:, e + k:e + 2 * k] = data["stderr"].reshape(npts, k)
    rec[:, e + 2 * k:e + 3 * k] = data["zero_band"].reshape(npts, k)
    return rec


def _read_table1(f, attrs):
    g = f["table1"]
    data = {k: g[k][:] for k in g}
    return Table1(data=data, settings=_attrs(g), attrs=attrs)


_CONT_SETTINGS = ("ds_min", "ds_max", "max_points", "newton_tol", "max_newton", "locate_tol",
                  "fd_step")


def _read_continuation(f, attrs, group="continuation"):
    g = f[group]
    a = _attrs(g)
    p = a.get("parameter", attrs.get("continued_parameter", "v0"))
    kind = a["branch"]
    ev = "eigenvalues" if kind == "equilibria" else "multipliers"
    pg = g["points"]
    names = _text(pg["type"].attrs["names"]) if "names" in pg["type"].attrs else []
    if isinstance(names, str):   # one point
        names = [names]
    npt = len(pg[p])
    points = [SpecialPoint(type=names[i], value=float(pg[p][i]), x=pg["x"][i],
                           period=float(pg["period"][i]),
                           eigenvalue=complex(pg["ev_re"][i], pg["ev_im"][i]),
                           after=int(pg["after"][i]), bracket=float(pg["bracket"][i]),
                           changes=int(pg["changes"][i])) for i in range(npt)]
    frm, to = float(a["p0"]), (float(a["p_max"]) if int(a["direction"]) > 0
                               else float(a["p_min"]))
    settings = {"kind": kind, "start": attrs.get("start", "y0"), "param": p, "from": frm,
                "to": to, "crossings": int(a["crossings"]) or 1,
                "ds": float(a["ds_first"]), "max_period_time": float(a["max_period"]),
                "stop_at_instability": bool(a.get("stop_at_instability", 0)),
                # files before the cap: their branches ran without one
                "max_halvings": int(a.get("max_halvings", 0)),
                "segments": int(a.get("segments", 1)),
                "y0": np.asarray(attrs.get("y0", np.zeros(len(STATE))), dtype=float)}
    for k in _CONT_SETTINGS:
        settings[k] = a[k]
    settings["model"] = "nonsmooth" if attrs.get("model_kind") == "nonsmooth" else "smooth"
    dflt = _core.cont_job_default(kind)
    settings["orbit_rtol"] = float(attrs.get("orbit_rtol", dflt["orbit_rtol"]))
    for k in ("search_time", "search_crossings", "rtol", "atol", "max_steps"):
        settings[k] = dflt[k]   # the search's settings are not in the file
    return Continuation(branch=kind, param=p, values=g[p][:], x=g["x"][:], period=g["period"][:],
                        eigenvalues=g[ev + "_re"][:] + 1j * g[ev + "_im"][:],
                        n_unstable=g["n_unstable"][:], iterations=g["iterations"][:],
                        ds=g["ds"][:], points=points, end=a["end"], model=_model_of(attrs),
                        settings=settings, end_status=int(a["end_status"]),
                        end_message=a.get("end_message", ""), crossings=int(a["crossings"]),
                        segments=int(a.get("segments", 1)),
                        stats=_stats(attrs), cpu_seconds=attrs.get("cpu_seconds", float("nan")),
                        attrs=attrs, **_doubled_of(f, attrs, group))


def _doubled_of(f, attrs, group):
    """The doubled branch of a --switch-pd file (/continuation_doubled), and
    a --cascade file's branches (/continuation_cascade)."""
    if group != "continuation" or "continuation_doubled" not in f:
        return {}
    d = _read_continuation(f, attrs, "continuation_doubled")
    d.stats, d.cpu_seconds = {}, float("nan")   # the file's counters are the run's
    out = {"doubled": d,
           "doubled_from": int(f["continuation_doubled"].attrs["from_point"])}
    if "continuation_cascade" in f:
        out.update(_cascade_of(f, attrs, d))
    return out


def _cascade_of(f, attrs, first):
    """A --cascade file's doubled branches (the first is /continuation_doubled,
    read as `first`), switches and bounds (docs/hdf5-layout.md)."""
    cg = f["continuation_cascade"]
    a = _attrs(cg)
    dbl = [first]
    for i in range(2, int(a["branches"])):
        d = _read_continuation(f, attrs, f"continuation_cascade/branch_{i}")
        d.stats, d.cpu_seconds = {}, float("nan")
        dbl.append(d)
    for i, d in enumerate(dbl):
        g = f["continuation_doubled"] if i == 0 else f[f"continuation_cascade/branch_{i + 1}"]
        d.parent, d.parent_point, d.depth = (int(g.attrs["parent"]), int(g.attrs["from_point"]),
                                             int(g.attrs["depth"]))
    sg = cg["switches"]
    n = len(sg["parent"])
    msgs = _text(sg["branch"].attrs["messages"]) if "messages" in sg["branch"].attrs else []
    if isinstance(msgs, str):
        msgs = [msgs]
    sw = []
    for i in range(n):
        st = int(sg["status"][i])
        sw.append({"parent": int(sg["parent"][i]), "point": int(sg["point"][i]),
                   "branch": int(sg["branch"][i]),
                   "status": _core.status_name(st) if st != 0 else None,
                   "skipped": bool(sg["skipped"][i]), "message": str(msgs[i]) if msgs else ""})
    return {"cascade_branches": dbl, "cascade_switches": sw,
            "cascade_settings": {"depth": int(a["depth"]),
                                 "max_crossings": int(a["max_crossings"]),
                                 "max_branches": int(a["max_branches"])}}


def _cascade_dict_of(r: Continuation) -> Dict[str, Any]:
    """A cascade's Continuation as continuation_cascade's 'cascade' dict."""
    dbl = r.cascade_branches
    return {"branches": [_branch_dict_of(d) for d in dbl],
            "parent": [int(d.parent) for d in dbl],
            "parent_point": [int(d.parent_point) for d in dbl],
            "depth": [int(d.depth) for d in dbl],
            "messages": [d.end_message or "" for d in dbl],
            "switches": [dict(w) for w in r.cascade_switches],
            "config": dict(r.cascade_settings)}


# the per-start datasets of /basins by the name Basins.data gives them
_BASINS_DATA = {"label": "label", "x": "start_x", "y": "start_y", "t_settle": "t_settle",
                "period": "period", "t_end": "t_end", "kind": "kind",
                "crossings_per_period": "crossings_per_period", "crossings": "crossings",
                "steps": "steps", "status": "status", "cpu_seconds": "cpu_seconds",
                "y_end": "y_end"}
_TRANSIENT_ATTRS = ("n", "n_settled", "n_censored", "t_censor", "t_fit", "mean", "mean_stderr",
                    "median", "rate", "rate_stderr", "mle_mean", "mle_mean_stderr", "n_tail",
                    "n_events", "ks", "ks_sqrt_n")
_SETTLE_KINDS = {1: "cycle", 2: "equilibrium"}   # ss_settle_kind_name


def _read_basins(f, attrs):
    g = f["basins"]
    a = _attrs(g)
    data = {name: g[ds][()] for name, ds in _BASINS_DATA.items()}
    ag = g["attractors"]
    attractors = []
    for i in range(int(a["n_attractors"])):
        k = int(ag["kind"][i])
        attractors.append({"label": i, "kind": _SETTLE_KINDS.get(k, "unknown"),
                           "crossings_per_period": int(ag["crossings_per_period"][i]),
                           "period": float(ag["period"][i]), "point": ag["point"][i],
                           "min": ag["min"][i], "max": ag["max"][i], "mean": ag["mean"][i],
                           "first": int(ag["first"][i]), "count": int(ag["count"][i])})
    transients = None
    if "transients" in f:   # written when some start did not fail (ss_basins_transients)
        t = f["transients"]
        ta = _attrs(t)
        transients = {k: ta[k] for k in _TRANSIENT_ATTRS}
        transients.update(lengths=t["lengths"][()], survival=t["survival"][()])
    random = int(a["random"])
    settings = dict(_integrator(attrs),
                    y0=np.asarray(attrs.get("y0", np.zeros(len(STATE))), dtype=float),
                    x=a["x_variable"], y=a["y_variable"], x_range=(a["x_from"], a["x_to"]),
                    y_range=(a["y_from"], a["y_to"]), nx=int(a["nx"]), ny=int(a["ny"]),
                    random=random, seed=int(a["seed"]), var=a["variable"],
                    direction=a["direction"], max_time=float(a["max_time"]),
                    max_period=int(a["max_period"]), tol=float(a["tol"]),
                    confirm=int(a["confirm"]), match_tol=float(a["match_tol"]),
                    check_time=float(a["check_time"]),
                    # the fit's start as used (the shortest length when none was given)
                    fit_from=transients["t_fit"] if transients else -1.0,
                    threads=attrs.get("threads", 1), ranks=attrs.get("ranks", 1),
                    failures_text=a.get("failures", ""))
    return Basins(x=a["x_variable"], y=a["y_variable"], data=data, attractors=attractors,
                  transients=transients, model=_model_of(attrs), settings=settings,
                  records=_basins_records(data, attractors), attrs=attrs)


def _basins_records(data: Dict[str, np.ndarray], attractors) -> np.ndarray:
    """The starts' records (ss_basins.h's layout) rebuilt from a file, for
    save(): every field the file keeps per start, and as a settled start's
    fingerprint its attractor's (the file keeps only those).  That gives
    ss_basins_classify the file's labels back: a start matches its own
    attractor exactly, and no earlier one, since its attractor's first start
    (with that same fingerprint) matched none of them; the attractors' points
    are their first starts' y_end."""
    F = _core.BAS_FIELDS
    n = len(STATE)
    lab = data["label"].ravel()
    N = lab.size
    rec = np.full((N, _core.basins_record_len()), np.nan)
    rec[:, F["index"]] = np.arange(N)
    for name, slot in (("status", "status"), ("kind", "kind"), ("crossings_per_period", "k"),
                       ("t_settle", "t_settle"), ("t_end", "t_end"), ("crossings", "crossings"),
                       ("period", "period"), ("cpu_seconds", "cpu"), ("x", "x"), ("y", "y"),
                       ("steps", "steps")):
        rec[:, F[slot]] = data[name].ravel()
    fp = F["fp"]
    for p in np.flatnonzero(lab >= 0):
        a = attractors[lab[p]]
        rec[p, fp:fp + 3 * n] = np.concatenate([a["min"], a["max"], a["mean"]])
    rec[:, fp + 3 * n:fp + 4 * n] = data["y_end"].reshape(N, n)
    return rec


_READERS = {"trajectory": _read_trajectory, "section": _read_section,
            "bifurcation": _read_bifurcation, "lyapunov": _read_lyapunov,
            "fixed_point": _read_fixed_point, "lyapunov-sweep": _read_lyapunov_sweep,
            "continuation": _read_continuation, "basins": _read_basins,
            "table1": _read_table1}


# ---- save ---------------------------------------------------------------

def _call_line(r: _Result) -> str:
    """The provenance's command_line of a file the package writes: the call
    that made the result (its non-default parameters and its settings)."""
    model = repr(r.model)
    s = r.settings
    shown = ", ".join(f"{k}={v.tolist() if isinstance(v, np.ndarray) else v!r}"
                      for k, v in s.items() if k not in ("y0",) and v is not None)
    return f"python: stickslip {_core.__version__}: stickslip.{r.analysis}(stickslip.{model}, {shown})"


def save(r: _Result, path: "str | os.PathLike[str]") -> None:
    """Write r to path through the library's writer (see `_Result.save`)."""
    s = r.settings
    cmd = _call_line(r)
    p = os.fspath(path)
    y0 = s.get("y0", np.zeros(len(STATE)))
    if isinstance(r, Trajectory):
        _core.save_trajectory(p, r.model.values, s["method"], s, cmd, r.stats, r.cpu_seconds,
                              s["t0"], s["t_out_start"], s["t_end"], s["dt_out"], y0, r.t, r.y)
    elif isinstance(r, Section):
        _core.save_section(p, r.model.values, s["method"], s, cmd, r.stats, r.cpu_seconds,
                           s["var"], s["direction"], s["skip"], s["keep"], s["max_time"],
                           r.found, r.kept, r.t_reached, r.status, y0, r.t, r.y)
    elif isinstance(r, Bifurcation):
        span = s.get("span")   # a range's ends (None for a list: its extremes)
        lo, hi = (min(span), max(span)) if span is not None and None not in span \
            else (float(np.min(r.values)), float(np.max(r.values)))
        failures = s.get("failures_text") or "; ".join(
            f"{'V0' if r.param == 'v0' else r.param} = {v!r}: {msg}"
            for _, v, _, msg in r.failures)
        _core.save_bifurcation(p, r.model.values, s["method"], s, cmd, r.param, r.values, lo,
                               hi, s.get("direction_of_values") or "as listed", s["start"], y0,
                               int(s.get("threads") or 1), int(s.get("ranks") or 1),
                               float(np.sum(r.cpu_seconds)) if s.get("cpu_seconds_this_run")
                               is None else float(s["cpu_seconds_this_run"]), s["var"],
                               s["direction"], s["skip"], s["keep"], s["max_time"], failures,
                               r.t, r.y, r.t_reached, r.y_end, r.cpu_seconds, r.found, r.kept,
                               r.status)
    elif isinstance(r, Lyapunov):
        job = _job(s)
        if r.source == "replicas":
            raise ValueError("save: a replicas result is written by `stickslip lyapunov "
                             "--replicas R -o FILE.h5`, not by save()")
        if r.source == "time average":
            avg = {"exponents": r.exponents, "stderr": r.stderr, "second_half": r.second_half,
                   "zero_band": r.zero_band, "block_means": r.block_means,
                   "block_edges": r.block_edges, "running_t": r.running_t,
                   "running": r.running, "y_end": r.y_end, "t_start": r.t_start,
                   "t_end": r.t_end, "intervals": r.intervals,
                   "mean_divergence": r.mean_divergence,
                   "mean_divergence_stderr": r.mean_divergence_stderr,
                   "sum_rule_residual": r.sum_rule_residual,
                   "last_from_trace": r.last_from_trace,
                   "last_from_trace_stderr": r.last_from_trace_stderr,
                   "max_log_spread": r.max_log_spread, "saturated": r.saturated,
                   "kaplan_yorke_dimension": r.kaplan_yorke_dimension,
                   "n_positive": r.n_positive, "n_zero": r.n_zero, "n_negative": r.n_negative,
                   "classification": r.classification, "stats": r.stats,
                   "transient_stats": r.transient_stats, "target_reached": r.target_reached}
            _core.save_lyapunov(p, r.model.values, y0, job, cmd, avg, None, r.cpu_seconds)
        else:
            _core.save_lyapunov(p, r.model.values, y0, job, cmd, None, _orbit(r.attractor),
                                r.cpu_seconds)
    elif isinstance(r, Attractor):
        _core.save_lyapunov(p, r.model.values, y0, _job(s), cmd, None, _orbit(r),
                            r.cpu_seconds)
    elif isinstance(r, LyapunovSweep):
        two = len(r.params) > 1
        failures = s.get("failures_text") or "; ".join(msg for _, _, msg in r.failures)
        _core.save_lyapunov_sweep(p, r.model.values, _job(s), r.params[0], r.values[0],
                                  r.params[1] if two else None, r.values[1] if two else None,
                                  y0, int(s.get("threads") or 1), s["from_"], s["to"],
                                  r.records, failures, cmd)
    elif isinstance(r, Basins):
        if r.records is None:
            raise ValueError("save: this Basins result holds no records (one read from a file "
                             "is saved by copying the file)")
        lab = r.data["label"].ravel()
        failures = s.get("failures_text") or "; ".join(
            f"start {i}: the integrator failed" for i in np.flatnonzero(lab == -2))
        _core.save_basins(p, dict(s, params=r.model.values, cfg=s), r.records, failures, cmd)
    elif isinstance(r, FixedPoint) and r.mode is not None:   # the limit's
        _core.save_nonsmooth_fixed_point(p, r.model.values, cmd, r.y, r.eigenvalues.real,
                                         r.eigenvalues.imag, r.residual, r.iterations, y0,
                                         s["tol"], r.mode)
    elif isinstance(r, FixedPoint):
        _core.save_fixed_point(p, r.model.values, cmd, r.y, r.eigenvalues.real,
                               r.eigenvalues.imag, r.residual, r.iterations, y0, s["tol"])
    elif isinstance(r, Continuation):
        job = {k: v for k, v in s.items() if k != "y0"}
        branch = _branch_dict_of(r)
        if r.cascade_settings:
            _core.save_continuation_cascade(
                p, r.model.values, y0, job, cmd, branch, r.end_message or "",
                float(r.cpu_seconds) if r.cpu_seconds == r.cpu_seconds else 0.0,
                _cascade_dict_of(r))
            return
        dbl = _branch_dict_of(r.doubled) if r.doubled is not None else None
        _core.save_continuation(p, r.model.values, y0, job, cmd, branch, r.end_message or "",
                                float(r.cpu_seconds) if r.cpu_seconds == r.cpu_seconds else 0.0,
                                dbl, int(r.doubled_from or 0),
                                (r.doubled.end_message or "") if r.doubled is not None else "")
    else:
        raise TypeError(f"save: {type(r).__name__} has no file of its own")


def _branch_dict_of(r: Continuation) -> Dict[str, Any]:
    """A Continuation's branch as the engine's dict (_core._branch_dict's)."""
    ev = np.asarray(r.eigenvalues)
    pts = r.points
    return {"kind": r.branch, "n": r.x.shape[1], "m": ev.shape[1],
            "crossings": r.crossings, "segments": r.segments, "p": r.values, "x": r.x, "period": r.period,
            "ev_re": ev.real, "ev_im": ev.imag, "n_unstable": r.n_unstable,
            "iterations": r.iterations, "ds": r.ds, "end": r.end,
            "end_status_code": r.end_status, "stats": r.stats,
            "points": {"type": [_core.CONT_POINT_TYPES[q.type] for q in pts],
                       "p": [q.value for q in pts],
                       "x": np.reshape([q.x for q in pts], (len(pts), r.x.shape[1])),
                       "period": [q.period for q in pts],
                       "ev_re": [q.eigenvalue.real for q in pts],
                       "ev_im": [q.eigenvalue.imag for q in pts],
                       "bracket": [q.bracket for q in pts],
                       "after": [q.after for q in pts],
                       "changes": [q.changes for q in pts]}}


def _job(s: Dict[str, Any]) -> Dict[str, Any]:
    job = dict(_LYAP)
    job.update({k: v for k, v in s.items() if k in job})
    if s.get("maps_method"):   # an attractor() result: the search's own settings
        job["method"] = _LYAP["method"]
    return job


def _orbit(a: Attractor) -> Dict[str, Any]:
    if a is None or a.kind == "none":
        raise ValueError("save: nothing was found (kind 'none'): no lyapunov file to write")
    return {"kind": a.kind, "crossings": a.crossings, "period": a.period, "t_found": a.t_found,
            "distance": a.distance, "distance_later": a.distance_later, "residual": a.residual,
            "iterations": a.iterations, "candidates": a.candidates,
            "qr_repetitions": a.qr_repetitions, "last_from_trace": a.last_from_trace,
            "mean_divergence": a.mean_divergence,
            "kaplan_yorke_dimension": a.kaplan_yorke_dimension,
            "classification": a.classification, "n_positive": a.n_positive,
            "n_zero": a.n_zero, "n_negative": a.n_negative, "exponents": a.exponents,
            "stderr": a.stderr, "zero_band": a.zero_band,
            "multipliers_re": a.multipliers.real, "multipliers_im": a.multipliers.imag,
            "orbit_point": a.orbit_point, "y_end": a.y_end, "stats": a.stats}
