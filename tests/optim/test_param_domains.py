"""Declared parameter domains and input checks (issue 12): every value is checked before any
kernel runs, with a message naming the algorithm, the parameter, its domain and the value."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import event, given
from hypothesis import strategies as st

from eosma import solve_ik
from eosma.bench.catalog import load_spec
from eosma.bench.errors import SpecError
from eosma.bench.resolve import resolve_algorithms
from eosma.checks import Param
from eosma.objectives import Problem
from eosma.optim import algorithm_names, get_algorithm, minimize, minimize_multi, parameter_table
from tests.support.helpers import zdt1
from tests.support.paths import ROOT

SPHERE = Problem.test_function("sphere", 3)
P2 = [0.3, 0.2, 0.5, 0.1, 0.2, 0.3]  # a pose: position + Eq. 26 angles
TINY = {"max_iter": 2, "max_failures": 1}


def counting_sphere():
    """A sphere as a Python callback that counts its calls: no kernel may run on bad input."""
    calls = []

    def f(X):
        calls.append(len(X))
        return (X**2).sum(axis=1)

    return Problem.from_callable(f, [-1.0] * 3, [1.0] * 3), calls


def run(name: str, **kwargs):
    """One tiny run of ``name`` (single- or multi-objective) on a 3-variable problem."""
    spec = get_algorithm(name)
    kwargs = {"seed": 0, "pop_size": max(spec.min_pop_size, 4), "max_iter": 2, **kwargs}
    if spec.multiobjective:
        return minimize_multi(zdt1(3)[0], name, **kwargs)
    return minimize(SPHERE, name, **kwargs)


# ---------------------------------------------------------------- the findings of issue 12
def test_sass_negative_archive_rate_is_refused_before_the_kernel():
    problem, calls = counting_sphere()
    with pytest.raises(ValueError, match=r"SASS parameter Ar must be in \[0, 10\], got -1.0"):
        minimize(problem, "SASS", seed=0, pop_size=20, max_iter=10, Ar=-1.0)
    assert calls == []


@pytest.mark.parametrize("name, key, value", [
    ("EOSMA", "V", 0), ("EO", "V", 0), ("MOEOSMA", "V", 0), ("FPA", "beta", 0),
    ("HHO", "beta", 0), ("MOMVO", "p", 0), ("MOEA/D", "eta_c", -1), ("MOEA/D", "eta_m", -1),
    ("NSGA-II", "eta_c", -1), ("NSGA-II", "eta_m", -1)])
def test_values_that_divided_by_zero_are_refused(name, key, value):
    with pytest.raises(ValueError, match=f"{name} parameter {key} must be in .*, got {value}"):
        run(name, **{key: value})


@pytest.mark.parametrize("name", ["EOSMA", "MOEOSMA"])
@pytest.mark.parametrize("key", ["max_nfev", "max_iter"])
def test_counts_past_int64_are_refused(name, key):
    with pytest.raises(ValueError, match=f"{key} must be an integer in"):
        run(name, **{key: 2**63})


@pytest.mark.parametrize("kwargs", [{"max_nfev": 0}, {"target_fitness": math.nan},
                                    {"target_fitness": math.inf}, {"max_iter": 10**7 + 1}])
def test_budget_and_target_are_checked(kwargs):
    with pytest.raises(ValueError, match=f"DE parameter {next(iter(kwargs))} must be"):
        run("DE", **kwargs)
    assert run("DE", target_fitness=-math.inf, max_nfev=3).nfev == 3


@pytest.mark.parametrize("name, kwargs", [
    ("DE", {"pop_size": 10**12}), ("MOEOSMA", {"archive_size": 10**9}), ("MTDE", {"H": 1e9}),
    ("SASS", {"Ar": 1e9}), ("SASS", {"Ms": 1e9}), ("MOPSO", {"n_grid": 1e9}),
    ("MOGWO", {"n_grid": 1e9})])
def test_sizes_that_exhausted_memory_are_refused(name, kwargs):
    (key,) = kwargs
    with pytest.raises(ValueError, match=f"{key} must be"):
        run(name, **kwargs)


def test_edges_of_a_domain_run():
    assert run("SASS", Ar=0.0).nfev > 0 and run("SASS", Ar=10.0, Ms=1).nfev > 0
    assert run("PSO", v_max=0.0, w_max=2.0, c1=4.0).nfev > 0


@pytest.mark.parametrize("method", ["DE", "GWO", "EOSMA"])
@pytest.mark.parametrize("key", ["pop_size", "max_iter"])
def test_zero_budget_is_an_error_not_the_default(method, key):
    with pytest.raises(ValueError, match=f"{method} parameter {key} must be an integer"):
        solve_ik("paper7dof", P2[:3], method=method, max_failures=1, **{key: 0})


@pytest.mark.parametrize("kwargs", [{"tol": -1}, {"tol": math.nan}, {"null_gain": math.nan},
                                    {"null_gain": -5}, {"tol": True}])
@pytest.mark.parametrize("method", ["EOSMA-LM", "DE"])
def test_tolerance_and_null_gain_are_checked(kwargs, method):
    error = TypeError if kwargs.get("tol") is True and method == "EOSMA-LM" else ValueError
    with pytest.raises(error, match=f"{next(iter(kwargs))}"):
        solve_ik("paper7dof", P2[:3], method=method, **kwargs)


@pytest.mark.parametrize("method", ["EOSMA-LM", "DE"])
def test_two_dimensional_q_ref_is_refused(method):
    with pytest.raises(ValueError, match=r"q_ref must .*7.* got (shape )?\(2, 7\)"):
        solve_ik("paper7dof", P2, method=method, q_ref=[[0] * 7] * 2, **(
            TINY if method == "DE" else {}))


def test_bounds_whose_span_overflows_are_refused():
    with pytest.raises(ValueError, match="span upper − lower"):
        Problem.from_callable(lambda X: X.sum(axis=1), [-1e308] * 3, [1e308] * 3)
    Problem.from_callable(lambda X: X.sum(axis=1), [-1e307] * 3, [1e307] * 3)


BAD_ARRAYS = [np.array([0.3, 0.2, 0.5 + 1j]), [True, False, True], ["0.3", "0.2", "0.5"],
              [0.3, None, 0.5]]


@pytest.mark.parametrize("target", BAD_ARRAYS)
@pytest.mark.parametrize("method", ["EOSMA-LM", "DE"])
def test_non_real_targets_are_type_errors(target, method):
    with pytest.raises(TypeError, match="target must be real numbers"):
        solve_ik("paper7dof", target, method=method, **(TINY if method == "DE" else {}))


@pytest.mark.parametrize("key", ["x0", "q_ref"])
@pytest.mark.parametrize("value", [np.zeros(7, complex), [True] * 7, ["0"] * 7])
@pytest.mark.parametrize("method", ["EOSMA-LM", "DE"])
def test_non_real_joint_vectors_are_type_errors(key, value, method):
    with pytest.raises(TypeError, match=f"{key} must be real numbers"):
        solve_ik("paper7dof", P2[:3], method=method, **{key: value},
                 **(TINY if method == "DE" else {}))


def test_non_real_inputs_elsewhere_are_type_errors(arm):
    with pytest.raises(TypeError, match="x0 must be real numbers"):
        minimize(SPHERE, "DE", seed=0, pop_size=5, max_iter=1, x0=np.zeros(3, complex))
    with pytest.raises(TypeError, match="q must be real numbers"):
        arm.fk([True] * 7)
    with pytest.raises(TypeError, match="lower bounds must be real numbers"):
        Problem.from_callable(lambda X: X.sum(axis=1), ["-1"] * 3, [1] * 3)
    with pytest.raises(TypeError, match="EOSMA parameter z must be a real number"):
        minimize(SPHERE, seed=0, z="0.5")


def test_bench_spec_refuses_a_value_outside_its_domain(tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text('mode = "pose"\nalgorithms = [{name = "SASS", params = {Ar = -1.0}}]\n')
    with pytest.raises(SpecError, match=r"SASS: SASS parameter Ar must be in \[0, 10\]"):
        resolve_algorithms(load_spec(path))


# ------------------------------------------------------- every domain of every algorithm
def outside(p: Param) -> list:
    """Values just outside ``p``'s domain (and NaN, inf and a non-integer where they are)."""
    values: list = [math.nan, math.inf, -math.inf]
    for end, is_open, step in ((p.low, p.low_open, -1), (p.high, p.high_open, 1)):
        if math.isfinite(end):
            values.append(end if is_open else (end + step if p.integer
                                               else math.nextafter(end, step * math.inf)))
    if p.integer:
        values.append(float(p.default) + 0.5)
    return values


