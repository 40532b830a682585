import numpy as np
import pytest
from numba import njit

from eosma.kinematics import (
    Chain,
    euler_eq26,
    euler_to_matrix,
    get_robot,
    matrix_to_quaternion,
    quaternion_to_matrix,
    rotation_error,
)
from eosma.kinematics._kernels import sincos

THETA1_DEG = [45, 0, 45, 0, 45, 0, 0]
TABLE9_EOSMA_DEG = [43.506898, -90.0, -90.0, -38.841935, -2.78e-14, 64.745704, 20.589333]


def dh_reference(q, a, alpha, d):
    """Eq. 22 multiplied out with plain NumPy, independent of the compiled kernel."""
    T = np.eye(4)
    for th, ai, al, di in zip(q, a, alpha, d, strict=True):
        ct, st, ca, sa = np.cos(th), np.sin(th), np.cos(al), np.sin(al)
        T = T @ np.array([[ct, -st * ca, st * sa, ai * ct], [st, ct * ca, -ct * sa, ai * st],
                          [0, sa, ca, di], [0, 0, 0, 1]])
    return T


A = [0.0, 0.2, 0.25, 0.3, 0.2, 0.2, 0.1]
ALPHA = [-np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, -np.pi / 2, 0.0, 0.0]
D = [0.5, 0, 0, 0, 0, 0, 0.05]


def test_p1_from_theta1(arm):
    T = arm.fk(np.deg2rad(THETA1_DEG))
    np.testing.assert_allclose(T[:3, 3] * 100, [-24.748737, 100.961941, 50.0], atol=1e-6)
    np.testing.assert_allclose(np.rad2deg(euler_eq26(T)), [90, -45, 0], atol=1e-9)


def test_table9_eosma_row_reaches_p2(arm):
    T = arm.fk(np.deg2rad(TABLE9_EOSMA_DEG))
    np.testing.assert_allclose(T[:3, 3] * 100, [50, -75, 75], atol=1e-6)
    np.testing.assert_allclose(np.rad2deg(euler_eq26(T)), [0, 0, 0], atol=1e-6)


def test_fk_matches_numpy_eq22(arm, rng):
    for q in arm.random_q(rng, 50):
        np.testing.assert_allclose(arm.fk(q), dh_reference(q, A, ALPHA, D), atol=1e-14)


def test_batch_fk_equals_row_loop(arm, rng):
    Q = arm.random_q(rng, 64)
    batch = arm.fk(Q)
    assert batch.shape == (64, 4, 4)
    for k in range(64):
        np.testing.assert_array_equal(batch[k], arm.fk(Q[k]))


def test_modified_dh_matches_craig_formula(rng):
    a, alpha, d = [0.0, 0.3, 0.25], [0.0, np.pi / 2, -np.pi / 3], [0.1, 0.0, 0.2]
    chain = Chain.from_dh("m", a, alpha, d, [-3] * 3, [3] * 3, convention="modified",
                          offset=[0.1, -0.2, 0.3])
    for q in chain.random_q(rng, 10):
        T = np.eye(4)
        for th, ai, al, di, off in zip(q, a, alpha, d, [0.1, -0.2, 0.3], strict=True):
            ct, st = np.cos(th + off), np.sin(th + off)
            ca, sa = np.cos(al), np.sin(al)
            T = T @ np.array([[ct, -st, 0, ai], [st * ca, ct * ca, -sa, -sa * di],
                              [st * sa, ct * sa, ca, ca * di], [0, 0, 0, 1]])
        np.testing.assert_allclose(chain.fk(q), T, atol=1e-14)


def test_sincos_matches_libm():
    @njit
    def run(x):
        s = np.empty_like(x)
        c = np.empty_like(x)
        for i in range(x.shape[0]):
            s[i], c[i] = sincos(x[i])
        return s, c

    x = np.concatenate([np.linspace(-50, 50, 200_001), [0.0, np.pi, -np.pi / 2, 1e-300]])
    s, c = run(x)
    assert np.max(np.abs(s - np.sin(x))) <= 4.5e-16
    assert np.max(np.abs(c - np.cos(x))) <= 4.5e-16


