"""IK methods are open, like algorithms (issue 26): ``register_ik_method`` with declared
capabilities; solve_ik, solve_ik_batch, solve_path, the command line and a study task find a
registered method by name; a method without a capability is refused with the methods that
have it; and the built-in methods' batch and path calls are those of before."""

from __future__ import annotations

import json

import numpy as np
import pytest

import eosma
from eosma.bench.resolve import resolve_algorithms
from eosma.bench.runner import settings_of
from eosma.bench.spec import ExperimentSpec
from eosma.bench.worker import Task, run_task
from eosma.cli import main
from eosma.ik import (
    IKMethod,
    eosma_lm,
    get_ik_method,
    hybrid,
    ik_method_names,
    methods,
    path_solve,
    register_ik_method,
    solve_ik,
    solve_ik_batch,
    solve_path,
)
from eosma.optim import algorithm_names

NAME = "RECORD-LM"
CALLS: list[tuple[str, dict]] = []


def record_solve(chain, target, *, mode=None, seed=None, max_failures=None, x0=None,
                 q_ref=None):
    """MULTISTART-LM under another name, recording what it was given."""
    CALLS.append(("solve", {"mode": mode, "seed": seed, "max_failures": max_failures,
                            "x0": x0, "q_ref": q_ref}))
    res = hybrid.solve_multistart(chain, target, mode=mode, seed=seed,
                                  max_failures=max_failures, x0=x0, q_ref=q_ref)
    res.method = NAME
    return res


def record_batch(chain, targets, *, seed=None, mode=None, max_failures=None, on_progress=None):
    CALLS.append(("batch", {"seed": seed, "mode": mode, "max_failures": max_failures,
                            "on_progress": on_progress}))
    res = hybrid.solve_batch(chain, targets, mode=mode, seed=seed, max_failures=max_failures,
                             on_progress=on_progress)
    res.method = NAME
    return res


def record_path(chain, poses, *, q0, seed=None, mode=None):
    CALLS.append(("path", {"seed": seed, "mode": mode}))
    return eosma_lm.solve_path(chain, poses, q0=q0, seed=seed, mode=mode)


def recording(**fields) -> IKMethod:
    return IKMethod(**{"name": NAME, "solve": record_solve, "summary": "a test's method",
                       "capabilities": {"batch", "path", "starts"},
                       "solve_batch": record_batch, "solve_path": record_path, **fields})


@pytest.fixture
def registered(monkeypatch):
    """RECORD-LM registered for one test (the registry as it was afterwards)."""
    monkeypatch.setattr(methods, "_registered", dict(methods._registered))
    CALLS.clear()
    register_ik_method(recording())
    return get_ik_method(NAME.lower())


@pytest.fixture(scope="module")
def panda():
    return eosma.get_robot("panda")


@pytest.fixture(scope="module")
def poses(panda):
    """Reachable Panda poses: FK of random joints."""
    return panda.fk(panda.random_q(np.random.default_rng(26), 6))


def test_a_registered_method_is_listed_and_found(registered):
    assert registered.name == NAME and get_ik_method("Record-LM") is registered
    names = ik_method_names()
    assert names.index(NAME) == 2 and NAME not in ik_method_names(multiobjective=True)
    assert NAME not in ik_method_names(builtin=True)
    assert ik_method_names(capability="batch") == ["EOSMA-LM", NAME]
    assert ik_method_names(capability="path") == ["EOSMA-LM", NAME]
    assert ik_method_names(capability="goals") == ["EOSMA-LM"]
    assert set(ik_method_names(capability="starts")) == {
        "EOSMA-LM", "MULTISTART-LM", NAME, *algorithm_names(multiobjective=False)}
    assert registered.keywords == ("mode", "seed", "max_failures", "x0", "q_ref")
    assert registered.capabilities == frozenset({"batch", "path", "starts"})
    assert eosma.register_ik_method is register_ik_method
    assert "register_ik_method" in eosma.__all__ and "register_ik_method" in eosma.ik.__all__


