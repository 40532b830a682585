"""CMA-ES: Hansen's (μ/μ_w, λ)-CMA-ES, and IPOP-CMA-ES, its restarts with a doubling
population (Auger & Hansen 2005).

Hansen N. "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772 (2016): sampling
x_k = m + σ·B·D·z_k, z_k ~ N(0, I) (Eqs. 38–40); mean m ← m + c_m σ Σ_{i≤μ} w_i y_{i:λ}
with c_m = 1 (Eqs. 41–42); cumulative step-size adaptation p_σ ← (1 − c_σ) p_σ +
√(c_σ(2 − c_σ)μ_eff) C^{-1/2}⟨y⟩_w, σ ← σ exp((c_σ/d_σ)(‖p_σ‖/E‖N(0, I)‖ − 1)) (Eqs. 43–44);
p_c ← (1 − c_c) p_c + h_σ √(c_c(2 − c_c)μ_eff)⟨y⟩_w, h_σ = 1 iff
‖p_σ‖/√(1 − (1 − c_σ)^{2(g+1)}) < (1.4 + 2/(n + 1)) E‖N(0, I)‖ (Eq. 45);
C ← (1 + c_1 δ(h_σ) − c_1 − c_μ Σ_j w_j) C + c_1 p_c p_cᵀ + c_μ Σ_i w°_i y_{i:λ} y_{i:λ}ᵀ,
w°_i = w_i·(1 if w_i ≥ 0 else n/‖C^{-1/2} y_{i:λ}‖²), δ(h) = (1 − h) c_c(2 − c_c) (Eqs. 46–47);
every strategy parameter from Table 1 (:func:`~eosma.optim.baselines._cma_ops.strategy`),
**with** the negative weights of active CMA (as pycma's default ``CMA_active=True``);
E‖N(0, I)‖ ≈ √n (1 − 1/(4n) + 1/(21n²)).
Auger A., Hansen N. "A Restart CMA Evolution Strategy With Increasing Population Size",
IEEE CEC 2005, 1769–1776: restart when a stopping rule of Sect. 2 fires, with the population
size multiplied by 2 (``inc_popsize``) and a fresh mean uniform in the box.

Choices where the sources leave something open:

* λ is the row count N of X0 (``pop_size``). Table 1's λ = 4 + ⌊3 ln n⌋ is 9 for the 7-joint
  arms, the spec's default; for another dimension pass ``pop_size``. In the paper's IK
  scenarios (Table 3 budget, no preset) λ = 50 and 100 with 500 and 1000 iterations: the
  25,000 / 100,000 evaluations of the other algorithms, plus the initial N.
* μ = ⌊λ/2⌋; an odd λ has a zero weight at i = μ + 1 (w'_i = 0), as in the tutorial.
* search space: the normalised box u = (x − lb)/(ub − lb) ∈ [0, 1]^D, so that one σ serves
  every coordinate (σ0 = ``sigma0`` × the range, 0.3 by default: pycma's documentation
  expects the optimum within x0 ± 3σ0, which then spans about the whole box from any x0).
* initial mean: X0 is evaluated (N evaluations, no iteration) and its best row is the mean,
  so that a seed row of ``x0`` is where the search starts; an IPOP restart draws its mean
  uniformly in the box (Auger & Hansen), without evaluating it.
* bounds: pycma's default ``BoundTransform`` (``BoxConstraintsLinQuadTransformation``): the
  distribution lives in an unbounded genotype y; each sample is evaluated at
  u = T(y) ∈ [0, 1]^D, T periodic, the identity on [0.05, 0.95] and quadratic within 0.05 of
  a bound (pycma's margin max(1, |b|)/20 for b = 0, 1), and the update uses y. The first
  mean is T⁻¹ of the best point of X0, as pycma maps its x0. Results are the evaluated points.
* C^{-1/2} y_{i:λ} = B z_{i:λ}: B and D are those that sampled the generation.
* B and D come from ``numpy.linalg.eigh`` of the symmetrised C every
  ⌈1/(10 n (c_1 + c_μ))⌉ generations (Appendix B.2's lazy update).
* stopping rules (Auger & Hansen 2005, Sect. 2): equalfunvals and TolFun = 1e-12 over the last
  10 + ⌈30n/λ⌉ generations, TolX = 1e-12·σ0, noeffectaxis, noeffectcoord, conditioncov 1e14;
  also a non-finite C or σ. CMA-ES ends its run there (``nit`` < ``max_iter``, as pycma stops);
  IPOP-CMA-ES restarts.
* IPOP-CMA-ES's budget: the evaluations of a CMA-ES run with the same N and ``max_iter``,
  N·(max_iter + 1), within ``max_nfev``; λ·``inc_popsize`` is capped at 10⁶. Iterations are
  generations of all its runs, counted together. Auger & Hansen start from σ0 = (B − A)/2
  (as recalled, not checked against the paper here): the default here is CMA-ES's 0.3, so
  that the variants differ by the restarts only; pass ``sigma0=0.5`` for theirs.

Differences from pycma 4.x at its defaults, kept because the tutorial says so: pycma adds
1/4 to c_μ's numerator, multiplies c_1 by min(1, λ/6), tests h_σ as ‖p_σ‖²/n/(1 − (1 −
c_σ)^{2g}) < 2 + 4/(n + 1), caps σ's log-change at 1, mirrors samples when λ < 6 and has
further stopping rules (tolstagnation, tolflatfitness, tolupsigma). Random numbers come from
the run's stream, so runs are not pycma's bit for bit.
"""