CASES = [(name, key, p) for name in algorithm_names()
         for key, p in get_algorithm(name).all_domains().items()]


@pytest.mark.parametrize("name, key, p", CASES, ids=[f"{n}-{k}" for n, k, _ in CASES])
def test_every_domain_refuses_its_outside_and_takes_its_default(name, key, p):
    spec = get_algorithm(name)
    assert spec.resolve(None, {key: p.default})[key] == p.default
    for value in outside(p):
        with pytest.raises(ValueError, match=f"{name} parameter {key} must be .*, got "):
            spec.resolve(None, {key: value})
    for value in (True, "1", 1j, [1.0]):
        with pytest.raises(TypeError, match=f"{name} parameter {key} must be a real number"):
            spec.resolve(None, {key: value})


@pytest.mark.parametrize("name", algorithm_names())
def test_defaults_run(name):
    res = run(name)
    assert res.nfev > 0


def test_parameter_docs_match_the_code():
    path = ROOT / "docs" / "parameters.md"
    assert path.read_text(encoding="utf-8") == parameter_table(), (
        "docs/parameters.md is stale; regenerate it as its header says")


# ------------------------------------------------ generated values: clean error or sane run
def inside(p: Param):
    """Values in ``p``'s domain (None: the default)."""
    if p.integer:
        values = st.integers(math.ceil(p.low) + p.low_open, math.floor(p.high) - p.high_open)
    else:
        values = st.floats(p.low, p.high, exclude_min=p.low_open, exclude_max=p.high_open,
                           allow_nan=False, allow_infinity=False)
    return st.none() | values


