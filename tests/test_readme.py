"""The README's promises as written: its two first commands are the ones CI runs, its Python
example runs and solves what it says, its command synopsis names only options the command line
takes, and its command-line examples run."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import numpy as np
import pytest

from eosma.cli import main
from eosma.cli.parser import build_parser

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def _block(after: str, lang: str) -> str:
    """The first ``lang`` code block after the heading or text ``after``."""
    start = README.index(after)
    match = re.compile(rf"^```{lang}\n(.*?)^```", re.S | re.M).search(README, start)
    assert match is not None, f"no {lang} block after {after!r}"
    return match.group(1)


def test_the_first_commands_are_the_ones_ci_runs():
    install_demo, install_test = _block("# eosma", "bash").splitlines()
    assert install_demo.split("#")[0].strip() == "pip install . && eosma demo"
    test_command = install_test.split("#")[0].strip()
    assert test_command == "pip install -e '.[test]' && pytest"
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert re.search(rf"^{re.escape(test_command)}$", ci, re.M)


def test_the_goals_example_runs_and_every_goal_holds(capsys):
    namespace: dict = {}
    exec(compile(_block("### Goals", "python"), "README.md", "exec"), namespace)
    res = namespace["res"]
    assert res.success and res.goals[0].holds
    assert [g.goal.label for g in res.goals] == ["Pose", "LimitMargin"]
    assert "LimitMargin" in capsys.readouterr().out


def test_the_python_example_runs_and_solves(capsys):
    namespace: dict = {}
    exec(compile(_block("## Python", "python"), "README.md", "exec"), namespace)
    printed = capsys.readouterr().out.split()
    assert "True" in printed  # the first solve's success
    arm, res = namespace["arm"], namespace["res"]
    assert res.success and res.position_error <= 1e-9 and res.rotation_error <= 1e-9
    batch, path = namespace["batch"], namespace["path"]
    assert batch.q.shape == (10_000, arm.dof) and batch.success.all()
    assert path.q.shape == (200, arm.dof) and path.success.all()
    assert np.abs(np.diff(path.q, axis=0)).max() < 0.1  # a short line: no jump


def _options(parser: argparse.ArgumentParser) -> set[str]:
    return {opt for action in parser._actions for opt in action.option_strings}


def test_the_command_synopsis_names_only_real_options():
    text = _block("## Command line", "text")
    parser = build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    placeholders = {}  # ROBOT: and POSE: lines define options that stand for a placeholder
    for name, body in re.findall(r"^(ROBOT|POSE):(.*?)(?=^\w+:|\Z)", text, re.S | re.M):
        placeholders[name] = set(re.findall(r"--[a-z][a-z0-9-]*", body))
    assert placeholders.keys() == {"ROBOT", "POSE"}
    entries = re.findall(r"^eosma ([a-z]+)(.*?)(?=^eosma |^\n|^ROBOT:)", text, re.S | re.M)
    assert len(entries) >= 9
    for command, body in entries:
        sub = commands.choices.get(command)
        assert sub is not None, f"README names eosma {command}, which does not exist"
        listed = set(re.findall(r"--[a-z][a-z0-9-]*", body))
        for placeholder, options in placeholders.items():
            if placeholder in body:
                listed |= options
        missing = listed - _options(sub)
        assert not missing, f"README lists {sorted(missing)} for eosma {command}"
    assert "--version" in _options(parser) and "eosma --version" in text


def test_the_bench_synopsis_names_only_real_options():
    text = _block("### Experiments: `eosma bench`", "text")
    bench = build_parser()._subparsers._group_actions[0].choices["bench"]
    nested = next(a for a in bench._actions if isinstance(a, argparse._SubParsersAction))
    entries = re.findall(r"^eosma bench ([a-z]+)(.*?)(?=^eosma |\Z)", text, re.S | re.M)
    assert {name for name, _ in entries} == {"run", "report", "compare"}
    for name, body in entries:
        missing = set(re.findall(r"--[a-z][a-z0-9-]*", body)) - _options(nested.choices[name])
        assert not missing, f"README lists {sorted(missing)} for eosma bench {name}"


@pytest.mark.slow
def test_the_command_line_examples_run(tmp_path, monkeypatch, capsys):
    line = README[README.index("Examples: `eosma solve"):]
    examples = re.findall(r"`eosma ([^`]+)`", line[:line.index("\n\n")])
    assert len(examples) == 3
    monkeypatch.chdir(tmp_path)  # the pareto example writes front.png here
    for example in examples:
        assert main(example.split()) == 0, example
    assert (tmp_path / "front.png").stat().st_size > 0
    assert '"success": true' in capsys.readouterr().out
