"""L-SHADE: eosma's compiled kernel against a transcription of the authors' code (not a test).

No maintained L-SHADE installs with pip: ``pyade-python`` is not on the package index (the
``pyade`` there is an unrelated web-API client), and mealpy 3.0.3's ``SHADE.L_SHADE`` is
another algorithm under the name (memory of N slots, CR memory by an arithmetic mean, p drawn
in [0.15, 0.2], N_min = N/5, archive of N, a population size it computes but never applies).
The reference here is therefore :func:`reference_lshade`, a plain NumPy transcription of
Tanabe's C++ L-SHADE 1.1 (the CEC 2014 code), written independently of eosma's kernel and
keeping the code's own choices where eosma's differ (see ``lshade.py``): a tie replaces the
parent, a full archive overwrites a random member, the C++ memory update that lets ⊥ lapse,
the first of equal worst removed, the archive cut to its first ⌊r_arc·N⌋ rows after a
reduction. Its one change: the last generation evaluates only what the budget has left, as
eosma does.

Problems (D = 10, budget 10,000·D, N_init = 18·D = 180, the CEC 2014 protocol):

* sphere on [−100, 100]^D (CEC 2013's F1);
* rosenbrock on [−2.048, 2.048]^D: CEC 2014's F4 without its rotation (z = 2.048(x − o)/100 + 1);
* rastrigin on [−5.12, 5.12]^D: CEC 2014's F8, the shifted Rastrigin (z = 5.12(x − o)/100);

each shifted by o uniform in 80 % of the box (CEC 2014's o ∈ [−80, 80]^D), one shift per run.
Published L-SHADE at D = 10 (Tanabe & Fukunaga 2014, as recalled, not re-checked here): error
0 (below 1e-8, the competition's zero) on the unimodal F1–F3 and on F8. And IK on
``paper7dof`` (random reachable targets, FK of uniform random joints; ``ik_problem``):
scenario 1 (position, 25,000 evaluations) and 2 (pose, geodesic metric, 100,000), N_init 126.
Both get the budget as ``max_nfev`` (the paper's LPSR schedule); eosma also runs the
``solve_ik`` way (its ``scenario1`` / ``scenario2`` presets: max_iter, no max_nfev).

Reported per problem: median, mean and worst final error, the fraction below 1e-8 (functions)
or 1e-6 (IK, the paper's rule), median seconds a run, and the two-sided Mann–Whitney p of
ours against the reference (a small p: the two differ beyond noise)::

    python benchmarks/bench_lshade.py [--runs 25] [--seed 2014] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np
from scipy.stats import mannwhitneyu

from eosma import get_robot, solve_ik
from eosma.ik import ik_problem
from eosma.objectives import Problem
from eosma.optim import minimize

FUNCTIONS = {"sphere": 100.0, "rosenbrock": 2.048, "rastrigin": 5.12}
DIM = 10
IK = {"scenario1": ("position", 25_000), "scenario2": ("pose", 100_000)}


def _round(x: float) -> int:
    return math.floor(x + 0.5)


def reference_lshade(problem: Problem, n_init: int, max_nfe: int, rng: np.random.Generator,
                     *, h: int = 6, r_arc: float = 2.6, p: float = 0.11, n_min: int = 4,
                     tol: float = 0.0) -> tuple[float, int]:
    """(best fitness, evaluations at the end of the generation that first got below ``tol``
    or 0 if none did) of one run of the C++ L-SHADE 1.1 logic (module text), vectorised over
    a generation where the code's order of draws does not change the distribution."""
    lb, ub = problem.lower, problem.upper
    D = lb.size
    pop = lb + rng.random((n_init, D)) * (ub - lb)
    fit = problem(pop)
    nfes, best = n_init, float(fit.min())
    reached = nfes if best < tol else 0
    arc_size, archive = _round(n_init * r_arc), np.empty((0, D))
    m_f, m_cr, pos = np.full(h, 0.5), np.full(h, 0.5), 0
    p_num, n = _round(n_init * p), n_init
    while nfes < max_nfe:
        idx = np.arange(n)
        order = np.argsort(fit, kind="stable")
        k = rng.integers(0, h, n)
        cr = np.where(m_cr[k] == -1, 0.0, np.clip(rng.normal(m_cr[k], 0.1), 0.0, 1.0))
        f = np.full(n, -1.0)
        while (bad := f <= 0).any():
            f[bad] = m_f[k[bad]] + 0.1 * np.tan(np.pi * (rng.random(bad.sum()) - 0.5))
        f = np.minimum(f, 1.0)
        pbest = order[rng.integers(0, p_num, n)]
        r1 = idx.copy()
        while (bad := r1 == idx).any():
            r1[bad] = rng.integers(0, n, bad.sum())
        pool = np.vstack([pop, archive])
        r2 = idx.copy()
        while (bad := (r2 == idx) | (r2 == r1)).any():
            r2[bad] = rng.integers(0, len(pool), bad.sum())
        v = pop + f[:, None] * (pop[pbest] - pop) + f[:, None] * (pop[r1] - pool[r2])
        take = rng.random((n, D)) < cr[:, None]
        take[idx, rng.integers(0, D, n)] = True
        u = np.where(take, v, pop)
        u = np.where(u < lb, 0.5 * (lb + pop), np.where(u > ub, 0.5 * (ub + pop), u))
        m = min(n, max_nfe - nfes)
        fu = np.full(n, np.inf)
        fu[:m] = problem(u[:m])
        nfes += m
        best = min(best, float(fu.min()))
        if not reached and best < tol:
            reached = nfes
        better = fu < fit
        if arc_size > 1:
            for i in np.flatnonzero(better):
                if len(archive) < arc_size:
                    archive = np.vstack([archive, pop[i]])
                else:
                    archive[rng.integers(0, arc_size)] = pop[i]
        if better.any():
            w = np.abs(fit[better] - fu[better])
            w = w / w.sum()
            sf, scr = f[better], cr[better]
            m_f[pos] = np.sum(w * sf * sf) / np.sum(w * sf)
            den = np.sum(w * scr)
            m_cr[pos] = -1.0 if den == 0 else np.sum(w * scr * scr) / den
            pos = (pos + 1) % h
        swap = fu <= fit
        pop[swap], fit[swap] = u[swap], fu[swap]
        plan = _round((n_min - n_init) / max_nfe * nfes + n_init)
        if n > plan:
            for _ in range(min(n - plan, n - n_min)):
                worst = int(np.argmax(fit))  # the first of equal worst, as the code's strict >
                pop, fit = np.delete(pop, worst, axis=0), np.delete(fit, worst)
                n -= 1
            arc_size = int(n * r_arc)
            archive = archive[:arc_size]
            p_num = max(_round(n * p), 2)
    return best, reached


