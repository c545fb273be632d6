"""The result objects: numpy arrays with named columns, the model and the
settings that produced them, and save() through the library's writer."""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from typing import Any, ClassVar, Dict, List, Optional, Tuple

import numpy as np

from ._model import STATE, Model

PathLike = "str | os.PathLike[str]"


class _StateColumns:
    """Named columns: ``r['V1']`` or ``r.V1`` is the V1 column of the state
    array `y` (the last axis: `STATE` order)."""

    _state_field: ClassVar[str] = "y"

    @property
    def columns(self) -> Tuple[str, ...]:
        """The names of the state array's columns (last axis), in order."""
        return STATE

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in STATE:
            raise KeyError(f"{name!r} is not a state variable ({', '.join(STATE)})")
        return getattr(self, self._state_field)[..., STATE.index(name)]

    def __getattr__(self, name: str) -> np.ndarray:
        if name in STATE:
            return self[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")


def _short(a: Any) -> str:
    if isinstance(a, np.ndarray):
        return f"array{a.shape}"
    return repr(a)


class _Result:
    analysis: ClassVar[str] = ""   # the function that makes it

    def __repr__(self) -> str:
        shown = [f"{f.name}={_short(getattr(self, f.name))}" for f in dataclasses.fields(self)
                 if f.repr]
        return f"{type(self).__name__}({', '.join(shown)})"

    def save(self, path: "str | os.PathLike[str]") -> None:
        """Write the result to an HDF5 file through the library's writer: the
        layout the ``stickslip`` command of this kind writes
        (docs/hdf5-layout.md), complete or absent (a failed write leaves no
        file and an existing one untouched).

        Parameters
        ----------
        path : str or os.PathLike
            The file to write; its directory must exist.

        Raises
        ------
        ValueError
            A name the library refuses to write to (a directory, a device).
        OSError
            The write failed (the library's message).
        """
        from ._files import save
        save(self, path)


@dataclass(eq=False, repr=False)
class Trajectory(_StateColumns, _Result):
    """A trajectory on a uniform output grid (`trajectory`).

    Attributes
    ----------
    t : ndarray, shape (n,)
        The output times ``t_out_start + k dt_out``.
    y : ndarray, shape (n, 8)
        The state; columns `columns` (``traj['V1']`` or ``traj.V1``).
    normal_force : ndarray, shape (n,)
        N = fg - (e1 Y1 - e2 phi).
    friction : ndarray, shape (n,)
        The friction term fk(V0 - V2) N fn(N) of eq. (7).
    model : Model
    settings : dict
        Every setting that produced it (method and tolerances as run, the
        grid, y0).
    stats : dict
        The integrator's counters (steps, rhs_evals, ...).
    cpu_seconds : float
    attrs : dict
        The file's root attributes when loaded (`load`), else empty.
    """

    kind: ClassVar[str] = "trajectory"
    analysis: ClassVar[str] = "trajectory"
    t: np.ndarray
    y: np.ndarray
    normal_force: np.ndarray
    friction: np.ndarray
    model: Model
    settings: Dict[str, Any]
    stats: Dict[str, Any] = field(default_factory=dict)
    cpu_seconds: float = float("nan")
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass(eq=False, repr=False)
class Section(_StateColumns, _Result):
    """A Poincare section (`section`): the kept crossings of VAR = 0.

    Attributes
    ----------
    t : ndarray, shape (kept,)
        The crossing times, located on the integrator's own solution.
    y : ndarray, shape (kept, 8)
        The state at each crossing; columns `columns`.
    found : int
        Crossings found, the skipped ones included.
    kept : int
    t_reached : float
        The time the run ended at.
    status : str
        ``'complete'``, or ``'short'`` when `max_time` came before skip + keep
        crossings (a fixed point, a motion that does not cross).
    y_end : ndarray, shape (8,)
        The state at `t_reached`.
    model, settings, stats, cpu_seconds, attrs
        As `Trajectory`'s.
    """

    kind: ClassVar[str] = "section"
    analysis: ClassVar[str] = "section"
    t: np.ndarray
    y: np.ndarray
    found: int
    kept: int
    t_reached: float
    status: str
    y_end: Optional[np.ndarray]
    model: Model
    settings: Dict[str, Any]
    stats: Dict[str, Any] = field(default_factory=dict)
    cpu_seconds: float = float("nan")
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)


