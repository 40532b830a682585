"""Fidelity of SMA, EO, MRFO, MPA, PFA and FPA to their sources.

Each test checks a figure of the source paper or a behaviour that follows from the source's
equations (and its authors' code) and would break if one of them were implemented otherwise.
"""

import numpy as np
from helpers import recording

from eosma.objectives import Problem
from eosma.optim import minimize


def _runs(problem, method, seeds, **kw):
    return np.array([minimize(problem, method, seed=s, **kw).fun for s in seeds])


def test_eo_sphere_f1_matches_the_paper():
    """Faramarzi et al. (2020), KBS 191:105190, results on F1 (sphere, 30-D, [−100, 100]^30,
    30 particles, 500 iterations, defaults a1 = 2, a2 = 1, GP = 0.5): mean 3.32e-40. Our mean
    of four runs must be of that order (within a factor 100 either way)."""
    problem = Problem.test_function("sphere", 30)
    vals = _runs(problem, "EO", range(4), pop_size=30, max_iter=500)
    assert 3.32e-42 < vals.mean() < 3.32e-38


def test_mpa_sphere_f1_matches_the_paper():
    """Faramarzi et al. (2020), ESWA 152:113377, results on F1 (sphere, 50-D, [−100, 100]^50,
    25 prey, 500 iterations, P = 0.5, FADs = 0.2): mean 3.2715e-21. Our mean of three runs
    must be of that order (within a factor 100 either way)."""
    problem = Problem.test_function("sphere", 50)
    vals = _runs(problem, "MPA", range(3), pop_size=25, max_iter=500)
    assert 3.27e-23 < vals.mean() < 3.27e-19


def test_mpa_evaluates_twice_per_iteration():
    """MPA.m evaluates the prey before and after the phase move: 2N points per iteration,
    no separate initial evaluation."""
    problem, seen = recording(lambda X: np.sum(X**2, axis=1), 4, 5.0)
    res = minimize(problem, "MPA", seed=0, pop_size=12, max_iter=9)
    assert [len(b) for b in seen] == [12] * 18
    assert res.nfev == 216 and res.nit == 9


def test_sma_relocates_on_the_box_diagonal():
    """Li et al. (2020) Eq. 2.7, X* = rand·(UB − LB) + LB with one scalar rand, as in the
    authors' SMA.m (``(ub-lb)*rand+lb``): every relocated agent lies on the box diagonal, so
    with z = 0.5 about half of the points evaluated after the first iteration have all
    coordinates equal (here lb = −ub). Any other move puts a point there with probability 0."""
    N, T, D = 20, 12, 6
    problem, seen = recording(lambda X: np.sum((X - 0.7) ** 2, axis=1), D, 5.0)
    minimize(problem, "SMA", seed=4, pop_size=N, max_iter=T, z=0.5)
    later = np.vstack(seen[1:])
    corner = np.all(np.abs(later) == 5.0, axis=1)
    diagonal = (np.ptp(later, axis=1) < 1e-12) & ~corner
    assert 0.35 < diagonal.mean() < 0.65
    assert not np.any(np.ptp(seen[0], axis=1) < 1e-12)  # the uniform initial population


def test_sma_contracts_towards_the_origin():
    """Eq. 2.1's second branch, X ← vc·X with vc ∈ [−b, b], b = 1 − t/T (SMA.m), shrinks
    coordinates multiplicatively towards 0: on the unshifted sphere (30-D, 30 agents, 500
    iterations) SMA ends at the exact optimum, on the same sphere shifted by 20 it does not."""
    plain = Problem.test_function("sphere", 30)
    shifted = Problem.test_function("sphere", 30, shift=np.full(30, 20.0))
    assert np.all(_runs(plain, "SMA", range(3), pop_size=30, max_iter=500) < 1e-250)
    assert np.all(_runs(shifted, "SMA", range(3), pop_size=30, max_iter=500) > 1e-6)


