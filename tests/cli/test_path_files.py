"""eosma path --poses-file with quaternion rows (CSV with a header in either order, JSON
objects, .npy (M, 7) / (M, 8)), time stamps as dt, --relative poses, and clear errors."""

import json
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from eosma.kinematics import get_robot
from tests.cli.test_cli_batch_path import q_of, read_csv, run


@pytest.fixture(scope="module")
def curve():
    arm = get_robot("panda")
    rng = np.random.default_rng(29)
    mid, half = (arm.lower + arm.upper) / 2, (arm.upper - arm.lower) / 2
    t = np.linspace(0, 1, 40)[:, None]
    Q = mid + 0.3 * half * np.sin(2 * math.pi * t * rng.uniform(0.3, 1, 7)
                                  + rng.uniform(0, 6, 7))
    return arm, Q, arm.fk(Q)


def _rows(T):
    """x y z qx qy qz qw per pose."""
    return np.column_stack([T[:, :3, 3], Rotation.from_matrix(T[:, :3, :3]).as_quat()])


def _solved(arm, out, T):
    q = np.array([q_of(r, 7) for r in read_csv(out / "path.csv")])
    F = arm.fk(q)
    assert np.abs(F[:, :3, :] - T[:, :3, :]).max() < 1e-8
    return q


def test_quaternion_csv_in_both_orders_json_and_npy_give_one_path(capsys, tmp_path, curve):
    arm, Q, T = curve
    rows = _rows(T)
    t = 0.05 * np.arange(len(T))
    a = tmp_path / "a.csv"
    a.write_text("t,x,y,z,qx,qy,qz,qw\n" + "\n".join(
        ",".join(repr(float(v)) for v in (ti, *r)) for ti, r in zip(t, rows, strict=True)))
    b = tmp_path / "b.csv"
    b.write_text("x, y, z, qw, qx, qy, qz\n" + "\n".join(
        ", ".join(repr(float(v)) for v in (*r[:3], r[6], *r[3:6])) for r in rows))
    c = tmp_path / "c.json"
    c.write_text(json.dumps([dict(zip(("x", "y", "z", "qx", "qy", "qz", "qw"), map(float, r),
                                      strict=True)) for r in rows]))
    d = tmp_path / "d.npy"
    np.save(d, np.column_stack([t, rows]))
    paths = []
    for i, f in enumerate((a, b, c, d)):
        code, stdout, _ = run(capsys, "path", "--robot", "panda", "--poses-file", f, "--q0",
                              *Q[0], "--out", tmp_path / f"o{i}", "--seed", 1, "--json")
        data = json.loads(stdout)
        assert code == 0 and data["solved"] == len(T), data["discontinuities"][:2]
        assert data["dt"] == (pytest.approx(0.05) if f in (a, d) else None)
        paths.append(_solved(arm, tmp_path / f"o{i}", T))
    for q in paths[1:]:
        np.testing.assert_allclose(q, paths[0], atol=1e-9)
    assert "qd1_rad_per_s" in read_csv(tmp_path / "o0" / "path.csv")[0]


def test_relative_poses_start_at_the_tool_pose_of_q0(capsys, tmp_path, curve):
    arm, Q, T = curve
    rel = np.linalg.inv(T[0]) @ T  # the path relative to its first pose: rel[0] = I
    shift = np.eye(4)
    shift[:3, 3] = [0.1, -0.2, 0.3]
    f = tmp_path / "rel.npy"
    np.save(f, _rows(shift @ rel))  # any first pose: only the offsets from it count
    code, stdout, _ = run(capsys, "path", "--robot", "panda", "--poses-file", f, "--relative",
                          "--q0", *Q[0], "--out", tmp_path / "o", "--seed", 1, "--json")
    assert code == 0 and json.loads(stdout)["solved"] == len(T)
    _solved(arm, tmp_path / "o", T)
    code, _, err = run(capsys, "path", "--robot", "panda", "--poses-file", f, "--relative",
                       "--out", tmp_path / "o2")
    assert code == 2 and "--relative needs --q0" in err


@pytest.mark.parametrize("name, text, words", [
    ("q.csv", "x,y,z,qx,qy,qz,qw\n0.3,0,0.5,0,0,0,2\n", "row 0: quaternion"),
    ("t.csv", "t,x,y,z,qx,qy,qz,qw\n0,0.3,0,0.5,0,0,0,1\n1,0.3,0,0.5,0,0,0,1\n"
              "3,0.3,0,0.5,0,0,0,1\n", "not evenly spaced"),
    ("s.csv", "x;y;z;qx;qy;qz;qw\n0.3;0;0.5;0;0;0;1\n", "';'"),
    ("w.csv", "x,y,z,qx,qy,qz,qw\n0.3,0,0.5,0,0,1\n", "line 2: 6 cells, the header has 7"),
    ("u.csv", "x,y,z,qx,qy,qz,qw\n0_3,0,0.5,0,0,0,1\n", "'0_3' is not a number"),
    ("k.json", '[{"x": 0.3, "y": 0, "z": 0.5, "qx": 0, "qy": 0, "qz": 0}]', "row 0: no qw"),
])
def test_bad_pose_files_say_what_is_wrong(capsys, tmp_path, name, text, words):
    f = tmp_path / name
    f.write_text(text)
    code, _, err = run(capsys, "path", "--robot", "panda", "--poses-file", f, "--out",
                       tmp_path / "o")
    assert code == 2 and words in err and "--poses-file" in err
