"""``eosma.view``: the arm in a browser, with a target to drag (``pip install 'eosma[view]'``,
viser). :func:`show` serves it; ``eosma view`` is the same from the command line.

One module a job: :mod:`~eosma.view.state` the viewer's state and what changes it (no browser
needed), :mod:`~eosma.view.path_data` paths to play back, :mod:`~eosma.view.arm` the arm's
drawing, :mod:`~eosma.view.scene_draw` the obstacles and the closest pair,
:mod:`~eosma.view.server` the server and its panels. Importing :mod:`eosma.view` loads no
viser; :func:`show` does.
"""

from __future__ import annotations

from typing import Any

__all__ = ["show"]


def show(robot: Any, q: Any = None, target: Any = None, scene: Any = None, path: Any = None,
         *, urdf: Any = None, host: str = "127.0.0.1", port: int = 8080,
         shadows: bool = True) -> Any:
    """Serve the viewer of ``robot`` (a built-in name or a :class:`~eosma.Chain`, e.g. of
    :func:`eosma.load_urdf`, or a URDF file) and return it, running; its
    ``server`` is the :class:`viser.ViserServer`, ``url`` its address, ``state`` the
    :class:`~eosma.view.state.ViewerState`, and ``stop()`` ends it.

    ``q``: the joints shown first; ``target``: a 4×4 pose solved first; ``scene``: an
    :class:`eosma.Scene`, drawn with the closest pair and the clearance; ``path``: a
    :class:`~eosma.PathResult`, (K, n) joints or the ``path.csv`` of ``eosma path``, played
    back with a time slider. ``urdf``: the URDF file of a Chain, whose visual meshes are
    drawn (a robot given as a file draws its own). ``port=0`` takes any free port; a port in
    use is an OSError. ``shadows=False`` draws without shadows (faster in a software renderer)."""
    from eosma.view.server import Viewer

    return Viewer(robot, q=q, target=target, scene=scene, path=path, urdf=urdf, host=host,
                  port=port, shadows=shadows)
