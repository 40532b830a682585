"""Kernels that run as Python until compiling them pays (issue 11: a first solve in seconds).

numba compiles a kernel on its first call: about 12 s for the default IK method's local phase
on a 2-core machine, and about 1 s to import numba and load the kernel from the disk cache in a
new process. A user who solves a handful of poses, or runs ``eosma solve`` once, would wait for
that and nothing else.

A kernel's *twin* is its own Python source (numba's ``py_func``) run by the interpreter, with
every kernel it calls replaced by that kernel's twin. It computes the very same bits as the
compiled kernel where the source keeps to what both evaluate alike:

- IEEE arithmetic (+ − × ÷ and √, each correctly rounded in both) in the order written;
  numba compiles without fastmath, so LLVM neither reorders nor fuses (no FMA);
- libm's functions through ``math`` (numba's ``np.sin``, ``np.arctan2``, … and ``math.*``
  all call the process's libm; NumPy's own ufuncs differ from it in the last bit);
- ``x * x``, not ``x ** 2`` (numba compiles the product; NumPy's scalar power calls libm's
  ``pow``, which misses it in the last bit about once in a thousand);
- element loops, not NumPy's array routines (NumPy's ``np.sum`` adds pairwise, numba's in
  order; :mod:`eosma._loops` has the loops);
- NumPy's error model (``errstate`` ignore: inf and NaN instead of exceptions) and uint64
  wrap-around (NumPy scalars), as numba's ``error_model="numpy"`` and integer types do.

``tests/ik/test_tiers.py`` checks the identity on random targets of several arms, with and
without ``x0`` and ``q_ref``, and fails for a kernel that leaves these rules.

:class:`Tiered` picks per call. It runs the twin until the twin has spent ``LOAD_AFTER_S`` (when
numba's disk cache holds the kernel) or ``COMPILE_AFTER_S`` (when it must be compiled) of wall
time, then calls the compiled kernel for good: the rule of ski rental, with a short rent. A
few solves never load numba at all (:mod:`eosma._jit`); a long run pays at most that much more
than loading or compiling at once.
``EOSMA_TWINS=0`` in the environment, or :func:`compiled_only`, turns the twins off;
:func:`twins_only` forces them.
"""

from __future__ import annotations

import contextlib
import functools
import os
import sys
import time
import types
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, cast

import numpy as np

from eosma._jit import Kernel, is_kernel

AnyKernel = Any  # an eosma._jit.Kernel or, once numba is loaded, its dispatcher

# Wall seconds of twin time before the compiled kernel takes over. Measured on 200 random
# poses per arm: the local phase's twin takes 4.4–5.8 ms per solve at the median (p95 27–74 ms)
# against 0.04–0.08 ms compiled; compiling it takes about 12 s, loading it from the disk cache
# about 0.7 s (numba's import and first dispatch included).
COMPILE_AFTER_S = 1.0
LOAD_AFTER_S = 0.25

AUTO, COMPILED, TWIN = "auto", "compiled", "twin"
_mode = COMPILED if os.environ.get("EOSMA_TWINS", "1") == "0" else AUTO
_twins: dict[int, tuple[AnyKernel, Callable[..., Any]]] = {}
_globals: dict[int, dict[str, Any]] = {}
_ready: set[int] = set()  # ids of the kernels quick() found compiled


def twin(kernel: AnyKernel) -> Callable[..., Any]:
    """The Python twin of ``kernel``: its source with every kernel it calls swapped for its
    twin (module globals and closure cells alike)."""
    found = _twins.get(id(kernel.py_func))  # one twin for a Kernel and its dispatcher
    if found is None:
        func = cast(types.FunctionType, kernel.py_func)
        closure = func.__closure__
        if closure is not None:
            closure = tuple(types.CellType(_swap(cell.cell_contents)) for cell in closure)
        made = types.FunctionType(func.__code__, _module_globals(func), func.__name__,
                                  func.__defaults__, closure)
        made.__kwdefaults__ = func.__kwdefaults__
        found = _twins[id(func)] = (func, made)  # holding func keeps its id unique
    return found[1]


def _swap(value: Any) -> Any:
    return twin(value) if is_kernel(value) else value


