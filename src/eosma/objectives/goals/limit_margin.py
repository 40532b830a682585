"""``LimitMargin()``: the solution farthest from the joint limits (BioIK's AvoidJointLimits,
TRAC-IK's Distance mode).

Value m = min_j min(q_j − l_j, u_j − q_j) / (u_j − l_j) ∈ [0, ½], the smallest margin of any
joint as a share of its range; maximised (cost −m). The local phase descends the smooth
stand-in (1/β)·log Σ_k exp(−β·m_k) over the 2n one-sided margins m_k (β = :data:`BETA` ×
``sharpness``: the log-sum-exp is within log(2n)/β of −m and has a gradient everywhere),
gradient −Σ_k p_k·∇m_k with p_k the softmax weights; the value reported is m itself. Its
optimum lies up to about 1/β off the max-min one, so the walk sharpens β tenfold twice
(:func:`eosma.ik.goal_solver.descend`): with β = 100 alone the walks ended at 0.95–0.99 of
the best of 200 random exact solutions on 4 of 12 Panda poses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eosma._jit import njit
from eosma.objectives.goals.base import Goal
from eosma.objectives.goals.layout import LIMIT_MARGIN, WEIGHT

BETA = 100.0


@dataclass(frozen=True)
class LimitMargin(Goal):
    """Stay as far from every joint limit as the constraints allow (share of each range)."""

    weight: float = 1.0
    is_cost = True
    kind = LIMIT_MARGIN
    sense = "max"
    unit = "share of range"


@njit(cache=True, error_model="numpy", inner=True)
def margin(q, lb, ub):
    """m = min_j min(q_j − l_j, u_j − q_j) / (u_j − l_j)."""
    m = np.inf
    for j in range(q.shape[0]):
        span = ub[j] - lb[j]
        if span > 0.0:
            m = min(m, (q[j] - lb[j]) / span, (ub[j] - q[j]) / span)
    return m


@njit(cache=True, error_model="numpy", inner=True)
def limit_margin_cost(g, q, lb, ub, grad, sharpness):
    """−m, or with ``sharpness`` > 0 its log-sum-exp stand-in (β = BETA × sharpness), whose
    gradient × g's weight is added to grad; returns the cost."""
    m = margin(q, lb, ub)
    if sharpness <= 0.0:
        return -m
    beta = BETA * sharpness
    s = 0.0
    for j in range(q.shape[0]):
        span = ub[j] - lb[j]
        if span > 0.0:
            s += np.exp(-beta * ((q[j] - lb[j]) / span - m)) \
                + np.exp(-beta * ((ub[j] - q[j]) / span - m))
    for j in range(q.shape[0]):
        span = ub[j] - lb[j]
        if span > 0.0:
            p_low = np.exp(-beta * ((q[j] - lb[j]) / span - m)) / s
            p_up = np.exp(-beta * ((ub[j] - q[j]) / span - m)) / s
            grad[j] += g[WEIGHT] * (p_up - p_low) / span
    return -m + np.log(s) / beta
