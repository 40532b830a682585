"""Fidelity checks of DE, CODE, MTDE, SASS and TLBO against their source papers.

Each test reconstructs, from the points an algorithm asks to evaluate, an equation of its
source (or a figure the EOSMA paper reports for it), so that a wrong equation fails the test.
"""

import itertools
import math

import numpy as np
import pytest

import eosma
from eosma.objectives import Problem
from eosma.optim import minimize


def recorder(dim, bound):
    """A sphere on [−bound, bound]^dim that keeps every batch it is asked to evaluate."""
    batches = []

    def sphere(X):
        batches.append(X.copy())
        return np.sum(X * X, axis=1)

    return Problem.from_callable(sphere, np.full(dim, -bound), np.full(dim, bound)), batches


def central(n, dim, seed, scale=1.0):
    return np.random.default_rng(seed).uniform(-scale, scale, (n, dim))


def is_rand1_mutant(u, P, exclude, F=0.5, mask=None):
    """u (on ``mask``) equals P[r1] + F·(P[r2] − P[r3]) for distinct r1, r2, r3 ≠ exclude."""
    mask = np.ones(u.shape, bool) if mask is None else mask
    others = [k for k in range(len(P)) if k != exclude]
    for r1, r2, r3 in itertools.permutations(others, 3):
        v = P[r1] + F * (P[r2] - P[r3])
        if np.allclose(u[mask], v[mask], rtol=0, atol=1e-12):
            return True
    return False


def pose_targets(n, seed):
    arm = eosma.get_robot("paper7dof")
    rng = np.random.default_rng(seed)
    return [arm.fk(arm.random_q(rng)) for _ in range(n)]


# ---------------------------------------------------------------- DE
@pytest.mark.parametrize("cr", [1.0, 0.0])
def test_de_rand1_bin_trial_vectors(cr):
    """Storn & Price (1997) §2: mutant v = x_r1 + F·(x_r2 − x_r3), r1, r2, r3 distinct and
    ≠ i (Eq. 2), binomial crossover keeping coordinate rnbr(i) from v (Eqs. 3-4). With Cr = 1
    each first-generation trial is such a mutant; with Cr = 0 it differs from its target in
    exactly one coordinate, a mutant coordinate."""
    N, D = 8, 4
    X0 = central(N, D, 0)
    problem, batches = recorder(D, 10.0)  # |v| ≤ 2: no bound repair
    minimize(problem, "DE", seed=3, pop_size=N, max_iter=1, x0=X0, Cr=cr)
    assert [len(b) for b in batches] == [N, N]
    trials = batches[1]
    for i in range(N):
        if cr == 1.0:
            assert is_rand1_mutant(trials[i], X0, i)
        else:
            changed = trials[i] != X0[i]
            assert changed.sum() == 1
            assert is_rand1_mutant(trials[i], X0, i, mask=changed)


def test_de_pose_accuracy_of_table7():
    """EOSMA paper, Table 7 (scenario 2, pose, N = 100, max_t = 1000): DE mean 1.04e-13,
    worst 1.28e-12 over 100 targets. Three targets must come within 100× that worst."""
    for k, target in enumerate(pose_targets(3, 7)):
        res = eosma.solve_ik("paper7dof", target, method="DE", seed=k, max_failures=1)
        assert res.fitness < 1e-10


