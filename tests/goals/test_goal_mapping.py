"""Goals as plain tables (files, study specs): every kind round trips to an equal table row."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from eosma import goals
from eosma.kinematics import get_robot
from eosma.objectives.goals.mapping import goal_from_mapping, goal_mapping


def _random_goals(arm, rng):
    T = arm.fk(arm.random_q(rng))
    unit = rng.normal(size=3)
    return [goals.Pose(T), goals.Position(T[:3, 3], box=rng.uniform(0, 0.1, 3), frame="tool"),
            goals.Position(T[:3, 3], weight=float(rng.uniform(0.1, 3))),
            goals.Orientation(Rotation.from_matrix(T[:3, :3]), cone=float(rng.uniform(0, 1))),
            goals.Axis(unit, -unit, cone=float(rng.uniform(0, 1))),
            goals.LookAt(rng.normal(size=3), local_axis=unit),
            goals.Posture(arm.random_q(rng), weights=rng.uniform(0, 1, arm.dof)),
            goals.Displacement(arm.random_q(rng)), goals.LimitMargin(weight=2.0),
            goals.Manipulability()]


@pytest.mark.parametrize("robot", ["panda", "paper7dof"])
def test_every_kind_round_trips_through_a_json_table(robot):
    arm = get_robot(robot)
    rng = np.random.default_rng(len(robot))
    for goal in _random_goals(arm, rng):
        table = json.loads(json.dumps(goal_mapping(goal)))
        again = goal_from_mapping(table, "goal", arm.dof, arm.lower, arm.upper)
        assert type(again) is type(goal)
        assert np.array_equal(again.encode(arm.dof, arm.lower, arm.upper),
                              goal.encode(arm.dof, arm.lower, arm.upper))
        assert goal_mapping(again) == table


def test_defaults_are_left_out_of_the_table():
    assert goal_mapping(goals.LookAt([1, 0, 0])) == {"kind": "LookAt", "point": [1.0, 0.0, 0.0]}
    assert goal_mapping(goals.Manipulability(weight=1)) == {"kind": "Manipulability"}
