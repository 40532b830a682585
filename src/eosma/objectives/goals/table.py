"""The compiled goal dispatcher: one walk over a goal table (:mod:`.layout`) for every user of
goals: the stacked constraint rows and their Jacobian (the local phase's least squares), the
costs and their gradient (its null-space descent), each goal's value (the result), and one
scalar fitness (the metaheuristics' objective: constraint errors and costs, each × its
weight, in the spirit of Eq. 28)."""

from __future__ import annotations

import numpy as np

from eosma._jit import njit
from eosma.kinematics._kernels import fk_jacobian
from eosma.objectives.goals.axis import axis_rows
from eosma.objectives.goals.clearance import clearance_index, clearance_state, summed_violation
from eosma.objectives.goals.layout import (
    AXIS,
    KIND,
    LIMIT_MARGIN,
    LOOK_AT,
    MANIPULABILITY,
    ORIENTATION,
    P0,
    POSE,
    POSITION,
    POSTURE,
    WEIGHT,
)
from eosma.objectives.goals.limit_margin import limit_margin_cost
from eosma.objectives.goals.look_at import look_at_rows
from eosma.objectives.goals.manipulability import manipulability_cost
from eosma.objectives.goals.orientation import orientation_rows
from eosma.objectives.goals.pose import pose_rows
from eosma.objectives.goals.position import position_rows
from eosma.objectives.goals.posture import posture_cost


@njit(cache=True, error_model="numpy")
def constraint_rows(table, T, J, e, Je, errors):
    """Stack every constraint's rows into e (m,) and Je (m, n) in table order, each goal's
    (error, second error) into errors (G, 2); returns the largest error (inf if any is NaN):
    every constraint holds when it is ≤ tol."""
    r = 0
    worst = 0.0
    bad = False
    for k in range(table.shape[0]):
        g = table[k]
        kind = int(g[KIND])
        if kind == POSE:
            a, b = pose_rows(g, T, J, e, Je, r)
            r += 6
        elif kind == POSITION:
            a, b = position_rows(g, T, J, e, Je, r)
            r += 3
        elif kind == ORIENTATION:
            a, b = orientation_rows(g, T, J, e, Je, r)
            r += 3
        elif kind == AXIS:
            a, b = axis_rows(g, T, J, e, Je, r)
            r += 3
        elif kind == LOOK_AT:
            a, b = look_at_rows(g, T, J, e, Je, r)
            r += 3
        else:
            continue
        errors[k, 0] = a
        errors[k, 1] = b
        if a != a or b != b:  # NaN counts as the worst
            bad = True
        worst = max(worst, a, b)
    return np.inf if bad else worst


@njit(cache=True, error_model="numpy")
def cost_terms(table, q, T, J, lb, ub, grad, sharpness):
    """Σ weight × cost (a maximised value enters as its negative) into the return value and,
    with ``sharpness`` > 0, its gradient into grad (n,) (LimitMargin by its smooth stand-in of
    that sharpness then); 0 for a table without costs."""
    for j in range(grad.shape[0]):
        grad[j] = 0.0
    total = 0.0
    for k in range(table.shape[0]):
        g = table[k]
        kind = int(g[KIND])
        if kind == POSTURE:
            total += g[WEIGHT] * posture_cost(g, q, grad)
        elif kind == LIMIT_MARGIN:
            total += g[WEIGHT] * limit_margin_cost(g, q, lb, ub, grad, sharpness)
        elif kind == MANIPULABILITY:
            total += g[WEIGHT] * manipulability_cost(g, J, grad, sharpness > 0.0)
    return total


@njit(cache=True, error_model="numpy")
def goal_values(table, q, T, J, lb, ub, out):
    """Each goal's value at q into out (G, 2): a constraint's errors (as
    :func:`constraint_rows`), a cost's value in its own sense (a posture's distance², the
    margin, the manipulability)."""
    m = stacked_rows(table)
    e = np.empty(max(m, 1))
    Je = np.empty((max(m, 1), q.shape[0]))
    grad = np.empty(q.shape[0])
    for k in range(table.shape[0]):
        out[k, 0] = 0.0
        out[k, 1] = 0.0
    constraint_rows(table, T, J, e, Je, out)
    for k in range(table.shape[0]):
        g = table[k]
        kind = int(g[KIND])
        if kind == POSTURE:
            out[k, 0] = posture_cost(g, q, grad)
        elif kind == LIMIT_MARGIN:
            out[k, 0] = -limit_margin_cost(g, q, lb, ub, grad, 0.0)
        elif kind == MANIPULABILITY:
            out[k, 0] = -manipulability_cost(g, J, grad, False)


@njit(cache=True, error_model="numpy")
def values_at(frames, jtypes, lb, ub, table, Q, out):
    """:func:`goal_values` at every row of Q (K, n) into out (K, G, 2)."""
    T = np.empty((3, 4))
    J = np.empty((6, Q.shape[1]))
    for i in range(Q.shape[0]):
        fk_jacobian(frames, jtypes, Q[i], T, J)
        goal_values(table, Q[i], T, J, lb, ub, out[i])


@njit(cache=True, error_model="numpy")
def stacked_rows(table):
    """The number of constraint rows of ``table`` (Pose 6, the others 3)."""
    m = 0
    for k in range(table.shape[0]):
        kind = int(table[k, KIND])
        if kind == POSE:
            m += 6
        elif kind == POSITION or kind == ORIENTATION or kind == AXIS or kind == LOOK_AT:
            m += 3
    return m


# Inlined into the objective dispatch (as ik_batch is): one compiled library fewer under every
# algorithm that solves a goal problem.
@njit(cache=True, error_model="numpy", inline="always")
def goal_fitness(chain, table, lb, ub, coll, X, F):
    """The metaheuristics' value of every row of X into F[:, 0]: Σ weight × error over the
    constraints (a Pose's as Eq. 28, ½·position + ½·angle; a Clearance's the summed
    violation Σ_p max(0, margin − d_p) over the pairs of ``coll``) plus Σ weight × cost (a
    maximised value as its negative), so that the constraints' violation is scored first
    and the costs break ties among points that meet them."""
    n = X.shape[1]
    m = max(stacked_rows(table), 1)
    T = np.empty((3, 4))
    J = np.empty((6, n))
    e = np.empty(m)
    Je = np.empty((m, n))
    errors = np.zeros((table.shape[0], 2))
    grad = np.empty(n)
    kc = clearance_index(table)
    d = np.empty(coll.checked.shape[0] * coll.kind.shape[0] + coll.pairs.shape[0]
                 if kc >= 0 else 0)
    G0, idx0 = np.empty((0, n)), np.empty(0, dtype=np.int64)
    for i in range(X.shape[0]):
        q = X[i]
        fk_jacobian(chain.frames, chain.joint_types, q, T, J)
        constraint_rows(table, T, J, e, Je, errors)
        v = 0.0
        for k in range(table.shape[0]):
            kind = int(table[k, KIND])
            if kind == POSE:
                v += table[k, WEIGHT] * 0.5 * (errors[k, 0] + errors[k, 1])
            elif kind == POSITION or kind == ORIENTATION or kind == AXIS or kind == LOOK_AT:
                v += table[k, WEIGHT] * errors[k, 0]
        if kc >= 0:
            clearance_state(chain.frames, chain.joint_types, q, coll, -np.inf, d, G0, idx0)
            v += table[kc, WEIGHT] * summed_violation(d, table[kc, P0])
        F[i, 0] = v + cost_terms(table, q, T, J, lb, ub, grad, 0.0)