@dataclass(eq=False, repr=False)
class Bifurcation(_StateColumns, _Result):
    """A bifurcation diagram (`bifurcation`): one section per value of a
    model parameter.

    Attributes
    ----------
    param : str
        The swept parameter (``'v0'`` for the paper's Fig. 5).
    values : ndarray, shape (n,)
        Its values, in the order computed.
    t : ndarray, shape (n, keep)
        Crossing times; NaN where a value had fewer crossings.
    y : ndarray, shape (n, keep, 8)
        The states at the crossings (columns `columns`; ``b['X1']`` is
        shape (n, keep)); NaN where fewer came.
    found, kept : ndarray of int, shape (n,)
    status : ndarray of int, shape (n,)
        0 complete, 2 short (max_time first), < 0 the solver failed at that
        value (`failures` says why).
    t_reached : ndarray, shape (n,)
    y_end : ndarray, shape (n, 8)
        The last state of each value.
    cpu_seconds : ndarray, shape (n,)
        CPU time per value.
    failures : list of tuple
        ``(index, value, status name, message)`` of each failed value.
    model, settings, attrs
        `model` holds every parameter but the swept one's value.
    """

    kind: ClassVar[str] = "bifurcation"
    analysis: ClassVar[str] = "bifurcation"
    param: str
    values: np.ndarray
    t: np.ndarray
    y: np.ndarray
    found: np.ndarray
    kept: np.ndarray
    status: np.ndarray
    t_reached: np.ndarray
    y_end: np.ndarray
    cpu_seconds: np.ndarray
    model: Model
    settings: Dict[str, Any]
    failures: List[Tuple[int, float, str, str]] = field(default_factory=list)
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)

    def points(self, i: int) -> Tuple[np.ndarray, np.ndarray]:
        """The kept crossings of value `i` without the NaN padding: (t, y)."""
        k = int(self.kept[i])
        return self.t[i, :k], self.y[i, :k]


@dataclass(eq=False, repr=False)
class Attractor(_Result):
    """A stable fixed point or periodic orbit found directly (`attractor`), and
    its exact Lyapunov exponents, or nothing found (`kind` ``'none'``).

    Attributes
    ----------
    kind : str
        ``'periodic'``, ``'fixed point'`` or ``'none'``.
    exponents : ndarray, shape (8,)
        Floquet exponents ln|mu_i| / T (periodic, by decreasing multiplier
        modulus) or the Jacobian's eigenvalues' real parts (fixed point);
        natural log per unit of tau.  None when nothing was found.
    stderr : ndarray, shape (8,)
        Their error bars: the change when the maps' tolerances are 100x
        looser (periodic), 1e3 DBL_EPSILON ||J||_F (fixed point).
    zero_band : ndarray, shape (8,)
        |lambda_i| within it counts as 0 in the classification.
    multipliers : ndarray of complex, shape (8,)
        The Floquet multipliers mu_i (periodic) or the eigenvalues (fixed
        point).
    period : float
        T (0 at a fixed point).
    crossings : int
        Crossings of the section V1 = 0 (rising) per period.
    orbit_point : ndarray, shape (8,)
        The orbit's point on the section, or the fixed point.
    classification : str
        ``'fixed point'``, ``'periodic'``, ... (from the exponents and their
        bands).
    kaplan_yorke_dimension : float
    n_positive, n_zero, n_negative : int
    mean_divergence : float
        <tr J> over the orbit (or tr J at the fixed point).
    t_found, distance, distance_later, residual, iterations, candidates,
    qr_repetitions, last_from_trace, unresolved, resolution, gave_up, t_end
        The search's record (ss_orbit.h).
    y_end : ndarray, shape (8,)
        The state where the search stopped.
    model, settings, stats, cpu_seconds, attrs
    """

    analysis: ClassVar[str] = "attractor"
    kind: str
    exponents: Optional[np.ndarray]
    stderr: Optional[np.ndarray]
    zero_band: Optional[np.ndarray]
    multipliers: Optional[np.ndarray]
    period: float
    crossings: int
    orbit_point: Optional[np.ndarray]
    classification: Optional[str]
    kaplan_yorke_dimension: float
    n_positive: int
    n_zero: int
    n_negative: int
    mean_divergence: float
    model: Model
    settings: Dict[str, Any]
    t_found: float = float("nan")
    distance: float = float("nan")
    distance_later: float = float("nan")
    residual: float = float("nan")
    iterations: int = 0
    candidates: int = 0
    qr_repetitions: int = 0
    last_from_trace: bool = False
    unresolved: int = 0
    resolution: float = float("nan")
    gave_up: bool = False
    t_end: float = float("nan")
    y_end: Optional[np.ndarray] = None
    stats: Dict[str, Any] = field(default_factory=dict, repr=False)
    cpu_seconds: float = float("nan")
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def found(self) -> bool:
        """A stable fixed point or periodic orbit was found."""
        return self.kind != "none"


