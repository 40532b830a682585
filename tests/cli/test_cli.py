import json

import numpy as np
import pytest

from eosma.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_robots(capsys):
    code, out, _ = run(capsys, "robots")
    assert code == 0 and "paper7dof" in out
    code, out, _ = run(capsys, "robots", "--json")
    rows = {row["name"]: row for row in json.loads(out)}
    assert {"paper7dof", "panda", "iiwa14"} <= set(rows)
    assert rows["paper7dof"]["dof"] == 7 and len(rows["panda"]["lower"]) == 7
    assert rows["panda"]["upper"][3] == pytest.approx(-0.0698)


def test_fk_json(capsys):
    code, out, _ = run(capsys, "fk", "--q", "45", "0", "45", "0", "45", "0", "0",
                       "--angle-unit", "deg", "--json")
    data = json.loads(out)
    assert code == 0
    np.testing.assert_allclose(data["position"], [-0.24748737, 1.00961941, 0.5], atol=1e-8)
    np.testing.assert_allclose(data["euler"], [90, -45, 0], atol=1e-9)
    assert np.array(data["matrix"]).shape == (4, 4)


def test_solve_json_pose_in_cm_and_deg(capsys):
    code, out, _ = run(capsys, "solve", "--target", "50", "-75", "75", "0", "0", "0",
                       "--length-unit", "cm", "--angle-unit", "deg", "--seed", "1", "--json")
    data = json.loads(out)
    assert code == 0 and data["success"] is True
    for key in ("q", "success", "position_error", "orientation_error", "rotation_error",
                "fitness", "nfev", "restarts", "time_s"):
        assert key in data
    assert len(data["q"]) == 7 and max(abs(v) for v in data["q"]) > 3.2  # degrees
    assert data["position_error"] < 1e-6


def test_solve_position_text_output(capsys):
    code, out, _ = run(capsys, "solve", "--target", "0.3", "-0.4", "0.6", "--seed", "2")
    assert code == 0 and out.startswith("success")


def test_solve_failure_exit_1_still_prints_best(capsys):
    code, out, _ = run(capsys, "solve", "--target", "2.5", "0", "0.5", "--seed", "0",
                       "--max-failures", "1", "--json")
    data = json.loads(out)
    assert code == 1 and data["success"] is False and "reach" in data["reason"]


@pytest.mark.parametrize(
    "argv",
    [
        ("solve", "--target", "1", "2"),
        ("solve", "--target", "nan", "0", "0"),
        ("solve", "--robot", "nope", "--target", "0.1", "0.2", "0.3"),
        ("solve", "--target", "50", "-75", "75"),  # cm read as m: far beyond reach
        ("solve", "--target", "0.5", "0", "0.5", "0", "90", "0"),  # degrees read as rad
        ("solve", "--target", "0.5", "0", "0.5", "--mode", "pose"),
        ("solve", "--target", "0.5", "0", "0.5", "--method", "NOPE"),
        ("fk", "--q", "1", "2"),
        ("fk", "--q", "0", "0", "0", "inf", "0", "0", "0"),
    ],
)
def test_bad_input_exit_2_one_line(capsys, argv):
    code, _out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and "error" in err and "Traceback" not in err


def test_usage_errors_exit_2_one_line(capsys):
    code, out, err = run(capsys, "fk", "--q")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("eosma fk: error: argument --q:")


def test_demo(capsys):
    code, out, _ = run(capsys, "demo")
    assert code == 0
    assert "paper" in out and "eosma" in out and "success" in out


def test_fk_prints_a_quaternion(capsys):
    code, out, _ = run(capsys, "fk", "--robot", "panda", "--q", "0", "0", "0", "-1.5", "0",
                       "1.5", "0.7", "--json")
    data = json.loads(out)
    assert code == 0
    from eosma.kinematics import quaternion_to_matrix

    np.testing.assert_allclose(quaternion_to_matrix(data["quaternion"]),
                               np.array(data["matrix"])[:3, :3], atol=1e-12)


def test_solve_with_quaternion_and_with_matrix_file(capsys, tmp_path):
    from eosma.kinematics import get_robot, matrix_to_quaternion

    arm = get_robot("iiwa14")
    T = arm.fk(arm.random_q(np.random.default_rng(3)))
    quat = [str(v) for v in matrix_to_quaternion(T)]
    pos = [str(v * 1000) for v in T[:3, 3]]
    code, out, _ = run(capsys, "solve", "--robot", "iiwa14", "--target", *pos, "--quat", *quat,
                       "--length-unit", "mm", "--seed", "4", "--json")
    data = json.loads(out)
    assert code == 0 and data["rotation_error"] < 1e-9 and data["position_error"] < 1e-9
    path = tmp_path / "pose.json"
    path.write_text(json.dumps({"matrix": T.tolist()}))
    code, out, _ = run(capsys, "solve", "--robot", "iiwa14", "--matrix-json", str(path),
                       "--json", "--seed", "5")
    data = json.loads(out)
    assert code == 0 and data["mode"] == "pose" and data["rotation_error"] < 1e-9


def test_solve_on_a_urdf_chain(capsys):
    code, out, _ = run(capsys, "solve", "--urdf", "tests/data/lbr_iiwa.urdf", "--target", "0.3",
                       "0.2", "0.6", "--seed", "1", "--json")
    assert code == 0 and json.loads(out)["position_error"] < 1e-9


@pytest.mark.parametrize("argv", [
    ("solve", "--target", "0.5", "0", "0.5", "--quat", "1", "1", "0", "0"),  # not unit
    ("solve", "--target", "0.5", "0", "0.5", "0", "0", "0", "--quat", "1", "0", "0", "0"),
    ("solve", "--matrix-json", "/nonexistent/pose.json"),
    ("solve",),
    ("solve", "--urdf", "tests/data/panda_arm.urdf", "--target", "0.4", "0.1", "0.5"),
    ("fk", "--urdf", "tests/data/missing.urdf", "--q", "0"),
])
def test_pose_input_errors_exit_2(capsys, argv):
    code, _out, err = run(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and "error" in err
