"""ricon.transforms against independent numpy formulations and hand-derived values."""

import numpy as np
import pytest

from ricon import transforms as tf
from ricon.exceptions import InvalidTransformError, NonFiniteError, RiconError, ShapeError


def skew(k):
    return np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])


def rodrigues(k, theta):
    """Matrix form R = I + sin(θ)K + (1 − cos(θ))K², independent of Paul's element form."""
    K = skew(np.asarray(k) / np.linalg.norm(k))
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def random_rotations(rng, n):
    # QR of Gaussian matrices with a sign fix gives uniformly distributed rotations.
    out = []
    for _ in range(n):
        q, r = np.linalg.qr(rng.normal(size=(3, 3)))
        q = q @ np.diag(np.sign(np.diag(r)))
        if np.linalg.det(q) < 0:
            q[:, 0] = -q[:, 0]
        out.append(q)
    return np.array(out)


def test_elementary_rotations_are_the_textbook_matrices():
    c, s = np.cos(0.3), np.sin(0.3)
    np.testing.assert_allclose(tf.rotx(0.3)[:3, :3], [[1, 0, 0], [0, c, -s], [0, s, c]], atol=1e-16)
    np.testing.assert_allclose(tf.roty(0.3)[:3, :3], [[c, 0, s], [0, 1, 0], [-s, 0, c]], atol=1e-16)
    np.testing.assert_allclose(tf.rotz(0.3)[:3, :3], [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-16)
    np.testing.assert_array_equal(tf.trans(1, 2, 3)[:3, 3], [1, 2, 3])
    np.testing.assert_array_equal(tf.trans([1, 2, 3]), tf.trans(1, 2, 3))


def test_batches_equal_loops(rng):
    theta = rng.uniform(-4, 4, 50)
    batch = tf.rotz(theta)
    assert batch.shape == (50, 4, 4)
    for t, m in zip(theta, batch, strict=True):
        np.testing.assert_array_equal(m, tf.rotz(t))
    p = rng.normal(size=(7, 3))
    np.testing.assert_array_equal(tf.trans(p)[:, :3, 3], p)
    out = np.empty((50, 4, 4))
    assert tf.rotx(theta, out=out) is out


def test_rot_axis_matches_matrix_rodrigues(rng):
    for _ in range(20):
        k, t = rng.normal(size=3), rng.uniform(-4, 4)
        np.testing.assert_allclose(tf.rot(k, t)[:3, :3], rodrigues(k, t), atol=1e-14)


@pytest.mark.parametrize("theta", [0.0, 1e-9, 1e-4, 1.0, np.pi - 1e-6, np.pi - 1e-10, np.pi])
def test_angle_axis_round_trip_is_stable_at_zero_and_pi(theta):
    k = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    R = rodrigues(k, theta)
    angle, axis = tf.angle_axis(R)
    assert abs(angle - theta) < 1e-12
    np.testing.assert_allclose(rodrigues(axis, angle), R, atol=1e-14)


def test_angle_axis_batch(rng):
    Rs = random_rotations(rng, 30)
    angles, axes = tf.angle_axis(Rs)
    assert angles.shape == (30,) and axes.shape == (30, 3)
    for a, k, R in zip(angles, axes, Rs, strict=True):
        np.testing.assert_allclose(rodrigues(k, a), R, atol=1e-13)


def test_orientation_sets_round_trip(rng):
    Rs = random_rotations(rng, 40)
    for R in Rs:
        for fwd, inv in ((tf.rpy, tf.to_rpy), (tf.euler_zyz, tf.to_euler_zyz)):
            np.testing.assert_allclose(fwd(inv(R))[:3, :3], R, atol=1e-13)
        np.testing.assert_allclose(tf.from_quaternion(tf.quaternion(R))[:3, :3], R, atol=1e-14)
    np.testing.assert_allclose(tf.rpy(tf.to_rpy(Rs))[:, :3, :3], Rs, atol=1e-13)


def test_orientation_conventions_by_composition():
    r, p, y = 0.3, -0.4, 1.2
    np.testing.assert_allclose(tf.rpy(r, p, y), tf.rotz(y) @ tf.roty(p) @ tf.rotx(r), atol=1e-15)
    a, b, c = 0.3, 1.0, -0.7
    np.testing.assert_allclose(
        tf.euler_zyz(a, b, c), tf.rotz(a) @ tf.roty(b) @ tf.rotz(c), atol=1e-15
    )
    # Quaternion of Rot(k, θ) is (cos θ/2, k sin θ/2).
    k = np.array([2.0, -1.0, 2.0]) / 3.0
    q = tf.quaternion(tf.rot(k, 1.3))
    np.testing.assert_allclose(q, [np.cos(0.65), *(k * np.sin(0.65))], atol=1e-15)


def test_singular_orientation_cases():
    # Gimbal lock: only yaw − roll is defined; yaw = 0 is returned.
    R = tf.rpy(0.4, np.pi / 2, 0.3)
    roll, pitch, yaw = tf.to_rpy(R)
    assert yaw == 0.0 and abs(pitch - np.pi / 2) < 1e-12
    np.testing.assert_allclose(tf.rpy(roll, pitch, yaw), R, atol=1e-14)
    phi, theta, psi = tf.to_euler_zyz(tf.rotz(0.7))
    assert (phi, theta) == (0.0, 0.0) and abs(psi - 0.7) < 1e-15


def test_inverse_and_differential_motion(rng):
    for R in random_rotations(rng, 10):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, rng.normal(size=3)
        np.testing.assert_allclose(tf.inverse(T), np.linalg.inv(T), atol=1e-14)
        motion = rng.normal(size=6) * 1e-4
        D = tf.delta(motion)
        np.testing.assert_allclose(D[:3, :3], skew(motion[3:]), atol=0)
        # Paul's component formulas equal the similarity transform T⁻¹ΔT.
        np.testing.assert_allclose(
            tf.delta(tf.delta_to_frame(T, motion)), np.linalg.inv(T) @ D @ T, atol=1e-15
        )
        np.testing.assert_allclose(tf.tr2delta(T, T + D @ T), motion, atol=1e-13)


def test_bad_input_raises_typed_errors():
    with pytest.raises(ShapeError, match=r"p: expected shape \(3,\) or \(N, 3\), got \(2,\)"):
        tf.trans([1.0, 2.0])
    with pytest.raises(NonFiniteError, match="theta"):
        tf.rotx(np.nan)
    bad = np.eye(3)
    bad[0, 1] = 0.2
    with pytest.raises(InvalidTransformError, match="RᵀR differs from I"):
        tf.to_rpy(bad)
    with pytest.raises(InvalidTransformError, match="determinant"):
        tf.quaternion(np.diag([1.0, 1.0, -1.0]))
    T = np.eye(4)
    T[3, 0] = 1.0
    with pytest.raises(InvalidTransformError, match="last row"):
        tf.inverse(T)
    with pytest.raises(RiconError, match="non-zero"):
        tf.rot([0, 0, 0], 1.0)
    with pytest.raises(RiconError, match="non-zero quaternion"):
        tf.from_quaternion([0, 0, 0, 0])
    with pytest.raises(TypeError, match="expected an array of numbers"):
        tf.rotx("a")
    with pytest.raises(ShapeError):
        tf.out_test = tf.rotx(np.zeros(3), out=np.empty((2, 4, 4)))
    assert issubclass(ShapeError, ValueError)
