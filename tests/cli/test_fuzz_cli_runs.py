"""Generated command lines for the commands that write files or take longer: pareto, simulate,
path and bench. Each example draws clean values throughout (mostly a run that works) or
anything, and keeps the contract of cli_harness; a run that exits 0 wrote what it says."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.cli.fuzz_values import (  # noqa: F401 (files and report are fixtures)
    NUMBER,
    SECONDS,
    SEED,
    _chain,
    counts,
    files,
    fuzz,
    joint_tokens,
    maybe,
    numbers,
    reachable_target,
    record,
    report,
)
from tests.cli.harness import Run, run_cli

pytestmark = pytest.mark.slow  # every test here runs for seconds


LINE = ["--start", "0.5", "-0.75", "0.75", "0", "0", "0", "--end", "0.5", "-0.7", "0.75", "0",
        "0", "0"]  # a straight line paper7dof follows (P2-sim, 5 cm along y)


def clean_or(data, clean: bool, good: st.SearchStrategy, bad: st.SearchStrategy):
    """A value of ``good``, or (not ``clean``) of ``good`` or ``bad``."""
    return data.draw(good if clean else st.one_of(good, bad))


def options(data, clean: bool, table) -> list[str]:
    """Some of ``table``'s (option, good values, bad values), each drawn as ``clean`` says."""
    argv: list[str] = []
    for option, good, bad in table:
        if data.draw(st.integers(0, 2)) == 0:
            value = clean_or(data, clean, good, bad)
            argv += [option, *([value] if isinstance(value, str) else value)]
    return argv


def wrote(run: Run, *paths: Path, codes: tuple[int, ...] = (0,)) -> None:
    """A run that exits with one of ``codes`` wrote each of ``paths``."""
    if run.code in codes:
        for path in paths:
            assert path.is_file() and path.stat().st_size > 0, (path, run)


SEEDS = st.integers(0, 2**128 - 1).map(str)
POSITIVE = st.floats(1e-3, 1e3).map(repr)


@fuzz(80)
@given(data=st.data())
def test_fuzz_pareto(files, capsys, data):  # noqa: F811 (the fixture)
    clean = data.draw(st.integers(0, 2)) > 0
    chain = _chain([])
    target, units, _ = reachable_target(chain, data)
    if len(target) == 4 or data.draw(st.booleans()):  # a position alone: the paper's P2-mo
        target = ["--target", "0.5", "-0.25", "0.75", "0", "0", "0"]
    plot = files["out"] / f"front{data.draw(st.integers(0, 2))}.png"
    argv = ["pareto", *clean_or(data, clean, st.just(target), numbers().map(
        lambda v: ["--target", *v])), *units]
    argv += options(data, clean, [
        ("--ref", st.lists(POSITIVE, min_size=2, max_size=2), numbers()),
        ("--seed", SEEDS, SEED),
        ("--metric", st.sampled_from(["euler", "geodesic"]), st.sampled_from(["x", ""])),
        ("--algorithm", st.sampled_from(["MOEOSMA", "MOEOSMA-LM"]),
         st.sampled_from(["EOSMA", "NOPE", ""])),
        ("--plot", st.just(str(plot)), st.sampled_from([str(files["out"] / "f.txt"),
                                                       "/nonexistent/f.png", ""]))])
    argv += data.draw(st.sampled_from([[], ["--json"]]))
    run = record(run_cli(capsys, argv, SECONDS), "pareto")
    if "--plot" in argv and argv[argv.index("--plot") + 1] == str(plot):
        wrote(run, plot)


