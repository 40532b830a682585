"""Fidelity of FPA (Yang 2012) to its source: each test checks an equation by hand, or a behaviour
that follows from the source's equations (and its authors' code) and would break if one of them
were implemented otherwise."""

import numpy as np

from eosma.optim import minimize
from tests.support.helpers import recording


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
