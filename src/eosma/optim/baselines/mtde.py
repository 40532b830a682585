"""MTDE: multi-trial vector-based differential evolution of Nadimi-Shahraki et al. (2020).

Nadimi-Shahraki M. H., Taghian S., Mirjalili S., Faris H. "MTDE: An effective multi-trial
vector-based differential evolution algorithm and its applications for engineering design
problems", Applied Soft Computing 97, 106761 (2020): the winner-based distribution of the
population over three trial-vector producers (Definition 1 / Eq. 2 improvement rate,
Definition 2 / Eqs. 3–4 subpopulation sizes), the adaptive movement steps ca1 (Eq. 9) and
ca2 (Eq. 11), R-TVP, L-TVP and G-TVP, the life-time archive and the gbest history archive.
Parameters from the EOSMA paper's Table 3: WinIter = 20, H = 5, initial = 0.001, final = 2,
Mu = log(Dim), µ_F = 0.5, σ = 0.2, pr = 0.11. Where the paper leaves a detail open, the
authors' published MATLAB code (MTDE.m, version 1.0) is followed:

* ca1 = 2 − 2t/T, ca2 = initial − (initial − final)·((T − t)/T)^Mu with T = max_iter (the
  code's MaxGen = MaxFES/N) and Mu = ln D (computed from the problem, not a parameter).
* scale factor per individual: Cauchy(M_F[k], σ) redrawn while ≤ 0, truncated to 1, k a random
  slot of a memory of D slots started at µ_F; after each generation the slot at a cyclic
  pointer takes the improvement-weighted Lehmer mean of the F of every improved individual
  (the code includes G-TVP members, whose F is unused).
* R-TVP: v = x + F·(x_pbest − x) + F·(x_pworst − x) + ca1·(x_r − x), x_r from the union of
  the population and the life-time archive (r ≠ i). The code draws pbest and pworst from the
  whole R subpopulation although its comment says "top 100p%"; here they come from the best
  and the worst max(round(pr·N_R), 2) members of the R subpopulation with pr = 0.11 from
  Table 3 (pr = 1 gives the code's behaviour).
* L-TVP: v = x + ca2·(x_r − x) + F·(x_pm1 − x_pm2), x_r as in R-TVP; pm1, pm2 from the code's
  rotation of a random permutation a of the L subpopulation (pm1 = a[(k + s) mod N_L],
  pm2 = a[(k + 3) mod N_L], s ∈ {1, 2}); no crossover.
* G-TVP: v = X̂_gbest,i + ca2·(x_r1 − x_r2), r1 ≠ r2 ≠ k inside the G subpopulation, X̂_gbest
  the gbest history archive repeated down the population (row i takes member i mod count).
* R-TVP and G-TVP cross over with the code's transformation matrix M: row i keeps
  (perm(i) mod D) + 1 parent coordinates at random positions (rows of a lower-triangular
  all-ones matrix, shuffled within and across rows), the rest from v. One row in D is thus
  a copy of its parent, as in the code.
* distribution: every WinIter iterations the producer with the largest improvement rate
  (improvements + 1) / (individuals assigned) since the last switch wins; losers get
  floor(0.2·N) individuals each, the winner the rest (the paper's policy; the code's third
  case gives a winning G-TVP only 0.2·N, which is taken as a slip). R-TVP wins at the start.
* life-time archive: the parents replaced by better trial vectors, at most N, the oldest
  forgotten first. The code's ``updateArchive`` is not published with MTDE.m; a first-in
  first-out archive is what its ``lifeTimeCounter`` and the IMTDE code of Hadikhani (2022)
  suggest.
* gbest history (H members): after each generation the best fitness enters when it is below
  the archive mean and not already in it (MATLAB's ismembertol, relative tolerance 1e-12);
  when full it replaces the worst member.
* selection: a trial replaces its parent when strictly better (``Fit_X_trial < pbestval``).
* bounds: ``boundConstraint(ui, lu)`` of the MTDE code is not published either; its two
  arguments (no parent) match ``boundConstraint2(vi, lu)`` of the same group's MTV-SCA code,
  which redraws a coordinate in the quarter of the range next to the bound it crossed. That
  rule is used here.
* each iteration evaluates N trial vectors; the initial population adds N before the first
  iteration. Needs N ≥ 15 so that every subpopulation holds at least 3 members (G-TVP's two
  distinct partners).
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.checks import Param
from eosma.optim.base import MAX_ITER, MAX_POP, AlgorithmSpec
from eosma.optim.baselines._de_ops import (
    cauchy_positive,
    draw_distinct,
    fifo_archive_update,
    index_excluding,
    reinit_near_bounds,
    shuffle,
    weighted_lehmer_mean,
)
from eosma.optim.ops import evaluate_budget, initial_evaluation, record_and_stop, update_best
from eosma.optim.rng import permutation, randint

_R, _L, _G = 0, 1, 2


@njit(cache=True, inner=True)
def _keep_parent_mask(rng, count, pos, keep):
    """keep[j] = True for ``count`` random coordinates (the 1s of one row of the code's M)."""
    D = keep.shape[0]
    for j in range(D):
        pos[j] = j
        keep[j] = False
    for a in range(count):  # partial Fisher-Yates: the first ``count`` of a random order
        b = a + randint(rng, D - a)
        pos[a], pos[b] = pos[b], pos[a]
        keep[pos[a]] = True


@njit(cache=True, inline="always")
def _winner(n_imp, n_fes, win):
    """The group with the best improvement rate (Definitions 1–2), counts reset."""
    best_rate = -1.0
    for g in range(3):
        rate = n_imp[g] / n_fes[g] if n_fes[g] > 0 else np.inf
        if rate > best_rate:
            best_rate = rate
            win = g
    n_imp[:] = 1.0
    n_fes[:] = 0.0
    return win


@njit(cache=True, inline="always")
def _distribute(rng, N, win, portion, group, members, n_members, n_fes):
    """Winner-based distribution (Eqs. 2–4): ``portion`` random agents to each loser group,
    the rest to the winner."""
    perm = permutation(rng, N)
    k = 0
    n_members[:] = 0
    for g in range(3):
        if g == win:
            continue
        for _ in range(portion):
            i = perm[k]
            k += 1
            group[i] = g
            members[g, n_members[g]] = i
            n_members[g] += 1
    while k < N:
        i = perm[k]
        k += 1
        group[i] = win
        members[win, n_members[win]] = i
        n_members[win] += 1
    for g in range(3):
        n_fes[g] += n_members[g]


@njit(cache=True, inline="always")
def _r_tvp(rng, X, f, arch, n_all, members, nR, Fv, row_perm, pr, ca1, U, rank_f, pos, keep):
    """R-TVP: representative-based moves towards a p-best and away from a p-worst member."""
    N, D = X.shape
    for a in range(nR):
        rank_f[a] = f[members[_R, a]]
    order = np.argsort(rank_f[:nR], kind="mergesort")
    p_np = min(max(int(np.floor(pr * nR + 0.5)), 2), nR)
    for a in range(nR):
        i = members[_R, a]
        pb = members[_R, order[randint(rng, p_np)]]
        pw = members[_R, order[nR - 1 - randint(rng, p_np)]]
        r = index_excluding(rng, n_all, i, -1, -1)
        xr = X[r] if r < N else arch[r - N]
        _keep_parent_mask(rng, row_perm[i] % D + 1, pos, keep)
        F = Fv[i]
        for j in range(D):
            if keep[j]:
                U[i, j] = X[i, j]
            else:
                U[i, j] = (X[i, j] + F * (X[pb, j] - X[i, j])
                           + F * (X[pw, j] - X[i, j]) + ca1 * (xr[j] - X[i, j]))


@njit(cache=True, inline="always")
def _l_tvp(rng, X, arch, n_all, members, nL, Fv, ca2, U, rot):
    """L-TVP: local moves between members of a shuffled ring."""
    N, D = X.shape
    for a in range(nL):
        rot[a] = a
    shuffle(rng, rot, nL)
    s = 1 + randint(rng, 2)
    for a in range(nL):
        i = members[_L, a]
        pm1 = members[_L, rot[(a + s) % nL]]
        pm2 = members[_L, rot[(a + 3) % nL]]
        r = index_excluding(rng, n_all, i, -1, -1)
        xr = X[r] if r < N else arch[r - N]
        F = Fv[i]
        for j in range(D):
            U[i, j] = X[i, j] + ca2 * (xr[j] - X[i, j]) + F * (X[pm1, j] - X[pm2, j])


@njit(cache=True, inline="always")
def _g_tvp(rng, X, members, nG, gh_X, count, row_perm, ca2, U, pos, keep, pair):
    """G-TVP: moves from the gbest history archive along member differences."""
    D = X.shape[1]
    for a in range(nG):
        i = members[_G, a]
        draw_distinct(rng, nG, a, 2, pair)
        x1 = members[_G, pair[0]]
        x2 = members[_G, pair[1]]
        gh = i % count
        _keep_parent_mask(rng, row_perm[i] % D + 1, pos, keep)
        for j in range(D):
            if keep[j]:
                U[i, j] = X[i, j]
            else:
                U[i, j] = gh_X[gh, j] + ca2 * (X[x1, j] - X[x2, j])


@njit(cache=True, inline="always")
def _gbest_history(X, f, gh_X, gh_f, count, H):
    """Add the population's best to the gbest history archive when it beats the archive's mean
    and is not in it yet (the worst member gives way once ``H`` are held); the new count."""
    N = X.shape[0]
    b = 0
    for i in range(1, N):
        if f[i] < f[b]:
            b = i
    fb = f[b]
    mean_h = 0.0
    scale = abs(fb)
    for h in range(count):
        mean_h += gh_f[h]
        scale = max(scale, abs(gh_f[h]))
    mean_h /= count
    member = False
    for h in range(count):
        if abs(gh_f[h] - fb) <= 1e-12 * scale:
            member = True
    if fb < mean_h and not member:
        if count >= H:
            w = 0
            for h in range(1, count):
                if gh_f[h] > gh_f[w]:
                    w = h
        else:
            w = count
            count += 1
        gh_f[w] = fb
        gh_X[w] = X[b]
    return count


@njit(cache=True, inline="always")
def _select(X, f, U, fu, group, n_imp, Fv, good_F, good_w, improved, arch, n_arch, head, mem,
            mem_pos):
    """Population update: improvement counts, life-time archive, F memory (weighted Lehmer
    mean of the successful F), greedy selection; the archive's and memory's new positions."""
    N, D = X.shape
    n_good = 0
    for i in range(N):
        improved[i] = fu[i] < f[i]
        if improved[i]:
            n_imp[group[i]] += 1.0
            good_F[n_good] = Fv[i]
            good_w[n_good] = f[i] - fu[i]
            n_good += 1
    n_arch, head = fifo_archive_update(arch, n_arch, head, X, improved)
    if n_good > 0:
        m = weighted_lehmer_mean(good_F, good_w, n_good)
        if np.isfinite(m):
            mem[mem_pos] = m
            mem_pos = (mem_pos + 1) % D
    for i in range(N):
        if improved[i]:
            f[i] = fu[i]
            for j in range(D):
                X[i, j] = U[i, j]
    return n_arch, head, mem_pos


@njit(cache=True)
def mtde_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    WinIter = max(1, int(params[0]))
    H = max(1, int(params[1]))
    initial, final, mu_f, sigma, pr = params[2], params[3], params[4], params[5], params[6]
    N, D = X.shape
    X = X.copy()
    f = np.empty(N)
    U = np.empty((N, D))
    fu = np.empty(N)
    Fv = np.empty(N)
    history = np.empty(max(max_iter, 1))
    gbest, gfit, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    if done:
        return gbest, gfit, nfev, 0, history[:1]

    mu_exp = np.log(D)
    mem = np.full(D, mu_f)  # scale-factor memory, D slots
    mem_pos = 0
    arch = np.empty((N, D))  # life-time archive
    n_arch = 0
    head = 0
    gh_X = np.empty((H, D))  # gbest history archive
    gh_f = np.empty(H)
    gh_X[0] = gbest
    gh_f[0] = gfit
    count = 1
    win = _R
    n_imp = np.ones(3)
    n_fes = np.zeros(3)
    portion = int(0.2 * N)
    group = np.empty(N, dtype=np.int64)
    members = np.empty((3, N), dtype=np.int64)
    n_members = np.zeros(3, dtype=np.int64)
    rot = np.empty(N, dtype=np.int64)
    rank_f = np.empty(N)
    improved = np.zeros(N, dtype=np.bool_)
    good_F = np.empty(N)
    good_w = np.empty(N)
    keep = np.empty(D, dtype=np.bool_)
    pos = np.empty(D, dtype=np.int64)
    pair = np.empty(2, dtype=np.int64)
    nit = 0
    for t in range(1, max_iter + 1):
        nit = t
        ca1 = 2.0 - t * (2.0 / max_iter)  # Eq. 9
        ca2 = initial - (initial - final) * ((max_iter - t) / max_iter) ** mu_exp  # Eq. 11
        for i in range(N):
            Fv[i] = cauchy_positive(rng, mem[randint(rng, D)], sigma)
        row_perm = permutation(rng, N)  # row order of the transformation matrix M
        if t % WinIter == 0:
            win = _winner(n_imp, n_fes, win)
        _distribute(rng, N, win, portion, group, members, n_members, n_fes)
        n_all = N + n_arch
        if n_members[_R] > 0:
            _r_tvp(rng, X, f, arch, n_all, members, n_members[_R], Fv, row_perm, pr, ca1, U,
                   rank_f, pos, keep)
        if n_members[_L] > 0:
            _l_tvp(rng, X, arch, n_all, members, n_members[_L], Fv, ca2, U, rot)
        _g_tvp(rng, X, members, n_members[_G], gh_X, count, row_perm, ca2, U, pos, keep, pair)
        reinit_near_bounds(U, lb, ub, rng)
        nfev += evaluate_budget(problem, U, fu, nfev, max_nfev)
        n_arch, head, mem_pos = _select(X, f, U, fu, group, n_imp, Fv, good_F, good_w,
                                        improved, arch, n_arch, head, mem, mem_pos)
        gfit = update_best(gbest, gfit, U, fu)
        count = _gbest_history(X, f, gh_X, gh_f, count, H)
        if record_and_stop(history, t - 1, gfit, nfev, max_nfev, target):
            break
    return gbest, gfit, nfev, nit, history[:nit]


MTDE = AlgorithmSpec(
    name="MTDE",
    kernel=mtde_kernel,
    domains={"WinIter": Param(20.0, 1, MAX_ITER, integer=True),
             "H": Param(5.0, 1, MAX_POP, integer=True), "initial": Param(0.001, 0),
             "final": Param(2.0, 0), "mu_f": Param(0.5, 0, 1, low_open=True),
             "sigma": Param(0.2, 0, low_open=True), "pr": Param(0.11, 0, 1, low_open=True)},
    pop_size=100,
    max_iter=1000,
    citation="Nadimi-Shahraki, Taghian, Mirjalili, Faris (2020), Appl. Soft Comput. 97:106761, "
             "Eqs. 2-4 (winner-based distribution), Eq. 9 (ca1), Eq. 11 (ca2), R-/L-/G-TVP",
    min_pop_size=15,
)
