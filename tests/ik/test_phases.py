"""EOSMA-LM's two compiled phases (issue 11): a first solve compiles no EOSMA, and the local
phase handing over to the EOSMA phase from Python gives exactly what one compiled call of
both gives (:func:`eosma.ik._solver.solve_one`, which paths use)."""

import os
import subprocess
import sys

import numpy as np
import pytest

from eosma import get_robot, solve_ik_batch
from eosma.ik import _solver, hybrid
from eosma.ik.target import as_target, searching_beyond_reach


def _run(script: str, **env: str) -> list[str]:
    """The words a Python script prints, run in a fresh process (with ``env`` set)."""
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          check=True, env={**os.environ, **env}).stdout.split()


def _far(chain, rng, k):
    """k poses of random joints with their positions pushed out of reach (base at 0)."""
    T = chain.fk(chain.random_q(rng, k))
    T[:, :3, 3] *= 3.0
    return T


def test_a_reachable_first_solve_compiles_no_eosma_phase():
    script = (
        "import numpy as np, eosma\n"
        "from eosma.ik import _solver\n"
        "arm = eosma.get_robot('iiwa14')\n"
        "rng = np.random.default_rng(7)\n"
        "for q in arm.random_q(rng, 5):\n"
        "    assert eosma.solve_ik(arm, arm.fk(q), seed=1).success\n"
        "print(len(_solver.solve_global.signatures), len(_solver.solve_pending.signatures))\n"
        "T = arm.fk(arm.random_q(rng)); T[:3, 3] = 3.0\n"
        "from eosma.ik.target import searching_beyond_reach\n"  # the whole search, not the
        "with searching_beyond_reach():\n"  # answer at once that a target beyond reach gets
        "    assert not eosma.solve_ik(arm, T, seed=1, max_failures=60).success\n"
        "print(len(_solver.solve_global.signatures), len(_solver.solve_pending.signatures))\n")
    assert _run(script) == ["0", "0", "1", "0"]  # one target: solve_global, no batch kernel


@pytest.mark.slow
def test_a_cold_first_solve_compiles_neither_eosma_nor_the_walk(tmp_path):
    """With an empty cache, a first compiled solve without q_ref compiles neither EOSMA nor
    the null-space walk (issue 11); the pose is made here, so the script compiles no FK.
    (EOSMA_TWINS=0: a process's first solves run as Python otherwise, eosma._tiers.)"""
    chain = get_robot("panda")
    T = chain.fk(chain.random_q(np.random.default_rng(3)))
    script = (
        "import numpy as np, eosma\n"
        "from numba.core import event\n"
        "names = []\n"
        "class L(event.Listener):\n"
        "    def on_start(self, ev): names.append(ev.data['dispatcher'].py_func.__name__)\n"
        "    def on_end(self, ev): pass\n"
        f"T = np.array({T.tolist()!r})\n"
        "with event.install_listener('numba:compile', L()):\n"
        "    assert eosma.solve_ik('panda', T, seed=1).success\n"
        "print(*(int(f in names) for f in ('solve_local', 'eosma_kernel', 'closest')))\n")
    assert _run(script, NUMBA_CACHE_DIR=str(tmp_path), EOSMA_TWINS="0") == ["1", "0", "0"]


@pytest.mark.parametrize("robot", ["panda", "paper7dof"])
@pytest.mark.parametrize("seeded", [False, True])
def test_two_phases_equal_one_compiled_call(robot, seeded):
    chain = get_robot(robot)
    rng = np.random.default_rng(61)
    q_ref = chain.random_q(rng) if seeded else np.empty(0)
    budget = hybrid._budget(62)  # 4 EOSMA starts after the local ones
    root = np.array([11, 22, 33, 44], dtype=np.uint64)
    for index, T in enumerate(_far(chain, rng, 3)):
        rows = hybrid._read_only(as_target(T).rows())
        q, stats = np.empty(chain.dof), np.empty(_solver.N_STATS)
        _solver.solve_one(chain.frames, chain.joint_types, chain.lower, chain.upper, rows,
                          True, 1e-9, np.empty(0), q_ref, hybrid._named(chain), 0.1, root,
                          index, budget, _solver.GLOBAL_WEIGHTS, q, stats)
        Q, S, _ = hybrid._run(chain, rows[None], True, 1e-9, np.empty((0, chain.dof)),
                              q_ref.reshape(-1, chain.dof), 0.1, root, 62, first=index)
        assert stats[_solver.STATUS] == _solver.NOT_REACHED
        assert np.array_equal(Q[0], q)
        assert np.array_equal(S[0], stats, equal_nan=True)
        assert S[0, _solver.ATTEMPTS] == len(hybrid._named(chain)) + 62 + (1 if seeded else 0)


def test_pending_rows_of_a_batch_get_their_own_streams():
    """Rows that need the EOSMA phase give the same answer in any batch that holds them."""
    chain = get_robot("panda")
    rng = np.random.default_rng(62)
    T = chain.fk(chain.random_q(rng, 6))
    T[[1, 4], :3, 3] *= 3.0
    with searching_beyond_reach():  # rows beyond reach would be refused before any search
        whole = solve_ik_batch(chain, T, seed=5, max_failures=61)
        assert list(whole.success) == [True, False, True, True, False, True]
        assert whole.attempts[[1, 4]].min() > 61  # the EOSMA phase ran for them
        for stop in (2, 5):
            part = solve_ik_batch(chain, T[:stop], seed=5, max_failures=61)
            assert np.array_equal(part.q, whole.q[:stop])
            assert np.array_equal(part.nfev, whole.nfev[:stop])


def test_warmup_compiles_every_kernel_of_the_default_method():
    script = (
        "from eosma.warmup import warmup\n"
        "from eosma.ik import _solver\n"
        "warmup()\n"
        "print(*(len(k.signatures) > 0 for k in (_solver.solve_local,"
        " _solver.solve_many_parallel, _solver.solve_global, _solver.solve_pending,"
        " _solver.track)))\n")
    assert _run(script) == ["True"] * 5