@dataclass(eq=False, repr=False)
class Lyapunov(_Result):
    """A Lyapunov spectrum (`lyapunov`): from the attractor the shortcut found
    (`source` ``'periodic orbit'`` or ``'fixed point'``: exact exponents with
    error bars), else from the time average by re-orthonormalised tangent
    vectors (``'time average'``: batch-means standard errors).

    Attributes
    ----------
    source : str
        ``'time average'``, ``'periodic orbit'``, ``'fixed point'`` or ``'replicas'``
        (a ``lyapunov --replicas`` file).
    exponents : ndarray, shape (k,)
        Natural log per unit of tau (divide by ln 2 for the paper's Table 1
        units).
    stderr : ndarray, shape (k,)
        Batch-means standard errors (time average) or the attractor's error
        bars.
    zero_band : ndarray, shape (k,)
        |lambda_i| within it counts as 0 in the classification.
    classification : str
        ``'fixed point'``, ``'periodic'``, ``'quasi-periodic'``,
        ``'chaotic'`` or ``'hyper-chaotic'``.
    kaplan_yorke_dimension : float
    n_positive, n_zero, n_negative : int
    mean_divergence : float
        <tr J>, the sum the exponents obey (the sum rule).
    sum_rule_residual : float
        sum_i lambda_i - <tr J> (all 8 exponents; 0 by construction with
        ``last='trace'``; NaN with fewer).
    attractor : Attractor or None
        The shortcut's answer when it found one; `search` is the search's
        result whenever it ran (kind ``'none'`` when it found nothing).
    running_t, running : ndarray, shapes (R,), (R, k)
        The history: running estimates of the exponents (time average).
    block_means, block_edges : ndarray, shapes (B, k), (B + 1,)
        The batches behind the standard errors (time average).
    second_half : ndarray, shape (k,)
        The estimate from the window's second half (time average).
    mean_divergence_stderr, last_from_trace, last_from_trace_stderr,
    max_log_spread, saturated, t_start, t_end, intervals
        As in a ``lyapunov`` file (docs/hdf5-layout.md; time average).
    target_reached : bool
        The run ended by ``target_stderr`` before ``t_total`` (time average
        with a target; False otherwise).
    y_end : ndarray, shape (8,)
    model, settings, stats, cpu_seconds, attrs
    replicas : dict or None
        A ``lyapunov --replicas`` file's (source ``'replicas'``: exponents
        the replicas' mean, stderr their standard deviation / sqrt(R)):
        each replica's ``exponents``, ``stderr``, ``second_half`` (R, k),
        ``y0``, ``y_end`` (R, 8), ``mean_divergence`` (R), ...; the pooled
        ``stderr_batch_means``, ``stderr_ratio`` (k), ``t95``
        (docs/hdf5-layout.md).
    """

    kind: ClassVar[str] = "lyapunov"
    analysis: ClassVar[str] = "lyapunov"
    source: str
    exponents: np.ndarray
    stderr: np.ndarray
    zero_band: np.ndarray
    classification: str
    kaplan_yorke_dimension: float
    n_positive: int
    n_zero: int
    n_negative: int
    mean_divergence: float
    model: Model
    settings: Dict[str, Any]
    sum_rule_residual: float = float("nan")
    attractor: Optional[Attractor] = field(default=None, repr=False)
    search: Optional[Attractor] = field(default=None, repr=False)
    running_t: Optional[np.ndarray] = None
    running: Optional[np.ndarray] = None
    block_means: Optional[np.ndarray] = None
    block_edges: Optional[np.ndarray] = None
    second_half: Optional[np.ndarray] = None
    mean_divergence_stderr: float = float("nan")
    last_from_trace: float = float("nan")
    last_from_trace_stderr: float = float("nan")
    max_log_spread: float = float("nan")
    saturated: bool = False
    t_start: float = float("nan")
    t_end: float = float("nan")
    intervals: int = 0
    y_end: Optional[np.ndarray] = None
    stats: Dict[str, Any] = field(default_factory=dict, repr=False)
    transient_stats: Dict[str, Any] = field(default_factory=dict, repr=False)
    cpu_seconds: float = float("nan")
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)
    replicas: Optional[Dict[str, Any]] = field(default=None, repr=False)
    target_reached: bool = False

    @property
    def exponents_log2(self) -> np.ndarray:
        """The exponents divided by ln 2: the units the paper's Table 1 is
        printed in."""
        return self.exponents / np.log(2.0)


