"""Fidelity of PFA (Yapici & Cetinkaya 2019) to its source: each test checks an equation by hand,
or a behaviour that follows from the source's equations (and its authors' code) and would break
if one of them were implemented otherwise."""

import numpy as np

from eosma.objectives import Problem
from tests.optim.fidelity.common import runs


def test_pfa_is_translation_invariant():
    """Yapici & Cetinkaya (2019) Eq. 2.3–2.6 use only differences of positions (followers,
    pathfinder, ε ∝ |x_i − x_j|) and an origin-free A, so PFA does as well on a shifted sphere
    as on the unshifted one (30-D, 30 members, 500 iterations; geometric means within a factor
    30). An ε scaled by the coordinates themselves, as in the authors' later V2 script, would
    favour the origin by orders of magnitude; the Euclidean-norm D_ij of Too's jPFA.m stalls
    above 1."""
    plain = Problem.test_function("sphere", 30)
    shifted = Problem.test_function("sphere", 30, shift=np.full(30, 20.0))
    a = np.log10(runs(plain, "PFA", range(4), pop_size=30, max_iter=500)).mean()
    b = np.log10(runs(shifted, "PFA", range(4), pop_size=30, max_iter=500)).mean()
    assert abs(a - b) < np.log10(30.0)
    assert max(a, b) < 0.0
