"""Goals (``solve_ik(..., goals=[...])``) on random targets, checked by pinocchio's FK, and
raced against TRAC-IK's Manip1 and Distance modes, in one process (not a test).

Per robot (``--robots``; the URDFs of :mod:`_peers`, loaded by pinocchio for the check):
targets are the FK of uniform random joints inside the limits (child 0 of
``SeedSequence(--seed)``; eosma's seeds come from child 1, so no solver starts at the answer).

* ``constraints``: per goal set, ``--poses`` targets: position + axis (tool z along the
  target's, roll free); a world box (half-widths 1 cm, its centre 5 mm off the target's
  position on each axis) + an orientation cone (0.1 rad); a
  tool-frame box + an axis cone; position + LookAt (a point 0.4 m along the tool's z).
  Success: pinocchio's FK of q meets the goals to 1e-9 (m, rad) inside the limits; wall time
  per ``solve_ik`` call (median, p95 over the targets); with ``--repeat N`` every target is
  solved N times in turn (the same answer each time) and timed by its fastest call, since
  one pass's median varies by ±20 % from run to run when other jobs share the machine.
* ``costs``: ``--cost-poses`` exact poses with Manipulability, then LimitMargin: success at
  1e-9, and the share of poses whose value is at least the best of ``--random-solutions``
  exact solutions from random starts (``MULTISTART-LM`` with other seeds); TRAC-IK Manip1
  (manipulability) and Distance (its distance mode is closeness to the seed, so it is given
  the mid-range joints as seed; scored by LimitMargin) at eps 1e-9 and 5 ms, scored alike.
  "At least the best" allows 1e-9 relative: a walk's answer holds the constraints to 1e-9,
  which moves a flat optimum's value by about that much; also given at 1e-6 relative, for
  isolated solutions (a 6-joint arm's exact pose), where a 1e-9 pose error moves the joints,
  hence the value, by more near a singularity.

Run (from the repository root, in the venv of :mod:`_peers` with ``pin`` added)::

    /work/venv-bench/bin/python benchmarks/bench_goals.py [--poses 300] [--cost-poses 100] \\
        [--robots panda,iiwa14,xarm7,ur5] [--repeat 7] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import _peers
import numpy as np

from eosma import goals, solve_ik
from eosma.kinematics._kernels import fk_jacobian

TOL = 1e-9


def pin_model(name: str):
    """pinocchio's model of the URDF TRAC-IK reads: (model, data, tip frame id, base frame
    id, the chain's joints' indices in its q, a full q to write into)."""
    import pinocchio as pin

    urdf, base, tip = _peers.tracik_urdf(name)
    model = pin.buildModelFromXML(urdf)
    chain = _peers.get_chain(name)
    names = [model.names[j] for j in range(1, model.njoints)]
    index = [model.joints[model.getJointId(n)].idx_q for n in chain.joint_names] \
        if set(chain.joint_names) <= set(names) else list(range(chain.dof))
    return (model, model.createData(), model.getFrameId(tip), model.getFrameId(base), index,
            np.zeros(model.nq))


def pin_fk(name: str):
    """q → 4×4 pose of the tip by pinocchio, from the same URDF TRAC-IK reads."""
    import pinocchio as pin

    model, data, frame, base_id, index, full = pin_model(name)

    def fk(q):
        full[index] = q  # joints off the chain (fingers) stay at 0
        pin.framesForwardKinematics(model, data, full)
        return (data.oMf[base_id].inverse() * data.oMf[frame]).homogeneous

    return fk


def angle(a, b) -> float:
    return float(np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b)))


def constraint_sets(T: np.ndarray):
    """(name, goals, check(F) -> bool) for one target pose T."""
    p, z = T[:3, 3], T[:3, 2]
    box = np.full(3, 0.01)
    point = p + 0.4 * z
    return [
        ("position + axis", [goals.Position(p), goals.Axis([0, 0, 1], z)],
         lambda F: np.linalg.norm(F[:3, 3] - p) <= TOL and angle(F[:3, 2], z) <= TOL),
        ("box + cone", [goals.Position(p + 0.005, box=box),
                        goals.Orientation(T[:3, :3], cone=0.1)],
         lambda F: (np.abs(p + 0.005 - F[:3, 3]) <= box + TOL).all()
         and np.arccos(np.clip((np.trace(T[:3, :3].T @ F[:3, :3]) - 1) / 2, -1, 1))
         <= 0.1 + 1e-8),
        ("tool box + axis cone", [goals.Position(p, box=box, frame="tool"),
                                  goals.Axis([0, 0, 1], z, cone=0.1)],
         lambda F: (np.abs(F[:3, :3].T @ (p - F[:3, 3])) <= box + TOL).all()
         and angle(F[:3, 2], z) <= 0.1 + TOL),
        ("position + look-at", [goals.Position(p), goals.LookAt(point)],
         lambda F: np.linalg.norm(F[:3, 3] - p) <= TOL
         and angle(F[:3, 2], point - F[:3, 3]) <= TOL),
    ]


def manipulability(chain, q) -> float:
    J = np.empty((6, chain.dof))
    fk_jacobian(chain.frames, chain.joint_types, q, np.empty((3, 4)), J)
    return float(np.sqrt(max(np.linalg.det(J @ J.T), 0.0)))


def margin(chain, q) -> float:
    span = chain.upper - chain.lower
    return float(np.min(np.minimum((q - chain.lower) / span, (chain.upper - q) / span)))


def exact(chain, fk, q, T) -> bool:
    if q is None:
        return False
    F = fk(q)
    return bool(np.linalg.norm(F[:3, 3] - T[:3, 3]) <= TOL
                and _peers.rotation_angle(F, T) <= TOL and chain.within_limits(q))


def stats(times) -> str:
    t = np.array(times) * 1e3
    return f"median {np.median(t):.3f} ms, p95 {np.percentile(t, 95):.3f} ms"


def run_constraints(name, chain, fk, targets, seeds, out, repeat=1):
    warm = constraint_sets(targets[0])
    for _, gs, _ in warm:
        solve_ik(chain, goals=gs, seed=0)
    for k, (label, _, _) in enumerate(warm):
        ok, best = 0, np.full(len(targets), np.inf)
        for rep in range(repeat):  # every target once, then again: each keeps its fastest
            for i, (T, s) in enumerate(zip(targets, seeds, strict=True)):
                _, gs, check = constraint_sets(T)[k]
                t0 = time.perf_counter()
                res = solve_ik(chain, goals=gs, seed=s)
                best[i] = min(best[i], time.perf_counter() - t0)
                if rep == 0:
                    ok += bool(check(fk(res.q)) and chain.within_limits(res.q))
        times = list(best)
        out.append({"robot": name, "goals": label, "success": ok / len(targets), "repeat": repeat,
                    "median_ms": 1e3 * float(np.median(times)),
                    "p95_ms": 1e3 * float(np.percentile(times, 95))})
        print(f"{name:9s} {label:22s} success {ok}/{len(targets)}, {stats(times)}", flush=True)


def run_costs(name, chain, fk, targets, seeds, n_random, out):
    modes = [("Manipulability", goals.Manipulability(), manipulability, "Manip1", None),
             ("LimitMargin", goals.LimitMargin(), margin, "Distance",
              0.5 * (chain.lower + chain.upper))]
    for label, goal, value, tracik_mode, seed_q in modes:
        tracik = _peers.make_tracik(name, solve_type=tracik_mode)
        solve_ik(chain, targets[0], goals=[goal], seed=0)
        ok = wins = near = 0
        times, ratios, trac = [], [], {"ok": 0, "times": [], "values": [], "ours": []}
        rng = np.random.default_rng(seeds[0])
        for i, (T, s) in enumerate(zip(targets, seeds, strict=True)):
            t0 = time.perf_counter()
            res = solve_ik(chain, T, goals=[goal], seed=s)
            times.append(time.perf_counter() - t0)
            good = exact(chain, fk, res.q, T)
            ok += good
            others = [r.q for r in (solve_ik(chain, T, method="MULTISTART-LM",
                                             seed=10**6 + n_random * i + j)
                                    for j in range(n_random)) if r.success]
            best = max(value(chain, q) for q in others)
            wins += good and value(chain, res.q) >= best * (1 - 1e-9)
            near += good and value(chain, res.q) >= best * (1 - 1e-6)
            ratios.append(value(chain, res.q) / best if best > 0 else np.nan)
            q_seed = seed_q if seed_q is not None else chain.random_q(rng)
            t0 = time.perf_counter()
            q = tracik(T, q_seed)
            trac["times"].append(time.perf_counter() - t0)
            if exact(chain, fk, q, T):
                trac["ok"] += 1
                trac["values"].append(value(chain, q))
                trac["ours"].append(value(chain, res.q))
        m = len(targets)
        tv, to = np.array(trac["values"]), np.array(trac["ours"])
        row = {"robot": name, "cost": label, "success": ok / m, "beats_random": wins / m,
               "beats_random_1e-6": near / m,
               "median_ratio_to_best_random": float(np.nanmedian(ratios)),
               "worst_ratio_to_best_random": float(np.nanmin(ratios)),
               "median_ms": 1e3 * float(np.median(times)),
               "p95_ms": 1e3 * float(np.percentile(times, 95)),
               "tracik_mode": tracik_mode, "tracik_success": trac["ok"] / m,
               "tracik_median_ms": 1e3 * float(np.median(trac["times"])),
               "eosma_over_tracik_value": float(np.median(to / tv)) if tv.size else None}
        out.append(row)
        print(f"{name:9s} {label:15s} success {ok}/{m}, ≥ best of {n_random} random exact "
              f"{wins}/{m} (1e-6 relative: {near}/{m}; ratio median "
              f"{row['median_ratio_to_best_random']:.3f}, worst "
              f"{row['worst_ratio_to_best_random']:.3f}), "
              f"{stats(times)} | TRAC-IK {tracik_mode}: {trac['ok']}/{m} at 1e-9, "
              f"{stats(trac['times'])}, eosma/TRAC-IK value (where both exact) "
              f"{row['eosma_over_tracik_value']}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", default="panda,iiwa14,xarm7,ur5")
    ap.add_argument("--poses", type=int, default=300)
    ap.add_argument("--cost-poses", type=int, default=100)
    ap.add_argument("--random-solutions", type=int, default=200)
    ap.add_argument("--sections", default="constraints,costs")
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--repeat", type=int, default=1,
                    help="constraints: solve every target this many times in turn, time each "
                         "by its fastest call (robust to other jobs on a shared machine)")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    out: list[dict] = []
    for name in args.robots.split(","):
        chain, fk = _peers.get_chain(name), pin_fk(name)
        target_ss, solver_ss = np.random.SeedSequence([args.seed, len(name)]).spawn(2)
        count = max(args.poses, args.cost_poses)
        Q = chain.random_q(np.random.default_rng(target_ss), count)
        targets = [chain.fk(q) for q in Q]
        seeds = [int(s) for s in np.random.default_rng(solver_ss).integers(0, 2**63, count)]
        dq = max(np.abs(fk(q) - chain.fk(q)).max() for q in Q[:20])
        print(f"{name}: pinocchio FK against eosma's, max |ΔT| {dq:.1e}")
        if "constraints" in args.sections:
            run_constraints(name, chain, fk, targets[:args.poses], seeds[:args.poses], out,
                            args.repeat)
        if "costs" in args.sections:
            run_costs(name, chain, fk, targets[:args.cost_poses], seeds[:args.cost_poses],
                      args.random_solutions, out)
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
