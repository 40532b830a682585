"""Generated command lines for fk and solve (a random subset of each command's options with
generated values), any sequence of command words, and random input file contents, run
in-process. Every run keeps the contract of cli_harness (exit 0, 1 or 2; no traceback or
warning; bad input: one stderr line, nothing on stdout; --json: strict JSON) within a time
limit, and what fk and solve print is checked by forward kinematics. The default profile runs a
few hundred; the ``long`` profile (HYPOTHESIS_PROFILE=long) 1000 per test, over 5,000 with
tests/test_fuzz_cli_runs.py."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from eosma.kinematics import matrix_to_quaternion
from tests.cli.fuzz_values import (  # noqa: F401 (files and report are fixtures)
    GOOD,
    NUMBER,
    PANDA_T,
    SECONDS,
    SEED,
    UNITS,
    _chain,
    _floats,
    counts,
    files,
    fuzz,
    joint_tokens,
    maybe,
    numbers,
    paths,
    reachable_target,
    record,
    report,
    robot_options,
)
from tests.cli.harness import Run, run_cli


# ----------------------------------------------------------------- fk
@fuzz(150)
@given(data=st.data())
def test_fuzz_fk(files, capsys, data):  # noqa: F811 (the fixture)
    clean = data.draw(st.integers(0, 2)) > 0  # valid values throughout, or anything
    robot = data.draw(robot_options(files, clean))
    chain = _chain(robot)
    unit = data.draw(st.sampled_from(["rad", "deg"]))
    length = data.draw(st.sampled_from(["m", "cm", "mm"] + ([] if clean else ["km", ""])))
    q = joint_tokens(chain, unit, data, clean)
    argv = ["fk", *robot, "--q", *q, "--angle-unit", unit, "--length-unit", length]
    argv += data.draw(st.sampled_from([["--json"], [], ["--json", "--json"]]
                                      + ([] if clean else [["--bogus"]])))
    run = record(run_cli(capsys, argv, SECONDS), "fk")
    if run.code != 0:
        return
    values = _floats(q)
    assert values is not None and values.shape == (chain.dof,), run
    T = chain.fk(np.deg2rad(values) if unit == "deg" else values)
    position = T[:3, 3] / UNITS[length]
    if "--json" in argv:
        out = json.loads(run.out)
        np.testing.assert_allclose(out["matrix"], T, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out["position"], position, rtol=1e-15, atol=1e-15)
        np.testing.assert_allclose(out["quaternion"], matrix_to_quaternion(T), atol=1e-12)
    else:
        line = next(s for s in run.out.splitlines() if s.startswith("position ("))
        printed = [float(v) for v in line.split(":")[1].split()]
        np.testing.assert_allclose(printed, position, rtol=1e-8, atol=1e-9)




def check_solve(run: Run, chain, position: np.ndarray, method: str) -> None:
    """exit 0 / 1 of one target: the printed joints put the tip where the printed error says;
    exit 0 of EOSMA-LM: within 1e-9 m."""
    if "--json" in run.argv:
        out = json.loads(run.out)
        q = np.array(out["q"])
        q = np.deg2rad(q) if out["angle_unit"] == "deg" else q
        error = float(np.linalg.norm(chain.fk(q)[:3, 3] - position))
        assert out["position_error"] is not None and abs(error - out["position_error"]) < 1e-12
        slack = 1e-12
    else:
        lines = run.out.splitlines()
        q = np.array([float(v) for v in lines[1].split(":")[1].split()])
        q = np.deg2rad(q) if "(deg)" in lines[1] else q
        error = float(np.linalg.norm(chain.fk(q)[:3, 3] - position))
        slack = 2e-5  # joints printed to 6 decimals
    if run.code == 0 and method.upper() == "EOSMA-LM":
        assert error <= 1e-9 + slack, run


def check_batch(run: Run, chain, argv: list[str]) -> None:
    """exit 0 / 1 of --targets-file good.*: every solved row puts the tip on its target."""
    if "--json" not in argv or not any(Path(a).name.startswith(GOOD) for a in argv):
        return
    scale = UNITS[argv[argv.index("--length-unit") + 1]] if "--length-unit" in argv else 1.0
    for row, T in zip(json.loads(run.out)["rows"], PANDA_T, strict=True):
        if row["success"]:
            q = np.array(row["q"])
            q = np.deg2rad(q) if row["angle_unit"] == "deg" else q
            assert np.linalg.norm(chain.fk(q)[:3, 3] - T[:3, 3] * scale) <= 1e-9 + 1e-12, run


@fuzz(300)
@given(data=st.data())
def test_fuzz_solve(files, capsys, data):  # noqa: F811 (the fixture)
    clean = data.draw(st.integers(0, 2)) > 0  # valid values throughout, or anything
    robot = data.draw(robot_options(files, clean))
    chain = _chain(robot)
    kinds = ["reach"] * 4 + ["file"] + ([] if clean else ["random", "matrix"])
    kind = data.draw(st.sampled_from(kinds))
    position = None
    if kind == "reach":
        target, units, position = reachable_target(chain, data)
    elif kind == "random":
        target = ["--target", *data.draw(numbers())]
        target += data.draw(maybe("--quat", numbers(4)) | maybe("--rpy", numbers(3))
                            | maybe("--euler", st.tuples(st.sampled_from(["xyz", "ZYX", "ab"]),
                                                         *[NUMBER] * 3).map(list)))
        units = data.draw(maybe("--length-unit", st.sampled_from(["m", "cm", "mm", "in"])))
    else:
        option = "--matrix-json" if kind == "matrix" else "--targets-file"
        names = ["good.csv", "good.json", "good.npy", "null.json"]
        target = [option, data.draw(st.sampled_from([str(files[n]) for n in names]) if clean
                                    else paths(files, "matrix.json", *names, "deep.json",
                                               "binary.csv", "empty.npy"))]
        units = data.draw(maybe("--length-unit", st.sampled_from(["m", "cm", "mm"])))
    methods = ["EOSMA-LM", "eosma-lm"] + ([] if clean else ["EOSMA", "NOPE", ""])
    method = data.draw(st.sampled_from(methods))
    seed = st.integers(0, 2**128 - 1).map(str) if clean else SEED
    failures = st.integers(1, 3).map(str) if clean else counts(st.integers(1, 3))
    options = [*data.draw(maybe("--seed", seed)), "--max-failures", data.draw(failures),
               "--method", method]
    angle = units[units.index("--angle-unit") + 1] if "--angle-unit" in units else "rad"
    for option in ("--q-ref", "--x0"):  # joints inside the limits
        if data.draw(st.integers(0, 5)) == 0:
            options += [option, *joint_tokens(chain, angle, data, True)]
    optional = []
    if not clean:
        optional += [("--mode", st.sampled_from(["position", "pose", "x"])),
                     ("--metric", st.sampled_from(["geodesic", "euler", ""])),
                     ("--q-ref", numbers()), ("--x0", numbers()),
                     ("--out", st.sampled_from([str(files["out"] / n) for n in
                                                ("s.json", "s.csv", "s.txt")]
                                               + [str(files["file"] / "s.csv")]))]
    for option, values in optional:
        if data.draw(st.integers(0, 5)) == 0:
            options += data.draw(maybe(option, values))
    if data.draw(st.integers(0, 3)):
        options.append("--json")
    argv = ["solve", *robot, *target, *units, *options]
    run = record(run_cli(capsys, argv, SECONDS), "solve")
    if run.code in (0, 1) and position is not None:
        check_solve(run, chain, position, method)
    elif run.code in (0, 1):
        check_batch(run, chain, argv)


WORDS = ["robots", "fk", "solve", "pareto", "simulate", "path", "bench", "run",
         "report", "--q", "--target", "--quat", "--rpy", "--euler", "--json", "--seed",
         "--robot", "--urdf", "--steps", "--out", "--mode", "--help-me", "-h-", "--", "-"]


@fuzz(200)
@given(argv=st.lists(st.one_of(st.sampled_from(WORDS), NUMBER), max_size=8))
def test_fuzz_token_soup(capsys, argv):
    """Any sequence of command words, option names and values."""
    record(run_cli(capsys, argv, SECONDS), "soup")


@fuzz(100)
@given(content=st.one_of(st.binary(max_size=200), st.text(max_size=200)),
       suffix=st.sampled_from([".csv", ".json", ".npy", ".urdf", ".toml"]))
def test_fuzz_input_file_contents(files, capsys, content, suffix):  # noqa: F811 (the fixture)
    """Random bytes or text as each kind of input file."""
    path = files["tmp"] / f"random{suffix}"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    argv = {".csv": ["solve", "--targets-file", str(path), "--max-failures", "1"],
            ".json": ["solve", "--matrix-json", str(path), "--max-failures", "1"],
            ".npy": ["path", "--poses-file", str(path), "--out", str(files["out"] / "p")],
            ".urdf": ["fk", "--urdf", str(path), "--q", "0"],
            ".toml": ["bench", "run", str(path), "--out", str(files["out"] / "r"), "--quiet"]}
    record(run_cli(capsys, argv[suffix], SECONDS), f"file{suffix}")
