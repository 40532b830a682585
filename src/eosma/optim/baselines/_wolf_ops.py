"""Compiled pieces shared by GWO and I-GWO: the alpha/beta/delta leader update and the GWO
candidate move (Mirjalili, Mirjalili, Lewis 2014, Adv. Eng. Softw. 69:46-61, Eq. 3.1-3.7).

Leader bookkeeping follows the original GWO code (``GWO.m``), which I-GWO's code reuses: the
leaders persist across iterations; a point strictly better than alpha replaces alpha only (the
old alpha is not demoted to beta); a point strictly between alpha and beta replaces beta, one
strictly between beta and delta replaces delta. Points tied with a leader change nothing. The
leaders start at the origin with fitness +inf, as in the code.
"""

from __future__ import annotations

from eosma._jit import njit
from eosma.optim.rng import rand


@njit(cache=True, inner=True)
def update_leaders(X, f, leaders, leader_f):
    """Sweep the rows of X in order and update alpha, beta, delta (rows 0, 1, 2 of
    ``leaders``, fitness in ``leader_f``) by the GWO code's rule."""
    N, D = X.shape
    for i in range(N):
        fi = f[i]
        if fi < leader_f[0]:
            leader_f[0] = fi
            for j in range(D):
                leaders[0, j] = X[i, j]
        if fi > leader_f[0] and fi < leader_f[1]:
            leader_f[1] = fi
            for j in range(D):
                leaders[1, j] = X[i, j]
        if fi > leader_f[0] and fi > leader_f[1] and fi < leader_f[2]:
            leader_f[2] = fi
            for j in range(D):
                leaders[2, j] = X[i, j]


@njit(cache=True, inner=True)
def gwo_move(rng, X, leaders, a, out):
    """Eq. 3.3-3.7: out_ij = mean over the three leaders L of L_j − A·|C·L_j − X_ij|, with
    A = 2a·r1 − a and C = 2·r2 drawn per coordinate and per leader (the code's draw order:
    r1, r2 for alpha, then beta, then delta). ``out`` may be ``X`` itself."""
    N, D = X.shape
    for i in range(N):
        for j in range(D):
            x = X[i, j]
            s = 0.0
            for k in range(3):
                A = 2.0 * a * rand(rng) - a
                C = 2.0 * rand(rng)
                lead = leaders[k, j]
                s += lead - A * abs(C * lead - x)
            out[i, j] = s / 3.0
