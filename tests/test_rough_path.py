"""The newcomer's rough path of issue 29 (a fresh clone tried as a new user would), one test per
fix: the command line's unit checks and hints, an unreachable target answered at once, the
batch's compile notice and clean rate, fk's rounded display and --help, the demo's words, the
Python API's messages, the URDF chain said, and the target files' per-row faults."""

from __future__ import annotations

import json
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import eosma
from eosma import Pose
from eosma.cli import main
from eosma.cli.parser import build_parser

ROOT = Path(__file__).resolve().parents[1]
IIWA = ROOT / "tests" / "data" / "lbr_iiwa.urdf"


def run(capsys, *argv) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


# ----------------------------------------------------------------- command line: units
def test_rpy_and_euler_in_degrees_without_the_unit_are_refused(capsys):
    """``--rpy 180 0 90`` was read as radians and "succeeded"; more than a full turn in rad is
    degrees given as radians, as for joints and Eq. 26 angles."""
    for option in (["--rpy", 180, 0, 90], ["--euler", "ZYX", 90, 0, 180]):
        code, out, err = run(capsys, "solve", "--robot", "panda", "--target", 0.4, 0.1, 0.5,
                             *option)
        assert code == 2 and out == ""
        assert "more than a full turn; did you mean --angle-unit deg?" in err
    code, out, _ = run(capsys, "solve", "--robot", "panda", "--target", 0.4, 0.1, 0.5, "--rpy",
                       180, 0, 90, "--angle-unit", "deg", "--json")
    assert code == 0 and json.loads(out)["success"]
    code, _, _ = run(capsys, "fk", "--robot", "panda", "--q", 0, 0, 0, -2, 0, 2, 0.8)
    assert code == 0  # joints in rad within their limits: no refusal


def test_the_hint_never_suggests_the_unit_given(capsys):
    code, _, err = run(capsys, "solve", "--target", 0.5, -0.75, 0.75, 100, 0, 0,
                       "--angle-unit", "deg")
    assert code == 2 and "100° is outside Eq. 26's range" in err
    assert "did you mean --angle-unit deg" not in err and "--rpy" in err
    code, _, err = run(capsys, "solve", "--target", 0.5, -0.75, 0.75, 100, 0, 0)
    assert code == 2 and "did you mean --angle-unit deg" in err
    code, _, err = run(capsys, "fk", "--q", 900, 0, 0, 0, 0, 0, 0, "--angle-unit", "deg")
    assert code == 2 and "full turn" in err and "did you mean --angle-unit deg" not in err


def test_numbers_with_underscores_are_refused(capsys, tmp_path):
    """Python's float() reads ``0_3`` as 3.0; at the command line and in CSV files it is a
    typo."""
    code, _, err = run(capsys, "solve", "--target", "0_3", 0.1, 0.5)
    assert code == 2 and "'0_3'" in err
    rows = tmp_path / "t.csv"
    rows.write_text("0.4,0.1,0.5\n0_3,0.1,0.5\n")
    code, _, err = run(capsys, "solve", "--robot", "panda", "--targets-file", rows)
    assert code == 2 and "line 2" in err and "'0_3'" in err


# ----------------------------------------------------------------- out of reach, at once
def test_an_unreachable_target_is_answered_at_once(capsys):
    """``eosma solve --target 5 5 5`` ran 79 attempts (1–16 s) and ``max_failures=10**6``
    about 5 minutes before saying what was known from the start."""
    t0 = time.perf_counter()
    res = eosma.solve_ik("panda", [5.0, 5.0, 5.0], max_failures=10**6, seed=0)
    assert time.perf_counter() - t0 < 5
    assert not res.success and res.restarts <= 1
    assert "8.660 m from the base, beyond the arm's reach of at most 1.321 m" in res.reason
    code, out, _ = run(capsys, "solve", "--target", 5, 5, 5, "--json")
    data = json.loads(out)
    assert code == 1 and "beyond the arm's reach" in data["reason"] and data["restarts"] <= 1


