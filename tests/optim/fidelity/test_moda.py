"""Fidelity of MODA (Mirjalili 2016) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np
import pytest

from eosma.optim import minimize_multi
from eosma.optim.baselines.moda import dragonfly_move, swarm_weights
from eosma.optim.indicators import igd
from eosma.optim.rng import rand
from tests.optim.fidelity.common import state, zdt, zdt_front


def _swarm():
    X = np.array([[0.50, 0.50, 0.50],
                  [0.60, 0.40, 0.55],   # neighbour of 0
                  [0.45, 0.58, 0.44],   # neighbour of 0
                  [0.50, 0.90, 0.10],   # shares x1 with 0: no neighbour (MODA.m: all Dist ≠ 0)
                  [0.95, 0.05, 0.95]])  # beyond r
    DX = np.array([[0.01, -0.02, 0.03], [0.02, 0.02, -0.01], [-0.03, 0.01, 0.02],
                   [0.3, 0.3, 0.3], [0.3, 0.3, 0.3]])
    return X, DX






def test_moda_weights_by_hand():
    """MODA.m: w = 0.9 − t·(0.9 − w_min)/T, s = a = c = e = 0.1 − 0.2·t/T cut at 0 (divided
    by t from 3T/4 on, by then 0)."""
    T = 100
    w, s = swarm_weights(10, T, 0.9, 0.7)
    assert w == pytest.approx(0.9 - 10 * 0.2 / T) and s == pytest.approx(0.1 - 0.2 * 10 / T)
    assert swarm_weights(50, T, 0.9, 0.7)[1] == pytest.approx(0.0)
    assert swarm_weights(T, T, 0.9, 0.2)[0] == pytest.approx(0.2)


def test_moda_step_with_food_in_reach_by_hand():
    """Eq. 3.1-3.7 with food and enemy within r: S = Σ(X − X_j) (MODA.m's sign, away from
    the neighbours; the printed Eq. 3.1 has −Σ(X − X_j)), A = mean ΔX_j, C = mean X_j − X,
    F = X⁺ − X, E = X⁻ + X; ΔX = sS + aA + cC + fF + eE + wΔX, cut to ±V_max, X ← X + ΔX."""
    X, DX = _swarm()
    lb, ub = np.zeros(3), np.ones(3)
    r = np.full(3, 0.2)
    vmax = np.full(3, 0.1)
    food = np.array([0.55, 0.45, 0.52])
    enemy = np.array([0.40, 0.60, 0.45])
    w, s, a, c, f, e = 0.8, 0.05, 0.04, 0.03, 1.5, 0.02
    nb = X[[1, 2]]
    S = np.sum(X[0] - nb, axis=0)
    A = DX[[1, 2]].mean(axis=0)
    C = nb.mean(axis=0) - X[0]
    step = s * S + a * A + c * C + f * (food - X[0]) + e * (enemy + X[0]) + w * DX[0]
    step = np.clip(step, -vmax, vmax)
    want = np.clip(X[0] + step, lb, ub)
    nn = dragonfly_move(state(5), X, DX, 0, food, enemy, r, vmax, lb, ub, w, s, a, c, f, e)
    assert nn == 2
    np.testing.assert_allclose(DX[0], step)
    np.testing.assert_allclose(X[0], want)


def test_moda_step_with_food_out_of_reach():
    """MODA.m: food out of reach and more than one neighbour: ΔX = wΔX + r1·A + r2·C + r3·S
    (one r per term and coordinate, no food or enemy); with at most one neighbour a Lévy
    flight X ← X + Lévy·X and ΔX ← 0 (a zero coordinate stays zero)."""
    X, DX = _swarm()
    lb, ub = np.zeros(3), np.ones(3)
    r = np.full(3, 0.2)
    vmax = np.full(3, 0.1)
    far = np.array([0.0, 1.0, 0.0])
    st = state(6)
    ref = st.copy()
    nb = X[[1, 2]]
    S = np.sum(X[0] - nb, axis=0)
    A = DX[[1, 2]].mean(axis=0)
    C = nb.mean(axis=0) - X[0]
    want = np.empty(3)
    for j in range(3):
        want[j] = 0.8 * DX[0, j] + rand(ref) * A[j] + rand(ref) * C[j] + rand(ref) * S[j]
    want = np.clip(want, -vmax, vmax)
    x0 = X[0].copy()
    dragonfly_move(st, X, DX, 0, far, far, r, vmax, lb, ub, 0.8, 0.5, 0.5, 0.5, 2.0, 0.5)
    np.testing.assert_allclose(DX[0], want)
    np.testing.assert_allclose(X[0], np.clip(x0 + want, lb, ub))
    X, DX = _swarm()
    X[4] = [0.0, 0.05, 0.95]
    nn = dragonfly_move(st, X, DX, 4, far, far, r, vmax, lb, ub, 0.8, 0.5, 0.5, 0.5, 2.0, 0.5)
    assert nn == 0 and np.all(DX[4] == 0) and X[4, 0] == 0.0 and X[4, 1] != 0.05


def test_moda_demo_zdt1_and_zdt2():
    """MODA.m demo settings (100 dragonflies, 100 iterations, archive 100, 5 variables),
    N evaluations per iteration, none before the loop. IGD < 0.1 on ZDT1 and ZDT2 (measured
    here 0.04-0.06 on ZDT1)."""
    for kind in (1, 2):
        problem, seen = zdt(kind)
        res = minimize_multi(problem, "MODA", seed=2, pop_size=100, max_iter=100)
        assert [len(b) for b in seen] == [100] * 100 and res.nfev == 10_000
        assert igd(res.F, zdt_front(kind)) < 0.1
