"""Helpers compiled in a second process (eosma.precompile): the recorded types are the ones a
first solve compiles, a precompiled cache spares the solve those compiles and gives the same
bits, and the command line starts the second process only where it pays."""

from __future__ import annotations

import json

import pytest
from numba.core import types

import eosma
from eosma import precompile
from eosma._cache import cache_folder
from eosma._jit import is_kernel
from eosma.ik.pareto import HYBRID
from eosma.optim import algorithm_names
from tests.support.helpers import COMPILE_NAMES, run_fresh

# A first EOSMA pose solve as `eosma demo` runs it; prints the eosma functions it compiled
# and the result's bits.
FIRST_SOLVE = (
    "import json, numpy as np, eosma\n" + COMPILE_NAMES +
    "with event.install_listener('numba:compile', L()):\n"
    "    res = eosma.solve_ik('paper7dof', [0.5, -0.75, 0.75, 0, 0, 0], method='EOSMA',\n"
    "                         metric='euler', seed=3, max_iter=20)\n"
    "print(json.dumps([names, res.q.tobytes().hex(), float(res.fitness).hex()]))\n")


def test_every_entry_names_an_eosma_kernel_and_numba_types():
    table = precompile.helper_signatures()
    assert precompile.recorded_methods() == [HYBRID, *algorithm_names(builtin=True)]
    assert set(table) == set(precompile.recorded_methods()), \
        "run python -m eosma.precompile --record after adding or renaming an algorithm"
    for entries in table.values():
        assert entries and len(set(entries)) == len(entries)
        for module, name, signature in entries:
            assert is_kernel(getattr(__import__(module, fromlist=[name]), name)), (module, name)
            parsed = precompile.parse_types(signature)
            assert all(isinstance(t, types.Type) for t in parsed)
            assert not any(isinstance(t, types.BaseTuple) for t in parsed)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["EOSMA"])  # eosma demo's; others cost 30 s each to check
def test_the_recorded_types_are_those_a_first_solve_compiles(name, tmp_path):
    """Fails when a kernel change leaves the table stale: run python -m eosma.precompile
    --record."""
    out = tmp_path / "found.json"
    run_fresh(["-m", "eosma.precompile", "--record-one", name, str(out)], tmp_path)
    found = json.loads(out.read_text())
    assert [(m, k, tuple(s)) for m, k, s in found] == precompile.helper_signatures()[name]


@pytest.mark.slow
def test_a_precompiled_cache_spares_the_first_solve_its_helpers_with_the_same_bits(
        tmp_path, monkeypatch):
    shared, alone = tmp_path / "shared", tmp_path / "alone"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(shared))
    monkeypatch.setenv("EOSMA_PRECOMPILE", "1")
    monkeypatch.setattr(eosma, "CACHE_FOLDER", cache_folder(eosma.__version__))
    monkeypatch.setattr(precompile, "_cores", lambda: 2)
    process = precompile.start("eosma")  # case-insensitive, as the CLI's --method
    assert process is not None
    assert process.wait(timeout=300) == 0
    assert precompile.start("EOSMA") is None  # everything cached: nothing to start
    names, q, fun = json.loads(run_fresh(["-c", FIRST_SOLVE], shared))
    assert set(names) == {"eosma_kernel", "evaluate"}  # the two typed by the problem record
    assert [q, fun] == json.loads(run_fresh(["-c", FIRST_SOLVE], alone))[1:]


def test_nothing_starts_where_it_cannot_pay(tmp_path, monkeypatch):
    monkeypatch.setattr(eosma, "CACHE_FOLDER", tmp_path)  # empty: nothing cached
    monkeypatch.setattr(precompile, "_cores", lambda: 2)
    monkeypatch.setenv("EOSMA_PRECOMPILE", "0")
    assert precompile.start("EOSMA") is None
    monkeypatch.setenv("EOSMA_PRECOMPILE", "1")
    for name in ("EOSMA-LM", "no-such-algorithm", ""):  # twins first / the CLI's error
        assert precompile.start(name) is None
    monkeypatch.setattr(precompile, "_cores", lambda: 1)
    assert precompile.start("EOSMA") is None
    monkeypatch.setattr(precompile, "_cores", lambda: 2)
    monkeypatch.setattr(precompile, "SIGNATURES", tmp_path / "missing.json")
    assert precompile.start("EOSMA") is None


class _SolveCalledError(Exception):
    pass


@pytest.mark.parametrize(("argv", "method"), [
    (["demo"], "EOSMA"),
    (["solve", "--robot", "panda", "--method", "sma", "--target", "0.4", "0.1", "0.5"], "sma"),
    (["solve", "--robot", "panda", "--target", "0.4", "0.1", "0.5"], "EOSMA-LM"),
    (["pareto", "--robot", "paper7dof", "--target", "0.5", "-0.25", "0.75", "0", "0", "0"],
     "MOEOSMA-LM"),
    (["pareto", "--robot", "paper7dof", "--algorithm", "mopso", "--target", "0.5", "-0.25",
      "0.75", "0", "0", "0"], "mopso"),
])
def test_the_cli_starts_it_before_its_first_solve(argv, method, monkeypatch):
    from eosma import ik
    from eosma.cli import main
    from eosma.ik import pareto

    calls = []

    def solve(*args, **kwargs):
        calls.append("solve")
        raise _SolveCalledError

    monkeypatch.setattr(precompile, "start", calls.append)
    monkeypatch.setattr(ik, "solve_ik", solve)
    monkeypatch.setattr(pareto, "pareto_ik", solve)
    with pytest.raises(_SolveCalledError):
        main(argv)
    assert calls == [method, "solve"]