def test_built_in_capabilities():
    assert get_ik_method("eosma-lm").capabilities == {"goals", "batch", "path", "starts"}
    assert get_ik_method("multistart-lm").capabilities == {"starts"}
    for name in ("EOSMA", "DE", "CMA-ES"):
        paper = get_ik_method(name)
        assert paper.capabilities == {"starts", "constraints"} and paper.algorithm == paper.name
        assert paper.q_ref_keywords == {"penalty": 1e-15} and "euler" in paper.metrics
    front = get_ik_method("moeosma-lm", multiobjective=True)
    from eosma.ik import pareto

    assert front.name == pareto.HYBRID and front.algorithm == pareto.HYBRID_BASE
    assert front.multiobjective and ik_method_names(multiobjective=True)[0] == pareto.HYBRID
    assert get_ik_method("mopso", multiobjective=None).capabilities == {"multiobjective"}
    with pytest.raises(ValueError, match=r"MOEOSMA-LM is multi-objective; use eosma\.ik\.pareto"):
        get_ik_method("moeosma-lm")
    with pytest.raises(ValueError, match=r"DE is single-objective; use eosma\.solve_ik"):
        get_ik_method("de", multiobjective=True)
    with pytest.raises(ValueError, match="unknown capability 'gaols'"):
        ik_method_names(capability="gaols")


def test_solve_ik_runs_a_registered_method(registered, panda, poses):
    for i, T in enumerate(poses[:3]):
        res = solve_ik(panda, T, method="record-lm", seed=i, metric=None)
        assert res.method == NAME and res.success
        reached = panda.fk(res.q)
        assert np.linalg.norm(reached[:3, 3] - T[:3, 3]) <= 1e-9
        assert CALLS[-1] == ("solve", {"mode": None, "seed": i, "max_failures": None,
                                       "x0": None, "q_ref": None})  # metric=None: dropped
        same = solve_ik(panda, T, method="MULTISTART-LM", seed=i)
        assert np.array_equal(res.q, same.q)
    with pytest.raises(ValueError, match="tol: not a keyword of RECORD-LM; it takes mode"):
        solve_ik(panda, poses[0], method=NAME, tol=1e-6)


def test_solve_ik_batch_and_solve_path_run_a_registered_method(registered, panda, poses):
    res = solve_ik_batch(panda, poses, method=NAME, seed=4, max_failures=30)
    assert res.method == NAME and res.success.all()
    assert CALLS[-1] == ("batch", {"seed": 4, "mode": None, "max_failures": 30,
                                   "on_progress": None})
    errors = np.linalg.norm(panda.fk(res.q)[:, :3, 3] - poses[:, :3, 3], axis=1)
    assert errors.max() <= 1e-9
    assert np.array_equal(res.q, solve_ik_batch(panda, poses, seed=4, max_failures=30).q)
    with pytest.raises(ValueError, match="null_gain: not a keyword of RECORD-LM's batch; it "
                                         "takes seed, mode, max_failures, on_progress"):
        solve_ik_batch(panda, poses, method=NAME, null_gain=0.2)  # its default is dropped
    with pytest.raises(ValueError, match="smooth: not a keyword of RECORD-LM's path"):
        solve_path(panda, poses, q0=res.q[0], method=NAME, smooth=False)
    line = eosma.straight_line(poses[0], poses[1], 5)
    path = solve_path(panda, line, q0=res.q[0], method=NAME, seed=1)
    assert CALLS[-1] == ("path", {"seed": 1, "mode": None})
    assert np.array_equal(path.q, solve_path(panda, line, q0=res.q[0], seed=1).q)


def test_a_method_without_the_capability_is_refused_naming_those_with_it(registered, panda,
                                                                         poses):
    with pytest.raises(ValueError, match=r"EOSMA has no 'batch' capability .*; methods with "
                                         r"it: EOSMA-LM, RECORD-LM$"):
        solve_ik_batch(panda, poses, method="EOSMA")
    with pytest.raises(ValueError, match="MULTISTART-LM has no 'path' capability"):
        solve_path(panda, poses, q0=np.zeros(7), method="multistart-lm")
    with pytest.raises(ValueError, match="MOSMA is multi-objective"):
        solve_ik_batch(panda, poses, method="MOSMA")


