"""The kernel cache folder changes with the kernel code and the version."""

import eosma
from eosma import _cache
from tests.support.paths import ROOT


def test_the_cache_folder_is_keyed_by_version_and_kernel_code(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    folder = _cache.cache_folder(eosma.__version__)
    assert folder.parent == tmp_path
    assert folder.name == f"eosma-{eosma.__version__}-{_cache.kernel_hash()}"
    assert _cache.cache_folder("9.9.9") != folder
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "kernel.py").write_text("from numba import njit\n")
    (package / "plain.py").write_text("x = 1\n")
    monkeypatch.setattr(_cache, "_PACKAGE", package)
    before = _cache.kernel_hash()
    (package / "plain.py").write_text("x = 2\n")  # no compiled code: same key
    assert _cache.kernel_hash() == before
    (package / "kernel.py").write_text("from numba import njit\n# changed\n")
    assert _cache.kernel_hash() != before
    before = _cache.kernel_hash()
    (package / "lazy.py").write_text("from eosma._jit import njit\n")  # eosma's own kernels
    assert _cache.kernel_hash() != before


def test_numba_caches_in_that_folder():
    import numba

    from eosma._jit import load_numba

    load_numba()  # what the first compiled call does
    assert eosma.CACHE_FOLDER is not None
    assert str(eosma.CACHE_FOLDER) == numba.config.CACHE_DIR


def test_the_version_is_the_packages():
    import tomllib

    pyproject = ROOT / "pyproject.toml"
    assert tomllib.loads(pyproject.read_text())["project"]["version"] == eosma.__version__
