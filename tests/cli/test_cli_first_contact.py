"""First contact at the command line: poses that round-trip, units checked, clear errors."""

import json

import numpy as np
import pytest

from eosma import __version__
from eosma.cli import main
from eosma.kinematics import get_robot


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0 and capsys.readouterr().out.strip() == f"eosma {__version__}"


@pytest.mark.parametrize("robot", ["panda", "iiwa14", "paper7dof"])
def test_every_fk_pose_round_trips_through_solve(capsys, robot):
    """The printed solve line, and the printed position + Eq. 26 angles, both solve to the
    pose fk printed (random joints, not picked by hand)."""
    chain = get_robot(robot)
    for q in chain.random_q(np.random.default_rng(3), 6):
        code, out, _ = run(capsys, "fk", "--robot", robot, "--q", *q, "--json")
        data = json.loads(out)
        argv = data["solve"].split()[1:]
        code, out, err = run(capsys, *argv, "--seed", 1, "--json")
        assert code == 0, err
        T = chain.fk(np.array(json.loads(out)["q"]))
        assert np.abs(T - np.array(data["matrix"])).max() < 1e-8
        code, out, err = run(capsys, "solve", "--robot", robot, "--target",
                             *data["position"], *data["euler"], "--seed", 1, "--json")
        assert code == 0, err
        res = json.loads(out)
        assert res["rotation_error"] < 1e-9 and res["reached_rotation"] is not None


@pytest.mark.parametrize("argv", [
    ["solve", "--robot", "panda", "--target", 0.4, 0.1, 0.5, 10, 5, 0],
    ["solve", "--robot", "panda", "--target", 0.4, 0.1, 0.5, 90, 0, 0],
    ["path", "--robot", "panda", "--start", 0.4, 0.1, 0.5, 0, 0, 45,
     "--end", 0.4, 0.2, 0.5, 0, 0, 45],
])
def test_degrees_given_as_radians_are_refused(capsys, argv):
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "--angle-unit deg" in err and "--rpy" in err


def test_joints_a_full_turn_past_their_limits_are_refused(capsys):
    code, out, err = run(capsys, "fk", "--robot", "panda", "--q", 0, 0, 0, -90, 0, 90, 45)
    assert code == 2 and out == "" and "joint 4" in err and "--angle-unit deg" in err
    code, _, _ = run(capsys, "fk", "--robot", "panda", "--q", 0, 0, 0, -90, 0, 90, 45,
                     "--angle-unit", "deg")
    assert code == 0


def test_rpy_and_euler_give_the_same_rotation(capsys):
    chain = get_robot("panda")
    answers = []
    for orientation in (["--rpy", 180, 0, 90], ["--euler", "ZYX", 90, 0, 180],
                        ["--quat", 0, 0.7071067811865476, 0.7071067811865476, 0]):
        code, out, err = run(capsys, "solve", "--robot", "panda", "--target", 0.4, 0.1, 0.5,
                             *orientation, "--angle-unit", "deg", "--seed", 2, "--json")
        assert code == 0, err
        answers.append(chain.fk(np.deg2rad(json.loads(out)["q"])))
    for T in answers[1:]:
        assert np.abs(T - answers[0]).max() < 1e-8


def test_q_ref_that_reaches_the_pose_comes_back(capsys, monkeypatch):
    chain = get_robot("iiwa14")
    q = chain.random_q(np.random.default_rng(8))
    code, out, _ = run(capsys, "fk", "--robot", "iiwa14", "--q", *q, "--json")
    argv = json.loads(out)["solve"].split()[1:]
    code, out, err = run(capsys, *argv, "--q-ref", *q, "--json")
    assert code == 0, err
    assert np.abs(np.array(json.loads(out)["q"]) - q).max() < 1e-6
    # a paper method takes --q-ref with Eq. 31's penalty (its q_ref_keywords)
    import eosma.ik

    given = {}

    def solve(*args, **keywords):
        given.update(keywords)
        raise KeyboardInterrupt  # stop there: exit 130

    monkeypatch.setattr(eosma.ik, "solve_ik", solve)
    code, _, err = run(capsys, *argv, "--q-ref", *q, "--method", "de")
    assert code == 130 and given["method"] == "DE" and given["penalty"] == 1e-15, err
    assert np.array_equal(given["q_ref"], q) and "x0" not in given


def test_errors_come_before_any_output_and_name_cli_options(capsys, tmp_path):
    code, out, err = run(capsys, "demo", "--seed", -1)
    assert code == 2 and out == "" and "--seed" in err
    urdf = tmp_path / "branch.urdf"
    joint = ('<joint name="{0}" type="revolute"><parent link="a"/><child link="{1}"/>'
             '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    urdf.write_text('<robot name="x"><link name="a"/><link name="b"/><link name="c"/>'
                    + joint.format("j1", "b") + joint.format("j2", "c") + "</robot>")
    code, out, err = run(capsys, "solve", "--urdf", urdf, "--target", 0, 0, 0.1)
    assert code == 2 and "--tip-link" in err and "tip_link" not in err


@pytest.mark.parametrize("argv", [
    ["path", "--robot", "panda", "--start", 0.4, 0.1, 0.5, 0, 0, 0.5,
     "--end", 0.4, 0.2, 0.5, 0, 0, 0.5, "--plot"],
    ["simulate"],
])
def test_a_figure_without_matplotlib_says_which_extra(capsys, monkeypatch, tmp_path, argv):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "matplotlib" else real(name, *a))
    code, out, err = run(capsys, *argv, "--out", tmp_path / "out")
    assert code == 2 and out == "" and "pip install 'eosma[plot]'" in err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("fails", [False, True])
def test_a_command_runs_with_rare_full_collections_then_restores_them(monkeypatch, capsys,
                                                                      fails):
    """A first compile's full collections are the cost this cuts; the process's own GC
    thresholds come back after the command, also when it fails."""
    import gc

    import eosma.cli.parser as parser

    seen = []

    def command(args):
        seen.append(gc.get_threshold())
        if fails:
            raise ValueError("bad input")
        return 0

    monkeypatch.setattr(parser, "cmd_robots", command)
    before = gc.get_threshold()
    code, _, err = run(capsys, "robots")
    assert code == (2 if fails else 0) and ("bad input" in err) == fails
    assert seen[0][:2] == before[:2] and seen[0][2] == max(before[2], 1000)
    assert gc.get_threshold() == before