def test_the_built_in_batch_and_path_calls_are_those_of_before(panda, poses):
    """solve_ik_batch / solve_path through EOSMA-LM's record give the bits the solvers give,
    their defaults (null_gain 0.1, smooth) included."""
    kw = {"seed": 9, "max_failures": 20}
    assert np.array_equal(solve_ik_batch(panda, poses, **kw).q,
                          hybrid.solve_batch(panda, poses, null_gain=hybrid.NULL_GAIN, **kw).q)
    assert np.array_equal(
        solve_ik_batch(panda, poses, null_gain=0.3, **kw).q,
        hybrid.solve_batch(panda, poses, null_gain=0.3, **kw).q)
    line = eosma.straight_line(poses[2], poses[3], 8)
    q0 = solve_ik(panda, poses[2], seed=1).q
    assert np.array_equal(solve_path(panda, line, q0=q0, **kw).q,
                          path_solve.solve_path(panda, line, q0=q0, smooth=True, **kw).q)
    assert np.array_equal(solve_path(panda, line, q0=q0, smooth=False, null_gain=0.2, **kw).q,
                          path_solve.solve_path(panda, line, q0=q0, smooth=False,
                                                null_gain=0.2, **kw).q)


def _no_solve(chain, target, *, goals=None):
    raise AssertionError("not called")


@pytest.mark.parametrize("fields, error, words", [
    ({"solve": 3}, TypeError, "solve must be a callable"),
    ({"name": "my method"}, ValueError, "an IK method's name must be letters, digits"),
    ({"capabilities": {"gaols"}}, ValueError,
     "unknown capabilities gaols; capabilities: goals, constraints, batch, path, "
     "multiobjective, starts"),
    ({"capabilities": "batch"}, TypeError, "capabilities must be a collection of names"),
    ({"solve_batch": None}, ValueError, "the 'batch' capability goes with solve_batch="),
    ({"capabilities": {"starts"}}, ValueError, r"'batch' capability goes with solve_batch= "
                                               r"\(give both or neither\)"),
    ({"capabilities": {"starts", "goals"}, "solve_batch": None, "solve_path": None},
     ValueError, "the 'goals' capability needs solve to take goals"),
    ({"solve": _no_solve, "solve_batch": None, "solve_path": None,
      "capabilities": {"starts"}}, ValueError, "'starts' capability needs solve to take x0 and "
                                               "q_ref"),
    ({"solve_path": "path"}, TypeError, "solve_path must be a callable"),
    ({"metrics": ("quaternion",)}, ValueError, "unknown metrics quaternion"),
    ({"metrics": ()}, ValueError, "give the metrics"),
    ({"q_ref_keywords": [("penalty", 1)]}, TypeError, "q_ref_keywords must be a dict"),
    ({"q_ref_keywords": {1: 2}}, TypeError, "q_ref_keywords must be a dict of keywords"),
    ({"study_keywords": "seed"}, TypeError, "study_keywords must be a collection of names"),
    ({"keywords": ("seed", 3)}, TypeError, r"keywords must be names \(strings\)"),
])
def test_a_bad_method_record_is_refused_clearly(fields, error, words):
    with pytest.raises(error, match=words):
        recording(**fields)


def test_registration_refuses_taken_names_and_replaces_on_request(registered):
    for name in ("EOSMA-LM", "multistart-lm", "MOEOSMA-LM"):
        with pytest.raises(ValueError, match="built-in method of eosma, which cannot be "
                                             "replaced"):
            register_ik_method(recording(name=name))
    with pytest.raises(ValueError, match="de: DE is an algorithm of the optimizer registry"):
        register_ik_method(recording(name="de"))
    with pytest.raises(ValueError, match="an IK method RECORD-LM is already registered; pass "
                                         "replace=True"):
        register_ik_method(recording(name="record-lm"))
    with pytest.raises(TypeError, match=r"must be an eosma\.ik\.IKMethod"):
        register_ik_method(record_solve)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="replace must be True or False"):
        register_ik_method(recording(), replace="yes")  # type: ignore[arg-type]
    second = recording(name="Record-LM", capabilities={"starts"}, solve_batch=None,
                       solve_path=None)
    register_ik_method(second, replace=True)
    assert get_ik_method(NAME) is second and ik_method_names().count("Record-LM") == 1
    assert "Record-LM" not in ik_method_names(capability="batch")


