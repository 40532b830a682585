"""Fidelity checks of L-SHADE (Tanabe & Fukunaga, CEC 2014) against its paper and code.

The pieces are checked where a wrong equation would show: the weighted Lehmer memory update
on a hand-computed example, the terminal value of M_CR, the F / CR sampling laws, the LPSR
schedule N(NFE), the archive bound, current-to-pbest/1/bin and the midpoint bound rule
reconstructed from the points the kernel asks to evaluate, and the CEC 2014 protocol's
outcome on three classic functions (D = 10, 10,000·D evaluations).
"""

import math

import numpy as np
import pytest

import eosma
from eosma.objectives import Problem
from eosma.optim import get_algorithm, minimize
from eosma.optim.baselines._de_ops import archive_insert, archive_trim
from eosma.optim.baselines._shade_ops import (
    TERMINAL,
    log_mean,
    lpsr_size,
    sample_memory,
    update_memories,
)
from eosma.optim.rng import stream_state
from tests.optim.fidelity.common import recorder


def state(seed=0):
    return stream_state(np.random.default_rng(seed))




def paper_size(n_init, nfe, max_nfe, n_min=4):
    """The paper's N_{G+1} = round(((N_min − N_init)/MAX_NFE)·NFE + N_init), halves up."""
    return max(math.floor((n_min - n_init) / max_nfe * nfe + n_init + 0.5), n_min)


def replay(X0, batches, f, horizon, n_min=4):
    """Mirror selection (a trial replaces its parent when not worse) and LPSR (the best
    N_{G+1} stay, ties to the earlier row, in order) over the recorded generations. Yields
    (population, fitness, parents replaced so far, trials) per generation."""
    P, fP = X0.copy(), f(X0)
    replaced = np.empty((0, X0.shape[1]))
    nfe, n0 = len(X0), len(X0)
    for U in batches[1:]:
        assert len(U) == len(P)
        yield P, fP, replaced, U
        fU = f(U)
        nfe += len(U)
        replaced = np.vstack([replaced, P[fU < fP]])
        swap = fU <= fP
        P, fP = P.copy(), fP.copy()
        P[swap], fP[swap] = U[swap], fU[swap]
        plan = paper_size(n0, min(nfe, horizon), horizon, n_min)
        if plan < len(P):
            keep = np.sort(np.argsort(fP, kind="stable")[:plan])
            P, fP = P[keep], fP[keep]


def pbest_mutation_scale(u, i, P, fP, pool, p_num):
    """F ∈ (0, 1] with u = x_i + F·(x_pbest − x_i + x_r1 − x̃_r2) on the coordinates where u
    differs from x_i, for some pbest among the p_num best, r1 ≠ i in P and r2 ∉ {i, r1} in
    P ∪ pool; None when there is none."""
    x = P[i]
    changed = u != x
    j = int(np.flatnonzero(changed)[0])
    union = np.vstack([P, pool])
    for pb in np.argsort(fP, kind="stable")[:p_num]:
        for r1 in range(len(P)):
            if r1 == i:
                continue
            others = np.array([r for r in range(len(union)) if r not in (i, r1)])
            d = P[pb] - x + P[r1] - union[others]
            with np.errstate(divide="ignore", invalid="ignore"):
                F = (u[j] - x[j]) / d[:, j]
                pred = x + F[:, None] * d
            ok = (F > 0) & (F <= 1) & np.all(
                np.abs(pred[:, changed] - u[changed]) <= 1e-12, axis=1)
            if ok.any():
                return float(F[np.flatnonzero(ok)[0]])
    return None


