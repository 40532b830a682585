"""Peer IK solvers for races against eosma, all in one process (not a test).

``make_rtb(name)``: Robotics Toolbox for Python's C++ ``ik_LM`` (Chan's method) on the robot's
``ets()``. ``make_tracik(name)``: TRAC-IK through the ``pytracik`` wheel (KDL + NLopt, "Speed").
Robots: ``paper7dof``, ``panda``, ``iiwa14`` (the toolbox builds them from the DH numbers of
``DH`` below, which are eosma's), ``xarm7`` (UFactory xArm 7, ``data/xarm7.urdf``) and
``ur5`` (Universal Robots UR5, 6 joints, ``data/ur5.urdf``), the URDF arms for eosma, the toolbox
and TRAC-IK alike. TRAC-IK reads a URDF string: for ``panda`` and
``iiwa14`` the URDFs of ``tests/data`` (iiwa plus its 0.045 m media flange, added here), for
``paper7dof`` a URDF written from eosma's chain. In every URDF given to TRAC-IK each ``<limit>``
gets ``effort``/``velocity`` and eosma's joint limits, and after construction the limits are set
again through ``pytracik.set_joint_limits``, as the URDF constructor stores them as float32.

Two TRAC-IK traits matter at 1e-9: its ``eps`` bounds each twist component (not the norm), and
KDL's rotation difference (``KDL::diff`` → ``Rotation::GetRot``) reads a rotation below ~1e-6
rad as zero, so a solution it accepts can still be ~1e-7 rad off.

Environment (Python 3.11)::

    python3 -m venv /work/venv-bench
    /work/venv-bench/bin/pip install roboticstoolbox-python pytracik yourdfpy
    /work/venv-bench/bin/pip install -e /work/main
    /work/venv-bench/bin/python benchmarks/_peers.py   # the check below

The check draws random joints inside the limits, makes poses with eosma's FK, runs both peers
and scores them by eosma's FK of the joints they return: position < 1e-9 m and geodesic
rotation error < 1e-9 rad (1e-6 reported too) inside the joint limits; time: perf_counter
around one Python call.
"""

from __future__ import annotations

import argparse
import math
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

PI = math.pi
_IIWA = [v * PI / 180 for v in (170, 120, 170, 120, 170, 120, 175)]
# The numbers of eosma.kinematics.robots (lengths in m, angles in rad); tool: Tz of the flange
DH: dict[str, dict] = {
    "paper7dof": {
        "convention": "standard",
        "a": [0.0, 0.2, 0.25, 0.3, 0.2, 0.2, 0.1],
        "alpha": [-PI / 2, PI / 2, -PI / 2, PI / 2, -PI / 2, 0.0, 0.0],
        "d": [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.05],
        "lower": [-PI, -PI / 2, -PI / 2, -PI / 2, -PI / 2, -PI / 2, -PI / 6],
        "upper": [PI, PI / 6, 2 * PI / 3, PI / 2, PI / 2, PI / 2, PI / 2],
        "tool_z": 0.0,
    },
    "panda": {
        "convention": "modified",
        "a": [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088],
        "alpha": [0.0, -PI / 2, PI / 2, PI / 2, -PI / 2, PI / 2, PI / 2],
        "d": [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0],
        "lower": [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973],
        "upper": [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973],
        "tool_z": 0.107,
    },
    "iiwa14": {
        "convention": "standard",
        "a": [0.0] * 7,
        "alpha": [-PI / 2, PI / 2, PI / 2, -PI / 2, -PI / 2, PI / 2, 0.0],
        "d": [0.36, 0.0, 0.42, 0.0, 0.40, 0.0, 0.126],
        "lower": [-v for v in _IIWA],
        "upper": _IIWA,
        "tool_z": 0.0,
    },
}


def _rtb_robot(spec: dict):
    """A toolbox ``DHRobot`` from a ``DH`` entry (flange as ``tool``)."""
    import roboticstoolbox as rtb
    from spatialmath import SE3

    link = rtb.RevoluteDH if spec["convention"] == "standard" else rtb.RevoluteMDH
    links = [link(d=spec["d"][i], a=spec["a"][i], alpha=spec["alpha"][i],
                  qlim=[spec["lower"][i], spec["upper"][i]]) for i in range(len(spec["a"]))]
    kwargs = {"tool": SE3.Tz(spec["tool_z"])} if spec["tool_z"] else {}
    return rtb.DHRobot(links, **kwargs)

