"""``eosma solve`` with goals (--axis, --position-box, --orientation-cone, --look-at,
--maximize, --posture, --goals FILE), end to end on random reachable targets of the Panda: each
printed q is checked by the arm's own forward kinematics, and each bad input by its one-line
error and exit status 2."""

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from eosma import goals, solve_ik
from eosma.kinematics import Pose, get_robot, matrix_to_quaternion
from tests.cli.harness import check_contract, run_cli

ARM = get_robot("panda")
TOL = 1e-9  # the constraints' tolerance
SLACK = 1e-12  # our FK beside the solver's own, and degrees printed and read back


def nums(values) -> list[str]:
    return [repr(float(v)) for v in np.ravel(values)]


def reachable(seed: int):
    """A random joint vector of the Panda, its pose and a random generator for the rest."""
    rng = np.random.default_rng(seed)
    q = ARM.random_q(rng)
    return rng, q, ARM.fk(q)


def unit(rng) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def tilted(d: np.ndarray, angle: float, rng) -> np.ndarray:
    """``d`` turned by ``angle`` about a random axis normal to it."""
    normal = np.cross(d, unit(rng))
    return Rotation.from_rotvec(normal / np.linalg.norm(normal) * angle).apply(d)


def angle(a, b) -> float:
    return math.atan2(np.linalg.norm(np.cross(a, b)), float(np.dot(a, b)))


def solve(capsys, *argv):
    """``eosma solve --robot panda ARGV --json``: the run, its JSON and the printed q's pose."""
    run = run_cli(capsys, ["solve", "--robot", "panda", *argv, "--json"])
    check_contract(run)
    assert run.code == 0, run
    data = json.loads(run.out)
    q = np.asarray(data["q"])
    q = np.deg2rad(q) if data["angle_unit"] == "deg" else q
    assert data["success"] is True and data["mode"] == "goals", run
    assert all(g["holds"] for g in data["goals"] if g["role"] == "constraint"), run
    assert np.all((q >= ARM.lower - SLACK) & (q <= ARM.upper + SLACK)), run  # deg: ±1 ulp
    return data, q, ARM.fk(q)


def labels(data) -> list[str]:
    return [g["goal"] for g in data["goals"]]


def rotation_angle(Ra, Rb) -> float:
    return float(Rotation.from_matrix(Ra.T @ Rb).magnitude())


# ----------------------------------------------------------------- constraints
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_axis_with_a_position_target_holds_both_and_frees_the_roll(capsys, seed):
    rng, _, T = reachable(seed)
    a = unit(rng)  # any tool axis
    d = T[:3, :3] @ a
    data, _, T_out = solve(capsys, "--target", *nums(T[:3, 3]), "--axis", *nums(a), *nums(d),
                           "--seed", str(seed))
    assert labels(data) == ["Position", "Axis"]  # a position target stays a position
    assert np.linalg.norm(T_out[:3, 3] - T[:3, 3]) <= TOL + SLACK
    assert angle(T_out[:3, :3] @ a, d) <= TOL + SLACK


@pytest.mark.parametrize("seed", [3, 4])
def test_axis_cone_is_in_the_angle_unit(capsys, seed):
    rng, _, T = reachable(seed)
    a = unit(rng)
    cone = rng.uniform(1, 4)  # degrees; read as radians it would allow almost anything
    d = tilted(T[:3, :3] @ a, 0.5 * np.deg2rad(cone), rng)
    data, _, T_out = solve(capsys, "--target", *nums(T[:3, 3]), "--axis", *nums(a), *nums(d),
                           "--axis-cone", repr(cone), "--angle-unit", "deg", "--seed", "1")
    assert labels(data) == ["Position", "Axis"]
    assert np.linalg.norm(T_out[:3, 3] - T[:3, 3]) <= TOL + SLACK
    assert angle(T_out[:3, :3] @ a, d) <= np.deg2rad(cone) + TOL + SLACK


