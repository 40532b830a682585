"""The bad-input corpus (tests/data/bad_inputs/*.toml; the format in cli.toml): every case exits
as it says, with the expected message in one stderr line, no traceback, no warning, nothing on
stdout and nothing written, within a time limit."""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path

import pytest

from tests.cli.harness import HANG_SECONDS, check_contract, run_cli, tree
from tests.support.paths import DATA

PARTS = [tomllib.loads(path.read_text(encoding="utf-8"))
         for path in sorted((DATA / "bad_inputs").glob("*.toml"))]
CORPUS = {"files": {k: v for part in PARTS for k, v in part.get("files", {}).items()},
          "case": [case for part in PARTS for case in part.get("case", [])]}
CASES = CORPUS["case"]
_SURROGATE = re.compile(r"\{sur:([0-9a-f]{2})\}")


def expand(text: str, tmp: Path) -> str:
    """A corpus string with its placeholders filled in."""
    text = _SURROGATE.sub(lambda m: chr(0xDC00 + int(m.group(1), 16)), text)
    return text.replace("{tmp}", str(tmp)).replace("{data}", str(DATA))


def write_files(tmp: Path, case: dict) -> None:
    """The files of the corpus's [files] table that ``case`` names, into ``tmp``."""
    words = " ".join(" ".join(argv) for argv in [case["argv"], *case.get("before", [])])
    for name, spec in CORPUS["files"].items():
        if "{tmp}/" + name.split("/")[0] not in words:
            continue
        path = tmp / expand(name, tmp)
        path.parent.mkdir(parents=True, exist_ok=True)
        if spec.get("dir"):
            path.mkdir()
        elif spec.get("fifo"):  # opening it to read would wait for a writer forever
            os.mkfifo(path)
        elif "sparse" in spec:  # a file of this many bytes that takes no disk space
            with open(path, "wb") as fh:
                fh.truncate(spec["sparse"])
        elif "hex" in spec:
            path.write_bytes(bytes.fromhex(spec["hex"]))
        elif "parts" in spec:
            path.write_text("".join(piece * times for piece, times in spec["parts"]))
        elif "npy" in spec:
            header = spec["npy"].encode("latin1")
            header += b" " * (-(10 + len(header) + 1) % 64) + b"\n"
            path.write_bytes(b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header
                             + bytes(spec["npy_data"]))
        else:
            path.write_text(spec["text"], encoding="utf-8")


def test_corpus_is_well_formed():
    ids = [case["id"] for case in CASES]
    assert len(ids) == len(set(ids)) and len(ids) >= 80
    for case in CASES:
        assert set(case) <= {"id", "argv", "exit", "stderr", "stdout", "before"}, case["id"]
        assert case.get("exit", 2) in (1, 2) and "stderr" in case, case["id"]


@pytest.mark.parametrize("case", CASES, ids=[case["id"] for case in CASES])
def test_bad_input(case, tmp_path, monkeypatch, capsys):
    write_files(tmp_path, case)
    monkeypatch.chdir(tmp_path)  # default output folders land here too
    for argv in case.get("before", []):
        run = run_cli(capsys, [expand(a, tmp_path) for a in argv], HANG_SECONDS)
        assert run.code == 0, run
    files = tree(tmp_path)
    run = run_cli(capsys, [expand(a, tmp_path) for a in case["argv"]], HANG_SECONDS)
    check_contract(run)
    assert run.code == case.get("exit", 2), run
    assert expand(case["stderr"], tmp_path) in run.err, run
    assert expand(case.get("stdout", ""), tmp_path) in run.out, run
    if run.code == 2:
        assert tree(tmp_path) == files, "a refused command wrote or changed files"
