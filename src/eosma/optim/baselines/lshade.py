"""L-SHADE: SHADE with linear population size reduction, of Tanabe & Fukunaga (2014).

Tanabe R., Fukunaga A. "Improving the search performance of SHADE using linear population
size reduction", IEEE CEC 2014, 1658–1665 (winner of the CEC 2014 competition), built on
SHADE (Tanabe & Fukunaga, IEEE CEC 2013, 71–78) and JADE (Zhang J., Sanderson A. C.,
IEEE Trans. Evol. Comput. 13(5), 945–958, 2009). Per generation G and individual i:

* parameters: k a random slot of the memories M_CR, M_F (H slots, all 0.5 at the start);
  CR_i = N(M_CR[k], 0.1) clipped to [0, 1], or 0 while M_CR[k] = ⊥; F_i = Cauchy(M_F[k], 0.1)
  (drawn as M_F[k] + 0.1·tan(π(u − ½))) redrawn while ≤ 0, truncated to 1;
* current-to-pbest/1 with archive: v_i = x_i + F_i·(x_pbest − x_i) + F_i·(x_r1 − x̃_r2),
  x_pbest one of the best max(round(p·N_G), 2), r1 ≠ i from the population, r2 ≠ i, r1 from
  the population ∪ archive A;
* binomial crossover: u_ij = v_ij when rand < CR_i or j = j_rand, else x_ij;
* bounds (JADE's rule, the code's ``modifySolutionWithParentMedium``): a coordinate past a
  bound goes halfway between x_ij and that bound;
* selection: u_i replaces x_i when f(u_i) ≤ f(x_i); when strictly better, x_i enters A and
  (F_i, CR_i, |Δf|) the success sets;
* memories: the slot at a cyclic pointer takes the weighted Lehmer means of S_F and S_CR
  (weights |Δf| / Σ|Δf|); M_CR becomes ⊥ when max S_CR = 0 or it already is ⊥ (the paper
  and its MATLAB code; the C++ code resets the slot before that test, so there ⊥ never
  sticks); the pointer advances only after a generation with successes;
* archive: capacity |A| = round(r_arc·N_G); a parent entering a full archive overwrites a
  random member (the C++ code; the paper's "randomly selected elements are deleted to make
  space for the newly inserted elements"; the MATLAB port appends and then keeps a random
  subset, which may drop the newcomers). When the population shrinks, a random subset of
  round(r_arc·N_{G+1}) stays (the MATLAB port; the C++ code keeps the first ⌊r_arc·N⌋ rows);
* LPSR: N_{G+1} = round(N_min·r + N_init·(1 − r)), r = NFE / MAX_NFE, the worst removed
  (:mod:`._shade_ops`).

Parameters of the paper (and its C++ code): r_N_init = 18 (N_init = 18·D), r_arc = 2.6,
p = 0.11, H = 6, N_min = 4. The shared pieces are in :mod:`._shade_ops` and :mod:`._de_ops`.

Under eosma's contract:

* N_init is the row count of X0 (``pop_size``). The default 126 = 18·7 is the paper's rule for
  the 7-DOF arms; for another dimension pass ``pop_size=18 * dim``.
* MAX_NFE of the LPSR schedule is min(max_nfev, N_init + max_iter·L), L the logarithmic mean
  (N_init − N_min)/ln(N_init/N_min) of the two sizes. With a budget that binds (and
  max_iter large) it is the paper's MAX_NFE; with the budget unlimited it is about the
  evaluations after which a schedule linear in NFE reaches N_min at generation max_iter
  (dN/dG = −N·(N_init − N_min)/MAX_NFE), so the run ends shrunk, after ≈ N_init + max_iter·L
  evaluations. (max_iter·N_init, never spent, would end the run with ≈ N_init/e members.)
* the ``scenario1`` / ``scenario2`` presets (and so ``solve_ik``) keep N_init = 126 with the
  iterations whose evaluations match the paper's budgets N·max_t of 25,000 and 100,000.
* the initial population is evaluated before the loop (counted, no iteration); each
  generation evaluates N_G trials.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma._loops import stable_argsort
from eosma.checks import Param
from eosma.optim.base import MAX_POP, AlgorithmSpec
from eosma.optim.baselines._de_ops import archive_insert, archive_trim, index_excluding
from eosma.optim.baselines._shade_ops import (
    log_mean,
    lpsr_size,
    pbest_count,
    record_successes,
    round_half_up,
    sample_memory,
    shrink_population,
    update_memories,
)
from eosma.optim.ops import (
    evaluate_budget,
    initial_evaluation,
    record_and_stop,
    repair_midpoint,
    update_best,
)
from eosma.optim.rng import rand, randint


@njit(cache=True, inner=True)
def lpsr_horizon(n_init, n_min, max_iter, max_nfev):
    """MAX_NFE of the LPSR schedule: min(max_nfev, N_init + max_iter·L) (module text)."""
    return min(float(max_nfev), n_init + max_iter * log_mean(n_init, n_min))


@njit(cache=True, inner=True)
def current_to_pbest_bin(rng, X, n, arch, n_arch, order, p_num, Fi, CRi, U):
    """Trials U[:n] of current-to-pbest/1/bin with archive (module text), drawn in the C++
    code's order: pbest, r1, r2, j_rand, then one uniform per coordinate."""
    D = X.shape[1]
    n_all = n + n_arch
    for i in range(n):
        pb = order[randint(rng, p_num)]
        r1 = index_excluding(rng, n, i, -1, -1)
        r2 = index_excluding(rng, n_all, i, r1, -1)
        other = X[r2] if r2 < n else arch[r2 - n]
        jr = randint(rng, D)
        F = Fi[i]
        for j in range(D):
            if rand(rng) < CRi[i] or j == jr:
                U[i, j] = X[i, j] + F * (X[pb, j] - X[i, j]) + F * (X[r1, j] - other[j])
            else:
                U[i, j] = X[i, j]


