"""Experiment specs as data: the built-in ``scenario1`` / ``scenario2`` (single-objective) and
``mo-p1`` / ``mo-p2`` (bi-objective) of the paper, and user specs from TOML files.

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
import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from eosma.bench.arm import UrdfSource
from eosma.bench.errors import SpecError
from eosma.objectives import BIOBJECTIVE as MULTIOBJECTIVE
from eosma.objectives import METRICS, MODES
from eosma.optim.registry import importable_algorithms
from eosma.paper import MO_ARCHIVE, MO_BUDGET, MO_RUNS, TABLE3

# Table 3's budgets and the multi-objective study's (eosma.paper)
PAPER_BUDGET = {**TABLE3, MULTIOBJECTIVE: MO_BUDGET}
PAPER_ARCHIVE = MO_ARCHIVE
PAPER_MO_RUNS = MO_RUNS
RESERVED_PARAMS = ("pop_size", "max_iter", "archive_size")

BUDGETS = ("iterations", "nfev")  # the paper's N and T for all; or equal evaluations N·T
_TOP_KEYS = ("name", "robot", "urdf", "base_link", "tip_link", "urdf_sha256", "mode",
             "targets", "algorithms", "runs", "pop_size", "max_iter", "budget",
             "success_threshold", "max_failures", "metric", "seed", "archive_size", "ref")
# keys of single-objective specs only, and of bi-objective ones only
_SO_KEYS = ("success_threshold", "max_failures", "budget")
_MO_KEYS = ("archive_size", "ref")
_TARGET_KEYS = ("count", "seed", "file", "pose", "values")
_ALGORITHM_KEYS = ("name", "label", "params")


# What one experiment may hold: its targets and tasks live in memory in the parent
MAX_TARGETS = 1_000_000
MAX_TASKS = 2_000_000


def _int(value: Any, what: str, minimum: int, maximum: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise SpecError(f"{what} must be an integer, got {value!r}")
    if value < minimum:
        raise SpecError(f"{what} must be at least {minimum}, got {value}")
    if maximum is not None and value > maximum:
        raise SpecError(f"{what} must be at most {maximum:,}, got {value:,}")
    return value


def check_size(spec: ExperimentSpec, n_targets: int) -> None:
    """Refuse an experiment of more than :data:`MAX_TASKS` tasks, before anything is
    allocated for them."""
    n = n_targets * spec.runs * len(spec.algorithms)
    if n > MAX_TASKS:
        raise SpecError(f"{n_targets:,} targets × {spec.runs:,} runs × "
                        f"{len(spec.algorithms)} algorithms = {n:,} tasks, more than one "
                        f"experiment holds ({MAX_TASKS:,}); split it into several")


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise SpecError(f"{what} must be a finite number, got {value!r}")
    return float(value)


def _check_keys(data: Mapping[str, Any], allowed: Sequence[str], where: str) -> None:
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        raise SpecError(f"unknown key{'s' if len(unknown) > 1 else ''} {', '.join(unknown)} in "
                        f"{where}; allowed: {', '.join(allowed)}")


def canonical_algorithm(name: Any, multiobjective: bool = False) -> str:
    """The registry's spelling of a single-objective IK method (eosma's EOSMA-LM or an
    algorithm of the registry) or, with ``multiobjective``, a multi-objective algorithm
    (eosma's MOEOSMA-LM included), or a :class:`SpecError`."""
    from eosma.ik.methods import ik_method_names
    from eosma.ik.pareto import HYBRID
    from eosma.optim import algorithm_names

    names = ([*algorithm_names(multiobjective=True), HYBRID] if multiobjective
             else ik_method_names())
    if not isinstance(name, str):
        raise SpecError(f"algorithm name must be a string, got {name!r}")
    found = {n.upper(): n for n in names}.get(name.upper())
    if found is None:
        kind = "multi-objective" if multiobjective else "single-objective"
        raise SpecError(f"unknown algorithm {name!r}; available ({kind}): {', '.join(names)}")
    return found


@dataclass(frozen=True)
class AlgorithmEntry:
    """One algorithm of a spec: registry ``method``, unique ``label``, parameter overrides."""

    method: str
    label: str
    params: Mapping[str, float] = field(default_factory=dict)

    @classmethod
    def parse(cls, item: Any, where: str, multiobjective: bool = False,
              stored: bool = False) -> AlgorithmEntry:
        """An entry from a name or a table; ``stored``: from a store, whose names are
        canonical already (so a report needs no plugin that ran the study)."""
        def canonical(name: Any) -> str:
            if stored and isinstance(name, str):
                return name
            return canonical_algorithm(name, multiobjective)

        if isinstance(item, str):
            method = canonical(item)
            return cls(method, method)
        if not isinstance(item, Mapping):
            raise SpecError(f"{where} must be a name or a table with name, label, params")
        _check_keys(item, _ALGORITHM_KEYS, where)
        if "name" not in item:
            raise SpecError(f"{where} needs a name")
        method = canonical(item["name"])
        label = item.get("label", method)
        if not isinstance(label, str) or not label.strip() or label != label.strip():
            raise SpecError(f"{where}: label must be a non-empty string without outer spaces")
        params = item.get("params", {})
        if not isinstance(params, Mapping):
            raise SpecError(f"{where}: params must be a table of numbers")
        clean = {}
        for key, value in params.items():
            if key in RESERVED_PARAMS:
                raise SpecError(f"{where}: {key} is set for the whole spec, not per algorithm")
            clean[str(key)] = _number(value, f"{where}: params.{key}")
        return cls(method, label, dict(sorted(clean.items())))

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.method, "label": self.label, "params": dict(self.params)}


