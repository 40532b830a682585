"""Shared by the CLI fuzz tests: generated values (numbers in every notation, NaN and inf,
huge, tiny, degree-sized, wrong counts, words, empty strings, undecodable bytes), fixture files
(good, bad, missing, folders), robots and reachable targets, and the tally of runs by command
and exit status (FUZZ_REPORT=FILE writes it as JSON)."""

from __future__ import annotations

import collections
import json
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from eosma.kinematics import euler_eq26, get_robot, matrix_to_quaternion
from eosma.kinematics.urdf import load_urdf
from tests.cli.harness import HANG_SECONDS, Run, check_contract
from tests.support.paths import DATA

SECONDS = HANG_SECONDS
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
ROBOTS = ("paper7dof", "panda", "iiwa14")
URDFS = ((DATA / "panda_arm.urdf", "panda_link8"), (DATA / "lbr_iiwa.urdf", None))
TALLY: collections.Counter = collections.Counter()  # runs by command and exit status


def fuzz(examples: int):
    """``examples`` runs in the default profile; the profile's own count where larger."""
    return settings(max_examples=max(examples, settings.default.max_examples), deadline=None,
                    suppress_health_check=list(HealthCheck))


# ----------------------------------------------------------------- values
SPECIAL = ["nan", "NaN", "-nan", "inf", "-inf", "Infinity", "1e400", "-1e400", "1e308",
           "-1e308", "1.7976931348623157e308", "5e-324", "-0", "0x10", "1_000", " 1 ", "",
           " ", "abc", "-", "--", "1,5", "\u0663", "\udcff", "1e-05", "-1e-05"]
NUMBER = st.one_of(st.floats(-3, 3).map(repr), st.floats(-720, 720).map(repr),
                   st.floats().map(repr), st.integers(-10**6, 10**6).map(str),
                   st.sampled_from(SPECIAL), st.text(max_size=6))
COUNT_JUNK = ["0", "-1", "10000000000000", str(2**64), str(2**128), "1e3", "1.5", "", "x"]
SEED = st.one_of(*[st.integers(0, 2**130).map(str)] * 3, st.sampled_from(COUNT_JUNK))


def counts(valid: st.SearchStrategy[int]) -> st.SearchStrategy[str]:
    """Mostly a valid count, else junk."""
    return st.one_of(*[valid.map(str)] * 4, st.sampled_from(COUNT_JUNK), st.text(max_size=4))


def numbers(n: int | None = None) -> st.SearchStrategy[list[str]]:
    return st.lists(NUMBER, min_size=0 if n is None else n, max_size=9 if n is None else n)


def maybe(option: str, values: st.SearchStrategy) -> st.SearchStrategy[list[str]]:
    """Nothing, or ``option`` with its values (a str or a list of str)."""
    return st.one_of(st.just([]), values.map(lambda v: [option, *([v] if isinstance(v, str)
                                                                   else v)]))


PANDA_T = get_robot("panda").fk(get_robot("panda").random_q(np.random.default_rng(5), 3))
GOOD = "good."  # the files of these targets: good.csv, good.json, good.npy


def _csv(rows: np.ndarray) -> str:
    return "\n".join(",".join(map(repr, row)) for row in rows.tolist())


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> dict[str, Path]:
    """Input files, good and bad, and output places, shared by every example."""
    tmp = tmp_path_factory.mktemp("fuzz")
    T = PANDA_T
    (tmp / "good.csv").write_text("x,y,z\n" + _csv(T[:, :3, 3]))
    (tmp / "good.json").write_text(json.dumps([t.tolist() for t in T]))
    np.save(tmp / "good.npy", T[:, :3, 3])
    (tmp / "matrix.json").write_text(json.dumps({"matrix": T[0].tolist()}))
    arm = get_robot("paper7dof")  # a short reachable path of 4×4 poses, row by row
    line = arm.fk(np.deg2rad([45.0, 0, 45, 0, 45, 0, 0]) + np.linspace(0, 0.05, 3)[:, None])
    (tmp / "poses.csv").write_text(_csv(line.reshape(-1, 16)))
    (tmp / "null.json").write_text("[[0.3, 0, 0.4], [null, 0, 0.3]]")
    (tmp / "deep.json").write_text("[" * 100000 + "]" * 100000)
    (tmp / "binary.csv").write_bytes(b"\xff\xfe\x00garbage")
    (tmp / "empty.npy").write_bytes(b"")
    (tmp / "folder.json").mkdir()
    (tmp / "file").write_text("x")
    (tmp / "tiny.toml").write_text('mode = "position"\nalgorithms = ["EOSMA"]\nruns = 1\n'
                                   'pop_size = 5\nmax_iter = 2\nmax_failures = 1\n'
                                   '[targets]\ncount = 1\n')
    (tmp / "out").mkdir()
    return {p.name: p for p in tmp.iterdir()} | {"tmp": tmp, "missing.csv": tmp / "nosuch.csv"}


