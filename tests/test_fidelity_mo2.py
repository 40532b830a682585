"""Fidelity of MOSMA, MOMPA, MOMVO and MSSA: each equation or archive rule checked against a
value computed by hand from its source (cited per test), and each algorithm's front on ZDT1 and
ZDT2 within an order of magnitude of a uniform 100-point front."""

import numpy as np
import pytest

from eosma.objectives import Problem
from eosma.optim import minimize_multi
from eosma.optim.baselines.mompa import elite_from_archive, pareto_memory
from eosma.optim.baselines.momvo import sorted_rates, white_hole, white_hole_table
from eosma.optim.baselines.mosma import archive_merge, food_index, nds_weights
from eosma.optim.baselines.mssa import salp_chain_move
from eosma.optim.indicators import igd
from eosma.optim.pareto import nondominated_mask
from eosma.optim.rng import rand, stream_state


def _state(seed=0):
    return stream_state(np.random.default_rng(seed))


def _recording(f, n, lb=0.0, ub=1.0):
    seen = []

    def g(X):
        seen.append(X.copy())
        return f(X)

    return Problem.from_callable(g, np.full(n, lb), np.full(n, ub), n_obj=2), seen


# --- MSSA (Mirjalili et al. 2017, Adv. Eng. Softw. 114, Eq. 3.1, 3.2, 3.4; MSSA.m) ----------

def test_mssa_chain_by_hand():
    """Leaders (first half): F_j ± c1((ub − lb)c2 + lb), + when c3 < 0.5; followers: mean of
    themselves and the moved salp before them; every salp clipped in turn."""
    X = np.array([[0.1, 0.9], [0.4, 0.2], [0.8, 0.7], [0.3, 0.3], [0.5, 0.5]])
    food = np.array([0.5, 0.95])
    lb, ub = np.array([-1.0, 0.0]), np.array([1.0, 1.0])
    st = _state(1)
    ref = st.copy()
    c1 = 0.7
    got = X.copy()
    salp_chain_move(got, food, c1, lb, ub, st)
    want = X.copy()
    for i in range(5):
        if i < 2:  # 1-based i <= 5/2
            for j in range(2):
                c2, c3 = rand(ref), rand(ref)
                step = c1 * ((ub[j] - lb[j]) * c2 + lb[j])
                want[i, j] = food[j] + step if c3 < 0.5 else food[j] - step
        else:
            want[i] = (want[i] + want[i - 1]) / 2
        want[i] = np.clip(want[i], lb, ub)
    np.testing.assert_allclose(got, want, rtol=0, atol=0)


def test_mssa_iteration_two_follows_eq_3_1_to_3_4():
    """Run T = 2 with one leader and one follower (N = 2, D = 20): the points evaluated in
    iteration 2 are a leader within c1 = 2·exp(−(4·1/2)²) = 0.0366 of one non-dominated point of
    iteration 1 in every coordinate (and at least c1/2 away in some), and a follower at the
    midpoint of its old position and that leader."""
    problem, seen = _recording(lambda X: np.column_stack([X[:, 0], 1 + X[:, 1:].sum(1)
                                                          - np.sqrt(X[:, 0])]), 20)
    minimize_multi(problem, "MSSA", seed=5, pop_size=2, max_iter=2, archive_size=10)
    first, second = seen[-2], seen[-1]
    c1 = 2 * np.exp(-(4 * 1 / 2) ** 2)
    F1 = problem(first)
    archive = first[nondominated_mask(F1)]
    dev = np.abs(second[0] - archive).max(axis=1)
    assert dev.min() <= c1 + 1e-12
    assert dev.min() >= c1 / 2
    np.testing.assert_allclose(second[1], np.clip((first[1] + second[0]) / 2, 0, 1))


# --- MOMVO (Mirjalili et al. 2017, Knowl.-Based Syst. 134; MVO Eq. 3.1-3.4; MOMVO.m) --------

def test_momvo_sort_and_normr_by_hand():
    """MATLAB sort on the N × M matrix sorts each column; universes follow f1; normr on the
    sorted rows, read at linear index i: F = [[3, 1], [1, 4], [2, 2]] → S = [[1, 1], [2, 2],
    [3, 4]], order (1, 2, 0), NI = (1/√2, 2/√8, 3/5)."""
    F = np.array([[3.0, 1.0], [1.0, 4.0], [2.0, 2.0]])
    order = np.empty(3, dtype=np.int64)
    S = np.empty((3, 2))
    NI = np.empty(3)
    sorted_rates(F, order, S, NI)
    np.testing.assert_array_equal(order, [1, 2, 0])
    np.testing.assert_array_equal(S, [[1, 1], [2, 2], [3, 4]])
    np.testing.assert_allclose(NI, [1 / np.sqrt(2), 2 / np.sqrt(8), 3 / 5])


