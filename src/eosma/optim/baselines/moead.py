"""MOEA/D: the multiobjective evolutionary algorithm based on decomposition of Zhang and Li
(2007), with the Tchebycheff approach.

Zhang Q., Li H. "MOEA/D: A multiobjective evolutionary algorithm based on decomposition",
IEEE Trans. Evol. Comput. 11(6), 712–731 (2007); the EOSMA paper's reference 60.

* Tchebycheff subproblem j (Section II-B): g(x | λ^j, z*) = max_k λ^j_k |f_k(x) − z*_k|;
* N uniformly spread weight vectors: every component in {0, 1/H, …, H/H}, summing to 1
  (simplex-lattice, Section V), N = C(H + M − 1, M − 1); with two objectives H = N − 1 and
  λ^i = (i/H, 1 − i/H), i = 0 … N − 1;
* neighbourhood B(i): the indices of the T weight vectors closest to λ^i in Euclidean distance
  (itself included), T = 20 as in the paper's experiments (Section V);
* initialisation (Step 1): x^1 … x^N from X0, FV^i = F(x^i), z*_k = min_i f_k(x^i);
* each generation (Step 2), for i = 1 … N in order (steady state: later subproblems see the
  replacements of earlier ones): pick two indices k, l of B(i), make y from x^k, x^l by the
  genetic operators, evaluate it, update z*_k = min(z*_k, f_k(y)), and for every j ∈ B(i)
  replace x^j by y if g(y | λ^j, z*) ≤ g(x^j | λ^j, z*) (no limit on replacements);
* genetic operators for continuous problems (Section V): SBX (η_c = 20, crossover rate 1) and
  polynomial mutation (η_m = 20, rate 1/D; parameter ``pm_dim`` = rate·D), the bounded forms
  of :mod:`eosma.optim.baselines._sbx`. SBX gives two children; y is the first of them, which
  after SBX's random exchange of children is either with equal odds.

Variation: the EOSMA paper names MOEA/D with no operator (Table 4 lists no parameters of it)
and its MATLAB code is not public. This module follows Zhang & Li (2007), the cited paper,
with SBX + polynomial mutation; the DE operator and the δ / n_r rules of MOEA/D-DE (Li & Zhang
2009) belong to a later algorithm and are not used.

Choices where the paper is silent:

* k ≠ l (drawn uniformly from B(i); either may be i itself). T is capped at N;
* with M ≥ 3 objectives H is the largest with C(H + M − 1, M − 1) ≤ N and the population is
  the first C(H + M − 1, M − 1) rows of X0 (Zhang & Li fix N through H);
* weights with a zero component are used as they are (the paper's λ = (1, 0) subproblem
  minimises f_1 alone);
* the bounded operators keep y inside [lb, ub], so the problem-specific repair of Step 2.2 is
  the identity (a clip to the box stays as a guard against NaN);
* the initial population is evaluated before the loop (N evaluations, no iteration); each
  generation then evaluates N children one by one: N evaluations per iteration. The run stops
  as soon as the budget is spent (after that child's updates);
* result: the paper keeps an external population EP of every non-dominated point found; as
  the other algorithms here report their own population or archive, this module returns the
  non-dominated, duplicate-free members of the final population (EP is not kept). Should they
  exceed ``archive_size`` (only when it is below N), the members of largest crowding distance
  are kept (NSGA-II's truncation).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import MAX_POP, AlgorithmSpec
from eosma.optim.baselines._nds import first_front
from eosma.optim.baselines._sbx import polynomial_mutation, sbx
from eosma.optim.ops import clip_bounds, evaluate_multi_budget
from eosma.optim.pareto import all_finite, budget_spent
from eosma.optim.rng import randint


@njit(cache=True, inner=True)
def _n_lattice(H, M):
    """C(H + M − 1, M − 1): the number of simplex-lattice weight vectors."""
    c = 1
    for k in range(1, M):
        c = c * (H + k) // k  # C(H + k, k), exact in integers
    return c


@njit(cache=True, inner=True)
def uniform_weights(N, M):
    """Simplex-lattice weights with the largest H giving at most N vectors (exactly N for
    M = 2: λ^i = (i/H, 1 − i/H), H = N − 1)."""
    H = 1
    while _n_lattice(H + 1, M) <= N:
        H += 1
    if _n_lattice(H, M) > N:
        raise ValueError("MOEA/D needs a population at least as large as the objective count")
    W = np.empty((_n_lattice(H, M), M))
    digits = np.zeros(M - 1, dtype=np.int64)
    n = 0
    total = (H + 1) ** (M - 1)
    for code in range(total):
        c = code
        s = 0
        for k in range(M - 1):
            digits[k] = c % (H + 1)
            c //= H + 1
            s += digits[k]
        if s > H:
            continue
        for k in range(M - 1):
            W[n, k] = digits[k] / H
        W[n, M - 1] = (H - s) / H
        n += 1
    return W


@njit(cache=True, inner=True)
def neighbourhoods(W, T):
    """B(i): indices of the T weight vectors nearest to W[i] (Euclidean), nearest first."""
    N, M = W.shape
    B = np.empty((N, T), dtype=np.int64)
    d = np.empty(N)
    for i in range(N):
        for j in range(N):
            s = 0.0
            for k in range(M):
                s += (W[i, k] - W[j, k]) ** 2
            d[j] = s
        B[i] = np.argsort(d, kind="mergesort")[:T]
    return B


@njit(cache=True, inner=True)
def tchebycheff(f, w, z):
    """g^te(x | λ, z*) = max_k λ_k |f_k − z*_k| (+inf for a point with a non-finite value)."""
    g = 0.0
    for k in range(f.shape[0]):
        if not np.isfinite(f[k]):
            return np.inf
        g = max(g, w[k] * abs(f[k] - z[k]))
    return g


@njit(cache=True)
def moead_kernel(problem, lb, ub, X, max_iter, max_nfev, capacity, rng, params):
    T, pc, eta_c, eta_m, pm_dim = params[0], params[1], params[2], params[3], params[4]
    M = problem[1]
    W = uniform_weights(X.shape[0], M)
    N = W.shape[0]
    D = X.shape[1]
    n_neigh = min(max(int(T), 2), N)  # T, within [2, N]
    B = neighbourhoods(W, n_neigh)
    pm = pm_dim / D
    P = X[:N].copy()
    F = np.empty((N, M))
    nfev = evaluate_multi_budget(problem, P, F, 0, max_nfev)
    z = np.full(M, np.inf)
    for i in range(N):
        for k in range(M):
            if np.isfinite(F[i, k]):
                z[k] = min(z[k], F[i, k])
    nit = 0
    if not budget_spent(nfev, max_nfev):
        Y = np.empty((1, D))
        FY = np.empty((1, M))
        c2 = np.empty(D)
        for t in range(1, max_iter + 1):
            nit = t
            for i in range(N):
                a = randint(rng, n_neigh)
                b = randint(rng, n_neigh - 1)
                if b >= a:
                    b += 1
                sbx(P[B[i, a]], P[B[i, b]], lb, ub, eta_c, pc, rng, Y[0], c2)
                polynomial_mutation(Y[0], lb, ub, eta_m, pm, rng)
                clip_bounds(Y, lb, ub)
                nfev += evaluate_multi_budget(problem, Y, FY, nfev, max_nfev)
                y_f = FY[0]
                if all_finite(y_f):
                    for k in range(M):
                        z[k] = min(z[k], y_f[k])
                    for jj in range(n_neigh):
                        j = B[i, jj]
                        if tchebycheff(y_f, W[j], z) <= tchebycheff(F[j], W[j], z):
                            P[j] = Y[0]
                            F[j] = y_f
                if budget_spent(nfev, max_nfev):
                    break
            if budget_spent(nfev, max_nfev):
                break
    AX, AF = first_front(P, F, capacity)
    return AX, AF, nfev, nit


MOEAD = AlgorithmSpec(
    name="MOEA/D",
    kernel=moead_kernel,
    domains={"T": Param(20.0, 2, MAX_POP, integer=True, note="at most pop_size"),
             "pc": Param(1.0, 0, 1), "eta_c": Param(20.0, 0), "eta_m": Param(20.0, 0),
             "pm_dim": Param(1.0, 0, note="mutation rate · D")},
    pop_size=100,
    max_iter=1000,
    citation="Zhang, Li (2007), IEEE Trans. Evol. Comput. 11(6):712-731, MOEA/D with the "
             "Tchebycheff approach, T = 20, SBX eta_c = 20 and polynomial mutation eta_m = 20, "
             "p_m = 1/D (Sect. II-B, III, V)",
    multiobjective=True,
    evals_per_iter=lambda n, p: float(n),
    min_pop_size=3,
)