def test_eq26_is_one_argument_arctan_and_can_hide_a_wrong_rotation(arm):
    T = arm.fk(np.deg2rad(THETA1_DEG))
    R = T[:3, :3]
    # The atan2 X-Y-Z triple of θ1 is (90, −45, 180)°, Eq. 26 prints (90, −45, 0)°.
    atan2_gamma = np.rad2deg(np.arctan2(-R[0, 1], R[0, 0]))
    assert abs(abs(atan2_gamma) - 180) < 1e-9
    # Rz(π) changes the rotation by 180° but not the Eq. 26 triple.
    Rz = np.diag([-1.0, -1.0, 1.0])
    np.testing.assert_allclose(euler_eq26(R @ Rz), euler_eq26(R), atol=1e-12)
    assert rotation_error(R @ Rz, R) == pytest.approx(np.pi)


def test_euler_to_matrix_inverts_eq26_inside_the_principal_range(rng):
    for _ in range(50):
        angles = rng.uniform(-1.4, 1.4, 3)
        np.testing.assert_allclose(euler_eq26(euler_to_matrix(angles)), angles, atol=1e-12)


def test_rotation_error_is_exact_for_small_and_large_angles():
    for angle in (1e-12, 1e-6, 0.3, 3.0):
        c, s = np.cos(angle), np.sin(angle)
        Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        assert rotation_error(Rz, np.eye(3)) == pytest.approx(angle, rel=1e-9)


def test_quaternion_round_trip(rng):
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        q = q if q[0] >= 0 else -q
        np.testing.assert_allclose(matrix_to_quaternion(quaternion_to_matrix(q)), q, atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"lower": [0, 1], "upper": [1, 0]}, "lower limit"),
        ({"lower": [0], "upper": [1, 1]}, "joint limits must have 2"),
        ({"lower": [0, np.nan], "upper": [1, 1]}, "finite"),
    ],
)
def test_chain_rejects_bad_limits(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Chain.from_dh("bad", [0.1, 0.1], [0, 0], [0, 0], **kwargs)


def test_fk_rejects_bad_joint_vectors(arm):
    with pytest.raises(ValueError, match="7 joint values"):
        arm.fk([0.1, 0.2])
    with pytest.raises(ValueError, match="NaN"):
        arm.fk([0, 0, 0, np.nan, 0, 0, 0])


def test_unknown_robot_lists_the_known_ones():
    with pytest.raises(ValueError, match="paper7dof"):
        get_robot("ur5e-typo")


def test_from_dh_checks_base_and_tool_are_rigid():
    """Random rigid transforms are taken as base and tool; a scaled or reflected rotation block
    or a last row other than 0 0 0 1 is a clear error naming which."""
    rng = np.random.default_rng(12)
    for _ in range(20):
        T = np.eye(4)
        Q = np.linalg.qr(rng.standard_normal((3, 3)))[0]
        T[:3, :3] = Q * np.sign(np.linalg.det(Q))
        T[:3, 3] = rng.uniform(-1, 1, 3)
        chain = Chain.from_dh("ok", [0.1], [0.0], [0.0], lower=[-1], upper=[1], base=T, tool=T)
        link = np.eye(4)
        link[0, 3] = 0.1  # the DH link at θ = 0: Tx(a)
        assert np.allclose(chain.fk([0.0]), T @ link @ T, rtol=0, atol=1e-12)
        bad = T.copy()
        kind = rng.integers(3)
        if kind == 0:
            bad[:3, :3] *= 1.0 + rng.uniform(1e-3, 0.5)
        elif kind == 1:
            bad[:3, 0] *= -1.0
        else:
            bad[3, rng.integers(4)] += rng.uniform(0.1, 1.0)
        for where in ("base", "tool"):
            with pytest.raises(ValueError, match=f"{where} must be a rigid transform"):
                Chain.from_dh("bad", [0.1], [0.0], [0.0], lower=[-1], upper=[1],
                              **{where: bad})