def test_momvo_white_hole_roulette_semantics():
    """RouletteWheelSelection(−sorted rates): first index of cumsum(−S[:, 0]) above
    rand·(−ΣS[:, M]), else the first. Objectives ≥ 0 always give 0; S[:, 0] = (−1, −1, 5),
    S[:, 1] = (−3, −1, 0): cumsums (1, 2, −3), total 4, so p < 1 → 0, 1 ≤ p < 2 → 1, else 0."""
    pm = np.empty(3)
    S = np.array([[0.5, 0.1], [1.0, 0.2], [2.0, 3.0]])
    total = white_hole_table(S, pm)
    st = _state(2)
    assert all(white_hole(pm, total, st) == 0 for _ in range(200))
    S = np.array([[-1.0, -3.0], [-1.0, -1.0], [5.0, 0.0]])
    total = white_hole_table(S, pm)
    assert total == 4.0
    np.testing.assert_array_equal(pm, [1, 2, 2])
    st = _state(3)
    ref = st.copy()
    seen = set()
    for _ in range(300):
        p = rand(ref) * total
        want = 0 if p < 1 else (1 if p < 2 else 0)
        got = white_hole(pm, total, st)
        assert got == want
        seen.add(got)
    assert seen == {0, 1}


def test_momvo_wormholes_and_elitism():
    """f1 ≡ 0 makes NI = 0 (no white hole), WEP = 1 opens a wormhole in every coordinate: at
    T = 2 the universes 2 … N of iteration 2 lie within TDR = 1 − (1/2)^(1/6) = 0.1091 of the
    archive's best universe (the only non-dominated point) in every coordinate, and universe 1
    is the f1-best of iteration 1 (the first, by the stable sort)."""
    problem, seen = _recording(lambda X: np.column_stack([0 * X[:, 0], 1 + X.sum(1)]), 8)
    minimize_multi(problem, "MOMVO", seed=4, pop_size=6, max_iter=2, archive_size=10,
                   WEP_min=1.0, WEP_max=1.0)
    first, second = seen[-2], seen[-1]
    tdr = 1 - 0.5 ** (1 / 6)
    best = first[np.argmin(first.sum(1))]
    np.testing.assert_array_equal(second[0], first[0])
    dev = np.abs(second[1:] - best)
    assert dev.max() <= tdr + 1e-12
    assert dev.max() >= tdr / 2


# --- MOMPA (Zhong et al. 2021 as cited by Yin et al. 2022, Eq. 19-20; MPA Eq. 10-16) -------

def test_mompa_memory_by_dominance():
    """The saved prey comes back only when its objective vector dominates the new one."""
    prey = np.array([[1.0], [2.0], [3.0]])
    old = np.array([[10.0], [20.0], [30.0]])
    F = np.array([[1.0, 1.0], [1.0, 2.0], [2.0, 2.0]])
    F_old = np.array([[0.5, 1.0], [2.0, 1.0], [3.0, 3.0]])  # dominates, incomparable, dominated
    pareto_memory(prey, F, old, F_old)
    np.testing.assert_array_equal(prey[:, 0], [10.0, 2.0, 3.0])
    np.testing.assert_array_equal(F, [[0.5, 1.0], [1.0, 2.0], [2.0, 2.0]])
    np.testing.assert_array_equal(old, prey)


def test_mompa_elite_rows_by_inverse_congestion():
    """Each Elite row is an archive member drawn with probability (1/N_i) / Σ(1/N_k): for
    congestion (1, 1, 2) that is (0.4, 0.4, 0.2)."""
    AX = np.array([[0.0], [1.0], [2.0], [9.0]])
    ranks = np.array([1, 1, 2, 7])
    elite = np.empty((40_000, 1))
    elite_from_archive(AX, 3, ranks, _state(5), elite)
    freq = np.bincount(elite[:, 0].astype(int), minlength=3)[:3] / len(elite)
    np.testing.assert_allclose(freq, [0.4, 0.4, 0.2], atol=0.01)
    assert set(np.unique(elite)) <= {0.0, 1.0, 2.0}