def _module_globals(func: types.FunctionType) -> dict[str, Any]:
    """A copy of func's module namespace with its kernels swapped for twins, one per module
    (stored before it is filled, so kernels of one module that call each other resolve)."""
    key = id(func.__globals__)
    names = _globals.get(key)
    if names is None:
        names = _globals[key] = dict(func.__globals__)
        for name, value in list(names.items()):
            names[name] = _swap(value)
    return names


def _on_disk(kernel: AnyKernel) -> bool:
    """Whether eosma's numba cache folder holds an index for ``kernel`` (then switching costs
    numba's import and a load, not a compile). numba names the index
    ``<file>.<qualname>-<first line>.py<version>.nbi``; if it ever names it otherwise, this says
    False and the longer rent applies."""
    func = kernel.py_func
    code = func.__code__
    pattern = f"{Path(code.co_filename).stem}.{func.__qualname__}-{code.co_firstlineno}.py*.nbi"
    try:
        return next(Path(sys.modules["eosma"].CACHE_FOLDER).rglob(pattern), None) is not None
    except (OSError, KeyError, AttributeError):
        return False


@contextlib.contextmanager
def _forced(mode: str) -> Iterator[None]:
    global _mode
    before, _mode = _mode, mode
    try:
        yield
    finally:
        _mode = before


def compiled_only() -> contextlib.AbstractContextManager[None]:
    """Within the block, tiered kernels run compiled (``eosma warmup``, the benchmarks)."""
    return _forced(COMPILED)


def twins_only() -> contextlib.AbstractContextManager[None]:
    """Within the block, tiered kernels run as their twins (the tests of the identity)."""
    return _forced(TWIN)


def quick(kernel: AnyKernel) -> Callable[..., Any]:
    """``kernel`` when it is compiled in this process, else its twin: for the small kernels
    a tiered solve calls on its way in (target checks), which should neither compile nor
    load anything while the solve runs as Python. A :class:`Tiered` compiles them when it
    switches (its ``then``)."""
    if _mode == AUTO and id(kernel) in _ready:  # the fast path of a warm process
        return kernel
    if not is_kernel(kernel) or _mode == COMPILED:
        return kernel
    if _mode == AUTO and kernel.signatures:
        _ready.add(id(kernel))  # module-level kernels: their ids stay theirs
        return kernel
    return _quiet(twin(kernel))


@functools.cache
def _quiet(func: Callable[..., Any]) -> Callable[..., Any]:
    """``func`` under NumPy's errstate ignore, as compiled kernels run (inf and NaN, no
    warnings)."""
    def run(*args: Any) -> Any:
        with np.errstate(all="ignore"):
            return func(*args)
    return run


class Tiered:
    """``kernel`` called through its twin until compiling pays; see the module text. ``then``
    is called once, when it first runs compiled (to compile the kernels of :func:`quick`)."""

    def __init__(self, kernel: AnyKernel, then: Callable[[], object] | None = None) -> None:
        self.kernel = kernel
        self.then = then
        self.twin_seconds = 0.0
        self._ready = False  # ran compiled: the fast path of a warm process
        self._rent: float | None = None  # LOAD_AFTER_S or COMPILE_AFTER_S, looked up once

    def _twin_serves(self) -> bool:
        if self._ready and _mode == AUTO:
            return False
        kernel = self.kernel
        if not is_kernel(kernel) or _mode == COMPILED:
            return False  # NUMBA_DISABLE_JIT (then it is plain Python already), or forced
        if _mode == TWIN:
            return True
        if kernel.signatures:
            return False  # compiled or loaded in this process
        if self._rent is None:
            self._rent = LOAD_AFTER_S if _on_disk(kernel) else COMPILE_AFTER_S
        return self.twin_seconds < self._rent

    def __call__(self, *args: Any) -> bool:
        """Run the kernel on ``args`` (it writes its outputs into them); returns whether it
        ran compiled."""
        if self._twin_serves():
            t0 = time.perf_counter()
            with np.errstate(all="ignore"):
                twin(self.kernel)(*args)
            self.twin_seconds += time.perf_counter() - t0
            return False
        if self.then is not None:
            then, self.then = self.then, None
            then()
        if isinstance(self.kernel, Kernel):
            self.kernel = self.kernel.compiled()  # calls go to the dispatcher, not through
        self.kernel(*args)
        self._ready = True
        return True
