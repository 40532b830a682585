"""A path to play back: joints by pose, which poses were reached, time stamps and the
reconfigurations, from a :class:`~eosma.ik.PathResult`, a (K, n) joint array or the
``path.csv`` that ``eosma path`` writes (columns ``index``, optional ``t_s``, ``success``,
``position_error_m``, ``rotation_error_rad``, ``step_rad`` or ``step_deg``, ``q1_rad`` … or
``q1_deg`` …, optional velocities and accelerations).

A CSV does not record the reconfigurations: they are found again from its joints as
:func:`eosma.solve_path` finds them, a step between poses over the step limits of
:func:`eosma.ik.path_limits.step_limits` (the time step × the URDF's velocity limits where
the file has time stamps and the chain velocity limits, else 7°).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eosma.ik.path_limits import over_limit, step_limits
from eosma.kinematics import Chain


@dataclass(frozen=True, eq=False)
class PathData:
    """``q`` (K, n) rad (NaN rows: not reached), ``success`` (K,), ``t`` (K,) s or None,
    ``reconfigurations``: the pose indices whose step from the previous pose is one."""

    q: np.ndarray
    success: np.ndarray
    t: np.ndarray | None
    reconfigurations: tuple[int, ...]

    @property
    def length(self) -> int:
        return int(self.q.shape[0])

    @property
    def dt(self) -> float | None:
        return None if self.t is None or self.length < 2 else float(self.t[1] - self.t[0])


def as_path(path, chain: Chain) -> PathData:
    """``path`` as :class:`PathData` for ``chain`` (module text)."""
    if isinstance(path, PathData):
        data = path
    elif isinstance(path, str | Path):
        data = read_path_csv(path, chain)
    elif hasattr(path, "reconfigurations") and hasattr(path, "success"):  # a PathResult
        q = np.asarray(path.q, dtype=float)
        data = PathData(q, np.asarray(path.success, dtype=bool),
                        None if path.t is None else np.asarray(path.t, dtype=float),
                        tuple(int(r.index) for r in path.reconfigurations))
    else:
        q = np.asarray(path, dtype=float)
        if q.ndim != 2 or q.shape[1] != chain.dof:
            raise ValueError(f"a path must be (K, {chain.dof}) joints for {chain.name}'s "
                             f"{chain.dof} joints, a PathResult or a path.csv file, got an "
                             f"array of shape {q.shape}")
        ok = np.isfinite(q).all(axis=1)
        data = PathData(q, ok, None, _reconfigurations(chain, q, None))
    if data.q.ndim != 2 or data.q.shape[1] != chain.dof or data.length == 0:
        raise ValueError(f"the path has joints of shape {data.q.shape}, {chain.name} has "
                         f"{chain.dof} joints")
    return data


def _reconfigurations(chain: Chain, q: np.ndarray, dt: float | None) -> tuple[int, ...]:
    limit, _ = step_limits(chain, dt, None)
    over = over_limit(np.diff(q, axis=0), limit)
    return tuple(int(i) + 1 for i in np.flatnonzero(over))


def read_path_csv(file: str | Path, chain: Chain) -> PathData:
    """The path of an ``eosma path`` CSV (module text); a ValueError names what is wrong."""
    try:
        with open(file, newline="") as fh:
            rows = list(csv.reader(fh))
    except UnicodeDecodeError:
        raise ValueError(f"{file}: not a text file (a path.csv of `eosma path`)") from None
    if not rows:
        raise ValueError(f"{file} is empty: give the path.csv that `eosma path` writes")
    header = [c.strip() for c in rows[0]]
    unit = "deg" if "q1_deg" in header else "rad"
    names = [f"q{j + 1}_{unit}" for j in range(chain.dof)]
    missing = [c for c in [*names, "success"] if c not in header]
    if missing:
        found = sum(c.startswith("q") and c.endswith(unit) and c[1:-4].isdigit()
                    for c in header)
        why = (f"joint columns for {found} joints, {chain.name} has {chain.dof}" if found
               else f"no column {missing[0]}")
        raise ValueError(f"{file}: {why} (give the path.csv of `eosma path` for this robot)")
    body = [r for r in rows[1:] if r]
    if not body:
        raise ValueError(f"{file} has a header and no rows")
    cols = [header.index(c) for c in names]
    try:
        q = np.array([[float(r[c]) for c in cols] for r in body])
        t = (np.array([float(r[header.index("t_s")]) for r in body])
             if "t_s" in header else None)
    except (ValueError, IndexError):
        raise ValueError(f"{file}: a row with a missing or non-numeric joint value") from None
    if unit == "deg":
        q = np.deg2rad(q)
    success = np.array([r[header.index("success")].strip().lower() == "true" for r in body])
    dt = None if t is None or t.size < 2 else float(t[1] - t[0])
    return PathData(q, success, t, _reconfigurations(chain, q, dt))
