"""Your own algorithm (issue 14, part 4): register_algorithm, compiled kernels and Python
ask/tell optimizers by name, the ``eosma.algorithms`` entry points of installed packages
(broken ones included), and the guide docs/extending.md, whose code blocks run here."""

from __future__ import annotations

import dataclasses
import json
import os
import re
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import numpy as np
import pytest
from numba import njit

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
    registry,
)
from eosma.optim.ops import evaluate_budget, initial_evaluation, should_stop, update_best
from eosma.optim.rng import rand
from tests.support.paths import ROOT

SPHERE = Problem.test_function("sphere", 4)
POSITION = [0.5, -0.75, 0.75]


@njit(cache=True)
def uniform_kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
    """Uniform random search in a box of relative size params[0] around the best point."""
    N, D = X.shape
    X, f, history = X.copy(), np.empty(N), np.empty(max(max_iter, 1))
    best, best_f, nfev, done = initial_evaluation(problem, X, f, max_nfev, target, history)
    if done:
        return best, best_f, nfev, 0, history[:1]
    nit = 0
    for t in range(max_iter):
        for i in range(N):
            for j in range(D):
                v = best[j] + params[0] * (ub[j] - lb[j]) * (2.0 * rand(rng) - 1.0)
                X[i, j] = min(max(v, lb[j]), ub[j])
        nfev += evaluate_budget(problem, X, f, nfev, max_nfev)
        best_f = update_best(best, best_f, X, f)
        history[t] = best_f
        nit = t + 1
        if should_stop(nfev, max_nfev, best_f, target):
            break
    return best, best_f, nfev, nit, history[:nit]


def compiled_spec(name: str = "Uniform-RS") -> AlgorithmSpec:
    return AlgorithmSpec(name=name, kernel=uniform_kernel,
                         domains={"width": Param(0.2, 0, 1, low_open=True)}, pop_size=8,
                         max_iter=50, citation="a test kernel", min_pop_size=1)


class Recorder:
    """Gaussian steps around the best point, ``pop_size`` per ask, some outside the box (so
    the clipping shows); it records what it was told."""

    def __init__(self, dim, lower, upper, rng, pop_size, max_iter, radius):
        self.rng, self.k, self.span = rng, pop_size, upper - lower
        self.x, self.fx = lower + rng.random(dim) * self.span, np.inf
        self.radius = radius
        self.told: list[tuple[np.ndarray, np.ndarray]] = []

    def ask(self) -> np.ndarray:
        return self.x + self.radius * self.span * self.rng.standard_normal((self.k, self.x.size))

    def tell(self, X: np.ndarray, f: np.ndarray) -> None:
        self.told.append((X, f))
        i = int(np.argmin(f))
        if f[i] < self.fx:
            self.x, self.fx = X[i], f[i]


RECORDERS: list[Recorder] = []


def make_recorder(dim, lower, upper, rng, pop_size, max_iter, radius=0.3, spread=0.0
                  ) -> Recorder:
    RECORDERS.append(Recorder(dim, lower, upper, rng, pop_size, max_iter, radius))
    return RECORDERS[-1]


def ask_tell_spec(name: str = "Gauss-AT", **domains: Param) -> AskTellAlgorithm:
    return AskTellAlgorithm(name=name, make=make_recorder,
                            domains=domains or {"radius": Param(0.3, 0, 10, low_open=True)},
                            pop_size=7, max_iter=40, citation="a test optimizer")


@pytest.fixture(autouse=True)
def clean_registry(monkeypatch):
    """Each test starts from (and leaves) the registry as it was."""
    monkeypatch.setattr(registry, "_registered", dict(registry._registered))
    monkeypatch.setattr(registry, "_plugins", None if registry._plugins is None
                        else dict(registry._plugins))
    monkeypatch.setattr(registry, "_plugin_errors", dict(registry._plugin_errors))
    monkeypatch.setattr(methods, "_paper_methods", dict(methods._paper_methods))
    RECORDERS.clear()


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


