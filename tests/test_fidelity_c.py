"""Fidelity of GBO, HHO, IGWO, PSOGSA, PSO, GWO and WOA to published reference behaviour.

Each test reruns a published experiment (same function, dimension, population and iterations)
and checks the published figure's order of magnitude, or a behaviour that the source defines.
The classic functions: F1 = sphere on [−100, 100]^30, F5 = Rosenbrock
Σ 100(x_{i+1} − x_i²)² + (x_i − 1)² on [−30, 30]^30 (``rosenbrock`` with shift 1 is exactly it).
IK references are Table 5 of the EOSMA paper (Yin et al. 2022, scenario 1: position only,
N = 50, 500 iterations, 100 random targets).
"""

import numpy as np
import pytest

import eosma
from eosma.objectives import Problem
from eosma.optim import minimize

F1 = Problem.test_function("sphere", 30)
F5 = Problem.test_function("rosenbrock", 30, shift=np.ones(30))


def mean_best(problem, method, seeds=5, **kw):
    return float(np.mean([minimize(problem, method, seed=s, **kw).fun for s in range(seeds)]))


@pytest.fixture(scope="module")
def ik_targets():
    arm = eosma.get_robot("paper7dof")
    rng = np.random.default_rng(7)
    return [arm.fk(arm.random_q(rng))[:3, 3] for _ in range(6)]


def ik_fitness(targets, method, **params):
    return np.array([eosma.solve_ik("paper7dof", t, method=method, seed=k, max_failures=1,
                                    **params).fitness for k, t in enumerate(targets)])


def test_gwo_sphere_matches_published_mean():
    """GWO paper (Mirjalili et al. 2014), Table 5: F1, 30 wolves, 500 iterations, mean 6.59e-28.
    The 5-run mean must lie within two orders of magnitude of it."""
    m = mean_best(F1, "GWO", pop_size=30, max_iter=500)
    assert 6.59e-30 < m < 6.59e-26


def test_woa_rosenbrock_matches_published_mean():
    """WOA paper (Mirjalili & Lewis 2016), unimodal results: F5, 30 whales, 500 iterations,
    27.86558 ± 0.763626. The 5-run mean must lie within 1.0 of it. (Drawing one random whale
    per whale in Eq. 2.8 instead of the code's one per coordinate gives means of 7 to 12.)"""
    m = mean_best(F5, "WOA", pop_size=30, max_iter=500)
    assert abs(m - 27.86558) < 1.0


def test_woa_rastrigin_reaches_zero():
    """WOA paper, multimodal results: F9 (Rastrigin, 30-D), 30 whales, 500 iterations: 0 ± 0."""
    assert mean_best(Problem.test_function("rastrigin", 30), "WOA", pop_size=30,
                     max_iter=500) < 1e-10


def test_hho_matches_published_sphere_and_rosenbrock():
    """HHO paper (Heidari et al. 2019), results on 30-D F1-F13 (30 hawks, 500 iterations): F1
    3.95e-97 ± 1.72e-96, F5 1.32e-2 ± 1.87e-2. The 5-run means must lie within four (F1) and
    one (F5) orders of magnitude; the rapid dives' extra points are counted."""
    m1 = mean_best(F1, "HHO", pop_size=30, max_iter=500)
    assert 3.95e-101 < m1 < 3.95e-93
    m5 = mean_best(F5, "HHO", pop_size=30, max_iter=500)
    assert 1.32e-3 < m5 < 1.32e-1
    res = minimize(F5, "HHO", seed=0, pop_size=30, max_iter=500)
    assert 30 * 500 < res.nfev < 1.6 * 30 * 500


def test_pso_matches_gwo_paper_pso():
    """GWO paper, Table 5: PSO on F1 (30 particles, 500 iterations) 1.36e-4 ± 2.02e-4, run with
    the authors' PSO.m (Vmax = 6, w 0.9 → 0.2, c1 = c2 = 2); v_max = 6/200 of the range here.
    The 5-run mean must lie within one order of magnitude."""
    m = mean_best(F1, "PSO", pop_size=30, max_iter=500, w_min=0.2, v_max=6 / 200)
    assert 1.36e-5 < m < 1.36e-3


def test_igwo_evaluates_2n_per_iteration_and_matches_table5(ik_targets):
    """I-GWO (Nadimi-Shahraki et al. 2021), Algorithm 1: N initial evaluations, then the GWO
    and the DLH candidate of every wolf, 2N per iteration. EOSMA paper, Table 5: IGWO mean
    2.84e-3 (best 3.86e-5, worst 1.35e-2); the mean over the targets must lie within one order
    of magnitude."""
    res = minimize(Problem.test_function("sphere", 5), "IGWO", seed=0, pop_size=12,
                   max_iter=37)
    assert res.nfev == 12 + 2 * 12 * 37 and res.nit == 37
    m = ik_fitness(ik_targets, "IGWO").mean()
    assert 2.84e-4 < m < 2.84e-2


def test_gbo_solves_every_table5_target(ik_targets):
    """EOSMA paper, Table 5: GBO mean 2.54e-13, worst 1.10e-11 over 100 targets. Every run must
    end below 1e-9. (Without the local escaping operator, pr = 0, runs stall near 1e-3.)"""
    assert ik_fitness(ik_targets, "GBO").max() < 1e-9


def test_psogsa_solves_every_table5_target(ik_targets):
    """EOSMA paper, Table 5: PSOGSA mean 1.57e-13, worst 3.13e-13 over 100 targets. Every run
    must end below 1e-9 with the original random inertia weight; reading Table 3's "w [1, 0]"
    as a linear decrease instead loses targets to premature convergence (and so does GSA's
    printed force law, ``gsa_force=1``, in place of the released code's)."""
    assert ik_fitness(ik_targets, "PSOGSA").max() < 1e-9
    assert ik_fitness(ik_targets, "PSOGSA", w_linear=1.0).max() > 1e-6