def test_the_whole_search_beyond_reach_is_still_there_for_warmup():
    """eosma.warmup compiles the EOSMA phase on targets beyond reach (the one sure way to run
    it), so it turns the answer at once off for its solves, and back on after."""
    from eosma.ik import target

    with target.searching_beyond_reach():
        assert not target.REACH_FIRST
        searched = eosma.solve_ik("panda", [2.5, 0.0, 0.5], seed=0, max_failures=3)
    assert target.REACH_FIRST
    at_once = eosma.solve_ik("panda", [2.5, 0.0, 0.5], seed=0, max_failures=3)
    assert searched.restarts == 3 and at_once.restarts == 1
    assert "beyond the arm's reach" in searched.reason and "beyond" in at_once.reason


def test_an_unreachable_row_of_a_batch_is_refused_alone():
    arm = eosma.get_robot("panda")
    P = arm.fk(arm.random_q(np.random.default_rng(0), 4))[:, :3, 3]
    P[2] = [2.5, 0.0, 0.5]
    res = eosma.solve_ik_batch(arm, P, seed=0)
    assert res.success.tolist() == [True, True, False, True]
    assert np.isnan(res.q[2]).all() and res.attempts[2] == 0
    assert "2.550 m from the base, beyond the arm's reach" in res.reason[2]


# ----------------------------------------------------------------- batches: compile, rate
def test_a_cold_batch_compiles_first_and_reports_its_rate_alone(capsys, tmp_path, monkeypatch):
    """The compile runs on two rows first (a notice on a terminal), so the reported time and
    rate are the solving's; with the solver cached there is no compile step."""
    import eosma.precompile

    rows = tmp_path / "t.csv"
    arm = eosma.get_robot("panda")
    np.savetxt(rows, arm.fk(arm.random_q(np.random.default_rng(0), 6))[:, :3, 3], delimiter=",")
    calls = []
    real_batch = eosma.ik.solve_ik_batch

    def counted(chain, targets, **kw):
        calls.append(len(targets))
        return real_batch(chain, targets, **kw)

    monkeypatch.setattr(eosma.ik, "solve_ik_batch", counted)
    monkeypatch.setattr(eosma.precompile, "cached", lambda name: False)  # a cold cache
    code, out, _ = run(capsys, "solve", "--robot", "panda", "--targets-file", rows, "--json")
    data = json.loads(out)
    assert code == 0 and calls == [2, 6] and data["compile_s"] > 0 and data["solved"] == 6
    monkeypatch.setattr(eosma.precompile, "cached", lambda name: True)
    code, out, _ = run(capsys, "solve", "--robot", "panda", "--targets-file", rows)
    assert code == 0 and calls == [2, 6, 6] and "to compile" not in out


def test_the_cache_probe_knows_a_compiled_kernel():
    from eosma.precompile import cached

    eosma.solve_ik_batch("panda", np.array([[0.4, 0.1, 0.5], [0.4, 0.0, 0.5]]), seed=0)
    assert cached("_solver.solve_many_parallel")
    assert not cached("_solver.no_such_kernel")


# ----------------------------------------------------------------- output
def test_fk_rounds_what_it_shows_and_json_stays_exact(capsys):
    code, out, _ = run(capsys, "fk", "--q", 0, 0, 0, 0, 0, 0, 0)
    assert code == 0 and "e-1" not in out.split("this pose back")[0] and " -0 " not in out
    assert "-0.000000000" not in out
    code, out, _ = run(capsys, "fk", "--q", 0, 0, 0, 0, 0, 0, 0, "--json")
    data = json.loads(out)
    T = eosma.get_robot("paper7dof").fk(np.zeros(7))
    assert data["matrix"] == T.tolist()  # exact, noise and all


