"""Fidelity of MOEA/D (Zhang & Li 2007) to its source: each test checks an equation by hand, or a
behaviour that follows from the source's equations (and its authors' code) and would break if
one of them were implemented otherwise."""

import numpy as np
import pytest

from eosma.optim.baselines.moead import neighbourhoods, tchebycheff, uniform_weights


def test_moead_weights_neighbourhoods_tchebycheff():
    W = uniform_weights(5, 2)
    np.testing.assert_allclose(W, [[0, 1], [.25, .75], [.5, .5], [.75, .25], [1, 0]])
    B = neighbourhoods(W, 3)
    assert [sorted(b) for b in B] == [[0, 1, 2], [0, 1, 2], [1, 2, 3], [2, 3, 4], [2, 3, 4]]
    assert B[2, 0] == 2
    assert uniform_weights(100, 2).shape == (100, 2)
    W3 = uniform_weights(100, 3)  # H = 12: C(14, 2) = 91 vectors
    assert W3.shape == (91, 3) and np.allclose(W3.sum(1), 1)
    assert len({tuple(w) for w in np.round(W3 * 12).astype(int)}) == 91
    # g = max_k λ_k |f_k − z_k|
    assert tchebycheff(np.array([3.0, 1.0]), np.array([0.25, 0.75]), np.array([1.0, -1.0])) \
        == pytest.approx(1.5)