# ------------------------------------------------------------------- the command line
def cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_cli_solves_with_a_registered_method(registered, capsys, panda, poses, tmp_path):
    x, y, z = poses[0][:3, 3]
    code, out, err = cli(capsys, "solve", "--robot", "panda", "--target", x, y, z, "--method",
                         "record-lm", "--seed", 5, "--json")
    assert code == 0 and err == "", err
    data = json.loads(out)
    assert data["method"] == NAME and data["success"]
    assert CALLS[-1] == ("solve", {"mode": "position", "seed": 5, "max_failures": None,
                                   "x0": None, "q_ref": None})
    assert np.array_equal(data["q"], solve_ik(panda, [x, y, z], method=NAME, seed=5).q)
    rows = tmp_path / "targets.csv"
    np.savetxt(rows, poses[:, :3, 3], delimiter=",")
    code, out, err = cli(capsys, "solve", "--robot", "panda", "--targets-file", rows,
                         "--method", NAME, "--seed", 2, "--json")
    assert code == 0 and err == "", err
    data = json.loads(out)
    assert data["method"] == NAME and data["solved"] == len(poses)
    assert CALLS[-1][0] == "batch" and CALLS[-1][1]["seed"] == 2


def test_the_cli_asks_a_method_for_its_capabilities(registered, capsys, tmp_path):
    register_ik_method(IKMethod(name="BARE-IK", solve=lambda chain, target, *, seed=None: None))
    target = ["--target", 0.4, 0.1, 0.5]
    rows = tmp_path / "t.csv"
    rows.write_text("0.4,0.1,0.5\n")
    for argv, words in [
        ([*target, "--method", "bare-ik", "--x0", *[0] * 7],
         "--q-ref and --x0 go with --method EOSMA-LM, MULTISTART-LM, RECORD-LM, … (" ),
        ([*target, "--method", NAME, "--axis", 0, 0, 1, 0, 0, -1],
         "--axis goes with --method EOSMA-LM (the methods that take goals), not --method "
         "RECORD-LM"),
        (["--targets-file", rows, "--method", "multistart-lm"],
         "--targets-file solves with EOSMA-LM or RECORD-LM only, not --method MULTISTART-LM"),
        (["--targets-file", rows, "--method", NAME, "--metric", "euler"],
         "--targets-file solves with RECORD-LM, which uses the geodesic rotation error"),
    ]:
        code, out, err = cli(capsys, "solve", *argv)
        assert code == 2 and out == "" and words in err, err
    assert "not --method BARE-IK (which takes no starts)" in cli(
        capsys, "solve", *target, "--method", "bare-ik", "--q-ref", *[0] * 7)[2]


class _StopError(Exception):
    pass


def test_simulate_gives_q_ref_with_what_the_method_adds(registered, capsys, tmp_path):
    """eosma simulate solves from --start as q_ref, with the method's q_ref_keywords (the
    paper's rule: Eq. 31's penalty), and refuses a method that takes no starts."""
    given = {}

    def solve(chain, target, *, seed=None, q_ref=None, weight=None):
        given.update(seed=seed, q_ref=q_ref, weight=weight)
        raise _StopError

    register_ik_method(IKMethod(name="REF-IK", solve=solve, capabilities={"starts"},
                                keywords=("seed", "q_ref", "weight", "x0"),
                                q_ref_keywords={"weight": 0.25}))
    pytest.importorskip("matplotlib")
    with pytest.raises(_StopError):
        main(["simulate", "--method", "ref-ik", "--seed", "3", "--out", str(tmp_path / "s")])
    theta1 = eosma.get_robot("paper7dof").named_configurations["theta1"]
    assert given["weight"] == 0.25 and given["seed"] == 3
    assert np.array_equal(given["q_ref"], theta1)
    register_ik_method(IKMethod(name="BARE-IK", solve=lambda chain, target, *, seed=None: 0))
    code, _, err = cli(capsys, "simulate", "--method", "bare-ik", "--out", tmp_path / "b")
    assert code == 2 and "simulate solves from --start with --method EOSMA-LM" in err, err
    assert "not --method BARE-IK (which takes no starts)" in err


# ------------------------------------------------------------------------- a study
def test_a_study_task_runs_a_registered_method(registered, panda, poses):
    spec = ExperimentSpec.from_dict({"name": "t", "mode": "position", "robot": "panda",
                                     "algorithms": ["record-lm", "EOSMA-LM"]})
    assert [a.method for a in spec.algorithms] == [NAME, "EOSMA-LM"]
    assert resolve_algorithms(spec) == {NAME: registered, "EOSMA-LM": methods.HYBRID}
    row = run_task(settings_of(spec), Task(NAME, NAME, (), 0, 0, poses[0][:3, 3]))
    assert row["method"] == NAME and row["success"] and row["position_error"] <= 1e-9
    assert CALLS[-1][0] == "solve" and CALLS[-1][1]["mode"] == "position"
