import json

import numpy as np
import pytest

from eosma.cli import main
from eosma.ik.pareto import PAPER_POSES, pareto_ik
from eosma.ik.target import ik_problem
from eosma.kinematics import get_robot
from eosma.optim import minimize_multi
from eosma.optim.indicators import hypervolume, igd, knee_point
from eosma.optim.pareto import archive_update, congestion, nondominated_mask
from eosma.optim.rng import stream_state
from tests.support.helpers import zdt1


def brute_nondominated(F):
    keep = []
    for i, a in enumerate(F):
        dominated = any(np.all(b <= a) and np.any(b < a) for j, b in enumerate(F) if j != i)
        duplicate = any(np.array_equal(a, F[j]) for j in range(i))
        keep.append(not dominated and not duplicate)
    return np.array(keep)


def test_nondominated_mask_matches_brute_force(rng):
    F = np.round(rng.random((60, 2)), 1)  # rounding makes ties and duplicates
    np.testing.assert_array_equal(nondominated_mask(F), brute_nondominated(F))


def test_congestion_counts_by_hand():
    F = np.array([[0.0, 1.0], [0.05, 0.95], [0.5, 0.5], [1.0, 0.0]])
    ranks = np.zeros(4, dtype=np.int64)
    congestion(F, 4, 10, ranks)  # box half-width (1 − 0) / 10 = 0.1 in both objectives
    np.testing.assert_array_equal(ranks, [2, 2, 1, 1])
    congestion(F, 4, 1, ranks)  # half-width 1: everybody sees everybody
    np.testing.assert_array_equal(ranks, [4, 4, 4, 4])


def test_archive_invariants_over_many_updates(rng):
    cap, N, D = 20, 30, 3
    AX = np.empty((cap + N, D))
    AF = np.empty((cap + N, 2))
    ranks = np.zeros(cap + N, dtype=np.int64)
    state = stream_state(rng)
    count = 0
    for _ in range(30):
        X = rng.random((N, D))
        F = np.column_stack([X[:, 0], 1 - np.sqrt(X[:, 0]) + X[:, 1]])
        F[:5] = F[5:10]  # duplicates inside a batch
        count = archive_update(AX, AF, count, X, F, cap, state, ranks)
        front = AF[:count]
        assert 0 < count <= cap
        assert nondominated_mask(front).all()
        assert len({tuple(f) for f in front}) == count
    assert np.all(ranks[:count] >= 1)


def test_hypervolume_and_igd_of_known_fronts():
    assert hypervolume(np.array([[0.0, 1.0], [1.0, 0.0]]), [2.0, 2.0]) == pytest.approx(3.0)
    assert hypervolume(np.array([[1.0, 1.0]]), [2.0, 2.0]) == pytest.approx(1.0)
    ref = np.array([[0.0, 1.0], [1.0, 0.0]])
    assert igd(ref, ref) == pytest.approx(0.0)
    assert igd(np.array([[0.0, 2.0], [1.0, 1.0]]), ref) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="reference point"):
        hypervolume(ref, [1.0])


def test_knee_of_a_bent_front():
    F = np.array([[0.0, 1.0], [0.5, 0.45], [0.1, 0.1], [1.0, 0.0]])
    assert knee_point(F) == 2


def test_mo_contract_bounds_budget_seed():
    problem, seen = zdt1()
    res = minimize_multi(problem, seed=4, pop_size=20, max_iter=50, max_nfev=777)
    points = np.vstack(seen)
    assert res.nfev == points.shape[0] <= 777
    assert np.all(points >= 0) and np.all(points <= 1)
    assert nondominated_mask(res.F).all() and len(res.F) <= 20
    again = minimize_multi(problem, seed=4, pop_size=20, max_iter=50, max_nfev=777)
    np.testing.assert_array_equal(res.F, again.F)


def test_moeosma_approaches_the_zdt1_front():
    problem, _ = zdt1()
    res = minimize_multi(problem, seed=1, pop_size=50, max_iter=300)
    x = np.linspace(0, 1, 200)
    true_front = np.column_stack([x, 1 - np.sqrt(x)])
    assert igd(res.F, true_front) < 0.05
    assert hypervolume(res.F, [1.1, 1.1]) > 0.8  # the true front's HV is ≈ 0.876


def test_pareto_ik_at_p2_and_p1():
    pose, ref = PAPER_POSES["P2"]
    hv = [pareto_ik("paper7dof", pose, method="MOEOSMA", seed=s).hypervolume for s in range(4)]
    assert max(hv) == pytest.approx(ref[0] * ref[1], abs=1e-6)  # an exact solution exists
    res = pareto_ik("paper7dof", PAPER_POSES["P1"][0], method="MOEOSMA", seed=0)
    assert res.ref == PAPER_POSES["P1"][1] and 4.8 < res.hypervolume < ref[0] * ref[1] * 2
    assert nondominated_mask(res.F).all() and np.all(np.diff(res.F[:, 0]) >= 0)
    assert res.F.sum(axis=1).min() > 1e-3  # P1 is out of reach with its posture


