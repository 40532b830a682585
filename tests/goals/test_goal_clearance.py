"""goals.Clearance: random reachable targets (FK of joints 2 cm clear of cuRobo's
collision_test scene and of themselves, its protocol) solved to 1e-9 with every pair ≥ the
margin, checked by CollisionModel apart from the solver; targets whose plain pose solve
collides and whose Clearance solve does not; batches and paths; the metaheuristics' fitness
against the pairs' summed violation; bad inputs refused."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from eosma import get_robot, goals, solve_ik, solve_ik_batch, solve_path
from eosma.collision import CollisionModel, Scene
from eosma.objectives import Problem
from tests.support.paths import DATA

TOL = 1e-9
MARGIN = 0.01
SCENE = DATA / "curobo" / "collision_test.yml"
BASE = {"panda": ("panda_link0", "panda_link1"), "iiwa14": ("lbr_iiwa_link_0",)}


def _setup(robot):
    chain = get_robot(robot)
    goal = goals.Clearance(Scene.from_yaml(SCENE), margin=MARGIN, ignore_world=BASE[robot])
    return chain, goal, CollisionModel(chain, Scene.from_yaml(SCENE), ignore_world=BASE[robot])


def _clear_targets(chain, model, seed, count, clear=0.02):
    """FK of random joints inside the limits whose every pair is ≥ ``clear`` apart."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        q = chain.random_q(rng)
        if model.distances(q).min_distance >= clear:
            out.append(chain.fk(q))
    return out


def _pose_errors(chain, q, T):
    F = chain.fk(q)
    angle = Rotation.from_matrix(T[:3, :3].T @ F[:3, :3]).magnitude()
    return float(np.linalg.norm(F[:3, 3] - T[:3, 3])), float(angle)


@pytest.mark.parametrize("robot", ["panda", "iiwa14"])
def test_solutions_hold_the_pose_and_the_margin(robot):
    chain, goal, model = _setup(robot)
    for k, T in enumerate(_clear_targets(chain, model, 10 + len(robot), 6)):
        res = solve_ik(chain, T, goals=[goal], seed=k)
        assert res.success, res.reason
        position, angle = _pose_errors(chain, res.q, T)
        assert position <= TOL and angle <= 2 * TOL
        report = model.distances(res.q)
        assert report.min_distance >= MARGIN - TOL
        assert res.min_distance == pytest.approx(report.min_distance, abs=1e-12)
        assert res.closest == report.closest
        assert chain.within_limits(res.q)
        clearance = res.goals[1]
        assert clearance.goal is goal and clearance.holds and clearance.value <= TOL


def test_clearance_mends_plain_solves_that_collide():
    """Targets whose plain pose solve ends in collision (found among random clear targets,
    not picked by hand) are solved clear with the goal, from the same seed."""
    chain, goal, model = _setup("panda")
    mended = 0
    for k, T in enumerate(_clear_targets(chain, model, 3, 40)):
        plain = solve_ik(chain, T, seed=k)
        if not plain.success or model.distances(plain.q).min_distance >= MARGIN:
            continue
        res = solve_ik(chain, T, goals=[goal], seed=k)
        assert res.success, res.reason
        assert model.distances(res.q).min_distance >= MARGIN - TOL
        assert max(_pose_errors(chain, res.q, T)) <= 2 * TOL
        mended += 1
        if mended == 3:
            break
    assert mended >= 1


def test_batch_and_path_report_each_row_s_clearance():
    chain, goal, model = _setup("panda")
    targets = np.stack(_clear_targets(chain, model, 7, 5))
    batch = solve_ik_batch(chain, targets, goals=[goal], seed=1)
    assert batch.success.all(), batch.reason
    for i in range(len(targets)):
        report = model.distances(batch.q[i])
        assert report.min_distance >= MARGIN - TOL
        assert batch.min_distance[i] == pytest.approx(report.min_distance, abs=1e-12)
        assert batch.closest[i] == report.closest
        assert max(_pose_errors(chain, batch.q[i], targets[i])) <= 2 * TOL
    # a path: FK of a short clear joint motion
    rng = np.random.default_rng(5)
    while True:
        q_a = chain.random_q(rng)
        qs = q_a + np.linspace(0, 1, 4)[:, None] * rng.uniform(-0.15, 0.15, chain.dof)
        if all(model.distances(q).min_distance >= 0.02 and chain.within_limits(q) for q in qs):
            break
    path = solve_path(chain, np.stack([chain.fk(q) for q in qs]), q0=q_a, goals=[goal],
                      seed=2)
    assert path.success.all()
    for i, q in enumerate(path.q):
        assert model.distances(q).min_distance >= MARGIN - TOL
        assert path.min_distance[i] == pytest.approx(model.distances(q).min_distance,
                                                     abs=1e-12)