@dataclass(frozen=True)
class TargetSpec:
    """Random targets (``count`` from ``seed``, default the spec seed) or a targets ``file``
    (of which the first ``count`` are used, all when ``count`` is None); or, for bi-objective
    specs, one pose: the paper's ``pose`` (``"P1"`` / ``"P2"``) or six ``values`` (x y z in
    m, Eq. 26 angles α β γ in rad)."""

    count: int | None = 100
    seed: int | None = None
    file: str | None = None
    pose: str | None = None
    values: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if self.single_pose:
            if (self.count, self.seed, self.file) != (None, None, None):
                raise SpecError("targets: a pose or values is one target; give no count, "
                                "seed or file with it")
            if self.pose is not None and self.values is not None:
                raise SpecError("targets: give a pose name or values, not both")
            if self.pose is not None:
                from eosma.ik.pareto import PAPER_POSES

                # "P2-mo" names Table 8's P2 apart from the simulation's P2 (P2-sim)
                name = str(self.pose).upper().removesuffix("-MO")
                found = {n.upper(): n for n in PAPER_POSES}.get(name)
                if not isinstance(self.pose, str) or found is None:
                    raise SpecError(f"targets.pose must be one of the paper's poses "
                                    f"{', '.join(f'{p}-mo' for p in PAPER_POSES)} (Table 8; "
                                    f"also written {', '.join(PAPER_POSES)}), got "
                                    f"{self.pose!r}")
                object.__setattr__(self, "pose", found)
            else:
                if not isinstance(self.values, list | tuple) or len(self.values) != 6:
                    raise SpecError("targets.values must be 6 numbers: x y z (m) and the "
                                    "Eq. 26 angles α β γ (rad)")
                object.__setattr__(self, "values", tuple(
                    _number(v, "targets.values") for v in self.values))
            return
        if self.count is not None:
            _int(self.count, "targets.count", 1, MAX_TARGETS)
        elif self.file is None:
            raise SpecError("targets need a count or a file")
        if self.seed is not None:
            _int(self.seed, "targets.seed", 0)
        if self.file is not None and self.seed is not None:
            raise SpecError("targets: give a seed (random targets) or a file, not both")

    @property
    def single_pose(self) -> bool:
        """One pose given by name or values (the bi-objective experiments' target)."""
        return self.pose is not None or self.values is not None

    def vector(self) -> tuple[float, ...]:
        """The six numbers of a single-pose target (m, rad)."""
        if self.values is not None:
            return self.values
        from eosma.ik.pareto import PAPER_POSES

        return tuple(float(v) for v in PAPER_POSES[self.pose][0])

    def to_dict(self) -> dict[str, Any]:
        if self.single_pose:
            return {"pose": self.pose,
                    "values": None if self.values is None else list(self.values)}
        return {"count": self.count, "seed": self.seed, "file": self.file}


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
        _int(self.pop_size, "pop_size", 2)
        _int(self.max_iter, "max_iter", 1)
        _int(self.runs, "runs", 1, MAX_TASKS)
        _int(self.max_failures, "max_failures", 1)
        _int(self.seed, "seed", 0)
        threshold = _number(self.success_threshold, "success_threshold")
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
        if self.targets.single_pose or self.targets.count is not None:
            check_size(self, 1 if self.targets.single_pose else self.targets.count)

    def _check_multiobjective(self) -> None:
        if self.budget != "iterations":
            raise SpecError('budget = "nfev" is for single-objective specs')
        if not self.targets.single_pose:
            raise SpecError('mode = "biobjective" takes one target: targets.pose = "P1" / "P2" '
                            "or targets.values = [x, y, z, α, β, γ] (m, rad)")
        if self.archive_size is None:
            object.__setattr__(self, "archive_size", PAPER_ARCHIVE)
        _int(self.archive_size, "archive_size", 1)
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
        ref = tuple(_number(v, "ref") for v in ref)
        if min(ref) <= 0:
            raise SpecError(f"ref must be positive (errors are ≥ 0), got {list(ref)}")
        object.__setattr__(self, "ref", ref)

    @property
    def max_nfev(self) -> int | None:
        """Each metaheuristic run's evaluations under ``budget = "nfev"`` (N·T), else None."""
        return self.pop_size * self.max_iter if self.budget == "nfev" else None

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
                    "ref": list(self.ref), "seed": self.seed}
        if self.budget != "iterations":
            extra["budget"] = self.budget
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
        _check_keys(data, _TOP_KEYS, "the spec")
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
        _check_keys(raw_targets, _TARGET_KEYS, "targets")
        fields = {k: data[k] for k in ("robot", "runs", "pop_size", "max_iter", "max_failures",
                                       "metric", "seed", "archive_size", "ref", "budget")
                  if k in data}
        fields.update(_urdf_fields(data, base_dir))
        if "success_threshold" in data:
            fields["success_threshold"] = _number(data["success_threshold"],
                                                  "success_threshold")
        if multi:
            fields.setdefault("runs", PAPER_MO_RUNS)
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
                                                     count=_int(targets, "--targets", 1,
                                                                MAX_TARGETS))
        if runs is not None:
            changes["runs"] = _int(runs, "--runs", 1, MAX_TASKS)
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


