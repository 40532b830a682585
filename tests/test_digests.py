"""Result digests (``tests/data/digests.json``, made by ``benchmarks/digests.py --write``):
a representative subset recomputed in portable mode, whose code generation gives the same bits
on every x86-64 CPU, must match the committed ones bit for bit.

The subset (the script's ``SUBSET``): EOSMA (scenarios 1 and 2), MOEOSMA's Pareto front
and EOSMA-LM's single solves (plain, from ``x0``, towards ``q_ref``), batch and path on
paper7dof, and a Panda solve: each further algorithm would cost a cold suite one more
compile. The script checks all of them (every algorithm of the registry, MOEOSMA-LM,
three arms):
``python benchmarks/digests.py --check tests/data/digests.json``.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import eosma

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "digests.py"
EXPECTED = Path(__file__).resolve().parent / "data" / "digests.json"
REWRITE = ("if the change is meant to change results, rerun python benchmarks/digests.py "
           "--write tests/data/digests.json and say why in the commit")


def _script():
    spec = importlib.util.spec_from_file_location("eosma_digests", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


digests = _script()
recorded = json.loads(EXPECTED.read_text())


def test_the_file_covers_every_algorithm_and_the_subset():
    names = set(recorded["digests"])
    for algorithm in eosma.algorithm_names(multiobjective=False, builtin=True):
        assert {f"s1/{algorithm}", f"s2/{algorithm}"} <= names, (
            f"{algorithm} has no digests: {REWRITE}")
    assert {"pareto/MOEOSMA", "pareto/MOEOSMA-LM"} <= names
    assert set(digests.SUBSET) <= names
    assert all(len(d) == 64 and int(d, 16) >= 0 for d in recorded["digests"].values())


def test_a_digest_sees_every_bit_and_every_type():
    rng = np.random.default_rng(3)
    q = rng.random(7)
    base = SimpleNamespace(q=q, nfev=12, reason="ok", history=rng.random(4), flag=None)
    names = ("q", "nfev", "reason", "history", "flag")
    d0, _ = digests.digest(base, names)
    assert digests.digest(SimpleNamespace(**vars(base)), names)[0] == d0  # same values
    for i in rng.choice(7, size=3, replace=False):
        q1 = q.copy()
        q1.view(np.int64)[i] ^= 1  # the last bit of one number
        assert digests.digest(SimpleNamespace(**{**vars(base), "q": q1}), names)[0] != d0
    variants = [{"nfev": 12.0}, {"nfev": 13}, {"reason": "ok "}, {"flag": 0},
                {"q": -q}, {"q": q[None, :]},
                {"history": list(base.history)}]
    for change in variants:
        assert digests.digest(SimpleNamespace(**{**vars(base), **change}), names)[0] != d0
    assert digests.digest(base, ("q", "nfev"))[0] != digests.digest(base, ("nfev", "q"))[0]


def test_portable_digests_match_the_committed_ones():
    mismatch = digests.version_mismatch(recorded["versions"], digests.versions())
    if mismatch:
        pytest.skip(f"digests recorded with other libraries ({', '.join(mismatch)}); rerun "
                    "python benchmarks/digests.py --write tests/data/digests.json")
    result = digests.compute(list(digests.SUBSET))
    assert Path(result["eosma"]) == Path(eosma.__file__)  # the child ran this eosma
    assert result["versions"] == digests.versions()
    expected = {name: recorded["digests"][name] for name in digests.SUBSET}
    differ = sorted(n for n in expected if result["digests"][n] != expected[n])
    assert not differ, f"results changed for {', '.join(differ)}: {REWRITE}"