def test_mompa_two_evaluations_per_iteration():
    """Faramarzi's loop evaluates the prey before and after the phase move: 2N per iteration."""
    problem, seen = _recording(lambda X: np.column_stack([X[:, 0], 1 - X[:, 0] + X[:, 1]]), 3)
    res = minimize_multi(problem, "MOMPA", seed=0, pop_size=7, max_iter=3, archive_size=5)
    assert res.nfev == 42 and res.nit == 3 and len(seen) == 6


# --- MOSMA (Houssein et al. 2022; SMA Eq. 2.1-2.7; crowding distance of NSGA-II) ----------

def test_mosma_weights_follow_fronts():
    """Fronts {(0, 1), (1, 0)} and {(1, 2), (2, 1)}: the first front is the better half and has
    log10(0/1 + 1) = 0, W = 1; the second gets 1 − r·log10(1/1 + 1), r per coordinate."""
    F = np.array([[1.0, 2.0], [0.0, 1.0], [2.0, 1.0], [1.0, 0.0]])
    W = np.empty((4, 3))
    st = _state(6)
    ref = st.copy()
    nds_weights(F, W, st)
    want = np.empty((4, 3))
    eps = np.finfo(float).eps
    for i in (1, 3, 0, 2):  # rank, then crowding distance (all ∞), then index
        for j in range(3):
            r = rand(ref)
            want[i, j] = 1.0 if i in (1, 3) else 1 - r * np.log10(1 / (1 + eps) + 1)
    np.testing.assert_allclose(W, want, rtol=1e-15)
    assert np.all(W[[1, 3]] == 1.0)


def test_mosma_archive_truncates_by_crowding_distance():
    """Five non-dominated points plus a dominated one and a duplicate, capacity 4: crowding
    distances (∞, 0.55, 1.0, 1.45, ∞) by hand, so (1, 3) goes; the dominated point and the
    duplicate never enter."""
    F = np.array([[0, 4], [1, 3], [1.1, 2.9], [3, 1], [4, 0], [3, 3], [3, 1]], dtype=float)
    X = F.copy()
    AX = np.empty((4 + 7, 2))
    AF = np.empty((4 + 7, 2))
    n = archive_merge(AX, AF, 0, X, F, 4)
    assert n == 4
    np.testing.assert_array_equal(AF[:n], [[0, 4], [1.1, 2.9], [3, 1], [4, 0]])


def test_mosma_food_from_least_crowded_tenth():
    """With 20 members the least crowded 10 % are the two extremes (crowding ∞)."""
    x = np.sort(np.random.default_rng(0).random(20))
    AF = np.column_stack([x, 1 - x])
    st = _state(7)
    picks = {int(food_index(AF, 20, st)) for _ in range(200)}
    assert picks == {0, 19}


# --- fronts on ZDT1 and ZDT2 ---------------------------------------------------------------

def _zdt(kind, n=5):
    def f(X):
        g = 1 + 9 * X[:, 1:].sum(axis=1) / (n - 1)
        f1 = X[:, 0]
        h = 1 - np.sqrt(f1 / g) if kind == 1 else 1 - (f1 / g) ** 2
        return np.column_stack([f1, g * h])

    return Problem.from_callable(f, np.zeros(n), np.ones(n), n_obj=2)


@pytest.mark.parametrize("name", ["MOSMA", "MOMPA", "MOMVO", "MSSA"])
@pytest.mark.parametrize("kind", [1, 2])
def test_zdt_front_quality(name, kind):
    """N = 100, archive 100, 200 iterations on 5 variables: IGD below 0.05. A uniform 100-point
    sample of the true front has IGD ≈ 0.004 against 1000 front points, so this is within an
    order of magnitude of the best a 100-member archive can do; a wrong equation or archive
    rule (no convergence, or a collapsed front) lands at 0.1 and above."""
    x = np.linspace(0, 1, 1000)
    front = np.column_stack([x, 1 - np.sqrt(x) if kind == 1 else 1 - x ** 2])
    res = minimize_multi(_zdt(kind), name, seed=0, pop_size=100, max_iter=200,
                         archive_size=100)
    assert igd(res.F, front) < 0.05
    assert res.F[:, 0].max() - res.F[:, 0].min() > 0.8  # spread over most of the front