@dataclass(eq=False, repr=False)
class FixedPoint(_Result):
    """An equilibrium f(y*) = 0 (`fixed_point`) and the Jacobian's
    eigenvalues there.

    Attributes
    ----------
    y : ndarray, shape (8,)
        The fixed point; ``fp['X1']`` by name.
    eigenvalues : ndarray of complex, shape (8,)
        By decreasing real part: at a stable fixed point the real parts are
        the Lyapunov exponents.
    residual : float
        sum_i |f_i(y*)|.
    iterations : int
    normal_force : float
        N at the fixed point (> 0: in contact).
    mode : str or None
        The limit's mode there (``fixed_point(model_kind="nonsmooth")``:
        ``'slip+'``, ``'slip-'``, ``'free'``); None for the smooth model.
    model, settings, attrs
    """

    kind: ClassVar[str] = "fixed_point"
    analysis: ClassVar[str] = "fixed_point"
    y: np.ndarray
    eigenvalues: np.ndarray
    residual: float
    iterations: int
    normal_force: float
    model: Model
    settings: Dict[str, Any]
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)
    mode: Optional[str] = None

    @property
    def stable(self) -> bool:
        """Every eigenvalue has a negative real part."""
        return bool(self.eigenvalues.real[0] < 0)

    @property
    def columns(self) -> Tuple[str, ...]:
        return STATE

    def __getitem__(self, name: str) -> float:
        if name not in STATE:
            raise KeyError(f"{name!r} is not a state variable ({', '.join(STATE)})")
        return float(self.y[STATE.index(name)])


@dataclass(eq=False, repr=False)
class SpecialPoint:
    """A point of a `Continuation` branch where its stability changes.

    Attributes
    ----------
    type : str
        ``'fold'`` (a real eigenvalue through 0, a multiplier through +1,
        at a turning point of the parameter), ``'Hopf'`` (a complex pair
        of eigenvalues through the imaginary axis), ``'period doubling'``
        (a multiplier through -1), ``'Neimark-Sacker'`` (a complex pair of
        multipliers through the unit circle), ``'branch point'`` (through
        0 or +1 without a turning point).
    value : float
        The parameter there (located to ``bracket`` in arclength).
    x : ndarray, shape (8,)
        The state there (the point on the section, for orbits).
    period : float
        The orbit's period there (0 for equilibria).
    eigenvalue : complex
        The crossing eigenvalue or multiplier there.
    after : int
        It lies between the branch's points ``after`` and ``after + 1``.
    bracket : float
        The final bracket's arclength.
    changes : int
        Eigenvalues that changed side there (1 real, 2 a pair; more at a
        degenerate point).
    """

    type: str
    value: float
    x: np.ndarray
    period: float
    eigenvalue: complex
    after: int
    bracket: float
    changes: int

    def __repr__(self) -> str:
        return (f"SpecialPoint({self.type!r}, value={self.value!r}, "
                f"eigenvalue={self.eigenvalue!r}, after={self.after})")


