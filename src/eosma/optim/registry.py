"""Name → algorithm registry: one explicit table of built-ins (their modules load on first use,
not at import), the algorithms added by :func:`register_algorithm`, and those that installed
packages declare as ``eosma.algorithms`` entry points (name = the algorithm's name, value
``module:attr`` an :class:`AlgorithmSpec` or :class:`AskTellAlgorithm`), found the first time
the registry is listed or a name is not a built-in."""

from __future__ import annotations

import importlib
import importlib.metadata
import re
import sys
import threading
import warnings
from collections.abc import Callable
from dataclasses import replace

from eosma._jit import is_kernel
from eosma.checks import Param, flag
from eosma.optim.ask_tell import AskTellAlgorithm
from eosma.optim.base import ARCHIVE_SIZE, MAX_ITER_PARAM, MAX_NFEV, TARGET, AlgorithmSpec

# name: (module, attribute, multi-objective?)
_TABLE: dict[str, tuple[str, str, bool]] = {
    "EOSMA": ("eosma.optim.eosma", "EOSMA", False),
    "MOEOSMA": ("eosma.optim.moeosma", "MOEOSMA", True),
    # Table 3 comparison algorithms (scenario 1 and 2) and Table 6's earlier studies
    **{name: (f"eosma.optim.baselines.{name.lower()}", name, False) for name in (
        "SMA", "EO", "MRFO", "MPA", "PFA", "FPA",
        "DE", "CODE", "MTDE", "SASS", "TLBO",
        "GBO", "HHO", "IGWO", "PSOGSA", "PSO", "GWO", "WOA", "QPSO", "ABC", "FA",
    )},
    # strong baselines beyond the paper's study (issue 14): L-SHADE, CMA-ES and its IPOP
    # restarts (one module)
    "L-SHADE": ("eosma.optim.baselines.lshade", "LSHADE", False),
    "CMA-ES": ("eosma.optim.baselines.cmaes", "CMAES", False),
    "IPOP-CMA-ES": ("eosma.optim.baselines.cmaes", "IPOP_CMAES", False),
    # Table 4 multi-objective comparison algorithms, and NSGA-II as a reference
    **{name: (f"eosma.optim.baselines.{module}", attr, True) for name, module, attr in (
        ("MOSMA", "mosma", "MOSMA"), ("MOPSO", "mopso", "MOPSO"), ("MOMPA", "mompa", "MOMPA"),
        ("MOALO", "moalo", "MOALO"), ("MODA", "moda", "MODA"), ("MOGWO", "mogwo", "MOGWO"),
        ("MOMVO", "momvo", "MOMVO"), ("MSSA", "mssa", "MSSA"), ("MOEA/D", "moead", "MOEAD"),
        ("NSGA-II", "nsga2", "NSGA2"),
    )},
}

ENTRY_POINT_GROUP = "eosma.algorithms"
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+/-]*")

Algorithm = AlgorithmSpec | AskTellAlgorithm

_loaded: dict[str, Algorithm] = {}
_registered: dict[str, Algorithm] = {}  # by register_algorithm
_plugins: dict[str, Algorithm] | None = None  # entry points, found on first need
_plugin_errors: dict[str, str] = {}  # entry-point name → why it did not load
_lock = threading.RLock()  # one discovery, one registration at a time
# Other registries' checks of a new algorithm's name (eosma.ik's IK methods: this module knows
# none of them), each raising a ValueError for a name it holds
_name_guards: list[Callable[[str], None]] = []


class AlgorithmLoadError(ImportError):
    """An algorithm that is installed (an entry point) but cannot be loaded."""


def valid_name(name: object, what: str = "an algorithm") -> str:
    """``name`` if it is letters, digits and ``_ . + - /`` (starting with a letter or digit),
    else a ValueError naming ``what`` it names."""
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ValueError(f"{what}'s name must be letters, digits and _ . + - / (starting "
                         f"with a letter or digit), got {name!r}")
    return name


def builtin_name_error(name: str) -> ValueError:
    """The error for a registration that takes the name of one of eosma's own methods."""
    return ValueError(f"{name} is the name of a built-in method of eosma, which cannot be "
                      "replaced; choose another name")


def guard_names(check: Callable[[str], None]) -> None:
    """Have ``check(name)`` vet every algorithm name before it is registered (by
    :func:`register_algorithm` or an entry point): it raises a ValueError for a name that
    another registry holds. The IK-method registry (:mod:`eosma.ik.methods`) adds its own
    here, so that no algorithm takes an IK method's name."""
    with _lock:
        if check not in _name_guards:
            _name_guards.append(check)


def _check_name(name: object) -> str:
    name = valid_name(name)
    if name.upper() in {n.upper() for n in _TABLE}:
        raise builtin_name_error(name)
    for check in _name_guards:
        check(name)
    return name


