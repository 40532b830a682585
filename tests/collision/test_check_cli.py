"""``eosma check``: distances at one q, the closest pair, exit 1 in collision, clear errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

import eosma
from eosma.cli import main
from eosma.collision import Scene, distances

DATA = Path(__file__).resolve().parents[1] / "data"
SCENE = DATA / "curobo" / "collision_test.yml"


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_check_prints_the_library_s_distances(capsys):
    chain = eosma.get_robot("panda")
    q = chain.random_q(np.random.default_rng(3))
    code, out, _ = _run(capsys, "check", "--robot", "panda", "--scene", SCENE, "--json",
                        "--q", *map(repr, q.tolist()))
    data = json.loads(out)
    rep = distances(chain, q, Scene.from_yaml(SCENE))
    assert data["min_distance"] == rep.min_distance and tuple(data["closest"]) == rep.closest
    assert [d["distance"] for d in data["distances"]] == rep.values.tolist()
    assert code == (1 if rep.min_distance < 0 else 0)


def test_check_exit_status_and_text(capsys):
    ready = ["0", "-0.785", "0", "-2.356", "0", "1.571", "0.785"]
    code, out, _ = _run(capsys, "check", "--robot", "panda", "--scene", SCENE, "--q", *ready)
    assert code == 1 and "panda_link1 – table: -0.065 m" in out
    code, out, _ = _run(capsys, "check", "--robot", "panda", "--scene", SCENE, "--q", *ready,
                        "--ignore-world", "panda_link0", "panda_link1", "--margin", "0.02")
    assert code == 0 and "no pair closer than 0.02 m" in out
    urdf = ["--urdf", DATA / "panda_collision.urdf", "--base-link", "panda_link0",
            "--tip-link", "panda_link8", "--srdf", DATA / "panda.srdf"]
    code, out, _ = _run(capsys, "check", *urdf, "--q", *ready, "--no-self", "--scene", SCENE)
    assert code == 1 and "closer than 0 m" in out


def test_check_errors_are_one_line(capsys):
    for argv, text in (
            (["--robot", "paper7dof", "--q", *["0"] * 7], "has no collision geometry"),
            (["--robot", "panda", "--q", "0"], "--q needs 7 values for panda"),
            (["--robot", "panda", "--q", *["0"] * 7, "--srdf", SCENE], "--srdf goes with --urdf"),
            (["--robot", "panda", "--q", *["0"] * 7, "--scene", DATA / "panda.srdf"],
             "the top level must map kinds"),
            (["--urdf", DATA / "panda_arm.urdf", "--tip-link", "panda_link8", "--q",
              *["0"] * 7], "no <collision> elements")):
        code, out, err = _run(capsys, "check", *argv)
        assert code == 2 and out == "" and text in err and err.count("\n") == 1, err