def test_reserved_names_are_the_ik_methods():
    assert (*methods.OWN_METHODS, HYBRID) == registry._RESERVED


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
    assert len(blocks) == 2 and all(len(b.splitlines()) > 15 for b in blocks)
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, "docs/extending.md", "exec"), namespace)
    sphere_f, ik_line = capsys.readouterr().out.splitlines()
    assert float(sphere_f) < 1.0 and ik_line.startswith("True")
    assert {"GAUSS-RS", "ES-1+1"} <= set(algorithm_names())
    assert not get_algorithm("es-1+1").compiled and get_algorithm("gauss-rs").compiled
    toml = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    assert '[project.entry-points."eosma.algorithms"]' in toml
    assert re.search(r'^"ES-1\+1" = "my_algorithms:ES"$', toml, re.M)


# ----------------------------------------------------------- packages with entry points
PLUGIN = '''\
"""A user's algorithm in a package of its own: uniform random search, ask/tell."""
import numpy as np
from eosma.optim import AskTellAlgorithm, Param


class Search:
    def __init__(self, dim, lower, upper, rng, pop_size, max_iter, shrink):
        self.rng, self.lower, self.upper, self.k = rng, lower, upper, pop_size

    def ask(self):
        return self.lower + self.rng.random((self.k, self.lower.size)) * (self.upper - self.lower)

    def tell(self, X, f):
        pass


MYALGO = AskTellAlgorithm(name="MYALGO", make=Search, domains={"shrink": Param(1.0, 0, 1)},
                          pop_size=10, max_iter=100, citation="a plugin of the tests")
'''
PACKAGES = {  # distribution: (module, its source, entry points)
    "my-eosma-plugin": ("my_eosma_plugin", PLUGIN, {"MYALGO": "my_eosma_plugin:MYALGO"}),
    "broken-eosma-plugin": ("broken_eosma_plugin", "raise RuntimeError('boom, broken')\n",
                            {"BROKEN": "broken_eosma_plugin:ALGO"}),
}


def _write_package(root: Path, dist: str, module: str, source: str, eps: dict) -> Path:
    pkg = root / dist
    pkg.mkdir()
    (pkg / f"{module}.py").write_text(source, encoding="utf-8")
    points = "\n".join(f'{name} = "{value}"' for name, value in eps.items())
    (pkg / "pyproject.toml").write_text(textwrap.dedent(f"""\
        [build-system]
        requires = ["setuptools>=61"]
        build-backend = "setuptools.build_meta"

        [project]
        name = "{dist}"
        version = "0.1.0"

        [tool.setuptools]
        py-modules = ["{module}"]

        [project.entry-points."eosma.algorithms"]
        """) + points + "\n", encoding="utf-8")
    return pkg


def _write_dist_info(site: Path, dist: str, module: str, source: str, eps: dict) -> None:
    """What an install leaves for importlib.metadata: the module and a dist-info folder."""
    (site / f"{module}.py").write_text(source, encoding="utf-8")
    info = site / f"{dist.replace('-', '_')}-0.1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1.0\n",
                                   encoding="utf-8")
    (info / "entry_points.txt").write_text(
        "[eosma.algorithms]\n" + "".join(f"{n} = {v}\n" for n, v in eps.items()),
        encoding="utf-8")


@pytest.fixture(scope="module")
def plugin_site(tmp_path_factory) -> Path:
    """Both packages installed into a folder of their own (pip where it can build them
    offline, else their metadata written as pip would)."""
    root = tmp_path_factory.mktemp("plugins")
    site = root / "site"
    pkgs = [_write_package(root, dist, *rest) for dist, rest in PACKAGES.items()]
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                           "--no-build-isolation", "--no-index", "--target", str(site),
                           *map(str, pkgs)], capture_output=True, text=True, timeout=120)
    if done.returncode != 0:  # e.g. a setuptools without bdist_wheel and no wheel package
        site.mkdir(exist_ok=True)
        for dist, rest in PACKAGES.items():
            _write_dist_info(site, dist, *rest)
    return site


@pytest.fixture
def installed(plugin_site, monkeypatch):
    """The packages on sys.path of this process, the registry to discover them afresh."""
    monkeypatch.syspath_prepend(str(plugin_site))
    monkeypatch.setattr(registry, "_plugins", None)
    monkeypatch.setattr(registry, "_plugin_errors", {})
    yield plugin_site
    for info in PACKAGES.values():
        sys.modules.pop(info[0], None)