def test_moeosma_lm_polishes_the_front():
    """The hybrid (the default) keeps MOEOSMA's archive rules and pushes the front outwards:
    at P2 the exact solution (HV = the reference box), at P1 a larger HV than MOEOSMA's with
    the same seed stream for the global phase, and both extremes."""
    pose, ref = PAPER_POSES["P2"]
    res = pareto_ik("paper7dof", pose, seed=3)
    assert res.method == "MOEOSMA-LM" and res.hypervolume == pytest.approx(ref[0] * ref[1],
                                                                            abs=1e-9)
    assert res.F.max() < 1e-9  # every member an exact solution, to round-off
    pose, ref = PAPER_POSES["P1"]
    hybrid = pareto_ik("paper7dof", pose, seed=0)
    glob_seed = np.random.SeedSequence(0).spawn(2)[0]
    plain = minimize_multi(ik_problem(get_robot("paper7dof"), pose, mode="biobjective"),
                           "MOEOSMA", seed=glob_seed)
    assert hybrid.hypervolume > hypervolume(plain.F, ref) + 0.01
    assert len(hybrid.F) <= 100 and nondominated_mask(hybrid.F).all()
    assert hybrid.F[:, 0].min() < 1e-6  # the position-only extreme, posture error traded
    np.testing.assert_allclose(ik_problem(get_robot("paper7dof"), pose, mode="biobjective")(
        hybrid.q), hybrid.F)  # every member's errors are its own
    again = pareto_ik("paper7dof", pose, seed=0)
    np.testing.assert_array_equal(again.F, hybrid.F)


def test_pareto_cli_json(capsys, tmp_path):
    plot = tmp_path / "front.png"
    code = main(["pareto", "--target", "50", "-25", "75", "0", "0", "0", "--length-unit", "cm",
                 "--angle-unit", "deg", "--seed", "1", "--json", "--plot", str(plot)])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and plot.stat().st_size > 1000
    assert data["ref"] == [1.695669, 2.524178] and data["hypervolume"] > 4.0
    member = data["front"][data["knee"]]
    assert set(member) == {"q", "position_error", "orientation_error"} and len(member["q"]) == 7


@pytest.mark.parametrize("argv", [
    ["pareto", "--target", "0.5", "0", "0.5"],
    ["pareto", "--target", "0.5", "0", "0.5", "0", "0", "0", "--algorithm", "EOSMA"],
    ["pareto", "--target", "0.5", "0", "0.5", "0", "0", "0", "--ref", "-1", "2"],
])
def test_pareto_cli_bad_input(capsys, argv):
    assert main(argv) == 2
    assert "error" in capsys.readouterr().err


def test_fast_merge_equals_the_filter_of_the_union(rng):
    from eosma.optim.pareto import _merge_nondominated

    for _ in range(40):
        K, N = rng.integers(0, 12), rng.integers(1, 15)
        A = np.round(rng.random((K, 2)), 1)
        A = A[nondominated_mask(A)] if K else A
        X = rng.random((N, 3))
        F = np.round(rng.random((N, 2)), 1)
        F[rng.random(N) < 0.2] = np.inf  # not evaluated
        union = np.vstack([A, F])
        finite = np.all(np.isfinite(union), axis=1)
        expected = union[finite][nondominated_mask(union[finite])]
        AX = np.zeros((len(A) + N, 3))
        AF = np.zeros((len(A) + N, 2))
        AF[: len(A)] = A
        n, changed = _merge_nondominated(AX, AF, len(A), X, F)
        np.testing.assert_array_equal(AF[:n], expected)
        assert changed == (n != len(A) or not np.array_equal(AF[:n], A))


def test_moeosma_lm_geodesic_on_panda():
    """Any robot and the geodesic metric: a reachable pose gives an exact solution (both
    errors at round-off), a pose out of reach a front whose position errors are at least the
    distance past the reach."""
    chain = get_robot("panda")
    reachable = chain.fk(0.5 * (chain.lower + chain.upper) + 0.1)
    res = pareto_ik(chain, reachable, metric="geodesic", seed=2, pop_size=30, max_iter=100,
                    archive_size=30)
    assert res.F[:, 0].min() < 1e-9 and res.F[np.argmin(res.F.sum(1))].sum() < 1e-9
    far = reachable.copy()
    far[:3, 3] = [2.0, 0.0, 0.3]
    out = pareto_ik(chain, far, metric="geodesic", seed=2, pop_size=30, max_iter=100,
                    archive_size=30)
    distance = np.linalg.norm(far[:3, 3] - chain.frames[0, :, 3])
    assert out.hypervolume is None and out.F[:, 0].min() >= distance - chain.reach - 1e-9
    assert nondominated_mask(out.F).all() and len(out.F) <= 30
