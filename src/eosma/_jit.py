"""numba on demand: kernels declared with this module's :func:`njit` become numba dispatchers the
first time compiled code is needed (issue 11: a light start).

``import numba`` takes 0.25–0.45 s on a 2-core machine, most of a start-up. ``import eosma`` and
a process's first solves, which run as Python twins (:mod:`eosma._tiers`), need none of it.
So :func:`njit` records each kernel as a :class:`Kernel` (its Python function and numba's
options), and :func:`load_numba` (called by the first call of any kernel) imports numba,
points its disk cache at eosma's folder (:mod:`eosma._cache`), makes every recorded kernel a
numba dispatcher with its options, and puts the dispatchers in place of the records in every
eosma module's namespace and in the kernels' closures. It does the same for the stand-ins
``prange``, ``uint64`` and ``objmode``, so numba then sees its own objects, as if the modules
had imported them from numba. Kernels declared after that are dispatchers at once (inner ones
stay kernels, see below). A :class:`Kernel` that is still held somewhere (a user's module, a
registry) forwards calls and attributes to its dispatcher, ``_numba_type_`` among them, so
numba types it as that dispatcher inside a user's own kernel.

An *inner* kernel (``njit(inner=True)``), a helper that kernels call, compiles without the two
entry points numba gives every function for calls from Python (its ``cpython`` and ``cfunc``
wrappers): unboxing every argument type is much of a small helper's compile. Every helper of
the optimizers is inner: a first EOSMA compile took 0.84–0.97 of the CPU time with the
wrappers, and first compiles of CMA-ES, L-SHADE and DE 0.89–0.93 (side by side, issue 11). The
helpers that eosma's Python code calls keep their wrappers (``archive_update``, ``log_mean``,
the FK and the IK kernels). numba's dispatcher for an inner one would crash the
interpreter if Python called it, so it stays a :class:`Kernel` in every namespace: kernels
compile against the wrapper-less dispatcher (``_numba_type_``), and a call from Python goes to
a second dispatcher with the wrappers, compiled on that first call and not cached (tests and
debugging call helpers so; solves never do). Every kernel's dispatcher, inner or not, types a
call from another kernel by its arguments' types, not their constant values
(:func:`_helper_dispatcher`), so that it compiles once however it is called: the goal solver's
kernels, given ``False`` by one caller and a flag by another, or 10 and a count, compiled
four or five times each before.
"""

from __future__ import annotations

import contextlib
import functools
import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

# stand-ins until numba is loaded; then numba's own
prange: Any = range
uint64: Any = np.uint64


@contextlib.contextmanager
def objmode(**_types: Any) -> Iterator[None]:
    """numba's ``objmode`` block, as plain Python runs it."""
    yield


_lock = threading.RLock()
_kernels: list[Kernel] = []
_dispatcher_type: type | None = None  # numba's, once loaded


class Kernel:
    """A kernel before numba is loaded; calling it (or asking for a numba attribute) loads
    numba, then its dispatcher answers."""

    def __init__(self, func: Callable[..., Any], options: dict[str, Any],
                 inner: bool = False) -> None:
        functools.update_wrapper(self, func)
        self.py_func = func
        self.options = options
        self.inner = inner
        self.dispatcher: Any = None  # what kernels call; without Python entries when inner
        self._python_entry: Any = None

    def make_dispatcher(self) -> None:
        import numba

        options: dict[str, Any] = dict(self.options)
        if self.inner:  # numba's own options, if not in its type stubs
            options.update(no_cpython_wrapper=True, no_cfunc_wrapper=True)
        self.dispatcher = numba.njit(**options)(self.py_func)
        self.dispatcher.__class__ = _helper_dispatcher()  # one compile for any constants

    def compiled(self) -> Any:
        """The numba dispatcher that Python may call (numba loaded on first use)."""
        if self.dispatcher is None:
            load_numba()
        if not self.inner:
            return self.dispatcher
        with _lock:
            if self._python_entry is None:
                import numba

                options = {k: v for k, v in self.options.items() if k != "cache"}
                self._python_entry = numba.njit(**options)(self.py_func)
        return self._python_entry

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.compiled()(*args, **kwargs)

    @property
    def signatures(self) -> list:
        """The compiled signatures (none before numba is loaded)."""
        return [] if self.dispatcher is None else getattr(self.dispatcher, "signatures", [])

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name == "_python_entry":
            raise AttributeError(name)
        if self.dispatcher is None:
            load_numba()
        return getattr(self.dispatcher, name)

    def __repr__(self) -> str:
        return f"<eosma kernel {self.py_func.__qualname__}>"


