"""Optional parts of eosma and the extras that install them: figures need matplotlib
(``pip install 'eosma[plot]'``), Dask clusters need distributed (``'eosma[dask]'``), URDF files
need yourdfpy (``'eosma[urdf]'``), the browser viewer needs viser (``'eosma[view]'``). Solving,
the study runner on local cores and every table need none of them."""

from __future__ import annotations

import importlib.util

EXTRA_OF = {"matplotlib": "plot", "distributed": "dask", "yourdfpy": "urdf", "viser": "view"}


class MissingExtraError(ImportError):
    """An optional package that a command needs is not installed; the message says which extra
    brings it."""


def require(module: str, purpose: str) -> None:
    """Raise :class:`MissingExtraError` unless ``module`` can be imported; call it before any work
    that ends in needing it."""
    if importlib.util.find_spec(module) is None:
        raise MissingExtraError(f"{purpose} needs {module}: "
                                f"pip install 'eosma[{EXTRA_OF[module]}]'")


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed), imported on first use."""
    require("matplotlib", "drawing figures")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