def test_the_fitness_adds_the_pairs_summed_violation():
    chain, goal, model = _setup("panda")
    rng = np.random.default_rng(4)
    Q = chain.random_q(rng, 40)
    T = chain.fk(chain.random_q(rng))
    with_goal = Problem.goals(chain, [goals.Position(T[:3, 3]), goal])(Q)
    without = Problem.goals(chain, [goals.Position(T[:3, 3])])(Q)
    violation = [np.maximum(0.0, MARGIN - model.distances(q).values).sum() for q in Q]
    assert np.allclose(with_goal - without, violation, rtol=0, atol=1e-12)
    assert max(violation) > 0.0  # some of the random joints collide


def test_bad_clearance_inputs_are_refused():
    scene = Scene.from_yaml(SCENE)
    with pytest.raises(ValueError, match="margin"):
        goals.Clearance(scene, margin=-0.01)
    with pytest.raises(ValueError, match="margin"):
        goals.Clearance(scene, margin=float("nan"))
    with pytest.raises(TypeError, match=r"eosma\.Scene"):
        goals.Clearance(str(SCENE))
    with pytest.raises(TypeError, match="self_collision"):
        goals.Clearance(scene, self_collision="yes")
    with pytest.raises(ValueError, match="self_collision=True"):
        goals.Clearance(None, self_collision=False)
    chain = get_robot("panda")
    T = chain.fk(chain.mid_q() if hasattr(chain, "mid_q") else (chain.lower + chain.upper) / 2)
    with pytest.raises(ValueError, match="one Clearance"):
        solve_ik(chain, T, goals=[goals.Clearance(scene), goals.Clearance(scene)])
    with pytest.raises(ValueError, match="ignore_world"):
        solve_ik(chain, T, goals=[goals.Clearance(scene, ignore_world=("no_such_link",))])


def test_the_goal_keeps_the_scene_it_was_given():
    """A scene changed after the goal was made does not reach the goal."""
    scene = Scene.from_yaml(SCENE)
    goal = goals.Clearance(scene)
    scene.add_sphere("late", (0.3, 0.0, 0.5), 0.05)
    assert "late" not in goal.scene.names and len(goal.scene) == len(scene) - 1


def test_the_paper_s_methods_take_it_through_the_fitness():
    """EOSMA by the paper's rule on Position + Clearance: its answer's Clearance value and
    smallest distance are the CollisionModel's at its joints."""
    chain, goal, model = _setup("panda")
    T = _clear_targets(chain, model, 9, 1)[0]
    res = solve_ik(chain, goals=[goals.Position(T[:3, 3]), goal], method="EOSMA", seed=0,
                   max_failures=2)
    report = model.distances(res.q)
    assert res.min_distance == pytest.approx(report.min_distance, abs=1e-12)
    assert res.closest == report.closest
    assert res.goals[1].value == pytest.approx(max(0.0, MARGIN - report.min_distance),
                                               abs=1e-12)


def test_the_command_line_solves_clear(capsys):
    """``eosma solve --scene FILE --margin M``: the JSON answer's joints are clear by the
    margin (CollisionModel), its pose holds; bad options are one-line errors."""
    import json

    from eosma.cli import main

    chain, _, model = _setup("panda")
    T = _clear_targets(chain, model, 21, 1)[0]
    quat = Rotation.from_matrix(T[:3, :3]).as_quat(scalar_first=True)
    base = ["solve", "--robot", "panda", "--target", *map(repr, (100 * T[:3, 3]).tolist()),
            "--length-unit", "cm", "--quat", *map(repr, quat.tolist()), "--scene", str(SCENE)]
    code = main([*base, "--margin", "1", "--ignore-world", *BASE["panda"], "--json"])
    data = json.loads(capsys.readouterr().out)
    q = np.array(data["q"])
    assert code == 0 and data["success"]
    assert model.distances(q).min_distance >= MARGIN - TOL
    assert data["min_distance"] == pytest.approx(model.distances(q).min_distance, abs=1e-12)
    assert max(_pose_errors(chain, q, T)) <= 2 * TOL
    assert main([*base, "--margin", "-1"]) != 0
    assert "--margin must be ≥ 0" in capsys.readouterr().err
    assert main([*base[:-2], "--margin", "0.01"]) != 0
    assert "--margin goes with --scene" in capsys.readouterr().err