# ---------------------------------------------------------------- CODE
def test_code_centroid_opposition_and_selection():
    """Rahnamayan et al. (2014): centroid opposite X̆_i = 2M − X_i (M the population mean),
    redrawn in [a_j, M_j] below a_j = min_i x_ij and in [M_j, b_j] above b_j = max_i x_ij;
    ODE's initialisation (Rahnamayan et al. 2008, Algorithm 1) evaluates P0 and OP0 and keeps
    the N fittest, from which the first DE/rand/1 trials are built."""
    N, D = 10, 3
    X0 = central(N, D, 1) ** 3  # skewed: some opposites leave the population's box
    problem, batches = recorder(D, 10.0)
    minimize(problem, "CODE", seed=4, pop_size=N, max_iter=1, x0=X0, Jr=0.0, Cr=1.0)
    assert [len(b) for b in batches] == [N, N, N]
    opp = batches[1]
    M, a, b = X0.mean(axis=0), X0.min(axis=0), X0.max(axis=0)
    raw = 2.0 * M - X0
    inside = (raw >= a) & (raw <= b)
    above, below = raw > b, raw < a
    assert inside.any() and above.any() and below.any()
    np.testing.assert_allclose(opp[inside], raw[inside], rtol=0, atol=1e-14)
    assert np.all((opp >= M) & (opp <= b) | ~above)
    assert np.all((opp >= a) & (opp <= M) | ~below)
    # the N fittest of P0 ∪ OP0, sorted (stable), are the parents of the first trials
    union = np.vstack([X0, opp])
    S = union[np.argsort(np.sum(union**2, axis=1), kind="stable")[:N]]
    for i in range(N):
        assert is_rand1_mutant(batches[2][i], S, i)


def test_code_generation_jumping_rate():
    """ODE Algorithm 1 with jumping rate Jr: after the 2N evaluations of the opposition-based
    initialisation, Jr = 0 never jumps (N per iteration) and Jr = 1 jumps every iteration
    (2N per iteration); Table 3's Jr = 0.3 lies between."""
    p = Problem.test_function("rastrigin", 5)
    N, T = 20, 30
    counts = [minimize(p, "CODE", seed=1, pop_size=N, max_iter=T, Jr=jr).nfev
              for jr in (0.0, 0.3, 1.0)]
    assert counts[0] == 2 * N + N * T
    assert counts[2] == 2 * N + 2 * N * T
    assert counts[0] < counts[1] < counts[2]


# ---------------------------------------------------------------- MTDE
def test_mtde_first_generation_producers():
    """Nadimi-Shahraki et al. (2020): R-TVP wins at the start, so L-TVP and G-TVP get
    floor(0.2·N) individuals (Eqs. 3-4); L-TVP has no crossover; R-TVP and G-TVP keep
    (perm(i) mod D) + 1 parent coordinates (the code's matrix M); G-TVP's other coordinates
    are X̂_gbest + ca2·(x_r1 − x_r2) with ca2 = initial − (initial − final)·((T − 1)/T)^ln D
    (Eq. 11) and X̂_gbest the best initial point (the gbest history holds only it)."""
    N, D, T = 15, 20, 10  # D > N: no row keeps all coordinates
    X0 = central(N, D, 2)
    problem, batches = recorder(D, 100.0)
    minimize(problem, "MTDE", seed=5, pop_size=N, max_iter=T, x0=X0, max_nfev=2 * N)
    trials = batches[1]
    kept = (trials == X0).sum(axis=1)
    portion = math.floor(0.2 * N)
    assert (kept == 0).sum() == portion  # the L-TVP rows
    counts = kept[kept > 0]
    assert len(set(counts)) == len(counts) and counts.min() >= 1 and counts.max() <= N
    ca2 = 0.001 - (0.001 - 2.0) * ((T - 1) / T) ** math.log(D)
    g = X0[np.argmin(np.sum(X0**2, axis=1))]
    n_g = 0
    for i in np.flatnonzero(kept > 0):
        free = trials[i] != X0[i]
        n_g += any(np.allclose(trials[i][free], (g + ca2 * (X0[r1] - X0[r2]))[free],
                               rtol=0, atol=1e-12)
                   for r1, r2 in itertools.permutations(range(N), 2))
    assert n_g == portion


def test_mtde_evaluations_per_iteration():
    """MTDE.m: N initial evaluations, then FES = FES + N per generation."""
    p = Problem.test_function("ackley", 6)
    res = minimize(p, "MTDE", seed=2, pop_size=30, max_iter=45)
    assert res.nfev == 30 * 46 and res.nit == 45


