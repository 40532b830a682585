"""The dynamic program of the global path solver (:mod:`eosma.ik.path_global`), compiled.

Layers k = 0 … K − 1 hold candidates C[k, c] (joint vectors, ``valid[k, c]``). A chain picks
one candidate per layer; its cost is, lexicographically (IKLink's objective),

1. the number of *reconfigurations*: steps with a joint change over its limit
   (|Δq_j| > limit_j for some joint j);
2. the total squared joint motion Σ_k ‖q_k − q_{k−1}‖² (the energy that
   :mod:`eosma.ik.path_smooth` then lowers), which prefers many small steps to one large one.

With a start q0 the first step is from q0 and counts like the others: a chain that starts on
another branch than q0's is one reconfiguration (before, counted in the motion only, a
free-roll iiwa14 path of benchmarks/bench_pathwise.py began 2.9 rad from q0 with no
reconfiguration reported; with the count, 8 → 6 of 20 such paths had a step over twice the
curve's own, steps over 7° 8 → 5, pose paths the same). A start elsewhere on q0's
self-motion manifold within the limits is spread over the path by the smoothing that
follows, and the caller judges the final path's steps. A layer without a valid candidate (a pose no
candidate reached) is passed over. The inner loop over (candidate, candidate) pairs is
compiled: K·M²·n operations.
"""

from __future__ import annotations

import numpy as np

from eosma._jit import njit


@njit(cache=True, error_model="numpy")
def best_chain(C, valid, limit, q0, has_q0, pick):
    """pick[k] ← the candidate of layer k on the best chain (−1 for a layer passed over).
    Returns (reconfigurations, motion) of that chain."""
    K, M, n = C.shape
    viol = np.zeros((K, M), dtype=np.int64)
    motion = np.full((K, M), np.inf)
    back = np.full((K, M), -1, dtype=np.int64)
    prev = -1  # the last layer with a candidate
    for k in range(K):
        any_valid = False
        for b in range(M):
            if not valid[k, b]:
                continue
            any_valid = True
            if prev < 0:
                viol[k, b] = 0
                s = 0.0
                if has_q0:
                    for j in range(n):
                        d = C[k, b, j] - q0[j]
                        s += d * d
                        if abs(d) > limit[j]:
                            viol[k, b] = 1
                motion[k, b] = s
                continue
            best_v = np.int64(1) << 60
            best_m = np.inf
            best_a = -1
            for a in range(M):
                if not valid[prev, a]:
                    continue
                s = 0.0
                over = False
                for j in range(n):
                    d = C[k, b, j] - C[prev, a, j]
                    s += d * d
                    if abs(d) > limit[j]:
                        over = True
                v = viol[prev, a] + (1 if over else 0)
                mo = motion[prev, a] + s
                if v < best_v or (v == best_v and mo < best_m):
                    best_v, best_m, best_a = v, mo, a
            viol[k, b], motion[k, b], back[k, b] = best_v, best_m, best_a
        if any_valid:
            prev = k
    for k in range(K):
        pick[k] = -1
    if prev < 0:
        return 0, 0.0
    best_v = np.int64(1) << 60
    best_m = np.inf
    c = -1
    for b in range(M):
        if valid[prev, b] and (viol[prev, b] < best_v or (viol[prev, b] == best_v
                                                           and motion[prev, b] < best_m)):
            best_v, best_m, c = viol[prev, b], motion[prev, b], b
    total_v, total_m = best_v, best_m
    k = prev
    while k >= 0 and c >= 0:
        pick[k] = c
        c = back[k, c]
        k -= 1
        while k >= 0 and c >= 0:  # the previous layer that has a candidate
            any_valid = False
            for b in range(M):
                any_valid |= valid[k, b]
            if any_valid:
                break
            k -= 1
    return total_v, total_m