def _check_algorithm(spec: object) -> Algorithm:
    """``spec`` if it is a well-formed AlgorithmSpec or AskTellAlgorithm, else a clear error."""
    if not isinstance(spec, AlgorithmSpec | AskTellAlgorithm):
        raise TypeError("an algorithm must be an eosma.optim.AlgorithmSpec (a compiled kernel) "
                        "or an eosma.optim.ask_tell.AskTellAlgorithm (a Python optimizer), got "
                        f"{type(spec).__name__}")
    _check_name(spec.name)
    if isinstance(spec, AlgorithmSpec) and not _compiled_kernel(spec.kernel):
        raise TypeError(f"{spec.name}: kernel must be a compiled kernel (decorated with "
                        f"eosma._jit.njit or numba.njit), got {_kind(spec.kernel)}; a Python "
                        "optimizer goes in an eosma.optim.ask_tell.AskTellAlgorithm")
    try:  # every default (pop_size, max_iter, parameters) inside its domain
        spec.resolve(None, {})
    except (TypeError, ValueError) as exc:
        said = str(exc)  # a parameter's check names the algorithm already: not twice
        said = said if said.startswith(f"{spec.name} ") else f"{spec.name}: {said}"
        raise type(exc)(f"{said}; give every parameter a default in its domain") from None
    return spec


def _compiled_kernel(kernel: object) -> bool:
    """Whether ``kernel`` is one of eosma's kernels or a numba dispatcher (numba is imported
    already where a user made one)."""
    if is_kernel(kernel):
        return True
    numba = sys.modules.get("numba")
    if numba is None:
        return False
    from numba.core.dispatcher import Dispatcher

    return isinstance(kernel, Dispatcher)


def _kind(value: object) -> str:
    if callable(value) and hasattr(value, "__code__"):
        return f"the plain Python function {getattr(value, '__qualname__', value)!r}"
    return type(value).__name__


def register_algorithm(spec: Algorithm, *, replace: bool = False) -> None:
    """Add ``spec`` (an :class:`AlgorithmSpec` or an :class:`AskTellAlgorithm`) to the registry
    under ``spec.name``, for ``minimize``, ``minimize_multi``, ``solve_ik(method=...)``,
    ``pareto_ik`` and study specs. Built-in names and IK methods' names (case-insensitive)
    are refused; a name already registered (or installed by an entry point) is replaced only
    with ``replace``."""
    replace = flag(replace, "replace")
    spec = _check_algorithm(spec)
    with _lock:
        plugins = _discover()
        taken = {n.upper(): n for n in (*_registered, *plugins)}.get(spec.name.upper())
        if taken is not None and not replace:
            raise ValueError(f"an algorithm {taken} is already registered; pass replace=True "
                             "to replace it")
        if taken is not None:
            _registered.pop(taken, None)
            plugins.pop(taken, None)
        _registered[spec.name] = spec


def _load_entry_point(ep: importlib.metadata.EntryPoint) -> Algorithm:
    name = _check_name(ep.name)
    spec = _check_algorithm(ep.load())
    if spec.name.upper() != name.upper():
        raise ValueError(f"the entry point is named {name} but its algorithm {spec.name}; "
                         "give both one name")
    return spec


def _discover() -> dict[str, Algorithm]:
    """The algorithms of the ``eosma.algorithms`` entry points, loaded once; one that fails
    is left out with a warning (and its reason kept for :func:`get_algorithm`)."""
    global _plugins
    with _lock:
        if _plugins is not None:
            return _plugins
        found: dict[str, Algorithm] = {}
        for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
            package = ep.dist.name if ep.dist is not None else "an unknown package"
            try:
                spec = _load_entry_point(ep)
                if spec.name.upper() in {n.upper() for n in (*found, *_registered)}:
                    raise ValueError(f"another algorithm is already called {spec.name}")
            except Exception as exc:  # a broken plugin must not break eosma
                why = f"{type(exc).__name__}: {exc}"
                _plugin_errors[ep.name] = (f"the {ENTRY_POINT_GROUP} entry point {ep.name} "
                                           f"({ep.value}) of package {package} failed to load: "
                                           f"{why}")
                warnings.warn(f"eosma: skipping algorithm {ep.name} of package {package}: "
                              f"{why}", RuntimeWarning, stacklevel=2)
                continue
            found[spec.name] = spec
        _plugins = found
        return _plugins


def _extras() -> dict[str, Algorithm]:
    """Registered and entry-point algorithms, by name."""
    return {**_discover(), **_registered}


