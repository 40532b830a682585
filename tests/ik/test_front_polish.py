"""The front polish of MOEOSMA-LM and MOEOSMA's Eq. 18 for several objectives."""

import numpy as np
import pytest

from eosma.ik.front_polish import MU_END, front_weights, polish_front, weighted_lm
from eosma.ik.pareto import PAPER_POSES
from eosma.ik.target import as_target, ik_problem
from eosma.kinematics import get_robot
from eosma.optim.moeosma import _update_pbest


def test_front_weights_by_hand():
    # a straight front f1 + f2 = 1: slope Δf1/Δf2 = −1, so μ_k = f1_k / f2_k inside
    F = np.array([[0.0, 1.0], [0.25, 0.75], [0.5, 0.5], [1.0, 0.0]])
    mu = front_weights(F)
    np.testing.assert_allclose(mu, [1 / MU_END, 1 / 3, 1.0, MU_END])
    assert front_weights(F[:1]).tolist() == [1.0]  # one member (an exact solution): μ = 1


@pytest.mark.parametrize("metric", ["euler", "geodesic"])
def test_weighted_lm_goes_down_and_reaches_the_extremes(metric, rng):
    chain = get_robot("paper7dof")
    tgt = as_target(PAPER_POSES["P1"][0])
    problem = ik_problem(chain, tgt, mode="biobjective", metric=metric)
    target34 = np.ascontiguousarray(tgt.matrix[:3, :])
    Q = chain.random_q(rng, 12)
    F0 = problem(Q)
    mu = np.repeat([1e-10, 1.0, 1e10], 4)
    Q1 = Q.copy()
    polish_front(chain.frames, chain.joint_types, Q1, mu, chain.lower, chain.upper, target34,
                 tgt.euler, metric == "euler", 100)
    F1 = problem(Q1)
    cost0 = F0[:, 0] ** 2 + mu * F0[:, 1] ** 2
    cost1 = F1[:, 0] ** 2 + mu * F1[:, 1] ** 2
    assert np.all(cost1 <= cost0) and np.median(cost1 / cost0) < 0.1
    np.testing.assert_array_equal(np.clip(Q1, chain.lower, chain.upper), Q1)  # in the box
    assert F1[:4, 0].min() < 1e-6  # μ → 0: the position alone (P1's position is reachable)
    assert F1[8:, 1].min() < 1e-6  # μ → ∞: the posture alone
    q = Q[5].copy()  # one call agrees with the batch
    weighted_lm(chain.frames, chain.joint_types, q, chain.lower, chain.upper, target34,
                tgt.euler, metric == "euler", 1.0, 100)
    np.testing.assert_array_equal(q, Q1[5])


def test_eq18_for_several_objectives():
    pbest = np.zeros((3, 1))
    pF = np.array([[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]])
    X = np.array([[1.0], [2.0], [3.0]])
    F = np.array([[0.5, 1.0],    # dominates pBest: replaces it under both rules
                  [0.5, 2.0],    # incomparable: taken by the authors' rule, not by dominance
                  [2.0, 2.0]])   # pBest strictly better in both: never taken
    for dominance, taken in ((False, [1.0, 2.0, 0.0]), (True, [1.0, 0.0, 0.0])):
        pb, pf = pbest.copy(), pF.copy()
        _update_pbest(pb, pf, X, F, dominance)
        assert pb[:, 0].tolist() == taken