def test_mrfo_batches_and_somersault_contraction():
    """MRFO.m: N initial evaluations, then per iteration the N chain/cyclone moves and the N
    somersaults (Eq. 8, x + S(r2·x_best − r3·x)). With x_best near 0 the somersault scales x
    by (1 − S·r3), so on the unshifted sphere (30-D, 30 rays, 500 iterations) MRFO reaches the
    exact optimum 0."""
    problem, seen = recording(lambda X: np.sum(X**2, axis=1), 4, 5.0)
    res = minimize(problem, "MRFO", seed=0, pop_size=10, max_iter=7)
    assert [len(b) for b in seen] == [10] * 15
    assert res.nfev == 150 and res.nit == 7
    plain = Problem.test_function("sphere", 30)
    assert np.all(_runs(plain, "MRFO", range(3), pop_size=30, max_iter=500) == 0.0)


def test_pfa_is_translation_invariant():
    """Yapici & Cetinkaya (2019) Eq. 2.3–2.6 use only differences of positions (followers,
    pathfinder, ε ∝ |x_i − x_j|) and an origin-free A, so PFA does as well on a shifted sphere
    as on the unshifted one (30-D, 30 members, 500 iterations; geometric means within a factor
    30). An ε scaled by the coordinates themselves, as in the authors' later V2 script, would
    favour the origin by orders of magnitude; the Euclidean-norm D_ij of Too's jPFA.m stalls
    above 1."""
    plain = Problem.test_function("sphere", 30)
    shifted = Problem.test_function("sphere", 30, shift=np.full(30, 20.0))
    a = np.log10(_runs(plain, "PFA", range(4), pop_size=30, max_iter=500)).mean()
    b = np.log10(_runs(shifted, "PFA", range(4), pop_size=30, max_iter=500)).mean()
    assert abs(a - b) < np.log10(30.0)
    assert max(a, b) < 0.0


def _off_line(points, a, d):
    rel = points - a
    return np.linalg.norm(rel - np.outer(rel @ d, d), axis=1) > 1e-9


def _line_problem():
    a = np.array([-2.0, -1.0, 0.0, 1.0, 2.0])
    d = np.array([1.0, 2.0, -1.0, 0.5, 1.5])
    d /= np.linalg.norm(d)
    centre = a + 1.5 * d
    problem, seen = recording(lambda X: np.sum((X - centre) ** 2, axis=1), 5, 20.0)
    return problem, seen, a, d


def test_fpa_local_pollination_stays_on_the_line():
    """Yang (2012) Eq. 3, local pollination x_i + ε(x_j − x_k) with one ε per flower (as in
    fpa_demo.m), keeps a population that lies on a line on that line. With the code's switch
    (global pollination when rand > p) p = 1 means local pollination only: no evaluated point
    may leave the line, in any iteration (an ε per dimension would leave it at once)."""
    N = 20
    problem, seen, a, d = _line_problem()
    x0 = a + np.outer(np.linspace(0.0, 3.0, N), d)
    minimize(problem, "FPA", seed=7, pop_size=N, max_iter=60, x0=x0, p=1.0)
    assert len(seen) == 61
    assert not np.any(_off_line(np.vstack(seen), a, d))


def test_fpa_switch_probability():
    """Eq. 1, global pollination x_i + L⊙(x_i − g*) with a Lévy step per dimension, takes a
    flower of the line off it (except g* itself). With the code's switch and p = 0.8, the
    probability of a global move is 0.2 (Table 3's "p 0.2"), so about 0.2·(N − 1)/N of the
    first iteration's trials leave the line; the paper text's reading (global when rand < p)
    would give about 0.8. Pooled over 10 runs of N = 40 (sd about 0.02)."""
    N = 40
    off = []
    for seed in range(10):
        problem, seen, a, d = _line_problem()
        x0 = a + np.outer(np.linspace(0.0, 3.0, N), d)
        minimize(problem, "FPA", seed=seed, pop_size=N, max_iter=1, x0=x0)
        assert not np.any(_off_line(seen[0], a, d))
        off.append(_off_line(seen[1], a, d))
    frac = np.concatenate(off).mean()
    assert 0.13 < frac < 0.26