from __future__ import annotations

import math

import numpy as np

from eosma._jit import njit
from eosma._loops import stable_argsort
from eosma.checks import Param
from eosma.optim.base import MAX_POP, AlgorithmSpec
from eosma.optim.baselines._cma_ops import decompose, from_box, should_restart, strategy, to_box
from eosma.optim.ops import (
    clip_row,
    evaluate_budget,
    initial_evaluation,
    record_and_stop,
    update_best,
)
from eosma.optim.rng import rand, randn

_END, _RESTART = 1, 0


@njit(cache=True, inner=True)
def _run(problem, lb, ub, m, lam, sigma0, rng, gbest, gfit, nfev, cap, nit, max_iter, target,
         history):
    """One CMA-ES run from genotype mean m (normalised coordinates, updated in place).
    Returns (status, gfit, nfev, nit): _END when the budget, the target or max_iter is
    reached, _RESTART when a stopping rule fires."""
    n = m.shape[0]
    w, mu, mueff, cs, ds, cc, c1, cmu = strategy(lam, n)
    chi_n = math.sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n))
    sum_w = 0.0
    for i in range(lam):
        sum_w += w[i]
    lazy = 1.0 / (10.0 * n * (c1 + cmu))
    sigma = sigma0
    C = np.eye(n)
    B = np.eye(n)
    Dg = np.ones(n)
    ps = np.zeros(n)
    pc = np.zeros(n)
    yw = np.empty(n)
    bz = np.empty(n)
    Z = np.empty((lam, n))
    Y = np.empty((lam, n))
    X = np.empty((lam, n))
    f = np.empty(lam)
    wo = np.empty(lam)
    hist = np.empty(10 + math.ceil(30.0 * n / lam))
    since = 0
    g = 0
    while True:
        for k in range(lam):  # x_k = m + σ B D z_k, evaluated at lb + T(x_k)·(ub − lb)
            for j in range(n):
                Z[k, j] = randn(rng)
            for a in range(n):
                s = 0.0
                for j in range(n):
                    s += B[a, j] * Dg[j] * Z[k, j]
                Y[k, a] = s
                X[k, a] = lb[a] + to_box(m[a] + sigma * s) * (ub[a] - lb[a])
            clip_row(X, k, lb, ub)
        nfev += evaluate_budget(problem, X, f, nfev, cap)
        gfit = update_best(gbest, gfit, X, f)
        done = record_and_stop(history, nit, gfit, nfev, cap, target)
        nit += 1
        g += 1
        if done or nit >= max_iter:
            return _END, gfit, nfev, nit
        order = stable_argsort(f)
        for a in range(n):  # ⟨y⟩_w and C^{-1/2}⟨y⟩_w = B Σ w_i z_i
            yw[a] = 0.0
            bz[a] = 0.0
        for i in range(mu):
            k = order[i]
            for a in range(n):
                yw[a] += w[i] * Y[k, a]
        for a in range(n):
            s = 0.0
            for i in range(mu):
                k = order[i]
                for j in range(n):
                    s += B[a, j] * w[i] * Z[k, j]
            bz[a] = s
        norm = 0.0
        cs_fac = math.sqrt(cs * (2.0 - cs) * mueff)
        for a in range(n):
            m[a] += sigma * yw[a]
            ps[a] = (1.0 - cs) * ps[a] + cs_fac * bz[a]
            norm += ps[a] * ps[a]
        norm = math.sqrt(norm)
        hsig = norm / math.sqrt(1.0 - (1.0 - cs) ** (2 * g)) < (1.4 + 2.0 / (n + 1)) * chi_n
        h = 1.0 if hsig else 0.0
        sigma *= math.exp((cs / ds) * (norm / chi_n - 1.0))
        cc_fac = h * math.sqrt(cc * (2.0 - cc) * mueff)
        for a in range(n):
            pc[a] = (1.0 - cc) * pc[a] + cc_fac * yw[a]
        for i in range(lam):  # w°: negative weights scaled by n/‖C^{-1/2} y‖² = n/‖z‖²
            if w[i] >= 0.0:
                wo[i] = w[i]
            else:
                z2 = 0.0
                for j in range(n):
                    z2 += Z[order[i], j] ** 2
                wo[i] = w[i] * n / max(z2, 1e-300)
        decay = 1.0 + c1 * (1.0 - h) * cc * (2.0 - cc) - c1 - cmu * sum_w
        for a in range(n):
            for b in range(a, n):
                s = 0.0
                for i in range(lam):
                    k = order[i]
                    s += wo[i] * Y[k, a] * Y[k, b]
                C[a, b] = decay * C[a, b] + c1 * pc[a] * pc[b] + cmu * s
                C[b, a] = C[a, b]
        since += 1
        if since >= lazy:
            since = 0
            if not decompose(C, B, Dg):
                return _RESTART, gfit, nfev, nit
        hist[(g - 1) % hist.shape[0]] = f[order[0]]
        if should_restart(g, hist, f, m, sigma, C, B, Dg, pc, sigma0):
            return _RESTART, gfit, nfev, nit


