"""The names users call are exported from ``eosma`` (and ``eosma.optim``), and the heavier ones
load only when first used."""

import subprocess
import sys

import eosma
import eosma.optim


def test_every_exported_name_resolves():
    for name in eosma.__all__:
        assert getattr(eosma, name) is not None, name
    for name in eosma.optim.__all__:
        assert getattr(eosma.optim, name) is not None, name
    assert {"minimize_multi", "MOResult", "pareto_ik", "register_algorithm"} <= set(eosma.__all__)


def test_pareto_ik_loads_on_first_use():
    code = ("import sys, eosma; before = 'eosma.ik.pareto' in sys.modules; f = eosma.pareto_ik; "
            "print(before, 'eosma.ik.pareto' in sys.modules, f.__module__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "True", "eosma.ik.pareto"]


def test_building_the_robots_runs_no_compiled_code():
    """Importing eosma and building every built-in robot dispatches no numba kernel (the
    first dispatch sets up numba's target, about 0.4 s, and a cold one compiles)."""
    code = ("import eosma, gc\nfrom numba.core.registry import CPUDispatcher\n"
            "[eosma.get_robot(name) for name in eosma.robot_names()]\n"
            "used = [d.py_func.__qualname__ for d in gc.get_objects()\n"
            "        if isinstance(d, CPUDispatcher) and d.signatures]\nprint(used)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_python_m_eosma_is_the_eosma_command():
    """``python -m eosma`` runs :func:`eosma.cli.main`: its version line, a command's output
    and a bad input's exit status 2 are the command's."""
    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "eosma", *args], capture_output=True,
                              text=True)

    assert run("--version").stdout.strip() == f"eosma {eosma.__version__}"
    robots = run("robots", "--json")
    assert robots.returncode == 0 and '"panda"' in robots.stdout
    bad = run("fk", "--robot", "nosuchrobot", "--q", "0")
    assert bad.returncode == 2 and bad.stderr.startswith("eosma fk: error:")


def test_the_package_ships_its_type_information():
    """PEP 561's marker beside the package, and declared as package data (so wheels carry it)."""
    from pathlib import Path

    assert (Path(eosma.__file__).parent / "py.typed").is_file()
    text = (Path(__file__).resolve().parents[1] / "pyproject.toml").read_text(encoding="utf-8")
    assert '"eosma" = ["py.typed"]' in text


def test_submodules_by_attribute_after_a_bare_import():
    """``eosma.ik.pareto.pareto_ik`` and ``eosma.kinematics.urdf.load_urdf``, as the docs name
    them, work after ``import eosma`` alone, in a fresh process (where neither module was
    imported yet); ``eosma.load_urdf`` is eosma.collision's (the chain with its collision
    shapes), and a misspelt name still fails."""
    code = ("import sys, eosma\n"
            "print('eosma.ik.pareto' in sys.modules, 'eosma.kinematics.urdf' in sys.modules)\n"
            "f = eosma.ik.pareto.pareto_ik\n"
            "print(eosma.collision.urdf.load_urdf is eosma.load_urdf, f.__name__,\n"
            "      eosma.optim.indicators.__name__, eosma.trajectory.__name__,\n"
            "      eosma.kinematics.urdf.load_urdf.__module__)\n"
            "try:\n    eosma.ik.paretto\nexcept AttributeError as e:\n    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    assert out[0] == "False False"  # both loaded on first use
    assert out[1] == ("True pareto_ik eosma.optim.indicators eosma.trajectory "
                      "eosma.kinematics.urdf")
    assert out[2] == "module 'eosma.ik' has no attribute 'paretto'"
