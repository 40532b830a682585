"""Experiment specs as data: :class:`ExperimentSpec`, what decides an experiment's results, and
its parsing from a TOML-like mapping (the built-in specs and :func:`load_spec` are in
:mod:`eosma.bench.catalog`, what the algorithms resolve to in :mod:`eosma.bench.resolve`).

A TOML spec (every key but ``mode`` and ``algorithms`` optional)::

    name = "my-study"            # default: the file name
    robot = "paper7dof"          # a built-in arm, or the name of the URDF chain below
    urdf = "arm.urdf"            # a chain of a URDF file (relative to the TOML file) ...
    base_link = "base"           # ... from this link (default: the root) ...
    tip_link = "tool0"           # ... to this one (default: the only leaf)
    mode = "position"            # or "pose"
    seed = 2022
    runs = 1                     # runs per target and algorithm
    pop_size = 50                # default by mode (Table 3): 50 / 100
    max_iter = 500               # default by mode (Table 3): 500 / 1000
    budget = "iterations"        # the paper's protocol; "nfev": equal evaluations (below)
    success_threshold = 1e-6     # the paper's rule ...
    max_failures = 10            # ... with at most 10 failed runs per task
    metric = "euler"             # or "geodesic" (pose mode)
    algorithms = ["EOSMA", "SMA"]    # or tables: [[algorithms]] name, label, params

    [[goals]]                    # goals beside each target (a Position or Pose constraint),
    kind = "Axis"                # as in ``eosma solve --goals FILE``: here the tool's z axis
    local_axis = [0, 0, 1]       # points down, its roll free (mode = "position")
    direction = [0, 0, -1]

    [targets]
    count = 100                  # random targets (FK of uniform random joints) ...
    seed = 7                     # ... from this seed (default: the spec seed)
    file = "targets.json"        # or read them (JSON or CSV, relative to the TOML file)

``budget = "nfev"`` gives every metaheuristic the same evaluations per run, N·T =
``pop_size × max_iter``, as ``max_nfev``; its iterations are that budget divided by its
evaluations per iteration (EOSMA with q = 1: T/2), so that every schedule runs to its end.
eosma's own EOSMA-LM and MULTISTART-LM stop at their tolerance and keep their restart budget.

A bi-objective spec (``pareto_ik``: the paper's "Multi objective optimization") has one target,
Table 8's pose ``P1-mo`` / ``P2-mo`` (the paper's P1 / P2 of its multi-objective study, not
the P1 / P2 of its simulation) or six numbers, and no success rule::

    mode = "biobjective"
    runs = 20                    # independent runs per algorithm (default 20)
    pop_size = 100               # default 100, max_iter 1000, archive_size 100 (the paper's)
    archive_size = 100
    metric = "euler"             # Eq. 30 (the paper's), or "geodesic"
    ref = [1.695669, 2.524178]   # HV reference point; default: the paper's for P1 / P2
    algorithms = ["MOEOSMA", "NSGA-II"]

    [targets]
    pose = "P2-mo"               # or values = [0.5, -0.25, 0.75, 0, 0, 0]  (m, rad, Eq. 26)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from eosma.bench.arm import UrdfSource
from eosma.bench.errors import SpecError
from eosma.bench.spec_items import (
    MAX_TARGETS,
    MAX_TASKS,
    AlgorithmEntry,
    TargetSpec,
    canonical_algorithm,
    check_keys,
    integer,
    number,
    parse_goals,
)
from eosma.objectives import BIOBJECTIVE as MULTIOBJECTIVE
from eosma.objectives import METRICS, MODES
from eosma.paper import MO_ARCHIVE, MO_BUDGET, MO_RUNS, TABLE3

# Table 3's budgets and the multi-objective study's (eosma.paper)
PAPER_BUDGET = {**TABLE3, MULTIOBJECTIVE: MO_BUDGET}

BUDGETS = ("iterations", "nfev")  # the paper's N and T for all; or equal evaluations N·T
_TOP_KEYS = ("name", "robot", "urdf", "base_link", "tip_link", "urdf_sha256", "mode",
             "targets", "algorithms", "runs", "pop_size", "max_iter", "budget",
             "success_threshold", "max_failures", "metric", "seed", "archive_size", "ref",
             "goals")
# keys of single-objective specs only, and of bi-objective ones only
_SO_KEYS = ("success_threshold", "max_failures", "budget", "goals")
_MO_KEYS = ("archive_size", "ref")
_TARGET_KEYS = ("count", "seed", "file", "pose", "values")
T = TypeVar("T")


def _filled(value: T | None, name: str) -> T:
    if value is None:  # ref on a single-objective spec
        raise SpecError(f"{name} is not set in this spec")
    return value


def check_size(spec: ExperimentSpec, n_targets: int) -> None:
    """Refuse an experiment of more than :data:`MAX_TASKS` tasks, before anything is
    allocated for them."""
    n = n_targets * spec.runs * len(spec.algorithms)
    if n > MAX_TASKS:
        raise SpecError(f"{n_targets:,} targets × {spec.runs:,} runs × "
                        f"{len(spec.algorithms)} algorithms = {n:,} tasks, more than one "
                        f"experiment holds ({MAX_TASKS:,}); split it into several")


@dataclass(frozen=True)
class ExperimentSpec:
    """Everything that decides an experiment's results. ``pop_size`` / ``max_iter`` default
    to Table 3's values for the mode.

    Mode ``"biobjective"`` (``pareto_ik``): one single-pose target, multi-objective
    algorithms, ``archive_size`` (default 100) and the HV reference point ``ref`` (default:
    the paper's for its poses P1 / P2 with metric ``euler`` on its arm); ``success_threshold``,
    ``max_failures`` and ``budget`` do not apply. ``urdf``: the arm is that chain of a URDF
    file, named ``robot``. ``notes`` (not part of the spec's identity) says what a built-in
    spec left out.
    """

    name: str
    mode: str
    algorithms: tuple[AlgorithmEntry, ...]
    robot: str = "paper7dof"
    targets: TargetSpec = field(default_factory=TargetSpec)
    runs: int = 1
    pop_size: int | None = None
    max_iter: int | None = None
    success_threshold: float = 1e-6
    max_failures: int = 10
    metric: str = "euler"
    seed: int = 2022
    archive_size: int | None = None
    ref: tuple[float, float] | None = None
    budget: str = "iterations"
    urdf: UrdfSource | None = None
    goals: tuple[dict[str, Any], ...] = field(default=(), hash=False)
    notes: tuple[str, ...] = field(default=(), compare=False, repr=False)

    @property
    def multiobjective(self) -> bool:
        return self.mode == MULTIOBJECTIVE

    def __post_init__(self) -> None:
        from eosma.kinematics import robot_names

        if not isinstance(self.name, str) or not self.name.strip():
            raise SpecError("name must be a non-empty string")
        if self.mode not in MODES:
            raise SpecError(f"mode must be one of {', '.join(MODES)}, got {self.mode!r}")
        if self.urdf is not None:
            if not isinstance(self.urdf, UrdfSource):
                raise SpecError("urdf must be a UrdfSource (give a path in a TOML spec)")
        elif self.robot not in robot_names():
            raise SpecError(f"unknown robot {self.robot!r}; built-in robots: "
                            f"{', '.join(robot_names())}")
        if self.metric not in METRICS:
            raise SpecError(f"metric must be one of {', '.join(METRICS)}, got {self.metric!r}")
        if self.budget not in BUDGETS:
            raise SpecError(f"budget must be one of {', '.join(BUDGETS)}, got {self.budget!r}")
        if not self.algorithms:
            raise SpecError("a spec needs at least one algorithm")
        labels = [a.label for a in self.algorithms]
        duplicates = sorted({x for x in labels if labels.count(x) > 1})
        if duplicates:
            raise SpecError(f"algorithm labels must be unique; repeated: {', '.join(duplicates)}"
                            " (give each a label)")
        pop, iters = PAPER_BUDGET[self.mode]
        object.__setattr__(self, "pop_size", pop if self.pop_size is None else self.pop_size)
        object.__setattr__(self, "max_iter", iters if self.max_iter is None else self.max_iter)
        integer(self.pop_size, "pop_size", 2)
        integer(self.max_iter, "max_iter", 1)
        integer(self.runs, "runs", 1, MAX_TASKS)
        integer(self.max_failures, "max_failures", 1)
        integer(self.seed, "seed", 0)
        threshold = number(self.success_threshold, "success_threshold")
        if threshold <= 0:
            raise SpecError(f"success_threshold must be positive, got {threshold}")
        object.__setattr__(self, "success_threshold", threshold)
        if self.multiobjective:
            self._check_multiobjective()
        else:
            if self.archive_size is not None or self.ref is not None:
                raise SpecError("archive_size and ref are for mode = \"biobjective\"")
            if self.targets.single_pose:
                raise SpecError("targets.pose / targets.values are for mode = \"biobjective\"; "
                                "give a count or a file")
        if self.goals != ():  # a given list, even an empty one, is checked
            object.__setattr__(self, "goals", parse_goals(
                self.goals, self.chain(), self.mode, [a.method for a in self.algorithms]))
        n_targets = 1 if self.targets.single_pose else self.targets.count
        if n_targets is not None:
            check_size(self, n_targets)

    def _check_multiobjective(self) -> None:
        if self.budget != "iterations":
            raise SpecError('budget = "nfev" is for single-objective specs')
        if not self.targets.single_pose:
            raise SpecError('mode = "biobjective" takes one target: targets.pose = "P1" / "P2" '
                            "or targets.values = [x, y, z, α, β, γ] (m, rad)")
        if self.archive_size is None:
            object.__setattr__(self, "archive_size", MO_ARCHIVE)
        integer(self.archive_size, "archive_size", 1)
        ref = self.ref
        if ref is None:
            pose = paper_pose(self)
            if pose is None or self.metric != "euler":
                raise SpecError("give the HV reference point ref = [r1, r2] (the paper's is "
                                "the default only for its poses P1 / P2 on paper7dof with "
                                "metric euler)")
            from eosma.ik.pareto import PAPER_POSES

            ref = PAPER_POSES[pose][1]
        if not isinstance(ref, list | tuple) or len(ref) != 2:
            raise SpecError(f"ref must be two numbers [r1, r2], got {ref!r}")
        ref = (number(ref[0], "ref"), number(ref[1], "ref"))
        if min(ref) <= 0:
            raise SpecError(f"ref must be positive (errors are ≥ 0), got {list(ref)}")
        object.__setattr__(self, "ref", ref)

    # typed views of the fields __post_init__ fills in (None only as constructor arguments)
    @property
    def population(self) -> int:
        """``pop_size``, the mode's default filled in."""
        return _filled(self.pop_size, "pop_size")

    @property
    def iterations(self) -> int:
        """``max_iter``, the mode's default filled in."""
        return _filled(self.max_iter, "max_iter")

    @property
    def hv_ref(self) -> tuple[float, float]:
        """``ref``, the HV reference point of a bi-objective spec (the default filled in)."""
        return _filled(self.ref, "ref")

    @property
    def max_nfev(self) -> int | None:
        """Each metaheuristic run's evaluations under ``budget = "nfev"`` (N·T), else None."""
        return self.population * self.iterations if self.budget == "nfev" else None

    def chain(self):
        """The experiment's arm (:class:`~eosma.kinematics.Chain`)."""
        from eosma.bench.arm import experiment_chain

        return experiment_chain(self.robot, self.urdf)

    # ------------------------------------------------------------------ conversion
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, canonical: two specs with equal dicts give equal results (the keys of
        ``budget = "nfev"`` and of a URDF arm appear only when used, so that the stores of
        earlier specs keep their identity)."""
        extra = {} if self.urdf is None else self.urdf.to_dict()
        if self.multiobjective:
            return {"name": self.name, "robot": self.robot, **extra, "mode": self.mode,
                    "targets": self.targets.to_dict(),
                    "algorithms": [a.to_dict() for a in self.algorithms], "runs": self.runs,
                    "pop_size": self.pop_size, "max_iter": self.max_iter,
                    "archive_size": self.archive_size, "metric": self.metric,
                    "ref": list(self.hv_ref), "seed": self.seed}
        if self.budget != "iterations":
            extra["budget"] = self.budget
        if self.goals:
            extra["goals"] = [dict(g) for g in self.goals]
        return {"name": self.name, "robot": self.robot, **extra, "mode": self.mode,
                "targets": self.targets.to_dict(),
                "algorithms": [a.to_dict() for a in self.algorithms], "runs": self.runs,
                "pop_size": self.pop_size, "max_iter": self.max_iter,
                "success_threshold": self.success_threshold, "max_failures": self.max_failures,
                "metric": self.metric, "seed": self.seed}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, base_dir: Path | None = None,
                  default_name: str | None = None, stored: bool = False) -> ExperimentSpec:
        """A spec from a TOML-like mapping; unknown keys and bad values raise SpecError.
        ``stored``: the dict of :meth:`to_dict` from a store, taken with its algorithm names
        as they are."""
        if not isinstance(data, Mapping):
            raise SpecError("a spec must be a table")
        check_keys(data, _TOP_KEYS, "the spec")
        for key in ("mode", "algorithms"):
            if key not in data:
                raise SpecError(f"the spec needs {key!r}")
        multi = data["mode"] == MULTIOBJECTIVE
        wrong = [k for k in (_SO_KEYS if multi else _MO_KEYS) if k in data]
        if wrong:
            raise SpecError(f"{', '.join(wrong)} {'does' if len(wrong) == 1 else 'do'} not "
                            f"apply to mode {data['mode']!r}")
        items = data["algorithms"]
        if not isinstance(items, list):
            raise SpecError("algorithms must be a list of names or tables")
        algorithms = tuple(AlgorithmEntry.parse(item, f"algorithms[{i}]", multi, stored)
                           for i, item in enumerate(items))
        raw_targets = data.get("targets", {})
        if not isinstance(raw_targets, Mapping):
            raise SpecError("targets must be a table with count, seed or file")
        check_keys(raw_targets, _TARGET_KEYS, "targets")
        fields = {k: data[k] for k in ("robot", "runs", "pop_size", "max_iter", "max_failures",
                                       "metric", "seed", "archive_size", "ref", "budget",
                                       "goals")
                  if k in data}
        fields.update(_urdf_fields(data, base_dir))
        if "success_threshold" in data:
            fields["success_threshold"] = number(data["success_threshold"],
                                                  "success_threshold")
        if multi:
            fields.setdefault("runs", MO_RUNS)
        if raw_targets.get("pose") is not None or raw_targets.get("values") is not None:
            targets = TargetSpec(count=raw_targets.get("count"), seed=raw_targets.get("seed"),
                                 file=raw_targets.get("file"), pose=raw_targets.get("pose"),
                                 values=raw_targets.get("values"))
            return cls(name=data.get("name", default_name or "experiment"), mode=data["mode"],
                       algorithms=algorithms, targets=targets, **fields)
        file = raw_targets.get("file")
        if file is not None:
            if not isinstance(file, str) or not file:
                raise SpecError("targets.file must be a path")
            path = Path(file).expanduser()
            if not path.is_absolute() and base_dir is not None:
                path = base_dir / path
            file = str(path.resolve())
        count = raw_targets.get("count", None if file else 100)
        targets = TargetSpec(count=count, seed=raw_targets.get("seed"), file=file)
        return cls(name=data.get("name", default_name or "experiment"), mode=data["mode"],
                   algorithms=algorithms, targets=targets, **fields)

    # ------------------------------------------------------------------ overrides
    def with_overrides(self, *, algorithms: Sequence[str] | None = None,
                       targets: int | None = None, runs: int | None = None) -> ExperimentSpec:
        """A copy with the command-line overrides applied. ``algorithms``: labels of this spec
        (keeping their parameters) or registry names."""
        changes: dict[str, Any] = {}
        if algorithms is not None:
            by_label = {a.label.upper(): a for a in self.algorithms}
            chosen = []
            for name in algorithms:
                entry = by_label.get(name.strip().upper())
                if entry is None:
                    method = canonical_algorithm(name.strip(), self.multiobjective)
                    entry = AlgorithmEntry(method, method)
                chosen.append(entry)
            changes["algorithms"] = tuple(chosen)
            # notes on algorithms a built-in spec skipped no longer apply to a chosen list
            changes["notes"] = ()
        if targets is not None and self.multiobjective:
            raise SpecError("--targets does not apply to a bi-objective spec (one pose each)")
        if targets is not None:
            changes["targets"] = dataclasses.replace(self.targets,
                                                     count=integer(targets, "--targets", 1,
                                                                MAX_TARGETS))
        if runs is not None:
            changes["runs"] = integer(runs, "--runs", 1, MAX_TASKS)
        return dataclasses.replace(self, **changes)


def _urdf_fields(data: Mapping[str, Any], base_dir: Path | None) -> dict[str, Any]:
    """``urdf`` (with ``robot`` defaulting to the file's name) from a spec mapping: a path
    (relative to ``base_dir``) read now, or, from a store, the recorded source."""
    if "urdf" not in data:
        links = [k for k in ("base_link", "tip_link") if k in data]
        if links:
            raise SpecError(f"{' and '.join(links)} need a urdf file")
        return {}
    file = data["urdf"]
    if not isinstance(file, str) or not file:
        raise SpecError("urdf must be the path of a URDF file")
    base, tip = data.get("base_link"), data.get("tip_link")
    if data.get("urdf_sha256"):  # a stored spec: the source as recorded (checked at run time)
        source = UrdfSource(file, base, tip, str(data["urdf_sha256"]))
    else:
        path = Path(file).expanduser()
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        source = UrdfSource.read(path, base, tip)
    robot = data.get("robot", Path(file).stem)
    if not isinstance(robot, str) or not robot.strip():
        raise SpecError("robot (the URDF chain's name) must be a non-empty string")
    return {"urdf": source, "robot": robot}


def paper_pose(spec: ExperimentSpec) -> str | None:
    """``"P1"`` / ``"P2"`` when a bi-objective spec's target is that pose of the paper on its
    arm (given by name or by equal values), else None."""
    if not spec.targets.single_pose or spec.robot != "paper7dof":
        return None
    if spec.targets.pose is not None:
        return spec.targets.pose
    import numpy as np

    from eosma.ik.pareto import PAPER_POSES

    for name, (pose, _) in PAPER_POSES.items():
        if np.allclose(spec.targets.vector(), pose, rtol=0, atol=1e-9):
            return name
    return None
