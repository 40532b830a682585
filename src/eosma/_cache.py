"""Where numba keeps eosma's compiled kernels on disk, keyed by the code that made them.

numba's own cache checks only a kernel's own source file, so a kernel whose shared helper
changed would load stale machine code. eosma therefore gives its kernels a folder of their
own, named by the package version and a hash of every module that holds compiled code:
``<base>/eosma-<version>-<hash>``, where ``<base>`` is ``$NUMBA_CACHE_DIR`` when set, else
``$XDG_CACHE_HOME/eosma`` (``~/.cache/eosma``). Any change to a kernel module gives a new
folder, hence a clean compile; numba still keys each entry by its signature and the CPU.
The setting is numba's process-wide ``config.CACHE_DIR``, so other cached numba functions of
the same process are stored there too (their own index still keys them).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_MARKERS = (b"from eosma._jit import njit", b"from numba import", b"import numba")


def kernel_hash() -> str:
    """A hash of every module of the package that uses numba (path and contents)."""
    digest = hashlib.sha256()
    for path in sorted(_PACKAGE.rglob("*.py")):
        data = path.read_bytes()
        if any(marker in data for marker in _MARKERS):
            digest.update(path.relative_to(_PACKAGE).as_posix().encode())
            digest.update(data)
    return digest.hexdigest()[:12]


def cache_folder(version: str) -> Path:
    """The folder for this version and these kernels (not created)."""
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "eosma")
    return Path(base) / f"eosma-{version}-{kernel_hash()}"


def configure(version: str) -> Path | None:
    """Point numba's cache at :func:`cache_folder`; before any kernel becomes a dispatcher
    (:func:`eosma._jit.load_numba` calls it).
    Returns the folder, or None where it cannot be created (numba's default then applies)."""
    import numba

    folder = cache_folder(version)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    # numba.config sets its options at import time from the environment, unseen by mypy
    numba.config.CACHE_DIR = str(folder)  # type: ignore[attr-defined]
    return folder
