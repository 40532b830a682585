"""The README's promises as written: its two first commands are the ones CI runs, it stays
short, its Python example runs and solves what it says, and its command-line example runs.
(The docs pages' blocks run in tests/test_docs.py, which also checks the README's race table
and its dotted names.)"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import numpy as np

from eosma.cli import main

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


def test_the_readme_is_short_and_has_no_history():
    """At most about 150 lines; no commit hashes or before/after figures (the changelog and
    the performance page hold those); install, the Python example, the race table and the
    docs link come first."""
    lines = README.splitlines()
    assert len(lines) <= 150
    assert not re.search(r"\b[0-9a-f]{7,40}\b", README), "a commit hash in the README"
    assert not re.search(r"before\s*/\s*after|\(\d[^)]*\bbefore\)|against [^.]* before\b",
                         README, re.I), "a before / after figure in the README"
    order = [README.index(s) for s in ("pip install . && eosma demo", "## Python",
                                       "| robot | eosma |", "## Documentation")]
    assert order == sorted(order)
    python = _block("## Python", "python").splitlines()
    assert len(python) <= 12


def test_the_python_example_runs_and_solves(capsys):
    namespace: dict = {}
    exec(compile(_block("## Python", "python"), "README.md", "exec"), namespace)
    printed = capsys.readouterr().out.split()
    assert printed[0] == "True"  # the first solve's success
    arm, res = namespace["arm"], namespace["res"]
    assert res.success and res.position_error <= 1e-9 and res.rotation_error <= 1e-9
    batch, down, paper = namespace["batch"], namespace["down"], namespace["paper"]
    assert batch.q.shape == (1000, arm.dof) and batch.success.all()
    assert down.success and np.allclose(arm.fk(down.q)[:3, 2], [0, 0, -1], atol=1e-8)
    assert paper.success and paper.fitness < 1e-6  # the paper's success rule


def test_the_command_line_example_runs(tmp_path, monkeypatch, capsys):
    lines = [line for line in _block("## Command line", "bash").splitlines() if line]
    assert 3 <= len(lines) <= 5
    monkeypatch.chdir(tmp_path)
    for line in lines:
        words = shlex.split(line)
        assert words[0] == "eosma"
        assert main(words[1:]) == 0, line
    out = capsys.readouterr().out
    assert '"success": true' in out and "panda" in out
