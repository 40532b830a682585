"""The objective dispatch's two record layouts (issue 11): a kernel compiled for an IK problem
compiles neither the test functions nor the object-mode callback, and one compiled for a test
function compiles no kinematics; both layouts still evaluate what they did."""


import numpy as np
import pytest

from eosma import get_robot
from eosma.ik import ik_problem
from eosma.objectives import Problem, dispatch
from tests.support.helpers import COMPILE_NAMES, run_fresh


def test_the_layouts_differ_in_length_for_the_compiled_branch():
    arm = get_robot("panda")
    ik = ik_problem(arm, arm.fk(arm.random_q(np.random.default_rng(0))), mode="pose")
    assert len(ik.as_tuple()) == dispatch.IK_RECORD
    assert len(Problem.test_function("sphere", 3).as_tuple()) != dispatch.IK_RECORD
    assert len(Problem.from_callable(lambda X: X.sum(1), [0.0], [1.0]).as_tuple()) \
        != dispatch.IK_RECORD


def test_each_layout_evaluates_its_objective():
    arm = get_robot("iiwa14")
    rng = np.random.default_rng(4)
    q = arm.random_q(rng, 5)
    pose = arm.fk(q[0])
    f = ik_problem(arm, pose, mode="position")(q)
    assert f[0] == 0.0
    assert np.allclose(f[1:], np.linalg.norm(arm.fk(q[1:])[:, :3, 3] - pose[:3, 3], axis=1),
                       rtol=0, atol=1e-15)
    X = rng.uniform(-1, 1, (4, 3))
    assert np.array_equal(Problem.test_function("sphere", 3)(X), (X * X).sum(1))
    assert np.array_equal(Problem.from_callable(lambda Y: Y[:, 0] * 2.0, [-1.0] * 3,
                                                [1.0] * 3)(X), X[:, 0] * 2.0)


@pytest.mark.slow
def test_an_ik_problem_compiles_only_the_kinematics(tmp_path):
    """With an empty cache: evaluating an IK problem compiles ``evaluate`` once (no lifted
    object-mode block) and no test function; a test function compiles no FK."""
    script = (
        "import numpy as np, eosma\n"
        "from eosma.ik import ik_problem\n"
        "from eosma.objectives import Problem\n" + COMPILE_NAMES +
        "arm = eosma.get_robot('panda')\n"
        "T = np.eye(4); T[:3, 3] = 0.4\n"
        "problem = ik_problem(arm, T, mode='pose')\n"
        "with event.install_listener('numba:compile', L()):\n"
        "    problem(np.zeros((3, 7)))\n"
        "print(names.count('evaluate'), int('test_function_value' in names), "
        "int('fk_population' in names))\n"
        "names.clear()\n"
        "with event.install_listener('numba:compile', L()):\n"
        "    Problem.test_function('rastrigin', 4)(np.zeros((3, 4)))\n"
        "print(int('test_function_value' in names), int('fk_population' in names))\n")
    assert run_fresh(["-c", script], tmp_path).split() == ["1", "0", "1", "1", "0"]


@pytest.mark.slow
def test_a_first_eosma_solve_compiles_each_function_once(tmp_path):
    """With an empty cache, a first EOSMA pose solve and its result's errors compile every
    eosma function once: no specialization for a literal argument (``randint(rng, 5)``, a
    rotation helper given 23 and 45) and one ``rotation_angle`` for the objective and the
    result (issue 11: each compile is 0.05–0.2 s of a first run)."""
    script = (
        "import collections, numpy as np, eosma\n" + COMPILE_NAMES +
        "arm = eosma.get_robot('paper7dof')\n"
        "with event.install_listener('numba:compile', L()):\n"
        "    res = eosma.solve_ik(arm, [0.5, -0.75, 0.75, 0, 0, 0], method='EOSMA',\n"
        "                         metric='geodesic', seed=1, max_iter=5)\n"
        "print(res.rotation_error is not None)\n"
        "print(sorted(n for n, k in collections.Counter(names).items() if k > 1))\n"
        "print(int('eosma_kernel' in names), int('rotation_angle' in names))\n")
    assert run_fresh(["-c", script], tmp_path).split("\n")[:3] == ["True", "[]", "1 1"]
