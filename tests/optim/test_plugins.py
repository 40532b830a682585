"""Your own algorithm (issue 14, part 4): register_algorithm, compiled kernels and Python
ask/tell optimizers by name, the ``eosma.algorithms`` entry points of installed packages
(broken ones included), and the guide docs/extending.md, whose code blocks run here."""

from __future__ import annotations

import dataclasses
import re
import types

import numpy as np
import pytest

import eosma
from eosma.bench import report
from eosma.bench.spec_items import AlgorithmEntry
from eosma.ik import methods
from eosma.ik.methods import get_ik_method
from eosma.ik.pareto import HYBRID, pareto_ik
from eosma.objectives import Problem
from eosma.optim import (
    AlgorithmSpec,
    AskTellAlgorithm,
    Param,
    algorithm_names,
    get_algorithm,
    minimize,
    minimize_multi,
    register_algorithm,
)
from tests.optim.plugin_support import (
    POSITION,
    RECORDERS,
    SPHERE,
    ask_tell_spec,
    compiled_spec,
    make_recorder,
    uniform_kernel,
)
from tests.support.paths import ROOT

pytestmark = pytest.mark.usefixtures("clean_registry")


@pytest.mark.parametrize("make_spec", [compiled_spec, ask_tell_spec])
def test_registered_algorithm_by_name(make_spec):
    spec = make_spec()
    register_algorithm(spec)
    assert spec.name in algorithm_names(multiobjective=False)
    assert spec.name not in algorithm_names(multiobjective=True)
    assert get_algorithm(spec.name.lower()) is spec
    assert spec.compiled is isinstance(spec, AlgorithmSpec)
    res = minimize(SPHERE, spec.name.upper(), seed=5, max_nfev=150)
    assert res.method == spec.name and res.nfev <= 150 and res.nit == len(res.history) > 0
    assert np.all(SPHERE.lower <= res.x) and np.all(res.x <= SPHERE.upper)
    assert np.all(np.diff(res.history) <= 0) and res.fun == res.history[-1]
    assert SPHERE(res.x)[0] == res.fun
    again = minimize(SPHERE, spec.name.lower(), seed=5, max_nfev=150)
    other = minimize(SPHERE, spec.name, seed=6, max_nfev=150)
    assert again.x.tolist() == res.x.tolist() and again.history.tolist() == res.history.tolist()
    assert other.x.tolist() != res.x.tolist()
    ik = eosma.solve_ik("paper7dof", POSITION, method=spec.name.swapcase(), seed=1, pop_size=6,
                        max_iter=30, max_failures=2)
    assert ik.method == spec.name and ik.restarts <= 1
    assert ik.nfev <= 2 * (6 * 31) and ik.within_limits
    assert ik.settings["pop_size"] == 6 and len(ik.settings) > 5
    twin = eosma.solve_ik("paper7dof", POSITION, method=spec.name, seed=1, pop_size=6,
                          max_iter=30, max_failures=2)
    assert twin.q.tolist() == ik.q.tolist()


