"""Fidelity of SASS (Kumar et al. 2020) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import math

import eosma
from eosma.optim import minimize
from tests.optim.fidelity.common import pose_targets, recorder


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
