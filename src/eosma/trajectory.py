"""Joint-space motion between two configurations: the quintic polynomial of the Robotics
Toolbox's ``jtraj`` (zero velocity and acceleration at both ends), the end-effector path, and
the figures of the paper's Fig. 20 (path, joint angles, velocities, accelerations)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eosma.checks import Param
from eosma.kinematics import Chain

DURATION = Param(2.0, 1e-3, 1e6)  # s: a motion's time (1 ms to 11 days)
STEPS = Param(101, 2, 100_000, integer=True)  # samples of a motion (each drawn in four figures)


@dataclass
class Trajectory:
    """Samples of a joint trajectory: time (s), q (rad), q̇ (rad/s), q̈ (rad/s²), and the
    end-effector positions (m)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    path: np.ndarray

    def to_csv(self, file: str | Path) -> None:
        n = self.q.shape[1]
        header = ["t"] + [f"q{i + 1}" for i in range(n)] + [f"qd{i + 1}" for i in range(n)] \
            + [f"qdd{i + 1}" for i in range(n)] + ["x", "y", "z"]
        data = np.column_stack([self.t, self.q, self.qd, self.qdd, self.path])
        np.savetxt(file, data, delimiter=",", header=",".join(header), comments="")


def quintic(q0: np.ndarray, q1: np.ndarray, duration: float, steps: int) -> tuple[np.ndarray, ...]:
    """Quintic blend q(t) = q0 + (q1 − q0)·s(τ), s = 10τ³ − 15τ⁴ + 6τ⁵, τ = t / duration;
    returns (t, q, q̇, q̈) for ``steps`` samples."""
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    if q0.shape != q1.shape or q0.ndim != 1:
        raise ValueError("start and goal must be joint vectors of one length")
    if not (np.all(np.isfinite(q0)) and np.all(np.isfinite(q1))):
        raise ValueError("start and goal must be finite")
    duration = DURATION.check(duration, "duration (s)")
    steps = int(STEPS.check(steps, "steps"))
    t = np.linspace(0.0, duration, steps)
    tau = t / duration
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    sd = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / duration
    sdd = (60 * tau - 180 * tau**2 + 120 * tau**3) / duration**2
    dq = q1 - q0
    # (1 − s)·q0 + s·q1: exactly q0 and q1 at the ends, whatever their size
    q = np.outer(1.0 - s, q0) + np.outer(s, q1)
    return t, q, np.outer(sd, dq), np.outer(sdd, dq)


def joint_trajectory(chain: Chain, q0, q1, *, duration: float = 2.0,
                     steps: int = 101) -> Trajectory:
    """Quintic joint trajectory from q0 to q1 on ``chain`` with its end-effector path."""
    q0 = chain.check_q(q0, name="start")
    q1 = chain.check_q(q1, name="goal")
    t, q, qd, qdd = quintic(q0, q1, duration, steps)
    return Trajectory(t=t, q=q, qd=qd, qdd=qdd, path=chain.fk(q)[:, :3, 3])


def plot_trajectory(traj: Trajectory, out_dir: str | Path, *, fmt: str = "png",
                    target: np.ndarray | None = None) -> list[Path]:
    """Fig. 20 of the paper: end-effector path (3-D), joint angles, velocities, accelerations."""
    from eosma.extras import pyplot

    plt = pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = []
    fig = plt.figure(figsize=(5.5, 4.5), dpi=150)
    ax = fig.add_subplot(projection="3d")
    p = traj.path
    ax.plot(p[:, 0], p[:, 1], p[:, 2], lw=2, label="end effector")
    ax.scatter(*p[0], color="tab:green", s=30, label="start")
    ax.scatter(*p[-1], color="tab:red", s=30, label="end")
    if target is not None:
        ax.scatter(*target, marker="x", color="k", s=50, label="target")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left", fontsize=7)
    ax.set_title("End-effector path")
    fig.tight_layout()
    files.append(out / f"path.{fmt}")
    fig.savefig(files[-1])
    plt.close(fig)
    for name, data, unit in (("angles", np.rad2deg(traj.q), "joint angle (°)"),
                             ("velocities", np.rad2deg(traj.qd), "joint velocity (°/s)"),
                             ("accelerations", np.rad2deg(traj.qdd), "joint acceleration (°/s²)")):
        fig, ax = plt.subplots(figsize=(5.5, 3.6), dpi=150)
        for i in range(data.shape[1]):
            ax.plot(traj.t, data[:, i], label=f"θ{i + 1}")
        ax.set_xlabel("time (s)")
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
        ax.legend(ncol=4, fontsize=7)
        fig.tight_layout()
        files.append(out / f"{name}.{fmt}")
        fig.savefig(files[-1])
        plt.close(fig)
    return files
