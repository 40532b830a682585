"""MULTISTART-LM: EOSMA-LM's local phase from random starts alone (the gradient baseline)."""

import numpy as np

from eosma import get_robot, solve_ik
from eosma.bench.resolve import resolve_algorithms
from eosma.bench.spec import ExperimentSpec
from eosma.ik import ik_method_names


def test_it_is_a_registered_method_with_no_global_phase():
    assert ik_method_names()[:2] == ["EOSMA-LM", "MULTISTART-LM"]
    chain = get_robot("panda")
    T = chain.fk(chain.random_q(np.random.default_rng(4), 40))
    runs = [solve_ik(chain, t, method="MULTISTART-LM", seed=i) for i, t in enumerate(T)]
    assert sum(r.success for r in runs) >= 38
    assert all(r.found_from in ("random", "") for r in runs)  # never named, never EOSMA
    assert runs[0].settings["global_starts"] == 0 and runs[0].method == "MULTISTART-LM"
    hard = solve_ik(chain, [5.0, 0.0, 0.0], method="MULTISTART-LM", seed=0, max_failures=5)
    # beyond reach (issue 29): one random start shows the closest approach, not five
    assert not hard.success and hard.restarts == 0 and "beyond the arm's reach" in hard.reason


def test_the_same_seed_gives_the_same_answer_and_a_study_can_list_it():
    chain = get_robot("iiwa14")
    T = chain.fk(chain.random_q(np.random.default_rng(5)))
    a, b = (solve_ik(chain, T, method="MULTISTART-LM", seed=9) for _ in range(2))
    assert np.array_equal(a.q, b.q)
    spec = ExperimentSpec.from_dict({"name": "ms", "mode": "pose", "metric": "geodesic",
                                     "algorithms": ["EOSMA-LM", "multistart-lm"],
                                     "targets": {"count": 2}})
    assert [e.method for e in spec.algorithms] == ["EOSMA-LM", "MULTISTART-LM"]
    assert set(resolve_algorithms(spec)) == {"EOSMA-LM", "MULTISTART-LM"}