def test_a_goals_table_names_the_scene_file(capsys, tmp_path):
    """``{"kind": "Clearance", "scene": PATH, …}`` round-trips through goal_mapping and
    solves clear from ``eosma solve --goals FILE``; a missing file is one clear error."""
    import json

    from eosma.cli import main
    from eosma.objectives.goals.mapping import goal_from_mapping, goal_mapping

    chain, _, model = _setup("panda")
    entry = {"kind": "Clearance", "scene": str(SCENE), "margin": MARGIN,
             "ignore_world": list(BASE["panda"])}
    goal = goal_from_mapping(entry, "goal 1", chain.dof, chain.lower, chain.upper)
    assert goal.scene.names == Scene.from_yaml(SCENE).names
    back = goal_mapping(goal)
    assert back == entry
    with pytest.raises(ValueError, match="no file to name"):
        goal_mapping(goals.Clearance(Scene().add_sphere("s", (1, 0, 0), 0.1)))
    with pytest.raises(ValueError, match="not found"):
        goal_from_mapping({**entry, "scene": str(tmp_path / "none.yml")}, "goal 1", chain.dof,
                          chain.lower, chain.upper)
    T = _clear_targets(chain, model, 23, 1)[0]
    path = tmp_path / "goals.json"
    path.write_text(json.dumps([{"kind": "Pose", "T": T.tolist()}, entry]))
    assert main(["solve", "--robot", "panda", "--goals", str(path), "--json"]) == 0
    q = np.array(json.loads(capsys.readouterr().out)["q"])
    assert model.distances(q).min_distance >= MARGIN - TOL


def test_a_study_spec_takes_a_clearance_goal_with_its_scene_file():
    from eosma.bench.runner import settings_of
    from eosma.bench.spec import ExperimentSpec

    entry = {"kind": "Clearance", "scene": str(SCENE), "margin": MARGIN,
             "ignore_world": list(BASE["panda"])}
    spec = ExperimentSpec.from_dict({"name": "clear", "robot": "panda", "mode": "pose",
                                     "metric": "geodesic", "seed": 1, "runs": 1,
                                     "targets": {"count": 2}, "algorithms": ["EOSMA-LM"],
                                     "goals": [entry]})
    assert spec.goals == (entry,)
    again = ExperimentSpec.from_dict(spec.to_dict(), stored=True)
    assert again == spec
    (goal,) = settings_of(spec).goal_objects()  # as a study's workers read it
    assert isinstance(goal, goals.Clearance) and goal.margin == MARGIN
    assert goal.scene.names == Scene.from_yaml(SCENE).names


def test_without_clearance_a_pose_s_value_is_still_its_larger_error():
    """A batch and a path without Clearance give a Pose the larger of its position and angle
    errors (an Orientation that the pose's rotation contradicts leaves its angle large)."""
    chain = get_robot("panda")
    rng = np.random.default_rng(8)
    Ts = np.stack([chain.fk(q) for q in chain.random_q(rng, 6)])
    clash = [goals.Orientation(np.eye(3))]
    batch = solve_ik_batch(chain, Ts, goals=clash, seed=3, max_failures=1)
    assert np.array_equal(batch.goal_values[:, 0],
                          np.maximum(batch.position_error, batch.rotation_error))
    assert (batch.rotation_error > batch.position_error).any()
    path = solve_path(chain, Ts[:3], goals=clash, seed=4, max_failures=1)
    assert np.array_equal(path.goal_values[:, 0],
                          np.maximum(path.position_error, path.rotation_error))
    assert (path.rotation_error > path.position_error).any()