@dataclass(eq=False, repr=False)
class Continuation(_StateColumns, _Result):
    """A branch of equilibria or periodic orbits followed through one
    parameter (`continuation`, or a ``stickslip continue`` file read by
    `load`): the points, their stability and the special points.

    Attributes
    ----------
    branch : str
        ``'equilibria'`` or ``'periodic'``.
    param : str
        The continued parameter.
    values : ndarray, shape (P,)
        Its value at each point, in branch order.
    x : ndarray, shape (P, 8)
        The equilibrium, or the orbit's point on the section V1 = 0 (its
        V1 is 0); ``c['X1']`` by name.
    period : ndarray, shape (P,)
        The orbit's period T (0 for equilibria).
    eigenvalues : ndarray of complex, shape (P, m)
        Equilibria: the Jacobian's 8 eigenvalues by decreasing real part;
        orbits: the 7 Floquet multipliers without the trivial one, by
        decreasing modulus (also as `multipliers`).
    n_unstable : ndarray of int, shape (P,)
        Eigenvalues with Re > 0, or multipliers with |mu| > 1.
    iterations : ndarray of int, shape (P,)
        The corrector's iterations.
    ds : ndarray, shape (P,)
        The arclength step that reached each point (0 at the first).
    points : list of SpecialPoint
        Where the stability changes, in branch order.
    end : str
        Why the branch ended: ``'parameter bound'``, ``'max points'``,
        ``'max period'``, ``'lost stability'`` (``stop_at_instability``),
        ``'failure'`` (see `end_message`).
    end_status : int
        The failure's library status (0 unless `end` is ``'failure'``).
    end_message : str
        Where and why the corrector failed ('' unless it did).
    crossings : int
        Crossings of the section per period (orbits; 0 for equilibria).
    segments : int
        The shooting segments of the orbits' Newton (1: single shooting).
    found : Attractor or None
        The attractor search's result, when the first point came from it.
    doubled : Continuation or None
        With ``switch_pd=True``: the doubled branch (``2 crossings``) from
        the branch's first period doubling, ``points[doubled_from]``; its
        file group is /continuation_doubled.
    doubled_from : int or None
        That period doubling's index in `points`.
    branches : list of Continuation
        This branch, then the doubled ones of a cascade (``cascade=N``, or
        a ``--cascade`` file), in the cascade's order; without one, this
        branch and `doubled` when there is one.
    parent, parent_point, depth : int or None, int or None, int
        A doubled branch of a cascade: its parent's index in the root's
        `branches`, the parent's special point it starts at, and its
        depth (2^depth k crossings; 0 for the root).
    cascade_switches : list of dict
        Every period doubling the cascade met: ``parent``, ``point``,
        ``branch`` (index in `branches`, -1 none), ``status``, ``skipped``
        (a bound), ``message``.
    cascade_settings : dict
        The cascade's bounds (``depth``, ``max_crossings``,
        ``max_branches``); empty without a cascade.
    model, settings, stats, cpu_seconds, attrs
        ``stats``: the return maps' counters summed (orbits).
    """

    _state_field: ClassVar[str] = "x"
    kind: ClassVar[str] = "continuation"
    analysis: ClassVar[str] = "continuation"
    branch: str
    param: str
    values: np.ndarray
    x: np.ndarray
    period: np.ndarray
    eigenvalues: np.ndarray
    n_unstable: np.ndarray
    iterations: np.ndarray
    ds: np.ndarray
    points: List[SpecialPoint]
    end: str
    model: Model
    settings: Dict[str, Any]
    end_status: int = 0
    end_message: str = ""
    crossings: int = 0
    segments: int = 1
    found: Optional["Attractor"] = field(default=None, repr=False)
    stats: Dict[str, Any] = field(default_factory=dict, repr=False)
    cpu_seconds: float = float("nan")
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)
    doubled: Optional["Continuation"] = field(default=None, repr=False)
    doubled_from: Optional[int] = None
    parent: Optional[int] = None
    parent_point: Optional[int] = None
    depth: int = 0
    cascade_branches: List["Continuation"] = field(default_factory=list, repr=False)
    cascade_switches: List[Dict[str, Any]] = field(default_factory=list, repr=False)
    cascade_settings: Dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def branches(self) -> List["Continuation"]:
        """This branch, then the cascade's doubled branches (or `doubled`)."""
        if self.cascade_branches:
            return [self] + list(self.cascade_branches)
        return [self] + ([self.doubled] if self.doubled is not None else [])

    @property
    def stable(self) -> np.ndarray:
        """Per point: no unstable eigenvalue or multiplier (bool array)."""
        return self.n_unstable == 0

    @property
    def multipliers(self) -> Optional[np.ndarray]:
        """The Floquet multipliers of a periodic branch (`eigenvalues`); None
        for equilibria."""
        return self.eigenvalues if self.branch == "periodic" else None

    def special(self, type: Optional[str] = None) -> List[SpecialPoint]:
        """The special points, or those of one type (``'Hopf'``, ...)."""
        return [p for p in self.points if type is None or p.type == type]