# ---------------------------------------------------------------- SASS
def _lpsr(n_init, ratio, n_min=4):
    return max(math.floor(n_min * ratio + n_init * (1 - ratio) + 0.5), n_min)


def test_sass_population_shrinks_with_iterations():
    """SASS (L-SHADE's linear population size reduction, N = [18·Dim, 4] in Table 3): with an
    unlimited budget the size after iteration t is round(4·t/T + N_init·(1 − t/T))."""
    N, T = 30, 20
    problem, batches = recorder(5, 5.0)
    res = minimize(problem, "SASS", seed=1, pop_size=N, max_iter=T)
    sizes = [len(b) for b in batches]
    expected, n = [N, N], N
    for t in range(1, T):
        n = min(n, _lpsr(N, t / T))
        expected.append(n)
    assert sizes == expected
    assert res.nfev == sum(sizes) and res.nit == T


def test_sass_population_shrinks_to_final_size_with_budget():
    """SASS code: the reduction follows nfe/max_nfe when the evaluation budget binds, so the
    population reaches its final size 4 as the budget runs out."""
    N, budget = 30, 1000
    problem, batches = recorder(5, 5.0)
    res = minimize(problem, "SASS", seed=1, pop_size=N, max_iter=10_000, max_nfev=budget)
    sizes = [len(b) for b in batches]
    assert res.nfev == sum(sizes) == budget
    spent, n = sizes[0] + sizes[1], N
    for t, size in enumerate(sizes[2:], start=1):
        n = min(n, _lpsr(N, max(spent / budget, t / 10_000)))
        assert size == min(n, budget - spent)
        spent += size
    assert 4 in sizes and min(sizes[:-1]) == 4


def test_sass_pose_accuracy_of_table7():
    """EOSMA paper, Table 7 (scenario 2, pose): SASS mean 5.35e-18, worst 8.09e-17 over 100
    targets (the best of the comparison). Three targets must come within 100× that worst."""
    for k, target in enumerate(pose_targets(3, 7)):
        res = eosma.solve_ik("paper7dof", target, method="SASS", seed=k, max_failures=1)
        assert res.fitness < 1e-14


# ---------------------------------------------------------------- TLBO
def test_tlbo_teacher_and_learner_phases():
    """Rao et al. (2011): teacher phase X_new = X + r·(X_teacher − T_F·M), T_F ∈ {1, 2}, r per
    variable in [0, 1) (Eqs. 1-3); greedy acceptance; learner phase X_new = X_i + r·(X_i − X_j)
    when X_i is better than its partner j ≠ i, X_i + r·(X_j − X_i) otherwise (Eqs. 4-5); each
    phase evaluates N points, 2N per iteration."""
    N, D, T = 8, 3, 4
    X0 = central(N, D, 3)
    problem, batches = recorder(D, 10.0)
    res = minimize(problem, "TLBO", seed=6, pop_size=N, max_iter=T, x0=X0)
    assert [len(b) for b in batches] == [N] * (1 + 2 * T) and res.nfev == N * (1 + 2 * T)

    def f(X):
        return np.sum(X * X, axis=1)

    teach = batches[1]
    teacher, mean = X0[np.argmin(f(X0))], X0.mean(axis=0)
    for i in range(N):
        ratios = [(teach[i] - X0[i]) / (teacher - tf * mean) for tf in (1, 2)]
        assert any(np.all((r >= 0) & (r < 1)) for r in ratios)
    P = np.where((f(teach) < f(X0))[:, None], teach, X0)  # after greedy acceptance
    learn = batches[2]
    fP = f(P)
    for i in range(N):
        ok = False
        for k in range(N):
            if k == i:
                continue
            step = P[i] - P[k] if fP[i] < fP[k] else P[k] - P[i]
            r = (learn[i] - P[i]) / step
            ok |= bool(np.all((r >= 0) & (r < 1)))
        assert ok
