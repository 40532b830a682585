"""Each script of examples/ runs, with a small budget, and does what its page
(docs/guide/examples.md) says: in-process by runpy (the kernels the other tests compiled are
reused), the two-core study in a process of its own (its workers are processes)."""

from __future__ import annotations

import csv
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
PAGE = (ROOT / "docs" / "guide" / "examples.md").read_text(encoding="utf-8")


def _run(script: str, *args: str, monkeypatch, tmp_path) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", [script, *args])
    runpy.run_path(str(EXAMPLES / script), run_name="__main__")


def test_every_example_is_on_the_page_and_tested():
    scripts = sorted(p.name for p in EXAMPLES.glob("*.py"))
    assert len(scripts) == 6
    text = Path(__file__).read_text(encoding="utf-8")
    for name in scripts:
        assert f"examples/{name}" in PAGE, f"{name} is not on docs/guide/examples.md"
        assert f'"{name}"' in text, f"{name} has no test"


def test_solve_urdf_pose(monkeypatch, tmp_path, capsys):
    _run("solve_urdf_pose.py", monkeypatch=monkeypatch, tmp_path=tmp_path)
    out = capsys.readouterr().out
    assert "7 joints" in out and "solved: True" in out


def test_batch_to_csv(monkeypatch, tmp_path, capsys):
    _run("batch_to_csv.py", "--count", "20", "--out", "b.csv", monkeypatch=monkeypatch,
         tmp_path=tmp_path)
    rows = list(csv.DictReader((tmp_path / "b.csv").open()))
    assert len(rows) == 20 and all(r["success"] == "True" for r in rows)
    assert "20 of 20 solved" in capsys.readouterr().out


def test_cartesian_line(monkeypatch, tmp_path, capsys):
    _run("cartesian_line.py", "--steps", "15", "--out", "l.png", monkeypatch=monkeypatch,
         tmp_path=tmp_path)
    assert (tmp_path / "l.png").stat().st_size > 1000
    assert "15 of 15 poses reached" in capsys.readouterr().out


def test_tool_pointing_down(monkeypatch, tmp_path, capsys):
    _run("tool_pointing_down.py", "--points", "2", monkeypatch=monkeypatch, tmp_path=tmp_path)
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2 and all(": True, tool z = " in line for line in lines)


def test_pareto_front(monkeypatch, tmp_path, capsys):
    _run("pareto_front.py", "--out", "f.png", monkeypatch=monkeypatch, tmp_path=tmp_path)
    out = capsys.readouterr().out
    assert "exact solutions on the front" in out and (tmp_path / "f.png").is_file()


@pytest.mark.slow
def test_study_two_cores(tmp_path):
    run = subprocess.run([sys.executable, str(EXAMPLES / "study_two_cores.py"), "--targets",
                          "2", "--runs", "1", "--iterations", "10", "--out",
                          str(tmp_path / "s")], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "3 algorithms, 2 targets" in run.stdout
    assert (tmp_path / "s" / "report.md").is_file()
