"""``eosma check``: the signed distances of one joint vector to a scene and to itself, the
closest pair, and the pairs in collision (exit 1 when any pair is closer than --margin)."""

from __future__ import annotations

import argparse

from eosma.cli.common import DEFAULT_ROBOT, joint_values
from eosma.cli.io import InputError, input_file, json_text, note


def _chain(args: argparse.Namespace):
    """The chain with its collision geometry: ``--robot`` (panda, iiwa14) or ``--urdf``."""
    from eosma.collision import load_urdf
    from eosma.kinematics import get_robot

    if args.urdf is None:
        for option, value in (("--base-link", args.base_link), ("--tip-link", args.tip_link),
                              ("--srdf", args.srdf)):
            if value is not None:
                raise InputError(f"{option} goes with --urdf")
        chain = get_robot(DEFAULT_ROBOT if args.robot is None else args.robot)
        from eosma.collision.builtin import builtin_geometry

        if builtin_geometry(chain) is None:
            raise InputError(f"robot {chain.name!r} has no collision geometry: give --robot "
                             "panda or iiwa14, or --urdf FILE with <collision> elements")
        return chain
    if args.robot is not None:
        raise InputError("give either --robot or --urdf, not both")
    srdf = None if args.srdf is None else input_file(args.srdf, "--srdf")
    chain = load_urdf(input_file(args.urdf, "--urdf"), base_link=args.base_link,
                      tip_link=args.tip_link, srdf=srdf)
    if chain.geometry is None:
        raise InputError(f"--urdf {args.urdf}: no <collision> elements on the chain's links")
    return chain


def cmd_check(args: argparse.Namespace) -> int:
    from eosma.collision import CollisionModel, Scene

    chain = _chain(args)
    q = joint_values(args.q, "--q", chain, args.angle_unit)
    if not args.margin >= 0.0:
        raise InputError(f"--margin must be ≥ 0 (m), got {args.margin}")
    scene = None if args.scene is None else Scene.from_yaml(input_file(args.scene, "--scene"))
    model = CollisionModel(chain, scene, self_collision=not args.no_self,
                           ignore_world=tuple(args.ignore_world or ()))
    rep = model.distances(q)
    close = rep.colliding(args.margin)
    if not chain.within_limits(q):
        note(f"q lies outside {chain.name}'s joint limits")
    if args.json:
        print(json_text({"min_distance": rep.min_distance, "closest": rep.closest,
                         "margin": args.margin, "pairs": len(rep.pairs),
                         "in_collision": [{"link": a, "other": b, "distance": d}
                                          for a, b, d in close],
                         "distances": [{"link": a, "other": b, "distance": float(d)}
                                       for (a, b), d in zip(rep.pairs, rep.values,
                                                            strict=True)]}))
        return 1 if close else 0
    if rep.closest is None:
        print("no pairs to check (no scene, and --no-self)")
        return 0
    link, other = rep.closest
    print(f"{len(rep.pairs)} pairs; smallest distance {rep.min_distance:.9g} m: "
          f"{link} – {other}")
    if not close:
        print(f"no pair closer than {args.margin:g} m")
        return 0
    print(f"{len(close)} pair(s) closer than {args.margin:g} m:")
    for a, b, d in close[:args.show]:
        print(f"  {a} – {b}: {d:.9g} m")
    if len(close) > args.show:
        print(f"  … and {len(close) - args.show} more (--show N)")
    return 1