def test_fk_help_names_every_json_key(capsys):
    _, out, _ = run(capsys, "fk", "--q", 0, 0, 0, 0, 0, 0, 0, "--json")
    keys = json.loads(out).keys()
    fk = build_parser()._subparsers._group_actions[0].choices["fk"]
    help_text = " ".join(fk.format_help().split())
    for key in keys:
        assert key in help_text, f"fk --help does not name {key}"


def test_the_demo_explains_its_columns_and_notes_a_compile_only_when_cold(capsys,
                                                                           monkeypatch):
    import eosma.precompile

    monkeypatch.setenv("EOSMA_PRECOMPILE", "0")
    code, out, _ = run(capsys, "demo")
    assert code == 0 and "dist. (°): ‖θ − θ1‖" in out and "joint-change penalty" in out
    assert "compiling the paper's EOSMA" not in out  # the kernel is cached by now
    monkeypatch.setattr(eosma.precompile, "cached", lambda name: False)
    code, out, _ = run(capsys, "demo")
    assert code == 0 and "compiling the paper's EOSMA" in out


# ----------------------------------------------------------------- the Python API's words
def test_a_ragged_target_list_names_its_argument():
    arm = eosma.get_robot("panda")
    with pytest.raises(ValueError, match=r"^targets is ragged"):
        eosma.solve_ik_batch(arm, [[0.4, 0.1, 0.5], [0.4, 0.1]])
    with pytest.raises(ValueError, match=r"^poses is ragged"):
        eosma.solve_path(arm, [[0.4, 0.1, 0.5], [0.4, 0.1]], q0=np.zeros(7))


def test_solve_path_says_poses():
    arm = eosma.get_robot("panda")
    with pytest.raises(ValueError, match=r"^solve_path needs poses"):
        eosma.solve_path(arm, None, q0=np.zeros(7))
    with pytest.raises(ValueError, match=r"^poses is empty"):
        eosma.solve_path(arm, np.zeros((0, 3)), q0=np.zeros(7))
    with pytest.raises(ValueError, match=r"^poses row 1: Eq. 26"):
        eosma.solve_path(arm, [[0.4, 0.1, 0.5, 0, 0, 0], [0.4, 0.1, 0.5, 3, 0, 0]],
                         q0=np.zeros(7))
    with pytest.raises(ValueError, match=r"^solve_ik_batch needs targets"):
        eosma.solve_ik_batch(arm)


def test_on_progress_is_checked_before_any_work():
    calls = []
    with pytest.raises(TypeError, match="on_progress must be a function"):
        eosma.solve_ik_batch("panda", np.array([[0.4, 0.1, 0.5]]), on_progress=5)
    eosma.solve_ik_batch("panda", np.array([[0.4, 0.1, 0.5]]), seed=0,
                         on_progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 1)]


def test_a_multi_objective_method_is_named_as_one():
    with pytest.raises(ValueError, match=r"MOEOSMA-LM is multi-objective; use .*pareto_ik"):
        eosma.ik.get_ik_method("MOEOSMA-LM")


def test_from_euler_checks_its_sequence():
    with pytest.raises(TypeError, match="Euler sequence must be three axes"):
        Pose.from_euler([0, 0, 0], None, [1, 2, 3])
    with pytest.raises(ValueError, match="Euler sequence must be three axes"):
        Pose.from_euler([0, 0, 0], "xy", [1, 2, 3])
    assert Pose.from_euler([0, 0, 0], "xyz", [0, 0, 0]).has_rotation


def test_an_inf_eq26_angle_fails_its_row_like_nan():
    rows = np.array([[0.5, -0.75, 0.75, 0, 0, 0], [0.5, -0.75, 0.75, np.inf, 0, 0],
                     [0.5, -0.75, 0.75, np.nan, 0, 0]])
    res = eosma.solve_ik_batch("paper7dof", rows, seed=0)
    assert res.success.tolist() == [True, False, False]
    assert res.reason[1] == res.reason[2] == "the target contains NaN or inf"
    with pytest.raises(ValueError, match=r"row 1: Eq. 26"):  # a finite wild angle: a unit slip
        eosma.solve_ik_batch("paper7dof", np.where(np.isinf(rows), 3.0, rows))


