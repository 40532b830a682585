"""The built-in experiment specs (the paper's scenarios on its arm and on real arms, each also
with equal evaluations, and its multi-objective study) and :func:`load_spec`, which finds a
spec by built-in name or reads a TOML file."""

from __future__ import annotations

import tomllib
from pathlib import Path

from eosma.bench.errors import SpecError
from eosma.bench.spec import MULTIOBJECTIVE, ExperimentSpec
from eosma.bench.spec_items import AlgorithmEntry, TargetSpec
from eosma.optim.registry import importable_algorithms
from eosma.paper import MO_ARCHIVE, MO_RUNS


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
                              runs=MO_RUNS, archive_size=MO_ARCHIVE, metric="euler",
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
