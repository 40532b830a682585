"""Experiment specs, targets and seed streams of eosma.bench."""

from __future__ import annotations

import numpy as np
import pytest

from eosma.bench.catalog import builtin_spec, load_spec
from eosma.bench.errors import SpecError
from eosma.bench.resolve import resolve_algorithms
from eosma.bench.seeds import targets_seed, task_seed
from eosma.bench.spec import ExperimentSpec
from eosma.bench.spec_items import AlgorithmEntry
from eosma.bench.targets import load_targets, make_targets, random_targets, save_targets
from eosma.optim import algorithm_names

GOOD = """
name = "study"
mode = "pose"
seed = 7
runs = 2
pop_size = 20
max_iter = 30
max_failures = 3
algorithms = ["eosma", {name = "EOSMA", label = "EOSMA-q0", params = {q = 0.0}}]

[targets]
count = 5
"""


def write(tmp_path, text, name="spec.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_builtin_specs_follow_table3():
    s1, s2 = builtin_spec("scenario1"), builtin_spec("scenario2")
    assert (s1.mode, s1.pop_size, s1.max_iter) == ("position", 50, 500)
    assert (s2.mode, s2.pop_size, s2.max_iter) == ("pose", 100, 1000)
    for s in (s1, s2):
        assert [a.method for a in s.algorithms] == algorithm_names(multiobjective=False)
        assert (s.targets.count, s.runs, s.success_threshold, s.max_failures) == (100, 1,
                                                                                  1e-6, 10)
    assert load_spec("scenario2") == s2


def test_toml_spec(tmp_path):
    spec = load_spec(write(tmp_path, GOOD))
    assert (spec.name, spec.mode, spec.seed, spec.runs) == ("study", "pose", 7, 2)
    assert (spec.pop_size, spec.max_iter, spec.max_failures) == (20, 30, 3)
    assert spec.algorithms == (AlgorithmEntry("EOSMA", "EOSMA"),
                               AlgorithmEntry("EOSMA", "EOSMA-q0", {"q": 0.0}))
    assert spec.targets.count == 5 and spec.targets.file is None
    assert ExperimentSpec.from_dict(spec.to_dict()) == spec
    assert set(resolve_algorithms(spec)) == {"EOSMA", "EOSMA-q0"}


def test_name_defaults_to_file_stem_and_budget_to_mode(tmp_path):
    spec = load_spec(write(tmp_path, 'mode = "position"\nalgorithms = ["EOSMA"]\n', "abc.toml"))
    assert (spec.name, spec.pop_size, spec.max_iter, spec.targets.count) == ("abc", 50, 500, 100)


@pytest.mark.parametrize("text, message", [
    ('mode = "position"\nalgorithms = ["EOSMA"]\ncolour = 1\n', "unknown key colour"),
    ('mode = "position"\nalgorithms = ["EOSMA"]\n[targets]\nn = 3\n', "unknown key n in targets"),
    ('mode = "position"\nalgorithms = [{name = "EOSMA", param = {}}]\n', "unknown key param"),
    ('mode = "position"\nalgorithms = ["NOPE"]\n', "unknown algorithm 'NOPE'"),
    ('mode = "position"\nrobot = "r2d2"\nalgorithms = ["EOSMA"]\n', "unknown robot 'r2d2'"),
    ('mode = "sideways"\nalgorithms = ["EOSMA"]\n', "mode must be one of"),
    ('algorithms = ["EOSMA"]\n', "needs 'mode'"),
    ('mode = "pose"\nalgorithms = []\n', "at least one algorithm"),
    ('mode = "pose"\nalgorithms = ["EOSMA", "eosma"]\n', "labels must be unique"),
    ('mode = "pose"\nruns = 0\nalgorithms = ["EOSMA"]\n', "runs must be at least 1"),
    ('mode = "pose"\npop_size = 2.5\nalgorithms = ["EOSMA"]\n', "pop_size must be an integer"),
    ('mode = "pose"\nsuccess_threshold = -1\nalgorithms = ["EOSMA"]\n', "must be positive"),
    ('mode = "pose"\nalgorithms = [{name = "EOSMA", params = {q = "x"}}]\n', "finite number"),
    ('mode = "pose"\nalgorithms = [{name = "EOSMA", params = {max_iter = 3}}]\n', "whole spec"),
    ('mode = "pose"\nalgorithms = ["EOSMA"]\n[targets]\ncount = 0\n', "targets.count"),
    ('mode = "pose" algorithms', "not valid TOML"),
])
def test_bad_specs_say_what_is_wrong(tmp_path, text, message):
    with pytest.raises(SpecError, match=message):
        load_spec(write(tmp_path, text))


def test_unknown_parameter_is_caught_before_running(tmp_path):
    spec = load_spec(write(tmp_path, 'mode = "pose"\n'
                                     'algorithms = [{name = "EOSMA", params = {zz = 1}}]\n'))
    with pytest.raises(SpecError, match="EOSMA has no parameter zz"):
        resolve_algorithms(spec)


def test_missing_spec_names_the_builtins():
    with pytest.raises(SpecError, match="scenario1, scenario2"):
        load_spec("no-such-spec")


def test_overrides_pick_labels_or_registry_names(tmp_path):
    spec = load_spec(write(tmp_path, GOOD))
    sub = spec.with_overrides(algorithms=["eosma-q0"], targets=3, runs=1)
    assert sub.algorithms == (AlgorithmEntry("EOSMA", "EOSMA-q0", {"q": 0.0}),)
    assert (sub.targets.count, sub.runs) == (3, 1)
    with pytest.raises(SpecError, match="unknown algorithm"):
        spec.with_overrides(algorithms=["EOSMA", "XYZ"])
    with pytest.raises(SpecError, match="--targets must be at least 1"):
        spec.with_overrides(targets=0)


# ---------------------------------------------------------------------- targets


def test_random_targets_are_fk_of_joints_within_limits(arm):
    poses = random_targets("paper7dof", "pose", 6, seed=3)
    Q = arm.random_q(np.random.default_rng(targets_seed(3)), 6)
    assert np.all(arm.lower <= Q) and np.all(arm.upper >= Q)
    np.testing.assert_array_equal(poses, arm.fk(Q))
    positions = random_targets("paper7dof", "position", 6, seed=3)
    np.testing.assert_array_equal(positions, poses[:, :3, 3])
    # the first targets do not depend on the count; another seed gives others
    np.testing.assert_array_equal(random_targets("paper7dof", "pose", 2, seed=3), poses[:2])
    assert not np.allclose(random_targets("paper7dof", "pose", 2, seed=4), poses[:2])


@pytest.mark.parametrize("suffix", [".json", ".csv"])
@pytest.mark.parametrize("mode", ["position", "pose"])
def test_targets_file_round_trip(tmp_path, suffix, mode):
    targets = random_targets("paper7dof", mode, 4, seed=1)
    path = tmp_path / f"t{suffix}"
    save_targets(path, targets, mode)
    np.testing.assert_array_equal(load_targets(path, mode), targets)
    np.testing.assert_array_equal(load_targets(path, mode, count=2), targets[:2])


def test_targets_file_in_spec(tmp_path, arm):
    (tmp_path / "t.csv").write_text("x,y,z,a,b,g\n0.5,-0.75,0.75,0,0,0\n0.1,0.2,0.9,0.1,0,0\n")
    spec = load_spec(write(tmp_path, 'mode = "pose"\nalgorithms = ["EOSMA"]\n'
                                     '[targets]\nfile = "t.csv"\n'))
    assert spec.targets.file == str((tmp_path / "t.csv").resolve())
    targets = make_targets(spec)
    assert targets.shape == (2, 4, 4)
    np.testing.assert_allclose(targets[0], np.r_[np.c_[np.eye(3), [0.5, -0.75, 0.75]],
                                                 [[0, 0, 0, 1]]], atol=1e-15)
    with pytest.raises(SpecError, match="pose mode needs a pose"):
        (tmp_path / "p.json").write_text("[[0.1, 0.2, 0.3]]")
        load_targets(tmp_path / "p.json", "pose")
    with pytest.raises(SpecError, match="fewer than the 5"):
        load_targets(tmp_path / "t.csv", "pose", count=5)
    (tmp_path / "bad.json").write_text('[[1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]]')
    with pytest.raises(SpecError, match="not a rotation"):
        load_targets(tmp_path / "bad.json", "pose")


# ---------------------------------------------------------------------- seeds


def test_task_seeds_depend_on_the_key_only():
    a = task_seed(2022, "EOSMA", 3, 1).generate_state(4)
    np.testing.assert_array_equal(a, task_seed(2022, "EOSMA", 3, 1).generate_state(4))
    others = [task_seed(2022, "EOSMA", 3, 0), task_seed(2022, "EOSMA", 4, 1),
              task_seed(2022, "EOSMA-q1", 3, 1), task_seed(2023, "EOSMA", 3, 1)]
    states = {tuple(s.generate_state(4)) for s in others} | {tuple(a)}
    assert len(states) == 5
    # targets and solvers never share a stream
    assert tuple(targets_seed(2022).generate_state(4)) not in states
    assert targets_seed(2022).spawn_key == (0,) and task_seed(2022, "X", 0, 0).spawn_key[0] == 1


@pytest.mark.parametrize("arm", ["panda", "iiwa14"])
def test_builtin_scenarios_on_real_arms_use_the_geodesic_metric(arm):
    from eosma.bench.catalog import BUILTIN, builtin_spec

    for k, mode in ((1, "position"), (2, "pose")):
        spec = builtin_spec(f"scenario{k}-{arm}")
        assert f"scenario{k}-{arm}" in BUILTIN
        assert (spec.robot, spec.mode, spec.metric) == (arm, mode, "geodesic")
        assert [e.method for e in spec.algorithms] == [
            e.method for e in builtin_spec(f"scenario{k}").algorithms]