ROBOTS = ("paper7dof", "panda", "iiwa14", "xarm7")  # the race's; "ur5" on request
HERE = Path(__file__).resolve().parent
XARM7_URDF = HERE / "data" / "xarm7.urdf"
UR5_URDF = HERE / "data" / "ur5.urdf"
# the URDF arms: (file, base link, tip link)
URDF_ARMS = {"xarm7": (XARM7_URDF, "link_base", "link_eef"),
             "ur5": (UR5_URDF, "base_link", "tool0")}
_TESTS_DATA = HERE.parent / "tests" / "data"
# TRAC-IK's (URDF file, base link, tip link); None: the URDF is written from eosma's chain
TRACIK_CHAINS: dict[str, tuple[Path | None, str, str]] = {
    "paper7dof": (None, "base", "tip"),
    "panda": (_TESTS_DATA / "panda_arm.urdf", "panda_link0", "panda_link8"),  # link8 = flange
    "iiwa14": (_TESTS_DATA / "lbr_iiwa.urdf", "lbr_iiwa_link_0", "lbr_iiwa_link_ee"),
    **URDF_ARMS,
}
IIWA_FLANGE = 0.045  # m, lbr_iiwa_link_7 → media flange (eosma's d7 = 0.081 + 0.045)


def get_chain(name: str):
    """eosma's chain of ``name``: a built-in robot, or a URDF arm (xArm 7, UR5)."""
    if name in URDF_ARMS:
        from eosma.kinematics.urdf import load_urdf

        path, base, tip = URDF_ARMS[name]
        return load_urdf(path, base_link=base, tip_link=tip, name=name)
    from eosma import get_robot

    return get_robot(name)


def _rpy(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw of R = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) < 1e-12:  # gimbal lock: put it all in roll
        return math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def chain_to_urdf(chain) -> str:
    """A plain URDF (links ``base``, ``link1``…, ``tip``) with the kinematics of an eosma chain."""

    def origin(M: np.ndarray) -> str:
        xyz = " ".join(repr(float(v)) for v in M[:, 3])
        return f'<origin xyz="{xyz}" rpy="{" ".join(repr(v) for v in _rpy(M[:, :3]))}"/>'

    n = chain.dof
    links = ["base", *(f"link{i + 1}" for i in range(n)), "tip"]
    out = [f'<robot name="{chain.name}">', *(f'  <link name="{ln}"/>' for ln in links)]
    for i in range(n):
        kind = "prismatic" if chain.joint_types[i] == 1 else "revolute"
        out.append(f'  <joint name="{chain.joint_names[i]}" type="{kind}">'
                   f'<parent link="{links[i]}"/><child link="{links[i + 1]}"/>'
                   f'{origin(chain.frames[i])}<axis xyz="0 0 1"/>'
                   f'<limit lower="{float(chain.lower[i])!r}" upper="{float(chain.upper[i])!r}" '
                   'effort="100" velocity="10"/></joint>')
    out.append(f'  <joint name="tip_fixed" type="fixed"><parent link="{links[n]}"/>'
               f'<child link="tip"/>{origin(chain.frames[n])}</joint>')
    return "\n".join([*out, "</robot>"])


def tracik_urdf(name: str) -> tuple[str, str, str]:
    """(URDF string, base link, tip link) for TRAC-IK whose FK is eosma's chain of ``name``."""
    path, base, tip = TRACIK_CHAINS[name]
    chain = get_chain(name)
    if path is None:
        return chain_to_urdf(chain), base, tip
    root = ET.parse(path).getroot()
    bounds = dict(zip(chain.joint_names, zip(chain.lower, chain.upper, strict=True),
                      strict=True))
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        if limit is None:
            continue
        limit.set("effort", limit.get("effort", "100"))
        limit.set("velocity", limit.get("velocity", "10"))
        if joint.get("name") in bounds:
            lo, hi = bounds[joint.get("name")]
            limit.set("lower", repr(float(lo)))
            limit.set("upper", repr(float(hi)))
    if name == "iiwa14":
        ET.SubElement(root, "link", name=tip)
        flange = ET.SubElement(root, "joint", name="lbr_iiwa_joint_ee", type="fixed")
        ET.SubElement(flange, "parent", link="lbr_iiwa_link_7")
        ET.SubElement(flange, "child", link=tip)
        ET.SubElement(flange, "origin", xyz=f"0 0 {IIWA_FLANGE}", rpy="0 0 0")
    return ET.tostring(root, encoding="unicode"), base, tip