# ------------------------------------------------------------ success-history memories
def test_weighted_lehmer_update_by_hand():
    """S_F = (0.5, 1, 0.2), S_CR = (0.9, 0, 0.5), Δf = (1, 3, 6): mean_WL(S_F) =
    (0.25 + 3 + 0.24)/(0.5 + 3 + 1.2) = 349/470 and mean_WL(S_CR) = (0.81 + 1.5)/(0.9 + 3)
    = 77/130 (the weights' normalisation Δf/ΣΔf cancels). The pointer wraps after H."""
    mem_f, mem_cr = np.full(3, 0.5), np.full(3, 0.5)
    good_f, good_cr, w = np.array([0.5, 1.0, 0.2]), np.array([0.9, 0.0, 0.5]),\
        np.array([1.0, 3.0, 6.0])
    pos = update_memories(mem_f, mem_cr, 2, good_f, good_cr, w, 3)
    assert pos == 0
    assert mem_f[2] == pytest.approx(349 / 470, rel=1e-15)
    assert mem_cr[2] == pytest.approx(77 / 130, rel=1e-15)
    np.testing.assert_array_equal(mem_f[:2], 0.5)
    assert update_memories(mem_f, mem_cr, 1, good_f, good_cr, w, 0) == 1  # no success
    np.testing.assert_array_equal(mem_f[:2], 0.5)


def test_terminal_value_of_cr():
    """M_CR,k = ⊥ when max S_CR = 0, and stays ⊥ (the paper, its MATLAB code) while M_F
    keeps adapting; a ⊥ slot gives CR = 0."""
    mem_f, mem_cr = np.full(2, 0.5), np.full(2, 0.5)
    w = np.array([2.0, 1.0])
    update_memories(mem_f, mem_cr, 0, np.array([0.6, 0.3]), np.zeros(2), w, 2)
    assert mem_cr[0] == TERMINAL and mem_f[0] == pytest.approx((0.72 + 0.09) / (1.2 + 0.3))
    update_memories(mem_f, mem_cr, 0, np.array([0.8, 0.8]), np.array([0.7, 0.9]), w, 2)
    assert mem_cr[0] == TERMINAL and mem_f[0] == pytest.approx(0.8)
    F, CR = np.empty(2000), np.empty(2000)
    sample_memory(state(), np.full(1, 0.5), np.full(1, TERMINAL), F, CR, 2000)
    assert np.all(CR == 0.0)


def test_f_and_cr_sampling_laws():
    """F = Cauchy(M_F, 0.1) redrawn while ≤ 0, truncated to 1; CR = N(M_CR, 0.1) clipped to
    [0, 1]. With M_F = 0.5: P(F = 1) = P(C > 1)/P(C > 0) = (½ − atan 5/π)/(½ + atan 5/π)
    = 0.0670, P(F ≤ 0.5) = (atan 5/π)/(½ + atan 5/π) = 0.4665; with M_CR = 0.98:
    P(CR = 1) = 1 − Φ(0.2) = 0.4207; with M_CR = 0.5 the mean is 0.5, the sd 0.1."""
    n = 200_000
    F, CR = np.empty(n), np.empty(n)
    sample_memory(state(1), np.full(6, 0.5), np.full(6, 0.98), F, CR, n)
    assert F.min() > 0 and F.max() == 1.0 and CR.min() >= 0 and CR.max() == 1.0
    a = math.atan(5) / math.pi
    tol = 4 * math.sqrt(0.25 / n)
    assert abs(np.mean(F == 1.0) - (0.5 - a) / (0.5 + a)) < tol
    assert abs(np.mean(F <= 0.5) - a / (0.5 + a)) < tol
    assert abs(np.mean(CR == 1.0) - 0.5 * math.erfc(0.2 / math.sqrt(2))) < tol
    sample_memory(state(2), np.full(6, 0.5), np.full(6, 0.5), F, CR, n)
    assert abs(CR.mean() - 0.5) < 0.002 and abs(CR.std() - 0.1) < 0.002


# ------------------------------------------------------------ population size and archive
def test_lpsr_schedule_points():
    """N(NFE) for N_init = 180 (18·D, D = 10), MAX_NFE = 100,000: 180 at the start, 92 at
    half the budget (180 − 176/2), 48 at three quarters, N_min = 4 at the end."""
    for nfe, size in [(0, 180), (180, 180), (50_000, 92), (75_000, 48), (100_000, 4)]:
        assert lpsr_size(180, 4, nfe / 100_000) == size == paper_size(180, nfe, 100_000)