@fuzz(40)
@given(data=st.data())
def test_fuzz_simulate(files, capsys, data):  # noqa: F811 (the fixture)
    clean = data.draw(st.integers(0, 2)) > 0
    out = files["out"] / f"sim{data.draw(st.integers(0, 2))}"
    robot = data.draw(st.sampled_from([[], ["--robot", "panda"]]))
    chain = _chain(robot)
    argv = ["simulate", *robot, "--out", clean_or(data, clean, st.just(str(out)),
                                                  st.sampled_from([str(files["file"]), "",
                                                                   str(files["file"] / "x")])),
            "--steps", clean_or(data, clean, st.integers(2, 5).map(str),
                                counts(st.integers(2, 5)))]
    angle = "rad"
    if robot or data.draw(st.booleans()):  # else the paper's θ1 → P2-sim
        target, units, _ = reachable_target(chain, data)
        angle = units[-1]
        argv += [*target, *units, "--start", *joint_tokens(chain, angle, data, clean)]
    argv += options(data, clean, [
        ("--duration", st.floats(1e-3, 1e6).map(repr), NUMBER), ("--seed", SEEDS, SEED),
        ("--method", st.sampled_from(["EOSMA-LM", "EOSMA"]), st.sampled_from(["NOPE", ""])),
        ("--format", st.sampled_from(["png", "svg"]), st.sampled_from(["jpg", ""]))])
    run = record(run_cli(capsys, argv, SECONDS), "simulate")
    if run.code == 0:
        assert str(out) in run.out, run
        wrote(run, out / "trajectory.csv")


@fuzz(50)
@given(data=st.data())
def test_fuzz_path(files, capsys, data):  # noqa: F811 (the fixture)
    clean = data.draw(st.integers(0, 2)) > 0
    out = files["out"] / f"path{data.draw(st.integers(0, 2))}"
    unit = data.draw(st.sampled_from(["rad", "deg"]))
    line = data.draw(st.booleans())
    ends = LINE if line else ["--poses-file", str(files["poses.csv"])]
    argv = ["path", *clean_or(data, clean, st.just(ends), st.one_of(
        st.tuples(numbers(), numbers()).map(lambda v: ["--start", *v[0], "--end", *v[1]]),
        st.sampled_from(["deep.json", "null.json", "binary.csv"]).map(
            lambda n: ["--poses-file", str(files[n])]))),
        "--out", clean_or(data, clean, st.just(str(out)),
                          st.sampled_from([str(files["file"]), ""])), "--angle-unit", unit]
    if not line:  # the rows are in rad
        argv = argv[:-2]
        unit = "rad"
    table = [("--max-step", POSITIVE, NUMBER), ("--seed", SEEDS, SEED),
             ("--mode", st.sampled_from(["position", "pose"]), st.just("")),
             ("--q0", st.just(joint_tokens(_chain([]), unit, data, True)), numbers())]
    if line:
        table.append(("--steps", st.integers(2, 4).map(str), counts(st.integers(2, 4))))
    argv += options(data, clean, table) + data.draw(st.sampled_from([[], ["--json"]]))
    run = record(run_cli(capsys, argv, SECONDS), "path")
    if run.code in (0, 1) and "--json" in argv:
        assert json.loads(run.out)["csv"] == str(out / "path.csv"), run
    wrote(run, out / "path.csv", codes=(0, 1))


@fuzz(50)
@given(data=st.data())
def test_fuzz_bench(files, capsys, data):  # noqa: F811 (the fixture)
    clean = data.draw(st.integers(0, 2)) > 0
    table = [("--targets", st.integers(1, 2).map(str), counts(st.integers(1, 2))),
             ("--runs", st.integers(1, 2).map(str), counts(st.integers(1, 2))),
             ("--workers", st.integers(1, 2).map(str), counts(st.integers(1, 2))),
             ("--algorithms", st.sampled_from(["EOSMA", "SMA,EOSMA"]),
              st.sampled_from([",", "NOPE", ""]))]
    extra = options(data, clean, table)
    out = files["out"] / ("b" + "".join(extra).replace(",", "+").replace("-", ""))
    if data.draw(st.booleans()):  # run, or report on the run of these options (if any)
        spec = clean_or(data, clean, st.just(str(files["tiny.toml"])),
                        st.sampled_from([str(files["good.json"]), str(files["file"]), ""]))
        run = record(run_cli(capsys, ["bench", "run", spec, "--out", str(out), "--quiet",
                                      *extra], 60.0), "bench")
        wrote(run, out / "results.sqlite")
    else:
        argv = ["bench", "report", str(out)]
        argv += data.draw(maybe("--reference", st.sampled_from(["EOSMA", "SMA", "NOPE", ""])))
        run = record(run_cli(capsys, argv, 60.0), "bench")
        wrote(run, out / "report.md")