def _summary(values: list[float], times: list[float], threshold: float,
             reached: list[int] | None = None) -> dict:
    a = np.asarray(values)
    out = {"median": float(np.median(a)), "mean": float(a.mean()), "worst": float(a.max()),
           "success": float(np.mean(a < threshold)), "time_s": float(np.median(times))}
    hit = [r for r in reached or [] if r]
    out["nfev_to_threshold"] = float(np.median(hit)) if hit else None
    return out


def _timed(fn, *args, **kwargs):
    t0 = time.perf_counter()
    value = fn(*args, **kwargs)
    return value, time.perf_counter() - t0


def run(runs: int, seed: int) -> dict:
    root = np.random.SeedSequence(seed)
    cases: list[tuple[str, list, int, int, float]] = []  # name, problems, N_init, budget, tol
    shifts, targets = root.spawn(2)
    srng = np.random.default_rng(shifts)
    for name, bound in FUNCTIONS.items():
        probs = [Problem.test_function(name, DIM, bound=bound,
                                       shift=srng.uniform(-0.8 * bound, 0.8 * bound, DIM))
                 for _ in range(runs)]
        cases.append((name, probs, 18 * DIM, 10_000 * DIM, 1e-8))
    arm = get_robot("paper7dof")
    trng = np.random.default_rng(targets)
    poses = [arm.fk(arm.random_q(trng)) for _ in range(runs)]
    for scenario, (mode, budget) in IK.items():
        probs = [ik_problem(arm, T if mode == "pose" else T[:3, 3], mode=mode,
                            metric="geodesic") for T in poses]
        cases.append((f"IK {scenario}", probs, 126, budget, 1e-6))

    report: dict = {"runs": runs, "seed": seed, "cases": {}}
    for name, probs, n_init, budget, tol in cases:
        minimize(probs[0], "L-SHADE", seed=0, max_iter=1)  # load the kernel off the clock
        ours, ref, t_ours, t_ref, hit_ours, hit_ref = [], [], [], [], [], []
        seeds = np.random.SeedSequence([seed, len(report["cases"])]).spawn(2 * runs)
        for k, prob in enumerate(probs):
            kw = {"pop_size": n_init, "max_iter": 100_000, "max_nfev": budget}
            res, t = _timed(minimize, prob, "L-SHADE", **kw,
                            seed=np.random.default_rng(seeds[2 * k]))
            ours.append(res.fun)
            t_ours.append(t)
            # the same run stopped at the threshold: the schedule before it is the same
            early = minimize(prob, "L-SHADE", **kw, seed=np.random.default_rng(seeds[2 * k]),
                             target_fitness=np.nextafter(tol, 0))
            hit_ours.append(early.nfev if early.fun < tol else 0)
            (v, hit), t = _timed(reference_lshade, prob, n_init, budget,
                                 np.random.default_rng(seeds[2 * k + 1]), tol=tol)
            ref.append(v)
            hit_ref.append(hit)
            t_ref.append(t)
        entry = {"N_init": n_init, "budget": budget,
                 "ours": _summary(ours, t_ours, tol, hit_ours),
                 "reference": _summary(ref, t_ref, tol, hit_ref),
                 "p_mannwhitney": float(mannwhitneyu(ours, ref).pvalue)}
        if all(hit_ours) and all(hit_ref):  # every run got there: compare the speed
            entry["p_mannwhitney_nfev"] = float(mannwhitneyu(hit_ours, hit_ref).pvalue)
        if name.startswith("IK"):
            mode = IK[name[3:]][0]
            fits, times = [], []
            for k, T in enumerate(poses):
                res = solve_ik(arm, T if mode == "pose" else T[:3, 3], method="L-SHADE",
                               mode=mode, metric="geodesic", seed=k, max_failures=1)
                fits.append(res.fitness)
                times.append(res.time_s)
            entry["ours_solve_ik"] = {**_summary(fits, times, tol), "nfev": res.nfev,
                                      "max_iter": res.settings["max_iter"]}
        report["cases"][name] = entry
        _print(name, entry)
    return report