@njit(cache=True, inner=True)
def _cma(problem, lb, ub, X, max_iter, max_nfev, target, rng, sigma0, inc):
    """CMA-ES (inc = 0: one run) or IPOP-CMA-ES (inc ≥ 1: restarts, λ ← inc·λ)."""
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    history = np.empty(max(max_iter, 1))
    cap = max_nfev
    if inc > 0.0:
        cap = min(max_nfev, N * (max_iter + 1))
    gbest, gfit, nfev, done = initial_evaluation(problem, X, f, cap, target, history)
    if done:
        return gbest, gfit, nfev, 0, history[:1]
    m = np.empty(D)
    for j in range(D):
        span = ub[j] - lb[j]
        m[j] = from_box((gbest[j] - lb[j]) / span) if span > 0.0 else 0.5
    lam = N
    nit = 0
    while True:
        status, gfit, nfev, nit = _run(problem, lb, ub, m, lam, sigma0, rng, gbest, gfit,
                                       nfev, cap, nit, max_iter, target, history)
        if status == _END or inc <= 0.0:
            break
        lam = min(max(int(lam * inc), lam), MAX_POP)
        for j in range(D):
            m[j] = from_box(rand(rng))
    return gbest, gfit, nfev, nit, history[:nit]


@njit(cache=True)
def cmaes_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    sigma0 = params[0]
    return _cma(problem, lb, ub, X, max_iter, max_nfev, target, rng, sigma0, 0.0)


@njit(cache=True)
def ipop_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    sigma0, inc_popsize = params[0], params[1]
    return _cma(problem, lb, ub, X, max_iter, max_nfev, target, rng, sigma0, inc_popsize)


_SIGMA0 = Param(0.3, 0, 1, low_open=True, note="initial step size, fraction of each range")
_TUTORIAL = ("Hansen (2016), The CMA Evolution Strategy: A Tutorial, arXiv:1604.00772, "
             "Eqs. 38-47, Table 1 (active CMA weights); bounds: pycma BoundTransform")

CMAES = AlgorithmSpec(
    name="CMA-ES",
    kernel=cmaes_kernel,
    domains={"sigma0": _SIGMA0},
    pop_size=9,
    max_iter=1000,
    citation=_TUTORIAL,
    min_pop_size=4,
)

IPOP_CMAES = AlgorithmSpec(
    name="IPOP-CMA-ES",
    kernel=ipop_kernel,
    domains={"sigma0": _SIGMA0,
             "inc_popsize": Param(2.0, 1, 10, note="population factor per restart")},
    pop_size=9,
    max_iter=1000,
    citation="Auger, Hansen (2005), IEEE CEC 2005, 1769-1776 (IPOP restarts); " + _TUTORIAL,
    min_pop_size=4,
)
