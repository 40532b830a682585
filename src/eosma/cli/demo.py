"""``eosma demo`` (the paper's simulation case θ1 → P2-sim, beside its Table 9) and ``eosma
warmup`` (compile ahead of time)."""

from __future__ import annotations

import argparse

import numpy as np

from eosma.paper import Q_REF_PENALTY

# The paper's simulation case ("Simulation and test", Table 9)
DEMO_START_DEG = (45.0, 0.0, 45.0, 0.0, 45.0, 0.0, 0.0)
DEMO_TARGET = (0.50, -0.75, 0.75, 0.0, 0.0, 0.0)  # P2-sim (the simulation's P2), m and rad
PAPER_TABLE9 = {  # joint angles (deg) and distance from θ1 (deg)
    "EOSMA": ((43.506898, -90.0, -90.0, -38.841935, -2.78e-14, 64.745704, 20.589333), 185.6794),
    "SMA": ((-0.014719, -90.0, -90.0, 24.224333, 2.93e-12, 53.065842, 12.725225), 184.2310),
    "EO": ((-174.758930, -86.555831, 79.782405, -18.741263, 10.776619, -51.677450,
            -14.648226), 247.7969),
}


def _demo_matrix() -> np.ndarray:
    """P2 with the one rotation Rx(0)·Ry(0)·Rz(0) (the identity), for EOSMA-LM."""
    T = np.eye(4)
    T[:3, 3] = DEMO_TARGET[:3]
    return T


def cmd_warmup(args: argparse.Namespace) -> int:
    import eosma
    from eosma.progress import progress_bar
    from eosma.warmup import warmup

    with progress_bar("{task.fields[last]}") as bar:
        task = bar.add_task("compiling", total=None, last="")
        times = warmup(everything=args.all, on_task=lambda name, done, total: bar.update(
            task, completed=done, total=total, last=name))
    total = sum(t for _, t in times)
    print(f"{len(times)} compiled paths ready in {total:.1f} s; cache: {eosma.CACHE_FOLDER}")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    from eosma.ik import solve_ik
    from eosma.kinematics import euler_eq26, get_robot
    from eosma.precompile import cached
    from eosma.precompile import start as start_precompile

    cold = not cached("eosma.eosma_kernel")  # before the second process starts filling it
    start_precompile("EOSMA")  # the kernel's helpers on a second core, if not cached
    chain = get_robot("paper7dof")
    start = np.deg2rad(DEMO_START_DEG)
    T0 = chain.fk(start)
    print("eosma demo: the paper's simulation case (Yin et al. 2022, 'Simulation and test')")
    print(f"  start θ1 = {DEMO_START_DEG} deg  →  P1-sim = "
          f"{np.round(T0[:3, 3] * 100, 6).tolist()} cm, "
          f"{np.round(np.rad2deg(euler_eq26(T0)), 6).tolist()} deg")
    print("  target P2-sim = (50, -75, 75) cm, (0, 0, 0) deg (the paper's P2 of its "
          "simulation, Table 9)")
    print("  eosma EOSMA:    the paper's method, scenario 2, with the paper's joint-change "
          "penalty w·‖θ − θ1‖²\n                  (Eq. 31, w = 1e-15) so that of the "
          "solutions it prefers the one nearest θ1")
    print("  eosma EOSMA-LM: eosma's hybrid, the rotation Rx(0)·Ry(0)·Rz(0) = I, closest solution "
          "by null-space descent towards θ1")
    if cold:  # a warm cache loads it in well under a second: no note then
        print("  (compiling the paper's EOSMA, once: about 7–15 s on 2 cores; later runs load "
              "it)", flush=True)
    runs = [("EOSMA", solve_ik(chain, DEMO_TARGET, mode="pose", method="EOSMA", metric="euler",
                               seed=args.seed, penalty=Q_REF_PENALTY, q_ref=start)),
            ("EOSMA-LM", solve_ik(chain, _demo_matrix(), mode="pose", seed=args.seed,
                                  q_ref=start))]
    print()
    print(f"  {'':<16}" + "".join(f"{'θ' + str(i + 1) + ' (°)':>12}" for i in range(7))
          + f"{'dist. (°)':>10}{'pos err (m)':>13}{'rot err (rad)':>14}{'time (ms)':>10}")
    for name, res in runs:
        q_deg = np.rad2deg(res.q)
        distance = float(np.linalg.norm(q_deg - np.asarray(DEMO_START_DEG)))
        print(f"  {'eosma ' + name:<16}" + "".join(f"{v:12.6f}" for v in q_deg)
              + f"{distance:10.4f}{res.position_error:13.2e}{res.rotation_error:14.2e}"
              + f"{res.time_s * 1e3:10.1f}")
    for name, (q_deg, distance) in PAPER_TABLE9.items():
        print(f"  {'paper ' + name:<16}" + "".join(f"{v:12.6f}" for v in q_deg)
              + f"{distance:10.4f}")
    print("  dist. (°): ‖θ − θ1‖, the Euclidean distance of the answer's joint angles from the "
          "start θ1, in degrees (Table 9's last column)")
    print()
    for name, res in runs:
        print(f"  {name}: {'success' if res.success else 'FAILED'} ({res.reason}); "
              f"{res.nfev} evaluations, {res.restarts} restarts, seed {res.seed}")
    return 0 if all(res.success for _, res in runs) else 1
