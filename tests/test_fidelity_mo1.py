"""Fidelity of MOPSO, MOGWO, MOALO, MODA and their shared hypercube grid to their sources.

Each test checks an equation by hand, or a behaviour that follows from the source's equations
(and its authors' code) and would break if one of them were implemented otherwise. Quality
checks run the authors' own demo settings on ZDT1/ZDT2 (5 variables, as in the MATLAB demos).
"""

import numpy as np
import pytest

from eosma.objectives import Problem
from eosma.optim import minimize_multi
from eosma.optim.baselines._grid import (
    grid_create,
    grid_delete,
    grid_index,
    grid_select,
    member_probabilities,
)
from eosma.optim.baselines.moalo import shrink_ratio, walk_state, walk_tables
from eosma.optim.baselines.moda import dragonfly_move, swarm_weights
from eosma.optim.baselines.mogwo import select_leaders
from eosma.optim.indicators import igd
from eosma.optim.rng import next_u64, rand, stream_state


def _state(seed):
    return stream_state(np.random.default_rng(seed))


def _zdt(kind, n=5):
    seen = []

    def f(X):
        seen.append(X.copy())
        g = 1 + 9 * X[:, 1:].mean(axis=1)
        h = 1 - np.sqrt(X[:, 0] / g) if kind == 1 else 1 - (X[:, 0] / g) ** 2
        return np.column_stack([X[:, 0], g * h])

    return Problem.from_callable(f, np.zeros(n), np.ones(n), n_obj=2), seen


def _front(kind):
    x = np.linspace(0, 1, 500)
    return np.column_stack([x, 1 - np.sqrt(x) if kind == 1 else 1 - x**2])


# --- the adaptive grid ---------------------------------------------------------------------

F4 = np.array([[0.0, 4.0], [1.0, 3.0], [2.0, 2.0], [4.0, 0.0]])


def test_grid_cells_by_hand():
    """Yarpiz CreateGrid/FindGridIndex with nGrid = 2 (3 boundaries), α = 0.25: range [0, 4]
    inflated to [−1, 5], boundaries −1, 2, 5; sub-index = boundaries ≤ value (MATLAB's
    find(c < UB, 1) − 1), cell = s1·4 + s2."""
    edges = grid_create(F4, 4, 3, 0.25)
    np.testing.assert_allclose(edges, [[-1, 2, 5], [-1, 2, 5]])
    idx = np.zeros(4, dtype=np.int64)
    grid_index(F4, 4, edges, idx)
    np.testing.assert_array_equal(idx, [1 * 4 + 2, 1 * 4 + 2, 2 * 4 + 2, 2 * 4 + 1])
    # MOGWO's CreateHypercubes: nGrid − 1 boundaries, here nGrid = 4 → linspace(−1, 5, 3)
    np.testing.assert_allclose(grid_create(F4, 4, 4 - 1, 0.25)[0], [-1, 2, 5])
    # one member, zero range: every boundary equals it, it falls into the last cell
    one = np.array([[1.0, 1.0]])
    grid_index(one, 1, grid_create(one, 1, 8, 0.1), idx)
    assert idx[0] == 8 * 9 + 8


def test_leader_probabilities_by_hand():
    """Cells 6 (2 members), 9 and 10 (1 each): Yarpiz SelectLeader P(cell) ∝ exp(−β·n), MOGWO
    SelectLeader ∝ n^(−β); a member gets its cell's share divided by the cell's count. The
    sampler must follow it."""
    idx = np.array([6, 6, 10, 9], dtype=np.int64)
    act = np.ones(4, dtype=np.bool_)
    w = np.array([np.exp(-4.0), np.exp(-2.0), np.exp(-2.0)])  # β = 2, cells 6, 9, 10
    p_exp = np.array([w[0] / 2, w[0] / 2, w[2], w[1]]) / w.sum()
    np.testing.assert_allclose(member_probabilities(idx, 4, act, 2.0, False), p_exp)
    w = np.array([2.0**-4, 1.0, 1.0])  # β = 4, power
    p_pow = np.array([w[0] / 2, w[0] / 2, 1.0, 1.0]) / w.sum()
    np.testing.assert_allclose(member_probabilities(idx, 4, act, 4.0, True), p_pow)
    rng = _state(0)
    n = 40_000
    counts = np.bincount([grid_select(idx, 4, act, 2.0, False, rng) for _ in range(n)],
                         minlength=4)
    np.testing.assert_allclose(counts / n, p_exp, atol=4 * np.sqrt(0.25 / n))
    act[2] = False  # an excluded member is never drawn and leaves its cell
    assert member_probabilities(idx, 4, act, 2.0, False)[2] == 0.0


