"""Six-number targets (position and Eq. 26 angles) under the default IK method: they count four
rotations, of which on hard poses only one is reachable (issue 11)."""

import numpy as np

from eosma import get_robot, solve_ik, solve_ik_batch
from eosma.ik import hybrid
from eosma.kinematics import euler_eq26

# paper7dof joints whose Eq. 26 triples the nearest-rotation rule with 78 starts solved in only
# 54 of 80 seeded tries (found among 10,000 random poses; rounded to 3 decimals)
HARD = [[0.375, -1.535, -1.094, -1.145, 1.206, -1.52, -0.464],
        [2.679, 0.419, 1.547, -0.95, 1.105, -1.001, -0.358],
        [2.093, -0.745, 1.996, -1.346, 1.5, -1.455, 0.349],
        [2.484, -1.002, 1.428, -0.991, 1.111, -1.127, -0.457]]


def _triple(chain, q):
    T = chain.fk(np.asarray(q, dtype=float))
    return [*T[:3, 3], *euler_eq26(T)]


def test_hard_triples_solve_with_aims_in_turn_and_the_larger_budget():
    chain = get_robot("paper7dof")
    results = [solve_ik(chain, _triple(chain, q), seed=s) for q in HARD for s in range(20)]
    assert sum(r.success for r in results) >= 76
    assert {r.settings["max_failures"] for r in results} == {hybrid.MAX_FAILURES_SET}
    ok = [r for r in results if r.success]
    assert max(r.position_error for r in ok) <= 1e-9 and max(r.rotation_error for r in ok) <= 1e-9


def test_the_larger_budget_is_only_for_several_rotations():
    chain = get_robot("paper7dof")
    T = chain.fk(chain.random_q(np.random.default_rng(3)))
    assert solve_ik(chain, T, seed=0).settings["max_failures"] == hybrid.MAX_FAILURES
    assert solve_ik(chain, T[:3, 3], seed=0).settings["max_failures"] == hybrid.MAX_FAILURES
    assert solve_ik(chain, _triple(chain, chain.random_q(np.random.default_rng(3))), seed=0,
                    max_failures=5).settings["max_failures"] == 5


def test_random_triples_all_solve_on_every_builtin_arm():
    for robot in ("paper7dof", "panda", "iiwa14"):
        chain = get_robot(robot)
        T = chain.fk(chain.random_q(np.random.default_rng(11), 1000))
        rows = np.array([[*t[:3, 3], *euler_eq26(t)] for t in T])
        res = solve_ik_batch(chain, rows, seed=4)
        assert res.success.all(), (robot, np.flatnonzero(~res.success))
        assert res.settings["max_failures"] == hybrid.MAX_FAILURES_SET
