"""``eosma bench run --portable``: workers compile for the generic CPU without FMA
contraction, the store records the mode, a native resume is refused, and the rows do not
depend on the CPU target the parent compiles for."""

from __future__ import annotations

import os
import shutil
import sqlite3
import subprocess
import sys

import pytest

from eosma.bench.fingerprint import portable_env
from eosma.bench.store import FILENAME, Store
from eosma.cli import main
from tests.support.helpers import stored_content

pytestmark = pytest.mark.slow  # every test here runs for seconds


TINY = ('name = "tiny"\nmode = "pose"\nseed = 7\nruns = 2\npop_size = 12\nmax_iter = 30\n'
        'algorithms = ["EOSMA"]\n[targets]\ncount = 2\n')




@pytest.fixture(scope="module")
def portable_run(tmp_path_factory):
    root = tmp_path_factory.mktemp("portable")
    (root / "tiny.toml").write_text(TINY)
    out = root / "out"
    assert main(["bench", "run", str(root / "tiny.toml"), "--out", str(out), "--workers", "1",
                 "--quiet", "--portable"]) == 0
    return root / "tiny.toml", out


def test_portable_env_fixes_numbas_target_and_keeps_its_own_cache():
    env = portable_env()
    assert (env["NUMBA_CPU_NAME"], env["NUMBA_CPU_FEATURES"], env["EOSMA_PORTABLE"]) == (
        "generic", "", "1")
    assert "portable" in env["NUMBA_CACHE_DIR"] and "-FMA" in env["GLIBC_TUNABLES"]


def test_portable_run_records_its_mode_and_a_native_resume_is_refused(portable_run, tmp_path,
                                                                     capsys):
    spec_file, out = portable_run
    with Store.open(out) as store:
        fingerprint, sessions = store.fingerprint(), store.sessions()
    assert (fingerprint["mode"], fingerprint["cpu_name"], fingerprint["cpu_features"]) == (
        "portable", "generic", "")
    assert sessions[0]["fingerprint"] == fingerprint  # as the worker reported it
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    with sqlite3.connect(copy / FILENAME) as conn:
        conn.execute("DELETE FROM results WHERE run = 1")
    run = ["bench", "run", str(spec_file), "--out", str(copy), "--workers", "1", "--quiet"]
    assert main(run) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "mode portable → native" in err
    # allowed: the stored (portable) targets are kept, and the mix is on record
    assert main([*run, "--allow-mixed"]) == 0
    assert "now mixes results" in capsys.readouterr().err
    with Store.open(copy) as store:
        assert store.count() == 4
        assert [s["fingerprint"]["mode"] for s in store.sessions()] == ["portable", "native"]


def test_portable_rows_do_not_depend_on_the_parents_cpu_target(portable_run, tmp_path):
    spec_file, out = portable_run
    other = tmp_path / "other"
    env = {**os.environ, "NUMBA_CPU_NAME": "haswell", "NUMBA_CPU_FEATURES": ""}
    subprocess.run([sys.executable, "-m", "eosma.cli", "bench", "run", str(spec_file), "--out",
                    str(other), "--workers", "1", "--quiet", "--portable"], env=env, check=True,
                   capture_output=True, timeout=300)
    assert stored_content(other) == stored_content(out)
