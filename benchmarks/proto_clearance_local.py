"""Prototype for goals.Clearance's local phase (issue 27): which way should Levenberg–Marquardt
treat the distance rows? Measured here, in plain Python around eosma's compiled FK and
distance kernels (so times are not the compiled solver's; steps and success are the point).

Protocol (cuRobo's IK benchmark): targets are FK of random joint vectors whose every pair
(world and self) is at least 2 cm apart; success: position and angle errors ≤ 1e-9, every
pair ≥ ``--margin`` (1 cm), joints inside their limits; up to ``--starts`` random starts per
target, a start that ends in collision counts as a failure and the next one runs.

- ``reject``: pose LM only, then the clearance test (what MoveIt's rejection sampling does).
- ``penalty``: pose rows plus one row w·min(0, d − margin − δ) per pair within δ of the margin
  (a hinge: it vanishes once the pair is δ clear, so the pose rows alone finish the solve).
- ``active``: the pose LM step, then projected onto the linearised pairs within δ
  (d + ∇d·dq ≥ margin + δ/2), an active set grown from the most violated row.

    NUMBA_NUM_THREADS=1 PYTHONPATH=src python benchmarks/proto_clearance_local.py
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import eosma
from eosma.collision import CollisionModel, Scene
from eosma.kinematics._kernels import fk_jacobian

DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "curobo"


def shelf_scene() -> Scene:
    """cuRobo's collision_test (a table and a box) and a shelf in front of the Panda."""
    s = Scene.from_yaml(DATA / "collision_test.yml")
    s.add_box("shelf_low", (0.3, 0.8, 0.02), [0.6, 0.0, 0.25, 1, 0, 0, 0])
    s.add_box("shelf_high", (0.3, 0.8, 0.02), [0.6, 0.0, 0.6, 1, 0, 0, 0])
    s.add_box("shelf_back", (0.02, 0.8, 0.8), [0.76, 0.0, 0.4, 1, 0, 0, 0])
    s.add_cylinder("post", 0.03, 0.8, [0.45, 0.42, 0.4, 1, 0, 0, 0])
    return s


def pose_rows(chain, q, target):
    T, J = np.empty((3, 4)), np.empty((6, chain.dof))
    fk_jacobian(chain.frames, chain.joint_types, np.ascontiguousarray(q), T, J)
    R, R0 = T[:, :3], target[:3, :3]
    e = np.empty(6)
    e[:3] = target[:3, 3] - T[:, 3]
    e[3:] = 0.5 * sum(np.cross(R[:, i], R0[:, i]) for i in range(3))
    perr = float(np.linalg.norm(e[:3]))
    c = np.clip((np.trace(R.T @ R0) - 1) / 2, -1, 1)
    angle = float(np.arccos(c)) if c < 1 - 1e-12 else float(np.linalg.norm(e[3:]))
    return e, J, perr, angle


def solve(chain, model, target, q, strategy, margin, delta=0.005, w=10.0, iters=200):
    lam = 1e-2
    for it in range(iters):
        e, J, perr, angle = pose_rows(chain, q, target)
        rep = model.distances(q, gradient=strategy != "reject")
        if perr <= 1e-9 and angle <= 1e-9:
            return q, it, rep.min_distance
        near = np.flatnonzero(rep.values < margin + delta) if strategy != "reject" else []
        A, b = J, e
        if strategy == "penalty" and len(near):
            A = np.vstack([J, w * rep.gradient[near]])
            b = np.r_[e, -w * np.minimum(0.0, rep.values[near] - margin - delta)]
        dq = np.linalg.solve(A.T @ A + lam * lam * np.eye(chain.dof), A.T @ b)
        if strategy == "active" and len(near):
            G, need = rep.gradient[near], margin + 0.5 * delta - rep.values[near]
            rows: list[int] = []
            for _ in range(6):
                slack = G @ dq - need
                worst = int(np.argmin(slack))
                if slack[worst] >= -1e-12 or worst in rows:
                    break
                rows.append(worst)
                Ga = G[rows]
                dq = dq + np.linalg.pinv(Ga, rcond=1e-10) @ (need[rows] - Ga @ dq)
        q_new = np.clip(q + dq, chain.lower, chain.upper)
        e_new = pose_rows(chain, q_new, target)[0]
        if np.linalg.norm(e_new) < np.linalg.norm(e) or strategy != "reject":
            q, lam = q_new, max(lam / 3, 1e-5)
        else:
            lam = min(lam * 4, 1e4)
    e, J, perr, angle = pose_rows(chain, q, target)
    return q, iters, model.distances(q).min_distance if perr <= 1e-9 and angle <= 1e-9 else (
        -np.inf)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--targets", type=int, default=100)
    p.add_argument("--starts", type=int, default=8)
    p.add_argument("--margin", type=float, default=0.01)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    chain = eosma.get_robot("panda")
    scene = shelf_scene()
    model = CollisionModel(chain, scene, ignore_world=("panda_link0", "panda_link1"))
    rng = np.random.default_rng(args.seed)
    targets = []
    while len(targets) < args.targets:
        q = chain.random_q(rng)
        if model.distances(q).min_distance >= 0.02:
            targets.append(chain.fk(q))
    print(f"Panda, {scene!r} + 28 self pairs, {args.targets} targets (FK of joint vectors "
          f"≥ 2 cm clear), margin {args.margin} m, up to {args.starts} random starts each")
    for strategy in ("reject", "penalty", "active"):
        srng = np.random.default_rng(args.seed + 1000)
        ok, starts_used, steps, t0 = 0, [], [], time.perf_counter()
        for target in targets:
            for k in range(args.starts):
                q, it, clear = solve(chain, model, target, chain.random_q(srng), strategy,
                                     args.margin)
                steps.append(it)
                if clear >= args.margin and chain.within_limits(q):
                    ok += 1
                    starts_used.append(k + 1)
                    break
        spent = time.perf_counter() - t0
        print(f"  {strategy:8s} success {ok / len(targets):6.1%}, starts per success "
              f"{np.mean(starts_used) if starts_used else float('nan'):.2f}, LM steps per "
              f"start median {np.median(steps):.0f}, {spent:.1f} s (Python loop)")


if __name__ == "__main__":
    main()