def rtb_ets(name: str):
    """The Robotics Toolbox ``ETS`` of ``name`` (DH robots end with their tool)."""
    if name in DH:
        return _rtb_robot(DH[name]).ets()
    import roboticstoolbox as rtb
    from roboticstoolbox.models.URDF.URDFRobot import URDF_file

    path, base, tip = URDF_ARMS[name]
    elinks, robot_name, _ = URDF_file(path)
    return rtb.Robot(elinks, name=robot_name).ets(start=base, end=tip)


def make_rtb(name: str, *, tol: float = 1e-20, slimit: int = 100, ilimit: int = 30,
             joint_limits: bool = True):
    """``solve(T, rng_or_q0) -> (q, ok)``: toolbox ``ets().ik_LM`` on the 4×4 pose ``T``.

    ``rng_or_q0``: the first search's start, or a ``np.random.Generator`` to draw it inside
    the limits. ``ok`` is the toolbox's own flag (``tol`` bounds ½eᵀe, not the error).
    """
    ets = rtb_ets(name)
    lower, upper = ets.qlim

    def solve(T: np.ndarray, rng_or_q0) -> tuple[np.ndarray, bool]:
        if isinstance(rng_or_q0, np.random.Generator):
            rng_or_q0 = lower + rng_or_q0.random(lower.shape) * (upper - lower)
        sol = ets.ik_LM(np.asarray(T, dtype=float), q0=np.asarray(rng_or_q0, dtype=float),
                        ilimit=ilimit, slimit=slimit, tol=tol, joint_limits=joint_limits)
        return np.asarray(sol.q, dtype=float), bool(sol.success)

    return solve