def _all_single_objective() -> tuple[AlgorithmEntry, ...]:
    from eosma.optim import algorithm_names

    return tuple(AlgorithmEntry(n, n)
                 for n in algorithm_names(multiobjective=False, builtin=True))


def builtin_spec(name: str) -> ExperimentSpec:
    """``scenario1`` (position) or ``scenario2`` (pose): every single-objective algorithm of
    the registry, 100 random targets, one run each, Table 3's budget, the paper's rule;
    ``scenario1-panda``, ``scenario2-iiwa14``, …: the same on a real arm, with the geodesic
    rotation error (Eq. 30 scores some wrong rotations zero); ``…-equal-nfev``: each of those
    with ``budget = "nfev"``, N·T evaluations for every algorithm.
    ``mo-p1`` / ``mo-p2``: every multi-objective algorithm of the registry whose module
    imports (the others are skipped, with a note in ``notes``), the published-code variants
    of MOSMA (the paper's ref. 35) and MOALO (labels ``MOSMA-code``, ``MOALO-code``), and
    eosma's MOEOSMA-LM, on the paper's pose P1 / P2,
    20 runs, N = 100, 1000 iterations, archive 100, metric euler (Eq. 30), the paper's HV
    reference point."""
    modes = {"scenario1": "position", "scenario2": "pose"}
    poses = {"mo-p1": "P1", "mo-p2": "P2"}
    if name in poses:
        names, notes = importable_algorithms(multiobjective=True, builtin=True)
        if not names:
            raise SpecError(f"{name}: no multi-objective algorithm can be imported; "
                            + "; ".join(notes))
        from eosma.ik.pareto import HYBRID, HYBRID_BASE

        entries = [AlgorithmEntry(n, n) for n in names]
        # the authors' published codes where they differ from their papers' text
        entries += [AlgorithmEntry(n, f"{n}-code", {"code_variant": 1.0})
                    for n in CODE_VARIANTS if n in names]
        if HYBRID_BASE in names:  # eosma's hybrid, beside the paper's algorithms
            entries.append(AlgorithmEntry(HYBRID, HYBRID))
        return ExperimentSpec(name=name, mode=MULTIOBJECTIVE, algorithms=tuple(entries),
                              targets=TargetSpec(count=None, pose=poses[name]),
                              runs=PAPER_MO_RUNS, archive_size=PAPER_ARCHIVE, metric="euler",
                              notes=tuple(notes))
    if name not in BUILTIN:
        raise SpecError(f"unknown built-in spec {name!r}; built-in: {', '.join(BUILTIN)}")
    base, equal = (name.removesuffix(EQUAL_NFEV), True) if name.endswith(EQUAL_NFEV) else (
        name, False)
    scenario, _, robot = base.partition("-")
    budget = "nfev" if equal else "iterations"
    if not robot:  # the paper's arm and its Eq. 30 metric
        return ExperimentSpec(name=name, mode=modes[scenario], budget=budget,
                              algorithms=_all_single_objective(), targets=TargetSpec(count=100),
                              runs=1)
    return ExperimentSpec(name=name, robot=robot, mode=modes[scenario], metric="geodesic",
                          budget=budget, algorithms=_all_single_objective(),
                          targets=TargetSpec(count=100), runs=1)


# The paper's scenarios on its arm, the same on real arms (geodesic rotation error), each also
# with equal evaluations per run (budget = "nfev"), and the paper's multi-objective study
REAL_ARMS = ("panda", "iiwa14")
EQUAL_NFEV = "-equal-nfev"
_SCENARIOS = ("scenario1", "scenario2",
              *(f"scenario{k}-{arm}" for arm in REAL_ARMS for k in (1, 2)))