def _helper_dispatcher() -> type:
    """numba's dispatcher class, but a call from a kernel is typed by its arguments' types, not
    by their constant values: numba compiles a function once more for each constant it is
    given (``Literal[int](0)``, ``Literal[bool](True)``), and a helper called with ``0`` once and
    with a count after (``n_arch = 0`` before a loop) compiled twice (issue 11). A helper's
    code is the same for any value, so one compile serves all."""
    global HelperDispatcher
    if HelperDispatcher is None:
        from numba.core import types
        from numba.core.registry import CPUDispatcher

        class _Helper(CPUDispatcher):
            def get_call_template(self, args: Any, kws: Any) -> Any:
                return super().get_call_template(
                    [types.unliteral(a) for a in args],
                    {k: types.unliteral(v) for k, v in kws.items()})

        _Helper.__name__ = _Helper.__qualname__ = "HelperDispatcher"  # pickled by this name
        HelperDispatcher = _Helper
    return HelperDispatcher


HelperDispatcher: type | None = None  # built by _helper_dispatcher once numba is loaded


def njit(*args: Any, inner: bool = False, **options: Any) -> Any:
    """numba's ``njit`` (``@njit`` or ``@njit(**options)``), deferred as the module says;
    ``inner=True`` for a helper that only kernels call (see the module text)."""
    if args and callable(args[0]) and not options and not inner:
        return _declare(args[0], {}, False)
    return lambda func: _declare(func, options, inner)


def _declare(func: Callable[..., Any], options: dict[str, Any], inner: bool) -> Any:
    with _lock:
        kernel = Kernel(func, options, inner)
        _kernels.append(kernel)  # every eosma kernel, declared before the load or after
        if _dispatcher_type is None:
            return kernel
        kernel.make_dispatcher()
        return kernel if inner else kernel.dispatcher


def is_kernel(value: Any) -> bool:
    """Whether ``value`` is one of eosma's kernels, recorded or a numba dispatcher."""
    return isinstance(value, Kernel) or (_dispatcher_type is not None
                                         and isinstance(value, _dispatcher_type))


def load_numba() -> None:
    """Import numba and make every recorded kernel its dispatcher (see the module text)."""
    global _dispatcher_type, prange, uint64, objmode
    with _lock:
        if _dispatcher_type is not None:
            return
        import numba
        from numba.core.dispatcher import Dispatcher

        from eosma._cache import configure

        configure(sys.modules["eosma"].__version__)  # before any dispatcher exists
        for kernel in _kernels:
            kernel.make_dispatcher()
        swaps = {"prange": (prange, numba.prange), "uint64": (uint64, numba.uint64),
                 "objmode": (objmode, numba.objmode)}
        prange, uint64, objmode = numba.prange, numba.uint64, numba.objmode
        for name, module in list(sys.modules.items()):
            if name == "eosma" or name.startswith("eosma."):
                _swap_names(vars(module), swaps)
        for kernel in _kernels:
            for cell in kernel.py_func.__closure__ or ():
                if isinstance(cell.cell_contents, Kernel) and not cell.cell_contents.inner:
                    cell.cell_contents = cell.cell_contents.dispatcher
        _dispatcher_type = Dispatcher


def _swap_names(space: dict[str, Any], swaps: dict[str, tuple[Any, Any]]) -> None:
    for key, value in list(space.items()):
        if isinstance(value, Kernel):
            if not value.inner:
                space[key] = value.dispatcher
        elif key in swaps and value is swaps[key][0]:
            space[key] = swaps[key][1]