@njit(cache=True)
def lshade_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    r_arc, p = params[0], params[1]
    H = max(1, int(params[2]))
    N0, D = X.shape
    N_min = min(max(4, int(params[3])), N0)
    X = X.copy()
    f = np.empty(N0)
    history = np.empty(max(max_iter, 1))
    gbest, gfit, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    if done:
        return gbest, gfit, nfev, 0, history[:1]

    horizon = lpsr_horizon(N0, N_min, max_iter, max_nfev)
    cap = round_half_up(r_arc * N0)
    arch = np.empty((max(cap, 1), D))
    n_arch = 0
    mem_f = np.full(H, 0.5)
    mem_cr = np.full(H, 0.5)
    mem_pos = 0
    U = np.empty((N0, D))
    fu = np.empty(N0)
    Fi = np.empty(N0)
    CRi = np.empty(N0)
    improved = np.empty(N0, dtype=np.bool_)
    good_f = np.empty(N0)
    good_cr = np.empty(N0)
    good_w = np.empty(N0)
    keep = np.empty(N0, dtype=np.bool_)
    n = N0
    nit = 0
    for t in range(1, max_iter + 1):
        nit = t
        sample_memory(rng, mem_f, mem_cr, Fi, CRi, n)
        order = stable_argsort(f[:n])
        current_to_pbest_bin(rng, X, n, arch, n_arch, order, pbest_count(p, n), Fi, CRi,
                             U)
        repair_midpoint(U[:n], X[:n], lb, ub)
        nfev += evaluate_budget(problem, U[:n], fu[:n], nfev, max_nfev)
        gfit = update_best(gbest, gfit, U[:n], fu[:n])

        n_good = record_successes(f, fu, Fi, CRi, n, improved, good_f, good_cr, good_w)
        n_arch = archive_insert(rng, arch, n_arch, cap, X[:n], improved[:n])
        for i in range(n):
            if fu[i] <= f[i]:
                f[i] = fu[i]
                for j in range(D):
                    X[i, j] = U[i, j]
        mem_pos = update_memories(mem_f, mem_cr, mem_pos, good_f, good_cr, good_w, n_good)

        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break

        plan = lpsr_size(N0, N_min, min(nfev / horizon, 1.0))
        if n > plan:
            shrink_population(f, X, keep, n, plan)
            n = plan
            cap = round_half_up(r_arc * n)
            n_arch = archive_trim(rng, arch, n_arch, cap)
    return gbest, gfit, nfev, nit, history[:nit]


def _final_size(n: int, p) -> int:
    return min(max(4, int(p["N_min"])), n)


def _evals_per_iter(n: int, p) -> float:
    return log_mean(n, _final_size(n, p))


LSHADE = AlgorithmSpec(
    name="L-SHADE",
    kernel=lshade_kernel,
    domains={"r_arc": Param(2.6, 0, 10, note="archive rows per population row"),
             "p": Param(0.11, 0, 1, low_open=True, note="p-best rate"),
             "H": Param(6.0, 1, MAX_POP, integer=True, note="memory slots"),
             "N_min": Param(4.0, 4, MAX_POP, integer=True, note="at most pop_size")},
    pop_size=126,
    max_iter=1000,
    citation="Tanabe, Fukunaga (2014), IEEE CEC 2014, 1658-1665 (L-SHADE: SHADE's "
             "current-to-pbest/1/bin with archive and success-history adaptation, plus linear "
             "population size reduction)",
    presets={
        # N_init = 18·Dim = 126 for the 7-DOF arm; iterations whose evaluations match the
        # budget N·max_t of the other algorithms (Table 3 of the EOSMA paper): 25,013 and
        # 100,004 evaluations per run (without a target stop)
        "scenario1": {"pop_size": 126, "max_iter": 704},
        "scenario2": {"pop_size": 126, "max_iter": 2825},
    },
    evals_per_iter=_evals_per_iter,
    min_pop_size=4,
)