@pytest.mark.parametrize("frame, seed", [("world", 5), ("tool", 6), ("world", 7)])
def test_position_box_holds_the_orientation_and_the_box_in_its_frame(capsys, frame, seed):
    rng, _, T = reachable(seed)
    R = T[:3, :3]
    box = rng.uniform(0.002, 0.03, 3) * rng.permutation([1.0, 0.1, 0.02])  # m, anisotropic
    offset = rng.uniform(-0.9, 0.9, 3) * box  # the arm's pose lies inside the box
    target = T[:3, 3] + (R @ offset if frame == "tool" else offset)
    data, _, T_out = solve(capsys, "--target", *nums(target * 100),
                           "--quat", *nums(matrix_to_quaternion(T)),
                           "--position-box", *nums(box * 100), "--length-unit", "cm",
                           "--box-frame", frame, "--seed", str(seed))
    assert labels(data) == ["Position", "Orientation"]  # not an exact Pose any more
    d = target - T_out[:3, 3]
    d = T_out[:3, :3].T @ d if frame == "tool" else d
    assert np.all(np.abs(d) <= box + TOL + SLACK), (d, box)
    assert rotation_angle(R, T_out[:3, :3]) <= TOL + SLACK


@pytest.mark.parametrize("seed", [8, 9])
def test_orientation_cone_holds_the_position_and_the_rotation_within_the_cone(capsys, seed):
    rng, _, T = reachable(seed)
    cone = rng.uniform(1, 8)  # degrees
    R_target = T[:3, :3] @ Rotation.from_rotvec(unit(rng) * 0.6 * np.deg2rad(cone)).as_matrix()
    data, _, T_out = solve(capsys, "--target", *nums(T[:3, 3]),
                           "--quat", *nums(matrix_to_quaternion(R_target)),
                           "--orientation-cone", repr(cone), "--angle-unit", "deg",
                           "--seed", str(seed))
    assert labels(data) == ["Position", "Orientation"]
    assert np.linalg.norm(T_out[:3, 3] - T[:3, 3]) <= TOL + SLACK
    assert rotation_angle(R_target, T_out[:3, :3]) <= np.deg2rad(cone) + TOL + SLACK


@pytest.mark.parametrize("seed, axis, with_target", [(10, False, True), (11, True, True),
                                                     (12, True, False)])
def test_look_at_points_the_tool_axis_at_the_point(capsys, seed, axis, with_target):
    rng, _, T = reachable(seed)
    a = unit(rng) if axis else np.array([0.0, 0.0, 1.0])
    point = T[:3, 3] + T[:3, :3] @ a * rng.uniform(0.2, 1.0)  # m
    argv = ["--look-at", *nums(point * 1000), "--length-unit", "mm", "--seed", str(seed)]
    argv += ["--look-axis", *nums(a)] if axis else []
    argv += ["--target", *nums(T[:3, 3] * 1000)] if with_target else []
    data, _, T_out = solve(capsys, *argv)
    assert labels(data) == (["Position"] if with_target else []) + ["LookAt"]
    assert angle(T_out[:3, :3] @ a, point - T_out[:3, 3]) <= TOL + SLACK
    if with_target:
        assert np.linalg.norm(T_out[:3, 3] - T[:3, 3]) <= TOL + SLACK


