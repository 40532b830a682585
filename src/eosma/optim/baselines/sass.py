"""SASS: self-adaptive spherical search of Kumar et al. (2020).

Kumar A. et al. "A self-adaptive spherical search algorithm for real-world constrained
optimization problems", GECCO '20 Companion (CEC 2020 real-world competition), 13–14 (2020)
(co-authors as recalled: Das S., Zelinka I.; not checked against the paper here); built on
the spherical search algorithm of Kumar A., Misra R. K., Singh D., Mishra S., Das S. "The
spherical search algorithm for bound-constrained global optimization problems", Applied Soft
Computing 85, 105734 (2019): trial point
y_i = x_i + c_i·A·B_i·Aᵀ·z_i (A orthogonal, B_i a binary diagonal matrix of rank ≈ rd_i·D),
search directions towards-rand z_i = x_r3 + x_r1 − x_r2 − x_i and towards-best
z_i = x_pbest + x_r1 − x̃_r1 − x_i, greedy selection; SASS adds L-SHADE's success-history
adaptation of c and rd, an external archive and linear population size reduction.
Parameters from the EOSMA paper's Table 3: N = [18·Dim, 4] (linearly reduced), rd = 0.5,
c = 0.7, archive rate Ar = 1.4, memory size Ms = 100; p-best rate 0.11 and the final size 4
as in the SASS code.

Population size: the rows of the given X0 are the initial population N_init (the paper's
18·Dim), and the population shrinks to ``N_min`` (4). A dimension-free default cannot be
18·Dim, so the spec's default ``pop_size`` is 126 = 18·7 for the paper's 7-DOF arm, and its
``scenario1`` / ``scenario2`` presets keep 126 with the number of iterations that spends the
other algorithms' budgets of the paper (N·max_t = 25,000 and 100,000 evaluations). For another
dimension pass ``pop_size=18 * dim``.

Choices where the sources leave something open (taken from the SASS code as ported to Julia
in Clapeyron.jl, where not said otherwise):

* parameters per individual: k a random memory slot; c_i = Cauchy(M_c[k], 0.1) redrawn while
  ≤ 0, truncated to 1; rd_i = N(M_rd[k], 0.1) clipped to [0, 1], or 0 once M_rd[k] is the
  terminal value −1. Memories of Ms slots start at c and rd.
* the better half of the population (by fitness) uses towards-rand, the rest towards-best:
  r3 a random derangement, r1 ≠ i, r3 from the population, r2 ≠ i, r1, r3 from the
  population and the archive; pbest one of the best max(round(0.11·N), 2); x̃ the "shadow"
  population (random at the start, then the parents replaced by better trials), its rows
  shuffled every generation.
* A: the code's fast orthogonal matrix, a rotation by π/2 − 10⁻¹² in the coordinate pairs of
  a random permutation (the last coordinate of an odd D untouched), one per generation.
* B_i: coordinate j of Aᵀz_i is kept when rand < rd_i, plus one random coordinate always.
* bounds: a coordinate of y_i past a bound is put halfway between x_i and that bound (the
  L-SHADE rule; the port's ``confine!(…, 0.5)``).
* selection strict (y_i replaces x_i when better); the replaced parents enter the archive
  (capacity round(Ar·N), random members dropped past it, as in L-SHADE) and the shadow rows.
* memory update, when some trial improved: the slot at a cyclic pointer takes the weighted
  Lehmer mean of the successful c (weights: fitness improvements) and of rd (−1 when all
  successful rd are 0 or the slot already holds −1); the pointer advances only on success,
  as in L-SHADE (the port advances it with the generation count).
* linear population size reduction after every generation to
  round(N_min·r + N_init·(1 − r)), the worst removed, with r the progress ratio. The source
  uses r = nfe/max_nfe; here r = max(nfev/max_nfev, t/max_iter), whichever limit is nearer its
  end: with the budget unlimited (``max_nfev=None``) it is the iteration ratio t/max_iter, with
  a binding budget the source's evaluation ratio. The archive shrinks with it.
* the initial population is evaluated before the loop (counted, no iteration); iteration t
  then evaluates the current population size, about (N_init + N_min)/2 per iteration on
  average when max_iter ends the run.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma._loops import stable_argsort
from eosma.checks import Param
from eosma.optim.base import MAX_POP, AlgorithmSpec
from eosma.optim.baselines._de_ops import (
    archive_trim,
    archive_update,
    derangement,
    index_excluding,
    shuffle,
    shuffle_rows,
)
from eosma.optim.baselines._shade_ops import (
    compact_rows,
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
    uniform_population,
    update_best,
)
from eosma.optim.rng import rand, randint

_THETA = 1e-12  # the code's rotation parameter of its orthogonal matrix


@njit(cache=True, inner=True)
def _rotation(rng, A, perm):
    """The SASS code's orthogonal matrix: identity, with [[sin θ, cos θ], [−cos θ, sin θ]]
    in the coordinate pairs (l_1, l_2), (l_3, l_4), … of a random permutation l."""
    D = A.shape[0]
    for a in range(D):
        perm[a] = a
        for b in range(D):
            A[a, b] = 1.0 if a == b else 0.0
    shuffle(rng, perm, D)
    s = np.sin(_THETA)
    c = np.cos(_THETA)
    for k in range(0, D - 1, 2):
        a = perm[k]
        b = perm[k + 1]
        A[a, a] = s
        A[b, b] = s
        A[a, b] = c
        A[b, a] = -c


@njit(cache=True)
def sass_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    rd, c, Ar = params[0], params[1], params[2]
    Ms = max(1, int(params[3]))
    p_best = params[4]
    N0, D = X.shape
    N_min = min(max(4, int(params[5])), N0)
    X = X.copy()
    f = np.empty(N0)
    history = np.empty(max(max_iter, 1))
    gbest, gfit, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    if done:
        return gbest, gfit, nfev, 0, history[:1]

    shadow = uniform_population(rng, lb, ub, N0)
    cap = round_half_up(Ar * N0)
    arch = np.empty((cap + N0, D))
    n_arch = 0
    mem_c = np.full(Ms, c)
    mem_rd = np.full(Ms, rd)
    mem_pos = 0
    U = np.empty((N0, D))
    fu = np.empty(N0)
    ci = np.empty(N0)
    rdi = np.empty(N0)
    r1 = np.empty(N0, dtype=np.int64)
    r2 = np.empty(N0, dtype=np.int64)
    r3 = np.empty(N0, dtype=np.int64)
    better = np.empty(N0, dtype=np.bool_)
    improved = np.zeros(N0, dtype=np.bool_)
    good_c = np.empty(N0)
    good_rd = np.empty(N0)
    good_w = np.empty(N0)
    keep = np.empty(N0, dtype=np.bool_)
    A = np.empty((D, D))
    lperm = np.empty(D, dtype=np.int64)
    z = np.empty(D)
    w = np.empty(D)
    n = N0
    nit = 0
    for t in range(1, max_iter + 1):
        nit = t
        # control parameters from the success-history memories
        sample_memory(rng, mem_c, mem_rd, ci, rdi, n)
        shuffle_rows(rng, shadow, n)
        # indices: r3 derangement, r1 ≠ i, r3; r2 ≠ i, r1, r3 in population ∪ archive
        derangement(rng, r3, n)
        n_all = n + n_arch
        for i in range(n):
            r1[i] = index_excluding(rng, n, i, r3[i], -1)
            r2[i] = index_excluding(rng, n_all, i, r1[i], r3[i])
        order = stable_argsort(f[:n])
        half = n // 2
        for a in range(n):
            better[order[a]] = a < half
        p_np = pbest_count(p_best, n)
        _rotation(rng, A, lperm)
        for i in range(n):
            if better[i]:  # towards-rand
                base = X[r3[i]]
                other = X[r2[i]] if r2[i] < n else arch[r2[i] - n]
            else:  # towards-best
                base = X[order[randint(rng, p_np)]]
                other = shadow[r1[i]]
            for j in range(D):
                z[j] = base[j] + X[r1[i], j] - other[j] - X[i, j]
            jr = randint(rng, D)
            for a in range(D):  # w = c_i · B_i · Aᵀ z
                s = 0.0
                for b in range(D):
                    s += A[b, a] * z[b]
                w[a] = ci[i] * s if (a == jr or rand(rng) < rdi[i]) else 0.0
            for a in range(D):  # y = x + A w
                s = 0.0
                for b in range(D):
                    s += A[a, b] * w[b]
                U[i, a] = X[i, a] + s
        repair_midpoint(U[:n], X[:n], lb, ub)
        nfev += evaluate_budget(problem, U[:n], fu[:n], nfev, max_nfev)
        gfit = update_best(gbest, gfit, U[:n], fu[:n])

        # selection, archive, shadow population, memories
        n_good = record_successes(f, fu, ci, rdi, n, improved, good_c, good_rd, good_w)
        n_arch = archive_update(rng, arch, n_arch, cap, X[:n], improved[:n])
        for i in range(n):
            if improved[i]:
                f[i] = fu[i]
                for j in range(D):
                    shadow[i, j] = X[i, j]
                    X[i, j] = U[i, j]
        mem_pos = update_memories(mem_c, mem_rd, mem_pos, good_c, good_rd, good_w, n_good)

        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break

        # linear population size reduction
        ratio = max(nfev / max_nfev, t / max_iter)
        plan = lpsr_size(N0, N_min, ratio)
        if n > plan:
            shrink_population(f, X, keep, n, plan)
            compact_rows(shadow, keep, n)
            n = plan
            cap = round_half_up(Ar * n)
            n_arch = archive_trim(rng, arch, n_arch, cap)
    return gbest, gfit, nfev, nit, history[:nit]


def _final_size(n: int, p) -> int:
    return min(max(4, int(p["N_min"])), n)


def _evals_per_iter(n: int, p) -> float:
    return 0.5 * (n + _final_size(n, p))


SASS = AlgorithmSpec(
    name="SASS",
    kernel=sass_kernel,
    domains={"rd": Param(0.5, 0, 1), "c": Param(0.7, 0, 1, low_open=True),
             "Ar": Param(1.4, 0, 10, note="archive rows per population row"),
             "Ms": Param(100.0, 1, MAX_POP, integer=True),
             "p_best": Param(0.11, 0, 1, low_open=True),
             "N_min": Param(4.0, 4, MAX_POP, integer=True, note="at most pop_size")},
    pop_size=126,
    max_iter=1000,
    citation="Kumar et al. (2020), GECCO'20 Companion 13-14 (SASS); spherical "
             "search: Kumar, Misra, Singh, Mishra, Das (2019), Appl. Soft Comput. 85:105734, "
             "y = x + c A B A^T z",
    presets={
        # N_init = 18·Dim = 126 for the 7-DOF arm; iterations whose shrinking populations spend
        # the budget N·max_t of the other algorithms (Table 3): 25,017 and 100,028 evaluations
        "scenario1": {"pop_size": 126, "max_iter": 382},
        "scenario2": {"pop_size": 126, "max_iter": 1536},
    },
    evals_per_iter=_evals_per_iter,
    min_pop_size=4,
)
