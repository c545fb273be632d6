"""Reading `stickslip continue` files (HDF5): a branch of equilibria or
periodic orbits and its special points (docs/hdf5-layout.md, `continue`).

  /continuation/PARAM (P)        the continued parameter (the group's
                                 attribute `parameter` names it)
  /continuation/x (P x 8)        the equilibrium, or the orbit's point on the
                                 section V1 = 0 (attribute `columns`)
  /continuation/period (P)       0 for equilibria
  /continuation/eigenvalues_re/_im or multipliers_re/_im (P x m)
  /continuation/n_unstable, stable (P)
  /continuation/points/type (Q, attribute `names`), PARAM, x, period, ev_re,
                                 ev_im, after
  group attributes: branch (equilibria / periodic), crossings, end
  /continuation_doubled          (--switch-pd) the doubled branch, the same layout,
                                 and from_point, from_crossings
  /continuation_cascade/branch_I (--cascade) the cascade's other branches, the same
                                 layout, and parent, depth; switches/ the table

Read into one ContFile, without the engine (the plots and the report read
files only).  Raises ContFileError naming the file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .h5read import READ_ERRORS, open_file
from .state import NAMES as COLUMNS
from .trajio import _plain


class ContFileError(Exception):
    """A file that is missing, unreadable or not a continuation file; names it."""


@dataclass
class ContPoint:
    type: str          # "fold", "Hopf", "period doubling", "Neimark-Sacker", "branch point"
    value: float       # the parameter there
    x: np.ndarray      # (8,)
    period: float
    eigenvalue: complex
    after: int


@dataclass
class ContFile:
    path: Path
    attrs: dict
    group: dict
    param: str
    branch: str        # "equilibria" or "periodic"
    columns: tuple
    p: np.ndarray      # (P,)
    x: np.ndarray      # (P, 8)
    period: np.ndarray
    eigenvalues: np.ndarray   # complex (P, m)
    stable: np.ndarray        # bool (P,)
    points: list = field(default_factory=list)

    @property
    def crossings(self) -> int:
        return int(self.group.get("crossings", 0))

    @property
    def end(self) -> str:
        return str(self.group.get("end", "?"))

    def col(self, name: str) -> int:
        return self.columns.index(name)


def _ds(g, name, path, h5py):
    d = g.get(name)
    if not isinstance(d, h5py.Dataset):
        raise ContFileError(f"{path}: no {g.name}/{name} dataset")
    return d[()]


def read_continuation_branches(path) -> list:
    """The file's branch, and its doubled branch (`--switch-pd`:
    /continuation_doubled) after it when the file has one, then those of a
    `--cascade` file (/continuation_cascade/branch_I, I = 2, 3, ...: the
    cascade's order, each branch's `group` with its `parent` and `depth`)."""
    import h5py

    out = [read_continuation_file(path)]
    try:
        with h5py.File(path, "r") as f:
            has = isinstance(f.get("continuation_doubled"), h5py.Group)
            cg = f.get("continuation_cascade")
            n = int(cg.attrs.get("branches", 0)) if isinstance(cg, h5py.Group) else 0
    except READ_ERRORS as e:
        raise ContFileError(f"{path}: cannot read ({e})") from None
    if has:
        out.append(read_continuation_file(path, group="continuation_doubled"))
    for i in range(2, n):
        out.append(read_continuation_file(path, group=f"continuation_cascade/branch_{i}"))
    return out


def read_continuation_file(path, group: str = "continuation") -> ContFile:
    """One branch: /continuation, or with group="continuation_doubled" the
    doubled branch of `--switch-pd`."""
    import h5py  # here, so `--help` works without touching HDF5

    path = Path(path)
    f = open_file(path, ContFileError)
    try:
        with f:
            g = f.get(group)
            if not isinstance(g, h5py.Group):
                raise ContFileError(f"{path}: no /{group} group" + (
                    " (not a file of `stickslip continue`)" if group == "continuation"
                    else ""))
            ga = {k: _plain(v) for k, v in g.attrs.items()}
            param = str(ga.get("parameter", "v0"))
            branch = str(ga.get("branch", ""))
            if branch not in ("equilibria", "periodic"):
                raise ContFileError(f"{path}: /{group} branch {branch!r} is neither "
                                    "'equilibria' nor 'periodic'")
            ev = "eigenvalues" if branch == "equilibria" else "multipliers"
            p = _ds(g, param, path, h5py).astype(float)
            x = _ds(g, "x", path, h5py).astype(float)
            n = p.shape[0] if p.ndim == 1 else -1
            cols = g["x"].attrs.get("columns")
            cols = tuple(str(c) for c in _plain(cols)) if cols is not None else COLUMNS
            if n < 1 or x.shape != (n, len(cols)):
                raise ContFileError(f"{path}: /{group}/x {x.shape} does not match "
                                    f"{n} points of {param} with {len(cols)} columns")
            re, im = _ds(g, ev + "_re", path, h5py), _ds(g, ev + "_im", path, h5py)
            period = _ds(g, "period", path, h5py).astype(float)
            stable = _ds(g, "stable", path, h5py).astype(bool)
            if re.shape != im.shape or re.shape[0] != n or period.shape != (n,) \
                    or stable.shape != (n,):
                raise ContFileError(f"{path}: the datasets of /{group} do not match "
                                    f"its {n} points")
            if not (np.all(np.isfinite(p)) and np.all(np.isfinite(x))):
                raise ContFileError(f"{path}: NaN or infinite values on the branch")
            points = []
            pg = g.get("points")
            if isinstance(pg, h5py.Group) and isinstance(pg.get(param), h5py.Dataset):
                pv = pg[param][()]
                names = _plain(pg["type"].attrs["names"]) if "names" in pg["type"].attrs \
                    else []
                names = [names] if isinstance(names, str) else list(names)
                px, pp = pg["x"][()], pg["period"][()]
                pre, pim, after = pg["ev_re"][()], pg["ev_im"][()], pg["after"][()]
                if len(names) != len(pv):
                    raise ContFileError(f"{path}: {len(pv)} special points but "
                                        f"{len(names)} type names")
                for i in range(len(pv)):
                    points.append(ContPoint(type=str(names[i]), value=float(pv[i]),
                                            x=np.asarray(px[i], dtype=float),
                                            period=float(pp[i]),
                                            eigenvalue=complex(pre[i], pim[i]),
                                            after=int(after[i])))
            return ContFile(path=path, attrs={k: _plain(v) for k, v in f.attrs.items()},
                            group=ga, param=param, branch=branch, columns=cols, p=p, x=x,
                            period=period, eigenvalues=re + 1j * im, stable=stable,
                            points=points)
    except ContFileError:
        raise
    except READ_ERRORS as e:
        raise ContFileError(f"{path}: cannot read ({e})") from None
