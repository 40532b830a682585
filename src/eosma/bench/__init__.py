"""Experiment runner: the paper's comparison study as data, run locally or on Dask, stored in
SQLite, summarised in tables and figures.

Modules, one job each: ``spec`` (experiment specs), ``targets`` (random or loaded targets),
``seeds`` (seed streams), ``worker`` (tasks in a worker process), ``executors`` (local
processes or Dask) with ``dask_plugin`` (warm-up on Dask workers), ``runner`` (the run loop),
``store`` (SQLite), ``stats`` (Tables 5/7/8 rows and tests), ``figures``, ``report`` and
``mo_report`` (report files), ``paper_tables`` (the paper's numbers); the commands are
:mod:`eosma.cli.bench`. Nothing heavy is imported here, so ``eosma`` starts fast.
"""

from typing import Any


def __getattr__(name: str) -> Any:
    """A submodule by attribute (``eosma.bench.dask_plugin`` after a bare ``import eosma``):
    it is imported on first use, as ``import eosma.bench.dask_plugin`` would."""
    import importlib
    import importlib.util

    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}"):
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
