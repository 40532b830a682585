"""Targets of an experiment: random reachable ones (FK of uniform random joints inside the
limits) or loaded from a JSON / CSV file; saved the same way.

In memory: positions (n, 3) in position mode, 4×4 poses (n, 4, 4) in pose mode (metres), one
row of six numbers (x y z α β γ) for the single pose of a bi-objective spec.
Files hold one target per entry / row: 3 numbers (x y z), 6 numbers (x y z α β γ, Eq. 26
angles in rad, turned into a rotation matrix) or 16 numbers (a row-major 4×4 matrix); JSON is
a list of such entries (a 4×4 may be nested) or ``{"mode": ..., "targets": [...]}``, CSV may
start with one header row. Poses are saved as matrices (Eq. 26 angles do not always determine
the rotation). In position mode only the position of a pose is used.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from eosma.bench.errors import SpecError
from eosma.bench.seeds import targets_seed
from eosma.bench.spec import ExperimentSpec


def random_targets(robot, mode: str, count: int, seed: int) -> np.ndarray:
    """``count`` targets of ``robot`` (a built-in name or a Chain): FK of joints drawn
    uniformly inside the limits from ``seed``'s target stream. The first k targets do not
    depend on ``count``."""
    from eosma.kinematics import get_robot

    chain = get_robot(robot)
    Q = chain.random_q(np.random.default_rng(targets_seed(seed)), count)
    poses = chain.fk(Q)
    return np.ascontiguousarray(poses[:, :3, 3]) if mode == "position" else poses


def _as_target(values: np.ndarray, mode: str, where: str) -> np.ndarray:
    from eosma.ik.target import as_target

    if values.size == 16:
        values = values.reshape(4, 4)
    elif values.size not in (3, 6):
        raise SpecError(f"{where}: a target has 3, 6 or 16 numbers, got {values.size}")
    try:
        target = as_target(values)
    except ValueError as exc:
        raise SpecError(f"{where}: {exc}") from None
    if mode == "position":
        return target.position
    if not target.has_orientation:
        raise SpecError(f"{where}: pose mode needs a pose (6 or 16 numbers), got a position")
    return target.matrix


def _read_json(path: Path) -> list:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise SpecError(f"{path} is not valid JSON: {exc}") from None
    if isinstance(data, dict):
        if "targets" not in data:
            raise SpecError(f"{path}: a JSON object needs a 'targets' list")
        data = data["targets"]
    if not isinstance(data, list):
        raise SpecError(f"{path}: expected a list of targets")
    return data


def _read_csv(path: Path) -> list:
    rows = [r for r in csv.reader(path.read_text(encoding="utf-8").splitlines()) if r]
    if rows:
        try:
            [float(v) for v in rows[0]]
        except ValueError:
            rows = rows[1:]  # a header row
    return rows


def load_targets(path: str | Path, mode: str, count: int | None = None) -> np.ndarray:
    """Targets from a JSON or CSV file (the first ``count`` when given)."""
    path = Path(path)
    if path.suffix.lower() not in (".json", ".csv"):
        raise SpecError(f"targets file {path} must end in .json or .csv")
    try:
        entries = _read_json(path) if path.suffix.lower() == ".json" else _read_csv(path)
    except OSError as exc:
        raise SpecError(f"cannot read targets file {path}: {exc}") from None
    if count is not None:
        if len(entries) < count:
            raise SpecError(f"{path} holds {len(entries)} targets, fewer than the {count} asked")
        entries = entries[:count]
    if not entries:
        raise SpecError(f"{path} holds no targets")
    out = []
    for i, entry in enumerate(entries):
        where = f"{path.name}, target {i}"
        try:
            values = np.asarray(entry, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise SpecError(f"{where}: not a list of numbers") from None
        out.append(_as_target(values, mode, where))
    return np.stack(out)


def save_targets(path: str | Path, targets: np.ndarray, mode: str) -> None:
    """Write targets as JSON (``{"mode", "targets"}``) or CSV (header + one row each)."""
    path = Path(path)
    arr = np.asarray(targets, dtype=float)
    if path.suffix.lower() == ".json":
        path.write_text(json.dumps({"mode": mode, "targets": arr.tolist()}), encoding="utf-8")
    elif path.suffix.lower() == ".csv":
        header = (["x", "y", "z"] if mode == "position"
                  else [f"m{i}{j}" for i in range(4) for j in range(4)])
        with path.open("w", newline="", encoding="utf-8") as fh:
            writer = csv.writer(fh)
            writer.writerow(header)
            writer.writerows([[repr(float(v)) for v in row]
                              for row in arr.reshape(len(arr), -1)])
    else:
        raise SpecError(f"targets file {path} must end in .json or .csv")


def make_targets(spec: ExperimentSpec) -> np.ndarray:
    """The targets of ``spec``: from its file, or random from its targets seed; a
    single-pose target (bi-objective specs) as one row of six numbers (m, Eq. 26 angles in
    rad, kept as given: Eq. 30 compares these angles, which a matrix would not fix)."""
    if spec.targets.single_pose:
        return np.array([spec.targets.vector()], dtype=float)
    if spec.targets.file is not None:
        return load_targets(spec.targets.file, spec.mode, spec.targets.count)
    seed = spec.seed if spec.targets.seed is None else spec.targets.seed
    assert spec.targets.count is not None  # TargetSpec needs a count or a file
    return random_targets(spec.chain(), spec.mode, spec.targets.count, seed)