# ----------------------------------------------------------------- costs
def jacobian(q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """The tip's 6×n geometric Jacobian by central differences of the FK."""
    J = np.zeros((6, ARM.dof))
    for j in range(ARM.dof):
        step = np.zeros(ARM.dof)
        step[j] = h
        Tp, Tm = ARM.fk(q + step), ARM.fk(q - step)
        J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ ARM.fk(q)[:3, :3].T
        J[3:, j] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


def manipulability(q) -> float:
    J = jacobian(q)
    return math.sqrt(np.linalg.det(J @ J.T))


def margin(q) -> float:
    span = ARM.upper - ARM.lower
    return float(np.min(np.minimum(q - ARM.lower, ARM.upper - q) / span))


MEASURES = {"Manipulability": manipulability, "LimitMargin": margin}


@pytest.mark.parametrize("seed, maximize, names", [
    (13, ["--maximize", "manipulability"], ["Manipulability"]),
    (14, ["--maximize", "margin"], ["LimitMargin"]),
    (15, ["--maximize", "manipulability", "--maximize", "margin"],
     ["Manipulability", "LimitMargin"]),
    (23, ["--maximize", "margin", "manipulability"], ["LimitMargin", "Manipulability"])])
def test_maximize_keeps_the_pose_and_reports_its_measures(capsys, seed, maximize, names):
    _, q0, T = reachable(seed)
    quat = matrix_to_quaternion(T)
    data, q, T_out = solve(capsys, "--target", *nums(T[:3, 3]), "--quat", *nums(quat),
                           *maximize, "--seed", str(seed))
    assert labels(data) == ["Pose", *names]
    assert np.linalg.norm(T_out[:3, 3] - T[:3, 3]) <= TOL + SLACK
    assert rotation_angle(T[:3, :3], T_out[:3, :3]) <= TOL + SLACK
    for g in data["goals"][1:]:
        measure = MEASURES[g["goal"]]
        assert g["role"] == "cost" and g["sense"] == "max" and g["holds"] is None
        assert g["value"] == pytest.approx(measure(q), rel=1e-6, abs=1e-12)
        assert g["value"] >= measure(q0) - 1e-9  # no worse than the arm's own joints
    # the goals the library gets from the same pose and seed: the same answer
    kinds = {"Manipulability": goals.Manipulability(), "LimitMargin": goals.LimitMargin()}
    res = solve_ik(ARM, goals=[goals.Pose(Pose.from_quaternion(T[:3, 3], quat).matrix()),
                               *(kinds[n] for n in names)], seed=seed)
    assert res.q.tolist() == data["q"]


@pytest.mark.parametrize("seed, option", [(16, "--posture"), (17, "--posture"),
                                          (24, "--q-ref"), (25, "--q-ref")])
def test_posture_and_q_ref_are_costs_in_the_angle_unit(capsys, seed, option):
    rng, q0, T = reachable(seed)
    near = np.clip(q0 + rng.normal(scale=0.05, size=ARM.dof), ARM.lower, ARM.upper)  # rad
    data, q, T_out = solve(capsys, "--target", *nums(T[:3, 3]), "--axis", "0", "0", "1",
                           *nums(T[:3, 2]), option, *nums(np.rad2deg(near)),
                           "--angle-unit", "deg", "--seed", str(seed))
    cost_name = "Posture" if option == "--posture" else "Displacement"
    assert labels(data) == ["Position", "Axis", cost_name]
    assert np.linalg.norm(T_out[:3, 3] - T[:3, 3]) <= TOL + SLACK
    assert angle(T_out[:3, 2], T[:3, 2]) <= TOL + SLACK
    cost = data["goals"][2]
    assert cost["sense"] == "min" and cost["unit"] == "rad²"
    assert cost["value"] == pytest.approx(float(np.sum((q - near) ** 2)), rel=1e-9)
    assert cost["value"] <= float(np.sum((q0 - near) ** 2)) + 1e-12  # q0 reaches the goals


def test_table_output_has_one_line_per_goal(capsys):
    _, _, T = reachable(18)
    run = run_cli(capsys, ["solve", "--robot", "panda", "--target", *nums(T[:3, 3]),
                           "--axis", "0", "0", "1", *nums(T[:3, 2]),
                           "--maximize", "manipulability", "--seed", "3"])
    check_contract(run)
    assert run.code == 0 and run.out.startswith("success"), run
    lines = [s for s in run.out.splitlines() if s.startswith("goal ")]
    assert len(lines) == 3, run
    assert re.fullmatch(r"goal Position +constraint +error \S+ m +holds", lines[0]), lines
    assert re.fullmatch(r"goal Axis +constraint +error \S+ rad +holds", lines[1]), lines
    value = re.fullmatch(r"goal Manipulability +cost \(max\) +(\S+) m·rad", lines[2])
    q = np.array([float(v) for v in next(s for s in run.out.splitlines()
                                         if s.startswith("q (rad)")).split(":")[1].split()])
    assert value and float(value.group(1)) == pytest.approx(manipulability(q), rel=1e-4)


# ----------------------------------------------------------------- --goals FILE
def toml_text(entries: list[dict]) -> str:
    return "".join("[[goals]]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in e.items())
                   + "\n" for e in entries)


@pytest.mark.parametrize("seed", [19, 20])
def test_goals_file_in_toml_and_json_gives_the_same_answer(capsys, tmp_path, seed):
    rng, _, T = reachable(seed)
    a = unit(rng)
    cone = float(rng.uniform(0.02, 0.1))  # rad, in the file whatever --angle-unit says
    d = tilted(T[:3, :3] @ a, 0.5 * cone, rng)
    entries = [{"kind": "Position", "p": T[:3, 3].tolist()},
               {"kind": "Axis", "local_axis": a.tolist(), "direction": d.tolist(),
                "cone": cone},
               {"kind": "Manipulability", "weight": 2}]
    (tmp_path / "g.toml").write_text(toml_text(entries))
    (tmp_path / "g.json").write_text(json.dumps(entries))
    answers = []
    for name in ("g.toml", "g.json"):
        data, _, T_out = solve(capsys, "--goals", str(tmp_path / name), "--length-unit", "cm",
                               "--angle-unit", "deg", "--seed", str(seed))
        assert labels(data) == ["Position", "Axis", "Manipulability"]
        assert np.linalg.norm(T_out[:3, 3] - T[:3, 3]) <= TOL + SLACK  # m: not read as cm
        assert angle(T_out[:3, :3] @ a, d) <= cone + TOL + SLACK
        answers.append(data["q"])
    assert answers[0] == answers[1]


@pytest.mark.parametrize("seed, suffix", [(21, ".toml"), (22, ".json")])
def test_goals_file_takes_every_constraint_kind(capsys, tmp_path, seed, suffix):
    rng, q0, T = reachable(seed)
    box = rng.uniform(0.001, 0.01, 3)
    point = T[:3, 3] + T[:3, :3] @ np.array([0.0, 0.0, 0.5])
    cases = [
        ([{"kind": "Pose", "T": T.tolist()}, {"kind": "LimitMargin"}], ["Pose", "LimitMargin"]),
        ([{"kind": "Position", "p": T[:3, 3].tolist(), "box": box.tolist(), "frame": "tool"},
          {"kind": "Orientation", "R": T[:3, :3].tolist(), "cone": 0.05},
          {"kind": "Displacement", "q_from": q0.tolist()}],
         ["Position", "Orientation", "Displacement"]),
        ([{"kind": "lookat", "point": point.tolist()},  # kinds in any case
          {"kind": "Posture", "q": q0.tolist(), "weights": [1.0] * ARM.dof}],
         ["LookAt", "Posture"]),
    ]
    for k, (entries, names) in enumerate(cases):
        path = tmp_path / f"g{k}{suffix}"
        path.write_text(toml_text(entries) if suffix == ".toml" else json.dumps(entries))
        data, q, T_out = solve(capsys, "--goals", str(path), "--seed", str(seed))
        assert labels(data) == names
        R_out, p_out = T_out[:3, :3], T_out[:3, 3]
        if k == 0:
            assert np.linalg.norm(p_out - T[:3, 3]) <= TOL + SLACK
            assert rotation_angle(T[:3, :3], R_out) <= TOL + SLACK
        elif k == 1:
            assert np.all(np.abs(R_out.T @ (T[:3, 3] - p_out)) <= box + TOL + SLACK)
            assert rotation_angle(T[:3, :3], R_out) <= 0.05 + TOL + SLACK
            assert data["goals"][2]["value"] == pytest.approx(np.sum((q - q0) ** 2), rel=1e-9)
        else:
            assert angle(R_out[:, 2], point - p_out) <= TOL + SLACK
            assert data["goals"][1]["value"] == pytest.approx(np.sum((q - q0) ** 2), rel=1e-9)


def test_the_guide_goals_file_runs(capsys, tmp_path):
    """The goals file of docs/guide/goals.md (it was the README's), through --goals."""
    page = (Path(__file__).resolve().parents[2] / "docs" / "guide" / "goals.md").read_text(
        encoding="utf-8")
    section = page[page.index("## At the command line"):]
    text = re.search(r"^```toml\n(.*?)^```", section, re.S | re.M).group(1)
    (tmp_path / "goals.toml").write_text(text)
    data, _, T_out = solve(capsys, "--target", "0.5", "0", "0.3", "--goals",
                           str(tmp_path / "goals.toml"), "--seed", "4")
    assert labels(data) == ["Position", "Axis", "Manipulability"]
    assert np.linalg.norm(T_out[:3, 3] - [0.5, 0, 0.3]) <= TOL + SLACK
    assert angle(T_out[:3, 2], [0, 0, -1]) <= 0.1 + TOL + SLACK


# ----------------------------------------------------------------- bad input
def refused(capsys, *argv) -> str:
    run = run_cli(capsys, ["solve", "--robot", "panda", *argv])
    check_contract(run)
    assert run.code == 2, run
    return run.err


GOAL_FILES = {
    "kind.json": ('[{"kind": "Cone"}]', ["unknown kind 'Cone'", "Pose, Position, Orientation"]),
    "key.toml": ('[[goals]]\nkind = "Axis"\naxis = [0, 0, 1]\ndirection = [0, 0, -1]\n',
                 ["goal 1 (Axis): unknown key 'axis'", "local_axis, direction, cone, weight"]),
    "missing.json": ('[{"kind": "Axis", "local_axis": [0, 0, 1]}]', ["needs direction"]),
    "nokind.json": ('[{"point": [1, 0, 0]}]', ["has no kind", "LookAt"]),
    "bad.toml": ('[[goals]]\nkind = \n', ["is not TOML"]),
    "bad.json": ('[{"kind": "Axis",}]', ["is not JSON"]),
    "object.json": ('{"kind": "Axis"}', ["must hold a list of goal objects"]),
    "number.json": ("[1]", ["goal 1 is 1, not a table"]),
    "empty.json": ("[]", ["holds no goals"]),
    "top.toml": ('[[goal]]\nkind = "Manipulability"\n', ["unknown key 'goal' at the top"]),
    "zero.toml": ('[[goals]]\nkind = "Axis"\nlocal_axis = [0, 0, 0]\ndirection = [0, 0, 1]\n',
                  ["(Axis): Axis local_axis must be a non-zero direction"]),
    "word.json": ('[{"kind": "Manipulability"}, {"kind": "Orientation", '
                  '"R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "cone": "wide"}]',
                  ["goal 2 (Orientation)", "real number"]),
    "joints.toml": ('[[goals]]\nkind = "Posture"\nq = [0, 0, 0]\n', ["7 joint angles"]),
    "far.json": ('[{"kind": "Position", "p": [400, 0, 500]}]', ["far beyond the reach", "in m"]),
    "goals.yaml": ("- kind: Axis\n", ["give a .toml or .json file"]),
    "none.toml": (None, ["cannot read --goals"]),  # no such file
}


@pytest.mark.parametrize("name", list(GOAL_FILES))
def test_a_bad_goals_file_gets_one_error_naming_it(capsys, tmp_path, name):
    text, phrases = GOAL_FILES[name]
    path = tmp_path / name
    if text is not None:
        path.write_text(text)
    err = refused(capsys, "--goals", str(path))
    assert f"--goals {path}" in err, err
    for phrase in phrases:
        assert phrase in err, err


P = ["--target", "0.4", "0.1", "0.5"]
Q = ["--quat", "0", "1", "0", "0"]
AXIS = ["--axis", "0", "0", "1", "0", "0", "-1"]


@pytest.mark.parametrize("argv, phrase", [
    ([*P, *AXIS, "--method", "EOSMA"], "--axis goes with --method EOSMA-LM"),
    ([*P, "--maximize", "margin", "--method", "MOEOSMA"], "not --method MOEOSMA"),
    ([*AXIS, "--targets-file", "t.csv"], "--axis goes with one target, not --targets-file"),
    ([*P, *AXIS, "--metric", "euler"], "drop --metric euler"),
    ([*P, "--axis-cone", "0.1"], "--axis-cone goes with --axis"),
    ([*P, "--look-axis", "1", "0", "0"], "--look-axis goes with --look-at"),
    ([*P, *Q, "--box-frame", "tool"], "--box-frame goes with --position-box"),
    ([*P, "--orientation-cone", "0.1"], "--orientation-cone needs a target orientation"),
    ([*P, *Q, "--orientation-cone", "0.1", "--mode", "position"], "needs a target orientation"),
    (["--position-box", "0.01", "0.01", "0.01"], "--position-box loosens the target"),
    ([*P, *Q, "--orientation-cone", "4"], "at most 180° (π rad), got 4 rad; did you mean"),
    ([*P, *AXIS, "--axis-cone", "200", "--angle-unit", "deg"], "got 200 deg"),
    ([*P, "--axis", "0", "0", "0", "0", "0", "1"], "tool axis AX AY AZ must be a direction"),
    ([*P, "--look-at", "1", "0", "0", "--look-axis", "0", "0", "0"], "--look-axis must be a"),
    ([*P, "--posture", "0", "0"], "--posture needs 7 values for panda"),
    ([*P, "--posture", "0", "0", "0", "-90", "0", "90", "45"], "did you mean --angle-unit deg"),
    (["--target", "0.4", "0.1", "0.5", "0", "0", "0", *AXIS], "name four rotations"),
    (["--maximize", "manipulability"], "goals need a constraint to reach"),
    ([*AXIS, "--mode", "pose"], "--mode goes with a target"),
    ([*P, "--mode", "pose", *AXIS], "--mode pose needs an orientation"),
    ([*P, "--maximize", "speed"], "invalid choice: 'speed'"),
    ([*P, *Q, "--position-box", "1", "1", "1", "--box-frame", "base"], "invalid choice"),
    ([*P, *Q, "--position-box", "-1", "0", "0"], "--position-box: must be"),
    ([*P, "--look-at", "1", "0"], "expected 3 arguments"),
    ([*P, "--quat", "0", "1", "0"], "expected 4 arguments"),
])
def test_bad_goal_options_get_one_error(capsys, argv, phrase):
    err = refused(capsys, *argv)
    assert phrase in err, err


def test_help_lists_the_goal_options_with_examples(capsys):
    run = run_cli(capsys, ["solve", "--help"])
    assert run.code == 0
    for opt in ("--axis AX AY AZ DX DY DZ", "--axis-cone", "--position-box", "--box-frame",
                "--orientation-cone", "--look-at", "--look-axis", "--maximize", "--posture",
                "--goals FILE", "lengths in m and angles in"):
        assert opt in run.out, opt
    examples = run.out[run.out.index("examples:"):]
    assert "--axis 0 0 1 0 0 -1 --maximize manipulability" in examples
    assert "--goals goals.toml" in examples
