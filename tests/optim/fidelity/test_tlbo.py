"""Fidelity of TLBO (Rao et al. 2011) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np

from eosma.optim import minimize
from tests.optim.fidelity.common import central, recorder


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