def test_ask_tell_budget_target_and_clipping():
    register_algorithm(ask_tell_spec())
    res = minimize(SPHERE, "gauss-at", seed=2, max_nfev=30, radius=3.0)  # 7 per ask
    assert (res.nfev, res.nit, len(res.history)) == (30, 5, 5)
    assert res.message == "evaluation budget of 30 spent"
    told = RECORDERS[-1].told
    assert len(told) == 5 and all(len(X) == 7 for X, _ in told)
    f_last = told[-1][1]
    assert np.all(np.isfinite(f_last[:2])) and np.all(f_last[2:] == np.inf)  # 28 + 2 = 30
    everything = np.vstack([X for X, _ in told])
    assert np.all(everything >= SPHERE.lower) and np.all(everything <= SPHERE.upper)
    assert np.any(everything == SPHERE.upper) or np.any(everything == SPHERE.lower)
    assert all(np.array_equal(f, SPHERE(X)) for X, f in told[:-1])

    full = minimize(SPHERE, "Gauss-AT", seed=2, max_iter=40)
    target = float(full.history[len(full.history) // 2])
    stopped = minimize(SPHERE, "Gauss-AT", seed=2, target_fitness=target, max_iter=40)
    assert stopped.fun <= target and stopped.success
    assert np.all(stopped.history[:-1] > target) and stopped.nfev == 7 * stopped.nit
    assert stopped.message.startswith("target fitness")
    assert stopped.history.tolist() == full.history[:stopped.nit].tolist()


def test_ask_tell_in_an_equal_evaluations_study():
    """budget = "nfev" plans an ask/tell algorithm's iterations as a kernel's: its budget per
    iteration is pop_size (7 points per ask here)."""
    from eosma.ik.paper_rule import equal_nfev_iterations

    register_algorithm(ask_tell_spec())
    spec = get_algorithm("gauss-at")
    assert spec.budget(7, 10, spec.params) == 70
    assert equal_nfev_iterations("GAUSS-AT", "position", 7, 100) == 15  # ⌈100 / 7⌉


def test_ask_tell_refuses_bad_optimizers():
    class NoTell:
        def ask(self):
            return np.zeros((1, 4))

    class WrongShape(NoTell):
        def ask(self):
            return np.zeros((2, 3))

        def tell(self, X, f):
            pass

    for name, make, error, words in [
            ("A1", lambda *a, **k: NoTell(), TypeError, "ask\\(\\) and tell"),
            ("A2", lambda *a, **k: WrongShape(), ValueError, "\\(k, 4\\) array")]:
        register_algorithm(AskTellAlgorithm(name, make, {}, 3, 5, "none"))
        with pytest.raises(error, match=words):
            minimize(SPHERE, name, seed=0)
    with pytest.raises(ValueError, match="takes no x0"):
        minimize(SPHERE, "A2", seed=0, x0=np.zeros(4))


def test_names_of_builtins_and_replacement():
    for name in ("eosma", "DE", "l-shade", "EOSMA-LM", "multistart-lm", "MOEOSMA-LM"):
        with pytest.raises(ValueError, match="built-in method of eosma, which cannot be "
                                             "replaced"):
            register_algorithm(compiled_spec(name))
    first = ask_tell_spec("Mine")
    register_algorithm(first)
    with pytest.raises(ValueError, match="already registered; pass replace=True"):
        register_algorithm(compiled_spec("MINE"))
    assert "radius" in get_ik_method("mine").keywords
    eosma.solve_ik("paper7dof", POSITION, method="mine", seed=0, pop_size=4, max_iter=3,
                   max_failures=1, radius=0.5)
    second = ask_tell_spec("Mine", spread=Param(0.2, 0, 1))
    register_algorithm(second, replace=True)
    assert get_algorithm("mine") is second
    ik_method = get_ik_method("mine")  # not served stale from the cache
    assert "spread" in ik_method.keywords and "radius" not in ik_method.keywords
    res = eosma.solve_ik("paper7dof", POSITION, method="mine", seed=0, pop_size=4,
                         max_iter=3, max_failures=1, spread=0.5)
    assert res.settings["spread"] == 0.5
    third = dataclasses.replace(second, name="MINE")
    register_algorithm(third, replace=True)  # case-insensitive: still one algorithm
    assert [n for n in algorithm_names() if n.upper() == "MINE"] == ["MINE"]
    assert get_algorithm("Mine") is third and get_ik_method("mine").name == "MINE"
    with pytest.raises(ValueError, match="no parameter 'radius'"):
        eosma.solve_ik("paper7dof", POSITION, method="mine", seed=0, radius=0.5)


def test_no_algorithm_takes_an_ik_methods_name():
    """eosma's own IK methods (the Pareto front's MOEOSMA-LM included) and registered ones:
    the IK registry's check, which the optimizer registry runs without knowing IK methods."""
    own = [n for n in methods.ik_method_names(multiobjective=None, builtin=True)
           if n not in algorithm_names()]
    assert own == [*methods.OWN_METHODS, HYBRID]
    for name in own:
        with pytest.raises(ValueError, match="built-in method of eosma"):
            register_algorithm(compiled_spec(name.lower()))
    methods.register_ik_method(methods.IKMethod(name="Mine-IK", solve=methods.HYBRID.solve))
    with pytest.raises(ValueError, match="MINE-IK is the name of an IK method"):
        register_algorithm(compiled_spec("MINE-IK"))
    assert "MINE-IK" not in algorithm_names()


def test_bad_registrations():
    with pytest.raises(TypeError, match=r"AlgorithmSpec .* or an .*AskTellAlgorithm"):
        register_algorithm("DE")
    with pytest.raises(TypeError, match="AlgorithmSpec"):
        register_algorithm(uniform_kernel)
    with pytest.raises(TypeError, match="replace must be True or False"):
        register_algorithm(compiled_spec(), replace="yes")
    for bad in ("", " X", "A,B", "my algo", "-x"):
        with pytest.raises(ValueError, match="letters, digits"):
            register_algorithm(compiled_spec(bad))
    with pytest.raises(ValueError, match="non-empty string"):
        AskTellAlgorithm("", make_recorder, {}, 3, 5, "none")
    with pytest.raises(TypeError, match="make must be a callable"):
        AskTellAlgorithm("X", 3, {}, 3, 5, "none")
    with pytest.raises(TypeError, match=r"needs an eosma\.checks\.Param"):
        AskTellAlgorithm("X", make_recorder, {"radius": 0.3}, 3, 5, "none")
    with pytest.raises(TypeError, match=r"parameter 'width' needs an eosma\.checks\.Param"):
        dataclasses.replace(compiled_spec(), domains={"width": 0.2})
    with pytest.raises(TypeError, match="kernel must be a"):
        register_algorithm(dataclasses.replace(compiled_spec(), kernel="uniform_kernel"))
    with pytest.raises(ValueError, match=r"Uniform-RS: .*must be an integer in \[1, "):
        register_algorithm(dataclasses.replace(compiled_spec(), pop_size=0))
    assert "Uniform-RS" not in algorithm_names()


def test_registered_multiobjective_kernel():
    nsga = dataclasses.replace(get_algorithm("NSGA-II"), name="My-NSGA")
    register_algorithm(nsga)
    assert "My-NSGA" in algorithm_names(multiobjective=True)
    problem = Problem.from_callable(lambda X: np.stack([X[:, 0], 1 - X[:, 0] + X[:, 1] ** 2], 1),
                                    [0, 0], [1, 1], n_obj=2)
    res = minimize_multi(problem, "my-nsga", seed=0, pop_size=8, max_iter=5, max_nfev=30)
    assert res.method == "My-NSGA" and res.nfev <= 30 and len(res.F) > 0
    front = pareto_ik("paper7dof", [0.5, -0.25, 0.75, 0, 0, 0], method="MY-NSGA", seed=0,
                      pop_size=8, max_iter=3)
    assert front.method == "My-NSGA" and len(front.F) > 0
    with pytest.raises(ValueError, match=r"multi-objective; use eosma\.ik\.pareto"):
        get_ik_method("my-nsga")


def test_report_marks_ask_tell_times_only():
    register_algorithm(ask_tell_spec("Slow"))
    spec = types.SimpleNamespace(algorithms=[AlgorithmEntry("Slow", "slow-1"),
                                             AlgorithmEntry("DE", "DE"),
                                             AlgorithmEntry("EOSMA-LM", "EOSMA-LM"),
                                             AlgorithmEntry("GONE", "GONE")])
    assert report._python_labels(spec) == {"slow-1"}  # GONE: not loadable here, unmarked
    assert report._time(0.25, "slow-1", {"slow-1"}) == "0.25†"
    assert report._time(None, "slow-1", {"slow-1"}) == "—"
    assert report._time(0.25, "DE", {"slow-1"}) == "0.25"


def test_guide_code_blocks_run(capsys):
    text = (ROOT / "docs" / "extending.md").read_text(encoding="utf-8")
    blocks = re.findall(r"^```python\n(.*?)^```", text, re.S | re.M)
    assert len(blocks) == 3 and all(len(b.splitlines()) > 15 for b in blocks)
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, "docs/extending.md", "exec"), namespace)
    sphere_f, ik_line, method_line = capsys.readouterr().out.splitlines()
    assert float(sphere_f) < 1.0 and ik_line.startswith("True")
    assert method_line == "True RACE-LM True"
    assert methods.get_ik_method("race-lm").capabilities == {"starts", "batch"}
    assert {"GAUSS-RS", "ES-1+1"} <= set(algorithm_names())
    assert not get_algorithm("es-1+1").compiled and get_algorithm("gauss-rs").compiled
    toml = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    assert '[project.entry-points."eosma.algorithms"]' in toml
    assert re.search(r'^"ES-1\+1" = "my_algorithms:ES"$', toml, re.M)