def test_deletion_recounts_occupancy():
    """DeleteOneRepMemebr / DeleteFromRep delete one member at a time and recount. Cells with
    4, 2, 1 members, three deletions at a steep γ = 30: the first two hit cell 0 (4, then 3
    members), the third hits cell 0 or 1 (2 members each) about equally. Weights computed once
    would take all three from cell 0."""
    rng = _state(1)
    outcomes = set()
    for _ in range(60):
        AX = np.zeros((7, 1))
        AF = np.arange(7.0).reshape(7, 1).repeat(2, axis=1)
        idx = np.array([0, 0, 0, 0, 1, 1, 2], dtype=np.int64)
        m = grid_delete(AX, AF, idx, 7, 3, 30.0, False, rng)
        assert m == 4
        outcomes.add(tuple(np.bincount(idx[:m], minlength=3)))
    assert outcomes == {(1, 2, 1), (2, 1, 1)}


# --- MOPSO ---------------------------------------------------------------------------------

def test_mopso_mutation_schedule():
    """Yarpiz mopso.m: pm = (1 − (t − 1)/(T − 1))^(1/μ); each particle is mutated with
    probability pm, the mutant differs in one coordinate, by at most pm·(ub − lb), and is
    evaluated as an extra point. μ = 0.5, T = 5: pm = 1, 0.5625, 0.25, 0.0625, 0."""
    N, T = 400, 5
    problem, seen = _zdt(1)
    minimize_multi(problem, "MOPSO", seed=3, pop_size=N, max_iter=T, mu=0.5)
    pm = (1 - np.arange(T) / (T - 1)) ** 2
    assert len(seen[0]) == N  # the initial swarm
    batches = seen[1:]
    k = 0
    for t in range(T):
        moved = batches[k]
        k += 1
        if pm[t] == 0:
            continue
        mutants = batches[k]
        k += 1
        assert abs(len(mutants) - N * pm[t]) < 4 * np.sqrt(N * pm[t] * (1 - pm[t])) + 1
        for m in mutants:  # one coordinate off some moved particle, within the range
            diff = np.abs(moved - m)
            ok = ((diff > 0).sum(axis=1) <= 1) & (diff.max(axis=1) <= pm[t] + 1e-12)
            assert ok.any()
    assert k == len(batches)


def test_mopso_yarpiz_demo_zdt1():
    """Yarpiz mopso.m demo: ZDT1 with 5 variables, 200 particles, 200 iterations, repository
    100. The front must be reached and covered (IGD < 0.02 to 500 points of the true front;
    measured here 0.008-0.01)."""
    problem, _ = _zdt(1)
    res = minimize_multi(problem, "MOPSO", seed=0, pop_size=200, max_iter=200,
                         archive_size=100)
    assert igd(res.F, _front(1)) < 0.02
    assert res.F[:, 0].max() > 0.9 and res.F[:, 0].min() < 0.05


# --- MOGWO ---------------------------------------------------------------------------------

def test_mogwo_leaders_exclude_each_other():
    """MOGWO.m: delta from the archive, beta from the archive without delta, alpha from the
    archive without both (rep2, rep3), each by n^(−β) roulette on its reduced archive; with two
    members alpha comes from the whole archive, with one all three coincide."""
    idx = np.array([0, 0, 0, 5, 7], dtype=np.int64)
    act = np.ones(5, dtype=np.bool_)
    rng = _state(2)
    n = 30_000
    joint = np.zeros((5, 5))
    for _ in range(n):
        d, b, a = select_leaders(idx, 5, act, 4.0, rng)
        assert d != b and a != d and a != b
        joint[d, b] += 1
    p_d = member_probabilities(idx, 5, np.ones(5, dtype=np.bool_), 4.0, True)
    expected = np.zeros((5, 5))
    for d in range(5):
        mask = np.ones(5, dtype=np.bool_)
        mask[d] = False
        expected[d] = p_d[d] * member_probabilities(idx, 5, mask, 4.0, True)
    np.testing.assert_allclose(joint / n, expected, atol=0.012)
    pairs = {select_leaders(idx, 2, act, 4.0, rng) for _ in range(200)}
    assert all(d != b for d, b, _ in pairs) and any(a in (d, b) for d, b, a in pairs)
    assert select_leaders(idx, 1, act, 4.0, rng) == (0, 0, 0)


