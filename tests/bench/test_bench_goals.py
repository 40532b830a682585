"""Study specs with a ``goals`` table: parsed and checked like ``eosma solve --goals``, part of
the spec's identity, and run beside every target."""

from __future__ import annotations

import numpy as np
import pytest

from eosma.bench.catalog import load_spec
from eosma.bench.errors import SpecError
from eosma.bench.runner import all_tasks, run_experiment, settings_of
from eosma.bench.spec import ExperimentSpec
from eosma.bench.store import Store
from eosma.bench.targets import make_targets, save_targets
from eosma.bench.worker import run_task
from eosma.kinematics import get_robot

AXIS_DOWN = {"kind": "axis", "local_axis": [0, 0, 1], "direction": [0, 0, -1], "cone": 0.6}
SPEC = {"name": "goal-study", "robot": "panda", "mode": "position", "metric": "geodesic",
        "seed": 5, "runs": 1, "targets": {"count": 6}, "algorithms": ["EOSMA-LM"],
        "goals": [AXIS_DOWN]}

TOML = """
name = "axis-down"
robot = "panda"
mode = "position"
metric = "geodesic"
algorithms = ["EOSMA-LM", "EOSMA"]

[targets]
count = 3

[[goals]]
kind = "Axis"
local_axis = [0, 0, 1]
direction = [0, 0, -1]

[[goals]]
kind = "Position"
p = [0.4, 0.0, 0.4]
box = [0.3, 0.3, 0.3]
"""


def test_a_toml_goals_table_is_read_canonical_and_round_trips(tmp_path):
    path = tmp_path / "axis.toml"
    path.write_text(TOML)
    spec = load_spec(str(path))
    assert spec.goals == ({"kind": "Axis", "local_axis": [0.0, 0.0, 1.0],
                           "direction": [0.0, 0.0, -1.0]},
                          {"kind": "Position", "p": [0.4, 0.0, 0.4], "box": [0.3, 0.3, 0.3]})
    data = spec.to_dict()
    assert data["goals"] == [dict(g) for g in spec.goals]
    again = ExperimentSpec.from_dict(data, stored=True)
    assert again == spec and again.to_dict() == data


def test_goals_are_part_of_the_spec_identity():
    with_goals = ExperimentSpec.from_dict(SPEC)
    without = ExperimentSpec.from_dict({k: v for k, v in SPEC.items() if k != "goals"})
    other = ExperimentSpec.from_dict({**SPEC, "goals": [{**AXIS_DOWN, "cone": 0.5}]})
    assert "goals" not in without.to_dict()  # the stores of earlier specs keep their identity
    assert len({str(s.to_dict()) for s in (with_goals, without, other)}) == 3


@pytest.mark.parametrize(("goals", "message"), [
    ([{"kind": "Twist"}], "unknown kind 'Twist'; the kinds are Pose, Position"),
    ([{"kind": "Axis", "local_axis": [0, 0, 1]}], r"goals\[0\] \(Axis\) needs direction"),
    ([{"kind": "Posture", "q": [0.0, 0.0]}], r"goals\[0\] \(Posture\).*7"),
    ([AXIS_DOWN, {"kind": "Axis", "local_axis": [0, 0, 1], "direction": [0, 0, 0]}],
     r"goals\[1\] \(Axis\).*non-zero direction"),
    ([{"kind": "Manipulability"}], "EOSMA does not take costs; methods that do: EOSMA-LM"),
    ([], "non-empty list of tables"),
    ({"kind": "Axis"}, "non-empty list of tables"),
])
def test_bad_goal_tables_get_one_clear_error(goals, message):
    with pytest.raises(SpecError, match=message):
        ExperimentSpec.from_dict({**SPEC, "algorithms": ["EOSMA-LM", "EOSMA"], "goals": goals})


def test_goals_are_for_single_objective_specs():
    with pytest.raises(SpecError, match="goals does not apply to mode 'biobjective'"):
        ExperimentSpec.from_dict({"mode": "biobjective", "algorithms": ["MOEOSMA"],
                                  "targets": {"pose": "P1-mo"}, "goals": [AXIS_DOWN]})


def _open_positions(arm, count: int, seed: int) -> np.ndarray:
    """Tool positions of random joints inside the limits whose tool z axis is within 0.3 rad of
    straight down: each can be reached within the spec's 0.6 rad cone."""
    rng = np.random.default_rng(seed)
    found = []
    while len(found) < count:
        T = arm.fk(arm.random_q(rng))
        if T[2, 2] <= -np.cos(0.3):
            found.append(T[:3, 3])
    return np.array(found)


def test_a_goal_study_solves_each_target_with_its_goals(tmp_path):
    arm = get_robot("panda")
    save_targets(tmp_path / "targets.json", _open_positions(arm, 6, 3), "position")
    spec = ExperimentSpec.from_dict({**SPEC, "targets": {"file": "targets.json"}},
                                    base_dir=tmp_path)
    summary = run_experiment(spec, tmp_path, workers=1)
    assert summary.done_now == 6 and not summary.errors
    with Store.open(tmp_path) as store:
        rows = store.results()
    targets = make_targets(spec)
    solved = 0
    for r in rows:
        T = arm.fk(np.asarray(r["q"]))
        tilt = np.arccos(np.clip(-T[2, 2], -1.0, 1.0))  # the tool's z axis from straight down
        holds = (np.linalg.norm(T[:3, 3] - targets[r["target"]]) <= 1e-9 and tilt <= 0.6 + 1e-9
                 and arm.within_limits(np.asarray(r["q"])))
        assert r["success"] == holds
        assert r["params"]["goals"] == ["Position", "Axis"]  # the target, then the spec's goal
        solved += holds
    assert solved == 6
    # each row is what its task alone gives
    task = all_tasks(spec, targets)[3]
    alone = run_task(settings_of(spec), task)
    row = next(r for r in rows if (r["algorithm"], r["target"], r["run"]) == task.key)
    assert alone["q"].tolist() == row["q"] and alone["success"] == row["success"]