def _print(name: str, e: dict) -> None:
    speed = (f", on evaluations to it {e['p_mannwhitney_nfev']:.2f}"
             if "p_mannwhitney_nfev" in e else "")
    print(f"\n{name}: N_init {e['N_init']}, {e['budget']:,} evaluations, "
          f"Mann–Whitney p on the final error {e['p_mannwhitney']:.2f}{speed}")
    print(f"  {'':<19}{'median':>10}{'mean':>10}{'worst':>10}{'success':>9}"
          f"{'nfev to it':>11}{'s/run':>8}")
    rows = [("eosma", e["ours"]), ("reference", e["reference"])]
    if "ours_solve_ik" in e:
        rows.append((f"solve_ik ({e['ours_solve_ik']['max_iter']} it)", e["ours_solve_ik"]))
    for label, s in rows:
        hit = s.get("nfev_to_threshold")
        print(f"  {label:<19}{s['median']:>10.3g}{s['mean']:>10.3g}{s['worst']:>10.3g}"
              f"{100 * s['success']:>8.0f}%{'—' if hit is None else f'{hit:,.0f}':>11}"
              f"{s['time_s']:>8.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=25)
    ap.add_argument("--seed", type=int, default=2014)
    ap.add_argument("--json", help="write the report here")
    args = ap.parse_args()
    report = run(args.runs, args.seed)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=2)


if __name__ == "__main__":
    main()