BUILTIN = (*_SCENARIOS, *(f"{s}{EQUAL_NFEV}" for s in _SCENARIOS), "mo-p1", "mo-p2")
CODE_VARIANTS = ("MOSMA", "MOALO")  # ``code_variant = 1``: the authors' MATLAB code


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
        if np.allclose(spec.targets.values, pose, rtol=0, atol=1e-9):
            return name
    return None


def load_spec(ref: str | Path) -> ExperimentSpec:
    """A built-in spec by name, or a spec from a TOML file."""
    if str(ref) in BUILTIN:
        return builtin_spec(str(ref))
    path = Path(ref).expanduser()
    if not path.is_file():
        raise SpecError(f"no built-in spec or file {str(ref)!r}; built-in specs: "
                        f"{', '.join(BUILTIN)}, or give a .toml file")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"cannot read {path}: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{path} is not valid TOML: {exc}") from None
    try:
        return ExperimentSpec.from_dict(data, base_dir=path.parent.resolve(),
                                        default_name=path.stem)
    except SpecError as exc:
        raise SpecError(f"{path}: {exc}") from None


def resolve_algorithms(spec: ExperimentSpec) -> dict[str, Any]:
    """Label → loaded :class:`~eosma.optim.base.AlgorithmSpec` (or, for eosma's own IK methods
    EOSMA-LM and MULTISTART-LM, the :class:`~eosma.ik.methods.IKMethod`), after checking that
    each module loads, each
    parameter override names a parameter of its algorithm and lies in its domain, and the
    population is large enough for it."""
    from eosma.ik.methods import OWN_METHODS
    from eosma.ik.pareto import HYBRID, HYBRID_BASE
    from eosma.optim import get_algorithm
    from eosma.optim.base import ARCHIVE_SIZE

    loaded = {}
    for entry in spec.algorithms:
        own = not spec.multiobjective and entry.method.upper() in OWN_METHODS
        if own:  # eosma's own IK methods: no algorithm parameters
            method = OWN_METHODS[entry.method.upper()]
            if entry.params:
                raise SpecError(f"{entry.label}: {method.name} takes no parameter overrides")
            if spec.metric != "geodesic" and spec.mode == "pose":
                raise SpecError(f"{entry.label}: {method.name} refines the geodesic rotation "
                                f"error; give the spec metric = \"geodesic\"")
            loaded[entry.label] = method
            continue
        hybrid = spec.multiobjective and entry.method.upper() == HYBRID
        try:
            algo = get_algorithm(HYBRID_BASE if hybrid else entry.method)
        except ImportError as exc:
            raise SpecError(f"algorithm {entry.method} is registered but cannot be loaded "
                            f"({exc}); leave it out with --algorithms") from None
        unknown = sorted(set(entry.params) - set(algo.params))
        if unknown:
            raise SpecError(f"{entry.label}: {algo.name} has no parameter "
                            f"{', '.join(unknown)}; parameters: {', '.join(algo.params)}")
        if spec.pop_size < algo.min_pop_size:
            raise SpecError(f"{entry.label}: {algo.name} needs pop_size ≥ {algo.min_pop_size}, "
                            f"the spec has {spec.pop_size}")
        try:  # every value in its domain before any worker starts
            max_iter = spec.max_iter
            if spec.max_nfev is not None:
                from eosma.ik.paper_rule import equal_nfev_iterations

                max_iter = equal_nfev_iterations(algo.name, spec.mode, spec.pop_size,
                                                 spec.max_nfev, **entry.params)
            algo.resolve(None, {"pop_size": spec.pop_size, "max_iter": max_iter,
                                **entry.params})
            if spec.multiobjective:
                algo.check("archive_size", spec.archive_size, ARCHIVE_SIZE)
        except (TypeError, ValueError) as exc:
            raise SpecError(f"{entry.label}: {exc}") from None
        loaded[entry.label] = algo
    return loaded


def resolved_params(spec: ExperimentSpec) -> dict[str, dict[str, Any]]:
    """Label → every setting its runs use, for a multi-objective spec (pareto_ik: no preset,
    the spec's budget and archive). Single-objective rows carry the settings their IK method
    reports it ran with (``IKResult.settings``), so nothing is derived here for them."""
    out: dict[str, dict[str, Any]] = {}
    if not spec.multiobjective:
        return out
    for entry, algo in zip(spec.algorithms, resolve_algorithms(spec).values(), strict=True):
        settings = algo.resolve(None, {"pop_size": spec.pop_size, "max_iter": spec.max_iter,
                                       **entry.params})
        out[entry.label] = {"preset": None, **settings, "archive_size": spec.archive_size}
    return out