def test_population_follows_the_schedule_with_a_budget():
    """Each generation evaluates N_G trials, N_G the paper's schedule at the evaluations spent
    (MAX_NFE = max_nfev), down to N_min = 4 before the budget ends."""
    N, budget = 50, 3000
    problem, batches = recorder(5, 5.0)
    res = minimize(problem, "L-SHADE", seed=1, pop_size=N, max_iter=100_000, max_nfev=budget)
    sizes = [len(b) for b in batches]
    assert res.nfev == sum(sizes) == budget and sizes[:2] == [N, N]
    spent, n = N, N
    for size in sizes[1:]:
        assert size == min(n, budget - spent)
        spent += size
        n = min(n, paper_size(N, spent, budget))
    assert min(sizes[:-1]) == 4


def test_population_schedule_without_a_budget():
    """Unlimited budget: MAX_NFE = N_init + max_iter·(N_init − 4)/ln(N_init/4), so the run
    ends at max_iter shrunk to 4 after about that many evaluations; the scenario presets
    spend the paper's budgets (25,013 and 100,004 with N_init = 126)."""
    N, T = 60, 80
    problem, batches = recorder(4, 5.0)
    res = minimize(problem, "L-SHADE", seed=2, pop_size=N, max_iter=T)
    horizon = N + T * (N - 4) / math.log(N / 4)
    sizes = [len(b) for b in batches]
    spent, n = N, N
    for size in sizes[1:]:
        assert size == n
        spent += size
        n = min(n, paper_size(N, min(spent, horizon), horizon))
    assert res.nit == T and sizes[-1] == 4 and abs(res.nfev - horizon) < 0.01 * horizon
    spec = get_algorithm("L-SHADE")
    assert spec.budget(N, T, spec.params) == round(T * log_mean(N, 4))
    sphere = Problem.test_function("sphere", 7)
    assert [minimize(sphere, "L-SHADE", seed=0, preset=p).nfev
            for p in ("scenario1", "scenario2")] == [25_013, 100_004]


def test_archive_bound_and_insertion():
    """|A| ≤ round(r_arc·N): a parent entering a full archive replaces a random member (so
    the last one in always stays, while appending and then sampling, JADE's rule, may drop
    it); a reduction keeps a random subset of the new capacity."""
    rng, D, cap = state(3), 2, round(2.6 * 10)
    A, n_arch, seen = np.empty((cap, D)), 0, []
    for g in range(40):
        X = np.random.default_rng(g).random((10, D)) + g
        mask = np.random.default_rng(100 + g).random(10) < 0.5
        n_arch = archive_insert(rng, A, n_arch, cap, X, mask)
        seen.extend(map(tuple, X[mask]))
        assert n_arch == min(len(seen), cap)
        if mask.any():
            assert tuple(X[mask][-1]) in {tuple(r) for r in A[:n_arch]}
    assert {tuple(r) for r in A[:n_arch]} <= set(seen)
    new_cap = round(2.6 * 7)
    before = {tuple(r) for r in A[:n_arch]}
    assert archive_trim(rng, A, n_arch, new_cap) == new_cap
    assert {tuple(r) for r in A[:new_cap]} <= before
    assert archive_insert(rng, A, 0, 0, X, np.ones(10, bool)) == 0  # r_arc = 0: no archive