def paths(files: dict[str, Path], *names: str) -> st.SearchStrategy[str]:
    """A path among ``names`` of the fixture files, or a bad one."""
    bad = [files["file"] / "x.json", files["folder.json"], files["missing.csv"], "/no/x.csv"]
    return st.sampled_from([str(files[n]) for n in names] + ["", " ", "\udcff.json"]
                           + [str(b) for b in bad])


def record(run: Run, command: str) -> Run:
    """Count the run by command and exit status, and check the contract."""
    TALLY[f"{command} exit {run.code}"] += 1
    check_contract(run)
    return run


@pytest.fixture(scope="module", autouse=True)
def report(tmp_path_factory):
    """Each module runs in a folder of its own (default output folders such as ./simulation
    land there); then FUZZ_REPORT=FILE gets the tally as JSON."""
    before = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("cwd"))
    yield
    os.chdir(before)
    if os.environ.get("FUZZ_REPORT"):
        Path(os.environ["FUZZ_REPORT"]).write_text(json.dumps(dict(sorted(TALLY.items()))))


def _floats(tokens: list[str]) -> np.ndarray | None:
    """The tokens as float() reads them; None unless all are finite (then none was taken)."""
    try:
        values = np.array([float(t) for t in tokens])
    except ValueError:
        return None
    return values if np.all(np.isfinite(values)) else None


def _chain(robot: list[str]):
    """The chain the robot options name (paper7dof where they name none that loads: the
    command then refuses them)."""
    try:
        if robot and robot[0] == "--urdf":
            tip = robot[robot.index("--tip-link") + 1] if "--tip-link" in robot else None
            return load_urdf(robot[1], tip_link=tip)
        return get_robot(robot[1] if robot and robot[0] == "--robot" else "paper7dof")
    except (ValueError, IndexError, OSError):
        return get_robot("paper7dof")


def robot_options(files, clean: bool) -> st.SearchStrategy[list[str]]:
    """A robot: none (paper7dof), a built-in one or a URDF file; or (not ``clean``) also a
    wrong name, file or link option."""
    urdf = [["--urdf", str(path)] + ([] if tip is None else ["--tip-link", tip])
            for path, tip in URDFS]
    good = st.one_of(st.just([]), st.sampled_from(ROBOTS).map(lambda r: ["--robot", r]),
                     st.sampled_from(urdf))
    if clean:
        return good
    return st.one_of(good, st.tuples(st.sampled_from(["--robot", "--urdf", "--tip-link",
                                                      "--base-link"]),
                                     st.one_of(st.text(max_size=8),
                                               paths(files, "binary.csv"))).map(list))


def joint_tokens(chain, unit: str, data, clean: bool) -> list[str]:
    """Joint values inside the limits in ``unit``, or (not ``clean``) anything."""
    if not clean and data.draw(st.booleans()):
        return data.draw(numbers())
    u = np.array(data.draw(st.lists(st.floats(0, 1), min_size=chain.dof, max_size=chain.dof)))
    q = chain.lower + u * (chain.upper - chain.lower)
    return [repr(float(v)) for v in (np.rad2deg(q) if unit == "deg" else q)]


def reachable_target(chain, data) -> tuple[list[str], list[str], np.ndarray]:
    """(--target ... [orientation option ...], unit options, the position in m) of the FK of
    random joints, in random units and orientation forms."""
    u = np.array(data.draw(st.lists(st.floats(0, 1), min_size=chain.dof, max_size=chain.dof)))
    T = chain.fk(chain.lower + u * (chain.upper - chain.lower))
    length = data.draw(st.sampled_from(list(UNITS)))
    angle = data.draw(st.sampled_from(["rad", "deg"]))
    tokens = [repr(float(v)) for v in T[:3, 3] / UNITS[length]]
    position = np.array([float(t) for t in tokens]) * UNITS[length]
    deg = (lambda a: np.rad2deg(a)) if angle == "deg" else (lambda a: a)
    form = data.draw(st.sampled_from(["position", "eq26", "quat", "rpy"]))
    if form == "eq26":
        tokens += [repr(float(v)) for v in deg(euler_eq26(T))]
    argv = ["--target", *tokens]
    if form == "quat":
        argv += ["--quat", *map(repr, matrix_to_quaternion(T).tolist())]
    elif form == "rpy":
        from scipy.spatial.transform import Rotation

        argv += ["--rpy", *(repr(float(v)) for v in deg(Rotation.from_matrix(T[:3, :3])
                                                          .as_euler("xyz")))]
    return argv, ["--length-unit", length, "--angle-unit", angle], position

