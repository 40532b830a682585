"""eosma's CMA-ES / IPOP-CMA-ES against pycma, the reference implementation (not a test).

Protocol, the same for both, per run (seeds from independent children of ``--seed``):
X0 = λ points uniform in the box (eosma's ``initial_population``), evaluated; its best point
is the first mean. eosma: ``minimize(problem, "CMA-ES", pop_size=λ, max_nfev=budget)``.
pycma (``cma`` 4.x, defaults otherwise): ``CMAEvolutionStrategy(u0, σ0, popsize=λ,
bounds=[0, 1], maxfevals=budget − λ)`` in the same normalised coordinates
u = (x − lb)/(ub − lb) (its default ``BoundTransform``), ask/tell until ``stop()``; its best
is the best value it evaluated, X0 included. pycma checks ``maxfevals`` after a whole
generation, so it may spend up to λ − 1 evaluations more. IPOP: eosma's ``IPOP-CMA-ES``
against the same loop of pycma runs, each with twice the previous λ, x0 uniform in the box,
pycma's stopping rules and ``maxfevals`` the rest of the budget (``cma.fmin2``'s
``restarts``/``incpopsize`` checks the total budget only between runs: its last run may double
the spending).

Problems: sphere, rosenbrock, rastrigin, ackley (``Problem.test_function``, their default
boxes) in ``--dim`` dimensions, λ = 4 + ⌊3 ln n⌋, σ0 = 0.3 of the range, ``--budget``
evaluations; and the paper's IK scenarios on ``paper7dof``: scenario 1 (position, λ = 50,
25,050 evaluations = N·(T + 1), T = 500), scenario 2 (pose, Eq. 30 ``metric="euler"``,
λ = 100, 100,100 evaluations, T = 1000), one random reachable target per run
(``eosma.bench.targets.random_targets``). Reported: median (and quartiles) of the final best
fitness, success rate (fitness < 1e-6) and mean seconds per run (eosma: the kernel's
``time_s``; pycma: its whole loop, the objective evaluated by eosma's compiled problem).

Run (from the repository root; pycma from the ``test`` extra)::

    PYTHONPATH=src python benchmarks/bench_cmaes_vs_pycma.py [--runs 100] [--seed 2024] \\
        [--cases sphere,rosenbrock,rastrigin,ackley,scenario1,scenario2] [--ipop] [--json F]
"""

from __future__ import annotations

import argparse
import json
import math
import time
import warnings

import cma
import numpy as np

from eosma.bench.targets import random_targets
from eosma.ik.target import ik_problem
from eosma.kinematics import get_robot
from eosma.objectives import Problem
from eosma.optim import minimize
from eosma.optim.base import initial_population

SUCCESS = 1e-6
FUNCTIONS = ("sphere", "rosenbrock", "rastrigin", "ackley")
SCENARIOS = {"scenario1": ("position", 50, 500), "scenario2": ("pose", 100, 1000)}


def pycma_run(problem: Problem, lam: int, sigma0: float, budget: int, seed: np.random.SeedSequence,
              ipop: bool = False) -> tuple[float, float]:
    """One pycma run under the protocol above: (best fitness, seconds)."""
    rng = np.random.default_rng(seed)
    lb, ub = problem.lower, problem.upper
    t0 = time.perf_counter()
    X0 = initial_population(rng, problem, lam, None)
    f0 = problem(X0)
    u0 = (X0[int(np.argmin(f0))] - lb) / (ub - lb)
    pyseed = int(rng.integers(1, 2**31 - 1))

    best = [float(f0.min())]

    def objective(U):
        f = problem(lb + np.asarray(U) * (ub - lb))
        best[0] = min(best[0], float(f.min()))
        return f.tolist()

    opts = {"bounds": [0, 1], "verbose": -9, "verb_log": 0, "verb_disp": 0}
    spent, popsize, x0, k = lam, lam, u0, 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        while spent < budget:  # one run, or IPOP's runs with λ doubled, x0 uniform
            es = cma.CMAEvolutionStrategy(x0, sigma0, {
                **opts, "popsize": popsize, "seed": pyseed + k, "maxfevals": budget - spent})
            while not es.stop():
                U = es.ask()
                es.tell(U, objective(np.array(U)))
            spent += es.countevals
            if not ipop:
                break
            popsize, x0, k = 2 * popsize, rng.random(problem.dim), k + 1
    return best[0], time.perf_counter() - t0


