"""Fidelity of ABC (Karaboga & Basturk 2007) to its source: each test checks an equation by hand,
or a behaviour that follows from the source's equations (and its authors' code) and would break
if one of them were implemented otherwise."""

import numpy as np

from eosma.optim import minimize
from tests.support.helpers import recording


def _source_of(row, sources):
    """Index of the one source that ``row`` differs from in exactly one coordinate, and that
    coordinate (None when no source or several match)."""
    diff = row[None, :] != sources
    hits = np.flatnonzero(diff.sum(axis=1) == 1)
    if len(hits) != 1:
        return None, None
    i = int(hits[0])
    return i, int(np.flatnonzero(diff[i])[0])


def test_abc_scout_replaces_the_source_after_limit_failures():
    """Karaboga & Basturk (2007), §3: a source that could not be improved in ``limit`` trials
    is abandoned and its bee becomes a scout (Eq. 3); Karaboga's code allows one scout per
    cycle, the source with the largest counter. On a flat objective no trial succeeds; the
    counters are rebuilt from the recorded points (every employed/onlooker point differs from
    exactly one source in exactly one coordinate, Eq. 2), and a scout must come exactly when
    the largest counter has reached ``limit``."""
    SN, D, limit, T = 5, 3, 7, 40
    problem, seen = recording(lambda X: np.zeros(len(X)), D, 5.0)
    res = minimize(problem, "ABC", seed=3, pop_size=2 * SN, max_iter=T, limit=limit)
    rows = np.vstack(seen)
    sources = rows[:SN].copy()
    trial = np.zeros(SN, dtype=int)
    k, scouts = SN, 0
    for _ in range(T):
        for n in range(2 * SN):
            i, j = _source_of(rows[k], sources)
            assert i is not None
            if n < SN:
                assert i == n  # employed bees visit the sources in turn
            v, x = rows[k, j], sources[i, j]
            if abs(v) < 5.0:  # not clipped: v = x + φ(x − x_k), φ ∈ [−1, 1], k ≠ i
                others = np.delete(sources[:, j], i)
                assert np.any(np.abs(v - x) <= np.abs(x - others) * (1 + 1e-12))
            trial[i] += 1
            k += 1
        m = int(np.argmax(trial))
        if trial[m] >= limit:
            assert np.all(rows[k] != sources[m])  # a fresh uniform point, not a neighbour
            sources[m] = rows[k]
            trial[m] = 0
            k += 1
            scouts += 1
    assert k == len(rows) == res.nfev
    assert scouts >= T // limit  # the counters do run past the limit


def test_abc_onlookers_choose_sources_by_fitness_proportional_roulette():
    """Karaboga & Basturk (2007), Eq. 1: an onlooker picks source i with probability
    p_i = fit_i / Σ fit_n, fit = 1/(1 + f) for f ≥ 0 and 1 + |f| otherwise. Sources with
    f = (0, 1, 3, 9, −1) have fit = (1, 1/2, 1/4, 1/10, 2); no later trial is accepted, so the
    onlookers' choices (attributed by Eq. 2's one-coordinate change) follow p. Karaboga's code's
    0.9·fit/max + 0.1 sweep would give other frequencies."""
    values = np.array([0.0, 1.0, 3.0, 9.0, -1.0])
    calls = [0]

    def f(X):
        calls[0] += 1
        return values.copy() if calls[0] == 1 else np.full(len(X), 1e9)

    SN, D, T = 5, 6, 800
    problem, seen = recording(f, D, 5.0)
    minimize(problem, "ABC", seed=7, pop_size=2 * SN, max_iter=T, limit=1e9)
    rows = np.vstack(seen)
    sources = rows[:SN]
    assert len(rows) == SN + 2 * SN * T  # no scout with an unreachable limit
    counts = np.zeros(SN)
    for c in range(T):
        for row in rows[SN + 2 * SN * c + SN: SN + 2 * SN * (c + 1)]:
            counts[_source_of(row, sources)[0]] += 1
    fit = np.array([1.0 / (1.0 + v) if v >= 0 else 1.0 + abs(v) for v in values])
    np.testing.assert_allclose(counts / counts.sum(), fit / fit.sum(), atol=0.02)