@dataclass(eq=False, repr=False)
class LyapunovSweep(_Result):
    """Lyapunov spectra over a line or grid of parameters (`lyapunov_sweep`,
    or a ``stickslip lyapunov-sweep`` file read by `load`).

    Attributes
    ----------
    params : tuple of str
        The swept parameters (one for a line, two for a map).
    values : tuple of ndarray
        Their values (p1, and p2 for a map).
    data : dict of ndarray
        Every dataset of ``/lyapunov_sweep`` by name (``lambda_max``,
        ``exponents``, ``kind``, ... : docs/hdf5-layout.md), shape (n1, k)
        or (n1, n2, k).
    failures : list of tuple
        ``(point, status name, message)`` of each failed point.
    records : ndarray, shape (n1 n2, R)
        The points' records (ss_analysis.h), what `save` writes from.
    model, settings, attrs
    """

    kind: ClassVar[str] = "lyapunov-sweep"
    analysis: ClassVar[str] = "lyapunov_sweep"
    params: Tuple[str, ...]
    values: Tuple[np.ndarray, ...]
    data: Dict[str, np.ndarray]
    model: Model
    settings: Dict[str, Any]
    failures: List[Tuple[int, str, str]] = field(default_factory=list)
    records: Optional[np.ndarray] = field(default=None, repr=False)
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]


@dataclass(eq=False, repr=False)
class Basins(_Result):
    """Where each start of a 2-D slice of initial conditions ends
    (`basins`): ss_basins.h's labels, settle times and attractors.

    Attributes
    ----------
    x, y : str
        The two varied state variables.
    data : dict of ndarray
        Per start, shaped (nx, ny) (random starts: (n, 1)): ``label`` (>= 0
        the attractor, -1 not settled by max_time, -2 the integrator
        failed), ``x``, ``y`` (the start's two varied components),
        ``t_settle`` (the transient's length, NaN if none), ``period``,
        ``t_end``, ``kind`` (0 not settled, 1 cycle, 2 equilibrium, -1
        failed), ``crossings_per_period``, ``crossings``, ``steps``,
        ``status``, ``cpu_seconds``; ``y_end`` (..., 8).
    attractors : list of dict
        In label order: ``kind`` ('cycle' or 'equilibrium'),
        ``crossings_per_period``, ``period``, ``point`` (its first start's
        last section point), ``min``, ``max``, ``mean`` (the fingerprint),
        ``first`` (that start's index), ``count``.
    transients : dict or None
        The statistics of the settle times (ss_transient_stats: ``mean``,
        ``mean_stderr``, ``median``, ``rate``, ``rate_stderr``, ``mle_mean``,
        ``mle_mean_stderr``, ``t_fit``, ``ks_sqrt_n``, counts) with the sorted
        ``lengths`` and the ``survival`` just after each; None when no start
        settled.
    records : ndarray or None
        The starts' records (ss_basins.h), what `save` writes from; read by
        `load`, rebuilt from the file, each settled start with its
        attractor's fingerprint (the file keeps only those), which gives the
        same labels and the same file.
    model, settings
    """

    kind: ClassVar[str] = "basins"
    analysis: ClassVar[str] = "basins"
    x: str
    y: str
    data: Dict[str, np.ndarray]
    attractors: List[Dict[str, Any]]
    transients: Optional[Dict[str, Any]]
    model: Model
    settings: Dict[str, Any]
    records: Optional[np.ndarray] = field(default=None, repr=False)
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]

    def __repr__(self) -> str:
        lab = self.data["label"]
        return (f"Basins(x={self.x!r}, y={self.y!r}, starts={lab.shape}, "
                f"attractors={len(self.attractors)}, unsettled={int((lab == -1).sum())}, "
                f"failed={int((lab == -2).sum())}, model={self.model!r})")

    @property
    def label(self) -> np.ndarray:
        """The attractor of each start (see `data`)."""
        return self.data["label"]

    @property
    def fractions(self) -> Dict[int, float]:
        """The share of the starts of each label (-1 and -2 included when any)."""
        lab = self.data["label"].ravel()
        return {int(v): float(np.mean(lab == v)) for v in np.unique(lab)}


@dataclass(eq=False, repr=False)
class Table1(_Result):
    """The Table 1 scene of ``stickslip reproduce`` (``table1.h5``, read by
    `load`): every dataset of ``/table1`` by name in `data`
    (docs/hdf5-layout.md)."""

    kind: ClassVar[str] = "table1"
    analysis: ClassVar[str] = "table1"
    data: Dict[str, np.ndarray]
    settings: Dict[str, Any]
    attrs: Dict[str, Any] = field(default_factory=dict, repr=False)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]

    def save(self, path):  # pragma: no cover - documented refusal
        raise NotImplementedError("table1.h5 is written by `stickslip reproduce`")