# ------------------------------------------------------------ trial vectors and bounds
@pytest.mark.parametrize("flat", [False, True])
def test_current_to_pbest_1_bin_with_archive(flat):
    """Every trial of the first generations is x_i + F·(x_pbest − x_i + x_r1 − x̃_r2) on the
    coordinates it takes from the mutant (at least one, j_rand), x_i elsewhere: pbest among
    the max(round(0.11·N), 2) best, r1 ≠ i, x̃_r2 from the population or the archive, F in
    (0, 1]; the populations are replayed with selection (a trial replaces its parent when
    not worse: on a flat objective every trial does, and none enters the archive) and LPSR."""
    N, D, T = 10, 5, 5
    X0 = np.random.default_rng(4).uniform(-1, 1, (N, D))
    f = (lambda X: np.zeros(len(X))) if flat else (lambda X: np.sum(X * X, axis=1))
    problem, batches = recorder(D, 10.0, f)  # steps stay inside: no repair
    minimize(problem, "L-SHADE", seed=5, pop_size=N, max_iter=T, x0=X0)
    horizon = N + T * (N - 4) / math.log(N / 4)
    F_all, from_archive = [], 0
    for P, fP, replaced, U in replay(X0, batches, f, horizon):
        p_num = max(math.floor(0.11 * len(P) + 0.5), 2)
        for i in range(len(P)):
            assert (U[i] != P[i]).sum() >= 1
            F = pbest_mutation_scale(U[i], i, P, fP, np.empty((0, D)), p_num)
            if F is None:  # then x̃_r2 must be an archived parent
                F = pbest_mutation_scale(U[i], i, P, fP, replaced, p_num)
                from_archive += 1
            assert F is not None, f"trial {i} is no current-to-pbest/1 mutant"
            if (U[i] != P[i]).sum() >= 2:  # F is pinned down by two coordinates
                F_all.append(F)
    assert (from_archive == 0) if flat else (from_archive > 0)
    assert max(F_all) <= 1.0 and np.median(F_all) == pytest.approx(0.5, abs=0.15)


def test_bound_rule_is_the_midpoint_to_the_parent():
    """A mutant coordinate past a bound goes halfway between the parent's and the bound
    (the code's modifySolutionWithParentMedium), so a run pulled to a corner asks for many
    exact midpoints (x_ij + ub_j)/2 and never for the bound itself."""
    N, D, T = 12, 3, 15
    f = lambda X: np.sum((X - 10.0) ** 2, axis=1)  # noqa: E731
    X0 = np.random.default_rng(6).uniform(-1, 1, (N, D))
    problem, batches = recorder(D, 1.0, f)
    minimize(problem, "L-SHADE", seed=7, pop_size=N, max_iter=T, x0=X0)
    horizon = N + T * (N - 4) / math.log(N / 4)
    mid = changed = 0
    for P, _, _, U in replay(X0, batches, f, horizon):
        moved = U != P
        changed += moved.sum()
        mid += (moved & (U == 0.5 * (P + 1.0))).sum()
        assert np.all(np.abs(U) < 1.0)
    assert mid > 0.2 * changed


# ------------------------------------------------------------ the CEC 2014 protocol
@pytest.mark.parametrize("name, bound", [("sphere", 100.0), ("rosenbrock", 2.048),
                                         ("rastrigin", 5.12)])
def test_cec2014_protocol_reaches_zero(name, bound):
    """D = 10, 10,000·D evaluations, N_init = 18·D, shifted in 80 % of the box (CEC 2014's
    o ∈ [−80, 80]^D): L-SHADE's published errors are 0 (below 1e-8) on the unimodal
    functions and on F8, the shifted Rastrigin (the rastrigin case here, up to its shift);
    rosenbrock is F4 without its rotation. Ten runs each must all get below 1e-8."""
    rng = np.random.default_rng(2014)
    for seed in range(10):
        p = Problem.test_function(name, 10, bound=bound,
                                  shift=rng.uniform(-0.8 * bound, 0.8 * bound, 10))
        res = minimize(p, "L-SHADE", seed=seed, pop_size=180, max_iter=100_000,
                       max_nfev=100_000)
        assert res.fun < 1e-8 and res.nfev == 100_000


def test_ik_pose_through_solve_ik():
    """``solve_ik(method="L-SHADE")``: the scenario 2 preset (N_init 126, 2825 iterations,
    100,004 evaluations) reaches the pose of three random reachable targets."""
    arm = eosma.get_robot("paper7dof")
    rng = np.random.default_rng(7)
    for k in range(3):
        res = eosma.solve_ik("paper7dof", arm.fk(arm.random_q(rng)), method="L-SHADE",
                             seed=k, max_failures=1)
        assert res.success and res.nfev == 100_004 and res.settings["preset"] == "scenario2"