def beyond(p: Param):
    """Values surely outside ``p``'s domain: past an end, NaN, inf, a non-integer, a non-number."""
    bad = [st.sampled_from(outside(p)), st.sampled_from([True, "1", 1j])]
    if math.isfinite(p.low):
        bad.append(st.floats(max_value=p.low, exclude_max=not p.low_open, allow_nan=False))
    if math.isfinite(p.high):
        bad.append(st.floats(min_value=p.high, exclude_min=not p.high_open, allow_nan=False))
    return st.one_of(bad)


@pytest.mark.parametrize("name", algorithm_names())
@given(data=st.data())
def test_generated_parameters_give_a_clean_error_or_a_sane_run(name, data):
    """In-domain values (half the examples) run to a finite point in the box; a value outside
    its domain, anywhere among them, is refused with the algorithm's name."""
    spec = get_algorithm(name)
    kwargs = {key: data.draw(inside(p), label=key) for key, p in spec.domains.items()}
    n = data.draw(st.integers(spec.min_pop_size, spec.min_pop_size + 6), label="pop_size")
    wrong = (None if not spec.domains or data.draw(st.booleans(), label="valid")
             else data.draw(st.sampled_from(list(spec.domains)), label="outside"))
    event("in the domain: runs" if wrong is None else "outside: refused")
    if wrong is None:
        res = run(name, pop_size=n, max_iter=data.draw(st.integers(1, 4)), **kwargs)
        X, F = (res.X, res.F) if spec.multiobjective else (res.x[None], np.array([res.fun]))
        assert len(F) and np.isfinite(F).all() and np.isfinite(X).all()
        assert (X >= 0 if spec.multiobjective else X >= -100).all()
        assert (X <= 1 if spec.multiobjective else X <= 100).all()
    else:
        kwargs[wrong] = data.draw(beyond(spec.domains[wrong]), label=wrong)
        with pytest.raises((ValueError, TypeError), match=f"{spec.name} parameter {wrong} "):
            run(name, pop_size=n, **kwargs)