def test_broken_entry_point_is_skipped_with_a_warning(installed):
    with pytest.warns(RuntimeWarning, match="skipping algorithm BROKEN of package "
                                            "broken-eosma-plugin: RuntimeError: boom, broken"):
        names = algorithm_names()
    assert "MYALGO" in names and "BROKEN" not in names and "EOSMA" in names
    assert not get_algorithm("myalgo").compiled
    with pytest.raises(ImportError, match=r"BROKEN is installed but cannot be used: .*"
                                          r"broken-eosma-plugin failed to load: RuntimeError"):
        get_algorithm("broken")
    with pytest.raises(ImportError, match="BROKEN is installed but cannot be used"):
        eosma.solve_ik("paper7dof", POSITION, method="broken")
    single, notes = registry.importable_algorithms(multiobjective=False)
    assert "MYALGO" in single and any(n.startswith("BROKEN skipped: ") for n in notes)
    assert minimize(SPHERE, "DE", seed=0, pop_size=5, max_iter=2).nfev == 15  # built-ins work
    assert minimize(SPHERE, "MyAlgo", seed=0, max_nfev=25).nfev == 25
    with pytest.raises(ValueError, match="already registered"):
        register_algorithm(ask_tell_spec("myalgo"))
    register_algorithm(ask_tell_spec("myalgo"), replace=True)
    assert get_algorithm("MYALGO").name == "myalgo"


@pytest.mark.slow
def test_installed_package_in_solve_ik_and_bench(plugin_site, tmp_path):
    (tmp_path / "study.toml").write_text(textwrap.dedent("""\
        name = "plugin-study"
        mode = "position"
        seed = 3
        pop_size = 10
        max_iter = 20
        max_failures = 1
        algorithms = ["myalgo", "DE"]

        [targets]
        count = 2
        """), encoding="utf-8")
    script = textwrap.dedent("""\
        import json, sys
        import eosma
        from eosma.cli import main

        res = eosma.solve_ik("paper7dof", [0.5, -0.75, 0.75], method="MYALGO", seed=3,
                             pop_size=10, max_iter=20, max_failures=1)
        codes = [main(["bench", "run", "study.toml", "--out", "out", "--workers", "1",
                       "--quiet"]), main(["bench", "report", "out"])]
        print(json.dumps({"method": res.method, "nfev": res.nfev, "codes": codes}))
        """)
    src = str(Path(eosma.__file__).resolve().parents[1])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(plugin_site), src]),
           "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout.strip().splitlines()[-1])
    assert out == {"method": "MYALGO", "nfev": 200, "codes": [0, 0]}
    assert "skipping algorithm BROKEN of package broken-eosma-plugin" in done.stderr
    md = (tmp_path / "out" / "report.md").read_text(encoding="utf-8")
    rows: dict[str, str] = {}  # the results table's row of each algorithm (the first)
    for line in md.splitlines():
        if line.startswith("| "):
            rows.setdefault(line.split(" | ")[0], line)
    mine, de = rows["| MYALGO"].split(" | "), rows["| DE"].split(" | ")
    assert mine[1] == "2" and mine[9].endswith("†") and mine[10].endswith("†")
    assert "†" not in rows["| DE"] and de[1] == "2"
    assert report.PYTHON_NOTE in md
    csv_rows = (tmp_path / "out" / "results.csv").read_text(encoding="utf-8").splitlines()
    assert sum(line.startswith("MYALGO,") for line in csv_rows) == 2
    # here the package is not installed: the report is still made from the store alone
    assert "MYALGO" not in algorithm_names()
    again = report.build_report(tmp_path / "out")["markdown"].read_text(encoding="utf-8")
    assert "| MYALGO | 2 |" in again and "†" not in again  # not loadable here: unmarked


def test_built_in_studies_keep_to_eosma_own_algorithms():
    from eosma.bench.catalog import builtin_spec
    from eosma.warmup import _algorithm_tasks

    register_algorithm(ask_tell_spec("Extra"))
    assert "Extra" in algorithm_names() and "Extra" not in algorithm_names(builtin=True)
    for name in ("scenario1", "scenario2-panda-equal-nfev"):
        labels = [a.label for a in builtin_spec(name).algorithms]
        assert "Extra" not in labels and labels == algorithm_names(multiobjective=False,
                                                                   builtin=True)
    assert "Extra" not in [name for name, _ in _algorithm_tasks()]
