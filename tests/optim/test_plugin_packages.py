"""Algorithms shipped by installed packages through the ``eosma.algorithms`` entry point (broken
ones included): found by name in solve_ik, minimize and eosma bench run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import eosma
from eosma.bench import report
from eosma.optim import (
    algorithm_names,
    get_algorithm,
    minimize,
    register_algorithm,
    registry,
)
from tests.optim.plugin_support import POSITION, SPHERE, ask_tell_spec

pytestmark = pytest.mark.usefixtures("clean_registry")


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
