"""The global stage of ``solve_path`` (issue 28): the smoothest chain of exact solutions along
the whole path, for a path on which the greedy pass jumps.

1. **Candidates per pose** (all exact to ``tol``, :mod:`eosma.ik.path_candidates`):
   the greedy pass's answers; tracks followed forwards and backwards along the path from
   the greedy answers at poses 0, K/2 and K − 1 pulled away from the joint limits in the null
   space (``PULLS`` × the greedy pass's median step a pose, ``PULL_AT``); tracks of points of
   the self-motion manifold of the greedy answer at poses 0, K/3 and 2K/3 (``FANS``); tracks
   of uniform random joint vectors solved at pose 0 (6) and at 8 more evenly spaced poses (4
   each; ``RANDOM_SEEDS``; other branches). Measured against the former 15 seeds at 4 poses
   (6, 3, 3, 3 at 0, K/3, 2K/3, K − 1) on 1000-pose sine paths (benchmarks/bench_pathwise.py):
   iiwa14 steps over 7° 31 → 10 on 30 paths and 11 → 10 on 10 others, Panda, paper7dof and
   xArm7 unchanged (0, 0, 1 on 30 paths), about 5–10 % more time on iiwa14 (a singular
   crossing, where every track from the first seeds takes the other branch, needs a seed
   near it); with 4 seeds at pose 0 a free-roll Panda path of tests/goals/test_goal_path.py
   found no chain from q0 without a reconfiguration, with 6 it did. Every track predicts
   each pose's start along its last step (``MOMENTUM`` 1, not after a step over
   ``MOMENTUM_CAP`` × the median step; :func:`~eosma.ik.path_candidates.follow`).
2. **A dynamic program** over the poses (:func:`eosma.ik.path_dp.best_chain`): fewest
   reconfigurations (a joint step over its limit), then least squared joint motion. With a
   start q0 the first step is from q0.
3. **Kinks repaired**: where the chosen chain still has a step over ``KINK_FACTOR`` × its
   median step (at most ``KINK_MAX`` of the largest), ``KINK_SEEDS`` seeds drawn round the
   chain ``KINK_BACK`` poses before it are tracked too and the dynamic program runs again
   (:func:`_repair_kinks`): at a crossing of a singularity every track may go on along the
   other branch. Measured on 1000-pose sine paths (benchmarks/bench_pathwise.py's curves):
   iiwa14 paths with a step over twice the curve's own 7 → 5 of 16 and 5 → 3 of 12 (steps
   over 7° 2 → 2, 10 → 7), Panda, paper7dof and xArm7 unchanged (1, 0, 1 of 12, 10, 12);
   25–60 % more time where the global stage runs. Tracks of ``KINK_FAN`` self-motion points
   each way from the chain at each kink (``KINK_FAN_STEP`` apart) join them.
   Measured with the predictor and the kink fans against neither, on the bench's 50 iiwa14
   paths (one thread, both in one run per set of paths): paths with a step over twice the
   curve's own 13 → 4 of 50 (6 → 0 of the first 20, 7 → 4 of the next 30), steps over 7°
   11 → 0, median time 1.00 → 0.97 s (the next 30); the predictor alone 6 → 1 of the first
   20 but 7 → 7 of the next 30 (the fans alone were not measured); a predictor of 0.5 × the
   step 6 → 6, of 1.5 × 6 → 3, a cap of 10 × the median step 1 → 5 (of the first 20). xArm7 2 → 1,
   Panda 1 → 0, paper7dof 0 → 0 of 20, no slower.
   Then, at each kink left, tracks of ``SING_FAN`` self-motion points each way from the chain
   at its most singular pose in the ``SING_WINDOW`` poses before the kink
   (:func:`_repair_singular`). Measured on the bench's 50 iiwa14 paths (one thread, in one
   run): paths with a jump 4 → 2, median time +16 % (0.88 → 1.02 s on a busy machine), p95
   +32 %; xArm7 3 → 2 of 50, median +1 %. Not kept: 12 points (2 of 50 too, the same time);
   the fan at that pose ± 8 or ± 15 poses (3 and 2 of the 4 hard paths against 2); the fan
   in the first repair instead (2 of 50, +18 %); seeds round the chain there (0.02–0.2 rad:
   3 of the 4 hard paths still jumped); straight joint lines bridging each kink, projected
   onto the poses (4 of 4 hard paths still jumped).
4. **Self-motion refinement**, off by default (``LOCAL_STEPS`` empty): for each factor of
   ``LOCAL_STEPS`` (coarse to fine), the chosen chain's self-motion samples
   (``LOCAL_SAMPLES`` each way, factor × the median step apart) join it as candidates and the
   dynamic program runs again. Measured with the repairs of step 3 (8, 2, 1 × the median step
   against none, benchmarks/bench_pathwise.py's curves, seed 28, one thread, both in one
   process per arm): paths with no step over twice the curve's own the same (iiwa14 48, xArm7
   48, Panda 50, paper7dof 50 of 50, the same two failing; free roll iiwa14 12, xArm7 20,
   paper7dof 20 of 20), steps over 7° the same (0; free roll 4, 0, 0), Σ‖Δq‖² over the paths
   +0.03 % iiwa14, +0.2 % xArm7, 0 Panda and paper7dof (free roll: iiwa14 +3.8 %, with one
   round of 2 × kept +3.1 %, all of it on the 3 of 20 paths with a step ~190 × the curve's
   own; xArm7 +0.06 %, paper7dof 0); the self-motion walks were 12 % of the iiwa14 global
   stage's time: median time per path iiwa14 0.84 → 0.72 s, xArm7 0.50 → 0.40 s.
5. **The start**: with q0, a chain that begins elsewhere on q0's self-motion is joined from q0
   by a track that walks towards it in the null space, ``MERGE_CAP`` × the median step per pose
   (:func:`~eosma.ik.path_candidates.merge`).

The caller then smooths the chain (:mod:`eosma.ik.path_smooth`). Every random draw comes from
a NumPy Generator seeded by the seed's root words (spawn key 28): the same seed gives the
same path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eosma.ik import path_candidates as pc
from eosma.ik.path_dp import best_chain
from eosma.kinematics import Chain

FANS = ((0.0, 8, 0.25), (1 / 3, 6, 0.3), (2 / 3, 6, 0.3))  # (where, points each way, step rad)
RANDOM_SEEDS = ((0.0, 6), *((k / 8, 4) for k in range(1, 9)))  # (where, count)
PULLS = (0.25, 0.5, 1.0, 2.0)  # × the median step: tracks pulled away from the limits
PULL_AT = (0.0, 0.5, 1.0)
FAN_PULL = 0.0
LOCAL_STEPS: tuple[float, ...] = ()  # × the median step: rounds of self-motion samples
LOCAL_SAMPLES = 3
MERGE_CAP = 1.5
MOMENTUM = 1.0  # tracks predict each pose's start: last answer + this × the last step
MOMENTUM_CAP = 3.0  # × the median step: no prediction after a larger step
KINK_SEEDS = 8  # seeds near the chain a few poses before each of its largest kinks
KINK_MAX = 4  # kinks repaired at most
KINK_FACTOR = 3.0  # a kink: a step over this × the chain's median step
KINK_BACK = 5  # poses before the kink where its seeds are placed
KINK_SPREAD = 0.5  # rad: the seeds' normal spread round the chain's joints there
KINK_FAN = 4  # self-motion points each way from the chain at each kink, tracked too
KINK_FAN_STEP = 0.25  # rad between them
SING_WINDOW = 60  # poses before a kink left after the repair: its most singular pose there
SING_FAN = 8  # self-motion points each way from the chain at that pose, tracked too
SING_FAN_STEP = 0.3  # rad between them


@dataclass
class GlobalChain:
    """The global stage's chain: q (K, n) rad, which poses it reached, its reconfigurations
    (by the dynamic program's count) and the candidates it chose from."""

    q: np.ndarray
    reached: np.ndarray
    reconfigurations: int
    candidates: int
    tracks: int


def _layer(frac: float, k: int) -> int:
    return min(round(frac * (k - 1)), k - 1)


def _directions(rng: np.random.Generator, count: int, r: int,
                pairs: bool = False) -> np.ndarray:
    """``count`` first directions in an r-dimensional null space: ±e₁ for r = 1, else random
    unit vectors and their opposites (all of them, then their opposites; with ``pairs`` each
    one followed by its opposite)."""
    if r == 1:
        return np.tile([[1.0], [-1.0]], (count // 2, 1))
    half = rng.normal(size=(count // 2, r))
    half /= np.linalg.norm(half, axis=1, keepdims=True)
    if pairs:
        return np.stack([half, -half], axis=1).reshape(-1, r)
    return np.vstack([half, -half])


def _samples(chain: Chain, rows, use_rot, tol, layers, starts, dirs, step, count):
    """Self-motion walks (:func:`~eosma.ik.path_candidates.self_motion`): (P, count, n) points
    and where each reached."""
    out = np.zeros((len(layers), count, chain.dof))
    ok = np.zeros((len(layers), count), dtype=np.bool_)
    pc.self_motion(chain.frames, chain.joint_types, chain.lower, chain.upper, rows, use_rot,
                   tol, np.ascontiguousarray(layers, dtype=np.int64),
                   np.ascontiguousarray(starts), np.ascontiguousarray(dirs), float(step), out,
                   ok)
    return out, ok


def global_chain(chain: Chain, rows: np.ndarray, use_rot: bool, tol: float, Qg: np.ndarray,
                 reached: np.ndarray, q0: np.ndarray | None, limit: np.ndarray,
                 rng: np.random.Generator) -> GlobalChain:
    """The chain of steps 1–5 (module text) for pose rows ``rows`` (K, R, 3, 4), the greedy
    answers ``Qg`` (K, n) and where they ``reached``, per-joint step limits ``limit`` (n,)."""
    K, n = Qg.shape
    r = n - (6 if use_rot else 3)
    args = (chain.frames, chain.joint_types, chain.lower, chain.upper, rows, use_rot, tol)
    steps = np.abs(np.diff(Qg[reached], axis=0)).max(axis=1) if reached.sum() > 1 else None
    median = float(np.median(steps)) if steps is not None and steps.size else 1e-2
    median = max(median, 1e-4)
    seeds, first, pulls = [], [], []
    for frac in PULL_AT:  # tracks that keep away from the limits, from the greedy answers
        k = _layer(frac, K)
        if not reached[k]:
            continue
        seeds.append(np.repeat(Qg[k][None], len(PULLS), axis=0))
        first.append(np.full(len(PULLS), k))
        pulls.append(np.array(PULLS) * median)
    for frac, count, step in FANS:
        k = _layer(frac, K)
        if not reached[k] or r <= 0:
            continue
        dirs = _directions(rng, 2, r)
        out, ok = _samples(chain, rows, use_rot, tol, [k] * len(dirs),
                           np.repeat(Qg[k][None], len(dirs), axis=0), dirs, step, count)
        seeds.append(out[ok])
        first.append(np.full(int(ok.sum()), k))
        pulls.append(np.full(int(ok.sum()), FAN_PULL * median))
    for frac, count in RANDOM_SEEDS:
        seeds.append(chain.random_q(rng, count))
        first.append(np.full(count, _layer(frac, K)))
        pulls.append(np.full(count, FAN_PULL * median))
    S = np.ascontiguousarray(np.vstack(seeds))
    tracks = np.zeros((S.shape[0], K, n))
    ok_t = np.zeros((S.shape[0], K), dtype=np.bool_)
    pc.follow(*args, S, np.concatenate(first).astype(np.int64), np.concatenate(pulls),
              MOMENTUM, MOMENTUM_CAP * median, tracks, ok_t)
    C = np.ascontiguousarray(np.concatenate([Qg[None], tracks]).transpose(1, 0, 2))
    valid = np.ascontiguousarray(np.concatenate([reached[None], ok_t]).T)
    C[~valid] = 0.0  # NaN rows of the greedy pass: never read, kept finite
    start = np.zeros(n) if q0 is None else q0
    pick = np.zeros(K, dtype=np.int64)
    count_v, _ = best_chain(C, valid, limit, start, q0 is not None, pick)
    got = pick >= 0
    Q = Qg.copy()
    Q[got] = C[np.flatnonzero(got), pick[got]]
    if KINK_SEEDS:
        C, valid, Q, got, count_v = _repair_kinks(chain, args, C, valid, Qg, Q, got, count_v,
                                                  limit, start, q0 is not None, rng, median)
    if SING_FAN and r > 0:
        C, valid, Q, got, count_v = _repair_singular(chain, args, C, valid, Qg, Q, got,
                                                     count_v, limit, start, q0 is not None,
                                                     rng, median)
    candidates = int(valid.sum())
    layers = np.flatnonzero(got)
    for factor in LOCAL_STEPS if r > 0 and layers.size else ():
        dirs = _directions(rng, 2 * layers.size, r, pairs=True)
        out, ok = _samples(chain, rows, use_rot, tol, np.repeat(layers, 2),
                           np.repeat(Q[layers], 2, axis=0), dirs, factor * median,
                           LOCAL_SAMPLES)
        C2 = np.zeros((K, 1 + 2 * LOCAL_SAMPLES, n))
        V2 = np.zeros((K, 1 + 2 * LOCAL_SAMPLES), dtype=np.bool_)
        C2[layers, 0], V2[layers, 0] = Q[layers], True
        C2[layers, 1:] = out.reshape(layers.size, 2 * LOCAL_SAMPLES, n)
        V2[layers, 1:] = ok.reshape(layers.size, 2 * LOCAL_SAMPLES)
        count_v, _ = best_chain(C2, V2, limit, start, q0 is not None, pick)
        Q[layers] = C2[layers, pick[layers]]
        candidates += int(V2[:, 1:].sum())
    if q0 is not None and layers.size == K:
        merged = np.zeros((K, n))
        ok_m = np.zeros(K, dtype=np.bool_)
        joined = pc.merge(*args, np.ascontiguousarray(q0), np.ascontiguousarray(Q),
                          MERGE_CAP * median, merged, ok_m)
        if joined < K:
            Q[:joined] = merged[:joined]
    return GlobalChain(q=Q, reached=got | reached, reconfigurations=int(count_v),
                       candidates=candidates, tracks=int(S.shape[0]))


def _kinks(Q: np.ndarray, got: np.ndarray) -> np.ndarray:
    """The poses (after the step) of the chain's largest steps over ``KINK_FACTOR`` × its
    median step, at most ``KINK_MAX``, each at least 2 × ``KINK_BACK`` poses from the others."""
    layers = np.flatnonzero(got)
    if layers.size < 3:
        return np.zeros(0, dtype=np.int64)
    steps = np.abs(np.diff(Q[layers], axis=0)).max(axis=1)
    cut = KINK_FACTOR * max(float(np.median(steps)), 1e-6)
    chosen: list[int] = []
    for i in np.argsort(-steps):
        if steps[i] <= cut or len(chosen) == KINK_MAX:
            break
        k = int(layers[i + 1])
        if all(abs(k - c) >= 2 * KINK_BACK for c in chosen):
            chosen.append(k)
    return np.array(chosen, dtype=np.int64)


def _repair_kinks(chain, args, C, valid, Qg, Q, got, count_v, limit, start, has_q0, rng,
                  median):
    """Tracks of ``KINK_SEEDS`` seeds drawn round the chain ``KINK_BACK`` poses before each
    kink (:func:`_kinks`) join the candidates, and the dynamic program runs again: where a
    path crosses a singularity every track may continue on the other branch, and a seed near
    the crossing finds the one the path needs."""
    kinks = _kinks(Q, got)
    if not kinks.size:
        return C, valid, Q, got, count_v
    at = np.repeat(np.maximum(kinks - KINK_BACK, 0), KINK_SEEDS)
    n = Q.shape[1]
    seeds = np.clip(Q[at] + rng.normal(0.0, KINK_SPREAD, (at.size, n)), chain.lower,
                    chain.upper)
    if KINK_FAN and n > (6 if args[5] else 3):  # self-motion fans at the kinks themselves
        fan, fan_at = _fan(chain, args, Q, kinks, rng, KINK_FAN_STEP, KINK_FAN)
        seeds = np.vstack([seeds, fan])
        at = np.concatenate([at, fan_at])
    return _join_tracks(args, C, valid, Qg, seeds, at, limit, start, has_q0, median)


def _fan(chain, args, Q, poses, rng, step, count):
    """``count`` self-motion points each way (``step`` rad apart) from the chain Q at each of
    ``poses``: (the points reached, the pose of each)."""
    dirs = _directions(rng, 2, Q.shape[1] - (6 if args[5] else 3))
    fk = np.repeat(poses, len(dirs))
    out, ok = _samples(chain, args[4], args[5], args[6], fk, np.ascontiguousarray(Q[fk]),
                       np.tile(dirs, (poses.size, 1)), step, count)
    return out[ok], np.repeat(fk, count)[ok.ravel()]


def _repair_singular(chain, args, C, valid, Qg, Q, got, count_v, limit, start, has_q0, rng,
                     median):
    """For each kink the repair left (:func:`_kinks`), tracks of ``SING_FAN`` self-motion
    points each way (``SING_FAN_STEP`` apart) from the chain at its most singular pose in the
    ``SING_WINDOW`` poses before the kink join the candidates, and the dynamic program runs
    again. The kink's largest step can come tens of poses after the singular crossing that
    set the chain on its branch (an iiwa14 path's elbow crossing q4 = 0 at pose 506, its
    largest step at 537); across the crossing only some points of the self-motion keep a
    slow branch."""
    kinks = _kinks(Q, got)
    if not kinks.size:
        return C, valid, Q, got, count_v
    sing = np.array([_most_singular(chain, Q, got, max(k - SING_WINDOW, 0), k, args[5])
                     for k in kinks], dtype=np.int64)
    fan, at = _fan(chain, args, Q, sing, rng, SING_FAN_STEP, SING_FAN)
    if not at.size:
        return C, valid, Q, got, count_v
    return _join_tracks(args, C, valid, Qg, fan, at, limit, start, has_q0, median)


def _most_singular(chain: Chain, Q: np.ndarray, got: np.ndarray, a: int, b: int,
                   use_rot: bool) -> int:
    """The pose in [a, b] where the chain's Jacobian (its position rows without
    ``use_rot``) has its smallest least singular value."""
    from eosma.kinematics._kernels import fk_jacobian

    T = np.empty((3, 4))
    J = np.empty((6, chain.dof))
    best, at = np.inf, b
    for k in range(a, b + 1):
        if not got[k]:
            continue
        fk_jacobian(chain.frames, chain.joint_types, np.ascontiguousarray(Q[k]), T, J)
        sv = np.linalg.svd(J if use_rot else J[:3], compute_uv=False)[-1]
        if sv < best:
            best, at = sv, k
    return at


def _join_tracks(args, C, valid, Qg, seeds, at, limit, start, has_q0, median):
    """The tracks of ``seeds`` placed at poses ``at`` join the candidates; the dynamic
    program runs again: (C, valid, chain, where it reached, reconfigurations)."""
    K, n = Qg.shape
    tracks = np.zeros((at.size, K, n))
    ok_t = np.zeros((at.size, K), dtype=np.bool_)
    pc.follow(*args, np.ascontiguousarray(seeds), at.astype(np.int64), np.zeros(at.size),
              MOMENTUM, MOMENTUM_CAP * median, tracks, ok_t)
    C = np.ascontiguousarray(np.concatenate([C, tracks.transpose(1, 0, 2)], axis=1))
    valid = np.ascontiguousarray(np.concatenate([valid, ok_t.T], axis=1))
    C[~valid] = 0.0
    pick = np.zeros(K, dtype=np.int64)
    count_v, _ = best_chain(C, valid, limit, start, has_q0, pick)
    got = pick >= 0
    Q = Qg.copy()
    Q[got] = C[np.flatnonzero(got), pick[got]]
    return C, valid, Q, got, count_v