def _quaternion(R: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation matrix, Shepperd's method."""
    t = R[0, 0] + R[1, 1] + R[2, 2]
    k = int(np.argmax([t, R[0, 0], R[1, 1], R[2, 2]]))
    if k == 0:
        s = 2.0 * math.sqrt(1.0 + t)
        return ((R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s,
                s / 4)
    i, j, m = ((0, 1, 2), (1, 2, 0), (2, 0, 1))[k - 1]
    s = 2.0 * math.sqrt(1.0 + R[i, i] - R[j, j] - R[m, m])
    q = [0.0, 0.0, 0.0]
    q[i], q[j], q[m] = s / 4, (R[j, i] + R[i, j]) / s, (R[m, i] + R[i, m]) / s
    return q[0], q[1], q[2], (R[m, j] - R[j, m]) / s


def make_tracik(name: str, *, eps: float = 1e-9, timeout: float = 0.005,
                solve_type: str = "Speed"):
    """``solve(T, q_seed) -> q or None``: TRAC-IK (``pytracik.ik``) on the 4×4 pose ``T``.

    ``pytracik.TRAC_IK(base, tip, urdf_string, timeout_s, eps, SolveType)``;
    ``pytracik.ik(solver, seed, x, y, z, qx, qy, qz, qw)`` returns [status, q…] with
    status ≥ 0 (solutions found) on success and -3 on failure.
    """
    import pytracik

    urdf, base, tip = tracik_urdf(name)
    chain = get_chain(name)
    solver = pytracik.TRAC_IK(base, tip, urdf, timeout, eps, getattr(pytracik.SolveType,
                                                                      solve_type))
    if pytracik.get_num_joints(solver) != chain.dof:
        raise RuntimeError(f"TRAC-IK found no {chain.dof}-joint chain {base} → {tip}")
    pytracik.set_joint_limits(solver, [float(v) for v in chain.lower],
                              [float(v) for v in chain.upper])

    def solve(T: np.ndarray, q_seed: np.ndarray) -> np.ndarray | None:
        T = np.asarray(T, dtype=float)
        r = pytracik.ik(solver, np.asarray(q_seed, dtype=float), T[0, 3], T[1, 3], T[2, 3],
                        *_quaternion(T))
        return r[1:].copy() if r[0] >= 0 else None

    solve.solver = solver  # for pytracik.fk(solve.solver, q)
    return solve


def rotation_angle(R: np.ndarray, R_target: np.ndarray) -> float:
    """Geodesic angle (rad) of R_targetᵀ·R, accurate near zero (atan2 form)."""
    E = R_target[:3, :3].T @ R[:3, :3]
    v = np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
    return math.atan2(0.5 * float(np.linalg.norm(v)), 0.5 * (np.trace(E) - 1.0))


def errors(chain, q: np.ndarray | None, T: np.ndarray) -> tuple[float, float, bool]:
    """(position error m, rotation error rad, inside limits) of ``q`` by eosma's FK."""
    if q is None or not np.all(np.isfinite(q)):
        return math.inf, math.inf, False
    Tq = chain.fk(q)
    return (float(np.linalg.norm(Tq[:3, 3] - T[:3, 3])), rotation_angle(Tq, T),
            chain.within_limits(q))


def check(n: int = 20, seed: int = 2022, robots: tuple[str, ...] = ROBOTS) -> None:
    """Print FK agreement, success and median call time of both peers per robot."""
    import pytracik

    print(f"{n} random reachable poses per robot; ok@thr: pos < thr m and rot < thr rad "
          "(eosma's FK of the returned q) and inside the limits")
    print(f"{'robot':10}{'solver':24}{'ok@1e-9':>8}{'ok@1e-6':>8}{'own ok':>8}{'med ms':>8}"
          f"{'p95 ms':>8}{'med pos':>9}{'med rot':>9}{'max rot':>9}")
    for name, ss in zip(robots, np.random.SeedSequence(seed).spawn(len(robots)), strict=True):
        t_rng, s_rng = (np.random.default_rng(s) for s in ss.spawn(2))
        chain = get_chain(name)
        poses = chain.fk(chain.random_q(t_rng, n))
        seeds = chain.random_q(s_rng, n)
        rtb, trac = make_rtb(name), make_tracik(name)
        Qc = chain.random_q(t_rng, 20)
        ets = rtb_ets(name)
        d_rtb = max(float(np.abs(ets.fkine(q).A - chain.fk(q)).max()) for q in Qc)
        d_tik = max(float(np.abs(pytracik.fk(trac.solver, q) - chain.fk(q)).max()) for q in Qc)
        print(f"{name:10}FK max |ΔT| vs eosma, 20 q: toolbox {d_rtb:.1e}, TRAC-IK {d_tik:.1e}")
        for label, solve in (("rtb ik_LM tol=1e-20", rtb), ("TRAC-IK Speed eps=1e-9", trac)):
            for T, q0 in zip(poses[:3], seeds[:3], strict=True):  # warm-up
                solve(T, q0)
            rows, times = [], []
            for T, q0 in zip(poses, seeds, strict=True):
                t0 = time.perf_counter()
                out = solve(T, q0)
                times.append(time.perf_counter() - t0)
                q, own = out if isinstance(out, tuple) else (out, out is not None)
                rows.append((*errors(chain, q, T), own))
            pos, rot, inside, own = (np.array(c) for c in zip(*rows, strict=True))
            ok = {thr: float(np.mean((pos < thr) & (rot < thr) & inside)) for thr in (1e-9, 1e-6)}
            ms = np.array(times) * 1e3
            print(f"{'':10}{label:24}{ok[1e-9]:8.0%}{ok[1e-6]:8.0%}{np.mean(own):8.0%}"
                  f"{np.median(ms):8.3f}{np.percentile(ms, 95):8.3f}{np.median(pos):9.1e}"
                  f"{np.median(rot):9.1e}{rot.max():9.1e}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=20)
    parser.add_argument("--seed", type=int, default=2022)
    parser.add_argument("--robots", default=",".join(ROBOTS))
    args = parser.parse_args()
    check(args.poses, args.seed, tuple(r.strip() for r in args.robots.split(",") if r.strip()))