# ----------------------------------------------------------------- target files
def test_target_files_fault_per_row_and_say_what_is_wrong(capsys, tmp_path):
    semi = tmp_path / "semi.csv"
    semi.write_text("0.4;0.1;0.5\n")
    code, _, err = run(capsys, "solve", "--robot", "panda", "--targets-file", semi)
    assert code == 2 and "separated by ';'" in err and "commas or spaces" in err
    inf = tmp_path / "inf.csv"
    inf.write_text("0.4,0.1,0.5\n0.3,inf,0.4\n0.4,0.0,0.5\n")
    code, out, _ = run(capsys, "solve", "--robot", "panda", "--targets-file", inf, "--json")
    rows = json.loads(out)["rows"]
    assert code == 1 and [r["success"] for r in rows] == [True, False, True]
    assert "NaN or inf" in rows[1]["reason"]
    np.save(tmp_path / "full.npy", np.zeros((1000, 3)))
    (tmp_path / "cut.npy").write_bytes((tmp_path / "full.npy").read_bytes()[:500])
    code, _, err = run(capsys, "solve", "--robot", "panda", "--targets-file",
                       tmp_path / "cut.npy")
    assert code == 2 and "header claims more rows than the file holds" in err


# ----------------------------------------------------------------- URDF
def _with_gripper(tmp_path: Path) -> Path:
    """The iiwa's URDF with a revolute gripper joint after its flange, as a Z1's has."""
    text = IIWA.read_text(encoding="utf-8").replace("</robot>", """
  <joint name="jointGripper" type="revolute">
    <parent link="lbr_iiwa_link_7"/><child link="gripperMover"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="0" effort="1" velocity="1"/>
  </joint>
  <link name="gripperMover"/>
</robot>""")
    path = tmp_path / "arm_gripper.urdf"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_urdf_chain_chosen_is_said_with_why(tmp_path, capsys):
    chain = eosma.load_urdf(IIWA)
    assert chain.description.endswith("7 joints (tip_link not given: the end of the only "
                                      "branch)")
    urdf = _with_gripper(tmp_path)
    with pytest.warns(UserWarning, match="'jointGripper', which looks like a gripper's.*"
                                         "tip_link='lbr_iiwa_link_7'"):
        chain = eosma.load_urdf(urdf)
    assert chain.dof == 8
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert eosma.load_urdf(urdf, tip_link="lbr_iiwa_link_7").dof == 7
    code, _, err = run(capsys, "fk", "--urdf", urdf, "--q", *[0] * 8)
    assert code == 0 and "note: URDF" in err and "8 joints (--tip-link not given" in err
    assert "--tip-link lbr_iiwa_link_7" in err
    code, _, err = run(capsys, "fk", "--urdf", urdf, "--tip-link", "lbr_iiwa_link_7", "--q",
                       *[0] * 7)
    assert code == 0 and "note: URDF" not in err


def test_a_parameter_without_a_default_is_named_once():
    """Registering an algorithm whose parameter defaults to None said "T-X: T-X parameter X10
    ..."; the algorithm is named once, with what to do."""
    from eosma.optim import AskTellAlgorithm, Param

    class Still:
        def __init__(self, dim, lower, upper, rng, pop_size, max_iter, X10):
            self.x = lower

        def ask(self):
            return self.x[None]

        def tell(self, X, f):
            pass

    spec = AskTellAlgorithm(name="T-X", make=Still, domains={"X10": Param(None, 0, 1)},
                            pop_size=1, max_iter=3, citation="a test")
    with pytest.raises(TypeError) as info:
        eosma.register_algorithm(spec)
    message = str(info.value)
    assert message.count("T-X") == 1 and message.startswith("T-X parameter X10 must be")
    assert "give every parameter a default in its domain" in message
    assert "T-X" not in eosma.algorithm_names()