def test_mogwo_demo_zdt1_and_budget():
    """MOGWO.m evaluates the pack once before the loop and once per iteration. Settings of
    the MOGWO/MODA/MOALO demos (100 agents, 100 iterations, archive 100) on ZDT1 and ZDT2,
    5 variables: IGD < 0.03 (measured here 0.010-0.015)."""
    for kind in (1, 2):
        problem, seen = _zdt(kind)
        res = minimize_multi(problem, "MOGWO", seed=1, pop_size=100, max_iter=100)
        assert [len(b) for b in seen] == [100] * 101 and res.nfev == 10_100
        assert igd(res.F, _front(kind)) < 0.03


# --- MOALO ---------------------------------------------------------------------------------

def test_moalo_walk_matches_bit_by_bit_simulation():
    """Eq. 2.1: the ±1 walk read eight steps at a time through the byte table equals the
    walk rebuilt step by step from the same random words (value after s steps, min, max)."""
    net, lo, hi = walk_tables()
    for T, s in [(1, 0), (7, 3), (8, 8), (100, 0), (100, 37), (1000, 999), (203, 200)]:
        st = _state(T + s)
        replay = st.copy()
        xs, mn, mx = walk_state(st, T, s, net, lo, hi)
        words = [int(next_u64(replay)) for _ in range((T + 63) // 64)]
        steps = [1 if (words[k // 64] >> (k % 64)) & 1 else -1 for k in range(T)]
        walk = np.concatenate([[0], np.cumsum(steps)])
        assert (xs, mn, mx) == (walk[s], walk.min(), walk.max())
        np.testing.assert_array_equal(st, replay)  # the same words were used


def test_moalo_shrink_ratio_by_hand():
    """Random_walk_around_antlion.m: I = 1 + 10^w·t/T once t passes 0.1T, 0.5T, 0.75T, 0.9T,
    0.95T (w = 2 … 6), else 1."""
    T = 1000
    for t, want in [(100, 1.0), (101, 1 + 100 * 0.101), (500, 1 + 100 * 0.5),
                    (501, 1 + 1e3 * 0.501), (751, 1 + 1e4 * 0.751), (901, 1 + 1e5 * 0.901),
                    (951, 1 + 1e6 * 0.951), (1000, 1 + 1e6)]:
        assert shrink_ratio(t, T) == pytest.approx(want)


def test_moalo_ants_stay_within_the_shrinking_trap():
    """Eq. 2.8-2.13: with a one-point Pareto front the archive holds the best point A, antlion
    and elite are A, and each ant is the mean of two walks in [A ± lb/I, A ± ub/I]: every ant of
    iteration t lies within max(|lb|, |ub|)/I(t−1) of A in every coordinate, and the walks
    fill that box (some ant beyond a fifth of it)."""
    seen = []

    def f(X):
        seen.append(X.copy())
        r = np.sum((X - 0.3) ** 2, axis=1)
        return np.column_stack([r, r + 1.0])

    problem = Problem.from_callable(f, -np.ones(4), np.ones(4), n_obj=2)
    T = 60
    minimize_multi(problem, "MOALO", seed=4, pop_size=30, max_iter=T)
    best = seen[0][np.argmin(np.sum((seen[0] - 0.3) ** 2, axis=1))]
    for t in range(2, T + 1):
        ants = seen[t - 1]
        dev = np.abs(ants - best).max()
        bound = 1.0 / shrink_ratio(t - 1, T)
        assert dev <= bound * (1 + 1e-9)
        assert dev > 0.2 * bound
        prev = np.vstack([best, ants])
        best = prev[np.argmin(np.sum((prev - 0.3) ** 2, axis=1))]


def test_moalo_evaluates_once_per_iteration():
    """MALO.m evaluates the ants at the start of each iteration, with no separate initial
    evaluation: N points per iteration, N·T in all."""
    problem, seen = _zdt(1)
    res = minimize_multi(problem, "MOALO", seed=0, pop_size=25, max_iter=12)
    assert [len(b) for b in seen] == [25] * 12 and res.nfev == 300 and res.nit == 12


# --- MODA ----------------------------------------------------------------------------------

def test_moda_weights_by_hand():
    """MODA.m: w = 0.9 − t·(0.9 − w_min)/T, s = a = c = e = 0.1 − 0.2·t/T cut at 0 (divided
    by t from 3T/4 on, by then 0)."""
    T = 100
    w, s = swarm_weights(10, T, 0.9, 0.7)
    assert w == pytest.approx(0.9 - 10 * 0.2 / T) and s == pytest.approx(0.1 - 0.2 * 10 / T)
    assert swarm_weights(50, T, 0.9, 0.7)[1] == pytest.approx(0.0)
    assert swarm_weights(T, T, 0.9, 0.2)[0] == pytest.approx(0.2)


def _swarm():
    X = np.array([[0.50, 0.50, 0.50],
                  [0.60, 0.40, 0.55],   # neighbour of 0
                  [0.45, 0.58, 0.44],   # neighbour of 0
                  [0.50, 0.90, 0.10],   # shares x1 with 0: no neighbour (MODA.m: all Dist ≠ 0)
                  [0.95, 0.05, 0.95]])  # beyond r
    DX = np.array([[0.01, -0.02, 0.03], [0.02, 0.02, -0.01], [-0.03, 0.01, 0.02],
                   [0.3, 0.3, 0.3], [0.3, 0.3, 0.3]])
    return X, DX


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
    nn = dragonfly_move(_state(5), X, DX, 0, food, enemy, r, vmax, lb, ub, w, s, a, c, f, e)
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
    st = _state(6)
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
        problem, seen = _zdt(kind)
        res = minimize_multi(problem, "MODA", seed=2, pop_size=100, max_iter=100)
        assert [len(b) for b in seen] == [100] * 100 and res.nfev == 10_000
        assert igd(res.F, _front(kind)) < 0.1


# --- the paper's Table 8 ----------------------------------------------------------------------

@pytest.mark.parametrize("method, pose, params, mean, std", [
    ("MOPSO", "P2", {}, 4.22408, 0.07739),
    ("MOGWO", "P2", {}, 4.24412, 0.03762),
    ("MOGWO", "P1", {}, 4.94830, 0.08276),
    ("MODA", "P2", {}, 4.16979, 0.09992),
    ("MOALO", "P2", {"code_variant": 1.0}, 4.19377, 0.08250),
    ("MOSMA", "P2", {"code_variant": 1.0}, 4.00487, 0.05168),
    ("MOSMA", "P1", {"code_variant": 1.0}, 4.65143, 0.06950),
])
def test_table8_hypervolume(method, pose, params, mean, std):
    """Yin et al. (2022) Table 8, HV of 20 runs (N = 100, 1000 iterations, archive 100) on the
    7-DOF arm: one full run (seed 0) must lie within three standard deviations of the paper's
    mean (capped by the largest HV possible at P2, the reference box 4.280170). MOALO with its
    authors' selection (``code_variant = 1``) and MOSMA as the MATLAB code of the paper's
    ref. 35 (``code_variant = 1``), which are what match the table."""
    from eosma.ik.pareto import PAPER_POSES, pareto_ik

    res = pareto_ik("paper7dof", PAPER_POSES[pose][0], method=method, seed=0, **params)
    assert mean - 3 * std < res.hypervolume < mean + 3 * std


def test_premkumar_elite_selection_by_hand():
    """cleanup_batspop: whole fronts keep their order, the front that overflows N is cut by
    crowding distance (descending, ties by position)."""
    from eosma.optim.baselines.mosma import _elite_select

    RF = np.array([[3.0, 3.0],               # front 2
                   [0.0, 4.0], [1.0, 2.0],   # front 1
                   [4.0, 4.0],               # front 3
                   [2.0, 1.0], [4.0, 0.0],   # front 1
                   [3.5, 2.5], [2.5, 3.5], [5.0, 1.0]])  # front 2
    RX = np.arange(9.0)[:, None]
    EX, EF = np.empty((6, 1)), np.empty((6, 2))
    _elite_select(RX, RF, 6, EX, EF)
    # front 1 (rows 1, 2, 4, 5) whole, in order; front 2 (0, 6, 7, 8) gives its two of
    # infinite crowding, the extremes in f1 / f2 (rows 7: f1 = 2.5, and 8: f1 = 5.0)
    assert EX[:4, 0].tolist() == [1.0, 2.0, 4.0, 5.0]
    assert sorted(EX[4:, 0].tolist()) == [7.0, 8.0]