def eosma_run(problem: Problem, method: str, lam: int, sigma0: float, budget: int, iters: int,
              seed: np.random.SeedSequence) -> tuple[float, float]:
    res = minimize(problem, method, seed=np.random.default_rng(seed), pop_size=lam,
                   max_iter=iters, max_nfev=budget, sigma0=sigma0)
    return res.fun, res.time_s


def cases(names: list[str], dim: int, budget: int, runs: int, seed: int):
    """(case, problem factory per run, λ, budget, iterations)."""
    for name in names:
        if name in FUNCTIONS:
            problem = Problem.test_function(name, dim)
            lam = 4 + int(3 * math.log(dim))
            yield name, (lambda k, p=problem: p), lam, budget, budget
        else:
            mode, lam, iters = SCENARIOS[name]
            chain = get_robot("paper7dof")
            targets = random_targets("paper7dof", mode, runs, seed)
            yield (name, lambda k, c=chain, t=targets, m=mode: ik_problem(
                c, t[k], mode=m, metric="euler"), lam, lam * (iters + 1), iters)


def summary(values: np.ndarray, times: np.ndarray) -> dict:
    q1, med, q3 = np.quantile(values, [0.25, 0.5, 0.75])
    return {"median": float(med), "q1": float(q1), "q3": float(q3),
            "success": float(np.mean(values < SUCCESS)), "time_s": float(times.mean())}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--seed", type=int, default=2024)
    ap.add_argument("--dim", type=int, default=10)
    ap.add_argument("--budget", type=int, default=20_000)
    ap.add_argument("--sigma0", type=float, default=0.3)
    ap.add_argument("--cases", default=",".join((*FUNCTIONS, *SCENARIOS)))
    ap.add_argument("--ipop", action="store_true", help="IPOP-CMA-ES against pycma's IPOP")
    ap.add_argument("--json")
    args = ap.parse_args()
    method = "IPOP-CMA-ES" if args.ipop else "CMA-ES"
    out = {}
    print(f"{method} vs pycma {cma.__version__}: {args.runs} runs per case, σ0 = {args.sigma0}")
    print(f"{'case':11} {'λ':>4} {'budget':>7} | {'eosma median':>12} {'succ':>5} {'s/run':>7}"
          f" | {'pycma median':>12} {'succ':>5} {'s/run':>7} | ratio")
    for name, make, lam, budget, iters in cases(args.cases.split(","), args.dim, args.budget,
                                                args.runs, args.seed):
        seeds = np.random.SeedSequence([args.seed, len(out)]).spawn(2 * args.runs)
        ours = np.array([eosma_run(make(k), method, lam, args.sigma0, budget, iters, seeds[k])
                         for k in range(args.runs)])
        ref = np.array([pycma_run(make(k), lam, args.sigma0, budget, seeds[args.runs + k],
                                  args.ipop) for k in range(args.runs)])
        a, b = summary(ours[:, 0], ours[:, 1]), summary(ref[:, 0], ref[:, 1])
        out[name] = {"lambda": lam, "budget": budget, "eosma": a, "pycma": b}
        ratio = a["median"] / b["median"] if b["median"] > 0 else math.nan
        print(f"{name:11} {lam:4d} {budget:7d} | {a['median']:12.3e} {a['success']:5.0%} "
              f"{a['time_s']:7.4f} | {b['median']:12.3e} {b['success']:5.0%} "
              f"{b['time_s']:7.4f} | {ratio:.3g}", flush=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"method": method, "runs": args.runs, "seed": args.seed,
                       "sigma0": args.sigma0, "pycma": cma.__version__, "cases": out}, fh,
                      indent=1)


if __name__ == "__main__":
    main()
