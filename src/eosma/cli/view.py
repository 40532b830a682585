"""``eosma view``: the arm in the browser, with a target to drag (:mod:`eosma.view`; needs
``pip install 'eosma[view]'``). Serves until interrupted (Ctrl-C), exit 0."""

from __future__ import annotations

import argparse
import time

from eosma.cli.common import DEFAULT_ROBOT, chain_of
from eosma.cli.io import InputError, file_name, input_file, integer

DEFAULT_PORT = 8080
MAX_PORT = 65535


def add_view_parser(sub) -> None:
    p = sub.add_parser(
        "view", help="the arm in a browser: drag a target, see the IK answer",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Serve a 3-D viewer (viser) on --host:--port and print its address: the "
                    "arm (its URDF's visual meshes,\nor link cylinders), a target gizmo that "
                    "solves IK live from the shown configuration, goal\ntoggles, joint "
                    "sliders, the other IK branches as ghost arms, a --scene with the "
                    "closest pair,\nand a --path from `eosma path` with a time slider. Ctrl-C "
                    "ends it.",
        epilog="examples:\n  eosma view panda\n  eosma view --robot panda --scene table.yml "
               "--port 8081\n  eosma view --urdf arm.urdf --path path-out/path.csv")
    p.add_argument("robot_name", nargs="?", metavar="ROBOT",
                   help=f"built-in robot name (as --robot; default {DEFAULT_ROBOT})")
    p.add_argument("--robot", help="built-in robot name (see `eosma robots`)")
    p.add_argument("--urdf", metavar="FILE", type=file_name,
                   help="use the chain of a URDF file instead, drawn with its visual meshes")
    p.add_argument("--base-link", help="URDF base link (default: the root link)")
    p.add_argument("--tip-link", help="URDF tip link (default: the end of the only branch)")
    p.add_argument("--scene", metavar="FILE", type=file_name,
                   help="obstacles in cuRobo's world YAML, drawn with the closest pair")
    p.add_argument("--path", metavar="FILE", type=file_name,
                   help="the path.csv of `eosma path` for this robot, to play back")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to serve on (default 127.0.0.1: this machine only)")
    p.add_argument("--port", type=integer(0, MAX_PORT), default=DEFAULT_PORT,
                   help=f"port (default {DEFAULT_PORT}; 0: any free port)")
    p.add_argument("--no-shadows", action="store_true",
                   help="draw without shadows (faster in a software renderer)")
    p.set_defaults(func=cmd_view)


def _chain(args: argparse.Namespace):
    if args.robot_name is not None:
        if args.robot is not None or args.urdf is not None:
            raise InputError(f"give the robot once: ROBOT ({args.robot_name}), --robot or "
                             "--urdf")
        args.robot = args.robot_name
    if args.urdf is None:
        return chain_of(args)
    from eosma.collision import load_urdf

    file = input_file(args.urdf, "--urdf")
    if args.robot is not None:
        raise InputError("give either --robot or --urdf, not both")
    try:
        return load_urdf(file, base_link=args.base_link, tip_link=args.tip_link)
    except ValueError as exc:
        raise InputError(f"--urdf {file}: {exc}") from None


def cmd_view(args: argparse.Namespace) -> int:
    from eosma.extras import require

    started = time.perf_counter()
    require("viser", "eosma view")
    chain = _chain(args)
    scene = None
    if args.scene is not None:
        from eosma.collision import Scene

        scene = Scene.from_yaml(input_file(args.scene, "--scene"))
    path = None
    if args.path is not None:
        from eosma.view.path_data import read_path_csv

        try:
            path = read_path_csv(input_file(args.path, "--path"), chain)
        except ValueError as exc:
            raise InputError(f"--path {exc}") from None
    from eosma.view import show

    viewer = show(chain, scene=scene, path=path, urdf=args.urdf, host=args.host,
                  port=args.port, shadows=not args.no_shadows)
    print(f"eosma view: {chain.name} at {viewer.url} (ready in "
          f"{time.perf_counter() - started:.1f} s; Ctrl-C to stop)", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        viewer.stop()
    return 0