def algorithm_names(*, multiobjective: bool | None = None, builtin: bool = False) -> list[str]:
    """Registered names (built-ins, then :func:`register_algorithm`'s and the entry points';
    with ``builtin``, eosma's own only), optionally only single- or only multi-objective
    ones."""
    if multiobjective is not None:
        multiobjective = flag(multiobjective, "multiobjective")
    kinds = {n: mo for n, (_, _, mo) in _TABLE.items()}
    if not flag(builtin, "builtin"):
        kinds.update({n: s.multiobjective for n, s in _extras().items()})
    return [n for n, mo in kinds.items() if multiobjective is None or mo == multiobjective]


def get_algorithm(name: str) -> Algorithm:
    """The algorithm registered under ``name`` (case-insensitive)."""
    if not isinstance(name, str):
        raise TypeError(f"method must be a name, got {type(name).__name__}")
    canonical = {n.upper(): n for n in _TABLE}.get(name.upper())
    if canonical is None:
        extras = _extras()
        found = {n.upper(): n for n in extras}.get(name.upper())
        if found is not None:
            return extras[found]
        raise_if_broken(name)
        raise ValueError(f"unknown algorithm {name!r}; available: "
                         f"{', '.join(algorithm_names())}")
    if canonical not in _loaded:
        module, attr, _ = _TABLE[canonical]
        _loaded[canonical] = getattr(importlib.import_module(module), attr)
    return _loaded[canonical]


def raise_if_broken(name: str) -> None:
    """An :class:`AlgorithmLoadError` saying why, when ``name`` is an installed entry point
    that failed to load."""
    _discover()
    broken = {n.upper(): n for n in _plugin_errors}.get(name.upper())
    if broken is not None:
        raise AlgorithmLoadError(f"algorithm {broken} is installed but cannot be used: "
                                 f"{_plugin_errors[broken]}; fix or uninstall that package")


def is_compiled(name: str) -> bool | None:
    """Whether algorithm ``name`` runs as a compiled kernel (False: a Python ask/tell
    optimizer, whose times are not comparable); None when it cannot be loaded here."""
    if name.upper() in {n.upper() for n in _TABLE}:
        return True
    try:
        return get_algorithm(name).compiled
    except (ImportError, ValueError):
        return None


def importable_algorithms(multiobjective: bool, builtin: bool = False
                          ) -> tuple[list[str], list[str]]:
    """(names whose module imports, notes on those skipped) of the registry's single- or
    multi-objective algorithms, the registered and entry-point ones included unless
    ``builtin``. A module that
    is missing (or fails to import), or an entry point that fails to load, is skipped with a
    note (the contract tests take their algorithm lists from here too)."""
    names, notes = [], []
    for name in algorithm_names(multiobjective=multiobjective, builtin=builtin):
        if name in _TABLE:
            try:
                importlib.import_module(_TABLE[name][0])
            except ImportError as exc:
                notes.append(f"{name} skipped: its module {_TABLE[name][0]} cannot be imported "
                             f"({type(exc).__name__}: {exc})")
                continue
        names.append(name)
    if not builtin:
        notes += [f"{name} skipped: {why}" for name, why in _plugin_errors.items()]
    return names, notes


def parameter_table() -> str:
    """``docs/parameters.md``: every built-in algorithm's parameters with their defaults and
    domains, as :meth:`AlgorithmSpec.resolve` checks them (generated, so the docs cannot drift
    from the code)."""
    def row(algo: str, name: str, p: Param) -> str:
        default = "—" if p.default is None else f"{p.default:g}"
        kind = "integer" if p.integer else "real"
        return f"| {algo} | `{name}` | {default} | {kind} {p.interval} | {p.note} |"

    specs = [get_algorithm(name) for name in _TABLE]  # eosma's own: the docs are stable
    iters = {spec.max_iter for spec in specs}
    lines = ["# Algorithm parameters", "",
             "Generated by `eosma.optim.parameter_table()`; regenerate with",
             "`python -c \"from eosma.optim import parameter_table as t; print(t(), end='')\" "
             "> docs/parameters.md`.",
             "A value outside its domain is refused (ValueError; TypeError for a non-number) "
             "before any kernel runs.", "",
             "| Algorithm | Parameter | Default | Domain | Note |", "|---|---|---|---|---|",
             row("all", "max_iter", replace(MAX_ITER_PARAM,
                                            default=iters.pop() if len(iters) == 1 else None)),
             row("all", "max_nfev", MAX_NFEV), row("single-objective", "target_fitness", TARGET),
             row("multi-objective", "archive_size", ARCHIVE_SIZE)]
    for spec in specs:
        lines += [row(spec.name, key, p)
                  for key, p in {"pop_size": spec.pop_domain, **spec.domains}.items()]
    return "\n".join(lines) + "\n"
